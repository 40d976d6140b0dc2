//! Steered random fragments: the accuracy corpus's, half of them pushed towards the guards,
//! face edges and clamps that uniform inputs almost never reach.

use crate::numeric::corpus;
use crate::numeric::fragment::FragmentF64;
use footprint_core::EffectSet;
use glam::{DMat3, DVec3};
use rand::Rng;
use rand_pcg::Pcg64;

/// One random fragment steered by `i` towards a guard, a face edge or a clamp (method.md
/// 2b, 3): plain random fragments for half of the indices, the rest cycling through the
/// cases that uniform inputs almost never reach.
pub fn steered_fragment(rng: &mut Pcg64, effects: EffectSet, i: usize) -> FragmentF64 {
    let mut f = corpus::random_fragment(rng, effects);
    let dv_scale = f.dv_dx.length();
    match i % 16 {
        8 => f.n = -f.n,
        9 => {
            if let Some(b) = f.bump.as_mut() {
                let tilt = DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 0.0);
                b.h = (f.n + tilt * f.n.length() * 2f64.powi(-rng.random_range(11..30))) * rng.random_range(0.1..10.0);
            }
        }
        10 => exact_geometry(rng, &mut f, true),
        11 => exact_geometry(rng, &mut f, false),
        12 => f.dv_dy *= 10f64.powf(rng.random_range(-6.0..-2.0)),
        13 => {
            let grow = f.v.length() / dv_scale * rng.random_range(1.0..100.0);
            f.dv_dx *= grow;
            f.dv_dy *= grow;
        }
        14 => {
            let grow = f.v.length() / dv_scale * 10f64.powf(rng.random_range(5.0..7.0));
            f.dv_dx *= grow;
        }
        15 => {
            if rng.random_bool(0.5) {
                f.n = DVec3::ZERO;
            } else {
                f.v = DVec3::ZERO;
            }
        }
        _ => {}
    }
    f
}

/// Geometry whose rounding is exact: n along z, dyadic v and derivatives, an axis
/// permutation for the cube, no bump slope. `tie`: the reflected ray lies exactly on a face
/// edge or corner; otherwise the footprint is exactly isotropic (no curvature, no roughness).
fn exact_geometry(rng: &mut Pcg64, f: &mut FragmentF64, tie: bool) {
    let dyadic = |rng: &mut Pcg64| rng.random_range(1..256) as f64 / 256.0;
    let sign = |rng: &mut Pcg64| if rng.random_bool(0.5) { 1.0 } else { -1.0 };
    let scale = 2f64.powi(rng.random_range(-8..12));
    f.n = DVec3::Z * 2f64.powi(rng.random_range(-8..8));
    if tie {
        let (a, b) = (dyadic(rng), dyadic(rng) * 0.5);
        // r = (v.x, v.y, -v.z): ties x = z, y = z, x = y or a corner.
        let v = match rng.random_range(0..4) {
            0 => DVec3::new(sign(rng) * a, sign(rng) * b * a, -a),
            1 => DVec3::new(sign(rng) * b * a, sign(rng) * a, -a),
            2 => DVec3::new(sign(rng) * a, sign(rng) * a, -b * a),
            _ => DVec3::new(sign(rng) * a, sign(rng) * a, -a),
        };
        f.v = v * scale;
        f.dv_dx = DVec3::new(dyadic(rng), dyadic(rng), 0.0) * scale / 64.0;
        f.dv_dy = DVec3::new(-dyadic(rng), dyadic(rng), 0.0) * scale / 64.0;
    } else {
        f.v = DVec3::new(0.0, 0.0, -1.0) * scale;
        let d = dyadic(rng) * scale / 64.0;
        f.dv_dx = DVec3::X * d;
        f.dv_dy = DVec3::Y * d;
        f.dn_dx = DVec3::ZERO;
        f.dn_dy = DVec3::ZERO;
    }
    if let Some(b) = f.bump.as_mut() {
        b.b = [0.0, 0.0];
        if !tie {
            b.rough = [0.0; 3];
        }
    }
    if f.rotation.is_some() {
        let perms =
            [DMat3::IDENTITY, DMat3::from_cols(DVec3::Y, DVec3::Z, DVec3::X), DMat3::from_diagonal(-DVec3::ONE)];
        f.rotation = Some(perms[rng.random_range(0..perms.len())]);
    }
}
