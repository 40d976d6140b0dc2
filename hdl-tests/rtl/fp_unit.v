// The per-fragment footprint unit: pipeline::trace of the core, stage by stage in the core's
// order (method.md section 2), for the effect set (CURVATURE, BUMP, ROTATION) and eigenvector
// table size T chosen at elaboration: a pipeline without an effect contains no hardware for
// it. One combinational datapath with registered outputs: a new fragment every clock, its
// footprint one clock later (latency 1, the manifest's "unit_latency_cycles").
//
// Ports: the vector fields of unit.hex (hdl-tests/INTERFACE.md), inputs then outputs.
module fp_unit #(parameter WB = 32, F = 16, CURVATURE = 1, BUMP = 1, ROTATION = 1, T = 10) (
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
    input      [31:0]     h_e,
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
    output reg [WB-1:0]   u,
    output reg [WB-1:0]   v,
    output reg [3*WB-1:0] k_m,
    output reg [31:0]     k_e,
    output reg [2*WB-1:0] axes_m,
    output reg [31:0]     axes_e,
    output reg [WB-1:0]   major0,
    output reg [WB-1:0]   major1,
    output reg [4:0]      probes_log2,
    output reg [WB-1:0]   lod,
    output reg [WB-1:0]   step0,
    output reg [WB-1:0]   step1,
    output reg [8:0]      flags
);
    localparam W = 2 * WB + 4;
    localparam [8:0] SATURATED = 9'h001, DEGENERATE = 9'h002;
    `include "bfp_functions.vh"

    // Step 0: every input block renormalised; blocks of absent effects are zero.
    wire [4:0] fs = (face_size_log2 > 30) ? 5'd30 : face_size_log2[4:0];
    wire [4:0] ma = (max_aniso_log2 > 16) ? 5'd16 : max_aniso_log2[4:0];
    wire [3*WB-1:0] nv_m, ndvx_m, ndvy_m, nn_m, ndnx_m, ndny_m, nh_m, nrough_m;
    wire [31:0] nv_e, ndvx_e, ndvy_e, nn_e, ndnx_e, ndny_e, nh_e, nrough_e, nb_e, nrho_e;
    wire [2*WB-1:0] nb_m;
    wire [WB-1:0] nrho_m;
    wire [8:0] f_in [0:9];
    fp_renormalise #(.WB(WB), .F(F)) r_v (v_m, v_e, nv_m, nv_e, f_in[0]);
    fp_renormalise #(.WB(WB), .F(F)) r_dvx (dv_dx_m, dv_dx_e, ndvx_m, ndvx_e, f_in[1]);
    fp_renormalise #(.WB(WB), .F(F)) r_dvy (dv_dy_m, dv_dy_e, ndvy_m, ndvy_e, f_in[2]);
    fp_renormalise #(.WB(WB), .F(F)) r_n (n_m, n_e, nn_m, nn_e, f_in[3]);
    fp_renormalise #(.WB(WB), .F(F), .N(1)) r_rho (rho_m, rho_e, nrho_m, nrho_e, f_in[4]);
    generate
        if (CURVATURE) begin : curved
            fp_renormalise #(.WB(WB), .F(F)) r_dnx (dn_dx_m, dn_dx_e, ndnx_m, ndnx_e, f_in[5]);
            fp_renormalise #(.WB(WB), .F(F)) r_dny (dn_dy_m, dn_dy_e, ndny_m, ndny_e, f_in[6]);
        end else begin : flat
            assign {ndnx_m, ndnx_e, ndny_m, ndny_e, f_in[5], f_in[6]} = 0;
        end
        if (BUMP) begin : bumped
            fp_renormalise #(.WB(WB), .F(F)) r_h (h_m, h_e, nh_m, nh_e, f_in[7]);
            fp_renormalise #(.WB(WB), .F(F), .N(2)) r_b (b_m, b_e, nb_m, nb_e, f_in[8]);
            fp_renormalise #(.WB(WB), .F(F)) r_rough (rough_m, rough_e, nrough_m, nrough_e, f_in[9]);
        end else begin : smooth
            assign {nh_m, nh_e, nb_m, nb_e, nrough_m, nrough_e, f_in[7], f_in[8], f_in[9]} = 0;
        end
    endgenerate
    wire [8:0] flags_in = f_in[0] | f_in[1] | f_in[2] | f_in[3] | f_in[4] | f_in[5] | f_in[6] | f_in[7]
                          | f_in[8] | f_in[9];
    wire n_zero = (nn_m == 0);

    // Steps 1-2: the local frame and the perturbed normal (bump only).
    wire [3*WB-1:0] e1_m, e2_m, nmod_m;
    wire [31:0] e1_e, e2_e, nmod_e, nlen_e;
    wire [WB-1:0] nlen_m;
    wire [8:0] f_frame, f_normal;
    generate
        if (BUMP) begin : bump_frame
            fp_frame #(.WB(WB), .F(F)) frame (nn_m, nn_e, nh_m, nh_e, e1_m, e1_e, e2_m, e2_e, nlen_m, nlen_e, f_frame);
            fp_normal #(.WB(WB), .F(F)) normal (nn_m, nn_e, e1_m, e1_e, e2_m, e2_e, nlen_m, nlen_e, nb_m, nb_e,
                                                nmod_m, nmod_e, f_normal);
        end else begin : no_frame
            assign {e1_m, e1_e, e2_m, e2_e, nlen_m, nlen_e, f_frame, f_normal} = 0;
            assign {nmod_m, nmod_e} = {nn_m, nn_e};
        end
    endgenerate

    // Steps 3-4 and 7: reflection, ray derivatives, bump derivatives.
    wire [3*WB-1:0] ray_m, drx_m, dry_m, be1_m, be2_m;
    wire [31:0] ray_e, drx_e, dry_e, be1_e, be2_e, nn2_e, vn_e;
    wire [WB-1:0] nn2_m, vn_m;
    wire [8:0] f_refl, f_drx, f_dry, f_be1, f_be2;
    fp_reflect #(.WB(WB), .F(F)) reflect (nv_m, nv_e, nmod_m, nmod_e, ray_m, ray_e, nn2_m, nn2_e, vn_m, vn_e, f_refl);
    wire ray_zero = (ray_m == 0);
    fp_derivative #(.WB(WB), .F(F), .CURVATURE(CURVATURE)) deriv_x (nv_m, nv_e, ndvx_m, ndvx_e, nmod_m, nmod_e,
        ndnx_m, ndnx_e, nn2_m, nn2_e, vn_m, vn_e, drx_m, drx_e, f_drx);
    fp_derivative #(.WB(WB), .F(F), .CURVATURE(CURVATURE)) deriv_y (nv_m, nv_e, ndvy_m, ndvy_e, nmod_m, nmod_e,
        ndny_m, ndny_e, nn2_m, nn2_e, vn_m, vn_e, dry_m, dry_e, f_dry);
    generate
        if (BUMP) begin : bump_deriv
            fp_bump_derivative #(.WB(WB), .F(F)) bump_e1 (nv_m, nv_e, nmod_m, nmod_e, e1_m, e1_e, vn_m, vn_e,
                                                          be1_m, be1_e, f_be1);
            fp_bump_derivative #(.WB(WB), .F(F)) bump_e2 (nv_m, nv_e, nmod_m, nmod_e, e2_m, e2_e, vn_m, vn_e,
                                                          be2_m, be2_e, f_be2);
        end else begin : no_bump_deriv
            assign {be1_m, be1_e, be2_m, be2_e, f_be1, f_be2} = 0;
        end
    endgenerate

    // The cube rotation of v_r, its derivatives and (with bump) the bump derivatives; without
    // rotation they pass unchanged.
    localparam ROTATED = ROTATION ? (BUMP ? 5 : 3) : 0;
    wire [15*WB-1:0] rot_in_m = {be2_m, be1_m, dry_m, drx_m, ray_m};
    wire [5*32-1:0] rot_in_e = {be2_e, be1_e, dry_e, drx_e, ray_e};
    wire [15*WB-1:0] rot_out_m;
    wire [5*32-1:0] rot_out_e;
    wire [3*WB-1:0] rray_m, rdrx_m, rdry_m, rbe1_m, rbe2_m;
    wire [31:0] rray_e, rdrx_e, rdry_e, rbe1_e, rbe2_e;
    wire [8:0] f_rot [0:4];
    genvar r;
    generate
        for (r = 0; r < 5; r = r + 1) begin : rotation
            if (r < ROTATED) begin : rotated
                fp_rotate #(.WB(WB), .F(F)) rot (a[0*WB +: WB], a[1*WB +: WB], a[2*WB +: WB], a[3*WB +: WB],
                    a[4*WB +: WB], a[5*WB +: WB], a[6*WB +: WB], a[7*WB +: WB], a[8*WB +: WB], rot_in_m[r*3*WB +: 3*WB],
                    rot_in_e[r*32 +: 32], rot_out_m[r*3*WB +: 3*WB], rot_out_e[r*32 +: 32], f_rot[r]);
            end else begin : unrotated
                assign {rot_out_m[r*3*WB +: 3*WB], rot_out_e[r*32 +: 32], f_rot[r]} =
                    {rot_in_m[r*3*WB +: 3*WB], rot_in_e[r*32 +: 32], 9'b0};
            end
        end
    endgenerate
    assign {rbe2_m, rbe1_m, rdry_m, rdrx_m, rray_m} = rot_out_m;
    assign {rbe2_e, rbe1_e, rdry_e, rdrx_e, rray_e} = rot_out_e;

    // Step 5: face, coordinates, Jacobian; D's columns and M e1, M e2.
    wire [2:0] face_c;
    wire [WB-1:0] u_c, v_c, inv_m;
    wire [31:0] inv_e;
    wire [8:0] f_face, f_d0, f_d1, f_me0, f_me1;
    wire [2*WB-1:0] d0_m, d1_m, me0_m, me1_m;
    wire [31:0] d0_e, d1_e, me0_e, me1_e;
    fp_face #(.WB(WB), .F(F)) select (rray_m, rray_e, face_c, u_c, v_c, inv_m, inv_e, f_face);
    fp_project #(.WB(WB), .F(F)) proj_d0 (face_c, u_c, v_c, inv_m, inv_e, rdrx_m, rdrx_e, d0_m, d0_e, f_d0);
    fp_project #(.WB(WB), .F(F)) proj_d1 (face_c, u_c, v_c, inv_m, inv_e, rdry_m, rdry_e, d1_m, d1_e, f_d1);
    generate
        if (BUMP) begin : bump_proj
            fp_project #(.WB(WB), .F(F)) proj_me0 (face_c, u_c, v_c, inv_m, inv_e, rbe1_m, rbe1_e, me0_m, me0_e, f_me0);
            fp_project #(.WB(WB), .F(F)) proj_me1 (face_c, u_c, v_c, inv_m, inv_e, rbe2_m, rbe2_e, me1_m, me1_e, f_me1);
        end else begin : no_bump_proj
            assign {me0_m, me0_e, me1_m, me1_e, f_me0, f_me1} = 0;
        end
    endgenerate

    // Steps 6-10: F, K, det K, eigen-decomposition, footprint assembly.
    wire [8*WB-1:0] fac_m;
    wire [31:0] fac_e, k_e_c, det_e, axes_e_c;
    wire [3*WB-1:0] k_m_c;
    wire [WB-1:0] det_m, major0_c, major1_c, lod_c, step0_c, step1_c;
    /* verilator lint_off UNUSEDSIGNAL */  // the eigenvalues reach the outputs as the semi-axes
    wire [WB-1:0] l1_m, l2_m;
    wire [31:0] l1_e, l2_e;
    /* verilator lint_on UNUSEDSIGNAL */
    wire [2*WB-1:0] axes_m_c;
    wire [4:0] probes_c;
    wire [8:0] f_fac, f_cov, f_det, f_eig, f_asm;
    fp_factor #(.WB(WB), .F(F), .BUMP(BUMP)) factor (d0_m, d0_e, d1_m, d1_e, nrho_m, nrho_e, me0_m, me0_e, me1_m,
        me1_e, nlen_m, nlen_e, nrough_m, nrough_e, fac_m, fac_e, f_fac);
    fp_covariance #(.WB(WB), .F(F), .BUMP(BUMP)) covariance (fac_m, fac_e, k_m_c, k_e_c, f_cov);
    fp_determinant #(.WB(WB), .F(F)) determinant (fac_m, fac_e, det_m, det_e, f_det);
    fp_eigen #(.WB(WB), .F(F), .T(T)) eigen (k_m_c, k_e_c, det_m, det_e, l1_m, l1_e, l2_m, l2_e, major0_c, major1_c,
        axes_m_c, axes_e_c, f_eig);
    fp_assembly #(.WB(WB), .F(F)) assembly (axes_m_c, axes_e_c, major0_c, major1_c, fs, ma, probes_c, lod_c, step0_c,
        step1_c, f_asm);

    // The defined degenerate output (pipeline::degenerate): n_I = 0 or v_r = 0; of the flags
    // so far only `saturated` stays.
    wire [8:0] flags_reflect = flags_in | f_frame | f_normal | f_refl;
    wire [8:0] flags_all = flags_reflect | f_drx | f_dry | f_be1 | f_be2 | f_rot[0] | f_rot[1] | f_rot[2] | f_rot[3]
                           | f_rot[4] | f_face | f_d0 | f_d1 | f_me0 | f_me1 | f_fac | f_cov | f_det | f_eig | f_asm;
    wire [WB:0] lod_degenerate = round(widen(int_real_m({27'b0, fs})), int_real_e({27'b0, fs}));
    wire [8:0] flags_degenerate = ((n_zero ? flags_in : flags_reflect) & SATURATED) | DEGENERATE
                                  | (lod_degenerate[WB] ? SATURATED : 9'b0);
    localparam [WB-1:0] ONE = from_q62(128'sd1 <<< 62);  // 1.0, saturated where F = WB - 1
    localparam [2:0] POS_Z = 3'd4;

    always @(posedge clk) begin
        if (n_zero || ray_zero) begin
            face <= POS_Z;
            {u, v, k_m, k_e, axes_m, axes_e, major0} <= 0;
            major1 <= ONE;
            {probes_log2, step0, step1} <= 0;
            lod <= lod_degenerate[WB-1:0];
            flags <= flags_degenerate;
        end else begin
            {face, u, v, k_m, k_e, axes_m, axes_e} <= {face_c, u_c, v_c, k_m_c, k_e_c, axes_m_c, axes_e_c};
            {major0, major1, probes_log2, lod, step0, step1} <= {major0_c, major1_c, probes_c, lod_c, step0_c, step1_c};
            flags <= flags_all;
        end
    end
endmodule
