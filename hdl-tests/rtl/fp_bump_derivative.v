// pipeline::bump_derivative (step 7, eq. 10-12): 2 v (n.w) - 2 (v.n) w - 2 n (v.w) for a
// frame vector w @M, exact @T, normalised with n's exponent.
module fp_bump_derivative #(parameter WB = 32) (
    input  [3*WB-1:0] v_m,
    input  [3*WB-1:0] n_m,
    input  [31:0]     n_e,
    input  [3*WB-1:0] w,
    input  [WB-1:0]   vn,
    output [3*WB-1:0] dr_m,
    output [31:0]     dr_e
);
    `include "mx_functions.vh"
    mx_normalise #(.WB(WB), .N(3), .FRAC(TF)) norm (.a(curl(v_m, n_m, w, vn)), .e(n_e), .m(dr_m), .m_e(dr_e));
endmodule
