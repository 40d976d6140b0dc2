//! The accuracy of one configuration against the f64 reference on a corpus.

use crate::numeric::compare::{compare, quantile};
use crate::numeric::formats::{Format, TableMode};
use crate::numeric::fragment::{FootprintF64, FragmentF64};
use crate::numeric::reference;
use footprint_core::{EffectSet, Flags};

/// Accuracy of one configuration against the reference.
#[derive(Clone, Debug, Default)]
pub struct Accuracy {
    /// Fragments compared.
    pub fragments: usize,
    /// lod error: max, p99, mean (levels).
    pub lod: [f64; 3],
    /// Fragments whose integer mip level differs.
    pub level_changes: usize,
    /// Major-axis angle error, degrees mod 180, where lambda1/lambda2 >= 1.5 and the
    /// reference lays more than one probe (only then does r1 steer anything): p99, max.
    pub angle: [f64; 2],
    /// Relative axis-ratio error where the reference's lambda1 is at least one texel, p99.
    pub ratio_p99: f64,
    /// Share of fragments whose probe count differs.
    pub probe_disagreement: f64,
    /// Fragments whose face differs (counted, not dropped).
    pub face_mismatches: usize,
    /// K relative error where the reference's lambda1 is at least one texel, p99.
    pub k_rel_p99: f64,
    /// Share of fragments with each flag (bit order of method.md 2b).
    pub flag_rates: [f64; 9],
}

/// The accuracy of `format` and `mode` on `frags` (each with its effect set).
pub fn accuracy(frags: &[(FragmentF64, EffectSet)], format: Format, mode: TableMode) -> Accuracy {
    accuracy_of(frags, |f, e| crate::numeric::formats::evaluate(f, e, format, mode))
}

/// The accuracy of `eval` (a fragment and its effect set to a footprint) on `frags`.
fn accuracy_of(frags: &[(FragmentF64, EffectSet)], eval: impl Fn(&FragmentF64, EffectSet) -> FootprintF64) -> Accuracy {
    let mut a = Accuracy { fragments: frags.len(), ..Accuracy::default() };
    let (mut lods, mut angles, mut ratios, mut ks) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut probes_differ = 0;
    for (f, e) in frags {
        let r = reference::footprint(f);
        let fp = eval(f, *e);
        let err = compare(&fp, &r);
        for (bit, rate) in a.flag_rates.iter_mut().enumerate() {
            *rate += f64::from(u8::from(fp.flags & (1 << bit) != 0));
        }
        a.face_mismatches += usize::from(err.face_mismatch);
        probes_differ += usize::from(err.probes_differ);
        if Flags(r.flags).contains(Flags::DEGENERATE) {
            continue;
        }
        lods.push(err.lod_abs);
        a.level_changes += usize::from(fp.lod.floor() != r.lod.floor());
        // Below one level-0 texel the footprint is floored away (lod 0, N 1): its K and
        // direction are rounding noise that no output depends on (the paraboloid).
        let resolvable = r.axes[0] * f.face_size as f64 / 2.0 >= 1.0;
        if r.probes > 1 {
            angles.extend(err.angle_deg);
        }
        if resolvable && err.k_rel.is_finite() {
            ks.push(err.k_rel);
        }
        if resolvable && r.axes[1] > 0.0 && fp.axes[1] > 0.0 {
            let (rr, fr) = (r.axes[0] / r.axes[1], fp.axes[0] / fp.axes[1]);
            ratios.push((fr / rr - 1.0).abs());
        }
    }
    let n = frags.len().max(1) as f64;
    a.flag_rates.iter_mut().for_each(|r| *r /= n);
    a.probe_disagreement = probes_differ as f64 / n;
    let mean = if lods.is_empty() { 0.0 } else { lods.iter().sum::<f64>() / lods.len() as f64 };
    a.lod = [quantile(&mut lods.clone(), 1.0), quantile(&mut lods, 0.99), mean];
    a.angle = [quantile(&mut angles.clone(), 0.99), quantile(&mut angles, 1.0)];
    a.ratio_p99 = quantile(&mut ratios, 0.99);
    a.k_rel_p99 = quantile(&mut ks, 0.99);
    a
}
