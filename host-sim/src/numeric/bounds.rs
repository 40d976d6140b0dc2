//! The documented error bounds of each format against the f64 reference (exact
//! eigenvectors, every effect; see README "Error bounds"). Measured by
//! `cargo run --release -p footprint-sim --example error_bounds 100000 7` and set above the
//! worst case seen there (margins of 3 to 20); the cross-checks in `tests/` enforce them. They
//! hold where the face agrees with the reference's (a tie at an edge may pick the other
//! face), no `saturated` flag is raised and the face projection cancels at most
//! [`CANCELLATION_LIMIT`]-fold; [`Bounds::conditioned`] widens them beyond (decision 47).

use crate::numeric::formats::Format;
use crate::numeric::fragment::FragmentF64;
use crate::numeric::reference;

/// Bounds on the measures of [`crate::numeric::compare::Errors`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// K, relative (Frobenius).
    pub k_rel: f64,
    /// Semi-axes, relative to lambda1.
    pub axes_rel: f64,
    /// Face coordinates, absolute.
    pub uv_abs: f64,
    /// Level of detail, levels (fixed formats keep 8 fraction bits, floored).
    pub lod_abs: f64,
    /// Major axis, degrees (where the axis ratio is at least 1.5).
    pub angle_deg: f64,
    /// |r1| - 1, absolute.
    pub unit_abs: f64,
}

/// The documented bounds of `format` (decision 39; `None`: no accuracy is promised, only
/// finite outputs inside the ranges of method.md; f32fast's approximations err by up to
/// 12.5 %). Each is no looser than the bounds of every format it replaced
/// ([`REPLACED`]), which a test checks. The lod of fx64 and fx32 keeps 12 fraction bits
/// (floored), fx16's 10.
pub fn bounds(format: Format) -> Option<Bounds> {
    let b = |k_rel, axes_rel, uv_abs, lod_abs, angle_deg, unit_abs| {
        Some(Bounds { k_rel, axes_rel, uv_abs, lod_abs, angle_deg, unit_abs })
    };
    match format {
        Format::F64 => b(1e-12, 1e-12, 1e-12, 1e-12, 1e-9, 1e-12),
        Format::F32 => b(1e-4, 5e-5, 3e-5, 5e-5, 3e-3, 1e-6),
        Format::F32fast => None,
        Format::Fx64 => b(1e-12, 1e-12, 1e-12, 5e-4, 1e-9, 1e-12),
        Format::Fx32 => b(5e-6, 2e-6, 5e-7, 5e-4, 2e-4, 1e-7),
        Format::Fx16 => b(4e-2, 2e-2, 1.5e-2, 0.1, 1.0, 1e-4),
    }
}

/// The largest [`cancellation`] under which [`bounds`] hold (decision 47).
pub const CANCELLATION_LIMIT: f64 = 8.0;

/// How much the face projection cancels of the footprint's factor columns (>= 1; infinite
/// when nothing is left): `sum |c| |c_perp| / sum |c_perp|^2` over the 3-vector columns `c`
/// of F = [rho dr/dx, rho dr/dy, B' columns] before projection (steps 4-7), `c_perp` the
/// part of `c` across the ray r. The projection drops what lies along r, so an error in r's
/// direction (fx16: about 1e-3, from its 12-bit v.n word) reaches the projected columns
/// scaled by |c| rather than |c_perp|: K's relative error grows by this factor in every
/// format. A rotation, and scaling a group as [`reference::scaled`] does, leave it
/// unchanged (every column has the ray's degree in each group).
pub fn cancellation(f: &FragmentF64) -> f64 {
    let f = &reference::scaled(f);
    let s = reference::surface(f);
    let r = reference::reflect(f.v, s.n);
    let bump = s.bump_columns.map(|w| reference::bump_derivative(f.v, s.n, w));
    let rough = s.rough;
    let columns = [
        f.pixel_radius * reference::reflected_derivative(f.v, s.n, f.dv_dx, f.dn_dx),
        f.pixel_radius * reference::reflected_derivative(f.v, s.n, f.dv_dy, f.dn_dy),
        rough[0] * bump[0],
        rough[1] * bump[0] + rough[2] * bump[1],
    ];
    let along = r.normalize_or_zero();
    let (mut whole, mut across) = (0.0, 0.0);
    for c in columns {
        let perp = (c - c.dot(along) * along).length();
        whole += c.length() * perp;
        across += perp * perp;
    }
    let ratio = whole / across;
    if ratio.is_finite() {
        ratio
    } else {
        f64::INFINITY
    }
}

impl Bounds {
    /// The bounds for fragment `f` (decision 47): the relative measures (K, axes, lod,
    /// angle) widened by `cancellation(f) / CANCELLATION_LIMIT` where that exceeds 1; the
    /// face coordinates and |r1| do not go through the projection's cancellation.
    pub fn conditioned(self, f: &FragmentF64) -> Bounds {
        let widen = (cancellation(f) / CANCELLATION_LIMIT).max(1.0);
        Bounds {
            k_rel: self.k_rel * widen,
            axes_rel: self.axes_rel * widen,
            lod_abs: self.lod_abs * widen,
            angle_deg: self.angle_deg * widen,
            ..self
        }
    }
}

/// A format the core computed in before decision 42, with its documented bounds (measured
/// the same way) and its successor, whose name `--format` now takes it for.
#[derive(Clone, Copy, Debug)]
pub struct Replaced {
    /// Its name (an alias of the successor's).
    pub name: &'static str,
    /// Its documented bounds (`None`: f32fast's, none).
    pub bounds: Option<Bounds>,
    /// The format that replaced it.
    pub successor: Format,
}

/// The formats the core computed in before decision 42 (fixed formats of the `fixed` crate
/// with per-vector exponents, floats with them too), their bounds as documented then.
pub const REPLACED: [Replaced; 8] = {
    const fn b(k_rel: f64, axes_rel: f64, uv_abs: f64, lod_abs: f64, angle_deg: f64, unit_abs: f64) -> Option<Bounds> {
        Some(Bounds { k_rel, axes_rel, uv_abs, lod_abs, angle_deg, unit_abs })
    }
    const fn r(name: &'static str, bounds: Option<Bounds>, successor: Format) -> Replaced {
        Replaced { name, bounds, successor }
    }
    [
        r("f64", b(1e-12, 1e-12, 1e-12, 1e-12, 1e-9, 1e-12), Format::F64),
        r("f32", b(1e-4, 5e-5, 3e-5, 5e-5, 3e-3, 1e-6), Format::F32),
        r("f32fast", None, Format::F32fast),
        r("i32f32", b(5e-7, 2e-7, 1e-7, 4e-3, 1e-5, 1e-8), Format::Fx64),
        r("i8f24", b(1e-4, 5e-5, 2e-5, 5e-3, 3e-3, 1e-6), Format::Fx32),
        r("i16f16", b(2e-2, 1e-2, 1e-2, 1e-2, 0.5, 1e-4), Format::Fx32),
        r("i4f12", b(0.3, 0.15, 0.05, 0.5, 5.0, 2e-3), Format::Fx16),
        // No integer bit: lod >= 1 saturated (flagged); the other measures held.
        r("i1f15", b(4e-2, 2e-2, 1.5e-2, f64::INFINITY, 1.0, 1e-4), Format::Fx16),
    ]
};

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// A ray derivative across the ray cancels nothing; one 50 times longer along the ray than
    /// across it cancels 50-fold, whatever the groups' scales; only that widens the bounds.
    #[test]
    fn cancellation_measures_what_the_projection_drops() {
        let mut f = FragmentF64::new(DVec3::new(0.0, 0.0, -500.0), DVec3::Z);
        f.dv_dx = DVec3::X;
        f.dv_dy = DVec3::Y;
        assert!((cancellation(&f) - 1.0).abs() < 1e-12, "{}", cancellation(&f));
        f.dv_dx = DVec3::new(1.0, 0.0, -50.0);
        f.dv_dy = DVec3::ZERO;
        let a = cancellation(&f);
        assert!((a - 50.0f64.hypot(1.0)).abs() < 1e-9, "{a}");
        let mut g = f;
        (g.v, g.dv_dx, g.n) = (f.v * 2f64.powi(-700), f.dv_dx * 2f64.powi(-700), f.n * 2f64.powi(600));
        assert_eq!(cancellation(&g), a);
        let b = bounds(Format::Fx16).expect("fx16 has bounds");
        let wide = b.conditioned(&f);
        assert!((wide.k_rel / b.k_rel - a / CANCELLATION_LIMIT).abs() < 1e-12 && wide.uv_abs == b.uv_abs);
        f.dv_dx = DVec3::new(1.0, 0.0, -4.0);
        assert_eq!(b.conditioned(&f), b);
    }

    /// Every format's bounds are at least as tight as those of the formats it replaced, and
    /// each replaced name parses to its successor.
    #[test]
    fn successors_meet_the_replaced_formats_bounds() {
        for old in REPLACED {
            assert_eq!(Format::parse(old.name), Ok(old.successor), "{}", old.name);
            let Some(was) = old.bounds else { continue };
            let new = bounds(old.successor).expect("a format with bounds is replaced by one with bounds");
            let pairs = [
                (new.k_rel, was.k_rel),
                (new.axes_rel, was.axes_rel),
                (new.uv_abs, was.uv_abs),
                (new.lod_abs, was.lod_abs),
                (new.angle_deg, was.angle_deg),
                (new.unit_abs, was.unit_abs),
            ];
            assert!(
                pairs.iter().all(|(n, o)| n <= o),
                "{:?}: {new:?} looser than {}'s {was:?}",
                old.successor,
                old.name
            );
        }
    }
}
