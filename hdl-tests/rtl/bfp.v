/* verilator lint_off DECLFILENAME */  // the primitives share one file (INTERFACE.md)
// Block floating point primitives: the RTL counterparts of core/src/math.rs on the fixed
// Scalar of core/src/scalar.rs (see bfp_functions.vh). All combinational. W = 2*WB+4 is the
// wide accumulator; term i of a packed bus is wide[i*W +: W] with exponent exps[i*32 +: 32].

// math::common_exp and math::aligned: the largest exponent among the nonzero terms (0 if
// all are zero) and every term floor-shifted to it (a zero term stays zero).
module bfp_align #(parameter N = 2, WB = 32, F = 16) (
    input      [N*(2*WB+4)-1:0] wide,
    input      [N*32-1:0]       exps,
    output reg [N*(2*WB+4)-1:0] aligned,
    output reg [31:0]           exp
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    integer i;
    reg found;
    always @* begin
        exp = 0;
        found = 1'b0;
        for (i = 0; i < N; i = i + 1)
            if (wide[i*W +: W] != 0 && (!found || $signed(exps[i*32 +: 32]) > $signed(exp))) begin
                exp = exps[i*32 +: 32];
                found = 1'b1;
            end
        for (i = 0; i < N; i = i + 1)
            aligned[i*W +: W] = wide_shr(wide[i*W +: W], {exp[31], exp} - {exps[i*32+31], exps[i*32 +: 32]});
    end
endmodule

// math::sum: the terms aligned to their largest exponent and added exactly.
module bfp_sum #(parameter N = 2, WB = 32, F = 16) (
    input      [N*(2*WB+4)-1:0] wide,
    input      [N*32-1:0]       exps,
    output reg [2*WB+3:0]       s_wide,
    output     [31:0]           s_exp
);
    localparam W = 2 * WB + 4;
    wire [N*W-1:0] aligned;
    bfp_align #(.N(N), .WB(WB), .F(F)) align (.wide(wide), .exps(exps), .aligned(aligned), .exp(s_exp));
    integer i;
    always @* begin
        s_wide = 0;
        for (i = 0; i < N; i = i + 1) s_wide = s_wide + aligned[i*W +: W];
    end
endmodule

// math::normalise: the terms aligned, then shifted by one amount so that the largest lies
// in [1/2, 1) or [-1, -1/2) and floored to the word; all zero gives 0 with exponent 0.
// With width = the significant bits of the leading entry (raw bits), mantissa
// i = floor(aligned_i * 2^(F-width)) and -2^width <= aligned_i < 2^width puts it in
// [-2^F, 2^F): it never saturates.
module bfp_normalise #(parameter N = 1, WB = 32, F = 16) (
    input      [N*(2*WB+4)-1:0] wide,
    input      [N*32-1:0]       exps,
    output reg [N*WB-1:0]       m,
    output reg [31:0]           e
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    wire [N*W-1:0] aligned;
    wire [31:0] exp;
    bfp_align #(.N(N), .WB(WB), .F(F)) align (.wide(wide), .exps(exps), .aligned(aligned), .exp(exp));
    reg [W-1:0] bits;          // OR of the entries' wide_unsigned: the leading entry's width
    reg nonzero;
    reg [31:0] width;
    reg [W-1:0] a;
    reg signed [W+F-1:0] v;
    integer i;
    always @* begin
        bits = 0;
        nonzero = 0;
        for (i = 0; i < N; i = i + 1) begin
            bits = bits | wide_unsigned(aligned[i*W +: W]);
            nonzero = nonzero | (aligned[i*W +: W] != 0);
        end
        width = wide_width(bits);
        for (i = 0; i < N; i = i + 1) begin
            a = aligned[i*W +: W];
            v = {{F{a[W-1]}}, a} << F;
            v = v >>> width;
            m[i*WB +: WB] = v[WB-1:0];
        end
        // The core's shift is -(wide_lead + 1) = 2F-width.
        e = nonzero ? exp_sub(exp, 2 * F - width) : 0;
    end
endmodule

// math::dot: the exact dot product of two N-blocks, at exponent a_e + b_e.
module bfp_dot #(parameter N = 3, WB = 32, F = 16) (
    input      [N*WB-1:0] a_m,
    input      [31:0]     a_e,
    input      [N*WB-1:0] b_m,
    input      [31:0]     b_e,
    output reg [2*WB+3:0] wide,
    output     [31:0]     exp
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    assign exp = exp_add(a_e, b_e);
    integer i;
    always @* begin
        wide = 0;
        for (i = 0; i < N; i = i + 1) wide = wide + product(a_m[i*WB +: WB], b_m[i*WB +: WB]);
    end
endmodule

// math::real(math::dot(a, b)): the dot product rounded once into a real.
module bfp_real_dot #(parameter N = 3, WB = 32, F = 16) (
    input  [N*WB-1:0] a_m,
    input  [31:0]     a_e,
    input  [N*WB-1:0] b_m,
    input  [31:0]     b_e,
    output [WB-1:0]   m,
    output [31:0]     e
);
    wire [2*WB+3:0] wide;
    wire [31:0] exp;
    bfp_dot #(.N(N), .WB(WB), .F(F)) dot (.a_m(a_m), .a_e(a_e), .b_m(b_m), .b_e(b_e), .wide(wide), .exp(exp));
    bfp_normalise #(.N(1), .WB(WB), .F(F)) real_value (.wide(wide), .exps(exp), .m(m), .e(e));
endmodule

// math::div: a / b. The numerator is shifted into [1/4, 1/2) (exact, or floor when larger),
// divided by the mantissa b_m truncating toward zero (Scalar::div, saturating) and the
// quotient normalised. a = 0 gives 0 (div_guard if b_m = 0 too); b_m = 0 otherwise gives
// the numerator's saturated sign at exponent 0, unnormalised, with sat and div_guard.
module bfp_div #(parameter WB = 32, F = 16) (
    input  [2*WB+3:0] a_wide,
    input  [31:0]     a_exp,
    input  [WB-1:0]   b_m,
    input  [31:0]     b_exp,
    output [WB-1:0]   q_m,
    output [31:0]     q_exp,
    output            sat,
    output            div_guard
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    wire a_zero = a_wide == 0;
    wire b_zero = b_m == 0;
    wire [31:0] width = wide_width(wide_unsigned(a_wide));
    // The core's shift -(wide_lead + 2) = 2F-1-width.
    wire [31:0] exp = exp_sub(exp_sub(a_exp, 2 * F - 1 - width), b_exp);
    wire [WB-1:0] divisor = b_zero ? {{(WB - 1){1'b0}}, 1'b1} : b_m;  // Verilog's x/0 is X
    localparam QW = (2 * F + 1 > WB) ? 2 * F + 1 : WB;  // the divider: num, divisor, quotient
    reg signed [W+2*F-2:0] num;
    reg [QW-1:0] q;
    reg [WB:0] quot;                                                      // {saturated, q}
    always @* begin
        num = {{(2 * F - 1){a_wide[W-1]}}, a_wide} << (2 * F - 1);
        num = num >>> width;                                              // |num| <= 2^(2F-1)
        q = $signed(num[QW-1:0]) / $signed({{(QW - WB + 1){divisor[WB-1]}}, divisor[WB-2:0]});
        quot = saturate({{(WX - QW){q[QW-1]}}, q});
    end
    wire [WB-1:0] n_m;
    wire [31:0] n_e;
    bfp_normalise #(.N(1), .WB(WB), .F(F)) norm (.wide(widen(quot[WB-1:0])), .exps(exp), .m(n_m), .e(n_e));
    assign q_m = a_zero ? 0 : b_zero ? {a_wide[W-1], {(WB - 1){~a_wide[W-1]}}} : n_m;
    assign q_exp = (a_zero || b_zero) ? 0 : n_e;
    assign sat = !a_zero && (b_zero || quot[WB]);
    assign div_guard = b_zero;
endmodule

// math::sqrt_term: the floor square root of a term (0 for t <= 0), normalised. The wide value
// is shifted into [1/8, 1) with t_exp - shift even, rooted (Scalar::sqrt, never saturating
// there) and given exponent (t_exp - shift) / 2, the i32 division truncating toward zero.
module bfp_sqrt #(parameter WB = 32, F = 16) (
    input  [2*WB+3:0] t_wide,
    input  [31:0]     t_exp,
    output [WB-1:0]   r_m,
    output [31:0]     r_exp
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    wire [31:0] top = wide_msb(t_wide);   // a root's value matters only for t > 0
    // The core's shift -(wide_lead + 1) = 2F-1-top, one less if t_exp - shift is odd
    // (saturating: i32::MAX is odd, i32::MIN even); exp0 + 1 saturates as t_exp - (shift-1).
    wire [31:0] exp0 = exp_sub(t_exp, 2 * F - 1 - top);
    wire odd = exp0[0];
    wire [31:0] exp = exp_add(exp0, {31'b0, odd});
    wire [31:0] half = {exp[31], exp[31:1]} + {31'b0, exp[31] & exp[0]};
    reg signed [W+2*F-2:0] x;
    reg [F-1:0] root;
    always @* begin
        x = {{(2 * F){t_wide[W-1]}}, t_wide[W-2:0]} << (2 * F - 1);
        x = x >>> (top + {31'b0, odd});                                   // below 2^(2F)
        root = t_wide[W-1] ? 0 : isqrt(x[2*F-1:0]);
    end
    bfp_normalise #(.N(1), .WB(WB), .F(F)) norm (
        .wide(widen({{(WB - F){1'b0}}, root})), .exps(half), .m(r_m), .e(r_exp));
endmodule

// math::cmp_terms: the exact order of two terms' values. The core orders by sign, then by
// the leading bit (wide_lead plus exponent, saturating: for one sign the order of
// floor(log2 |value|)), then exactly after shifting to
// the smaller exponent; here the leading-bit positions are exact (34 bits) and equal ones
// compare the magnitudes shifted up to their top bit, the same order in every case.
module bfp_cmp #(parameter WB = 32, F = 16) (
    input  [2*WB+3:0] a_wide,
    input  [31:0]     a_exp,
    input  [2*WB+3:0] b_wide,
    input  [31:0]     b_exp,
    output            lt,
    output            eq,
    output            gt
);
    localparam W = 2 * WB + 4;
    `include "bfp_functions.vh"
    wire signed [1:0] sa = {a_wide[W-1], a_wide != 0};                    // -1, 0, 1
    wire signed [1:0] sb = {b_wide[W-1], b_wide != 0};
    wire [W-1:0] a_mag = wide_mag(a_wide);
    wire [W-1:0] b_mag = wide_mag(b_wide);
    wire [31:0] a_top = wide_msb(a_mag);
    wire [31:0] b_top = wide_msb(b_mag);
    wire signed [33:0] a_lead = $signed({{2{a_exp[31]}}, a_exp}) + $signed({2'b0, a_top});
    wire signed [33:0] b_lead = $signed({{2{b_exp[31]}}, b_exp}) + $signed({2'b0, b_top});
    wire [W-1:0] a_norm = a_mag << (W - 1 - a_top);
    wire [W-1:0] b_norm = b_mag << (W - 1 - b_top);
    wire mag_eq = a_lead == b_lead && a_norm == b_norm;
    wire mag_gt = (a_lead != b_lead) ? a_lead > b_lead : a_norm > b_norm;
    wire by_sign = sa != sb || sa == 0;
    assign eq = by_sign ? sa == sb : mag_eq;
    assign gt = by_sign ? sa > sb : (sa < 0 ? !mag_gt && !mag_eq : mag_gt);
    assign lt = !eq && !gt;
endmodule

// Scalar::log2: log2(2m) for a mantissa m in [1/2, 1), LOD_FRAC_BITS fraction bits floored,
// by the squaring recurrence (t = m^2; bit 1 and m = t if t >= 1/2, else bit 0 and m = 2t).
// Exact for |m| <= 1 (beyond, the core's i128 recurrence overflows; no caller passes it),
// which keeps every y in [0, 2^F]: the squares are (F+1)-bit, of |m| (m^2 = |m|^2).
module bfp_log2frac #(parameter WB = 32, F = 16) (
    input      [WB-1:0] m,
    output reg [WB-1:0] frac
);
    localparam LOD_FRAC_BITS = 8;                                         // scalar.rs
    /* verilator lint_off UNUSEDSIGNAL */
    reg [WB-1:0] mag;                                                     // only [F:0] matters
    /* verilator lint_on UNUSEDSIGNAL */
    reg [F:0] y;
    reg [2*F+1:0] t;
    integer b;
    always @* begin
        mag = m[WB-1] ? -m : m;
        y = mag[F:0];
        frac = 0;
        for (b = 1; b <= LOD_FRAC_BITS && b <= F; b = b + 1) begin
            t = ({{(F + 1){1'b0}}, y} * {{(F + 1){1'b0}}, y}) >> F;
            if (t >= ({{(2 * F + 1){1'b0}}, 1'b1} << (F - 1))) begin
                y = t[F:0];
                frac[F-b] = 1'b1;
            end else
                y = {t[F-1:0], 1'b0};
        end
    end
endmodule
