// The unit's output fields (fp_outputs.vh) packed into one bus of FP_FOOTPRINT_W bits, face
// in the lowest: fp_datapath's footprint output.
`ifndef FP_FOOTPRINT_VH
`define FP_FOOTPRINT_VH
`define FP_FOOTPRINT {flags, step, lod, probes_log2, major, axes_e, axes_m, k_e, k_m, uv, face}
`define FP_FOOTPRINT_W (12 * WB + 81)
`endif
