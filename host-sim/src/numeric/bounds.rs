//! The documented error bounds of each format against the f64 reference (exact
//! eigenvectors, every effect; see README "Error bounds"). Measured by
//! `cargo run --release -p footprint-sim --example error_bounds 100000 7` and set above the
//! worst case seen there (margins of 3 to 20); the cross-checks in `tests/` enforce them. They
//! hold where the face agrees with the reference's (a tie at an edge may pick the other
//! face) and no `saturated` flag is raised.

use crate::numeric::formats::Format;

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
