// fp_normal (normal::perturbed_normal) against normal.hex: n e1 e2 n_len b | n_mod flags.
module tb_normal;
    parameter WB = 32, F = 16, NVEC = 1;
    parameter VECTORS = "normal.hex";
    localparam NF = 22;
    `include "tb_common.vh"
    reg  [3*WB-1:0] n_m, e1_m, e2_m;
    reg  [2*WB-1:0] b_m;
    reg  [WB-1:0]   n_len_m;
    reg  [31:0]     n_e, e1_e, e2_e, n_len_e, b_e;
    wire [3*WB-1:0] n_mod_m;
    wire [31:0]     n_mod_e;
    wire [8:0]      flags;
    fp_normal #(.WB(WB), .F(F)) dut (n_m, n_e, e1_m, e1_e, e2_m, e2_e, n_len_m, n_len_e, b_m, b_e, n_mod_m, n_mod_e, flags);
    integer j;
    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            n_m = {w(2), w(1), w(0)};
            n_e = e(3);
            e1_m = {w(6), w(5), w(4)};
            e1_e = e(7);
            e2_m = {w(10), w(9), w(8)};
            e2_e = e(11);
            n_len_m = w(12);
            n_len_e = e(13);
            b_m = {w(15), w(14)};
            b_e = e(16);
            #1;
            for (j = 0; j < 3; j = j + 1) check("n_mod.m", 17 + j, {{(64 - WB){1'b0}}, n_mod_m[j*WB +: WB]});
            check("n_mod.e", 20, {32'b0, n_mod_e});
            check("flags", 21, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
