// Step 5, eq. 6: cube::face_jacobian then cube::project (core/src/cube.rs). Combinational.
// Needs fp_face_axes (fp_face.v).
// face_jacobian: the major coefficients are uv, negated (saturating) unless the face is
// negative. project: row u = sum([s_i x_i, c_u x_m]) (c_u plain, exponent 0), likewise v;
// j0x = normalise(rows), y = normalise(inv_major j0x).
module fp_project #(parameter WB = 32, F = 16) (
    input  [2:0]      face,
    input  [WB-1:0]   u,
    input  [WB-1:0]   v,
    input  [WB-1:0]   inv_major_m,
    input  [31:0]     inv_major_e,
    input  [3*WB-1:0] x_m,
    input  [31:0]     x_e,
    output [2*WB-1:0] y_m,
    output [31:0]     y_e,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    localparam [WB-1:0] MIN = {1'b1, {(WB - 1){1'b0}}};
    `include "bfp_functions.vh"
    wire [1:0] s_axis, t_axis;
    wire s_neg, t_neg;
    fp_face_axes axes (.face(face), .s_axis(s_axis), .s_neg(s_neg), .t_axis(t_axis), .t_neg(t_neg));
    wire [WB-1:0] x_major = x_m[face[2:1]*WB +: WB];                   // m = face[2:1]
    wire negate = !face[0];                                             // !Face::is_negative

    // Row 0 is u (s_axis, s_neg), row 1 is v (t_axis, t_neg).
    wire [2*W-1:0] rows;
    wire [2*32-1:0] row_e;
    wire [1:0] sat;
    genvar g;
    generate
        for (g = 0; g < 2; g = g + 1) begin : g_row
            wire [WB-1:0] uv = g ? v : u;
            wire [WB-1:0] coeff = !negate ? uv : (uv == MIN) ? ~MIN : -uv;   // Scalar::neg
            wire [1:0] axis = g ? t_axis : s_axis;
            wire [W-1:0] x_i = widen(x_m[axis*WB +: WB]);
            assign sat[g] = negate && uv == MIN;
            bfp_sum #(.N(2), .WB(WB), .F(F)) sum (
                .wide({product(coeff, x_major), (g ? t_neg : s_neg) ? wide_neg(x_i) : x_i}),
                .exps({x_e, x_e}), .s_wide(rows[g*W +: W]), .s_exp(row_e[g*32 +: 32]));
        end
    endgenerate
    wire [2*WB-1:0] j_m;
    wire [31:0] j_e;
    bfp_normalise #(.N(2), .WB(WB), .F(F)) norm_j0x (.wide(rows), .exps(row_e), .m(j_m), .e(j_e));
    wire [31:0] pe = exp_add(inv_major_e, j_e);
    bfp_normalise #(.N(2), .WB(WB), .F(F)) norm_y (
        .wide({product(inv_major_m, j_m[WB +: WB]), product(inv_major_m, j_m[0 +: WB])}), .exps({pe, pe}), .m(y_m), .e(y_e));

    assign flags = {8'b0, |sat};                                        // bit 0 saturated
endmodule
