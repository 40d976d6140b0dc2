// fp_derivative against derivative.hex: v dv n dn n_dot_n v_dot_n | dr flags. CURVATURE as
// the vectors' effect set (manifest "effects").
module tb_derivative;
    parameter WB = 32, F = 16, NVEC = 1, CURVATURE = 1;
    parameter VECTORS = "derivative.hex";
    localparam NF = 25;
    `include "tb_common.vh"
    reg [3*WB-1:0] v_m, dv_m, n_m, dn_m;
    reg [WB-1:0] nn_m, vn_m;
    reg [31:0] v_e, dv_e, n_e, dn_e, nn_e, vn_e;
    wire [3*WB-1:0] dr_m;
    wire [31:0] dr_e;
    wire [8:0] flags;
    fp_derivative #(.WB(WB), .F(F), .CURVATURE(CURVATURE)) dut (
        .v_m(v_m), .v_e(v_e), .dv_m(dv_m), .dv_e(dv_e), .n_m(n_m), .n_e(n_e), .dn_m(dn_m), .dn_e(dn_e),
        .n_dot_n_m(nn_m), .n_dot_n_e(nn_e), .v_dot_n_m(vn_m), .v_dot_n_e(vn_e),
        .dr_m(dr_m), .dr_e(dr_e), .flags(flags));
    integer j;
    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            v_m = {w(2), w(1), w(0)};
            v_e = e(3);
            dv_m = {w(6), w(5), w(4)};
            dv_e = e(7);
            n_m = {w(10), w(9), w(8)};
            n_e = e(11);
            dn_m = {w(14), w(13), w(12)};
            dn_e = e(15);
            nn_m = w(16);
            nn_e = e(17);
            vn_m = w(18);
            vn_e = e(19);
            #1;
            for (j = 0; j < 3; j = j + 1) check("dr.m", 20 + j, {{(64 - WB){1'b0}}, dr_m[j*WB +: WB]});
            check("dr.e", 23, {32'b0, dr_e});
            check("flags", 24, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
