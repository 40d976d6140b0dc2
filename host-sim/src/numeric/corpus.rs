//! Reproducible fragment corpora: random fragments from a seed, shaped like the pixels of
//! real scenes (a camera with a focal distance of hundreds of pixels, surfaces facing it,
//! curvature, bumps and rotations of realistic size).

use crate::numeric::fragment::{BumpF64, FragmentF64};
use footprint_core::EffectSet;
use glam::{DMat3, DQuat, DVec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// A unit vector uniform on the sphere.
fn unit(rng: &mut Pcg64) -> DVec3 {
    loop {
        let v = DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let l = v.length_squared();
        if l > 1e-6 && l <= 1.0 {
            return v / l.sqrt();
        }
    }
}

/// `10^x` for x uniform in `range`.
fn log_uniform(rng: &mut Pcg64, range: core::ops::Range<f64>) -> f64 {
    10f64.powf(rng.random_range(range))
}

/// One random fragment with the effects of `effects`.
pub fn random_fragment(rng: &mut Pcg64, effects: EffectSet) -> FragmentF64 {
    let z0 = rng.random_range(200.0..2000.0);
    let half = z0 * rng.random_range(0.1..1.0);
    let v = DVec3::new(rng.random_range(-half..half), rng.random_range(-half..half), -z0);
    // A normal facing the viewer (v . n < 0), of arbitrary length.
    let mut n = unit(rng);
    if n.dot(v) > 0.0 {
        n = -n;
    }
    let n_scale = log_uniform(rng, -3.0..3.0);
    let mut f = FragmentF64::new(v, n * n_scale);
    // A posed camera: rotate the whole eye frame.
    let pose = DQuat::from_axis_angle(unit(rng), rng.random_range(0.0..std::f64::consts::TAU));
    let scale = log_uniform(rng, -2.0..2.0);
    f.v = pose * f.v * scale;
    f.dv_dx = pose * DVec3::X * scale;
    f.dv_dy = pose * DVec3::Y * scale;
    f.n = pose * f.n;
    if effects.curvature {
        // Curvature radius from 10 to 10^5 pixels of the object's projection.
        let k = 1.0 / log_uniform(rng, 1.0..5.0);
        f.dn_dx = (pose * unit(rng)) * n_scale * k;
        f.dn_dy = (pose * unit(rng)) * n_scale * k;
    }
    if effects.bump {
        f.bump = Some(BumpF64 {
            h: unit(rng) * log_uniform(rng, -2.0..2.0),
            b: [rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3)],
            rough: [rng.random_range(0.0..0.05), rng.random_range(-0.02..0.02), rng.random_range(0.0..0.05)],
        });
    }
    if effects.rotation {
        f.rotation =
            Some(DMat3::from_quat(DQuat::from_axis_angle(unit(rng), rng.random_range(0.0..std::f64::consts::TAU))));
    }
    f.face_size = 1 << rng.random_range(6..=11);
    f
}

/// `count` random fragments from `seed` (the same seed gives the same corpus).
pub fn random_fragments(seed: u64, count: usize, effects: EffectSet) -> Vec<FragmentF64> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count).map(|_| random_fragment(&mut rng, effects)).collect()
}
