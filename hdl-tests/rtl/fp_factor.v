// covariance::footprint_factor (core/src/covariance.rs), with BUMP the rough product of
// pipeline::trace before it: rough' = normalise(|n_I| (d1, d2, d3)), then per row r
// F[r] = (rho d0[r], rho d1[r], d1' me0[r], sum(d2' me0[r], d3' me1[r])), the eight
// normalised together. Without BUMP the last two columns are zero and me0, me1, n_len,
// rough are ignored. Nothing here saturates: the flags are zero.
module fp_factor #(parameter WB = 32, F = 16, BUMP = 1) (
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
    input  [WB-1:0]   n_len_m,
    input  [31:0]     n_len_e,
    input  [3*WB-1:0] rough_m,
    input  [31:0]     rough_e,
    output [8*WB-1:0] f_m,
    output [31:0]     f_e,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"

    wire [8*W-1:0]  terms;  // F's entries row-major: (r, c) at index 4r + c
    wire [8*32-1:0] term_e;
    genvar r;
    generate
        for (r = 0; r < 2; r = r + 1) begin : row
            assign terms[(4*r)*W +: W] = product(rho_m, d0_m[r*WB +: WB]);
            assign terms[(4*r+1)*W +: W] = product(rho_m, d1_m[r*WB +: WB]);
            assign term_e[(4*r)*32 +: 32] = exp_add(rho_e, d0_e);
            assign term_e[(4*r+1)*32 +: 32] = exp_add(rho_e, d1_e);
        end
        if (BUMP != 0) begin : bump
            wire [3*WB-1:0] d_m;  // rough' = (d1', d2', d3')
            wire [31:0]     d_e;
            wire [31:0]     prod_e = exp_add(n_len_e, rough_e);
            bfp_normalise #(.N(3), .WB(WB), .F(F)) rough_norm (
                .wide({product(n_len_m, rough_m[2*WB +: WB]), product(n_len_m, rough_m[WB +: WB]),
                       product(n_len_m, rough_m[0 +: WB])}),
                .exps({3{prod_e}}), .m(d_m), .e(d_e));
            for (r = 0; r < 2; r = r + 1) begin : row
                assign terms[(4*r+2)*W +: W] = product(d_m[0 +: WB], me0_m[r*WB +: WB]);
                assign term_e[(4*r+2)*32 +: 32] = exp_add(d_e, me0_e);
                bfp_sum #(.N(2), .WB(WB), .F(F)) sum (
                    .wide({product(d_m[2*WB +: WB], me1_m[r*WB +: WB]), product(d_m[WB +: WB], me0_m[r*WB +: WB])}),
                    .exps({exp_add(d_e, me1_e), exp_add(d_e, me0_e)}),
                    .s_wide(terms[(4*r+3)*W +: W]), .s_exp(term_e[(4*r+3)*32 +: 32]));
            end
        end else begin : no_bump
            // The bump inputs are ignored (Verilator's lint skips *unused* names).
            wire unused_bump = &{1'b0, me0_m, me0_e, me1_m, me1_e, n_len_m, n_len_e, rough_m, rough_e};
            for (r = 0; r < 2; r = r + 1) begin : row
                assign {terms[(4*r+2)*W +: 2*W], term_e[(4*r+2)*32 +: 64]} = 0;
            end
        end
    endgenerate
    bfp_normalise #(.N(8), .WB(WB), .F(F)) factor (.wide(terms), .exps(term_e), .m(f_m), .e(f_e));
    assign flags = 9'b0;
endmodule
