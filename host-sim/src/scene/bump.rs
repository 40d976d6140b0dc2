//! Bump maps and the roughness pyramid (method.md section 2 steps 1-2 and "Roughness
//! pyramid"; the paper's Appendix A).
//!
//! A bump map is a repeating square grid of slopes (b1, b2) over a surface's (u, v), one
//! texel per `texel_size` of world length. Slopes are stored for a unit, orthogonal,
//! right-handed parameterisation (dp_du x dp_dv along the normal): there the frame of step 1
//! with h = dp_du gives e2 = +u and e1 = -v, and for a height field H (displacement along
//! the normal) `b1 = -dH/de1 = +dH/dv`, `b2 = -dH/de2 = -dH/du`, so that
//! `n_mod = n_I + |n_I| (b1 e1 + b2 e2)` is the displaced surface's normal to first order
//! ([`heights`](crate::scene::heights) makes them from height fields).
//! At a hit the stored slopes are carried into the hit's own frame by the linear map A of
//! [`BumpMap::fragment_bump`] (identity in that case; it handles stretched, skewed or
//! left-handed parameters, e.g. a normal flipped to face the viewer).
//!
//! Each pyramid level stores per texel the slope moments `E[b]` and `E[b b^T]` over its area;
//! a texel of level k+1 is the mean of its four children (the law of total variance: the
//! spread of the children's means becomes variance), and lookups blend moments, never the
//! factors d.

use super::SceneError;
use crate::numeric::fragment::BumpF64;
use crate::scene::hit::Hit;
use crate::scene::shading::{bump_frame, perturbed_normal};
use glam::{DMat2, DVec2, DVec3};

/// The largest accepted resolution (texels per side).
pub const MAX_RESOLUTION: u32 = 4096;

/// Slope moments over a texel's area: `m1 = E[b] = (E[b1], E[b2])` and
/// `m2 = E[b b^T] = (E[b1 b1], E[b1 b2], E[b2 b2])`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moments {
    /// `E[b]`.
    pub m1: [f64; 2],
    /// `E[b b^T]` as (s11, s12, s22).
    pub m2: [f64; 3],
}

impl Moments {
    fn of_slope(b: [f64; 2]) -> Moments {
        Moments { m1: b, m2: [b[0] * b[0], b[0] * b[1], b[1] * b[1]] }
    }

    fn to_array(self) -> [f64; 5] {
        [self.m1[0], self.m1[1], self.m2[0], self.m2[1], self.m2[2]]
    }

    fn from_array(a: [f64; 5]) -> Moments {
        Moments { m1: [a[0], a[1]], m2: [a[2], a[3], a[4]] }
    }

    /// `self + (other - self) f` per component (exact where both are equal).
    fn lerp(self, other: Moments, f: f64) -> Moments {
        let (a, b) = (self.to_array(), other.to_array());
        Moments::from_array(std::array::from_fn(|k| a[k] + (b[k] - a[k]) * f))
    }
}

/// One pyramid level: `size x size` texels, row-major (row j along v, column i along u).
#[derive(Clone, Debug)]
struct Level {
    size: usize,
    texels: Vec<Moments>,
}

/// A bump map with its roughness pyramid: level k has `resolution >> k` texels per side,
/// each `texel_size 2^k` wide, up to a single texel.
#[derive(Clone, Debug)]
pub struct BumpMap {
    texel_size: f64,
    levels: Vec<Level>,
}

pub(super) fn check_resolution(resolution: u32) -> Result<(), SceneError> {
    if resolution.is_power_of_two() && resolution <= MAX_RESOLUTION {
        Ok(())
    } else {
        Err(SceneError::invalid(
            "bump map",
            format!("resolution {resolution} is not a power of two up to {MAX_RESOLUTION}"),
        ))
    }
}

impl BumpMap {
    /// A bump map from level-0 slopes (b1, b2), row-major (row j along v, column i along u),
    /// `resolution` a power of two up to [`MAX_RESOLUTION`]. Errors on a bad resolution or
    /// texel size, a wrong slope count, or non-finite slopes.
    pub fn from_slopes(resolution: u32, texel_size: f64, slopes: &[[f64; 2]]) -> Result<BumpMap, SceneError> {
        check_resolution(resolution)?;
        if !(texel_size > 0.0 && texel_size.is_finite()) {
            return Err(SceneError::invalid("bump map", format!("texel size {texel_size} is not positive")));
        }
        let n = resolution as usize;
        if slopes.len() != n * n {
            return Err(SceneError::invalid("bump map", format!("{} slopes for a {n}x{n} grid", slopes.len())));
        }
        if slopes.iter().flatten().any(|b| !b.is_finite()) {
            return Err(SceneError::invalid("bump map", "non-finite slope"));
        }
        let mut levels = vec![Level { size: n, texels: slopes.iter().map(|&b| Moments::of_slope(b)).collect() }];
        while let Some(fine) = levels.last().filter(|l| l.size > 1) {
            let size = fine.size / 2;
            let texels = (0..size * size)
                .map(|k| {
                    let (i, j) = (2 * (k % size), 2 * (k / size));
                    let at = |i: usize, j: usize| fine.texels[j * fine.size + i].to_array();
                    let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
                    Moments::from_array(std::array::from_fn(|m| ((a[m] + b[m]) + (c[m] + d[m])) * 0.25))
                })
                .collect();
            levels.push(Level { size, texels });
        }
        Ok(BumpMap { texel_size, levels })
    }

    /// Texels per side at level 0.
    pub fn resolution(&self) -> u32 {
        self.levels[0].size as u32
    }

    /// World length of a level-0 texel.
    pub fn texel_size(&self) -> f64 {
        self.texel_size
    }

    /// Bilinear moments at `uv` (world length, wrapped) on one level; texel centres at
    /// (i + 1/2) times the level's texel size.
    fn bilinear(&self, k: usize, uv: DVec2) -> Moments {
        let level = &self.levels[k];
        let n = level.size as i64;
        let s = uv / (self.texel_size * (k as f64).exp2()) - 0.5;
        let f = s - s.floor();
        let (i0, j0) = ((s.x.floor() as i64).rem_euclid(n), (s.y.floor() as i64).rem_euclid(n));
        let (i1, j1) = ((i0 + 1) % n, (j0 + 1) % n);
        let at = |i: i64, j: i64| level.texels[(j * n + i) as usize];
        let row = |j| at(i0, j).lerp(at(i1, j), f.x);
        row(j0).lerp(row(j1), f.y)
    }

    /// Moments at `uv` for a pixel footprint of `footprint` world length on the map:
    /// level `log2(footprint/texel_size)` clamped to [0, top], bilinear within a level,
    /// linear between the two nearest levels, blending moments.
    pub fn lookup(&self, uv: DVec2, footprint: f64) -> Moments {
        let top = self.levels.len() - 1;
        let level = (footprint / self.texel_size).log2();
        let level = if level > 0.0 { level.min(top as f64) } else { 0.0 };
        let k = level.floor() as usize;
        self.bilinear(k, uv).lerp(self.bilinear((k + 1).min(top), uv), level - level.floor())
    }

    /// The bump of method.md section 2 for a hit: h = dp_du, and (b, B) from the moments at
    /// the hit for the footprint `max(|duv/dx|, |duv/dy|)` (dp_dx, dp_dy expressed in the
    /// hit's (u, v), so world length for a unit parameterisation), carried into the hit's
    /// frame by A and factored by [`roughness`]'s rule; the factor B is scaled by
    /// `k3_scale` (the weight on K3's 1-sigma).
    ///
    /// A: with the frame (e1, e2) of step 1 and `E = [[e1.dp_du, e1.dp_dv], [e2.dp_du,
    /// e2.dp_dv]]`, the surface gradient of H in that frame is `E^-T (dH/du, dH/dv)`, so the
    /// stored b = (dH/dv, -dH/du) maps to `A b` with `A = E^-T [[0, 1], [-1, 0]]`; b -> A b,
    /// Sigma -> A Sigma A^T. A degenerate E (e.g. at a sphere's pole) takes A = I and the
    /// world-length footprint.
    pub fn fragment_bump(&self, hit: &Hit, dp_dx: DVec3, dp_dy: DVec3, k3_scale: f64) -> BumpF64 {
        let s = Surface::at(hit);
        let footprint = s.uv_length(dp_dx).max(s.uv_length(dp_dy));
        let m = self.lookup(hit.uv, footprint);
        let b = s.a * DVec2::from(m.m1);
        let [s11, s12, s22] = covariance(&m);
        let sigma = s.a * DMat2::from_cols_array(&[s11, s12, s12, s22]) * s.a.transpose();
        let rough = factor([sigma.x_axis.x, sigma.y_axis.x, sigma.y_axis.y]);
        BumpF64 { h: hit.dp_du, b: b.to_array(), rough: rough.map(|d| d * k3_scale) }
    }

    /// The level-0 perturbed normal at exactly `hit.uv` (bilinear slopes, carried into the
    /// hit's frame as in [`BumpMap::fragment_bump`], then method.md step 2 with the frame of
    /// step 1), for ground-truth supersampling.
    pub fn fine_normal(&self, hit: &Hit) -> DVec3 {
        let s = Surface::at(hit);
        let b = s.a * DVec2::from(self.bilinear(0, hit.uv).m1);
        perturbed_normal(hit.normal, [s.e1, s.e2], b.to_array())
    }
}

/// The frame of method.md step 1 at a hit, the slope map A and the inverse of E.
struct Surface {
    e1: DVec3,
    e2: DVec3,
    a: DMat2,
    e_inv: Option<DMat2>,
}

impl Surface {
    fn at(hit: &Hit) -> Surface {
        let [e1, e2] = bump_frame(hit.normal, hit.dp_du);
        let e = DMat2::from_cols(
            DVec2::new(e1.dot(hit.dp_du), e2.dot(hit.dp_du)),
            DVec2::new(e1.dot(hit.dp_dv), e2.dot(hit.dp_dv)),
        );
        let det = e.determinant();
        let e_inv = (det != 0.0 && det.is_finite()).then(|| e.inverse());
        let swap = DMat2::from_cols(DVec2::new(0.0, -1.0), DVec2::new(1.0, 0.0));
        let a = e_inv.map_or(DMat2::IDENTITY, |inv| inv.transpose() * swap);
        Surface { e1, e2, a, e_inv }
    }

    /// |(du, dv)| of a surface step (world length if E is degenerate).
    fn uv_length(&self, dp: DVec3) -> f64 {
        match self.e_inv {
            Some(inv) => (inv * DVec2::new(self.e1.dot(dp), self.e2.dot(dp))).length(),
            None => dp.length(),
        }
    }
}

/// Sigma = E[b b^T] - E[b] E[b]^T as (s11, s12, s22).
fn covariance(m: &Moments) -> [f64; 3] {
    let [b1, b2] = m.m1;
    [m.m2[0] - b1 * b1, m.m2[1] - b1 * b2, m.m2[2] - b2 * b2]
}

/// B = [[d1, d2], [0, d3]] with B B^T = Sigma, by method.md's rule and guards.
fn factor([s11, s12, s22]: [f64; 3]) -> [f64; 3] {
    if s22 > 0.0 {
        let rest = s11 - s12 * s12 / s22;
        let d1 = if rest > 0.0 { rest.sqrt() } else { 0.0 };
        [d1, s12 / s22.sqrt(), s22.sqrt()]
    } else {
        [s11.max(0.0).sqrt(), 0.0, 0.0]
    }
}

/// method.md "Roughness pyramid": `b = E[b]`, `Sigma = E[b b^T] - b b^T` factored as
/// B = [[d1, d2], [0, d3]] with `d3 = sqrt(s22)`, `d2 = s12/sqrt(s22)`,
/// `d1 = sqrt(s11 - s12^2/s22)`; s22 <= 0 gives d2 = d3 = 0 and `d1 = sqrt(max(s11, 0))`, a
/// negative `s11 - s12^2/s22` gives d1 = 0. Returns (b, (d1, d2, d3)).
pub fn roughness(m: &Moments) -> ([f64; 2], [f64; 3]) {
    (m.m1, factor(covariance(m)))
}

#[cfg(test)]
impl BumpMap {
    /// The moments of texel (i, j) of level k.
    pub(super) fn texel(&self, k: usize, i: usize, j: usize) -> Moments {
        let l = &self.levels[k];
        l.texels[j * l.size + i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::shapes::{intersect, Shape};
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    fn sigma_of(d: [f64; 3]) -> [f64; 3] {
        // B B^T for B = [[d1, d2], [0, d3]].
        [d[0] * d[0] + d[1] * d[1], d[1] * d[2], d[2] * d[2]]
    }

    #[test]
    fn factorisation_by_hand() {
        let r2 = 2f64.sqrt();
        // Sigma = [[4, 2], [2, 2]], with a mean (1, -1) folded into E[b b^T].
        let m = Moments { m1: [1.0, -1.0], m2: [5.0, 1.0, 3.0] };
        let (b, d) = roughness(&m);
        assert_eq!(b, [1.0, -1.0]);
        for (got, want) in d.iter().zip([r2, r2, r2]) {
            assert!((got - want).abs() < 1e-15, "{d:?}");
        }
        for (got, want) in sigma_of(d).iter().zip([4.0, 2.0, 2.0]) {
            assert!((got - want).abs() < 1e-14);
        }
    }

    #[test]
    fn factorisation_guards() {
        // s22 = 0 exactly (b2 constant): d2 = d3 = 0, d1 = sqrt(s11).
        let m = Moments { m1: [0.5, 0.25], m2: [0.25 + 0.09, 0.125, 0.0625] };
        let (_, d) = roughness(&m);
        assert!((d[0] - 0.3).abs() < 1e-15 && d[1] == 0.0 && d[2] == 0.0, "{d:?}");
        // s22 slightly negative from rounding, and s11 too.
        let (_, d) = roughness(&Moments { m1: [0.1, 0.1], m2: [0.01 - 1e-18, 0.01, 0.01 - 1e-18] });
        assert_eq!(d, [0.0; 3]);
        // Fully correlated: s11 - s12^2/s22 = 1 - (1 + 2^-52)^2 < 0 gives d1 = 0.
        let (_, d) = roughness(&Moments { m1: [0.0; 2], m2: [1.0, 1.0 + f64::EPSILON, 1.0] });
        assert!(d[0] == 0.0 && d[1] >= 1.0 && d[2] == 1.0, "{d:?}");
        assert!(d.iter().all(|x| x.is_finite() && *x >= 0.0));
    }

    #[test]
    fn pyramid_levels_are_means_of_their_children() {
        let mut rng = Pcg64::seed_from_u64(3);
        let slopes: Vec<[f64; 2]> =
            (0..64).map(|_| [rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3)]).collect();
        let map = BumpMap::from_slopes(8, 0.1, &slopes).unwrap();
        assert_eq!(map.levels.len(), 4);
        for k in 1..4 {
            let size = map.levels[k].size;
            for j in 0..size {
                for i in 0..size {
                    let kids = [(0, 0), (1, 0), (0, 1), (1, 1)]
                        .map(|(a, b)| map.texel(k - 1, 2 * i + a, 2 * j + b).to_array());
                    let got = map.texel(k, i, j).to_array();
                    for c in 0..5 {
                        let mean = kids.iter().map(|t| t[c]).sum::<f64>() / 4.0;
                        assert!((got[c] - mean).abs() < 1e-15);
                    }
                }
            }
        }
        // The top texel holds the moments of all slopes.
        let top = map.texel(3, 0, 0);
        let mean1 = slopes.iter().map(|b| b[0]).sum::<f64>() / 64.0;
        let sq12 = slopes.iter().map(|b| b[0] * b[1]).sum::<f64>() / 64.0;
        assert!((top.m1[0] - mean1).abs() < 1e-15 && (top.m2[1] - sq12).abs() < 1e-15);
    }

    #[test]
    fn checkerboard_variance_appears_above_level_zero() {
        // Two constant slopes in a checkerboard: no variance within a texel, but the
        // children's means spread: Sigma = [[0.01, -0.01], [-0.01, 0.01]] at level 1 up.
        let slopes: Vec<[f64; 2]> =
            (0..16 * 16).map(|k| if (k % 16 + k / 16) % 2 == 0 { [0.1, 0.0] } else { [-0.1, 0.2] }).collect();
        let map = BumpMap::from_slopes(16, 0.25, &slopes).unwrap();
        for j in 0..16 {
            for i in 0..16 {
                assert_eq!(roughness(&map.texel(0, i, j)).1, [0.0; 3]);
            }
        }
        for k in 1..map.levels.len() {
            let m = map.texel(k, 0, 0);
            let s = covariance(&m);
            for (got, want) in s.iter().zip([0.01, -0.01, 0.01]) {
                assert!((got - want).abs() < 1e-15, "level {k}: {s:?}");
            }
            let (b, d) = roughness(&m);
            assert!((b[0]).abs() < 1e-15 && (b[1] - 0.1).abs() < 1e-15);
            assert!((d[2] - 0.1).abs() < 1e-12 && (d[1] + 0.1).abs() < 1e-12 && d[0] < 1e-6);
        }
        // A lookup with a two-texel footprint reads level 1 everywhere.
        let m = map.lookup(DVec2::new(1.3, -7.9), 0.5);
        assert!((covariance(&m)[0] - 0.01).abs() < 1e-15);
        assert_eq!(map.lookup(DVec2::new(0.125, 0.125), 0.1), map.texel(0, 0, 0));
    }

    #[test]
    fn constant_slopes_have_no_roughness_anywhere() {
        let map = BumpMap::from_slopes(32, 0.01, &vec![[0.13, -0.37]; 32 * 32]).unwrap();
        for k in 0..map.levels.len() {
            assert_eq!(roughness(&map.texel(k, 0, 0)), ([0.13, -0.37], [0.0; 3]));
        }
        for (uv, fp) in [((0.3, 0.7), 0.0), ((-1.234, 5.6), 0.037), ((9.0, -3.3), 1e3)] {
            let m = map.lookup(DVec2::new(uv.0, uv.1), fp);
            assert_eq!(roughness(&m), ([0.13, -0.37], [0.0; 3]));
        }
    }

    /// fine_normal against the normal of the displaced surface S = P + H n (n = the hit's
    /// normal) for constant slopes, H = alpha (u - u0) + beta (v - v0): at the hit
    /// S_u = P_u + alpha n, S_v = P_v + beta n.
    #[test]
    fn fine_normal_is_the_displaced_surface_normal() {
        let (alpha, beta) = (1e-4, -2e-4);
        let map = BumpMap::from_slopes(4, 0.1, &[[beta, -alpha]; 16]).unwrap();
        let sphere = Shape::Sphere { centre: DVec3::ZERO, radius: 2.0 };
        let hits = [
            // Outside at latitude ~50 degrees (u is stretched by 1/cos), and from inside.
            intersect(&sphere, DVec3::new(0.5, 1.5, 5.0), -DVec3::Z).unwrap(),
            intersect(&sphere, DVec3::ZERO, DVec3::new(0.3, -1.0, 0.4)).unwrap(),
        ];
        for hit in hits {
            let n = hit.unit_normal;
            let su = hit.dp_du + alpha * n;
            let sv = hit.dp_dv + beta * n;
            let mut want = su.cross(sv).normalize();
            if want.dot(n) < 0.0 {
                want = -want;
            }
            let got = map.fine_normal(&hit).normalize();
            let tilt = (want - n).length();
            assert!(tilt > 1e-5 && (got - want).length() <= 1e-3 * tilt, "{got} vs {want}");
        }
    }

    #[test]
    fn fragment_bump_reads_the_footprint_level() {
        let slopes: Vec<[f64; 2]> = (0..64).map(|k| [0.01 * (k % 7) as f64, -0.02 * (k % 3) as f64]).collect();
        let map = BumpMap::from_slopes(8, 0.1, &slopes).unwrap();
        let plane = Shape::Plane { point: DVec3::ZERO, normal: DVec3::Z, extent: 10.0 };
        let hit = intersect(&plane, DVec3::new(0.33, -0.21, 3.0), -DVec3::Z).unwrap();
        // A unit right-handed parameterisation: A = I, footprint = world length.
        let (dx, dy) = (hit.dp_du * 0.2, hit.dp_dv * 0.05);
        let bump = map.fragment_bump(&hit, dx, dy, 1.5);
        let (b, d) = roughness(&map.lookup(hit.uv, 0.2));
        assert_eq!(bump.h, hit.dp_du);
        for (got, want) in bump.b.iter().zip(b) {
            assert!((got - want).abs() < 1e-15);
        }
        for (got, want) in bump.rough.iter().zip(d) {
            assert!((got - 1.5 * want).abs() < 1e-12, "{:?} vs {d:?}", bump.rough);
        }
        assert!(d[0] > 0.0 && d[2] > 0.0);
    }
}
