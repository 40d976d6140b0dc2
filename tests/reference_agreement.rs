//! The core in every format against the plain f64 reference, within the documented bounds
//! of `footprint_sim::numeric::bounds` (f64: about 1e-12 relative).

use crate::support::{self, assert_well_formed, effect_sets, fragments};
use footprint_core::Flags;
use footprint_sim::numeric::bounds::{bounds, cancellation, Bounds, CANCELLATION_LIMIT};
use footprint_sim::numeric::compare::compare;
use footprint_sim::numeric::formats::Format;
use footprint_sim::numeric::fragment::{FootprintF64, FragmentF64};
use footprint_sim::numeric::reference;
use proptest::prelude::*;

/// Whether the reference sits so close to `flag`'s threshold that the format's bounds allow
/// either decision (anisotropy at max_aniso, lod at log2 face_size, a face tie at an edge:
/// the core ties when the two largest components of its rounded ray are equal; backfacing
/// within 64 units of resolution of grazing, the margin of the grazing test in stability.rs;
/// an exactly isotropic K, which the core `fp` may round to one anisotropic within the
/// format's K bound).
pub(crate) fn marginal(
    flag: Flags,
    f: &FragmentF64,
    r: &FootprintF64,
    fp: &FootprintF64,
    b: &Bounds,
    resolution: f64,
) -> bool {
    if flag == Flags::ISOTROPIC {
        let [a, kb, c] = fp.k;
        (c - a).abs() + 2.0 * kb.abs() <= b.k_rel * (a + c)
    } else if flag == Flags::BACKFACING {
        // The cosine of the angle between the view ray and the reference's perturbed normal.
        f.v.normalize().dot(reference::surface(f).n.normalize()).abs() <= 64.0 * resolution
    } else if flag == Flags::FACE_TIE {
        1.0 - r.uv[0].abs().max(r.uv[1].abs()) <= b.uv_abs
    } else if flag == Flags::ANISO_CLAMPED {
        (support::axis_ratio(f, r) / f.max_aniso as f64 - 1.0).abs() <= 4.0 * b.axes_rel
    } else if flag == Flags::LOD_CLAMPED {
        (r.lod - f.face_size.trailing_zeros() as f64).abs() <= b.lod_abs + 4.0 * b.axes_rel
    } else {
        false
    }
}

/// The core's footprint `fp` of `f` within bounds `b` of the reference's `r`: flags equal
/// but where the reference is marginal, every measure within its bound; nothing is measured
/// where the faces differ or the format saturated.
pub(crate) fn within_bounds(
    f: &FragmentF64,
    r: &FootprintF64,
    fp: &FootprintF64,
    b: &Bounds,
    resolution: f64,
) -> Result<(), TestCaseError> {
    let b = &b.conditioned(f);
    let e = compare(fp, r);
    if e.face_mismatch || fp.flags & Flags::SATURATED.0 != 0 {
        return Ok(());
    }
    let differ = Flags(fp.flags ^ r.flags);
    prop_assert!(
        Flags::ALL.iter().all(|(flag, _)| !differ.contains(*flag) || marginal(*flag, f, r, fp, b, resolution)),
        "flags {:?} vs reference {:?}",
        Flags(fp.flags).names().collect::<Vec<_>>(),
        Flags(r.flags).names().collect::<Vec<_>>()
    );
    prop_assert!(e.k_rel <= b.k_rel, "K rel {} > {}", e.k_rel, b.k_rel);
    prop_assert!(e.axes_rel <= b.axes_rel, "axes rel {} > {}", e.axes_rel, b.axes_rel);
    prop_assert!(e.uv_abs <= b.uv_abs, "uv {} > {}", e.uv_abs, b.uv_abs);
    prop_assert!(e.lod_abs <= b.lod_abs, "lod {} > {}", e.lod_abs, b.lod_abs);
    if let Some(angle) = e.angle_deg {
        prop_assert!(angle <= b.angle_deg, "angle {} > {}", angle, b.angle_deg);
    }
    let unit = (fp.major[0].hypot(fp.major[1]) - 1.0).abs();
    prop_assert!(unit <= b.unit_abs, "|r1| - 1 = {}", unit);
    Ok(())
}

/// One fragment well formed and within `format`'s bounds of the reference
/// ([`within_bounds`]), except where the footprint vanishes: under a thousandth of a texel
/// only rounding is left (the paraboloid seen from its focus).
fn check(f: &FragmentF64, format: Format) -> Result<(), TestCaseError> {
    let r = reference::footprint(f);
    let fp = support::core(f, format);
    assert_well_formed(&fp, f, format, format.name());
    let Some(b) = bounds(format) else { return Ok(()) };
    let texel = 2.0 / f.face_size as f64;
    if r.axes[0] < 1e-3 * texel {
        return Ok(());
    }
    within_bounds(f, &r, &fp, &b, format.resolution())
}

fn agrees_with_reference(format: Format) {
    proptest!(support::config(400), |(f in effect_sets().prop_flat_map(fragments))| {
        check(&f, format)?;
    });
}

/// The hard cases of method.md section 3 (grazing rays, cube edges and corners, extreme
/// anisotropy, tiny and huge footprints, near-parallel h): outputs well formed, and within
/// bounds where the format holds the case.
fn hard_cases_stay_within_bounds(format: Format) {
    for case in footprint_sim::numeric::hard::cases() {
        if let Err(e) = check(&case.fragment, format) {
            panic!("{}: {e}", case.case);
        }
    }
}

/// The core issue's worked example, every format within its bounds of the printed values.
fn core_issue_example(format: Format) {
    let mut f = support::fragment([100.0, 50.0, -800.0], [0.2, 0.1, 1.0]);
    f.dn_dx = glam::DVec3::new(0.001, 0.0, 0.0);
    f.dn_dy = glam::DVec3::new(0.0, 0.001, 0.0);
    let fp = support::core(&f, format);
    assert_well_formed(&fp, &f, format, format.name());
    let Some(b) = bounds(format) else { return };
    // Values printed in the issue (5 significant digits), independent of this code.
    let close = |x: f64, want: f64, rel: f64| (x - want).abs() <= rel.max(5e-5) * want.abs();
    assert_eq!(fp.face, 4);
    assert!(close(fp.uv[0], 0.58451, b.uv_abs) && close(fp.uv[1], -0.29225, b.uv_abs), "{:?}", fp.uv);
    assert!(
        close(fp.k[0], 1.8651e-5, b.k_rel) && close(fp.k[1], -2.6207e-6, b.k_rel) && close(fp.k[2], 1.4720e-5, b.k_rel),
        "{:?}",
        fp.k
    );
    assert!(close(fp.axes[0], 4.4679e-3, b.axes_rel) && close(fp.axes[1], 3.6620e-3, b.axes_rel), "{:?}", fp.axes);
    assert!(close(fp.major[0], 0.89443, 1e-3) && close(fp.major[1], -0.44721, 2e-3), "{:?}", fp.major);
    assert_eq!((fp.probes, fp.lod, fp.flags), (2, 0.0, 0));
}

/// The study's accuracy measure on a small corpus: the core at f64 with exact
/// eigenvectors has no lod or angle error; the table of 10 errs by at most 2.5 degrees.
#[test]
fn study_measures_table_and_format_errors() {
    use footprint_sim::commands::accuracy::{accuracy, EFFECT_SETS};
    use footprint_sim::numeric::formats::TableMode;
    let set = EFFECT_SETS[3];
    let frags: Vec<_> =
        footprint_sim::numeric::corpus::random_fragments(9, 300, set).into_iter().map(|f| (f, set)).collect();
    let exact = accuracy(&frags, Format::F64, TableMode::Exact);
    assert!(exact.lod[0] < 1e-9 && exact.angle[1] < 1e-6 && exact.face_mismatches == 0, "{exact:?}");
    let table = accuracy(&frags, Format::F64, TableMode::Table10);
    assert!(table.angle[1] <= 2.5 + 1e-6 && table.angle[1] > 1.5, "{table:?}");
    let coarse = accuracy(&frags, Format::Fx16, TableMode::Exact);
    assert!(coarse.lod[0] > exact.lod[0] && coarse.k_rel_p99 > 1e-4, "{coarse:?}");
}

crate::format_tests!(agrees_with_reference, hard_cases_stay_within_bounds, core_issue_example);

/// The survey behind decision 47 (`cargo test -p footprint-tests --release --test tests
/// cancellation_survey -- --ignored --nocapture`): 200,000 fragments of
/// [`agrees_with_reference`]'s strategy (a fixed seed), binned by [`cancellation`], each bin's
/// worst K error as a share of the format's plain bound. Below [`CANCELLATION_LIMIT`] every
/// format keeps its plain bound; beyond it fx16 does not, and [`Bounds::conditioned`] widens it.
#[test]
#[ignore = "a survey: minutes in the test profile"]
fn cancellation_survey() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    const FORMATS: [Format; 3] = [Format::Fx16, Format::Fx32, Format::F32];
    let mut runner = TestRunner::deterministic();
    let strategy = effect_sets().prop_flat_map(fragments);
    let edges = [1.5, 2.0, 4.0, CANCELLATION_LIMIT, 16.0, 64.0, f64::INFINITY];
    let mut bins = [(0usize, [0.0f64; 3]); 7];
    for _ in 0..200_000 {
        let f = strategy.new_tree(&mut runner).expect("a fragment").current();
        let r = reference::footprint(&f);
        if r.axes[0] < 1e-3 * 2.0 / f.face_size as f64 {
            continue;
        }
        let bin = &mut bins[edges.iter().position(|e| cancellation(&f) <= *e).unwrap_or(6)];
        bin.0 += 1;
        for (worst, format) in bin.1.iter_mut().zip(FORMATS) {
            let fp = support::core(&f, format);
            let e = compare(&fp, &r);
            if !e.face_mismatch && fp.flags & Flags::SATURATED.0 == 0 {
                *worst = worst.max(e.k_rel / bounds(format).map_or(1.0, |b| b.k_rel));
            }
        }
    }
    println!("| cancellation up to | fragments | K rel / bound: fx16 | fx32 | f32 |\n|---|---|---|---|---|");
    for (edge, (n, worst)) in edges.iter().zip(bins) {
        println!("| {edge} | {n} | {:.2} | {:.2} | {:.2} |", worst[0], worst[1], worst[2]);
    }
    let below = bins[..4].iter().flat_map(|b| b.1).fold(0.0, f64::max);
    let beyond = bins[4..].iter().map(|b| b.1[0]).fold(0.0, f64::max);
    assert!(below <= 1.0 && beyond > 1.0, "below the limit {below:.2}, beyond it fx16 {beyond:.2}");
}
