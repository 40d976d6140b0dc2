//! The documented error bounds of each format against the f64 reference (exact
//! eigenvectors, every effect; see README "Error bounds"). Measured by
//! `cargo run --release -p footprint-sim --example error_bounds 100000 7` and set above the
//! worst case seen there (margins of 3 to 20); the cross-checks in `tests/` enforce them. They
//! hold where the face agrees with the reference's (a tie at an edge may pick the other
//! face) and no `saturated` flag is raised.

use crate::formats::Format;
use crate::mixed::MixedFormat;

/// Bounds on the measures of [`crate::compare::Errors`].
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

/// The documented bounds of `format` (`None`: no accuracy is promised, only finite outputs
/// inside the ranges of method.md; f32fast's approximations err by up to 12.5 %).
pub fn bounds(format: Format) -> Option<Bounds> {
    let b = |k_rel, axes_rel, uv_abs, lod_abs, angle_deg, unit_abs| {
        Some(Bounds { k_rel, axes_rel, uv_abs, lod_abs, angle_deg, unit_abs })
    };
    match format {
        Format::F64 => b(1e-12, 1e-12, 1e-12, 1e-12, 1e-9, 1e-12),
        Format::F32 => b(1e-4, 5e-5, 3e-5, 5e-5, 3e-3, 1e-6),
        Format::F32fast => None,
        Format::I32f32 => b(5e-7, 2e-7, 1e-7, 4e-3, 1e-5, 1e-8),
        Format::I8f24 => b(1e-4, 5e-5, 2e-5, 5e-3, 3e-3, 1e-6),
        Format::I16f16 => b(2e-2, 1e-2, 1e-2, 1e-2, 0.5, 1e-4),
        Format::I4f12 => b(0.3, 0.15, 0.05, 0.5, 5.0, 2e-3),
        // No integer bit: lod >= 1 saturates (flagged); the other measures hold.
        Format::I1f15 => b(4e-2, 2e-2, 1.5e-2, f64::INFINITY, 1.0, 1e-4),
    }
}

/// The documented bounds of a mixed-pipeline format (decision 39), measured by the same
/// `error_bounds` run (100,000 fragments, seed 7) and set above its worst case; each is no
/// looser than the bounds of every format it succeeds ([`MixedFormat::succeeds`]), which a
/// test checks. The lod of fx64 and fx32 keeps 12 fraction bits (floored), fx16's 10.
pub fn mixed_bounds(format: MixedFormat) -> Option<Bounds> {
    let b = |k_rel, axes_rel, uv_abs, lod_abs, angle_deg, unit_abs| {
        Some(Bounds { k_rel, axes_rel, uv_abs, lod_abs, angle_deg, unit_abs })
    };
    match format {
        MixedFormat::F64 => bounds(Format::F64),
        MixedFormat::F32 => bounds(Format::F32),
        MixedFormat::F32fast => None,
        MixedFormat::Fx64 => b(1e-12, 1e-12, 1e-12, 5e-4, 1e-9, 1e-12),
        MixedFormat::Fx32 => b(5e-6, 2e-6, 5e-7, 5e-4, 2e-4, 1e-7),
        MixedFormat::Fx16 => b(4e-2, 2e-2, 1.5e-2, 0.1, 1.0, 1e-4),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every mixed format's bounds are at least as tight as those of the formats it succeeds.
    #[test]
    fn successors_meet_their_predecessors_bounds() {
        for format in MixedFormat::ALL {
            let Some(new) = mixed_bounds(format) else { continue };
            for old in format.succeeds() {
                let old = bounds(*old).expect("a format with bounds succeeds one with bounds");
                let pairs = [
                    (new.k_rel, old.k_rel),
                    (new.axes_rel, old.axes_rel),
                    (new.uv_abs, old.uv_abs),
                    (new.lod_abs, old.lod_abs),
                    (new.angle_deg, old.angle_deg),
                    (new.unit_abs, old.unit_abs),
                ];
                assert!(pairs.iter().all(|(n, o)| n <= o), "{format:?}: {new:?} looser than {old:?}");
            }
        }
    }
}
