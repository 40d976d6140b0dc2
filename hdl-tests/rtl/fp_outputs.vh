// The unit's output fields (unit.hex, hdl-tests/INTERFACE.md) as ports, the last of the
// port lists of fp_unit and fp_pipe (fp_footprint.vh packs them).
`include "fp_footprint.vh"
    output [2:0]      face,
    output [2*WB-1:0] uv,
    output [3*WB-1:0] k_m,
    output [31:0]     k_e,
    output [2*WB-1:0] axes_m,
    output [31:0]     axes_e,
    output [2*WB-1:0] major,
    output [4:0]      probes_log2,
    output [WB-1:0]   lod,
    output [2*WB-1:0] step,
    output [8:0]      flags
