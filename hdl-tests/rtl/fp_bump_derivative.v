// reflect::bump_derivative (eq. 10-12): with n_w = real(n . w) and v_w = real(v . w),
// component k = sum(2 v_k n_w, -2 v_dot_n w_k, -2 n_k v_w), the three normalised together.
// Raises nothing (no sum or normalise saturates).
module fp_bump_derivative #(parameter WB = 32, F = 16) (
    input  [3*WB-1:0] v_m,
    input  [31:0]     v_e,
    input  [3*WB-1:0] n_m,
    input  [31:0]     n_e,
    input  [3*WB-1:0] w_m,
    input  [31:0]     w_e,
    input  [WB-1:0]   v_dot_n_m,
    input  [31:0]     v_dot_n_e,
    output [3*WB-1:0] dr_m,
    output [31:0]     dr_e,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    wire [31:0] nw_e, vw_e;
    wire [WB-1:0] nw_m, vw_m;
    bfp_real_dot #(.N(3), .WB(WB), .F(F)) real_nw (.a_m(n_m), .a_e(n_e), .b_m(w_m), .b_e(w_e), .m(nw_m), .e(nw_e));
    bfp_real_dot #(.N(3), .WB(WB), .F(F)) real_vw (.a_m(v_m), .a_e(v_e), .b_m(w_m), .b_e(w_e), .m(vw_m), .e(vw_e));

    wire [3*W-1:0] terms;
    wire [3*32-1:0] term_e;
    genvar k;
    generate
        for (k = 0; k < 3; k = k + 1) begin : component
            bfp_sum #(.N(3), .WB(WB), .F(F)) sum (
                .wide({wide_neg(product(n_m[k*WB +: WB], vw_m)),
                       wide_neg(product(v_dot_n_m, w_m[k*WB +: WB])),
                       product(v_m[k*WB +: WB], nw_m)}),
                .exps({exp_add(exp_add(n_e, vw_e), 1),
                       exp_add(exp_add(v_dot_n_e, w_e), 1),
                       exp_add(exp_add(v_e, nw_e), 1)}),
                .s_wide(terms[k*W +: W]), .s_exp(term_e[k*32 +: 32]));
        end
    endgenerate
    bfp_normalise #(.N(3), .WB(WB), .F(F)) dr (.wide(terms), .exps(term_e), .m(dr_m), .e(dr_e));
    assign flags = 9'b0;
endmodule
