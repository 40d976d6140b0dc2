// Step 2, the perturbed normal: normal::perturbed_normal (core/src/normal.rs). Combinational.
// nb = normalise(|n_I| b), then component k = normalise(sum([n_k, nb_0 e1_k, nb_1 e2_k])).
// Only `saturated` could be raised, and neither exact sums nor normalise saturate: flags = 0.
module fp_normal #(parameter WB = 32, F = 16) (
    input  [3*WB-1:0] n_m,
    input  [31:0]     n_e,
    input  [3*WB-1:0] e1_m,
    input  [31:0]     e1_e,
    input  [3*WB-1:0] e2_m,
    input  [31:0]     e2_e,
    input  [WB-1:0]   n_len_m,
    input  [31:0]     n_len_e,
    input  [2*WB-1:0] b_m,
    input  [31:0]     b_e,
    output [3*WB-1:0] n_mod_m,
    output [31:0]     n_mod_e,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    wire [2*WB-1:0] nb_m;
    wire [31:0] nb_e;
    wire [31:0] pe = exp_add(n_len_e, b_e);
    bfp_normalise #(.N(2), .WB(WB), .F(F)) norm_nb (
        .wide({product(n_len_m, b_m[WB +: WB]), product(n_len_m, b_m[0 +: WB])}), .exps({pe, pe}), .m(nb_m), .e(nb_e));

    wire [3*W-1:0] t_wide;
    wire [3*32-1:0] t_exp;
    genvar g;
    generate
        for (g = 0; g < 3; g = g + 1) begin : g_sum
            bfp_sum #(.N(3), .WB(WB), .F(F)) sum (
                .wide({product(nb_m[WB +: WB], e2_m[g*WB +: WB]), product(nb_m[0 +: WB], e1_m[g*WB +: WB]), widen(n_m[g*WB +: WB])}),
                .exps({exp_add(nb_e, e2_e), exp_add(nb_e, e1_e), n_e}), .s_wide(t_wide[g*W +: W]), .s_exp(t_exp[g*32 +: 32]));
        end
    endgenerate
    bfp_normalise #(.N(3), .WB(WB), .F(F)) norm_n (.wide(t_wide), .exps(t_exp), .m(n_mod_m), .e(n_mod_e));
    assign flags = 9'b0;
endmodule
