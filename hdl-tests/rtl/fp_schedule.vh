// fp_datapath's schedule from its stages' clocks (mx_functions.vh; included after it, with SP
// = 1 for fp_pipe's datapath, 0 for fp_unit's, and BUMP): S_<stage> is the clock a stage's
// inputs arrive in (0: the datapath's inputs), D_<stage> the clock its outputs leave in, one
// register between stages; the footprint of clock c's inputs leaves in clock c + S_OUT.
/* verilator lint_off UNUSEDPARAM */
localparam integer S_FRAME = SP, D_FRAME = S_FRAME + (BUMP ? frame_clocks(SP) : 0);
localparam integer S_NORMAL = D_FRAME + SP, S_REFLECT = S_NORMAL + SP, S_DERIV = S_REFLECT + SP, S_FACE = S_DERIV + SP;
localparam integer D_FACE = S_FACE + face_clocks(SP), S_JACOBIAN = D_FACE + SP, S_TO_FACE = S_JACOBIAN + SP, S_FACTOR = S_TO_FACE + SP;
localparam integer D_FACTOR = S_FACTOR + factor_clocks(SP, BUMP), S_EIGEN = D_FACTOR + SP, D_EIGEN = S_EIGEN + eigen_clocks(SP);
localparam integer S_ASSEMBLY = D_EIGEN + SP, D_ASSEMBLY = S_ASSEMBLY + assembly_clocks(SP), S_OUT = D_ASSEMBLY + SP;
/* verilator lint_on UNUSEDPARAM */
