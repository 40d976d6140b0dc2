// Step 5, face selection: cube::select_face (core/src/cube.rs), and the face table of
// core/src/face.rs. Combinational.
/* verilator lint_off DECLFILENAME */  // the face table shares the stage's file

// Face::axes: the face table row of a face code (+x 0, -x 1, +y 2, -y 3, +z 4, -z 5): the
// axis i and sign s_i of sc, the axis j and sign s_j of tc (neg: sign -1). The code is
// 2 m + negative (Face::from_major), so the major axis m is face[2:1].
module fp_face_axes (
    input      [2:0] face,
    output reg [1:0] s_axis,
    output reg       s_neg,
    output reg [1:0] t_axis,
    output reg       t_neg
);
    always @* begin
        case (face)
            3'd0:    {s_axis, s_neg, t_axis, t_neg} = {2'd2, 1'b1, 2'd1, 1'b1};
            3'd1:    {s_axis, s_neg, t_axis, t_neg} = {2'd2, 1'b0, 2'd1, 1'b1};
            3'd2:    {s_axis, s_neg, t_axis, t_neg} = {2'd0, 1'b0, 2'd2, 1'b0};
            3'd3:    {s_axis, s_neg, t_axis, t_neg} = {2'd0, 1'b0, 2'd2, 1'b1};
            3'd4:    {s_axis, s_neg, t_axis, t_neg} = {2'd0, 1'b0, 2'd1, 1'b1};
            default: {s_axis, s_neg, t_axis, t_neg} = {2'd0, 1'b1, 2'd1, 1'b1};  // 5
        endcase
    end
endmodule

// cube::select_face(r): the major axis has the largest |component|, ties z over y over x;
// face_tie when the two largest are equal and nonzero. abs_major = |r_m| (negated and
// renormalised when r_m < 0), uv = to_plain(div(s_i r_i, abs_major)) (likewise t),
// inv_major = div(int_real(1), abs_major). r = 0 gives +z, uv 0 and div_guard.
module fp_face #(parameter WB = 32, F = 16) (
    input  [3*WB-1:0] ray_m,
    input  [31:0]     ray_e,
    output [2:0]      face,
    output [WB-1:0]   u,
    output [WB-1:0]   v,
    output [WB-1:0]   inv_major_m,
    output [31:0]     inv_major_e,
    output [8:0]      flags
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    wire [W-1:0] x = wide_mag(widen(ray_m[0 +: WB]));
    wire [W-1:0] y = wide_mag(widen(ray_m[WB +: WB]));
    wire [W-1:0] z = wide_mag(widen(ray_m[2*WB +: WB]));
    wire [1:0] major = (z >= y && z >= x) ? 2'd2 : (y >= x) ? 2'd1 : 2'd0;
    wire [W-1:0] largest = (major == 2'd2) ? z : (major == 2'd1) ? y : x;
    wire [W-1:0] second = (major == 2'd2) ? ((x > y) ? x : y) : (major == 2'd1) ? ((x > z) ? x : z) : ((y > z) ? y : z);
    wire tie = largest == second && largest != 0;

    wire [WB-1:0] major_value = ray_m[major*WB +: WB];
    wire negative = major_value[WB-1];
    assign face = {major, negative};                                    // Face::from_major
    wire [1:0] s_axis, t_axis;
    wire s_neg, t_neg;
    fp_face_axes axes (.face(face), .s_axis(s_axis), .s_neg(s_neg), .t_axis(t_axis), .t_neg(t_neg));

    wire [WB-1:0] neg_m;
    wire [31:0] neg_e;
    bfp_normalise #(.N(1), .WB(WB), .F(F)) norm_abs (.wide(wide_neg(widen(major_value))), .exps(ray_e), .m(neg_m), .e(neg_e));
    wire [WB-1:0] abs_m = negative ? neg_m : major_value;
    wire [31:0] abs_e = negative ? neg_e : ray_e;

    // The coordinates: coord 0 is u (s_axis, s_neg), coord 1 is v (t_axis, t_neg).
    wire [2*WB-1:0] uv;
    wire [1:0] q_sat, q_guard, p_sat;
    genvar g;
    generate
        for (g = 0; g < 2; g = g + 1) begin : g_coord
            wire [1:0] axis = g ? t_axis : s_axis;
            wire [W-1:0] r_i = widen(ray_m[axis*WB +: WB]);
            wire [WB-1:0] q_m;
            wire [31:0] q_e;
            bfp_div #(.WB(WB), .F(F)) div (
                .a_wide((g ? t_neg : s_neg) ? wide_neg(r_i) : r_i), .a_exp(ray_e), .b_m(abs_m), .b_exp(abs_e),
                .q_m(q_m), .q_exp(q_e), .sat(q_sat[g]), .div_guard(q_guard[g]));
            assign {p_sat[g], uv[g*WB +: WB]} = round(widen(q_m), q_e);  // to_plain
        end
    endgenerate
    assign u = uv[0 +: WB];
    assign v = uv[WB +: WB];

    wire inv_sat, inv_guard;
    bfp_div #(.WB(WB), .F(F)) div_inv (
        .a_wide(widen(int_real_m(1))), .a_exp(int_real_e(1)), .b_m(abs_m), .b_exp(abs_e),
        .q_m(inv_major_m), .q_exp(inv_major_e), .sat(inv_sat), .div_guard(inv_guard));

    // Bits 8 div_guard, 4 face_tie, 0 saturated.
    assign flags = {|{q_guard, inv_guard}, 3'b0, tie, 3'b0, |{q_sat, p_sat, inv_sat}};
endmodule
