//! Every vocabulary's names read back to their values, and nothing else reads.

use footprint_core::{EffectSet, Face, StageKind, TableMode};
use std::collections::HashSet;
use std::fmt::Display;
use std::str::FromStr;

/// Each of `all` displays as a distinct name that parses back to it.
fn round_trip<T: Copy + PartialEq + std::fmt::Debug + Display + FromStr>(all: &[T]) {
    let names: HashSet<String> = all.iter().map(ToString::to_string).collect();
    assert_eq!(names.len(), all.len(), "names not distinct");
    for &v in all {
        assert_eq!(v.to_string().parse::<T>().ok(), Some(v), "{v}");
    }
}

#[test]
fn names_read_back() {
    round_trip(&EffectSet::ALL);
    round_trip(&Face::ALL);
    round_trip(&TableMode::ALL);
    round_trip(&StageKind::ALL);
}

#[test]
fn effect_sets_read_in_any_order_and_with_commas() {
    let full = Ok(EffectSet::FULL);
    for s in ["full", "curvature+bump+rotation", "rotation,bump,curvature", "aperture+rotation+curvature+bump"] {
        assert_eq!(s.parse::<EffectSet>(), full, "{s}");
    }
    assert_eq!("aperture".parse::<EffectSet>(), Ok(EffectSet::default()));
    assert_eq!(EffectSet::FULL.names().collect::<Vec<_>>(), ["aperture", "curvature", "bump", "rotation"]);
}

#[test]
fn unknown_names_are_errors() {
    for s in ["", "glitter", "curvature+curvature", "bump+", "Aperture"] {
        assert!(s.parse::<EffectSet>().is_err(), "{s:?}");
    }
    for s in ["", "x", "+X", "+x "] {
        assert!(s.parse::<Face>().is_err(), "{s:?}");
    }
    for s in ["", "12", "0", "Exact", "010"] {
        assert!(s.parse::<TableMode>().is_err(), "{s:?}");
    }
    for s in ["", "unit", "Frame", "bump-derivative"] {
        assert!(s.parse::<StageKind>().is_err(), "{s:?}");
    }
    let e = "glitter".parse::<EffectSet>().unwrap_err().to_string();
    assert!(e.starts_with("unknown effect set (expected"), "{e}");
}

#[test]
fn stage_names_follow_the_pipeline_order() {
    let names: Vec<&str> = StageKind::ALL.iter().map(|s| s.name()).collect();
    assert_eq!(names.first(), Some(&"frame"));
    assert_eq!(names.last(), Some(&"assembly"));
}
