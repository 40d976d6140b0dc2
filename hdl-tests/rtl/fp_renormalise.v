// pipeline::renormalised, one block: Block::normalised (each mantissa widened at the block
// exponent, then math::normalise). N = 3 for the stage's vectors (v, dv, n, dn, h, rough).
module fp_renormalise #(parameter WB = 32, F = 16, N = 3) (
    input  [N*WB-1:0] x_m,
    input  [31:0]     x_e,
    output [N*WB-1:0] y_m,
    output [31:0]     y_e,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    wire [N*W-1:0] terms;
    genvar i;
    generate
        for (i = 0; i < N; i = i + 1) begin : term
            assign terms[i*W +: W] = widen(x_m[i*WB +: WB]);
        end
    endgenerate
    bfp_normalise #(.N(N), .WB(WB), .F(F)) norm (.wide(terms), .exps({N{x_e}}), .m(y_m), .e(y_e));
    assign flags = 9'b0;  // normalise never saturates
endmodule
