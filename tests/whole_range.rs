//! Robustness over the whole f64 range (issue 10, item 7): fragments whose every number is
//! any finite f64, subnormals and values near f64::MAX included, mixed magnitudes inside one
//! vector and one group. Every format answers without panicking, with finite outputs inside
//! their documented ranges and `degenerate` exactly when n or v is zero; `eval` answers the
//! same fragment as a JSON line. Error bounds are the accuracy properties' business, on
//! their own distributions.

use crate::support::{config, whole_range_fragments};
use footprint_core::Flags;
use footprint_sim::commands::eval::{self, Engine, LineError};
use footprint_sim::numeric::formats::{self, Format, TableMode};
use footprint_sim::numeric::fragment::{FootprintF64, FragmentF64};
use glam::DVec3;
use proptest::prelude::*;
use serde_json::Value;

/// The fragment as an `eval` input line (numbers in shortest round-trip form).
fn json_line(f: &FragmentF64) -> String {
    let vec = |v: DVec3| format!("[{:e},{:e},{:e}]", v.x, v.y, v.z);
    let list = |x: &[f64]| format!("[{}]", x.iter().map(|c| format!("{c:e}")).collect::<Vec<_>>().join(","));
    let mut line = format!(r#"{{"v":{},"n":{},"dv_dx":{},"dv_dy":{}"#, vec(f.v), vec(f.n), vec(f.dv_dx), vec(f.dv_dy));
    if f.dn_dx != DVec3::ZERO || f.dn_dy != DVec3::ZERO {
        line += &format!(r#","dn_dx":{},"dn_dy":{}"#, vec(f.dn_dx), vec(f.dn_dy));
    }
    if let Some(b) = f.bump {
        line += &format!(r#","bump":{{"h":{},"b":{},"rough":{}}}"#, vec(b.h), list(&b.b), list(&b.rough));
    }
    if let Some(a) = f.rotation {
        let rows = (0..3).map(|i| vec(a.row(i))).collect::<Vec<_>>().join(",");
        line += &format!(r#","rotation":[{rows}]"#);
    }
    line + &format!(r#","face_size":{},"max_aniso":{},"pixel_radius":{:e}}}"#, f.face_size, f.max_aniso, f.pixel_radius)
}

/// Whether a JSON value holds a null anywhere (serde_json prints a non-finite f64 so).
fn has_null(v: &Value) -> bool {
    match v {
        Value::Null => true,
        Value::Array(a) => a.iter().any(has_null),
        Value::Object(o) => o.values().any(has_null),
        _ => false,
    }
}

/// What any footprint of any finite fragment satisfies, in every format.
fn check(fp: &FootprintF64, f: &FragmentF64, format: Format, mode: TableMode) -> Result<(), TestCaseError> {
    let all = fp.uv.iter().chain(&fp.k).chain(&fp.axes).chain(&fp.major).chain([&fp.lod]);
    for x in all {
        prop_assert!(x.is_finite(), "non-finite output");
    }
    prop_assert!(fp.face < 6);
    // The core takes face_size_log2 <= 30 and max_aniso_log2 <= 16.
    let top = f64::from(f.face_size.trailing_zeros().min(30)).min(format.plain_max());
    prop_assert!(fp.lod >= 0.0 && fp.lod <= top, "lod {} outside [0, {top}]", fp.lod);
    prop_assert!(fp.probes.is_power_of_two() && fp.probes <= f.max_aniso.min(1 << 16), "N = {}", fp.probes);
    prop_assert!(fp.axes[0] >= fp.axes[1] && fp.axes[1] >= 0.0, "axes {:?}", fp.axes);
    prop_assert!(fp.k[0] >= 0.0 && fp.k[2] >= 0.0, "K diagonal {:?}", fp.k);
    // r1 is a unit vector: the table's pairs are rounded sin/cos, exact mode divides
    // (f32fast's reciprocal and square root err by up to 12.5 % and 6 %).
    let unit = fp.major[0].hypot(fp.major[1]);
    let tol = match (format, mode) {
        (Format::F32fast, TableMode::Exact) => 0.2,
        (Format::F32fast, _) => 1e-6,
        _ => 1e-3,
    };
    prop_assert!((unit - 1.0).abs() <= tol, "|r1| = {unit}");
    // n_mod = n + |n| (b1 e1 + b2 e2) is zero only with n, and |v_r| = |v| |n_mod|^2: a
    // fragment is degenerate exactly when n or v is zero, whatever the magnitudes.
    let degenerate = f.n == DVec3::ZERO || f.v == DVec3::ZERO;
    let flags = Flags(fp.flags);
    prop_assert_eq!(
        flags.contains(Flags::DEGENERATE),
        degenerate,
        "degenerate, flags {:?}",
        flags.names().collect::<Vec<_>>()
    );
    if degenerate {
        prop_assert_eq!(Flags(fp.flags & !Flags::SATURATED.0), Flags::DEGENERATE);
        prop_assert!(fp.face == 4 && fp.k == [0.0; 3] && fp.axes == [0.0; 2] && fp.probes == 1, "{fp:?}");
    }
    Ok(())
}

fn whole_range_inputs_are_answered(format: Format) {
    let modes = prop::sample::select(TableMode::ALL.to_vec());
    proptest!(config(300), |(f in whole_range_fragments(), mode in modes)| {
        let fp = formats::evaluate(&f, formats::effects_of(&f), format, mode);
        check(&fp, &f, format, mode)?;
        let line = json_line(&f);
        match eval::answer(&line, Engine::Core(format, mode)) {
            Ok(out) => prop_assert!(!has_null(&out), "{line}: {out}"),
            Err(e) => prop_assert!(false, "{line}: {e}"),
        }
    });
}

/// The plain f64 reference and `--trace` on the same fragments: no panic, and either an
/// answer without nulls or an error record saying why (the reference overflows or
/// underflows where the core rescales).
#[test]
fn reference_and_trace_answer_the_whole_range() {
    let fixed = prop::sample::select(Format::ALL[3..].to_vec());
    proptest!(config(200), |(f in whole_range_fragments(), format in fixed)| {
        let line = json_line(&f);
        match eval::answer(&line, Engine::Reference) {
            Ok(out) => prop_assert!(!has_null(&out), "{line}: {out}"),
            Err(e) => prop_assert!(matches!(e, LineError::ResultNotFinite { by_reference: true, .. }), "{line}: {e}"),
        }
        // The trace converts every finite input.
        if let Err(e) = eval::answer(&line, Engine::Trace(format, TableMode::Table10)) {
            prop_assert!(false, "{line}: {e}");
        }
    });
}

crate::format_tests!(whole_range_inputs_are_answered);
