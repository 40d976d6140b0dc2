// pipeline::jacobian: P = J0 A (eq. 6 without 1/|r_m|, after the cube rotation A; decision
// 41): column j of P is J0 of column j of A (j0_row, as fp_project applies it to a
// vector), exact @2M, floored to a word @(M-1).
module fp_jacobian #(parameter WB = 32) (
    input  [2:0]      face,
    input  [2*WB-1:0] uv,
    input  [9*WB-1:0] a,  // row-major: a_ij at [(3*i+j)*WB +: WB]
    output [6*WB-1:0] p   // row-major: row u at [0 +: 3*WB], row v at [3*WB +: 3*WB]
);
    `include "mx_functions.vh"
    wire [7:0] ax = face_axes(face);  // {major, s_axis, s_negative, t_axis, t_negative}
    genvar j;
    generate
        for (j = 0; j < 3; j = j + 1) begin : column
            wire [3*WB-1:0] c = {a[(6+j)*WB +: WB], a[(3+j)*WB +: WB], a[j*WB +: WB]};
            assign p[j*WB +: WB] = narrow(pow2(j0_row(c, ax[5:4], ax[3], uv[0 +: WB], ax[7:6], !face[0]), -(M + 1)));
            assign p[(3+j)*WB +: WB] = narrow(pow2(j0_row(c, ax[2:1], ax[0], uv[WB +: WB], ax[7:6], !face[0]), -(M + 1)));
        end
    endgenerate
endmodule
