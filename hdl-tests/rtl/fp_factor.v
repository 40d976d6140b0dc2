// pipeline::factor (steps 6-7): F = [rho D | B'] as one block of 8 (row-major, 4 columns):
// rho/|r_m| @(M-1) times D's columns and, with BUMP, g_i = |n_I| d_i/|r_m| @(M-2) (each
// word floored) times M e1, M e2: B'[:,0] = g1 M e1, B'[:,1] = g2 M e1 + g3 M e2 (a wide
// sum); every entry a term @T with its own exponent, normalised together. PIPE = 1: a
// register after each level (rho/|r_m| and |n_I| d_i; the aperture products and g_i; the
// bump products and sums; the terms aligned), every output factor_clocks(PIPE, BUMP) clocks
// after the inputs (mx_functions.vh); PIPE = 0: combinational.
module fp_factor #(parameter WB = 32, BUMP = 1, PIPE = 0) (
    /* verilator lint_off UNUSEDSIGNAL */  // PIPE = 0 reads no clock
    input             clk,
    /* verilator lint_on UNUSEDSIGNAL */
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
    localparam integer L = level_clocks(PIPE);
    // Level 0: rho/|r_m| and its exponent; the aperture's columns wait for it.
    wire [WB-1:0] rho_inv;
    wire [31:0] re;
    wire [4*WB-1:0] d_1;
    wire [31:0] d0_e_1, d1_e_1;
    fp_delay #(.W(WB+32+4*WB+64), .N(L)) level0 (.clk(clk),
        .d({narrow(pow2(mul(rho_m, inv), -M)), e_add(rho_e, inv_e), d1_m, d0_m, d1_e, d0_e}),
        .q({rho_inv, re, d_1, d1_e_1, d0_e_1}));
    wire [8*A-1:0] terms;
    wire [8*32-1:0] exps;
    genvar row, i;
    generate
        // Level 1: the aperture's terms, taken to the bump's (level 2).
        wire [4*A-1:0] rho_d;
        for (row = 0; row < 2; row = row + 1) begin : aperture
            assign rho_d[(2*row)*A +: A] = pow2(mul(rho_inv, d_1[row*WB +: WB]), -2);
            assign rho_d[(2*row+1)*A +: A] = pow2(mul(rho_inv, d_1[2*WB + row*WB +: WB]), -2);
        end
        wire [4*A-1:0] rho_d_t;
        wire [63:0] rho_d_e_t;
        fp_delay #(.W(4*A+64), .N(BUMP ? 2*L : L)) aperture_to_terms (.clk(clk),
            .d({rho_d, e_add(re, d1_e_1), e_add(re, d0_e_1)}), .q({rho_d_t, rho_d_e_t}));
        for (row = 0; row < 2; row = row + 1) begin : aperture_terms
            assign terms[(4*row)*A +: A] = rho_d_t[(2*row)*A +: A];
            assign terms[(4*row+1)*A +: A] = rho_d_t[(2*row+1)*A +: A];
            assign exps[(4*row)*32 +: 32] = rho_d_e_t[31:0];
            assign exps[(4*row+1)*32 +: 32] = rho_d_e_t[63:32];
        end
        if (BUMP) begin : bump
            // Level 0: |n_I| d_i; level 1: g_i = that / |r_m|; level 2: g_i M e_j and the sums.
            wire [3*WB-1:0] rn, rn_1, g, g_2;
            wire [WB-1:0] inv_1;
            for (i = 0; i < 3; i = i + 1) begin : gain
                assign rn[i*WB +: WB] = narrow(pow2(mul(n_len, rough_m[i*WB +: WB]), -M));
                assign g[i*WB +: WB] = narrow(pow2(mul(rn_1[i*WB +: WB], inv_1), -M));
            end
            fp_delay #(.W(4*WB), .N(L)) gain_level0 (.clk(clk), .d({rn, inv}), .q({rn_1, inv_1}));
            fp_delay #(.W(3*WB), .N(L)) gain_level1 (.clk(clk), .d(g), .q(g_2));
            wire [31:0] ge_2;
            wire [4*WB-1:0] me_2;
            wire [63:0] me_e_2;
            fp_delay #(.W(32+4*WB+64), .N(2*L)) to_products (.clk(clk), .d({e_add(rough_e, inv_e), me1_m, me0_m, me1_e, me0_e}),
                                                            .q({ge_2, me_2, me_e_2}));
            wire [4*A-1:0] products;
            wire [4*32-1:0] product_e;
            for (row = 0; row < 2; row = row + 1) begin : columns
                // Wide::product(g_i, M-2, me_j[row], M, g_e + e_j).
                wire [2*A-1:0] sum_a = {pow2(mul(g_2[2*WB +: WB], me_2[2*WB + row*WB +: WB]), -1),
                                        pow2(mul(g_2[WB +: WB], me_2[row*WB +: WB]), -1)};
                mx_sum #(.WB(WB), .N(2)) sum (.a(sum_a), .e({e_add(ge_2, me_e_2[63:32]), e_add(ge_2, me_e_2[31:0])}),
                                              .s(products[(2*row+1)*A +: A]), .s_e(product_e[(2*row+1)*32 +: 32]));
                assign products[(2*row)*A +: A] = pow2(mul(g_2[0 +: WB], me_2[row*WB +: WB]), -1);
                assign product_e[(2*row)*32 +: 32] = e_add(ge_2, me_e_2[31:0]);
            end
            wire [4*A-1:0] products_t;
            wire [4*32-1:0] product_e_t;
            fp_delay #(.W(4*A+4*32), .N(L)) bump_to_terms (.clk(clk), .d({products, product_e}),
                                                            .q({products_t, product_e_t}));
            for (row = 0; row < 2; row = row + 1) begin : bump_terms
                assign terms[(4*row+2)*A +: 2*A] = products_t[(2*row)*A +: 2*A];
                assign exps[(4*row+2)*32 +: 64] = product_e_t[(2*row)*32 +: 64];
            end
        end else begin : smooth
            for (row = 0; row < 2; row = row + 1) begin : columns
                assign {terms[(4*row+2)*A +: 2*A], exps[(4*row+2)*32 +: 64]} = 0;
            end
        end
    endgenerate
    // The last levels: the terms aligned (wide::common_exp), then normalised (wide::normalise).
    wire [8*A-1:0] aligned, aligned_n;
    wire [31:0] exp, exp_n;
    mx_align #(.WB(WB), .N(8)) align (.a(terms), .e(exps), .aligned(aligned), .exp(exp));
    fp_delay #(.W(8*A+32), .N(L)) to_normalise (.clk(clk), .d({aligned, exp}), .q({aligned_n, exp_n}));
    mx_normalise #(.WB(WB), .N(8), .FRAC(TF)) norm (.a(aligned_n), .e(exp_n), .m(f_m), .m_e(f_e));
endmodule
