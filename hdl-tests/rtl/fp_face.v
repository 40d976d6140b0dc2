// pipeline::select_face (step 5): the major axis of the ray (ties z over y over x; face_tie
// when the two largest |components| are equal and nonzero), inv = 1/|r_m| @(M-1) (truncated;
// 0 for a zero ray) with exponent -e_r, and u = s_i r_i inv @M (floor), likewise v. PIPE = 1:
// the reciprocal pipelined (mx_quot), every output face_clocks(PIPE) clocks after the ray
// (mx_functions.vh); PIPE = 0: combinational.
module fp_face #(parameter WB = 32, PIPE = 0) (
    /* verilator lint_off UNUSEDSIGNAL */  // PIPE = 0 reads no clock
    input             clk,
    /* verilator lint_on UNUSEDSIGNAL */
    input  [3*WB-1:0] ray_m,
    input  [31:0]     ray_e,
    output [2:0]      face,
    output [2*WB-1:0] uv,
    output [WB-1:0]   inv,
    output [31:0]     inv_e,
    output [8:0]      flags
);
    `include "mx_functions.vh"
    wire [A-1:0] x = magnitude(ray_m[0 +: WB]), y = magnitude(ray_m[WB +: WB]), z = magnitude(ray_m[2*WB +: WB]);
    wire [1:0] major = (z >= y && z >= x) ? 2'd2 : (y >= x) ? 2'd1 : 2'd0;
    wire [A-1:0] largest = (major == 2'd2) ? z : (major == 2'd1) ? y : x;
    wire [A-1:0] second = (major == 2'd2) ? ((x > y) ? x : y) : (major == 2'd1) ? ((x > z) ? x : z) : ((y > z) ? y : z);
    wire [WB-1:0] r_major = at3(ray_m, major);
    // The face, the tie and -e_r wait for the reciprocal (Q clocks); u and v follow it.
    localparam integer Q = quot_clocks(PIPE);
    wire [3*WB-1:0] ray_q;
    wire tie_q;
    fp_delay #(.W(3*WB+3+1+32), .N(Q)) to_inverse (.clk(clk),
        .d({ray_m, major, r_major[WB-1], largest == second && largest != 0, e_sub(0, ray_e)}),
        .q({ray_q, face, tie_q, inv_e}));
    mx_quot #(.WB(WB), .STEP(quot_step(PIPE))) inverse (.clk(clk), .n(widen(int_word(1, M)) << (M - 1)),
                                                        .d(narrow(largest)), .q(inv));
    // word(s r_axis inv, 2M-1, M).
    function [WB-1:0] coord;
        input [3*WB-1:0] r;
        input [1:0] axis;
        input negative;
        input [WB-1:0] q;
        reg [A-1:0] p;
        begin
            p = mul(at3(r, axis), q);
            coord = narrow(pow2(negative ? -p : p, -(M - 1)));
        end
    endfunction
    /* verilator lint_off UNUSEDSIGNAL */  // the major axis is known
    wire [7:0] ax = face_axes(face);  // {major, s_axis, s_negative, t_axis, t_negative}
    /* verilator lint_on UNUSEDSIGNAL */
    assign uv = {coord(ray_q, ax[2:1], ax[0], inv), coord(ray_q, ax[5:4], ax[3], inv)};
    assign flags = {4'b0, tie_q, 4'b0};  // face_tie
endmodule
