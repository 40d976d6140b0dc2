//! Invariants of every format: K symmetric positive semi-definite, lambda1 >= lambda2 >= 0,
//! |r1| = 1 within the format's resolution, the reflected ray keeps its angle with the
//! normal, and power-of-two scaling of an input group changes no bit.

use crate::support::{config, effect_sets, fragments};
use footprint_core::mixed::pipeline::Stage;
use footprint_core::mixed::{self, Block};
use footprint_core::{Exact, Full};
use footprint_sim::numeric::convert::{self, HostNum};
use footprint_sim::numeric::formats::{self, Format, TableMode};
use footprint_sim::numeric::fragment::FragmentF64;
use proptest::prelude::*;

/// cos of the angle between v_r and n_mod against that between -v and n_mod (eq. 4 keeps
/// it), from the core's own trace in format S.
fn reflection_angles<F: HostNum>(f: &FragmentF64) -> (f64, f64) {
    let stages = crate::support::stages::<F, Full, Exact>(f);
    let Some((v, n, ray)) = stages.iter().find_map(|s| match s {
        Stage::Reflect { v, n, reflection, .. } => Some((*v, *n, reflection.ray)),
        _ => None,
    }) else {
        return (f64::NAN, 0.0);
    };
    let vec = |b: &Block<F, 3>| glam::DVec3::from_array(convert::values(b));
    let (r, n, v) = (vec(&ray), vec(&n), vec(&Block::new(v, 0)));
    (r.normalize().dot(n.normalize()), -v.normalize().dot(n.normalize()))
}

fn reflection_keeps_angle(format: Format) {
    // Resolution of the format's mantissas, amplified by the few roundings of eq. 4.
    let tol = match format {
        Format::F64 | Format::Fx64 => 1e-12,
        Format::F32 | Format::F32fast => 1e-4,
        Format::Fx32 => 1e-7,
        Format::Fx16 => 2e-3,
    };
    proptest!(config(200), |(f in fragments(footprint_core::EffectSet::FULL))| {
        let (got, want) = footprint_sim::with_format!(format, F => reflection_angles::<F>(&f));
        prop_assert!((got - want).abs() <= tol, "cos {got} vs {want}");
    });
}

fn outputs_are_well_formed(format: Format) {
    proptest!(config(300), |(f in effect_sets().prop_flat_map(fragments))| {
        let fp = crate::support::core_with(&f, format, TableMode::Table10);
        crate::support::assert_well_formed(&fp, &f, format, format.name());
        let unit = fp.major[0].hypot(fp.major[1]);
        // The table's sin/cos pairs are rounded to nearest: |r1| = 1 within 2 LSB.
        let tol = if format == Format::F32fast { 1e-6 } else { 1e-3 };
        prop_assert!((unit - 1.0).abs() <= tol, "|r1| = {unit}");
    });
}

/// Scaling the group (v, dv/dx, dv/dy) or (n, dn/dx, dn/dy) by 2^k gives the same bits.
fn group_scaling_changes_no_bit<F: HostNum>(f: &FragmentF64, kv: i32, kn: i32) -> bool {
    let mut g = *f;
    let (sv, sn) = (2f64.powi(kv), 2f64.powi(kn));
    g.v *= sv;
    g.dv_dx *= sv;
    g.dv_dy *= sv;
    g.n *= sn;
    g.dn_dx *= sn;
    g.dn_dy *= sn;
    let run = |f: &FragmentF64| {
        let (frag, _) = convert::fragment::<F>(f);
        mixed::footprint::<F, Full, Exact>(&frag)
    };
    run(f) == run(&g)
}

fn power_of_two_scaling_is_exact(format: Format) {
    proptest!(config(200), |(f in fragments(footprint_core::EffectSet::FULL), kv in -60i32..60, kn in -60i32..60)| {
        let same = footprint_sim::with_format!(format, F => group_scaling_changes_no_bit::<F>(&f, kv, kn));
        prop_assert!(same);
    });
}

/// The effect set `eval` dispatches on follows the keys present.
#[test]
fn effect_set_follows_inputs() {
    let mut f = crate::support::fragment([0.0, 0.0, -1.0], [0.0, 0.3, 1.0]);
    assert_eq!(formats::effects_of(&f).names().collect::<Vec<_>>(), ["aperture"]);
    f.dn_dx = glam::DVec3::X * 1e-3;
    assert_eq!(formats::effects_of(&f).names().collect::<Vec<_>>(), ["aperture", "curvature"]);
}

crate::format_tests!(reflection_keeps_angle, outputs_are_well_formed, power_of_two_scaling_is_exact);
