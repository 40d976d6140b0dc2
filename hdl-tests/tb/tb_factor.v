// fp_factor against factor.hex: d0 d1 rho me0 me1 n_len rough | f flags (BUMP as the vectors'
// effect set: 1 with bump).
module tb_factor;
    parameter WB = 32, F = 16, BUMP = 1, NVEC = 1;
    parameter VECTORS = "factor.hex";
    localparam NF = 30;
    `include "tb_common.vh"
    reg  [2*WB-1:0] d0_m, d1_m, me0_m, me1_m;
    reg  [WB-1:0]   rho_m, n_len_m;
    reg  [3*WB-1:0] rough_m;
    reg  [31:0]     d0_e, d1_e, rho_e, me0_e, me1_e, n_len_e, rough_e;
    wire [8*WB-1:0] f_m;
    wire [31:0]     f_e;
    wire [8:0]      flags;
    fp_factor #(.WB(WB), .F(F), .BUMP(BUMP)) dut (d0_m, d0_e, d1_m, d1_e, rho_m, rho_e, me0_m, me0_e, me1_m, me1_e,
                                                  n_len_m, n_len_e, rough_m, rough_e, f_m, f_e, flags);
    integer j;
    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            d0_m = {w(1), w(0)};
            d0_e = e(2);
            d1_m = {w(4), w(3)};
            d1_e = e(5);
            rho_m = w(6);
            rho_e = e(7);
            me0_m = {w(9), w(8)};
            me0_e = e(10);
            me1_m = {w(12), w(11)};
            me1_e = e(13);
            n_len_m = w(14);
            n_len_e = e(15);
            rough_m = {w(18), w(17), w(16)};
            rough_e = e(19);
            #1;
            for (j = 0; j < 8; j = j + 1) check("f.m", 20 + j, {{(64 - WB){1'b0}}, f_m[j*WB +: WB]});
            check("f.e", 28, {32'b0, f_e});
            check("flags", 29, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
