// pipeline::footprint: the mixed pipeline stage by stage for the effect set (CURVATURE, BUMP,
// ROTATION) and eigenvector table size T chosen at elaboration (a pipeline without an effect
// contains no hardware for it). One combinational datapath with registered outputs: a new
// fragment every clock, its footprint one clock later (latency 1, the manifest's
// "unit_latency_cycles"). Ports: the fields of unit.hex (hdl-tests/INTERFACE.md).
module fp_unit #(parameter WB = 32, CURVATURE = 1, BUMP = 1, ROTATION = 1, T = 10) (
    input                 clk,
    input      [3*WB-1:0] v_m,
    input      [31:0]     v_e,
    input      [3*WB-1:0] dv_dx_m,
    input      [31:0]     dv_dx_e,
    input      [3*WB-1:0] dv_dy_m,
    input      [31:0]     dv_dy_e,
    input      [3*WB-1:0] n_m,
    input      [31:0]     n_e,
    input      [3*WB-1:0] dn_dx_m,
    input      [31:0]     dn_dx_e,
    input      [3*WB-1:0] dn_dy_m,
    input      [31:0]     dn_dy_e,
    input      [3*WB-1:0] h_m,
    /* verilator lint_off UNUSEDSIGNAL */  // h's direction is all the frame reads
    input      [31:0]     h_e,
    /* verilator lint_on UNUSEDSIGNAL */
    input      [2*WB-1:0] b_m,
    input      [31:0]     b_e,
    input      [3*WB-1:0] rough_m,
    input      [31:0]     rough_e,
    input      [9*WB-1:0] a,               // rotation A, row-major: a00 at [0 +: WB]
    input      [31:0]     face_size_log2,  // unsigned, taken as at most 30
    input      [31:0]     max_aniso_log2,  // unsigned, taken as at most 16
    input      [WB-1:0]   rho_m,
    input      [31:0]     rho_e,
    output reg [2:0]      face,
    output reg [2*WB-1:0] uv,
    output reg [3*WB-1:0] k_m,
    output reg [31:0]     k_e,
    output reg [2*WB-1:0] axes_m,
    output reg [31:0]     axes_e,
    output reg [2*WB-1:0] major,
    output reg [4:0]      probes_log2,
    output reg [WB-1:0]   lod,
    output reg [2*WB-1:0] step,
    output reg [8:0]      flags
);
    `include "mx_functions.vh"
    localparam [8:0] SATURATED = 9'h001, DEGENERATE = 9'h002;
    wire [4:0] fs = (face_size_log2 > 30) ? 5'd30 : face_size_log2[4:0];
    wire [4:0] ma = (max_aniso_log2 > 16) ? 5'd16 : max_aniso_log2[4:0];

    // Each group's base exponent drops out; the derivatives keep theirs relative to it.
    wire [31:0] dvx_e = e_sub(dv_dx_e, v_e), dvy_e = e_sub(dv_dy_e, v_e);
    wire [3*WB-1:0] dnx_m, dny_m;
    wire [31:0] dnx_e, dny_e;

    // Steps 1-2: the frame and the perturbed normal (bump only).
    wire [3*WB-1:0] e1, e2, nmod_m;
    wire [31:0] nmod_e;
    wire [WB-1:0] n_len;
    wire [8:0] f_frame;
    generate
        if (CURVATURE) begin : curved
            assign {dnx_m, dnx_e, dny_m, dny_e} = {dn_dx_m, e_sub(dn_dx_e, n_e), dn_dy_m, e_sub(dn_dy_e, n_e)};
        end else begin : flat
            assign {dnx_m, dnx_e, dny_m, dny_e} = 0;
        end
        if (BUMP) begin : bumped
            fp_frame #(.WB(WB)) frame (.n_m(n_m), .h_m(h_m), .e1(e1), .e2(e2), .n_len(n_len), .flags(f_frame));
            fp_normal #(.WB(WB)) normal (.n_m(n_m), .e1(e1), .e2(e2), .n_len(n_len), .b_m(b_m), .b_e(b_e),
                                         .n_mod_m(nmod_m), .n_mod_e(nmod_e));
        end else begin : smooth
            assign {e1, e2, n_len, f_frame} = 0;
            assign {nmod_m, nmod_e} = {n_m, 32'd0};
        end
    endgenerate

    // Steps 3-4 and 7: the reflection, the ray derivatives, the bump derivatives.
    wire [3*WB-1:0] ray_m, drx_m, dry_m, be1_m, be2_m;
    wire [31:0] ray_e, drx_e, dry_e, be1_e, be2_e;
    wire [WB-1:0] nn, vn;
    wire [8:0] f_reflect;
    fp_reflect #(.WB(WB)) reflect (.v_m(v_m), .n_m(nmod_m), .n_e(nmod_e), .ray_m(ray_m), .ray_e(ray_e), .nn(nn),
                                   .vn(vn), .flags(f_reflect));
    fp_derivative #(.WB(WB), .CURVATURE(CURVATURE)) deriv_x (.v_m(v_m), .dv_m(dv_dx_m), .dv_e(dvx_e), .n_m(nmod_m),
        .n_e(nmod_e), .dn_m(dnx_m), .dn_e(dnx_e), .nn(nn), .vn(vn), .dr_m(drx_m), .dr_e(drx_e));
    fp_derivative #(.WB(WB), .CURVATURE(CURVATURE)) deriv_y (.v_m(v_m), .dv_m(dv_dy_m), .dv_e(dvy_e), .n_m(nmod_m),
        .n_e(nmod_e), .dn_m(dny_m), .dn_e(dny_e), .nn(nn), .vn(vn), .dr_m(dry_m), .dr_e(dry_e));
    generate
        if (BUMP) begin : bump_deriv
            fp_bump_derivative #(.WB(WB)) bump_e1 (.v_m(v_m), .n_m(nmod_m), .n_e(nmod_e), .w(e1), .vn(vn),
                                                   .dr_m(be1_m), .dr_e(be1_e));
            fp_bump_derivative #(.WB(WB)) bump_e2 (.v_m(v_m), .n_m(nmod_m), .n_e(nmod_e), .w(e2), .vn(vn),
                                                   .dr_m(be2_m), .dr_e(be2_e));
        end else begin : no_bump_deriv
            assign {be1_m, be1_e, be2_m, be2_e} = 0;
        end
    endgenerate

    // Step 5: the face of the centre ray, rotated by the cube rotation A when ROTATION, its
    // inverse major component.
    wire [3*WB-1:0] ray_a_m;
    wire [31:0] ray_a_e;
    wire [2:0] face_c;
    wire [2*WB-1:0] uv_c;
    wire [WB-1:0] inv;
    wire [31:0] inv_e;
    wire [8:0] f_face;
    generate
        if (ROTATION) begin : rotated
            fp_rotate #(.WB(WB)) rot (.a(a), .x_m(ray_m), .x_e(ray_e), .y_m(ray_a_m), .y_e(ray_a_e));
        end else begin : unrotated
            assign {ray_a_m, ray_a_e} = {ray_m, ray_e};
        end
    endgenerate
    fp_face #(.WB(WB)) select (.ray_m(ray_a_m), .ray_e(ray_a_e), .face(face_c), .uv(uv_c), .inv(inv),
                               .inv_e(inv_e), .flags(f_face));

    // D's columns and (bump) M e1, M e2: each world-space derivative taken to the face, by
    // P = J0 A formed once (fp_jacobian, decision 41) and y = P x (fp_transform) when
    // ROTATION, else by J0 x (fp_project).
    localparam TO_FACE = BUMP ? 4 : 2;
    wire [12*WB-1:0] world_m = {be2_m, be1_m, dry_m, drx_m};
    wire [4*32-1:0] world_e = {be2_e, be1_e, dry_e, drx_e};
    wire [8*WB-1:0] face_m;
    wire [4*32-1:0] face_e;
    wire [6*WB-1:0] p;
    genvar r;
    generate
        if (ROTATION) begin : jacobian
            fp_jacobian #(.WB(WB)) jac (.face(face_c), .uv(uv_c), .a(a), .p(p));
        end else begin : no_jacobian
            assign p = 0;
        end
        for (r = 0; r < 4; r = r + 1) begin : to_face
            if (r >= TO_FACE) begin : absent
                assign {face_m[r*2*WB +: 2*WB], face_e[r*32 +: 32]} = 0;
            end else if (ROTATION) begin : transformed
                fp_transform #(.WB(WB)) xform (.p(p), .x_m(world_m[r*3*WB +: 3*WB]), .x_e(world_e[r*32 +: 32]),
                                               .y_m(face_m[r*2*WB +: 2*WB]), .y_e(face_e[r*32 +: 32]));
            end else begin : projected
                fp_project #(.WB(WB)) proj (.face(face_c), .uv(uv_c), .x_m(world_m[r*3*WB +: 3*WB]),
                                            .x_e(world_e[r*32 +: 32]), .y_m(face_m[r*2*WB +: 2*WB]),
                                            .y_e(face_e[r*32 +: 32]));
            end
        end
    endgenerate
    wire [2*WB-1:0] d0_m = face_m[0 +: 2*WB], d1_m = face_m[2*WB +: 2*WB];
    wire [2*WB-1:0] me0_m = face_m[4*WB +: 2*WB], me1_m = face_m[6*WB +: 2*WB];
    wire [31:0] d0_e = face_e[0 +: 32], d1_e = face_e[32 +: 32], me0_e = face_e[64 +: 32], me1_e = face_e[96 +: 32];

    // Steps 6-10: F, K and its eigen-decomposition, the footprint.
    wire [8*WB-1:0] f_m;
    wire [31:0] f_e, k_e_c, l1sq_e, l2sq_e, axes_e_c;
    wire [3*WB-1:0] k_m_c;
    wire [WB-1:0] l1sq_m, l2sq_m, lod_c;
    wire [2*WB-1:0] major_c, axes_m_c, step_c;
    wire [4:0] probes_c;
    wire [8:0] f_eigen, f_assembly;
    fp_factor #(.WB(WB), .BUMP(BUMP)) factor (.inv(inv), .inv_e(inv_e), .d0_m(d0_m), .d0_e(d0_e), .d1_m(d1_m),
        .d1_e(d1_e), .rho_m(rho_m), .rho_e(rho_e), .me0_m(me0_m), .me0_e(me0_e), .me1_m(me1_m), .me1_e(me1_e),
        .rough_m(rough_m), .rough_e(rough_e), .n_len(n_len), .f_m(f_m), .f_e(f_e));
    fp_eigen #(.WB(WB), .BUMP(BUMP), .T(T)) eigen (.f_m(f_m), .f_e(f_e), .k_m(k_m_c), .k_e(k_e_c), .l1sq_m(l1sq_m),
        .l1sq_e(l1sq_e), .l2sq_m(l2sq_m), .l2sq_e(l2sq_e), .major(major_c), .flags(f_eigen));
    fp_assembly #(.WB(WB)) assembly (.l1sq_m(l1sq_m), .l1sq_e(l1sq_e), .l2sq_m(l2sq_m), .l2sq_e(l2sq_e),
        .major(major_c), .fs(fs), .ma(ma), .axes_m(axes_m_c), .axes_e(axes_e_c), .probes_log2(probes_c),
        .lod(lod_c), .step(step_c), .flags(f_assembly));

    // pipeline::degenerate for n_I = 0 and v_r = 0: of the flags so far only `saturated`.
    wire [8:0] f_early = f_frame | f_reflect;
    wire degenerate = n_m == 0 || ray_m == 0;
    always @(posedge clk) begin
        if (degenerate) begin
            face <= 3'd4;  // +z
            {uv, k_m, k_e, axes_m, axes_e, probes_log2, step} <= 0;
            major <= {int_word(1, M), {WB{1'b0}}};
            lod <= int_word({27'b0, fs}, P);
            flags <= DEGENERATE | ((n_m == 0) ? 9'b0 : f_early & SATURATED);
        end else begin
            {face, uv, k_m, k_e, axes_m, axes_e} <= {face_c, uv_c, k_m_c, k_e_c, axes_m_c, axes_e_c};
            {major, probes_log2, lod, step} <= {major_c, probes_c, lod_c, step_c};
            flags <= f_early | f_face | f_eigen | f_assembly;
        end
    end
endmodule
