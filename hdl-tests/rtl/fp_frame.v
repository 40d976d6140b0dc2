// Step 1, the local frame of the bump: core/src/frame.rs. All combinational.
/* verilator lint_off DECLFILENAME */  // the stage's helper modules share its file

// math::normalise(frame::cross(a, b)): component k is the minor sum([a_i b_j, -(a_j b_i)])
// with (i, j) = (1, 2), (2, 0), (0, 1), both products at exponent a_e + b_e.
module fp_frame_cross #(parameter WB = 32, F = 16) (
    input  [3*WB-1:0] a_m,
    input  [31:0]     a_e,
    input  [3*WB-1:0] b_m,
    input  [31:0]     b_e,
    output [3*WB-1:0] c_m,
    output [31:0]     c_e
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    wire [31:0] pe = exp_add(a_e, b_e);
    wire [3*W-1:0] minor;
    wire [3*32-1:0] minor_e;
    genvar g;
    generate
        for (g = 0; g < 3; g = g + 1) begin : g_minor
            localparam I = (g + 1) % 3, J = (g + 2) % 3;
            bfp_sum #(.N(2), .WB(WB), .F(F)) sum (
                .wide({wide_neg(product(a_m[J*WB +: WB], b_m[I*WB +: WB])), product(a_m[I*WB +: WB], b_m[J*WB +: WB])}),
                .exps({pe, pe}), .s_wide(minor[g*W +: W]), .s_exp(minor_e[g*32 +: 32]));
        end
    endgenerate
    bfp_normalise #(.N(3), .WB(WB), .F(F)) norm (.wide(minor), .exps(minor_e), .m(c_m), .e(c_e));
endmodule

// frame::unit: x / len, each component a math::div of x.term(i), then normalised together.
module fp_frame_unit #(parameter WB = 32, F = 16) (
    input  [3*WB-1:0] x_m,
    input  [31:0]     x_e,
    input  [WB-1:0]   len_m,
    input  [31:0]     len_e,
    output [3*WB-1:0] u_m,
    output [31:0]     u_e,
    output            sat,
    output            div_guard
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    wire [3*WB-1:0] q_m;
    wire [3*W-1:0] q_wide;
    wire [3*32-1:0] q_e;
    wire [2:0] q_sat, q_guard;
    genvar g;
    generate
        for (g = 0; g < 3; g = g + 1) begin : g_div
            bfp_div #(.WB(WB), .F(F)) div (
                .a_wide(widen(x_m[g*WB +: WB])), .a_exp(x_e), .b_m(len_m), .b_exp(len_e),
                .q_m(q_m[g*WB +: WB]), .q_exp(q_e[g*32 +: 32]), .sat(q_sat[g]), .div_guard(q_guard[g]));
            assign q_wide[g*W +: W] = widen(q_m[g*WB +: WB]);
        end
    endgenerate
    bfp_normalise #(.N(3), .WB(WB), .F(F)) norm (.wide(q_wide), .exps(q_e), .m(u_m), .e(u_e));
    assign sat = |q_sat;
    assign div_guard = |q_guard;
endmodule

// frame::local_frame(n, h): h replaced by frame::fallback_direction(n) when
// frame::is_parallel(h, n) (frame_fallback); c = normalise(h x n), e1 = unit(c, sqrt(c.c)),
// n_len = sqrt(n.n), e2 = unit(normalise(n x e1), n_len).
module fp_frame #(parameter WB = 32, F = 16) (
    input  [3*WB-1:0] n_m,
    input  [31:0]     n_e,
    input  [3*WB-1:0] h_m,
    input  [31:0]     h_e,
    output [3*WB-1:0] e1_m,
    output [31:0]     e1_e,
    output [3*WB-1:0] e2_m,
    output [31:0]     e2_e,
    output [WB-1:0]   n_len_m,
    output [31:0]     n_len_e,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"

    // is_parallel: cmp_terms(p.p, hh nn 2^-20) <= 0 with p = normalise(h x n), hh = real(h.h)
    // and nn = real(n.n) (n.n is also the radicand of n_len).
    wire [3*WB-1:0] p_m;
    wire [31:0] p_e, pp_e, hh_we, nn_we, hh_e, nn_e;
    wire [W-1:0] pp, hh_w, nn_w;
    wire [WB-1:0] hh_m, nn_m;
    wire gt;
    fp_frame_cross #(.WB(WB), .F(F)) hxn (.a_m(h_m), .a_e(h_e), .b_m(n_m), .b_e(n_e), .c_m(p_m), .c_e(p_e));
    bfp_dot #(.N(3), .WB(WB), .F(F)) dot_pp (.a_m(p_m), .a_e(p_e), .b_m(p_m), .b_e(p_e), .wide(pp), .exp(pp_e));
    bfp_dot #(.N(3), .WB(WB), .F(F)) dot_hh (.a_m(h_m), .a_e(h_e), .b_m(h_m), .b_e(h_e), .wide(hh_w), .exp(hh_we));
    bfp_dot #(.N(3), .WB(WB), .F(F)) dot_nn (.a_m(n_m), .a_e(n_e), .b_m(n_m), .b_e(n_e), .wide(nn_w), .exp(nn_we));
    bfp_normalise #(.N(1), .WB(WB), .F(F)) real_hh (.wide(hh_w), .exps(hh_we), .m(hh_m), .e(hh_e));
    bfp_normalise #(.N(1), .WB(WB), .F(F)) real_nn (.wide(nn_w), .exps(nn_we), .m(nn_m), .e(nn_e));
    bfp_cmp #(.WB(WB), .F(F)) cmp (
        .a_wide(pp), .a_exp(pp_e), .b_wide(product(hh_m, nn_m)), .b_exp(exp_add(exp_add(hh_e, nn_e), -32'sd20)),
        /* verilator lint_off PINCONNECTEMPTY */ .lt(), .eq(), /* verilator lint_on PINCONNECTEMPTY */ .gt(gt));
    wire parallel = !gt;

    // fallback_direction: 1/2 (from_q62(2^61)) at exponent 1 on the axis of n's smallest
    // |component|, ties x over y over z.
    wire [W-1:0] mx = wide_mag(widen(n_m[0 +: WB]));
    wire [W-1:0] my = wide_mag(widen(n_m[WB +: WB]));
    wire [W-1:0] mz = wide_mag(widen(n_m[2*WB +: WB]));
    wire [1:0] axis = (mx <= my && mx <= mz) ? 2'd0 : (my <= mz) ? 2'd1 : 2'd2;
    wire [3*WB-1:0] fb_m = {{(3*WB - F){1'b0}}, 1'b1, {(F - 1){1'b0}}} << (axis * WB);
    wire [3*WB-1:0] hs_m = parallel ? fb_m : h_m;
    wire [31:0] hs_e = parallel ? 32'd1 : h_e;

    wire [3*WB-1:0] c_m, d_m;
    wire [31:0] c_e, cc_e, d_e;
    wire [W-1:0] cc;
    wire [WB-1:0] c_len_m;
    wire [31:0] c_len_e;
    wire sat1, sat2, guard1, guard2;
    fp_frame_cross #(.WB(WB), .F(F)) hsxn (.a_m(hs_m), .a_e(hs_e), .b_m(n_m), .b_e(n_e), .c_m(c_m), .c_e(c_e));
    bfp_dot #(.N(3), .WB(WB), .F(F)) dot_cc (.a_m(c_m), .a_e(c_e), .b_m(c_m), .b_e(c_e), .wide(cc), .exp(cc_e));
    bfp_sqrt #(.WB(WB), .F(F)) sqrt_cc (.t_wide(cc), .t_exp(cc_e), .r_m(c_len_m), .r_exp(c_len_e));
    fp_frame_unit #(.WB(WB), .F(F)) unit1 (
        .x_m(c_m), .x_e(c_e), .len_m(c_len_m), .len_e(c_len_e), .u_m(e1_m), .u_e(e1_e), .sat(sat1), .div_guard(guard1));
    bfp_sqrt #(.WB(WB), .F(F)) sqrt_nn (.t_wide(nn_w), .t_exp(nn_we), .r_m(n_len_m), .r_exp(n_len_e));
    fp_frame_cross #(.WB(WB), .F(F)) nxe1 (.a_m(n_m), .a_e(n_e), .b_m(e1_m), .b_e(e1_e), .c_m(d_m), .c_e(d_e));
    fp_frame_unit #(.WB(WB), .F(F)) unit2 (
        .x_m(d_m), .x_e(d_e), .len_m(n_len_m), .len_e(n_len_e), .u_m(e2_m), .u_e(e2_e), .sat(sat2), .div_guard(guard2));

    // Bits 8 div_guard, 3 frame_fallback, 0 saturated.
    assign flags = {guard1 | guard2, 4'b0, parallel, 2'b0, sat1 | sat2};
endmodule
