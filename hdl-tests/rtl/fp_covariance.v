// covariance::k12, covariance::k3 and covariance::covariance (core/src/covariance.rs); without
// BUMP, pipeline::trace's normalise(k12). Columns j of F are (u_j, v_j) = (f_j, f_{4+j}); K12
// takes columns 0, 1 and K3 columns 2, 3, each entry (a, b, c) the exact sum of the two
// columns' products (u u, u v, v v) at exponent 2e; K = normalise(K12 + K3, entrywise sums).
// Nothing here saturates: the flags are zero.
module fp_covariance #(parameter WB = 32, F = 16, BUMP = 1) (
    input  [8*WB-1:0] f_m,
    input  [31:0]     f_e,
    output [3*WB-1:0] k_m,
    output [31:0]     k_e,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    localparam PARTS = (BUMP != 0) ? 2 : 1;  // K12, and K3 with bump
    `include "bfp_functions.vh"

    wire [31:0] e2 = exp_add(f_e, f_e);
    wire [PARTS*3*W-1:0]  part;    // entry i of part p at index 3p + i
    wire [PARTS*3*32-1:0] part_e;
    wire [3*W-1:0]        terms;
    wire [3*32-1:0]       term_e;
    genvar p, i;
    generate
        for (p = 0; p < PARTS; p = p + 1) begin : outer
            for (i = 0; i < 3; i = i + 1) begin : entry
                // a = u u, b = u v, c = v v: the first factor is v for c, the second v for b, c.
                localparam X = (i == 2) ? 4 : 0;
                localparam Y = (i == 0) ? 0 : 4;
                bfp_sum #(.N(2), .WB(WB), .F(F)) sum (
                    .wide({product(f_m[(X+2*p+1)*WB +: WB], f_m[(Y+2*p+1)*WB +: WB]),
                           product(f_m[(X+2*p)*WB +: WB], f_m[(Y+2*p)*WB +: WB])}),
                    .exps({e2, e2}), .s_wide(part[(3*p+i)*W +: W]), .s_exp(part_e[(3*p+i)*32 +: 32]));
            end
        end
        if (BUMP != 0) begin : k12_k3
            for (i = 0; i < 3; i = i + 1) begin : entry
                bfp_sum #(.N(2), .WB(WB), .F(F)) sum (
                    .wide({part[(3+i)*W +: W], part[i*W +: W]}), .exps({part_e[(3+i)*32 +: 32], part_e[i*32 +: 32]}),
                    .s_wide(terms[i*W +: W]), .s_exp(term_e[i*32 +: 32]));
            end
        end else begin : k12
            assign {terms, term_e} = {part, part_e};
            // K3's columns are ignored (Verilator's lint skips *unused* names).
            wire unused_k3 = &{1'b0, f_m[2*WB +: 2*WB], f_m[6*WB +: 2*WB]};
        end
    endgenerate
    bfp_normalise #(.N(3), .WB(WB), .F(F)) k_norm (.wide(terms), .exps(term_e), .m(k_m), .e(k_e));
    assign flags = 9'b0;
endmodule
