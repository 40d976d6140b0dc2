// pipeline::footprint as one combinational datapath (fp_datapath with PIPE = 0) with
// registered outputs: a new fragment every clock, its footprint one clock later (latency 1,
// the manifest's "unit_latency_cycles"); fp_pipe is the unit pipelined, with a handshake.
// Ports: the fields of unit.hex (hdl-tests/INTERFACE.md).
module fp_unit #(parameter WB = 32, CURVATURE = 1, BUMP = 1, ROTATION = 1, T = 10) (
    input                 clk,
    `include "fp_inputs.vh"
    `include "fp_outputs.vh"
);
    wire [`FP_FOOTPRINT_W-1:0] footprint;
    reg [`FP_FOOTPRINT_W-1:0] registered;
    /* verilator lint_off PINCONNECTEMPTY */  // every clock carries a fragment: no valid
    fp_datapath #(.WB(WB), .CURVATURE(CURVATURE), .BUMP(BUMP), .ROTATION(ROTATION), .T(T), .PIPE(0)) datapath (
        .clk(clk), .rst(1'b0), .in_valid(1'b1), .out_valid(),
        `include "fp_inputs_by_name.vh"
        .footprint(footprint));
    /* verilator lint_on PINCONNECTEMPTY */
    always @(posedge clk) registered <= footprint;
    assign `FP_FOOTPRINT = registered;
endmodule
