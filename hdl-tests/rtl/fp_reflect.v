// reflect::reflect (eq. 4): n_dot_n = real(n . n), v_dot_n = real(v . n), component k of the
// ray = sum(v_k n_dot_n, -2 n_k v_dot_n), the three normalised together. Flags: backfacing
// when v_dot_n >= 0, degenerate when the ray is zero (no sum or normalise saturates).
module fp_reflect #(parameter WB = 32, F = 16) (
    input  [3*WB-1:0] v_m,
    input  [31:0]     v_e,
    input  [3*WB-1:0] n_m,
    input  [31:0]     n_e,
    output [3*WB-1:0] ray_m,
    output [31:0]     ray_e,
    output [WB-1:0]   n_dot_n_m,
    output [31:0]     n_dot_n_e,
    output [WB-1:0]   v_dot_n_m,
    output [31:0]     v_dot_n_e,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    bfp_real_dot #(.N(3), .WB(WB), .F(F)) real_nn (.a_m(n_m), .a_e(n_e), .b_m(n_m), .b_e(n_e), .m(n_dot_n_m), .e(n_dot_n_e));
    bfp_real_dot #(.N(3), .WB(WB), .F(F)) real_vn (.a_m(v_m), .a_e(v_e), .b_m(n_m), .b_e(n_e), .m(v_dot_n_m), .e(v_dot_n_e));

    wire [3*W-1:0] terms;
    wire [3*32-1:0] term_e;
    genvar k;
    generate
        for (k = 0; k < 3; k = k + 1) begin : component
            bfp_sum #(.N(2), .WB(WB), .F(F)) sum (
                .wide({wide_neg(product(n_m[k*WB +: WB], v_dot_n_m)), product(v_m[k*WB +: WB], n_dot_n_m)}),
                .exps({exp_add(exp_add(n_e, v_dot_n_e), 1), exp_add(v_e, n_dot_n_e)}),
                .s_wide(terms[k*W +: W]), .s_exp(term_e[k*32 +: 32]));
        end
    endgenerate
    bfp_normalise #(.N(3), .WB(WB), .F(F)) ray (.wide(terms), .exps(term_e), .m(ray_m), .e(ray_e));

    assign flags = {6'b0, !v_dot_n_m[WB-1], ray_m == 0, 1'b0};
endmodule
