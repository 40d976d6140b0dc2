// pipeline::transform: y = P x for P from fp_jacobian (words @(M-1)), each row the exact dot
// product with x's mantissas @(2M-1), normalised together with x's exponent.
module fp_transform #(parameter WB = 32) (
    input  [6*WB-1:0] p,  // row-major: row u at [0 +: 3*WB], row v at [3*WB +: 3*WB]
    input  [3*WB-1:0] x_m,
    input  [31:0]     x_e,
    output [2*WB-1:0] y_m,
    output [31:0]     y_e
);
    `include "mx_functions.vh"
    mx_normalise #(.WB(WB), .N(2), .FRAC(2 * M - 1)) norm (.a({dot3(p[3*WB +: 3*WB], x_m), dot3(p[0 +: 3*WB], x_m)}),
                                                           .e(x_e), .m(y_m), .m_e(y_e));
endmodule
