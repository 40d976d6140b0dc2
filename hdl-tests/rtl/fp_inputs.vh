// The unit's input fields (unit.hex, hdl-tests/INTERFACE.md) as ports: included inside the
// port lists of fp_unit, fp_datapath and fp_pipe, each line ending in a comma.
    input  [3*WB-1:0] v_m,
    input  [31:0]     v_e,
    input  [3*WB-1:0] dv_dx_m,
    input  [31:0]     dv_dx_e,
    input  [3*WB-1:0] dv_dy_m,
    input  [31:0]     dv_dy_e,
    input  [3*WB-1:0] n_m,
    input  [31:0]     n_e,
    input  [3*WB-1:0] dn_dx_m,
    input  [31:0]     dn_dx_e,
    input  [3*WB-1:0] dn_dy_m,
    input  [31:0]     dn_dy_e,
    input  [3*WB-1:0] h_m,
    /* verilator lint_off UNUSEDSIGNAL */  // h's direction is all the frame reads
    input  [31:0]     h_e,
    /* verilator lint_on UNUSEDSIGNAL */
    input  [2*WB-1:0] b_m,
    input  [31:0]     b_e,
    input  [3*WB-1:0] rough_m,
    input  [31:0]     rough_e,
    input  [9*WB-1:0] a,               // rotation A, row-major: a00 at [0 +: WB]
    input  [31:0]     face_size_log2,  // unsigned, taken as at most 30
    input  [31:0]     max_aniso_log2,  // unsigned, taken as at most 16
    input  [WB-1:0]   rho_m,
    input  [31:0]     rho_e,
