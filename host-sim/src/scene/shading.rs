//! The renderer's own shading math: the mirror reflection (method.md eq. 4), the bump frame
//! and perturbed normal (steps 1-2 with 2b's frame fallback) and the probe placement of step
//! 10, written from method.md's conventions apart from `numeric::reference`. Ground truth,
//! point sampling, the GPU peer and the texture lookups of every footprint method use these,
//! so the f64 reference is rated against math that does not share its code.

use crate::numeric::fragment::{BumpF64, FootprintF64};
use crate::scene::cubeface::{face_dir, face_uv};
use glam::DVec3;

/// 2b's frame_fallback threshold: `|h x n|^2 <= 2^-20 |h|^2 |n|^2` (n unit).
const FALLBACK: f64 = 1.0 / 1_048_576.0;

/// The mirror reflection of view ray `v` off normal `n` (eq. 4, neither normalised):
/// `v (n.n) - 2 n (v.n)`, of length |v| |n|^2.
pub fn reflect(v: DVec3, n: DVec3) -> DVec3 {
    v * n.dot(n) - 2.0 * n * v.dot(n)
}

/// The bump frame (e1, e2) of step 1 at normal `n_i` with main direction `h`: with
/// `n = n_i/|n_i|`, `e1 = (h x n)/|h x n|` (east, across the plane of n and h) and
/// `e2 = n x e1` (north, in it). Where h is parallel to n (`|h x n|^2 <= 2^-20 |h|^2`, h = 0
/// included) h is the axis of n's smallest |component| (ties x over y over z), as 2b says.
pub fn bump_frame(n_i: DVec3, h: DVec3) -> [DVec3; 2] {
    let n = n_i.normalize_or_zero();
    let east = h.cross(n);
    let east = if east.length_squared() <= FALLBACK * h.length_squared() * n.length_squared() {
        // The axis of n's smallest |component|; of equals, the first (x over y over z).
        let a = n.abs().to_array();
        let smallest = (1..3).fold(0, |k, i| if a[i] < a[k] { i } else { k });
        DVec3::AXES[smallest].cross(n)
    } else {
        east
    };
    let e1 = east.normalize_or_zero();
    [e1, n.cross(e1)]
}

/// The perturbed normal of step 2, `n_i + |n_i| (b1 e1 + b2 e2)` (unnormalised; the slopes
/// b are relative to a unit normal).
pub fn perturbed_normal(n_i: DVec3, [e1, e2]: [DVec3; 2], b: [f64; 2]) -> DVec3 {
    n_i + n_i.length() * (b[0] * e1 + b[1] * e2)
}

/// Steps 1-2 at once: `n_i` perturbed by `bump`'s slopes in the frame of its main direction.
pub fn bumped_normal(n_i: DVec3, bump: &BumpF64) -> DVec3 {
    perturbed_normal(n_i, bump_frame(n_i, bump.h), bump.b)
}

/// The N texture probes of a footprint (step 10): `centre + (k + 1/2 - N/2) (2 lambda1/N) r1`
/// on the footprint's face, k = 0..N-1; a probe beyond [-1, 1]^2 continues on the face its
/// direction selects (the inverse of method.md section 1, then a new face selection).
pub fn probes(fp: &FootprintF64) -> Vec<(u8, [f64; 2])> {
    let n = f64::from(fp.probes);
    (0..fp.probes)
        .map(|k| {
            let t = (f64::from(k) + 0.5 - n / 2.0) * 2.0 * fp.axes[0] / n;
            let uv = [fp.uv[0] + t * fp.major[0], fp.uv[1] + t * fp.major[1]];
            if uv[0].abs() <= 1.0 && uv[1].abs() <= 1.0 {
                (fp.face, uv)
            } else {
                face_uv(face_dir(fp.face, uv))
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::reference;
    use crate::scene::testing::close;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    #[test]
    fn reflection_is_the_mirror_law() {
        // Head-on off +z: straight back, scaled by |n|^2.
        assert_eq!(reflect(DVec3::new(0.0, 0.0, -3.0), DVec3::new(0.0, 0.0, 2.0)), DVec3::new(0.0, 0.0, 12.0));
        // 45 degrees off the floor: the vertical component flips.
        assert_eq!(reflect(DVec3::new(1.0, -1.0, 0.0), DVec3::Y), DVec3::new(1.0, 1.0, 0.0));
        let (v, n) = (DVec3::new(0.3, -1.2, -5.0), DVec3::new(0.2, 0.9, 0.4));
        let r = reflect(v, n);
        let nn = n.length_squared();
        assert!((r.length() - v.length() * nn).abs() < 1e-12);
        // Equal angles to the normal, in the plane of v and n.
        assert!((r.dot(n) + v.dot(n) * nn).abs() < 1e-12 && r.dot(v.cross(n)).abs() < 1e-12);
    }

    #[test]
    fn bump_frame_by_hand_and_its_fallback() {
        // n = +z, h = +x: e1 = x cross z = -y (east), e2 = z cross -y = +x (north, along h).
        let [e1, e2] = bump_frame(DVec3::new(0.0, 0.0, 4.0), DVec3::new(2.0, 0.0, 0.0));
        assert!(close(e1, -DVec3::Y, 1e-15) && close(e2, DVec3::X, 1e-15), "{e1} {e2}");
        // h parallel to n, and h = 0: the axis of n's smallest component (x wins the tie).
        for h in [DVec3::new(0.0, 0.0, 1.0), DVec3::ZERO] {
            assert_eq!(bump_frame(DVec3::new(0.0, 0.0, 3.0), h), [-DVec3::Y, DVec3::X]);
        }
        let n = DVec3::new(0.3, -0.5, 0.8);
        let [e1, e2] = bump_frame(n, DVec3::new(0.1, 1.0, 0.2));
        let unit = n.normalize();
        assert!((e1.length() - 1.0).abs() < 1e-15 && (e2.length() - 1.0).abs() < 1e-15);
        assert!(e1.dot(unit).abs() < 1e-15 && e2.dot(unit).abs() < 1e-15 && e1.dot(e2).abs() < 1e-15);
        assert!(close(e1.cross(e2), unit, 1e-15));
    }

    #[test]
    fn perturbed_normal_tilts_by_the_slopes() {
        let n_i = DVec3::new(0.0, 0.0, 2.0);
        let bump = BumpF64 { h: DVec3::X, b: [0.25, -0.5], rough: [0.0; 3] };
        // e1 = -y, e2 = +x: n_i + 2 (0.25 (-y) - 0.5 x).
        assert_eq!(bumped_normal(n_i, &bump), DVec3::new(-1.0, -0.5, 2.0));
        assert_eq!(perturbed_normal(n_i, [DVec3::X, DVec3::Y], [0.0, 0.0]), n_i);
    }

    fn footprint(face: u8, uv: [f64; 2], lambda1: f64, major: [f64; 2], probes: u32) -> FootprintF64 {
        FootprintF64 { face, uv, k: [0.0; 3], axes: [lambda1, 0.0], major, probes, lod: 0.0, flags: 0 }
    }

    #[test]
    fn probes_step_along_the_major_axis_and_across_the_edge() {
        let one = probes(&footprint(4, [0.25, -0.5], 0.1, [0.0, 1.0], 1));
        assert_eq!(one, vec![(4, [0.25, -0.5])]);
        // On +z at u = 1 with lambda1 = 1/16 along u: probes at u = 1 + (k - 3/2)/32; the
        // outer two continue on +x, where r = (1 + t, 0, 1) gives u = -1/(1 + t).
        let p = probes(&footprint(4, [1.0, 0.0], 1.0 / 16.0, [1.0, 0.0], 4));
        let want = [(4, 1.0 - 3.0 / 64.0), (4, 1.0 - 1.0 / 64.0), (0, -64.0 / 65.0), (0, -64.0 / 67.0)];
        for ((face, uv), (wf, wu)) in p.iter().zip(want) {
            assert!(*face == wf && (uv[0] - wu).abs() <= 1e-15 && uv[1] == 0.0, "{p:?}");
        }
    }

    /// The renderer's math and the f64 reference's, written apart, agree on random inputs.
    #[test]
    fn agrees_with_the_reference() {
        let mut rng = Pcg64::seed_from_u64(7);
        let mut vec =
            || DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        for _ in 0..10_000 {
            let (v, n, h) = (vec(), vec(), vec());
            let b = [v.x * 0.3, h.y * 0.3];
            let r = reflect(v, n);
            assert!(close(r, reference::reflect(v, n), 1e-12 * r.length()));
            let (e1, e2, _) = reference::local_frame(n, h);
            let [f1, f2] = bump_frame(n, h);
            assert!(close(f1, e1, 1e-12) && close(f2, e2, 1e-12));
            let m = perturbed_normal(n, [f1, f2], b);
            assert!(close(m, reference::perturbed_normal(n, e1, e2, b), 1e-12 * m.length()));
        }
        for n in [DVec3::Z, DVec3::new(0.0, 2.0, 0.0), DVec3::new(1.0, 1.0, 1.0), DVec3::new(-3.0, 0.0, 3.0)] {
            let (e1, e2, fallback) = reference::local_frame(n, n);
            assert!(fallback);
            assert_eq!(bump_frame(n, n), [e1, e2]);
        }
    }
}
