//! Error of one footprint against the f64 reference, in the measures the reports use.

use crate::numeric::fragment::FootprintF64;

/// How far a footprint is from the reference's.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Errors {
    /// `|K - K_ref|_F / |K_ref|_F` (0 when both are 0; infinite when only K_ref is 0).
    pub k_rel: f64,
    /// `max_i |lambda_i - lambda_i,ref| / lambda1_ref` (as k_rel for zeros).
    pub axes_rel: f64,
    /// `max |uv - uv_ref|`.
    pub uv_abs: f64,
    /// `|lod - lod_ref|` in levels.
    pub lod_abs: f64,
    /// Angle between the major axes in degrees, modulo 180, where the reference's axis
    /// ratio is at least 1.5 (`None` otherwise).
    pub angle_deg: Option<f64>,
    /// Whether the faces differ.
    pub face_mismatch: bool,
    /// Whether the probe counts differ.
    pub probes_differ: bool,
}

fn rel(diff: f64, scale: f64) -> f64 {
    if scale > 0.0 {
        diff / scale
    } else if diff == 0.0 {
        0.0
    } else {
        f64::INFINITY
    }
}

/// The errors of `fp` against `reference`.
pub fn compare(fp: &FootprintF64, reference: &FootprintF64) -> Errors {
    let k_norm = |k: &[f64; 3]| (k[0] * k[0] + 2.0 * k[1] * k[1] + k[2] * k[2]).sqrt();
    let dk = [fp.k[0] - reference.k[0], fp.k[1] - reference.k[1], fp.k[2] - reference.k[2]];
    let axes_diff = (fp.axes[0] - reference.axes[0]).abs().max((fp.axes[1] - reference.axes[1]).abs());
    let ratio = reference.axes[0] / reference.axes[1];
    let angle_deg = (reference.axes[1] == 0.0 && reference.axes[0] > 0.0 || ratio >= 1.5).then(|| {
        let a = fp.major[1].atan2(fp.major[0]);
        let b = reference.major[1].atan2(reference.major[0]);
        let d = (a - b).to_degrees().rem_euclid(180.0);
        d.min(180.0 - d)
    });
    Errors {
        k_rel: rel(k_norm(&dk), k_norm(&reference.k)),
        axes_rel: rel(axes_diff, reference.axes[0]),
        uv_abs: (fp.uv[0] - reference.uv[0]).abs().max((fp.uv[1] - reference.uv[1]).abs()),
        lod_abs: (fp.lod - reference.lod).abs(),
        angle_deg,
        face_mismatch: fp.face != reference.face,
        probes_differ: fp.probes != reference.probes,
    }
}

/// The `p`-quantile (0..=1) of `values` (sorted in place; 0 for none).
pub fn quantile(values: &mut [f64], p: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(|a, b| a.total_cmp(b));
    let i = ((values.len() - 1) as f64 * p).round() as usize;
    values[i]
}
