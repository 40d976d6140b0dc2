// reflect::rotate: y = A x, component i the exact dot product of the plain row i of A
// (exponent 0) with x, the three normalised together. Raises nothing.
module fp_rotate #(parameter WB = 32, F = 16) (
    input  [WB-1:0]   a00, a01, a02,
    input  [WB-1:0]   a10, a11, a12,
    input  [WB-1:0]   a20, a21, a22,
    input  [3*WB-1:0] x_m,
    input  [31:0]     x_e,
    output [3*WB-1:0] y_m,
    output [31:0]     y_e,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    wire [9*WB-1:0] a = {a22, a21, a20, a12, a11, a10, a02, a01, a00};  // row i at [3*i*WB +: 3*WB]
    wire [3*W-1:0] terms;
    wire [3*32-1:0] term_e;
    genvar i;
    generate
        for (i = 0; i < 3; i = i + 1) begin : row
            bfp_dot #(.N(3), .WB(WB), .F(F)) dot (.a_m(a[3*i*WB +: 3*WB]), .a_e(32'd0), .b_m(x_m), .b_e(x_e),
                                                  .wide(terms[i*W +: W]), .exp(term_e[i*32 +: 32]));
        end
    endgenerate
    bfp_normalise #(.N(3), .WB(WB), .F(F)) norm (.wide(terms), .exps(term_e), .m(y_m), .e(y_e));
    assign flags = 9'b0;
endmodule
