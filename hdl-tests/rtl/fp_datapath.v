// pipeline::footprint: the mixed pipeline stage by stage for the effect set (CURVATURE, BUMP,
// ROTATION) and eigenvector table size T chosen at elaboration (a pipeline without an effect
// contains no hardware for it). PIPE = 0: one combinational datapath (fp_unit registers its
// outputs); PIPE = 1: a register after every stage and the operators inside the frame,
// face, factor, eigen and assembly stages pipelined (fp_schedule.vh: S_* the clock a stage's inputs arrive
// in, D_* the clock its outputs leave in; fp_delay takes each value to the clock that reads
// it), the footprint of the inputs of clock c at the outputs in clock c + S_OUT, no stalls
// (fp_pipe keeps the handshake). in_valid of clock c is out_valid of clock c + S_OUT (PIPE =
// 1; rst clears it in flight).
// Ports: the fields of unit.hex (hdl-tests/INTERFACE.md).
`include "fp_footprint.vh"
module fp_datapath #(parameter WB = 32, CURVATURE = 1, BUMP = 1, ROTATION = 1, T = 10, PIPE = 0) (
    /* verilator lint_off UNUSEDSIGNAL */  // PIPE = 0 reads no clock and no reset
    input             clk,
    input             rst,
    /* verilator lint_on UNUSEDSIGNAL */
    input             in_valid,
    output            out_valid,
    `include "fp_inputs.vh"
    output [`FP_FOOTPRINT_W-1:0] footprint
);
    `include "mx_functions.vh"
    localparam [8:0] SATURATED = 9'h001, DEGENERATE = 9'h002;
    localparam integer SP = PIPE;  // registers per stage
    `include "fp_schedule.vh"

    generate
        if (PIPE) begin : valid_line
            reg [S_OUT-1:0] valid;
            always @(posedge clk) valid <= rst ? {S_OUT{1'b0}} : {valid[S_OUT-2:0], in_valid};
            assign out_valid = valid[S_OUT-1];
        end else begin : combinational
            assign out_valid = in_valid;
        end
    endgenerate

    wire [4:0] fs = (face_size_log2 > 30) ? 5'd30 : face_size_log2[4:0];
    wire [4:0] ma = (max_aniso_log2 > 16) ? 5'd16 : max_aniso_log2[4:0];

    // Each group's base exponent drops out; the derivatives keep theirs relative to it.
    wire [31:0] dvx_e = e_sub(dv_dx_e, v_e), dvy_e = e_sub(dv_dy_e, v_e);
    wire [3*WB-1:0] dnx_m, dny_m;
    wire [31:0] dnx_e, dny_e;
    generate
        if (CURVATURE) begin : curved
            assign {dnx_m, dnx_e, dny_m, dny_e} = {dn_dx_m, e_sub(dn_dx_e, n_e), dn_dy_m, e_sub(dn_dy_e, n_e)};
        end else begin : flat
            assign {dnx_m, dnx_e, dny_m, dny_e} = 0;
        end
    endgenerate

    // Steps 1-2: the frame and the perturbed normal (bump only).
    wire [3*WB-1:0] n_fr, h_fr, n_no;
    fp_delay #(.W(6*WB), .N(S_FRAME)) to_frame (.clk(clk), .d({n_m, h_m}), .q({n_fr, h_fr}));
    fp_delay #(.W(3*WB), .N(S_NORMAL)) n_to_normal (.clk(clk), .d(n_m), .q(n_no));
    wire [2*WB-1:0] b_no;
    wire [31:0] b_e_no;
    fp_delay #(.W(2*WB+32), .N(S_NORMAL)) b_to_normal (.clk(clk), .d({b_m, b_e}), .q({b_no, b_e_no}));
    wire [3*WB-1:0] e1, e2, e1_no, e2_no, e1_de, e2_de, nmod_m;
    wire [31:0] nmod_e;
    wire [WB-1:0] n_len, n_len_no;
    wire [8:0] f_frame;
    generate
        if (BUMP) begin : bumped
            fp_frame #(.WB(WB), .PIPE(PIPE)) frame (.clk(clk), .n_m(n_fr), .h_m(h_fr), .e1(e1), .e2(e2), .n_len(n_len),
                                                    .flags(f_frame));
            fp_delay #(.W(7*WB), .N(S_NORMAL-D_FRAME)) frame_to_normal (.clk(clk), .d({e1, e2, n_len}),
                                                                           .q({e1_no, e2_no, n_len_no}));
            fp_normal #(.WB(WB)) normal (.n_m(n_no), .e1(e1_no), .e2(e2_no), .n_len(n_len_no), .b_m(b_no),
                                         .b_e(b_e_no), .n_mod_m(nmod_m), .n_mod_e(nmod_e));
        end else begin : smooth
            assign {e1, e2, n_len, f_frame, e1_no, e2_no, n_len_no} = 0;
            assign {nmod_m, nmod_e} = {n_no, 32'd0};
        end
    endgenerate
    fp_delay #(.W(6*WB), .N(S_DERIV-D_FRAME)) frame_to_deriv (.clk(clk), .d({e1, e2}), .q({e1_de, e2_de}));

    // Steps 3-4 and 7: the reflection, the ray derivatives, the bump derivatives.
    wire [3*WB-1:0] v_re, nmod_re, nmod_de;
    wire [31:0] nmod_e_re, nmod_e_de;
    fp_delay #(.W(3*WB), .N(S_REFLECT)) v_to_reflect (.clk(clk), .d(v_m), .q(v_re));
    fp_delay #(.W(3*WB+32), .N(S_REFLECT-S_NORMAL)) normal_to_reflect (.clk(clk), .d({nmod_m, nmod_e}),
                                                                           .q({nmod_re, nmod_e_re}));
    fp_delay #(.W(3*WB+32), .N(S_DERIV-S_NORMAL)) normal_to_deriv (.clk(clk), .d({nmod_m, nmod_e}),
                                                                       .q({nmod_de, nmod_e_de}));
    wire [3*WB-1:0] ray_m, ray_de, drx_m, dry_m, be1_m, be2_m;
    wire [31:0] ray_e, ray_e_de, drx_e, dry_e, be1_e, be2_e;
    wire [WB-1:0] nn, vn, nn_de, vn_de;
    wire [8:0] f_reflect;
    fp_reflect #(.WB(WB)) reflect (.v_m(v_re), .n_m(nmod_re), .n_e(nmod_e_re), .ray_m(ray_m), .ray_e(ray_e),
                                   .nn(nn), .vn(vn), .flags(f_reflect));
    fp_delay #(.W(3*WB+32+2*WB), .N(S_DERIV-S_REFLECT)) reflect_to_deriv (.clk(clk),
        .d({ray_m, ray_e, nn, vn}), .q({ray_de, ray_e_de, nn_de, vn_de}));
    wire [3*WB-1:0] v_de, dvx_de, dvy_de, dnx_de, dny_de;
    wire [31:0] dvx_e_de, dvy_e_de, dnx_e_de, dny_e_de;
    fp_delay #(.W(15*WB+4*32), .N(S_DERIV)) to_deriv (.clk(clk),
        .d({v_m, dv_dx_m, dvx_e, dv_dy_m, dvy_e, dnx_m, dnx_e, dny_m, dny_e}),
        .q({v_de, dvx_de, dvx_e_de, dvy_de, dvy_e_de, dnx_de, dnx_e_de, dny_de, dny_e_de}));
    fp_derivative #(.WB(WB), .CURVATURE(CURVATURE)) deriv_x (.v_m(v_de), .dv_m(dvx_de), .dv_e(dvx_e_de),
        .n_m(nmod_de), .n_e(nmod_e_de), .dn_m(dnx_de), .dn_e(dnx_e_de), .nn(nn_de), .vn(vn_de), .dr_m(drx_m),
        .dr_e(drx_e));
    fp_derivative #(.WB(WB), .CURVATURE(CURVATURE)) deriv_y (.v_m(v_de), .dv_m(dvy_de), .dv_e(dvy_e_de),
        .n_m(nmod_de), .n_e(nmod_e_de), .dn_m(dny_de), .dn_e(dny_e_de), .nn(nn_de), .vn(vn_de), .dr_m(dry_m),
        .dr_e(dry_e));
    generate
        if (BUMP) begin : bump_deriv
            fp_bump_derivative #(.WB(WB)) bump_e1 (.v_m(v_de), .n_m(nmod_de), .n_e(nmod_e_de), .w(e1_de),
                                                   .vn(vn_de), .dr_m(be1_m), .dr_e(be1_e));
            fp_bump_derivative #(.WB(WB)) bump_e2 (.v_m(v_de), .n_m(nmod_de), .n_e(nmod_e_de), .w(e2_de),
                                                   .vn(vn_de), .dr_m(be2_m), .dr_e(be2_e));
        end else begin : no_bump_deriv
            assign {be1_m, be1_e, be2_m, be2_e} = 0;
        end
    endgenerate

    // Step 5: the face of the centre ray, rotated by the cube rotation A when ROTATION, its
    // inverse major component.
    wire [9*WB-1:0] a_de, a_ja;
    fp_delay #(.W(9*WB), .N(S_DERIV)) a_to_deriv (.clk(clk), .d(a), .q(a_de));
    fp_delay #(.W(9*WB), .N(S_JACOBIAN)) a_to_jacobian (.clk(clk), .d(a), .q(a_ja));
    wire [3*WB-1:0] ray_a_m, ray_a_fa;
    wire [31:0] ray_a_e, ray_a_e_fa;
    wire [2:0] face_c, face_j0;
    wire [2*WB-1:0] uv_c, uv_j0;
    wire [WB-1:0] inv, inv_fc;
    wire [31:0] inv_e, inv_e_fc;
    wire [8:0] f_face;
    generate
        if (ROTATION) begin : rotated
            fp_rotate #(.WB(WB)) rot (.a(a_de), .x_m(ray_de), .x_e(ray_e_de), .y_m(ray_a_m), .y_e(ray_a_e));
        end else begin : unrotated
            assign {ray_a_m, ray_a_e} = {ray_de, ray_e_de};
        end
    endgenerate
    fp_delay #(.W(3*WB+32), .N(S_FACE-S_DERIV)) to_face_select (.clk(clk), .d({ray_a_m, ray_a_e}),
                                                                     .q({ray_a_fa, ray_a_e_fa}));
    fp_face #(.WB(WB), .PIPE(PIPE)) select (.clk(clk), .ray_m(ray_a_fa), .ray_e(ray_a_e_fa), .face(face_c), .uv(uv_c), .inv(inv),
                               .inv_e(inv_e), .flags(f_face));
    // J0's face and uv: to fp_jacobian (ROTATION) or to fp_project.
    localparam integer S_J0 = ROTATION ? S_JACOBIAN : S_TO_FACE;
    fp_delay #(.W(3+2*WB), .N(S_J0-D_FACE)) face_to_j0 (.clk(clk), .d({face_c, uv_c}), .q({face_j0, uv_j0}));
    fp_delay #(.W(WB+32), .N(S_FACTOR-D_FACE)) face_to_factor (.clk(clk), .d({inv, inv_e}),
                                                                    .q({inv_fc, inv_e_fc}));

    // D's columns and (bump) M e1, M e2: each world-space derivative taken to the face, by
    // P = J0 A formed once (fp_jacobian, decision 41) and y = P x (fp_transform) when
    // ROTATION, else by J0 x (fp_project).
    localparam TO_FACE = BUMP ? 4 : 2;
    wire [12*WB-1:0] world_m, world_tf;
    wire [4*32-1:0] world_e, world_e_tf;
    assign world_m = {be2_m, be1_m, dry_m, drx_m};
    assign world_e = {be2_e, be1_e, dry_e, drx_e};
    fp_delay #(.W(12*WB+4*32), .N(S_TO_FACE-S_DERIV)) deriv_to_transform (.clk(clk),
        .d({world_m, world_e}), .q({world_tf, world_e_tf}));
    wire [8*WB-1:0] face_m, face_m_fc;
    wire [4*32-1:0] face_e, face_e_fc;
    wire [6*WB-1:0] p, p_tf;
    genvar r;
    generate
        if (ROTATION) begin : jacobian
            fp_jacobian #(.WB(WB)) jac (.face(face_j0), .uv(uv_j0), .a(a_ja), .p(p));
        end else begin : no_jacobian
            assign p = 0;
        end
        for (r = 0; r < 4; r = r + 1) begin : to_face
            if (r >= TO_FACE) begin : absent
                assign {face_m[r*2*WB +: 2*WB], face_e[r*32 +: 32]} = 0;
            end else if (ROTATION) begin : transformed
                fp_transform #(.WB(WB)) xform (.p(p_tf), .x_m(world_tf[r*3*WB +: 3*WB]),
                                               .x_e(world_e_tf[r*32 +: 32]), .y_m(face_m[r*2*WB +: 2*WB]),
                                               .y_e(face_e[r*32 +: 32]));
            end else begin : projected
                fp_project #(.WB(WB)) proj (.face(face_j0), .uv(uv_j0), .x_m(world_tf[r*3*WB +: 3*WB]),
                                            .x_e(world_e_tf[r*32 +: 32]), .y_m(face_m[r*2*WB +: 2*WB]),
                                            .y_e(face_e[r*32 +: 32]));
            end
        end
    endgenerate
    fp_delay #(.W(6*WB), .N(S_TO_FACE-S_JACOBIAN)) jacobian_to_transform (.clk(clk), .d(p), .q(p_tf));
    fp_delay #(.W(8*WB+4*32), .N(S_FACTOR-S_TO_FACE)) transform_to_factor (.clk(clk),
        .d({face_m, face_e}), .q({face_m_fc, face_e_fc}));
    wire [2*WB-1:0] d0_m = face_m_fc[0 +: 2*WB], d1_m = face_m_fc[2*WB +: 2*WB];
    wire [2*WB-1:0] me0_m = face_m_fc[4*WB +: 2*WB], me1_m = face_m_fc[6*WB +: 2*WB];
    wire [31:0] d0_e = face_e_fc[0 +: 32], d1_e = face_e_fc[32 +: 32];
    wire [31:0] me0_e = face_e_fc[64 +: 32], me1_e = face_e_fc[96 +: 32];

    // Steps 6-10: F, K and its eigen-decomposition, the footprint.
    wire [WB-1:0] rho_fc, n_len_fc;
    wire [3*WB-1:0] rough_fc;
    wire [31:0] rho_e_fc, rough_e_fc;
    fp_delay #(.W(4*WB+64), .N(S_FACTOR)) to_factor (.clk(clk), .d({rho_m, rho_e, rough_m, rough_e}),
                                                        .q({rho_fc, rho_e_fc, rough_fc, rough_e_fc}));
    fp_delay #(.W(WB), .N(S_FACTOR-D_FRAME)) frame_to_factor (.clk(clk), .d(n_len), .q(n_len_fc));
    wire [8*WB-1:0] f_m, f_m_ei;
    wire [31:0] f_e, f_e_ei, k_e_c, l1sq_e, l2sq_e, l1sq_e_as, l2sq_e_as, axes_e_c;
    wire [3*WB-1:0] k_m_c;
    wire [WB-1:0] l1sq_m, l2sq_m, l1sq_m_as, l2sq_m_as, lod_c;
    wire [2*WB-1:0] major_c, major_as, axes_m_c, step_c;
    wire [4:0] probes_c, fs_as, ma_as;
    wire [8:0] f_eigen, f_assembly;
    fp_factor #(.WB(WB), .BUMP(BUMP), .PIPE(PIPE)) factor (.clk(clk), .inv(inv_fc), .inv_e(inv_e_fc), .d0_m(d0_m), .d0_e(d0_e),
        .d1_m(d1_m), .d1_e(d1_e), .rho_m(rho_fc), .rho_e(rho_e_fc), .me0_m(me0_m), .me0_e(me0_e), .me1_m(me1_m),
        .me1_e(me1_e), .rough_m(rough_fc), .rough_e(rough_e_fc), .n_len(n_len_fc), .f_m(f_m), .f_e(f_e));
    fp_delay #(.W(8*WB+32), .N(S_EIGEN-D_FACTOR)) factor_to_eigen (.clk(clk), .d({f_m, f_e}),
                                                                        .q({f_m_ei, f_e_ei}));
    fp_eigen #(.WB(WB), .BUMP(BUMP), .T(T), .PIPE(PIPE)) eigen (.clk(clk), .f_m(f_m_ei), .f_e(f_e_ei), .k_m(k_m_c), .k_e(k_e_c),
        .l1sq_m(l1sq_m), .l1sq_e(l1sq_e), .l2sq_m(l2sq_m), .l2sq_e(l2sq_e), .major(major_c), .flags(f_eigen));
    fp_delay #(.W(4*WB+64), .N(S_ASSEMBLY-D_EIGEN)) eigen_to_assembly (.clk(clk),
        .d({l1sq_m, l1sq_e, l2sq_m, l2sq_e, major_c}), .q({l1sq_m_as, l1sq_e_as, l2sq_m_as, l2sq_e_as, major_as}));
    fp_delay #(.W(10), .N(S_ASSEMBLY)) to_assembly (.clk(clk), .d({fs, ma}), .q({fs_as, ma_as}));
    fp_assembly #(.WB(WB), .PIPE(PIPE)) assembly (.clk(clk), .l1sq_m(l1sq_m_as), .l1sq_e(l1sq_e_as), .l2sq_m(l2sq_m_as),
        .l2sq_e(l2sq_e_as), .major(major_as), .fs(fs_as), .ma(ma_as), .axes_m(axes_m_c), .axes_e(axes_e_c),
        .probes_log2(probes_c), .lod(lod_c), .step(step_c), .flags(f_assembly));

    // pipeline::degenerate for n_I = 0 and v_r = 0: of the flags so far only `saturated`.
    wire n_zero_re, degenerate;
    wire [8:0] f_frame_re, f_early, f_early_ou, f_face_ou, f_eigen_ou, f_assembly_ou, f_degenerate;
    fp_delay #(.W(1), .N(S_REFLECT)) n_zero_to_reflect (.clk(clk), .d(n_m == 0), .q(n_zero_re));
    fp_delay #(.W(9), .N(S_REFLECT-D_FRAME)) frame_flags_to_reflect (.clk(clk), .d(f_frame), .q(f_frame_re));
    assign f_early = f_frame_re | f_reflect;
    fp_delay #(.W(19), .N(S_OUT-S_REFLECT)) reflect_to_out (.clk(clk),
        .d({n_zero_re || ray_m == 0, f_early, DEGENERATE | (n_zero_re ? 9'b0 : f_early & SATURATED)}),
        .q({degenerate, f_early_ou, f_degenerate}));
    wire [4:0] fs_ou;
    fp_delay #(.W(5), .N(S_OUT)) fs_to_out (.clk(clk), .d(fs), .q(fs_ou));
    wire [2:0] face_ou;
    wire [2*WB-1:0] uv_ou, major_ou, axes_m_ou, step_ou;
    wire [3*WB-1:0] k_m_ou;
    wire [31:0] k_e_ou, axes_e_ou;
    wire [WB-1:0] lod_ou;
    wire [4:0] probes_ou;
    fp_delay #(.W(3+2*WB+9), .N(S_OUT-D_FACE)) face_to_out (.clk(clk), .d({face_c, uv_c, f_face}),
                                                                 .q({face_ou, uv_ou, f_face_ou}));
    fp_delay #(.W(5*WB+32+9), .N(S_OUT-D_EIGEN)) eigen_to_out (.clk(clk), .d({k_m_c, k_e_c, major_c, f_eigen}),
                                                                    .q({k_m_ou, k_e_ou, major_ou, f_eigen_ou}));
    fp_delay #(.W(5*WB+32+5+9), .N(S_OUT-D_ASSEMBLY)) assembly_to_out (.clk(clk),
        .d({axes_m_c, axes_e_c, probes_c, lod_c, step_c, f_assembly}),
        .q({axes_m_ou, axes_e_ou, probes_ou, lod_ou, step_ou, f_assembly_ou}));
    // Degenerate: face +z, major (1, 0), lod log2 face size, the rest zero (FP_FOOTPRINT order).
    assign footprint = degenerate
        ? {f_degenerate, {2*WB{1'b0}}, int_word({27'b0, fs_ou}, P), 5'd0, int_word(1, M), {8*WB+64{1'b0}}, 3'd4}
        : {f_early_ou | f_face_ou | f_eigen_ou | f_assembly_ou, step_ou, lod_ou, probes_ou, major_ou, axes_e_ou,
           axes_m_ou, k_e_ou, k_m_ou, uv_ou, face_ou};
endmodule
