// pipeline::derivative (step 4, eq. 5, 8, 9): the aperture part (n.n) v_x - 2 n (n.v_x)
// with exponent 2 e_n + e_dv and, with CURVATURE, 2 v (n.n_x) - 2 (v.n) n_x - 2 n (v.n_x)
// with exponent e_n + e_dn, each exact @T from dot products @(M-2), the two added
// (pipeline::add_groups) and normalised.
module fp_derivative #(parameter WB = 32, CURVATURE = 1) (
    input  [3*WB-1:0] v_m,
    input  [3*WB-1:0] dv_m,
    input  [31:0]     dv_e,
    input  [3*WB-1:0] n_m,
    input  [31:0]     n_e,
    input  [3*WB-1:0] dn_m,
    input  [31:0]     dn_e,
    input  [WB-1:0]   nn,
    input  [WB-1:0]   vn,
    output [3*WB-1:0] dr_m,
    output [31:0]     dr_e
);
    `include "mx_functions.vh"
    wire [3*A-1:0] aperture = mirror(dv_m, nn, n_m, dot_word(n_m, dv_m));
    wire [31:0] ea = e_add(n_e << 1, dv_e);
    generate
        if (CURVATURE) begin : curved
            mx_add_groups #(.WB(WB), .N(3)) sum (.a(aperture), .ea(ea), .b(curl(v_m, n_m, dn_m, vn)),
                                                 .eb(e_add(n_e, dn_e)), .m(dr_m), .m_e(dr_e));
        end else begin : flat
            mx_normalise #(.WB(WB), .N(3), .FRAC(TF)) norm (.a(aperture), .e(ea), .m(dr_m), .m_e(dr_e));
        end
    endgenerate
endmodule
