// pipeline::frame (step 1, Appendix A): c = h x n normalised, kept when |c|^2 2^2k > 2^-20
// |h|^2 |n|^2 (an exact term comparison), else the cross product with the axis of n's
// smallest |component| (ties x over y over z) and frame_fallback; e1 = c/|c|, e2 = n x e1/|n|
// (quotients truncated), |n| @(M-1) (floor roots). PIPE = 1: the roots and quotients
// pipelined (mx_sqrt, mx_quot), every output frame_clocks(PIPE) clocks after the inputs
// (mx_functions.vh); PIPE = 0: combinational.
module fp_frame #(parameter WB = 32, PIPE = 0) (
    /* verilator lint_off UNUSEDSIGNAL */  // PIPE = 0 reads no clock
    input             clk,
    /* verilator lint_on UNUSEDSIGNAL */
    input  [3*WB-1:0] n_m,
    input  [3*WB-1:0] h_m,
    output [3*WB-1:0] e1,
    output [3*WB-1:0] e2,
    output [WB-1:0]   n_len,
    output [8:0]      flags
);
    `include "mx_functions.vh"
    wire [A-1:0] nn = dot3(n_m, n_m);
    wire [3*WB-1:0] ch, ca;
    wire [31:0] k;
    /* verilator lint_off UNUSEDSIGNAL */  // the fallback's c needs no exponent
    wire [31:0] k_axis;
    /* verilator lint_on UNUSEDSIGNAL */
    mx_normalise #(.WB(WB), .N(3), .FRAC(2 * M)) cross_h (.a(cross3(h_m, n_m)), .e(32'd0), .m(ch), .m_e(k));
    // |c|^2 2^2k against |h|^2 |n|^2 2^-20 (words @(M-2), their product @T exponent -20).
    wire [WB-1:0] hh = dot_word(h_m, h_m);
    wire [WB-1:0] nn_w = dot_word(n_m, n_m);
    wire above = wide_cmp(pow2(dot3(ch, ch), -3), k << 1, pow2(mul(hh, nn_w), 1), -32'sd20) == 2'b10;
    wire fallback = ch == 0 || !above;
    // The fallback axis a (2^M at the axis of the smallest |n_i|) and c = a x n.
    wire [A-1:0] mag0 = magnitude(n_m[0 +: WB]), mag1 = magnitude(n_m[WB +: WB]), mag2 = magnitude(n_m[2*WB +: WB]);
    wire [1:0] axis = (mag0 <= mag1 && mag0 <= mag2) ? 2'd0 : (mag1 <= mag2) ? 2'd1 : 2'd2;
    wire [WB-1:0] one = int_word(1, M);
    wire [3*WB-1:0] unit_axis = {axis == 2'd2 ? one : {WB{1'b0}}, axis == 2'd1 ? one : {WB{1'b0}},
                                 axis == 2'd0 ? one : {WB{1'b0}}};
    mx_normalise #(.WB(WB), .N(3), .FRAC(2 * M)) cross_a (.a(cross3(unit_axis, n_m)), .e(32'd0), .m(ca),
                                                          .m_e(k_axis));
    wire [3*WB-1:0] c = fallback ? ca : ch;
    // The roots at clock R (suffix _r), e1 at R + Q (_e1), e2 and every output at R + 2Q (_o).
    localparam integer R = root_clocks(PIPE), Q = quot_clocks(PIPE);
    wire [WB-1:0] c_len, n_len_r, n_len_e1;
    mx_sqrt #(.WB(WB), .STEP(root_step(PIPE))) c_root (.clk(clk), .a(pow2(dot3(c, c), -2)), .root(c_len));
    mx_sqrt #(.WB(WB), .STEP(root_step(PIPE))) n_root (.clk(clk), .a(pow2(nn, -2)), .root(n_len_r));
    wire [3*WB-1:0] c_r, n_e1, e1_e1;
    fp_delay #(.W(3*WB), .N(R)) c_to_roots (.clk(clk), .d(c), .q(c_r));
    fp_delay #(.W(3*WB), .N(R + Q)) n_to_e1 (.clk(clk), .d(n_m), .q(n_e1));
    fp_delay #(.W(WB), .N(Q)) n_len_to_e1 (.clk(clk), .d(n_len_r), .q(n_len_e1));
    wire [3*A-1:0] ne1 = cross3(n_e1, e1_e1);
    genvar i;
    generate
        for (i = 0; i < 3; i = i + 1) begin : unit
            mx_quot #(.WB(WB), .STEP(quot_step(PIPE))) e1_i (.clk(clk), .n(widen(c_r[i*WB +: WB]) << (M - 1)),
                                                           .d(c_len), .q(e1_e1[i*WB +: WB]));
            mx_quot #(.WB(WB), .STEP(quot_step(PIPE))) e2_i (.clk(clk), .n(pow2(ne1[i*A +: A], -1)), .d(n_len_e1),
                                                           .q(e2[i*WB +: WB]));
        end
    endgenerate
    wire fallback_o;
    fp_delay #(.W(3*WB+WB), .N(Q)) e1_to_out (.clk(clk), .d({e1_e1, n_len_e1}), .q({e1, n_len}));
    fp_delay #(.W(1), .N(R + 2 * Q)) fallback_to_out (.clk(clk), .d(fallback), .q(fallback_o));
    assign flags = {5'b0, fallback_o, 3'b0};  // frame_fallback
endmodule
