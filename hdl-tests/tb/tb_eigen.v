// Testbench of fp_eigen against eigen.hex (fields: k, det, then l1sq, l2sq, major0, major1,
// axes, flags).
module tb_eigen;
    parameter WB = 32, F = 16, T = 10, NVEC = 1, VECTORS = "eigen.hex";
    localparam NF = 16;
    `include "tb_common.vh"

    reg  [3*WB-1:0] k_m;
    reg  [31:0]     k_e, det_e;
    reg  [WB-1:0]   det_m;
    wire [WB-1:0]   l1sq_m, l2sq_m, major0, major1;
    wire [31:0]     l1sq_e, l2sq_e, axes_e;
    wire [2*WB-1:0] axes_m;
    wire [8:0]      flags;
    fp_eigen #(.WB(WB), .F(F), .T(T)) dut (
        k_m, k_e, det_m, det_e, l1sq_m, l1sq_e, l2sq_m, l2sq_e, major0, major1, axes_m, axes_e, flags);

    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            k_m = {w(2), w(1), w(0)};
            k_e = e(3);
            det_m = w(4);
            det_e = e(5);
            #1;
            check("l1sq.m", 6, {{(64 - WB){1'b0}}, l1sq_m});
            check("l1sq.e", 7, {32'b0, l1sq_e});
            check("l2sq.m", 8, {{(64 - WB){1'b0}}, l2sq_m});
            check("l2sq.e", 9, {32'b0, l2sq_e});
            check("major0", 10, {{(64 - WB){1'b0}}, major0});
            check("major1", 11, {{(64 - WB){1'b0}}, major1});
            check("axes.m0", 12, {{(64 - WB){1'b0}}, axes_m[0 +: WB]});
            check("axes.m1", 13, {{(64 - WB){1'b0}}, axes_m[WB +: WB]});
            check("axes.e", 14, {32'b0, axes_e});
            check("flags", 15, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
