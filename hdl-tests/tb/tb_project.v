// fp_project (cube::face_jacobian then cube::project) against project.hex:
// face u v inv_major x | y flags.
module tb_project;
    parameter WB = 32, F = 16, NVEC = 1;
    parameter VECTORS = "project.hex";
    localparam NF = 13;
    `include "tb_common.vh"
    reg  [2:0]      face;
    reg  [WB-1:0]   u, v, inv_major_m;
    reg  [31:0]     inv_major_e, x_e;
    reg  [3*WB-1:0] x_m;
    wire [2*WB-1:0] y_m;
    wire [31:0]     y_e;
    wire [8:0]      flags;
    fp_project #(.WB(WB), .F(F)) dut (face, u, v, inv_major_m, inv_major_e, x_m, x_e, y_m, y_e, flags);
    integer j;
    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            face = word(0);
            u = w(1);
            v = w(2);
            inv_major_m = w(3);
            inv_major_e = e(4);
            x_m = {w(7), w(6), w(5)};
            x_e = e(8);
            #1;
            for (j = 0; j < 2; j = j + 1) check("y.m", 9 + j, {{(64 - WB){1'b0}}, y_m[j*WB +: WB]});
            check("y.e", 11, {32'b0, y_e});
            check("flags", 12, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
