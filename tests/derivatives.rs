//! D (eq. 1) of the core against central finite differences of the reference's face
//! coordinates at neighbouring sub-pixel positions. Without bump: step 4 deliberately drops
//! the bump's own curvature.

use crate::support::{config, fragments};
use footprint_core::mixed::pipeline::Stage;
use footprint_core::mixed::wide::m_frac;
use footprint_core::mixed::Block;
use footprint_core::{Curved, EffectSet, Exact, Exponent};
use footprint_sim::numeric::convert::{self, HostNum};
use footprint_sim::numeric::formats::Format;
use footprint_sim::numeric::fragment::FragmentF64;
use footprint_sim::numeric::reference;
use glam::DVec3;
use proptest::prelude::*;

/// The core's D columns (dv/dx and dv/dy of u and v), with its face: the factor stage's
/// `J0 dv_r` times its `1/|r_m|` (@(M-1)).
fn core_d<F: HostNum>(f: &FragmentF64) -> (u8, [[f64; 2]; 2]) {
    let stages = crate::support::stages::<F, Curved, Exact>(f);
    let face = stages.iter().find_map(|s| match s {
        Stage::Face { sample, .. } => Some(sample.face.code()),
        _ => None,
    });
    let factor = stages.iter().find_map(|s| match s {
        Stage::Factor { inv, inv_e, d, .. } => Some((*inv, *inv_e, *d)),
        _ => None,
    });
    let (Some(face), Some((inv, inv_e, d))) = (face, factor) else { return (6, [[0.0; 2]; 2]) };
    let inv = libm::scalbn(inv.to_f64(m_frac::<F>() - 1), inv_e.get());
    let column = |b: &Block<F, 2>| convert::values(b).map(|x| x * inv);
    (face, [column(&d[0]), column(&d[1])])
}

/// (u, v) of the reflected ray at v + s dv, n + s dn, on the centre ray's face.
fn uv_on(face: u8, v: DVec3, n: DVec3) -> Option<[f64; 2]> {
    let (f, uv, _) = reference::select_face(reference::reflect(v, n));
    (f == face).then_some(uv)
}

/// How much the rounding of dv_r is amplified in a column of D: D sees only the part of
/// dv_r across v_r (the face projection), so a nearly radial dv_r leaves a small difference
/// of large rounded values, and its relative error grows by |dv_r| / |dv_r across v_r|.
fn projection_condition(v: DVec3, n: DVec3, dv: DVec3, dn: DVec3) -> f64 {
    let ray = reference::reflect(v, n).normalize();
    let dr = reference::reflected_derivative(v, n, dv, dn);
    let across = dr - ray * dr.dot(ray);
    (dr.length() / across.length()).max(1.0)
}

fn d_matches_finite_differences(format: Format) {
    // The differences themselves err by about 1e-6; the format by its documented bound,
    // times the projection's condition.
    let Some(bounds) = footprint_sim::numeric::bounds::bounds(format) else { return };
    let tol = (2.0 * bounds.axes_rel).max(1e-5);
    let config = config(200);
    let effects = EffectSet { curvature: true, bump: false, rotation: false };
    proptest!(config, |(f in fragments(effects))| {
        let (face, d) = footprint_sim::with_format!(format, F => core_d::<F>(&f));
        let h = 1e-4;
        for (col, (dv, dn)) in [(f.dv_dx, f.dn_dx), (f.dv_dy, f.dn_dy)].into_iter().enumerate() {
            // Never difference across a face change (method.md 3.2).
            let (Some(p), Some(m)) = (uv_on(face, f.v + h * dv, f.n + h * dn), uv_on(face, f.v - h * dv, f.n - h * dn)) else {
                continue;
            };
            let fd = [(p[0] - m[0]) / (2.0 * h), (p[1] - m[1]) / (2.0 * h)];
            let scale = fd[0].hypot(fd[1]).max(d[col][0].hypot(d[col][1]));
            let err = (fd[0] - d[col][0]).hypot(fd[1] - d[col][1]);
            let condition = projection_condition(f.v, f.n, dv, dn);
            prop_assert!(
                err <= tol * condition * scale + 1e-12,
                "column {col}: core {:?} vs differences {fd:?} (condition {condition})",
                d[col]
            );
        }
    });
}

crate::format_tests!(d_matches_finite_differences);
