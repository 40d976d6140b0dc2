// fp_frame (frame::local_frame) against frame.hex: n h | e1 e2 n_len flags.
module tb_frame;
    parameter WB = 32, F = 16, NVEC = 1;
    parameter VECTORS = "frame.hex";
    localparam NF = 19;
    `include "tb_common.vh"
    reg  [3*WB-1:0] n_m, h_m;
    reg  [31:0]     n_e, h_e;
    wire [3*WB-1:0] e1_m, e2_m;
    wire [WB-1:0]   n_len_m;
    wire [31:0]     e1_e, e2_e, n_len_e;
    wire [8:0]      flags;
    fp_frame #(.WB(WB), .F(F)) dut (n_m, n_e, h_m, h_e, e1_m, e1_e, e2_m, e2_e, n_len_m, n_len_e, flags);
    integer j;
    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            n_m = {w(2), w(1), w(0)};
            n_e = e(3);
            h_m = {w(6), w(5), w(4)};
            h_e = e(7);
            #1;
            for (j = 0; j < 3; j = j + 1) begin
                check("e1.m", 8 + j, {{(64 - WB){1'b0}}, e1_m[j*WB +: WB]});
                check("e2.m", 12 + j, {{(64 - WB){1'b0}}, e2_m[j*WB +: WB]});
            end
            check("e1.e", 11, {32'b0, e1_e});
            check("e2.e", 15, {32'b0, e2_e});
            check("n_len.m", 16, {{(64 - WB){1'b0}}, n_len_m});
            check("n_len.e", 17, {32'b0, n_len_e});
            check("flags", 18, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
