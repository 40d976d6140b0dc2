// pipeline::assembly: the semi-axes lambda_i = wide::sqrt(lambda_i^2), as one block (the
// axes output), and pipeline::assemble (step 10) of them: N = 2^probes_log2 the smallest
// power of two p <= max_aniso with p max(L2, 1) >= max(L1, 1) (aniso_clamped when none),
// lod = log2 max(L2, L1 / max_aniso) (0 up to one texel, by Num::log2_mantissa; lod_clamped
// at log2 face size), step = (lambda1 / N) r1 @P (pipeline::plain: floor, saturated beyond
// 32); L = lambda face_size / 2. PIPE = 1: the roots pipelined (mx_wide_sqrt) and a register
// after each of the first three levels after them, every output assembly_clocks(PIPE) clocks
// after the inputs (mx_functions.vh); PIPE = 0: combinational.
module fp_assembly #(parameter WB = 32, PIPE = 0) (
    /* verilator lint_off UNUSEDSIGNAL */  // PIPE = 0 reads no clock
    input             clk,
    /* verilator lint_on UNUSEDSIGNAL */
    input  [WB-1:0]   l1sq_m,
    input  [31:0]     l1sq_e,
    input  [WB-1:0]   l2sq_m,
    input  [31:0]     l2sq_e,
    input  [2*WB-1:0] major,
    input  [4:0]      fs,
    input  [4:0]      ma,
    output [2*WB-1:0] axes_m,
    output [31:0]     axes_e,
    output [4:0]      probes_log2,
    output [WB-1:0]   lod,
    output [2*WB-1:0] step,
    output [8:0]      flags
);
    `include "mx_functions.vh"
    localparam integer LOD_BITS = (P < 12) ? P : 12;  // pipeline::lod_bits

    // ---- num.rs LOG2_Q30: log2(1 + j/64) in Q30, j = 0..64, computed at elaboration as the
    // core computes it: the squaring recurrence on y = 1 + j/64 in Q62 (each squaring doubles
    // log2 y, a carry past 2 is one bit) to 40 bits, rounded to nearest at 30 (entry 64: 1).
    localparam integer LOG2_INDEX_BITS = 6;  // num.rs LOG2_INDEX_BITS: 64 segments of [1, 2)
    localparam integer LOG2_SEGMENTS = 1 << LOG2_INDEX_BITS;
    // 128-bit constants as regs' operands throughout: no integer-sized subexpression to trip
    // iverilog 11's elaboration-time evaluation of wide constant functions (INTERFACE.md).
    localparam [127:0] Q62_ONE = 128'd1 << 62, Q62_TWO = 128'd2 << 62, Q40_ONE = 128'd1 << 40;
    localparam [127:0] Q40_HALF_ULP = 128'd1 << 9;  // rounds Q40 to Q30
    /* verilator lint_off UNUSEDSIGNAL */
    function [31:0] log2_q30;
        input integer j;
        reg [127:0] y, q40, jj;
        integer b;
        begin
            jj = 0;
            jj[31:0] = j;
            y = Q62_ONE + (jj << (62 - LOG2_INDEX_BITS));
            q40 = 0;
            if (j == LOG2_SEGMENTS) begin
                q40 = Q40_ONE;
            end else begin
                for (b = 0; b < 40; b = b + 1) begin
                    y = (y * y) >> 62;
                    q40 = q40 << 1;
                    if (y >= Q62_TWO) begin
                        y = y >> 1;
                        q40 = q40 | 128'd1;
                    end
                end
            end
            q40 = (q40 + Q40_HALF_ULP) >> 10;
            log2_q30 = q40[31:0];
        end
    endfunction
    /* verilator lint_on UNUSEDSIGNAL */
    wire [(LOG2_SEGMENTS+1)*32-1:0] log2_table;
    genvar g;
    generate
        for (g = 0; g <= LOG2_SEGMENTS; g = g + 1) begin : log2_entry
            localparam [31:0] Q30 = log2_q30(g);
            assign log2_table[g*32 +: 32] = Q30;
        end
    endgenerate

    // Num::log2_mantissa(m, LOD_BITS, P) of m in [1/2, 1) @M: t = 2m - 1 @M, the table entry
    // of t's top LOG2_INDEX_BITS bits and the chord to the next, @Q = P + 8 (table entries
    // floor-shifted there), minus 1, floored to LOD_BITS fraction bits, @P.
    localparam integer LQ = P + 8;                   // q
    localparam integer LOW = M - LOG2_INDEX_BITS;    // bits of t below the index
    function [WB-1:0] log2_mantissa;
        input [WB-1:0] m;
        input [(LOG2_SEGMENTS+1)*32-1:0] tab;
        reg [A-1:0] t, top, y0, y1, chord, l;
        reg [LOG2_INDEX_BITS-1:0] i;
        begin
            t = (widen(m) << 1) - (sext32(1) << M);
            top = shr(t, LOW);  // as usize, then min(63): a negative t (no m in [1/2, 1)) gives 63
            i = (top[A-1:LOG2_INDEX_BITS] != 0) ? {LOG2_INDEX_BITS{1'b1}} : top[LOG2_INDEX_BITS-1:0];
            y0 = pow2(sext32(tab[i*32 +: 32]), LQ - 30);
            y1 = pow2(sext32(tab[(i+1)*32 +: 32]), LQ - 30);
            chord = shr((y1 - y0) * (t & ((sext32(1) << LOW) - 1)), LOW);
            l = y0 + chord - (sext32(1) << LQ);
            log2_mantissa = narrow(shr(l, LQ - LOD_BITS) << (P - LOD_BITS));
        end
    endfunction

    // pipeline::plain of a term (a, e) @P: {saturated, word}.
    function [WB:0] plain;
        input [A-1:0] t_a;
        input [31:0] t_e;
        reg [A-1:0] x;
        begin
            x = pow2(t_a, e_add(t_e, P - TF));
            if (t_a == 0) plain = 0;
            else if ($signed(wide_lead(t_a, t_e)) >= 5) plain = {1'b1, saturated(t_a[A-1])};
            else plain = {1'b0, narrow(x)};
        end
    endfunction

    // The semi-axes (pipeline::assembly; Real::wide: a mantissa as a term @T), and the other
    // inputs taken to them. Four levels after the roots, a register after each of the first
    // three (PIPE = 1): the roots' results; the texels, their clamps, the lod's argument, the
    // step's products and the axes block; the probe count and the lod's log2; the step and
    // the lod's clamp.
    localparam integer L = level_clocks(PIPE);
    wire [WB-1:0] r1_0, r2_0, r1, r2;
    wire [31:0] r1_e_0, r2_e_0, r1_e, r2_e;
    mx_wide_sqrt #(.WB(WB), .STEP(root_step(PIPE))) sqrt1 (.clk(clk), .a(widen(l1sq_m) << (TF - M)), .e(l1sq_e),
                                                           .m(r1_0), .m_e(r1_e_0));
    mx_wide_sqrt #(.WB(WB), .STEP(root_step(PIPE))) sqrt2 (.clk(clk), .a(widen(l2sq_m) << (TF - M)), .e(l2sq_e),
                                                           .m(r2_0), .m_e(r2_e_0));
    fp_delay #(.W(2*WB+64), .N(L)) roots (.clk(clk), .d({r1_0, r1_e_0, r2_0, r2_e_0}), .q({r1, r1_e, r2, r2_e}));
    wire [2*WB-1:0] major_r;
    wire [4:0] fs_r, ma_r;
    fp_delay #(.W(2*WB+10), .N(root_clocks(PIPE) + L)) to_roots (.clk(clk), .d({major, fs, ma}),
                                                                 .q({major_r, fs_r, ma_r}));
    wire [2*WB-1:0] axes_m_r;
    wire [31:0] axes_e_r;
    mx_block_of #(.WB(WB), .N(2)) axes (.a({widen(r2) << (TF - M), widen(r1) << (TF - M)}), .e({r2_e, r1_e}),
                                        .m(axes_m_r), .m_e(axes_e_r));
    fp_delay #(.W(2*WB+32), .N(2*L)) axes_to_out (.clk(clk), .d({axes_m_r, axes_e_r}), .q({axes_m, axes_e}));

    // Level 1. Texels L1, L2 (times 2^(fs - 1)), clamped below at one (Real::one, 1/2 2^1);
    // normalised reals compare by exponent, then mantissa, and lead at e - 1.
    wire [31:0] fs32 = {27'b0, fs_r}, ma32 = {27'b0, ma_r};
    wire [31:0] l1_e = e_add(r1_e, fs32 - 1), l2_e = e_add(r2_e, fs32 - 1);
    wire [WB-1:0] one = int_word(1, M - 1);
    wire c1_one = real_cmp(r1, l1_e, one, 1) == 2'b01, c2_one = real_cmp(r2, l2_e, one, 1) == 2'b01;
    // lod = log2 max(L2, L1 / max_aniso) = e + log2 m of that real.
    wire [31:0] s1_e = e_add(l1_e, -ma32);
    wire arg_major = real_cmp(r2, l2_e, r1, s1_e) == 2'b01;
    // step = plain(lambda1 r1_i 2^-N): the products.
    wire [A-1:0] p0 = pow2(mul(r1, major_r[0 +: WB]), -3), p1 = pow2(mul(r1, major_r[WB +: WB]), -3);
    wire [WB-1:0] c1, c2, lm;
    wire [31:0] c1_e, c2_e, le, r1_e_2;
    wire [A-1:0] p0_2, p1_2;
    wire [4:0] fs_2, ma_2;
    fp_delay #(.W(3*WB+4*32+2*A+10), .N(L)) level1 (.clk(clk),
        .d({c1_one ? one : r1, c1_one ? 32'd1 : l1_e, c2_one ? one : r2, c2_one ? 32'd1 : l2_e,
            arg_major ? r1 : r2, arg_major ? s1_e : l2_e, r1_e, p0, p1, fs_r, ma_r}),
        .q({c1, c1_e, c2, c2_e, lm, le, r1_e_2, p0_2, p1_2, fs_2, ma_2}));

    // Level 2. N and its clamp; the lod's log2 and whether its real passes one.
    wire [31:0] ma32_2 = {27'b0, ma_2};
    wire [31:0] k0_diff = e_sub(e_sub(c1_e, 1), e_sub(c2_e, 1));
    wire [31:0] k0 = k0_diff[31] ? 32'd0 : k0_diff;
    wire [31:0] k = (real_cmp(c2, e_add(c2_e, k0), c1, c1_e) == 2'b01) ? e_add(k0, 1) : k0;
    wire aniso_2 = $signed(k) > $signed(ma32_2);
    wire [WB-1:0] log2_2 = int_word(le, P) + log2_mantissa(lm, log2_table);
    wire above_2 = real_cmp(lm, le, one, 1) == 2'b10;
    wire [31:0] probes, le_3, r1_e_3;
    wire [WB-1:0] log2;
    wire [A-1:0] p0_3, p1_3;
    wire [4:0] fs_3;
    wire aniso_clamped, above_one;
    fp_delay #(.W(32+1+WB+1+2*32+2*A+5), .N(L)) level2 (.clk(clk),
        .d({aniso_2 ? ma32_2 : k, aniso_2, log2_2, above_2, le, r1_e_2, p0_2, p1_2, fs_2}),
        .q({probes, aniso_clamped, log2, above_one, le_3, r1_e_3, p0_3, p1_3, fs_3}));
    assign probes_log2 = probes[4:0];

    // Level 3. The lod, clamped at log2 face size; the step.
    wire [31:0] fs32_3 = {27'b0, fs_3};
    wire [WB-1:0] fs_word = int_word(fs32_3, P);
    wire lod_clamped = above_one && ($signed(le_3) > $signed(fs32_3 + 1) || $signed(log2) > $signed(fs_word));
    assign lod = !above_one ? {WB{1'b0}} : lod_clamped ? fs_word : log2;
    wire [31:0] step_e = e_add(r1_e_3, -probes);
    wire [WB:0] s0 = plain(p0_3, step_e);
    wire [WB:0] s1 = plain(p1_3, step_e);
    assign step = {s1[WB-1:0], s0[WB-1:0]};
    //             lod_clamped  aniso_clamped                    saturated
    assign flags = {1'b0, lod_clamped, aniso_clamped, 5'b0, s0[WB] | s1[WB]};
endmodule
