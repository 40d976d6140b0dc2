/* verilator lint_off DECLFILENAME */  // the primitives share one file
// The mixed pipeline's block and term primitives (core/src/mixed/wide.rs and the block
// helpers of core/src/mixed/pipeline.rs), combinational. Accumulator i of a packed bus is
// a[i*2*WB +: 2*WB], its exponent (for terms) e[i*32 +: 32].

// pipeline::block (Num::normalise, then the exponent e + k, saturating): N accumulators @FRAC
// as a block; all zero gives the zero block (m = 0, e = 0).
module mx_normalise #(parameter WB = 32, N = 3, FRAC = 2 * (WB - 2)) (
    input      [N*2*WB-1:0] a,
    input      [31:0]       e,
    output reg [N*WB-1:0]   m,
    output reg [31:0]       m_e
);
    `include "mx_functions.vh"
    reg [A-1:0] bits, x;
    reg [31:0] shift;
    reg nonzero;
    integer i;
    always @* begin
        bits = 0;
        nonzero = 1'b0;
        for (i = 0; i < N; i = i + 1) begin
            bits = bits | (a[i*A +: A] ^ {A{a[i*A+A-1]}});
            nonzero = nonzero | (a[i*A +: A] != 0);
        end
        shift = msb(bits) + 1 - M;
        for (i = 0; i < N; i = i + 1) begin
            if (shift[31]) x = a[i*A +: A] << -shift;
            else x = $signed(a[i*A +: A]) >>> shift;
            m[i*WB +: WB] = nonzero ? narrow(x) : {WB{1'b0}};
        end
        m_e = nonzero ? e_add(e, shift + M - FRAC) : 32'd0;
    end
endmodule

// wide::common_exp and wide::aligned: the largest exponent among the nonzero terms (0 if
// all are zero) and every term floor-shifted to it. The largest is found by a tree of
// pairwise maxima (log2 N compares deep, not N).
module mx_align #(parameter WB = 32, N = 2) (
    input      [N*2*WB-1:0] a,
    input      [N*32-1:0]   e,
    output reg [N*2*WB-1:0] aligned,
    output reg [31:0]       exp
);
    `include "mx_functions.vh"
    // Term i's exponent and whether it is nonzero; after the pass of span s, slot i (i a
    // multiple of 2s) holds the largest of terms i .. i + 2s - 1.
    reg [N*32-1:0] top;
    reg [N-1:0] found;
    reg [31:0] d;
    integer i, span;
    always @* begin
        top = e;
        for (i = 0; i < N; i = i + 1) found[i] = a[i*A +: A] != 0;
        for (span = 1; span < N; span = 2 * span)
            for (i = 0; i + span < N; i = i + 2 * span)
                if (found[i + span] && (!found[i] || $signed(top[(i+span)*32 +: 32]) > $signed(top[i*32 +: 32]))) begin
                    top[i*32 +: 32] = top[(i+span)*32 +: 32];
                    found[i] = 1'b1;
                end
        exp = found[0] ? top[0 +: 32] : 32'd0;
        for (i = 0; i < N; i = i + 1) begin
            d = e_sub(exp, e[i*32 +: 32]);
            aligned[i*A +: A] = shr(a[i*A +: A], d[31] ? 32'd0 : d);
        end
    end
endmodule

// wide::sum: the terms aligned and added.
module mx_sum #(parameter WB = 32, N = 2) (
    input      [N*2*WB-1:0] a,
    input      [N*32-1:0]   e,
    output reg [2*WB-1:0]   s,
    output     [31:0]       s_e
);
    `include "mx_functions.vh"
    wire [N*A-1:0] aligned;
    mx_align #(.WB(WB), .N(N)) align (.a(a), .e(e), .aligned(aligned), .exp(s_e));
    integer i;
    always @* begin
        s = 0;
        for (i = 0; i < N; i = i + 1) s = s + aligned[i*A +: A];
    end
endmodule

// wide::normalise (pipeline::block_of): the terms aligned and normalised into one block.
module mx_block_of #(parameter WB = 32, N = 2) (
    input  [N*2*WB-1:0] a,
    input  [N*32-1:0]   e,
    output [N*WB-1:0]   m,
    output [31:0]       m_e
);
    `include "mx_functions.vh"
    wire [N*A-1:0] aligned;
    wire [31:0] exp;
    mx_align #(.WB(WB), .N(N)) align (.a(a), .e(e), .aligned(aligned), .exp(exp));
    mx_normalise #(.WB(WB), .N(N), .FRAC(TF)) norm (.a(aligned), .e(exp), .m(m), .m_e(m_e));
endmodule

// pipeline::add_groups: two groups of accumulators @T with one exponent each, the smaller
// group floor-shifted to the larger exponent (an all-zero group does not count), added and
// normalised.
module mx_add_groups #(parameter WB = 32, N = 3) (
    input      [N*2*WB-1:0] a,
    input      [31:0]       ea,
    input      [N*2*WB-1:0] b,
    input      [31:0]       eb,
    output     [N*WB-1:0]   m,
    output     [31:0]       m_e
);
    `include "mx_functions.vh"
    localparam [31:0] ALL = 32'hffff_ffff;  // u32::MAX: a shift that leaves only the sign
    reg [31:0] exp, sa, sb;
    reg [N*A-1:0] s;
    integer i;
    always @* begin
        if (b == 0) {exp, sa, sb} = {ea, 32'd0, ALL};
        else if (a == 0) {exp, sa, sb} = {eb, ALL, 32'd0};
        else if ($signed(ea) >= $signed(eb)) {exp, sa, sb} = {ea, 32'd0, e_sub(ea, eb)};
        else {exp, sa, sb} = {eb, e_sub(eb, ea), 32'd0};
        for (i = 0; i < N; i = i + 1) s[i*A +: A] = shr(a[i*A +: A], sa) + shr(b[i*A +: A], sb);
    end
    mx_normalise #(.WB(WB), .N(N), .FRAC(TF)) norm (.a(s), .e(exp), .m(m), .m_e(m_e));
endmodule

// wide::sqrt of a nonnegative term (a, e): normalised to m 2^(k - M), the radicand m 2^M
// (k even) or m 2^(M+1) (k odd), its floor root (mx_sqrt, STEP digits per clock) with
// exponent (k - odd) / 2, normalised; clocks(WB, STEP) clocks from (a, e) to (m, m_e).
module mx_wide_sqrt #(parameter WB = 32, STEP = 0) (
    input             clk,
    input  [2*WB-1:0] a,
    input  [31:0]     e,
    output [WB-1:0]   m,
    output [31:0]     m_e
);
    `include "mx_functions.vh"
    wire [WB-1:0] n;
    wire [31:0] k;
    mx_normalise #(.WB(WB), .N(1), .FRAC(TF)) norm (.a(a), .e(e), .m(n), .m_e(k));
    wire [WB-1:0] root;
    mx_sqrt #(.WB(WB), .STEP(STEP)) digits (.clk(clk), .a(widen(n) << (M + {31'b0, k[0]})), .root(root));
    wire [30:0] k_root;  // k's bits above the odd one, at the root
    fp_delay #(.W(31), .N(clocks(WB, STEP))) k_to_root (.clk(clk), .d(k[31:1]), .q(k_root));
    wire [31:0] half = {k_root[30], k_root};  // (k - odd) / 2
    mx_normalise #(.WB(WB), .N(1), .FRAC(M)) renorm (.a(widen(root)), .e(half), .m(m), .m_e(m_e));
endmodule

// mx_functions.vh's sqrt (Num::sqrt, WB root_digits) with a register after every STEP digits
// and after the last (STEP = 0: combinational), so the root of a arrives clocks(WB, STEP)
// clocks later.
module mx_sqrt #(parameter WB = 32, STEP = 0) (
    /* verilator lint_off UNUSEDSIGNAL */  // STEP = 0 reads no clock
    input             clk,
    /* verilator lint_on UNUSEDSIGNAL */
    input  [2*WB-1:0] a,
    output [WB-1:0]   root
);
    `include "mx_functions.vh"
    localparam integer C = clocks(WB, STEP);
    generate
        if (C == 0) begin : combinational
            assign root = sqrt(a);
        end else begin : pipelined
            // The state after clock c's digits at [c*SQW +: SQW] (c = 0 .. C-1), and its next value.
            reg [C*SQW-1:0] state, next;
            integer c;
            always @* begin
                next[0 +: SQW] = root_digits(root_start(a), group(0, WB, STEP));
                for (c = 1; c < C; c = c + 1)
                    next[c*SQW +: SQW] = root_digits(state[(c-1)*SQW +: SQW], group(c, WB, STEP));
            end
            always @(posedge clk) state <= next;
            assign root = root_end(state[(C-1)*SQW +: SQW]);
        end
    endgenerate
endmodule

// mx_functions.vh's quot (Num::quotient, A quot_digits) with a register after every STEP digits
// and after the last (STEP = 0: combinational), so the quotient arrives clocks(A, STEP) clocks
// later.
module mx_quot #(parameter WB = 32, STEP = 0) (
    /* verilator lint_off UNUSEDSIGNAL */  // STEP = 0 reads no clock
    input             clk,
    /* verilator lint_on UNUSEDSIGNAL */
    input  [2*WB-1:0] n,
    input  [WB-1:0]   d,
    output [WB-1:0]   q
);
    `include "mx_functions.vh"
    localparam integer C = clocks(A, STEP);
    generate
        if (C == 0) begin : combinational
            assign q = quot(n, d);
        end else begin : pipelined
            // The state after clock c's digits at [c*QW +: QW] (c = 0 .. C-1), and its next value.
            reg [C*QW-1:0] state, next;
            integer c;
            always @* begin
                next[0 +: QW] = quot_digits(quot_start(n, d), group(0, A, STEP));
                for (c = 1; c < C; c = c + 1)
                    next[c*QW +: QW] = quot_digits(state[(c-1)*QW +: QW], group(c, A, STEP));
            end
            always @(posedge clk) state <= next;
            assign q = quot_end(state[(C-1)*QW +: QW]);
        end
    endgenerate
endmodule
