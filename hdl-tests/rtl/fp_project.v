// pipeline::project: J0 x (eq. 6 without 1/|r_m|), row u s_i x_i - sgn(r_m) u x_m, likewise
// v, exact @2M, normalised together with x's exponent.
module fp_project #(parameter WB = 32) (
    input  [2:0]      face,
    input  [2*WB-1:0] uv,
    input  [3*WB-1:0] x_m,
    input  [31:0]     x_e,
    output [2*WB-1:0] y_m,
    output [31:0]     y_e
);
    `include "mx_functions.vh"
    wire [7:0] ax = face_axes(face);  // {major, s_axis, s_negative, t_axis, t_negative}
    wire [A-1:0] u_row = j0_row(x_m, ax[5:4], ax[3], uv[0 +: WB], ax[7:6], !face[0]);
    wire [A-1:0] v_row = j0_row(x_m, ax[2:1], ax[0], uv[WB +: WB], ax[7:6], !face[0]);
    mx_normalise #(.WB(WB), .N(2), .FRAC(2 * M)) norm (.a({v_row, u_row}), .e(x_e), .m(y_m), .m_e(y_e));
endmodule
