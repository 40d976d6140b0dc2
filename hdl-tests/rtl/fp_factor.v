// pipeline::factor (steps 6-7): F = [rho D | B'] as one block of 8 (row-major, 4 columns):
// rho/|r_m| @(M-1) times D's columns and, with BUMP, g_i = |n_I| d_i/|r_m| @(M-2) (each
// word floored) times M e1, M e2: B'[:,0] = g1 M e1, B'[:,1] = g2 M e1 + g3 M e2 (a wide
// sum); every entry a term @T with its own exponent, normalised together.
module fp_factor #(parameter WB = 32, BUMP = 1) (
    input  [WB-1:0]   inv,
    input  [31:0]     inv_e,
    input  [2*WB-1:0] d0_m,
    input  [31:0]     d0_e,
    input  [2*WB-1:0] d1_m,
    input  [31:0]     d1_e,
    input  [WB-1:0]   rho_m,
    input  [31:0]     rho_e,
    input  [2*WB-1:0] me0_m,
    input  [31:0]     me0_e,
    input  [2*WB-1:0] me1_m,
    input  [31:0]     me1_e,
    input  [3*WB-1:0] rough_m,
    input  [31:0]     rough_e,
    input  [WB-1:0]   n_len,
    output [8*WB-1:0] f_m,
    output [31:0]     f_e
);
    `include "mx_functions.vh"
    wire [WB-1:0] rho_inv = narrow(pow2(mul(rho_m, inv), -M));
    wire [31:0] re = e_add(rho_e, inv_e);
    wire [8*A-1:0] terms;
    wire [8*32-1:0] exps;
    genvar row, i;
    generate
        for (row = 0; row < 2; row = row + 1) begin : aperture
            assign terms[(4*row)*A +: A] = pow2(mul(rho_inv, d0_m[row*WB +: WB]), -2);
            assign terms[(4*row+1)*A +: A] = pow2(mul(rho_inv, d1_m[row*WB +: WB]), -2);
            assign exps[(4*row)*32 +: 32] = e_add(re, d0_e);
            assign exps[(4*row+1)*32 +: 32] = e_add(re, d1_e);
        end
        if (BUMP) begin : bump
            wire [3*WB-1:0] g;
            for (i = 0; i < 3; i = i + 1) begin : gain
                wire [WB-1:0] rn = narrow(pow2(mul(n_len, rough_m[i*WB +: WB]), -M));
                assign g[i*WB +: WB] = narrow(pow2(mul(rn, inv), -M));
            end
            wire [31:0] ge = e_add(rough_e, inv_e);
            for (row = 0; row < 2; row = row + 1) begin : columns
                // Wide::product(g_i, M-2, me_j[row], M, g_e + e_j).
                wire [2*A-1:0] sum_a = {pow2(mul(g[2*WB +: WB], me1_m[row*WB +: WB]), -1),
                                        pow2(mul(g[WB +: WB], me0_m[row*WB +: WB]), -1)};
                mx_sum #(.WB(WB), .N(2)) sum (.a(sum_a), .e({e_add(ge, me1_e), e_add(ge, me0_e)}),
                                              .s(terms[(4*row+3)*A +: A]), .s_e(exps[(4*row+3)*32 +: 32]));
                assign terms[(4*row+2)*A +: A] = pow2(mul(g[0 +: WB], me0_m[row*WB +: WB]), -1);
                assign exps[(4*row+2)*32 +: 32] = e_add(ge, me0_e);
            end
        end else begin : smooth
            for (row = 0; row < 2; row = row + 1) begin : columns
                assign {terms[(4*row+2)*A +: 2*A], exps[(4*row+2)*32 +: 64]} = 0;
            end
        end
    endgenerate
    mx_block_of #(.WB(WB), .N(8)) norm (.a(terms), .e(exps), .m(f_m), .m_e(f_e));
endmodule
