// fp_rotate against rotate.hex: a00 .. a22 x | y flags.
module tb_rotate;
    parameter WB = 32, F = 16, NVEC = 1;
    parameter VECTORS = "rotate.hex";
    localparam NF = 18;
    `include "tb_common.vh"
    reg [9*WB-1:0] a;  // a_rc at [(3r+c)*WB +: WB], field 3r+c
    reg [3*WB-1:0] x_m;
    reg [31:0] x_e;
    wire [3*WB-1:0] y_m;
    wire [31:0] y_e;
    wire [8:0] flags;
    fp_rotate #(.WB(WB), .F(F)) dut (
        .a00(a[0*WB +: WB]), .a01(a[1*WB +: WB]), .a02(a[2*WB +: WB]),
        .a10(a[3*WB +: WB]), .a11(a[4*WB +: WB]), .a12(a[5*WB +: WB]),
        .a20(a[6*WB +: WB]), .a21(a[7*WB +: WB]), .a22(a[8*WB +: WB]),
        .x_m(x_m), .x_e(x_e), .y_m(y_m), .y_e(y_e), .flags(flags));
    integer j;
    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            for (j = 0; j < 9; j = j + 1) a[j*WB +: WB] = w(j);
            x_m = {w(11), w(10), w(9)};
            x_e = e(12);
            #1;
            for (j = 0; j < 3; j = j + 1) check("y.m", 13 + j, {{(64 - WB){1'b0}}, y_m[j*WB +: WB]});
            check("y.e", 16, {32'b0, y_e});
            check("flags", 17, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
