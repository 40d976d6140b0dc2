// covariance::determinant (core/src/covariance.rs): det K = sum of F's six squared 2x2 minors
// u_i v_j - u_j v_i (i < j, in the core's order 01 02 03 12 13 23; u_j = f_j, v_j = f_{4+j}),
// the minors exact, normalised together, then dotted with themselves and normalised.
// Nothing here saturates: the flags are zero.
module fp_determinant #(parameter WB = 32, F = 16) (
    input  [8*WB-1:0] f_m,
    input  [31:0]     f_e,
    output [WB-1:0]   det_m,
    output [31:0]     det_e,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"

    wire [31:0]     e2 = exp_add(f_e, f_e);
    wire [6*W-1:0]  minor;
    wire [6*32-1:0] minor_e;
    genvar n;
    generate
        for (n = 0; n < 6; n = n + 1) begin : minors
            localparam I = (n < 3) ? 0 : (n < 5) ? 1 : 2;
            localparam J = (n < 3) ? n + 1 : (n < 5) ? n - 1 : 3;
            bfp_sum #(.N(2), .WB(WB), .F(F)) sum (
                .wide({wide_neg(product(f_m[J*WB +: WB], f_m[(4+I)*WB +: WB])),
                       product(f_m[I*WB +: WB], f_m[(4+J)*WB +: WB])}),
                .exps({e2, e2}), .s_wide(minor[n*W +: W]), .s_exp(minor_e[n*32 +: 32]));
        end
    endgenerate
    wire [6*WB-1:0] mn_m;
    wire [31:0]     mn_e;
    bfp_normalise #(.N(6), .WB(WB), .F(F)) minors_norm (.wide(minor), .exps(minor_e), .m(mn_m), .e(mn_e));
    bfp_real_dot #(.N(6), .WB(WB), .F(F)) det (.a_m(mn_m), .a_e(mn_e), .b_m(mn_m), .b_e(mn_e), .m(det_m), .e(det_e));
    assign flags = 9'b0;
endmodule
