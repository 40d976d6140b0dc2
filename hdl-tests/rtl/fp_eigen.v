// eigen::eigen::<Table<T>> then eigen::semi_axes (core/src/eigen.rs): the shape of K
// (b, c - a, q), lambda1^2 = (a + c + q)/2, lambda2^2 = min(lambda1^2, max(0, det / lambda1^2)),
// r1 from the T-entry table (or (0, 1) when K is isotropic) and the semi-axes
// (sqrt lambda1^2, sqrt lambda2^2) normalised together. The table constants are
// core/src/table.rs's Q62 Taylor series, evaluated at elaboration, rounded by from_q62
// (T >= 2, as the core requires).
/* verilator lint_off PINCONNECTEMPTY */  // a comparison connects only the outputs it uses
module fp_eigen #(parameter WB = 32, F = 16, T = 10) (
    input  [3*WB-1:0] k_m,
    input  [31:0]     k_e,
    input  [WB-1:0]   det_m,
    input  [31:0]     det_e,
    output [WB-1:0]   l1sq_m,
    output [31:0]     l1sq_e,
    output [WB-1:0]   l2sq_m,
    output [31:0]     l2sq_e,
    output [WB-1:0]   major0,
    output [WB-1:0]   major1,
    output [2*WB-1:0] axes_m,
    output [31:0]     axes_e,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"

    // ---- table.rs, in i128 (128-bit signed) ----
    localparam signed [127:0] ONE_Q62 = 128'sd1 <<< 62;
    localparam signed [127:0] PI_Q62 = 128'sh0000_0000_0000_0000_c90f_daa2_2168_c235;  // round(pi 2^62)

    // sin (or cos, with want_cos) of the angle num * 45 / (T - 1) degrees in Q62: table.rs
    // angle_q62, then sin_cos_q62 (24 Taylor terms, floor shifts, truncating divisions) and
    // clamp_q62.
    function signed [127:0] table_q62;
        input integer num;
        input want_cos;
        reg signed [127:0] x, x2, s, c, s_term, c_term, d;
        integer n;
        begin
            // Every divisor goes through a 128-bit reg: iverilog 11's elaboration-time
            // evaluation divides a wide signed value by an integer expression wrongly.
            d = {96'b0, T[31:0]};
            d = 4 * (d - 1);
            x = PI_Q62 * num / d;
            x2 = (x * x) >>> 62;
            s = 0;
            c = 0;
            s_term = x;
            c_term = ONE_Q62;
            for (n = 0; n < 24; n = n + 1) begin
                s = s + s_term;
                c = c + c_term;
                d = (2 * n + 2) * (2 * n + 3);
                s_term = -((s_term * x2) >>> 62) / d;
                d = (2 * n + 1) * (2 * n + 2);
                c_term = -((c_term * x2) >>> 62) / d;
            end
            table_q62 = want_cos ? c : s;
            if (table_q62 > ONE_Q62) table_q62 = ONE_Q62;
            else if (table_q62 < -ONE_Q62) table_q62 = -ONE_Q62;
        end
    endfunction

    // Scalar::neg: {saturated, -x}, the most negative word giving the largest.
    function [WB:0] neg;
        input [WB-1:0] x;
        neg = (x == {1'b1, {(WB - 1){1'b0}}}) ? {1'b1, 1'b0, {(WB - 1){1'b1}}} : {1'b0, -x};
    endfunction

    wire [WB-1:0] a = k_m[0 +: WB];
    wire [WB-1:0] b = k_m[WB +: WB];
    wire [WB-1:0] c = k_m[2*WB +: WB];

    // ---- shape: c - a, q = sqrt((c - a)^2 + 4 b^2) ----
    wire [W-1:0]  cma_w;
    wire [31:0]   cma_we;
    wire [WB-1:0] cma_m;
    wire [31:0]   cma_e;
    bfp_sum #(.N(2), .WB(WB), .F(F)) cma_sum (
        .wide({wide_neg(widen(a)), widen(c)}), .exps({k_e, k_e}), .s_wide(cma_w), .s_exp(cma_we));
    bfp_normalise #(.N(1), .WB(WB), .F(F)) cma_norm (.wide(cma_w), .exps(cma_we), .m(cma_m), .e(cma_e));

    wire [W-1:0]  qsq_w;
    wire [31:0]   qsq_e;
    wire [WB-1:0] q_m;
    wire [31:0]   q_e;
    bfp_sum #(.N(2), .WB(WB), .F(F)) qsq_sum (
        .wide({product(b, b), product(cma_m, cma_m)}),
        .exps({exp_add(exp_add(k_e, k_e), 2), exp_add(cma_e, cma_e)}), .s_wide(qsq_w), .s_exp(qsq_e));
    bfp_sqrt #(.WB(WB), .F(F)) q_sqrt (.t_wide(qsq_w), .t_exp(qsq_e), .r_m(q_m), .r_exp(q_e));

    // ---- lambda1^2 = (a + c + q) / 2 ----
    wire [W-1:0] l1_w;
    wire [31:0]  l1_we;
    bfp_sum #(.N(3), .WB(WB), .F(F)) l1_sum (
        .wide({widen(q_m), widen(c), widen(a)}), .exps({q_e, k_e, k_e}), .s_wide(l1_w), .s_exp(l1_we));
    bfp_normalise #(.N(1), .WB(WB), .F(F)) l1_norm (
        .wide(l1_w), .exps(exp_sub(l1_we, 1)), .m(l1sq_m), .e(l1sq_e));

    // ---- lambda2^2: det / lambda1^2 (only when lambda1^2 != 0), max 0, min lambda1^2 ----
    wire          l1_zero = l1sq_m == 0;
    wire [WB-1:0] dq_m;
    wire [31:0]   dq_e;
    wire          div_sat, div_guard;
    bfp_div #(.WB(WB), .F(F)) l2_div (
        .a_wide(widen(det_m)), .a_exp(det_e), .b_m(l1sq_m), .b_exp(l1sq_e),
        .q_m(dq_m), .q_exp(dq_e), .sat(div_sat), .div_guard(div_guard));
    wire          dq_neg = dq_m[WB-1];
    wire [WB-1:0] qp_m = dq_neg ? {WB{1'b0}} : dq_m;
    wire [31:0]   qp_e = dq_neg ? 32'd0 : dq_e;
    wire          qp_gt;
    bfp_cmp #(.WB(WB), .F(F)) l2_cmp (
        .a_wide(widen(qp_m)), .a_exp(qp_e), .b_wide(widen(l1sq_m)), .b_exp(l1sq_e),
        .lt(), .eq(), .gt(qp_gt));
    assign l2sq_m = l1_zero ? {WB{1'b0}} : qp_gt ? l1sq_m : qp_m;
    assign l2sq_e = l1_zero ? 32'd0 : qp_gt ? l1sq_e : qp_e;

    // ---- table_index: j = #{k < T-1 : |2b| cos(2 g_k) > |c - a| sin(2 g_k)}, exact ----
    wire [T*WB-1:0] sin_tab, cos_tab;
    wire [T-2:0]    above;
    genvar k;
    generate
        for (k = 0; k < T; k = k + 1) begin : tab
            localparam [WB-1:0] SIN = from_q62(table_q62(k, 1'b0));
            localparam [WB-1:0] COS = from_q62(table_q62(k, 1'b1));
            assign sin_tab[k*WB +: WB] = SIN;
            assign cos_tab[k*WB +: WB] = COS;
        end
        for (k = 0; k < T - 1; k = k + 1) begin : split
            localparam [WB-1:0] SPLIT_SIN = from_q62(table_q62(2 * k + 1, 1'b0));
            localparam [WB-1:0] SPLIT_COS = from_q62(table_q62(2 * k + 1, 1'b1));
            wire [W-1:0] left = product(b, SPLIT_COS);
            wire [W-1:0] right = product(cma_m, SPLIT_SIN);
            bfp_cmp #(.WB(WB), .F(F)) cmp (
                .a_wide(b[WB-1] ? wide_neg(left) : left), .a_exp(exp_add(k_e, 1)),
                .b_wide(cma_m[WB-1] ? wide_neg(right) : right), .b_exp(cma_e),
                .lt(), .eq(), .gt(above[k]));
        end
    endgenerate
    reg [31:0] j;  // at most T - 1, so the core's .min(T - 1) never acts
    integer i;
    always @* begin
        j = 0;
        for (i = 0; i < T - 1; i = i + 1) j = j + {31'b0, above[i]};
    end

    // ---- Table::major: (sin, cos) of entry j with sign(alpha) = sign(b) sign(c - a) ----
    wire [WB-1:0] sin_j = sin_tab[j*WB +: WB];
    wire [WB-1:0] cos_j = cos_tab[j*WB +: WB];
    wire          d_nonneg = !cma_m[WB-1];
    wire          negative = b[WB-1] == d_nonneg;
    wire [WB:0]   sin_a = (negative && b != 0) ? neg(sin_j) : {1'b0, sin_j};  // {saturated, value}
    wire [WB:0]   sin_a_neg = neg(sin_a[WB-1:0]);
    wire          isotropic = cma_m == 0 && b == 0;
    localparam [WB-1:0] ONE_WORD = from_q62(ONE_Q62);
    assign major0 = isotropic ? {WB{1'b0}} : d_nonneg ? sin_a[WB-1:0] : cos_j;
    assign major1 = isotropic ? ONE_WORD : d_nonneg ? cos_j : sin_a_neg[WB-1:0];
    wire major_sat = !isotropic && (sin_a[WB] || (!d_nonneg && sin_a_neg[WB]));

    // ---- semi_axes ----
    wire [WB-1:0] s1_m, s2_m;
    wire [31:0]   s1_e, s2_e;
    bfp_sqrt #(.WB(WB), .F(F)) l1_sqrt (.t_wide(widen(l1sq_m)), .t_exp(l1sq_e), .r_m(s1_m), .r_exp(s1_e));
    bfp_sqrt #(.WB(WB), .F(F)) l2_sqrt (.t_wide(widen(l2sq_m)), .t_exp(l2sq_e), .r_m(s2_m), .r_exp(s2_e));
    bfp_normalise #(.N(2), .WB(WB), .F(F)) axes_norm (
        .wide({widen(s2_m), widen(s1_m)}), .exps({s2_e, s1_e}), .m(axes_m), .e(axes_e));

    //             div_guard                 isotropic            saturated
    assign flags = {!l1_zero && div_guard, 2'b0, isotropic, 4'b0, (!l1_zero && div_sat) || major_sat};
endmodule
