// fp_covariance against covariance.hex: f | k flags (BUMP as the vectors' effect set).
module tb_covariance;
    parameter WB = 32, F = 16, BUMP = 1, NVEC = 1;
    parameter VECTORS = "covariance.hex";
    localparam NF = 14;
    `include "tb_common.vh"
    reg  [8*WB-1:0] f_m;
    reg  [31:0]     f_e;
    wire [3*WB-1:0] k_m;
    wire [31:0]     k_e;
    wire [8:0]      flags;
    fp_covariance #(.WB(WB), .F(F), .BUMP(BUMP)) dut (f_m, f_e, k_m, k_e, flags);
    integer j;
    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            f_m = {w(7), w(6), w(5), w(4), w(3), w(2), w(1), w(0)};
            f_e = e(8);
            #1;
            for (j = 0; j < 3; j = j + 1) check("k.m", 9 + j, {{(64 - WB){1'b0}}, k_m[j*WB +: WB]});
            check("k.e", 12, {32'b0, k_e});
            check("flags", 13, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
