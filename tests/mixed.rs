//! The mixed pipeline (decision 39) in every format against the plain f64 reference,
//! within `footprint_sim::bounds::mixed_bounds`, on the strategies and hard cases the
//! current pipeline is held to.

use crate::reference_agreement::within_bounds;
use crate::support::{self, assert_well_formed, effect_sets, fragments};
use footprint_sim::bounds::mixed_bounds;
use footprint_sim::formats::{self, TableMode};
use footprint_sim::fragment::FragmentF64;
use footprint_sim::mixed::{self, MixedFormat};
use footprint_sim::{hard, reference};
use proptest::prelude::*;

/// Generates `#[test] fn $test()` calling `$test(MixedFormat::X)` in one module per format.
macro_rules! mixed_tests {
    ($($test:ident),* $(,)?) => {
        mixed_tests!(@formats [$($test),*] f64 F64, f32 F32, f32fast F32fast, fx64 Fx64, fx32 Fx32, fx16 Fx16);
    };
    (@formats $tests:tt $($module:ident $format:ident),*) => {
        $(mod $module { mixed_tests!(@one $tests $format); })*
    };
    (@one [$($test:ident),*] $format:ident) => {
        $(#[test] fn $test() { super::$test(footprint_sim::mixed::MixedFormat::$format) })*
    };
}

mixed_tests!(agrees_with_reference, hard_cases_stay_within_bounds);

/// The mixed pipeline in `format`, exact eigenvectors, the effects the fragment calls for.
fn core(f: &FragmentF64, format: MixedFormat) -> footprint_sim::fragment::FootprintF64 {
    mixed::evaluate(f, formats::effects_of(f), format, TableMode::Exact)
}

/// One fragment well formed and within `format`'s bounds of the reference
/// ([`within_bounds`]), except where the footprint vanishes: under a thousandth of a texel
/// only rounding is left (the paraboloid seen from its focus).
fn check(f: &FragmentF64, format: MixedFormat) -> Result<(), TestCaseError> {
    let r = reference::footprint(f);
    let fp = core(f, format);
    assert_well_formed(&fp, f, format, format.name());
    let Some(b) = mixed_bounds(format) else { return Ok(()) };
    let texel = 2.0 / f.face_size as f64;
    if r.axes[0] < 1e-3 * texel {
        return Ok(());
    }
    within_bounds(f, &r, &fp, &b, format.resolution())
}

fn agrees_with_reference(format: MixedFormat) {
    proptest!(support::config(400), |(f in effect_sets().prop_flat_map(fragments))| {
        check(&f, format)?;
    });
}

/// The hard cases of method.md section 3 (grazing rays, cube edges and corners, extreme
/// anisotropy, tiny and huge footprints, near-parallel h): outputs well formed, and within
/// bounds where the format holds the case.
fn hard_cases_stay_within_bounds(format: MixedFormat) {
    for case in hard::cases() {
        if let Err(e) = check(&case.fragment, format) {
            panic!("{}: {e}", case.case);
        }
    }
}
