// The fixed-point `Num` of core/src/mixed/num.rs (impl_fixed!) and the term helpers of
// core/src/mixed/wide.rs on raw bits. Included inside a module after `parameter WB`; every
// value is an unsigned vector read as two's complement: words WB bits, accumulators A bits,
// exponents 32 bits (i32).

// The 5.006 lint inlines the mx_* modules into their users and then reports these
// functions' names and inputs as hiding the user's signals: a false VARHIDDEN, waived here
// once for every includer, as are the bits a narrowing function drops and the points an
// includer does not use.
/* verilator lint_off VARHIDDEN */
/* verilator lint_off UNUSEDSIGNAL */
/* verilator lint_off UNUSEDPARAM */
localparam integer A = 2 * WB;                // Num::Acc bits
localparam integer M = WB - 2;                // mantissa point (mantissa_frac)
localparam integer TF = 2 * M - 3;            // wide point (t_frac)
localparam integer P = WB - 6;                // plain-output point (p_frac)
localparam integer RR = WB + 2;               // a root's remainder bits (root_digit)
localparam integer SQW = 1 + A + RR + WB;     // a root's state bits (root_start)
localparam integer QW = 2 + WB + A + 2 * WB;  // a quotient's state bits (quot_start)
/* verilator lint_on UNUSEDPARAM */

// Exponent::plus / add (i32::saturating_add) and i32::saturating_sub.
function [31:0] e_add;
    input [31:0] a, b;
    reg [32:0] s;
    begin
        s = {a[31], a} + {b[31], b};
        e_add = (s[32] == s[31]) ? s[31:0] : {s[32], {31{~s[32]}}};
    end
endfunction
function [31:0] e_sub;
    input [31:0] a, b;
    reg [32:0] s;
    begin
        s = {a[31], a} - {b[31], b};
        e_sub = (s[32] == s[31]) ? s[31:0] : {s[32], {31{~s[32]}}};
    end
endfunction

// An i32 sign-extended to an accumulator (A >= 32).
function [A-1:0] sext32;
    input [31:0] i;
    reg [A+31:0] x;
    begin
        x = {{A{i[31]}}, i};
        sext32 = x[A-1:0];
    end
endfunction

// Num::widen.
function [A-1:0] widen;
    input [WB-1:0] a;
    widen = {{WB{a[WB-1]}}, a};
endfunction

// Num::narrow: the low word.
function [WB-1:0] narrow;
    input [A-1:0] a;
    narrow = a[WB-1:0];
endfunction

// Num::mul: the exact product.
function [A-1:0] mul;
    input [WB-1:0] a, b;
    mul = $signed(widen(a)) * $signed(widen(b));
endfunction

// Num::times_pow2 / requant: a << min(k, A-1) for k >= 0, a >> min(-k, A-1) (floor) else.
function [A-1:0] pow2;
    input [A-1:0] a;
    input [31:0] k;
    begin
        if (!k[31]) pow2 = a << ((k > A - 1) ? A - 1 : k);
        else pow2 = $signed(a) >>> (($signed(k) < 1 - A) ? A - 1 : -k);
    end
endfunction

// Num::shr: a >> min(k, A-1) (floor), k unsigned.
function [A-1:0] shr;
    input [A-1:0] a;
    input [31:0] k;
    shr = $signed(a) >>> ((k > A - 1) ? A - 1 : k);
endfunction

// The position of the leading one of an unsigned accumulator, -1 for 0: a binary search,
// log2 A levels deep (is there a one in the upper half of the window? then it is the window).
function [31:0] msb;
    input [A-1:0] x;
    reg [A-1:0] w;
    integer s;
    begin
        w = x;
        msb = 0;
        for (s = 1 << ($clog2(A) - 1); s >= 1; s = s / 2)
            if ((w >> s) != 0) begin
                msb = msb | s;  // s is a bit of its own
                w = w >> s;
            end else begin
                w = w & ~({A{1'b1}} << s);  // zero above s either way: the next level reads s bits
            end
        if (x == 0) msb = -1;
    end
endfunction

// Num::lead: the leading bit of the bits that differ from the sign.
function [31:0] lead;
    input [A-1:0] a;
    lead = msb(a ^ {A{a[A-1]}});
endfunction

// Num::sqrt: floor(sqrt(a)) digit by digit, two radicand bits per root bit, 0 for a <= 0.
// The state {positive, radicand bits left, rem, root} (SQW bits): a > 0, a's bits not yet
// taken (the next two on top), the remainder (rem <= 2 root throughout, so RR = WB + 2 bits
// hold it) and the root so far.
function [SQW-1:0] root_start;
    input [A-1:0] a;
    root_start = {$signed(a) > 0, a, {RR+WB{1'b0}}};
endfunction
// One digit: the next two radicand bits into rem, 4 root + 1 subtracted when it fits.
function [SQW-1:0] root_digit;
    input [SQW-1:0] state;
    reg [A-1:0] left;
    reg [RR-1:0] rem, trial;
    reg [WB-1:0] root;
    begin
        {left, rem, root} = state[SQW-2:0];
        rem = {rem[RR-3:0], left[A-1 -: 2]};
        trial = {root, 2'b01};
        root = root << 1;
        if (rem >= trial) begin
            rem = rem - trial;
            root[0] = 1'b1;
        end
        root_digit = {state[SQW-1], left << 2, rem, root};
    end
endfunction
// `count` digits.
function [SQW-1:0] root_digits;
    input [SQW-1:0] state;
    input integer count;
    integer k;
    begin
        root_digits = state;
        for (k = 0; k < count; k = k + 1) root_digits = root_digit(root_digits);
    end
endfunction
// The root of the state after the last digit.
function [WB-1:0] root_end;
    input [SQW-1:0] state;
    root_end = state[SQW-1] ? state[WB-1:0] : {WB{1'b0}};
endfunction
function [WB-1:0] sqrt;
    input [A-1:0] a;
    sqrt = root_end(root_digits(root_start(a), WB));
endfunction

// Num::quotient of Num::divisor(d): trunc(n / d) (i.e. checked_div: 0 for d = 0 and for the
// one overflowing quotient, whose low WB bits are 0), as the magnitudes divided digit by digit.
// The state {zero, negative, dm, dividend bits left, rem, q} (QW bits): d = 0, the signs
// differ, |d|, |n| (its next bit on top), rem < |d| (WB bits) and the quotient's low WB bits.
function [QW-1:0] quot_start;
    input [A-1:0] n;
    input [WB-1:0] d;
    quot_start = {d == 0, n[A-1] ^ d[WB-1], d[WB-1] ? -d : d, n[A-1] ? -n : n, {2*WB{1'b0}}};
endfunction
// One digit of the restoring division: the next dividend bit into rem, d subtracted when it fits.
function [QW-1:0] quot_digit;
    input [QW-1:0] state;
    reg [WB-1:0] dm, rem, q;
    reg [A-1:0] left;
    reg [WB:0] r;
    begin
        {dm, left, rem, q} = state[QW-3:0];
        r = {rem, left[A-1]};
        q = q << 1;
        if (r >= {1'b0, dm}) begin
            r = r - {1'b0, dm};
            q[0] = 1'b1;
        end
        quot_digit = {state[QW-1 -: 2], dm, left << 1, r[WB-1:0], q};
    end
endfunction
// `count` digits.
function [QW-1:0] quot_digits;
    input [QW-1:0] state;
    input integer count;
    integer k;
    begin
        quot_digits = state;
        for (k = 0; k < count; k = k + 1) quot_digits = quot_digit(quot_digits);
    end
endfunction
// The quotient's low WB bits of the state after the last digit, signed.
function [WB-1:0] quot_end;
    input [QW-1:0] state;
    quot_end = state[QW-1] ? {WB{1'b0}} : state[QW-2] ? -state[WB-1:0] : state[WB-1:0];
endfunction
function [WB-1:0] quot;
    input [A-1:0] n;
    input [WB-1:0] d;
    quot = quot_end(quot_digits(quot_start(n, d), A));
endfunction

// fp_pipe's operators (mx_sqrt, mx_quot): digits per clock when pipelined (pipe = 1), 0
// (combinational) otherwise; a register after every step digits and after the last.
localparam integer ROOT_STEP = 1, QUOT_STEP = 1;
function integer root_step;
    input integer pipe;
    root_step = (pipe != 0) ? ROOT_STEP : 0;
endfunction
function integer quot_step;
    input integer pipe;
    quot_step = (pipe != 0) ? QUOT_STEP : 0;
endfunction
// Clocks of `digits` digits at `step` per clock, and the digits of clock c (from 0).
function integer clocks;
    input integer digits, step;
    clocks = (step == 0) ? 0 : (digits + step - 1) / step;
endfunction
function integer group;
    input integer c, digits, step;
    group = (digits - c * step < step) ? digits - c * step : step;
endfunction
// mx_sqrt's clocks (WB digits) and mx_quot's (A digits).
function integer root_clocks;
    input integer pipe;
    root_clocks = clocks(WB, root_step(pipe));
endfunction
function integer quot_clocks;
    input integer pipe;
    quot_clocks = clocks(A, quot_step(pipe));
endfunction
// The clocks of the stages with operators inside (fp_schedule.vh): frame's roots, then e1's
// quotients, then e2's; face's reciprocal; factor's levels; eigen's root, then its quotient;
// assembly's roots (mx_wide_sqrt) and three levels after them.
function integer frame_clocks;
    input integer pipe;
    frame_clocks = root_clocks(pipe) + 2 * quot_clocks(pipe);
endfunction
function integer face_clocks;
    input integer pipe;
    face_clocks = quot_clocks(pipe);
endfunction
// factor's levels (fp_factor): the bump's two more products, then the alignment, with a
// register after each.
// Registers after each level of a stage pipelined level by level (factor, assembly).
function integer level_clocks;
    input integer pipe;
    level_clocks = (pipe != 0) ? 1 : 0;
endfunction
function integer factor_clocks;
    input integer pipe, bump;
    factor_clocks = ((bump != 0) ? 4 : 3) * level_clocks(pipe);
endfunction
function integer eigen_clocks;
    input integer pipe;
    eigen_clocks = root_clocks(pipe) + quot_clocks(pipe);
endfunction
function integer assembly_clocks;
    input integer pipe;
    assembly_clocks = root_clocks(pipe) + 3 * level_clocks(pipe);
endfunction

// Num::int: (i << frac) as a word.
function [WB-1:0] int_word;
    input [31:0] i;
    input integer frac;
    reg [A-1:0] x;
    begin
        x = sext32(i) << frac;
        int_word = x[WB-1:0];
    end
endfunction

// |x| of a word as an accumulator (pipeline::magnitude).
function [A-1:0] magnitude;
    input [WB-1:0] x;
    magnitude = x[WB-1] ? -widen(x) : widen(x);
endfunction

// Num::saturated: the largest word of the sign of `negative`.
function [WB-1:0] saturated;
    input negative;
    saturated = {negative, {(WB - 1){~negative}}};
endfunction

// pipeline::dot of three mantissas @M (@2M) and pipeline::dot_word (@M-2).
function [A-1:0] dot3;
    input [3*WB-1:0] a, b;
    dot3 = mul(a[0 +: WB], b[0 +: WB]) + mul(a[WB +: WB], b[WB +: WB]) + mul(a[2*WB +: WB], b[2*WB +: WB]);
endfunction
function [WB-1:0] dot_word;
    input [3*WB-1:0] a, b;
    reg [A-1:0] d;
    begin
        d = pow2(dot3(a, b), -(M + 2));
        dot_word = d[WB-1:0];
    end
endfunction

// pipeline::cross of mantissas @M (@2M): component i at [i*A +: A].
function [3*A-1:0] cross3;
    input [3*WB-1:0] a, b;
    cross3 = {mul(a[0 +: WB], b[WB +: WB]) - mul(a[WB +: WB], b[0 +: WB]),
             mul(a[2*WB +: WB], b[0 +: WB]) - mul(a[0 +: WB], b[2*WB +: WB]),
             mul(a[WB +: WB], b[2*WB +: WB]) - mul(a[2*WB +: WB], b[WB +: WB])};
endfunction

// The terms of reflect and of derivative's aperture part @T: x_k s / 2 - n_k d for x, n @M
// and dot products s, d @(M-2) (prod(x, M, s, M-2, 0) - prod(n, M, d, M-2, 1)).
function [3*A-1:0] mirror;
    input [3*WB-1:0] x;
    input [WB-1:0] s;
    input [3*WB-1:0] n;
    input [WB-1:0] d;
    integer k;
    for (k = 0; k < 3; k = k + 1)
        mirror[k*A +: A] = pow2(mul(x[k*WB +: WB], s), -1) - mul(n[k*WB +: WB], d);
endfunction

// The terms of bump_derivative and of derivative's curvature part @T: 2 v (n.w) - 2 (v.n) w
// - 2 n (v.w) for v, n, w @M and vn = v.n @(M-2) (every prod(.., 1) a plain product).
function [3*A-1:0] curl;
    input [3*WB-1:0] v, n, w;
    input [WB-1:0] vn;
    reg [WB-1:0] nw, vw;
    integer k;
    begin
        nw = dot_word(n, w);
        vw = dot_word(v, w);
        for (k = 0; k < 3; k = k + 1)
            curl[k*A +: A] = mul(v[k*WB +: WB], nw) - mul(vn, w[k*WB +: WB]) - mul(n[k*WB +: WB], vw);
    end
endfunction

// Wide::lead: (lead(a) - T) + e (saturating), i32::MIN / 2 for zero.
function [31:0] wide_lead;
    input [A-1:0] a;
    input [31:0] e;
    wide_lead = (a == 0) ? 32'hc000_0000 : e_add(lead(a) - TF, e);
endfunction

// wide::cmp of two nonnegative terms (a, ea), (b, eb): {greater, less}.
function [1:0] wide_cmp;
    input [A-1:0] a;
    input [31:0] ea;
    input [A-1:0] b;
    input [31:0] eb;
    reg [31:0] la, lb, e;
    reg [A-1:0] wa, wb;
    begin
        la = wide_lead(a, ea);
        lb = wide_lead(b, eb);
        e = ($signed(ea) < $signed(eb)) ? ea : eb;
        wa = pow2(a, ea - e);
        wb = pow2(b, eb - e);
        if (a == 0 || b == 0) wide_cmp = {b == 0 && a != 0, a == 0 && b != 0};
        else if (la != lb) wide_cmp = {$signed(la) > $signed(lb), $signed(la) < $signed(lb)};
        else wide_cmp = {$signed(wa) > $signed(wb), $signed(wa) < $signed(wb)};
    end
endfunction

// Component i of three words (Block::at).
function [WB-1:0] at3;
    input [3*WB-1:0] x;
    input [1:0] i;
    case (i)
        2'd0: at3 = x[0 +: WB];
        2'd1: at3 = x[WB +: WB];
        default: at3 = x[2*WB +: WB];
    endcase
endfunction

// pipeline::j0, one row: s x_axis - (r_m > 0 ? u : -u) x_{axis_m}, exact @2M (J0 x for
// fp_project, J0 of a column of A for fp_jacobian).
function [A-1:0] j0_row;
    input [3*WB-1:0] x;
    input [1:0] axis;
    input negative;
    input [WB-1:0] coord;
    input [1:0] axis_m;
    input positive;
    reg [A-1:0] along, across;
    begin
        along = widen(at3(x, axis)) << M;
        across = mul(coord, at3(x, axis_m));
        j0_row = (negative ? -along : along) + (positive ? -across : across);
    end
endfunction

// wide::cmp_reals of two nonnegative normalised reals (ma, ea), (mb, eb): zero below
// everything, then by exponent, then by mantissa; {greater, less}.
function [1:0] real_cmp;
    input [WB-1:0] ma;
    input [31:0] ea;
    input [WB-1:0] mb;
    input [31:0] eb;
    begin
        if (ma == 0 || mb == 0) real_cmp = {mb == 0 && ma != 0, ma == 0 && mb != 0};
        else if (ea != eb) real_cmp = {$signed(ea) > $signed(eb), $signed(ea) < $signed(eb)};
        else real_cmp = {$signed(ma) > $signed(mb), $signed(ma) < $signed(mb)};
    end
endfunction

// Face::axes of a face code: {major, s_axis, s_negative, t_axis, t_negative}.
function [7:0] face_axes;
    input [2:0] face;
    case (face)
        3'd0: face_axes = {2'd0, 2'd2, 1'b1, 2'd1, 1'b1};
        3'd1: face_axes = {2'd0, 2'd2, 1'b0, 2'd1, 1'b1};
        3'd2: face_axes = {2'd1, 2'd0, 1'b0, 2'd2, 1'b0};
        3'd3: face_axes = {2'd1, 2'd0, 1'b0, 2'd2, 1'b1};
        3'd4: face_axes = {2'd2, 2'd0, 1'b0, 2'd1, 1'b1};
        default: face_axes = {2'd2, 2'd0, 1'b1, 2'd1, 1'b1};
    endcase
endfunction
/* verilator lint_on UNUSEDSIGNAL */
/* verilator lint_on VARHIDDEN */
