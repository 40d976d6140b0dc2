// pipeline::jacobian: P = J0 A (eq. 6 without 1/|r_m|, after the cube rotation A; decision
// 41), row u s_i A_i - sgn(r_m) u A_m (A_i the row i of A), likewise v: entry j of a row is
// fp_project's row of A's column j, exact @2M, floored to a word @(M-1).
module fp_jacobian #(parameter WB = 32) (
    input  [2:0]      face,
    input  [2*WB-1:0] uv,
    input  [9*WB-1:0] a,  // row-major: a_ij at [(3*i+j)*WB +: WB]
    output [6*WB-1:0] p   // row-major: row u at [0 +: 3*WB], row v at [3*WB +: 3*WB]
);
    `include "mx_functions.vh"
    // Row `axis` (sign s) of J0 A: s A_axis,j - (r_m > 0 ? u : -u) A_m,j for j = 0..2, each
    // floored from 2M to M-1.
    function [3*WB-1:0] row;
        input [9*WB-1:0] mat;
        input [1:0] axis;
        input negative;
        input [WB-1:0] coord;
        input [1:0] axis_m;
        input positive;
        reg [A-1:0] along, across, sum;
        integer j;
        begin
            for (j = 0; j < 3; j = j + 1) begin
                along = widen(mat[(3*axis+j)*WB +: WB]) << M;
                across = mul(coord, mat[(3*axis_m+j)*WB +: WB]);
                sum = (negative ? -along : along) + (positive ? -across : across);
                row[j*WB +: WB] = narrow(pow2(sum, -(M + 1)));
            end
        end
    endfunction
    wire [7:0] ax = face_axes(face);  // {major, s_axis, s_negative, t_axis, t_negative}
    assign p = {row(a, ax[2:1], ax[0], uv[WB +: WB], ax[7:6], !face[0]),
                row(a, ax[5:4], ax[3], uv[0 +: WB], ax[7:6], !face[0])};
endmodule
