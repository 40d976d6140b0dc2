// fp_bump_derivative against bump_derivative.hex: v n w v_dot_n | dr flags.
module tb_bump_derivative;
    parameter WB = 32, F = 16, NVEC = 1;
    parameter VECTORS = "bump_derivative.hex";
    localparam NF = 19;
    `include "tb_common.vh"
    reg [3*WB-1:0] v_m, n_m, w_m;
    reg [WB-1:0] vn_m;
    reg [31:0] v_e, n_e, w_e, vn_e;
    wire [3*WB-1:0] dr_m;
    wire [31:0] dr_e;
    wire [8:0] flags;
    fp_bump_derivative #(.WB(WB), .F(F)) dut (.v_m(v_m), .v_e(v_e), .n_m(n_m), .n_e(n_e), .w_m(w_m), .w_e(w_e),
                                              .v_dot_n_m(vn_m), .v_dot_n_e(vn_e), .dr_m(dr_m), .dr_e(dr_e),
                                              .flags(flags));
    integer j;
    initial begin
        load_vectors;
        for (i = 0; i < NVEC; i = i + 1) begin
            v_m = {w(2), w(1), w(0)};
            v_e = e(3);
            n_m = {w(6), w(5), w(4)};
            n_e = e(7);
            w_m = {w(10), w(9), w(8)};
            w_e = e(11);
            vn_m = w(12);
            vn_e = e(13);
            #1;
            for (j = 0; j < 3; j = j + 1) check("dr.m", 14 + j, {{(64 - WB){1'b0}}, dr_m[j*WB +: WB]});
            check("dr.e", 17, {32'b0, dr_e});
            check("flags", 18, {55'b0, flags});
            next_vector;
        end
        report;
    end
endmodule
