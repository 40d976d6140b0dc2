// pipeline::assembly: the semi-axes lambda_i = wide::sqrt(lambda_i^2), as one block (the
// axes output), and pipeline::assemble (step 10) of them: N = 2^probes_log2 the smallest
// power of two p <= max_aniso with p max(L2, 1) >= max(L1, 1) (aniso_clamped when none),
// lod = log2 max(L2, L1 / max_aniso) (0 up to one texel, by Num::log2_mantissa; lod_clamped
// at log2 face size), step = (lambda1 / N) r1 @P (pipeline::plain: floor, saturated beyond
// 32); L = lambda face_size / 2.
module fp_assembly #(parameter WB = 32) (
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
    localparam LOD_BITS = (P < 12) ? P : 12;  // pipeline::lod_bits

    // Num::log2_mantissa(m, LOD_BITS, P): the squaring recurrence on y = 2m.
    function [WB-1:0] log2_mantissa;
        input [WB-1:0] m;
        reg [A-1:0] y, t, out;
        integer b;
        begin
            y = widen(m);
            out = -(sext32(1) << P);
            for (b = 1; b <= LOD_BITS; b = b + 1) begin
                t = (y * y) >> (M - 1);
                if (t >= (sext32(1) << M)) begin
                    y = t >> 1;
                    out = out + (sext32(1) << (P - b));
                end else begin
                    y = t;
                end
            end
            log2_mantissa = out[WB-1:0];
        end
    endfunction

    // pipeline::plain of a term (a, e) @P: {saturated, word}.
    function [WB:0] plain;
        input [A-1:0] t_a;
        input [31:0] t_e;
        reg [A-1:0] x;
        begin
            x = pow2(t_a, t_e + P - TF);
            if (t_a == 0) plain = 0;
            else if ($signed(wide_lead(t_a, t_e)) >= 5) plain = {1'b1, saturated(t_a[A-1])};
            else plain = {1'b0, narrow(x)};
        end
    endfunction

    // The semi-axes (pipeline::assembly; Real::wide: a mantissa as a term @T).
    wire [WB-1:0] r1, r2;
    wire [31:0] r1_e, r2_e;
    mx_wide_sqrt #(.WB(WB)) sqrt1 (.a(widen(l1sq_m) << (TF - M)), .e(l1sq_e), .m(r1), .m_e(r1_e));
    mx_wide_sqrt #(.WB(WB)) sqrt2 (.a(widen(l2sq_m) << (TF - M)), .e(l2sq_e), .m(r2), .m_e(r2_e));
    mx_block_of #(.WB(WB), .N(2)) axes (.a({widen(r2) << (TF - M), widen(r1) << (TF - M)}), .e({r2_e, r1_e}),
                                        .m(axes_m), .m_e(axes_e));

    // Texels L1, L2 (times 2^(fs - 1)), clamped below at one (Real::one, 1/2 2^1); normalised
    // reals compare by exponent, then mantissa, and lead at e - 1.
    wire [31:0] fs32 = {27'b0, fs}, ma32 = {27'b0, ma};
    wire [31:0] l1_e = e_add(r1_e, fs32 - 1), l2_e = e_add(r2_e, fs32 - 1);
    wire [WB-1:0] one = int_word(1, M - 1);
    wire c1_one = real_cmp(r1, l1_e, one, 1) == 2'b01, c2_one = real_cmp(r2, l2_e, one, 1) == 2'b01;
    wire [WB-1:0] c1 = c1_one ? one : r1, c2 = c2_one ? one : r2;
    wire [31:0] c1_e = c1_one ? 32'd1 : l1_e, c2_e = c2_one ? 32'd1 : l2_e;
    wire [31:0] k0_diff = e_sub(e_sub(c1_e, 1), e_sub(c2_e, 1));
    wire [31:0] k0 = k0_diff[31] ? 32'd0 : k0_diff;
    wire [31:0] k = (real_cmp(c2, e_add(c2_e, k0), c1, c1_e) == 2'b01) ? e_add(k0, 1) : k0;
    wire aniso_clamped = $signed(k) > $signed(ma32);
    wire [31:0] probes = aniso_clamped ? ma32 : k;
    assign probes_log2 = probes[4:0];

    // lod = log2 max(L2, L1 / max_aniso) = e + log2 m of that real.
    wire [31:0] s1_e = e_add(l1_e, -ma32);
    wire arg_major = real_cmp(r2, l2_e, r1, s1_e) == 2'b01;
    wire [WB-1:0] lm = arg_major ? r1 : r2;
    wire [31:0] le = arg_major ? s1_e : l2_e;
    wire [WB-1:0] fs_word = int_word(fs32, P);
    wire [WB-1:0] log2 = int_word(le, P) + log2_mantissa(lm);
    wire above_one = real_cmp(lm, le, one, 1) == 2'b10;
    wire lod_clamped = above_one && ($signed(le) > $signed(fs32 + 1) || $signed(log2) > $signed(fs_word));
    assign lod = !above_one ? {WB{1'b0}} : lod_clamped ? fs_word : log2;

    // step = plain(lambda1 r1_i 2^-N).
    wire [31:0] step_e = e_add(r1_e, -probes);
    wire [WB:0] s0 = plain(pow2(mul(r1, major[0 +: WB]), -3), step_e);
    wire [WB:0] s1 = plain(pow2(mul(r1, major[WB +: WB]), -3), step_e);
    assign step = {s1[WB-1:0], s0[WB-1:0]};
    //             lod_clamped  aniso_clamped                    saturated
    assign flags = {1'b0, lod_clamped, aniso_clamped, 5'b0, s0[WB] | s1[WB]};
endmodule
