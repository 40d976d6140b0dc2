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

/// A point `t` face units along `dir` from `uv` on `face`; beyond [-1, 1]^2 it continues
/// on the face its direction selects (the inverse of method.md section 1, then a new face
/// selection).
fn along(face: u8, uv: [f64; 2], dir: [f64; 2], t: f64) -> (u8, [f64; 2]) {
    let p = [uv[0] + t * dir[0], uv[1] + t * dir[1]];
    if p[0].abs() <= 1.0 && p[1].abs() <= 1.0 {
        (face, p)
    } else {
        face_uv(face_dir(face, p))
    }
}

/// The N texture probes of a footprint (step 10): `centre + (k + 1/2 - N/2) (2 lambda1/N) r1`
/// on the footprint's face, k = 0..N-1, continuing across faces.
pub fn probes(fp: &FootprintF64) -> Vec<(u8, [f64; 2])> {
    let n = f64::from(fp.probes);
    (0..fp.probes)
        .map(|k| along(fp.face, fp.uv, fp.major, (f64::from(k) + 0.5 - n / 2.0) * 2.0 * fp.axes[0] / n))
        .collect()
}

/// The variance (level-0 texels squared, per axis) of one trilinear probe at `lod`: the mip
/// chain's box of 2^lod texels, (4^lod - 1)/12, plus the bilinear tent of half-width 2^lod,
/// 4^lod/6: (4^lod - 1/3)/4 (1/6 at level 0).
pub fn probe_variance(lod: f64) -> f64 {
    (4f64.powf(lod) - 1.0 / 3.0) / 4.0
}

/// The elliptical rule's probes per ratio of the rest of the major axis's deviation to one
/// probe's (decision 59): `N = ceil(COUNT sqrt(rest)/sqrt(probe_variance(lod_minor)))`.
pub const COUNT: f64 = 1.25;

/// How many texels of their level neighbouring probes may lie apart before the level rises
/// (decision 59): `lod >= log2(d/SPACING)`.
pub const SPACING: f64 = 2.0;

/// The elliptical rule's probes (decisions 51, 59): face, face coordinates and weight of each.
#[derive(Clone, Debug, PartialEq)]
pub struct EllipticalProbes {
    /// (face, uv, weight) per probe, row by row along the major axis; the weights sum to 1.
    pub probes: Vec<(u8, [f64; 2], f64)>,
    /// Level of detail of every probe: a whole level, so each probe is one bilinear lookup.
    pub lod: f64,
    /// Distance between neighbouring probes of a row in level-0 texels (0 for one probe).
    pub spacing: f64,
    /// Rows: 1, or 2 at level 0 (+-`offset` along the minor axis).
    pub rows: u32,
    /// Distance of each row from the centre along the minor axis in level-0 texels.
    pub offset: f64,
}

/// The elliptical probe rule (decisions 51 and 59) for a footprint on a face of `face_size`
/// texels. With `sigma_i = L_i/sqrt(3)` (`L_i = lambda_i face_size/2` texels: the second
/// moment of the paper's equal probes over +-lambda1, decision 50):
/// - the minor axis wants the level where one probe's variance is sigma2^2,
///   `lod_minor = log2(4 sigma2^2 + 1/3)/2` ([`probe_variance`]), at least 0; where it lies
///   in (1/2, 1), which rounds to level 1, the probes stay on level 0 in two rows at
///   `+-offset` along r2, `offset^2 = sigma2^2 - 1/6` (the box-built level 1 holds moiré
///   of textures finer than its texel; two level-0 lookups cost one trilinear probe);
/// - the probes of a row carry the rest of the major axis, `rest = sigma1^2 -
///   probe_variance(lod_minor)` (lod_minor 0 for two rows):
///   `N = clamp(ceil(COUNT sqrt(rest) / sqrt(probe_variance(lod_minor))), 1, max_aniso)`,
///   no power of two;
/// - probe k sits at `u_k d` along r1, `u_k = k - (N-1)/2`, weighted `w_k = exp(-(2 u_k /
///   (N-1))^2)` (a Gaussian as Feline's, alpha 1 over the line's half-length), the spacing
///   d such that the weighted variance is the rest: `d^2 sum w u^2 / sum w = rest`;
/// - `lod = max(lod_minor, log2(d / SPACING))` (neighbours at most [`SPACING`] texels of
///   their level apart), clamped to [0, log2 face_size], rounded to the nearest whole level
///   (0 for two rows): one bilinear lookup, 4 texel fetches, per probe.
pub fn elliptical_probes(fp: &FootprintF64, face_size: u32, max_aniso: u32) -> EllipticalProbes {
    let texels = f64::from(face_size) / 2.0;
    let top = f64::from(face_size.max(1)).log2();
    let sigma = fp.axes.map(|l| l * texels / 3f64.sqrt());
    let lod_minor = ((4.0 * sigma[1] * sigma[1] + 1.0 / 3.0).log2() / 2.0).clamp(0.0, top);
    // Two probes per row at u = +-1/2 have spread 1/4: the row holds SPACING^2/4 at most.
    let rest0 = sigma[0] * sigma[0] - probe_variance(0.0);
    let rows = if lod_minor > 0.5 && lod_minor < 1.0 && rest0 <= SPACING * SPACING / 4.0 { 2 } else { 1 };
    let (lod_minor, offset) =
        if rows == 2 { (0.0, (sigma[1] * sigma[1] - probe_variance(0.0)).sqrt()) } else { (lod_minor, 0.0) };
    let rest = (sigma[0] * sigma[0] - probe_variance(lod_minor)).max(0.0);
    let ratio = COUNT * rest.sqrt() / probe_variance(lod_minor).sqrt();
    let most = if rows == 2 { 2 } else { max_aniso.max(1) };
    let n = ratio.ceil().clamp(1.0, f64::from(most)) as u32;
    let offsets: Vec<f64> = (0..n).map(|k| f64::from(k) - f64::from(n - 1) / 2.0).collect();
    let weights: Vec<f64> =
        offsets.iter().map(|u| if n > 1 { (-(2.0 * u / f64::from(n - 1)).powi(2)).exp() } else { 1.0 }).collect();
    let row_total: f64 = weights.iter().sum();
    let spread = offsets.iter().zip(&weights).map(|(u, w)| w * u * u).sum::<f64>() / row_total;
    let total = row_total * f64::from(rows);
    let spacing = if spread > 0.0 { (rest / spread).sqrt() } else { 0.0 };
    let lod = if rows == 2 {
        0.0
    } else if spacing > 0.0 {
        lod_minor.max((spacing / SPACING).log2()).clamp(0.0, top).round()
    } else {
        lod_minor.round()
    };
    let minor = [-fp.major[1], fp.major[0]];
    let sides: &[f64] = if rows == 2 { &[-1.0, 1.0] } else { &[0.0] };
    let probes = sides
        .iter()
        .flat_map(|side| {
            offsets.iter().zip(&weights).map(move |(u, w)| {
                let t = [u * spacing / texels, side * offset / texels];
                let p = [fp.major[0] * t[0] + minor[0] * t[1], fp.major[1] * t[0] + minor[1] * t[1]];
                let len = p[0].hypot(p[1]);
                let (face, uv) =
                    if len > 0.0 { along(fp.face, fp.uv, [p[0] / len, p[1] / len], len) } else { (fp.face, fp.uv) };
                (face, uv, w / total)
            })
        })
        .collect();
    EllipticalProbes { probes, lod, spacing, rows, offset }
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
