// fp_assembly against assembly.hex: axes major0 major1 fs ma | probes_log2 lod step0 step1 flags.
module tb_assembly;
    parameter WB = 32, F = 16, NVEC = 1;
    parameter VECTORS = "assembly.hex";
    localparam NF = 12;
    `include "tb_common.vh"
    reg  [2*WB-1:0] axes_m;
    reg  [31:0]     axes_e;
    reg  [WB-1:0]   major0, major1;
    reg  [4:0]      fs, ma;
    wire [4:0]      probes_log2;
    wire [WB-1:0]   lod, step0, step1;
    wire [8:0]      flags;
    fp_assembly #(.WB(WB), .F(F)) dut (axes_m, axes_e, major0, major1, fs, ma, probes_log2, lod, step0, step1, flags);
    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            axes_m = {w(1), w(0)};
            axes_e = e(2);
            major0 = w(3);
            major1 = w(4);
            fs = word(5);
            ma = word(6);
            #1;
            check("probes_log2", 7, {59'b0, probes_log2});
            check("lod", 8, {{(64 - WB){1'b0}}, lod});
            check("step0", 9, {{(64 - WB){1'b0}}, step0});
            check("step1", 10, {{(64 - WB){1'b0}}, step1});
            check("flags", 11, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
