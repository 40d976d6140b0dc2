// A board-less top for place and route of fp_pipe: the unit's hundreds of input and output
// bits do not fit a package's pins, so the inputs come from a shift register fed by one pin
// and the outputs leave XOR-reduced through one register (every output bit stays live). The
// handshake's in_valid and out_ready are pins. Not part of the unit.
`include "fp_footprint.vh"
module pnr_top #(parameter WB = 16, CURVATURE = 1, BUMP = 0, ROTATION = 0, T = 10) (
    input      clk,
    input      rst,
    input      din,
    input      in_valid,
    input      out_ready,
    output     in_ready,
    output reg dout
);
    localparam integer IN_W = 36 * WB + 12 * 32, OUT_W = `FP_FOOTPRINT_W;
    reg [IN_W-1:0] in_bits;
    wire [OUT_W-1:0] out_bits;
    wire out_valid;
    always @(posedge clk) begin
        in_bits <= {in_bits[IN_W-2:0], din};
        dout <= out_valid && ^out_bits;
    end
    fp_pipe #(.WB(WB), .CURVATURE(CURVATURE), .BUMP(BUMP), .ROTATION(ROTATION), .T(T)) pipe (
        .clk(clk), .rst(rst), .in_valid(in_valid), .in_ready(in_ready),
        .v_m(in_bits[0 +: 3*WB]), .v_e(in_bits[3*WB +: 32]), .dv_dx_m(in_bits[3*WB+32 +: 3*WB]),
        .dv_dx_e(in_bits[6*WB+32 +: 32]), .dv_dy_m(in_bits[6*WB+64 +: 3*WB]), .dv_dy_e(in_bits[9*WB+64 +: 32]),
        .n_m(in_bits[9*WB+96 +: 3*WB]), .n_e(in_bits[12*WB+96 +: 32]), .dn_dx_m(in_bits[12*WB+128 +: 3*WB]),
        .dn_dx_e(in_bits[15*WB+128 +: 32]), .dn_dy_m(in_bits[15*WB+160 +: 3*WB]),
        .dn_dy_e(in_bits[18*WB+160 +: 32]), .h_m(in_bits[18*WB+192 +: 3*WB]), .h_e(in_bits[21*WB+192 +: 32]),
        .b_m(in_bits[21*WB+224 +: 2*WB]), .b_e(in_bits[23*WB+224 +: 32]), .rough_m(in_bits[23*WB+256 +: 3*WB]),
        .rough_e(in_bits[26*WB+256 +: 32]), .a(in_bits[26*WB+288 +: 9*WB]), .face_size_log2(in_bits[35*WB+288 +: 32]),
        .max_aniso_log2(in_bits[35*WB+320 +: 32]), .rho_m(in_bits[35*WB+352 +: WB]), .rho_e(in_bits[36*WB+352 +: 32]),
        .out_valid(out_valid), .out_ready(out_ready),
        .face(out_bits[0 +: 3]), .uv(out_bits[3 +: 2*WB]), .k_m(out_bits[3+2*WB +: 3*WB]),
        .k_e(out_bits[3+5*WB +: 32]), .axes_m(out_bits[35+5*WB +: 2*WB]), .axes_e(out_bits[35+7*WB +: 32]),
        .major(out_bits[67+7*WB +: 2*WB]), .probes_log2(out_bits[67+9*WB +: 5]), .lod(out_bits[72+9*WB +: WB]),
        .step(out_bits[72+10*WB +: 2*WB]), .flags(out_bits[72+12*WB +: 9]));
endmodule
