// pipeline::select_face (step 5): the major axis of the ray (ties z over y over x; face_tie
// when the two largest |components| are equal and nonzero), inv = 1/|r_m| @(M-1) (truncated;
// 0 for a zero ray) with exponent -e_r, and u = s_i r_i inv @M (floor), likewise v.
module fp_face #(parameter WB = 32) (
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
    assign face = {major, r_major[WB-1]};
    assign inv = quot(widen(int_word(1, M)) << (M - 1), narrow(largest));
    assign inv_e = e_sub(0, ray_e);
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
    assign uv = {coord(ray_m, ax[2:1], ax[0], inv), coord(ray_m, ax[5:4], ax[3], inv)};
    assign flags = {4'b0, largest == second && largest != 0, 4'b0};  // face_tie
endmodule
