// Fixed-point Scalar semantics on raw bits: the fixed `impl_fixed!` of core/src/scalar.rs and
// the small helpers of core/src/math.rs. Included inside a module after it declares
// `parameter WB, F` (word and fraction bits, 1 <= F < WB) and `localparam W = 2*WB+4` (the
// wide accumulator: signed, 2F fraction bits; it holds every value the core's i128 takes on
// these paths, so no wide operation needs saturation).
//
// Exponents are the core's i32 with saturating add and subtract. A shift whose amount the
// core caps (`.max(-1024)` in `aligned`, `.min(127)` in `shift_i128`) is done here with the
// exact amount: a right shift of a W-bit value by >= W gives its sign, as the capped one does.

// The 5.006 lint inlines the bfp_* modules into their users and then reports these
// functions' names and inputs as hiding the user's signals: a false VARHIDDEN, waived here
// once for every includer.
/* verilator lint_off VARHIDDEN */
localparam WX = W + WB;  // a wide value shifted left by up to WB, before saturation to WB

// i32::saturating_add, i32::saturating_sub.
function [31:0] exp_add;
    input [31:0] a, b;
    reg [32:0] s;
    begin
        s = {a[31], a} + {b[31], b};
        exp_add = (s[32] == s[31]) ? s[31:0] : {s[32], {31{~s[32]}}};
    end
endfunction
function [31:0] exp_sub;
    input [31:0] a, b;
    reg [32:0] s;
    begin
        s = {a[31], a} - {b[31], b};
        exp_sub = (s[32] == s[31]) ? s[31:0] : {s[32], {31{~s[32]}}};
    end
endfunction

// A word sign-extended to W bits.
function [W-1:0] sext;
    input [WB-1:0] a;
    sext = {{(W - WB){a[WB-1]}}, a};
endfunction

// Scalar::mul_wide: the exact product (a signed WB x WB multiplier), sign-extended to W.
function [W-1:0] product;
    input [WB-1:0] a, b;
    reg signed [2*WB-1:0] p;
    begin
        p = $signed(a) * $signed(b);
        product = {{4{p[2*WB-1]}}, p};
    end
endfunction

// Scalar::widen: a << F, exact.
function [W-1:0] widen;
    input [WB-1:0] a;
    widen = sext(a) << F;
endfunction

// Term::neg (Scalar::wide_neg: never saturates on W-bit values).
function [W-1:0] wide_neg;
    input [W-1:0] a;
    wide_neg = -a;
endfunction

// |a| (unsigned, exact also for the most negative value).
function [W-1:0] wide_mag;
    input [W-1:0] a;
    wide_mag = a[W-1] ? -a : a;
endfunction

// floor(log2 x) of a nonzero unsigned x (0 for x = 0).
function [31:0] wide_msb;
    input [W-1:0] x;
    integer b;
    begin
        wide_msb = 0;
        for (b = 1; b < W; b = b + 1)
            if (x[b]) wide_msb = b;
    end
endfunction

// The bits below the sign that differ from it: a for a >= 0, ~a = -a-1 for a < 0. Their
// OR over a block has the leading bit of the block's leading entry.
function [W-1:0] wide_unsigned;
    input [W-1:0] a;
    wide_unsigned = a ^ {W{a[W-1]}};
endfunction

// The significant width of an unsigned x: its leading bit's position plus one, 0 for x = 0.
// Scalar::wide_lead(a) of a nonzero a is wide_width(wide_unsigned(a)) - 1 - 2F.
function [31:0] wide_width;
    input [W-1:0] x;
    wide_width = (x == 0) ? 0 : wide_msb(x) + 1;
endfunction

// floor(a / 2^n) (math::aligned, a right shift_i128; any n >= W gives the sign).
function [W-1:0] wide_shr;
    input [W-1:0] a;
    input [32:0] n;
    wide_shr = $signed(a) >>> n;
endfunction

// The saturate() of scalar.rs from WX bits to WB: {saturated, value}.
function [WB:0] saturate;
    input [WX-1:0] v;
    begin
        if (v[WX-1:WB-1] == {(WX - WB + 1){v[WX-1]}}) saturate = {1'b0, v[WB-1:0]};
        else saturate = {1'b1, v[WX-1], {(WB - 1){~v[WX-1]}}};
    end
endfunction

// Scalar::round: floor(a * 2^(k-F)) saturated to the word: {saturated, value}. A left shift
// by more than WB saturates any nonzero a as the core's checked shift does. math::to_plain
// of a mantissa is round(widen(m), e); math::term_to_plain is round(wide, e).
function [WB:0] round;
    input [W-1:0] a;
    input [31:0] k;
    reg [31:0] s;
    reg [WX-1:0] ext;
    begin
        s = exp_sub(k, F);
        ext = {{WB{a[W-1]}}, a};
        if (s[31]) round = saturate($signed(ext) >>> (-s));
        else round = saturate(ext << ((s > WB) ? WB : s));
    end
endfunction

// Scalar::sqrt of a nonnegative value below 2^(2F) (all that sqrt_term passes it): the floor
// square root, digit by digit (two radicand bits per root bit), below 2^F.
function [F-1:0] isqrt;
    input [2*F-1:0] x;
    reg [F+1:0] rem, trial;
    integer b;
    begin
        rem = 0;
        isqrt = 0;
        for (b = F - 1; b >= 0; b = b - 1) begin
            rem = {rem[F-1:0], x[2*b+1 -: 2]};
            trial = {isqrt, 2'b01};
            isqrt = isqrt << 1;
            if (rem >= trial) begin
                rem = rem - trial;
                isqrt[0] = 1'b1;
            end
        end
    end
endfunction

// Scalar::from_q62: a Q62 constant rounded to nearest (ties up) and saturated to the word
// (the saturation bit is dropped, as in from_q62). (q * 2^F + 2^61) >> 62 is the core's
// formula for F < 62 and its exact left shift for F >= 62.
function [WB-1:0] from_q62;
    input signed [127:0] q;
    reg signed [127:0] raw, word_max;
    begin
        word_max = (128'sd1 <<< (WB - 1)) - 1;
        raw = ((q <<< F) + (128'sd1 <<< 61)) >>> 62;
        if (raw > word_max) from_q62 = word_max[WB-1:0];
        else if (raw < -word_max - 1) from_q62 = ~word_max[WB-1:0];
        else from_q62 = raw[WB-1:0];
    end
endfunction

// math::int_real(i) = (mantissa, exponent): exponent = bit length of |i|, mantissa =
// from_q62(i << (62 - bits)); 0 gives (0, 0).
function [31:0] int_real_e;
    input [31:0] i;
    reg [31:0] mag;
    integer b;
    begin
        mag = i[31] ? -i : i;
        int_real_e = 0;
        for (b = 0; b < 32; b = b + 1)
            if (mag[b]) int_real_e = b + 1;
    end
endfunction
function [WB-1:0] int_real_m;
    input [31:0] i;
    int_real_m = from_q62($signed({{96{i[31]}}, i}) <<< (62 - int_real_e(i)));
endfunction
/* verilator lint_on VARHIDDEN */
