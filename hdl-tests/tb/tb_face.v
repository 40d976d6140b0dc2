// fp_face (cube::select_face) against face.hex: ray | face u v inv_major flags.
module tb_face;
    parameter WB = 32, F = 16, NVEC = 1;
    parameter VECTORS = "face.hex";
    localparam NF = 10;
    `include "tb_common.vh"
    reg  [3*WB-1:0] ray_m;
    reg  [31:0]     ray_e;
    wire [2:0]      face;
    wire [WB-1:0]   u, v, inv_major_m;
    wire [31:0]     inv_major_e;
    wire [8:0]      flags;
    fp_face #(.WB(WB), .F(F)) dut (ray_m, ray_e, face, u, v, inv_major_m, inv_major_e, flags);
    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            ray_m = {w(2), w(1), w(0)};
            ray_e = e(3);
            #1;
            check("face", 4, {61'b0, face});
            check("u", 5, {{(64 - WB){1'b0}}, u});
            check("v", 6, {{(64 - WB){1'b0}}, v});
            check("inv_major.m", 7, {{(64 - WB){1'b0}}, inv_major_m});
            check("inv_major.e", 8, {32'b0, inv_major_e});
            check("flags", 9, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
