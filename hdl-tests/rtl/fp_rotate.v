// pipeline::rotate: y = A x, component i the exact dot product of row i of A @M with x's
// mantissas, normalised together with x's exponent.
module fp_rotate #(parameter WB = 32) (
    input  [9*WB-1:0] a,  // row-major: a_ij at [(3*i+j)*WB +: WB]
    input  [3*WB-1:0] x_m,
    input  [31:0]     x_e,
    output [3*WB-1:0] y_m,
    output [31:0]     y_e
);
    `include "mx_functions.vh"
    mx_normalise #(.WB(WB), .N(3), .FRAC(2 * M)) norm (
        .a({dot3(a[6*WB +: 3*WB], x_m), dot3(a[3*WB +: 3*WB], x_m), dot3(a[0 +: 3*WB], x_m)}), .e(x_e), .m(y_m),
        .m_e(y_e));
endmodule
