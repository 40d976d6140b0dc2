// pipeline::reflect (step 3, eq. 4): v_r = v (n.n) - 2 n (v.n), the dot products as words
// @(M-2) (floor), the terms exact @T, normalised with exponent 2 e_n; backfacing when
// v.n >= 0.
module fp_reflect #(parameter WB = 32) (
    input  [3*WB-1:0] v_m,
    input  [3*WB-1:0] n_m,
    input  [31:0]     n_e,
    output [3*WB-1:0] ray_m,
    output [31:0]     ray_e,
    output [WB-1:0]   nn,
    output [WB-1:0]   vn,
    output [8:0]      flags
);
    `include "mx_functions.vh"
    assign nn = dot_word(n_m, n_m);
    assign vn = dot_word(v_m, n_m);
    mx_normalise #(.WB(WB), .N(3), .FRAC(TF)) ray (.a(mirror(v_m, nn, n_m, vn)), .e(e_add(n_e, n_e)), .m(ray_m),
                                                   .m_e(ray_e));
    assign flags = {6'b0, !vn[WB-1], 2'b0};  // backfacing
endmodule
