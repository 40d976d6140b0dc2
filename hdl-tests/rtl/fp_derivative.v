// reflect::reflected_derivative (eq. 5, 8, 9): with n_dv = real(n . dv), component k is
// sum(n_dot_n dv_k, -2 n_k n_dv) (aperture) and, when CURVATURE, with n_dn = real(n . dn)
// and v_dn = real(v . dn), the one five-term sum of those and 2 v_k n_dn, -2 v_dot_n dn_k,
// -2 n_k v_dn; the three normalised together. Raises nothing (no sum or normalise saturates).
module fp_derivative #(parameter WB = 32, F = 16, CURVATURE = 0) (
    input  [3*WB-1:0] v_m,
    input  [31:0]     v_e,
    input  [3*WB-1:0] dv_m,
    input  [31:0]     dv_e,
    input  [3*WB-1:0] n_m,
    input  [31:0]     n_e,
    input  [3*WB-1:0] dn_m,
    input  [31:0]     dn_e,
    input  [WB-1:0]   n_dot_n_m,
    input  [31:0]     n_dot_n_e,
    input  [WB-1:0]   v_dot_n_m,
    input  [31:0]     v_dot_n_e,
    output [3*WB-1:0] dr_m,
    output [31:0]     dr_e,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    wire [31:0] ndv_e;
    wire [WB-1:0] ndv_m;
    bfp_real_dot #(.N(3), .WB(WB), .F(F)) real_ndv (.a_m(n_m), .a_e(n_e), .b_m(dv_m), .b_e(dv_e), .m(ndv_m), .e(ndv_e));

    wire [3*W-1:0] terms;
    wire [3*32-1:0] term_e;
    genvar k;
    generate
        if (CURVATURE != 0) begin : curved
            wire [31:0] ndn_e, vdn_e;
            wire [WB-1:0] ndn_m, vdn_m;
            bfp_real_dot #(.N(3), .WB(WB), .F(F)) real_ndn (.a_m(n_m), .a_e(n_e), .b_m(dn_m), .b_e(dn_e), .m(ndn_m), .e(ndn_e));
            bfp_real_dot #(.N(3), .WB(WB), .F(F)) real_vdn (.a_m(v_m), .a_e(v_e), .b_m(dn_m), .b_e(dn_e), .m(vdn_m), .e(vdn_e));
            for (k = 0; k < 3; k = k + 1) begin : component
                bfp_sum #(.N(5), .WB(WB), .F(F)) sum (
                    .wide({wide_neg(product(n_m[k*WB +: WB], vdn_m)),
                           wide_neg(product(v_dot_n_m, dn_m[k*WB +: WB])),
                           product(v_m[k*WB +: WB], ndn_m),
                           wide_neg(product(n_m[k*WB +: WB], ndv_m)),
                           product(n_dot_n_m, dv_m[k*WB +: WB])}),
                    .exps({exp_add(exp_add(n_e, vdn_e), 1),
                           exp_add(exp_add(v_dot_n_e, dn_e), 1),
                           exp_add(exp_add(v_e, ndn_e), 1),
                           exp_add(exp_add(n_e, ndv_e), 1),
                           exp_add(n_dot_n_e, dv_e)}),
                    .s_wide(terms[k*W +: W]), .s_exp(term_e[k*32 +: 32]));
            end
        end else begin : aperture
            // v, dn and v_dot_n enter only the curvature terms.
            wire unused_ok = &{1'b0, v_m, v_e, dn_m, dn_e, v_dot_n_m, v_dot_n_e};
            for (k = 0; k < 3; k = k + 1) begin : component
                bfp_sum #(.N(2), .WB(WB), .F(F)) sum (
                    .wide({wide_neg(product(n_m[k*WB +: WB], ndv_m)), product(n_dot_n_m, dv_m[k*WB +: WB])}),
                    .exps({exp_add(exp_add(n_e, ndv_e), 1), exp_add(n_dot_n_e, dv_e)}),
                    .s_wide(terms[k*W +: W]), .s_exp(term_e[k*32 +: 32]));
            end
        end
    endgenerate
    bfp_normalise #(.N(3), .WB(WB), .F(F)) dr (.wide(terms), .exps(term_e), .m(dr_m), .e(dr_e));
    assign flags = 9'b0;
endmodule
