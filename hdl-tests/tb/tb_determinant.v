// fp_determinant against determinant.hex: f | det flags.
module tb_determinant;
    parameter WB = 32, F = 16, NVEC = 1;
    parameter VECTORS = "determinant.hex";
    localparam NF = 12;
    `include "tb_common.vh"
    reg  [8*WB-1:0] f_m;
    reg  [31:0]     f_e;
    wire [WB-1:0]   det_m;
    wire [31:0]     det_e;
    wire [8:0]      flags;
    fp_determinant #(.WB(WB), .F(F)) dut (f_m, f_e, det_m, det_e, flags);

    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            f_m = {w(7), w(6), w(5), w(4), w(3), w(2), w(1), w(0)};
            f_e = e(8);
            #1;
            check("det.m", 9, {{(64 - WB){1'b0}}, det_m});
            check("det.e", 10, {32'b0, det_e});
            check("flags", 11, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
