// fp_renormalise against renormalise.hex: x.m0..2 x.e | y.m0..2 y.e flags.
module tb_renormalise;
    parameter WB = 32, F = 16, NVEC = 1;
    parameter VECTORS = "renormalise.hex";
    localparam NF = 9;
    `include "tb_common.vh"
    reg [3*WB-1:0] x_m;
    reg [31:0] x_e;
    wire [3*WB-1:0] y_m;
    wire [31:0] y_e;
    wire [8:0] flags;
    fp_renormalise #(.WB(WB), .F(F)) dut (.x_m(x_m), .x_e(x_e), .y_m(y_m), .y_e(y_e), .flags(flags));
    integer j;
    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            x_m = {w(2), w(1), w(0)};
            x_e = e(3);
            #1;
            for (j = 0; j < 3; j = j + 1) check("y.m", 4 + j, {{(64 - WB){1'b0}}, y_m[j*WB +: WB]});
            check("y.e", 7, {32'b0, y_e});
            check("flags", 8, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
