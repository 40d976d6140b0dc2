// The unit's input fields connected by name (fp_inputs.vh), each ending in a comma.
        .v_m(v_m), .v_e(v_e), .dv_dx_m(dv_dx_m), .dv_dx_e(dv_dx_e), .dv_dy_m(dv_dy_m), .dv_dy_e(dv_dy_e),
        .n_m(n_m), .n_e(n_e), .dn_dx_m(dn_dx_m), .dn_dx_e(dn_dx_e), .dn_dy_m(dn_dy_m), .dn_dy_e(dn_dy_e),
        .h_m(h_m), .h_e(h_e), .b_m(b_m), .b_e(b_e), .rough_m(rough_m), .rough_e(rough_e), .a(a),
        .face_size_log2(face_size_log2), .max_aniso_log2(max_aniso_log2), .rho_m(rho_m), .rho_e(rho_e),
