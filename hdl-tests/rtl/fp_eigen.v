// pipeline::eigen with Table<T> (steps 6-9, eq. 3, 12-20): K = F F^T exact @2M as a block
// (a, b, c), the pair ((c - a)/2, b) normalised with one more in the exponent, q its floor
// root @M, lambda1^2 = (a + c + q)/2 (a wide sum), det K from F's 2x2 minors (all six with
// BUMP, else the first) normalised, squared and summed, lambda2^2 = min(lambda1^2,
// max(0, det / lambda1^2)); r1 from the T-entry table (Table::major), (0, 1) and isotropic
// when the pair is zero. PIPE = 1: the root and the quotient pipelined (mx_sqrt, mx_quot),
// every output eigen_clocks(PIPE) clocks after f (mx_functions.vh); PIPE = 0: combinational.
module fp_eigen #(parameter WB = 32, BUMP = 1, T = 10, PIPE = 0) (
    /* verilator lint_off UNUSEDSIGNAL */  // PIPE = 0 reads no clock
    input             clk,
    /* verilator lint_on UNUSEDSIGNAL */
    input  [8*WB-1:0] f_m,
    input  [31:0]     f_e,
    output [3*WB-1:0] k_m,
    output [31:0]     k_e,
    output [WB-1:0]   l1sq_m,
    output [31:0]     l1sq_e,
    output [WB-1:0]   l2sq_m,
    output [31:0]     l2sq_e,
    output [2*WB-1:0] major,
    output [8:0]      flags
);
    `include "mx_functions.vh"
    localparam COLS = BUMP ? 4 : 2;
    localparam MINORS = BUMP ? 6 : 1;
    // The root and lambda1^2 at clock R (suffix _r), the ratio and every output at R + Q (_o).
    localparam integer R = root_clocks(PIPE), Q = quot_clocks(PIPE);

    // ---- core/src/table.rs in i128: sin (or cos) of num * 45 / (T - 1) degrees in Q62
    // (angle_q62, sin_cos_q62's 24 Taylor terms with floor shifts and truncating divisions,
    // clamp_q62), then Num::constant at the mantissa point (round to nearest, ties up).
    localparam signed [127:0] ONE_Q62 = 128'sd1 <<< 62;
    localparam signed [127:0] PI_Q62 = 128'sh0000_0000_0000_0000_c90f_daa2_2168_c235;
    function signed [127:0] table_q62;
        input integer num;
        input want_cos;
        reg signed [127:0] x, x2, s, c, s_term, c_term, d;
        integer n;
        begin
            // Every divisor goes through a 128-bit reg: iverilog 11's elaboration-time
            // evaluation divides a wide signed value by an integer expression wrongly.
            d = {96'b0, T[31:0]};
            d = 4 * (d - 1);
            x = PI_Q62 * num / d;
            x2 = (x * x) >>> 62;
            s = 0;
            c = 0;
            s_term = x;
            c_term = ONE_Q62;
            for (n = 0; n < 24; n = n + 1) begin
                s = s + s_term;
                c = c + c_term;
                d = (2 * n + 2) * (2 * n + 3);
                s_term = -((s_term * x2) >>> 62) / d;
                d = (2 * n + 1) * (2 * n + 2);
                c_term = -((c_term * x2) >>> 62) / d;
            end
            table_q62 = want_cos ? c : s;
            if (table_q62 > ONE_Q62) table_q62 = ONE_Q62;
            else if (table_q62 < -ONE_Q62) table_q62 = -ONE_Q62;
        end
    endfunction
    // ((2 bits >> (62 - M)) + 1) >> 1 is the core's (bits >> (61 - M) + 1) >> 1 for M < 62
    // and bits itself for M = 62.
    /* verilator lint_off UNUSEDSIGNAL */
    function [WB-1:0] q62_word;
        input signed [127:0] bits;
        reg signed [127:0] raw;
        begin
            raw = (((bits <<< 1) >>> (62 - M)) + 1) >>> 1;
            q62_word = raw[WB-1:0];
        end
    endfunction
    /* verilator lint_on UNUSEDSIGNAL */

    // ---- K = F F^T ----
    reg [A-1:0] a, b, c;
    integer j;
    always @* begin
        {a, b, c} = 0;
        for (j = 0; j < COLS; j = j + 1) begin
            a = a + mul(f_m[j*WB +: WB], f_m[j*WB +: WB]);
            b = b + mul(f_m[j*WB +: WB], f_m[(4+j)*WB +: WB]);
            c = c + mul(f_m[(4+j)*WB +: WB], f_m[(4+j)*WB +: WB]);
        end
    end
    wire [31:0] ke = e_add(f_e, f_e);
    wire [3*WB-1:0] k_m_c;
    wire [31:0] k_e_c;
    mx_normalise #(.WB(WB), .N(3), .FRAC(2 * M)) k_norm (.a({c, b, a}), .e(ke), .m(k_m_c), .m_e(k_e_c));

    // ---- the pair (d, b2) = ((c - a)/2, b), q, lambda1^2 ----
    wire [2*WB-1:0] pair;
    wire [31:0] pair_e;
    mx_normalise #(.WB(WB), .N(2), .FRAC(2 * M)) pair_norm (.a({b, pow2(c - a, -1)}), .e(e_add(ke, 1)), .m(pair),
                                                            .m_e(pair_e));
    wire [WB-1:0] d = pair[0 +: WB], b2 = pair[WB +: WB];
    wire [WB-1:0] q;
    mx_sqrt #(.WB(WB), .STEP(root_step(PIPE))) q_root (.clk(clk), .a(mul(d, d) + mul(b2, b2)), .root(q));
    wire [A-1:0] c_r, a_r;
    wire [31:0] pair_e_r, ke_r;
    fp_delay #(.W(2*A+64), .N(R)) to_root (.clk(clk), .d({c, a, pair_e, ke}), .q({c_r, a_r, pair_e_r, ke_r}));
    wire [A-1:0] l1_sum;
    wire [31:0] l1_sum_e;
    mx_sum #(.WB(WB), .N(3)) l1_terms (.a({widen(q) << (M - 3), pow2(c_r, -3), pow2(a_r, -3)}),
                                       .e({pair_e_r, ke_r, ke_r}), .s(l1_sum), .s_e(l1_sum_e));
    wire [WB-1:0] l1sq_m_r;
    wire [31:0] l1sq_e_r;
    mx_normalise #(.WB(WB), .N(1), .FRAC(TF)) l1_norm (.a(l1_sum), .e(e_add(l1_sum_e, -1)), .m(l1sq_m_r),
                                                      .m_e(l1sq_e_r));

    // ---- det K and lambda2^2 ----
    function [A-1:0] minor;
        input [8*WB-1:0] x;
        input integer i0, i1;
        minor = mul(x[i0*WB +: WB], x[(4+i1)*WB +: WB]) - mul(x[i1*WB +: WB], x[(4+i0)*WB +: WB]);
    endfunction
    wire [MINORS*A-1:0] minors;
    generate
        if (BUMP) begin : six
            assign minors = {minor(f_m, 2, 3), minor(f_m, 1, 3), minor(f_m, 1, 2), minor(f_m, 0, 3), minor(f_m, 0, 2),
                              minor(f_m, 0, 1)};
        end else begin : one
            assign minors = minor(f_m, 0, 1);
        end
    endgenerate
    wire [MINORS*WB-1:0] mn;
    wire [31:0] mn_e;
    mx_normalise #(.WB(WB), .N(MINORS), .FRAC(2 * M)) mn_norm (.a(minors), .e(ke), .m(mn), .m_e(mn_e));
    reg [A-1:0] mn_sq;
    always @* begin
        mn_sq = 0;
        for (j = 0; j < MINORS; j = j + 1) mn_sq = mn_sq + mul(mn[j*WB +: WB], mn[j*WB +: WB]);
    end
    wire [WB-1:0] det_m;
    wire [31:0] det_e;
    mx_normalise #(.WB(WB), .N(1), .FRAC(2 * M)) det_norm (.a(mn_sq), .e(e_add(mn_e, mn_e)), .m(det_m), .m_e(det_e));
    wire [WB-1:0] det_m_r, ratio_q, ratio_m;
    wire [31:0] ratio_e, det_e_o;
    fp_delay #(.W(WB), .N(R)) det_to_quotient (.clk(clk), .d(det_m), .q(det_m_r));
    mx_quot #(.WB(WB), .STEP(quot_step(PIPE))) ratio (.clk(clk), .n(widen(det_m_r) << M), .d(l1sq_m_r), .q(ratio_q));
    fp_delay #(.W(32), .N(R + Q)) det_to_ratio (.clk(clk), .d(det_e), .q(det_e_o));
    fp_delay #(.W(WB+32), .N(Q)) l1_to_ratio (.clk(clk), .d({l1sq_m_r, l1sq_e_r}), .q({l1sq_m, l1sq_e}));
    mx_normalise #(.WB(WB), .N(1), .FRAC(M)) ratio_norm (.a(widen(ratio_q)), .e(e_sub(det_e_o, l1sq_e)), .m(ratio_m),
                                                        .m_e(ratio_e));
    wire [WB-1:0] pos_m = ratio_m[WB-1] ? {WB{1'b0}} : ratio_m;
    wire [31:0] pos_e = ratio_m[WB-1] ? 32'd0 : ratio_e;
    wire above = real_cmp(pos_m, pos_e, l1sq_m, l1sq_e) == 2'b10;
    wire l1_zero = l1sq_m == 0;
    assign l2sq_m = l1_zero ? {WB{1'b0}} : above ? l1sq_m : pos_m;
    assign l2sq_e = l1_zero ? 32'd0 : above ? l1sq_e : pos_e;

    // ---- Table::major: entry j = #{k < T-1 : |b2| cos 2g_k > |d| sin 2g_k} (monotone in k,
    // so the count is the binary search's result) ----
    wire [WB-1:0] ad = narrow(magnitude(d)), ab = narrow(magnitude(b2));
    wire [T*WB-1:0] sin_tab, cos_tab;
    wire [T-2:0] passes;
    genvar i;
    generate
        for (i = 0; i < T; i = i + 1) begin : tab
            localparam [WB-1:0] SIN = q62_word(table_q62(i, 1'b0));
            localparam [WB-1:0] COS = q62_word(table_q62(i, 1'b1));
            assign sin_tab[i*WB +: WB] = SIN;
            assign cos_tab[i*WB +: WB] = COS;
        end
        for (i = 0; i < T - 1; i = i + 1) begin : split
            localparam [WB-1:0] SPLIT_SIN = q62_word(table_q62(2 * i + 1, 1'b0));
            localparam [WB-1:0] SPLIT_COS = q62_word(table_q62(2 * i + 1, 1'b1));
            assign passes[i] = $signed(mul(ab, SPLIT_COS)) > $signed(mul(ad, SPLIT_SIN));
        end
    endgenerate
    reg [31:0] entry;
    always @* begin
        entry = 0;
        for (j = 0; j < T - 1; j = j + 1) entry = entry + {31'b0, passes[j]};
    end
    wire [WB-1:0] sin_j = sin_tab[entry*WB +: WB], cos_j = cos_tab[entry*WB +: WB];
    wire d_nonneg = !d[WB-1];
    wire [WB-1:0] sin_a = (b2[WB-1] == d_nonneg && b2 != 0) ? -sin_j : sin_j;
    wire isotropic = pair == 0;
    wire [2*WB-1:0] major_c = isotropic ? {int_word(1, M), {WB{1'b0}}} : d_nonneg ? {cos_j, sin_a} : {-sin_a, cos_j};
    wire isotropic_o;
    fp_delay #(.W(5*WB+33), .N(R + Q)) to_ratio (.clk(clk), .d({k_m_c, k_e_c, major_c, isotropic}),
                                                 .q({k_m, k_e, major, isotropic_o}));
    assign flags = {3'b0, isotropic_o, 5'b0};  // isotropic
endmodule
