// pipeline::perturbed_normal (step 2): n_mod = n_I + |n_I| (b1 e1 + b2 e2): |n_I| b @(M-1)
// (floor), the tangent part @T with b's exponent, n_I @T with exponent 0, the two groups
// added (pipeline::add_groups) and normalised.
module fp_normal #(parameter WB = 32) (
    input  [3*WB-1:0] n_m,
    input  [3*WB-1:0] e1,
    input  [3*WB-1:0] e2,
    input  [WB-1:0]   n_len,
    input  [2*WB-1:0] b_m,
    input  [31:0]     b_e,
    output [3*WB-1:0] n_mod_m,
    output [31:0]     n_mod_e
);
    `include "mx_functions.vh"
    wire [WB-1:0] nb0 = narrow(pow2(mul(n_len, b_m[0 +: WB]), -M)), nb1 = narrow(pow2(mul(n_len, b_m[WB +: WB]), -M));
    wire [3*A-1:0] base, tangent;
    genvar k;
    generate
        for (k = 0; k < 3; k = k + 1) begin : part
            assign base[k*A +: A] = pow2(mul(n_m[k*WB +: WB], int_word(1, M)), -3);
            assign tangent[k*A +: A] = pow2(mul(nb0, e1[k*WB +: WB]), -2)
                                       + pow2(mul(nb1, e2[k*WB +: WB]), -2);
        end
    endgenerate
    mx_add_groups #(.WB(WB), .N(3)) sum (.a(base), .ea(32'd0), .b(tangent), .eb(b_e), .m(n_mod_m), .m_e(n_mod_e));
endmodule
