// N clocks of delay of a W-bit value (N = 0: a wire), no reset: the pipeline registers of
// fp_datapath, which fp_pipe's valid bits qualify.
module fp_delay #(parameter W = 1, N = 1) (
    /* verilator lint_off UNUSEDSIGNAL */  // N = 0 reads no clock
    input          clk,
    /* verilator lint_on UNUSEDSIGNAL */
    input  [W-1:0] d,
    output [W-1:0] q
);
    generate
        if (N == 0) begin : wire_through
            assign q = d;
        end else begin : registered
            reg [N*W-1:0] line;
            if (N == 1) begin : one
                always @(posedge clk) line <= d;
            end else begin : more
                always @(posedge clk) line <= {line[(N-1)*W-1:0], d};
            end
            assign q = line[(N-1)*W +: W];
        end
    endgenerate
endmodule
