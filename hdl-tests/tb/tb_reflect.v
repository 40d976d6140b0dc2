// fp_reflect against reflect.hex: v n | ray n_dot_n v_dot_n flags.
module tb_reflect;
    parameter WB = 32, F = 16, NVEC = 1;
    parameter VECTORS = "reflect.hex";
    localparam NF = 17;
    `include "tb_common.vh"
    reg [3*WB-1:0] v_m, n_m;
    reg [31:0] v_e, n_e;
    wire [3*WB-1:0] ray_m;
    wire [WB-1:0] nn_m, vn_m;
    wire [31:0] ray_e, nn_e, vn_e;
    wire [8:0] flags;
    fp_reflect #(.WB(WB), .F(F)) dut (.v_m(v_m), .v_e(v_e), .n_m(n_m), .n_e(n_e), .ray_m(ray_m), .ray_e(ray_e),
                                      .n_dot_n_m(nn_m), .n_dot_n_e(nn_e), .v_dot_n_m(vn_m), .v_dot_n_e(vn_e),
                                      .flags(flags));
    integer j;
    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            v_m = {w(2), w(1), w(0)};
            v_e = e(3);
            n_m = {w(6), w(5), w(4)};
            n_e = e(7);
            #1;
            for (j = 0; j < 3; j = j + 1) check("ray.m", 8 + j, {{(64 - WB){1'b0}}, ray_m[j*WB +: WB]});
            check("ray.e", 11, {32'b0, ray_e});
            check("n_dot_n.m", 12, {{(64 - WB){1'b0}}, nn_m});
            check("n_dot_n.e", 13, {32'b0, nn_e});
            check("v_dot_n.m", 14, {{(64 - WB){1'b0}}, vn_m});
            check("v_dot_n.e", 15, {32'b0, vn_e});
            check("flags", 16, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
