/* verilator lint_off PINCONNECTEMPTY */  // a comparison connects only the outputs it uses
// assembly::assemble (core/src/assembly.rs): texels (L = axes 2^(fs-1)), probe_count_log2
// (the smallest k <= ma with max(L2, 1) 2^k >= max(L1, 1), else ma and aniso_clamped),
// level_of_detail (log2 max(L2, L1 / 2^ma): 0 at or under one texel, clamped to fs with
// lod_clamped) and the probe step (lambda1 / 2^probes_log2) r1, rounded to plain values.
module fp_assembly #(parameter WB = 32, F = 16) (
    input  [2*WB-1:0] axes_m,
    input  [31:0]     axes_e,
    input  [WB-1:0]   major0,
    input  [WB-1:0]   major1,
    input  [4:0]      fs,           // face_size_log2
    input  [4:0]      ma,           // max_aniso_log2
    output [4:0]      probes_log2,
    output [WB-1:0]   lod,
    output [WB-1:0]   step0,
    output [WB-1:0]   step1,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    localparam [WB-1:0] ONE_M = int_real_m(1);  // math::int_real(1)
    localparam [31:0]   ONE_E = int_real_e(1);

    wire [WB-1:0] m0 = axes_m[0 +: WB];
    wire [WB-1:0] m1 = axes_m[WB +: WB];

    // ---- texels: both axes at exponent axes_e + fs - 1 ----
    wire [31:0] l_e = exp_add(axes_e, {27'b0, fs} - 32'd1);

    // ---- probe_count_log2 ----
    wire l1_lt, l2_lt;  // L < 1: max_real takes 1
    bfp_cmp #(.WB(WB), .F(F)) max_l1 (
        .a_wide(widen(m0)), .a_exp(l_e), .b_wide(widen(ONE_M)), .b_exp(ONE_E), .lt(l1_lt), .eq(), .gt());
    bfp_cmp #(.WB(WB), .F(F)) max_l2 (
        .a_wide(widen(m1)), .a_exp(l_e), .b_wide(widen(ONE_M)), .b_exp(ONE_E), .lt(l2_lt), .eq(), .gt());
    wire [WB-1:0] c1_m = l1_lt ? ONE_M : m0;
    wire [31:0]   c1_e = l1_lt ? ONE_E : l_e;
    wire [WB-1:0] c2_m = l2_lt ? ONE_M : m1;
    wire [31:0]   c2_e = l2_lt ? ONE_E : l_e;
    wire [31:0]   below;  // bit k: max(L2, 1) 2^k < max(L1, 1)
    genvar k;
    generate
        for (k = 0; k < 32; k = k + 1) begin : probe
            bfp_cmp #(.WB(WB), .F(F)) cmp (
                .a_wide(widen(c2_m)), .a_exp(exp_add(c2_e, k)), .b_wide(widen(c1_m)), .b_exp(c1_e),
                .lt(below[k]), .eq(), .gt());
        end
    endgenerate
    reg [4:0] n_log2;
    reg       found;
    integer   i;
    always @* begin
        n_log2 = ma;
        found = 1'b0;
        for (i = 0; i < 32; i = i + 1)
            if (!found && i <= ma && !below[i]) begin
                n_log2 = i[4:0];
                found = 1'b1;
            end
    end
    assign probes_log2 = n_log2;

    // ---- level_of_detail ----
    wire [31:0]   major_e = exp_sub(l_e, {27'b0, ma});
    wire          minor_lt;
    bfp_cmp #(.WB(WB), .F(F)) max_arg (
        .a_wide(widen(m1)), .a_exp(l_e), .b_wide(widen(m0)), .b_exp(major_e), .lt(minor_lt), .eq(), .gt());
    wire [WB-1:0] arg_m;
    wire [31:0]   arg_e;
    bfp_normalise #(.N(1), .WB(WB), .F(F)) arg_norm (
        .wide(widen(minor_lt ? m0 : m1)), .exps(minor_lt ? major_e : l_e), .m(arg_m), .e(arg_e));
    wire          arg_gt_one;
    bfp_cmp #(.WB(WB), .F(F)) arg_one (
        .a_wide(widen(arg_m)), .a_exp(arg_e), .b_wide(widen(ONE_M)), .b_exp(ONE_E), .lt(), .eq(), .gt(arg_gt_one));
    // log2 arg = (arg_e - 1) + log2(2 arg_m)
    wire [31:0]   int_i = exp_sub(arg_e, 1);
    wire [WB-1:0] frac;
    bfp_log2frac #(.WB(WB), .F(F)) log2 (.m(arg_m), .frac(frac));
    wire [W-1:0]  lod_w;
    wire [31:0]   lod_e;
    bfp_sum #(.N(2), .WB(WB), .F(F)) lod_sum (
        .wide({widen(frac), widen(int_real_m(int_i))}), .exps({32'd0, int_real_e(int_i)}),
        .s_wide(lod_w), .s_exp(lod_e));
    wire [W-1:0]  top_w = widen(int_real_m({27'b0, fs}));
    wire [31:0]   top_e = int_real_e({27'b0, fs});
    wire          clamped;
    bfp_cmp #(.WB(WB), .F(F)) lod_top (
        .a_wide(lod_w), .a_exp(lod_e), .b_wide(top_w), .b_exp(top_e), .lt(), .eq(), .gt(clamped));
    wire [WB:0]   lod_r = clamped ? round(top_w, top_e) : round(lod_w, lod_e);  // {saturated, value}
    assign lod = arg_gt_one ? lod_r[WB-1:0] : {WB{1'b0}};

    // ---- step: lambda1 2^-probes_log2 r1 ----
    wire [31:0] step_e = exp_sub(axes_e, {27'b0, n_log2});
    wire [WB:0] s0 = round(product(m0, major0), step_e);
    wire [WB:0] s1 = round(product(m0, major1), step_e);
    assign step0 = s0[WB-1:0];
    assign step1 = s1[WB-1:0];

    //             lod_clamped              aniso_clamped      saturated
    assign flags = {1'b0, arg_gt_one && clamped, !found, 5'b0,
                    (arg_gt_one && lod_r[WB]) || s0[WB] || s1[WB]};
endmodule
