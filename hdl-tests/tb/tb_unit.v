// fp_unit against unit.hex (fields: hdl-tests/INTERFACE.md), one fragment per clock: the
// inputs of vector c are driven in cycle c and its outputs checked LATENCY clocks later.
module tb_unit;
    parameter WB = 32, F = 16, NVEC = 1, LATENCY = 1;
    parameter CURVATURE = 1, BUMP = 1, ROTATION = 1, T = 10;
    parameter VECTORS = "unit.hex";
    localparam NF = 65;
    `include "tb_common.vh"
    reg clk = 0;
    reg [3*WB-1:0] v_m, dv_dx_m, dv_dy_m, n_m, dn_dx_m, dn_dy_m, h_m, rough_m;
    reg [31:0] v_e, dv_dx_e, dv_dy_e, n_e, dn_dx_e, dn_dy_e, h_e, rough_e, b_e, rho_e, fs, ma;
    reg [2*WB-1:0] b_m;
    reg [9*WB-1:0] a;
    reg [WB-1:0] rho_m;
    wire [2:0] face;
    wire [WB-1:0] u, v, major0, major1, lod, step0, step1;
    wire [3*WB-1:0] k_m;
    wire [2*WB-1:0] axes_m;
    wire [31:0] k_e, axes_e;
    wire [4:0] probes_log2;
    wire [8:0] flags;
    fp_unit #(.WB(WB), .F(F), .CURVATURE(CURVATURE), .BUMP(BUMP), .ROTATION(ROTATION), .T(T)) dut (
        clk, v_m, v_e, dv_dx_m, dv_dx_e, dv_dy_m, dv_dy_e, n_m, n_e, dn_dx_m, dn_dx_e, dn_dy_m, dn_dy_e, h_m, h_e,
        b_m, b_e, rough_m, rough_e, a, fs, ma, rho_m, rho_e,
        face, u, v, k_m, k_e, axes_m, axes_e, major0, major1, probes_log2, lod, step0, step1, flags);
    localparam [63:0] Z = 64'b0;
    integer c, j;
    initial begin
        load_vectors;
        for (c = 0; c < NVEC + LATENCY - 1; c = c + 1) begin
            i = c;
            if (c < NVEC) begin
                {v_m, v_e} = {w(2), w(1), w(0), e(3)};
                {dv_dx_m, dv_dx_e} = {w(6), w(5), w(4), e(7)};
                {dv_dy_m, dv_dy_e} = {w(10), w(9), w(8), e(11)};
                {n_m, n_e} = {w(14), w(13), w(12), e(15)};
                {dn_dx_m, dn_dx_e} = {w(18), w(17), w(16), e(19)};
                {dn_dy_m, dn_dy_e} = {w(22), w(21), w(20), e(23)};
                {h_m, h_e} = {w(26), w(25), w(24), e(27)};
                {b_m, b_e} = {w(29), w(28), e(30)};
                {rough_m, rough_e} = {w(33), w(32), w(31), e(34)};
                a = {w(43), w(42), w(41), w(40), w(39), w(38), w(37), w(36), w(35)};
                {fs, ma} = {e(44), e(45)};
                {rho_m, rho_e} = {w(46), e(47)};
            end
            #1 clk = 1;
            #1 clk = 0;
            i = c - (LATENCY - 1);
            if (i >= 0) begin
                check("face", 48, Z | face);
                check("u", 49, Z | u);
                check("v", 50, Z | v);
                for (j = 0; j < 3; j = j + 1) check("k.m", 51 + j, Z | k_m[j*WB +: WB]);
                check("k.e", 54, Z | k_e);
                for (j = 0; j < 2; j = j + 1) check("axes.m", 55 + j, Z | axes_m[j*WB +: WB]);
                check("axes.e", 57, Z | axes_e);
                check("major0", 58, Z | major0);
                check("major1", 59, Z | major1);
                check("probes_log2", 60, Z | probes_log2);
                check("lod", 61, Z | lod);
                check("step0", 62, Z | step0);
                check("step1", 63, Z | step1);
                check("flags", 64, Z | flags);
                next_vector;
            end
        end
        report;
    end
endmodule
