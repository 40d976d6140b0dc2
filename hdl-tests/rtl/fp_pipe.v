// The footprint unit for an FPGA clock: fp_datapath with a register after every stage, its
// operators pipelined, and an AXI4-Stream-style handshake. A fragment is taken when in_valid
// && in_ready at a rising edge of clk and its footprint offered (out_valid, held with the
// outputs until out_ready) from LATENCY clocks later (the datapath's S_OUT and one into the
// FIFO; the manifest's "pipe_latency_cycles"), in order, one fragment per clock (II = 1) while
// out_ready stays high. The datapath never stalls: its
// results enter a FIFO that holds every fragment in flight, and in_ready is low only while
// the fragments taken and not yet delivered would overfill it. rst (synchronous, high)
// empties the pipe. Ports: the fields of unit.hex (hdl-tests/INTERFACE.md) and the handshake.
module fp_pipe #(parameter WB = 32, CURVATURE = 1, BUMP = 1, ROTATION = 1, T = 10) (
    input             clk,
    input             rst,
    input             in_valid,
    output            in_ready,
    `include "fp_inputs.vh"
    output            out_valid,
    input             out_ready,
    `include "fp_outputs.vh"
);
    `include "mx_functions.vh"
    localparam integer SP = 1;
    `include "fp_schedule.vh"
    localparam integer OUT_W = `FP_FOOTPRINT_W;
    localparam integer LATENCY = S_OUT + 1;
    // 2^FIFO_LOG2 >= LATENCY + 1 entries: a full-rate stream never waits on in_ready.
    localparam integer FIFO_LOG2 = $clog2(LATENCY + 1);
    wire take = in_valid && in_ready;
    wire give = out_valid && out_ready;
    wire done_valid;
    wire [OUT_W-1:0] done;
    fp_datapath #(.WB(WB), .CURVATURE(CURVATURE), .BUMP(BUMP), .ROTATION(ROTATION), .T(T), .PIPE(1)) datapath (
        .clk(clk), .rst(rst), .in_valid(take), .out_valid(done_valid),
        `include "fp_inputs_by_name.vh"
        .footprint(done));

    reg [OUT_W-1:0] fifo [0:(1<<FIFO_LOG2)-1];
    reg [FIFO_LOG2-1:0] wr, rd;
    reg [FIFO_LOG2:0] pending;  // taken, not yet given
    reg [FIFO_LOG2:0] stored;   // in the FIFO
    always @(posedge clk) begin
        if (done_valid) fifo[wr] <= done;
        if (rst) begin
            {wr, rd, pending, stored} <= 0;
        end else begin
            wr <= wr + {{FIFO_LOG2-1{1'b0}}, done_valid};
            rd <= rd + {{FIFO_LOG2-1{1'b0}}, give};
            pending <= pending + {{FIFO_LOG2{1'b0}}, take} - {{FIFO_LOG2{1'b0}}, give};
            stored <= stored + {{FIFO_LOG2{1'b0}}, done_valid} - {{FIFO_LOG2{1'b0}}, give};
        end
    end
    assign in_ready = !pending[FIFO_LOG2];
    assign out_valid = stored != 0;
    assign `FP_FOOTPRINT = fifo[rd];
endmodule
