//! Shared helpers: per-format test generation, strategies, and evaluation shortcuts.

use footprint_core::mixed::pipeline::{self, Sink, Stage};
use footprint_core::mixed::{Eigenvectors, Num};
use footprint_core::{EffectSet, Effects};
use footprint_sim::numeric::convert::{self, HostNum};
use footprint_sim::numeric::formats::{self, Format, TableMode};
use footprint_sim::numeric::fragment::{BumpF64, FootprintF64, FragmentF64};
use glam::{DMat3, DQuat, DVec3};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

// `soak_factor`, shared with core/tests/intmath.rs.
#[path = "../core/tests/common/soak.rs"]
mod soak;
use soak::soak_factor;

/// Generates `#[test] fn $test()` calling `$test(Format::X)` in one module per format.
#[macro_export]
macro_rules! format_tests {
    ($($test:ident),* $(,)?) => {
        $crate::format_tests!(@formats [$($test),*]
            f64 F64, f32 F32, f32fast F32fast, fx64 Fx64, fx32 Fx32, fx16 Fx16);
    };
    (@formats $tests:tt $($module:ident $format:ident),*) => {
        $(mod $module { $crate::format_tests!(@one $tests $format); })*
    };
    (@one [$($test:ident),*] $format:ident) => {
        $(#[test] fn $test() { super::$test(footprint_sim::numeric::formats::Format::$format) })*
    };
}

/// A proptest configuration of `cases` cases (times [`soak_factor`]) whose failures are saved
/// beside the test's source (`tests/NAME.proptest-regressions`, committed) and replayed
/// first: the crate root is `tests.rs`, so the default's search for lib.rs would only warn
/// and fall back to this.
pub fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases: cases.saturating_mul(soak_factor()),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("proptest-regressions"))),
        ..ProptestConfig::default()
    }
}

/// A footprint's axis ratio in texels, each axis at least one texel (what N follows).
pub fn axis_ratio(f: &FragmentF64, fp: &FootprintF64) -> f64 {
    let texels = f.face_size as f64 / 2.0;
    (fp.axes[0] * texels).max(1.0) / (fp.axes[1] * texels).max(1.0)
}

/// The core in `format` with exact eigenvectors and the effects the fragment calls for.
pub fn core(f: &FragmentF64, format: Format) -> FootprintF64 {
    formats::evaluate(f, formats::effects_of(f), format, TableMode::Exact)
}

/// The core in `format` with eigenvector `mode`, the effects the fragment calls for.
pub fn core_with(f: &FragmentF64, format: Format, mode: TableMode) -> FootprintF64 {
    formats::evaluate(f, formats::effects_of(f), format, mode)
}

/// Every stage [`pipeline::trace`] tells for `f` in format `F`, in order.
pub fn stages<F: HostNum, E: Effects, V: Eigenvectors>(f: &FragmentF64) -> Vec<Stage<F>> {
    struct Kept<F: Num>(Vec<Stage<F>>);
    impl<F: Num> Sink<F> for Kept<F> {
        fn put(&mut self, stage: impl FnOnce() -> Stage<F>) {
            self.0.push(stage());
        }
    }
    let (frag, _) = convert::fragment::<F>(f);
    let mut kept = Kept(Vec::new());
    pipeline::trace::<F, E, V, _>(&frag, &mut kept);
    kept.0
}

/// A fragment with the eval defaults.
pub fn fragment(v: [f64; 3], n: [f64; 3]) -> FragmentF64 {
    FragmentF64::new(DVec3::from_array(v), DVec3::from_array(n))
}

/// Every output finite and inside the ranges of method.md (lod in [0, log2 face_size],
/// 1 <= N <= max_aniso, lambda1 >= lambda2 >= 0, uv in [-1, 1], K positive semi-definite).
/// f32fast's reciprocal errs by up to 12.5 %, so its uv may leave the face by that much;
/// K is positive semi-definite within the rounding of its entries.
pub fn assert_well_formed(fp: &FootprintF64, f: &FragmentF64, limits: impl Into<Limits>, what: &str) {
    let limits = limits.into();
    let uv_slack = if limits.fast { 0.15 } else { 0.0 };
    // The check itself rounds in f64: no tighter than its resolution.
    let psd_slack = 8.0 * limits.resolution.max(f64::EPSILON);
    let top_lod = (f.face_size.trailing_zeros() as f64).min(limits.plain_max);
    let all = fp.uv.iter().chain(&fp.k).chain(&fp.axes).chain(&fp.major).chain([&fp.lod]);
    for x in all {
        assert!(x.is_finite(), "{what}: non-finite output in {fp:?}");
    }
    assert!(fp.lod >= 0.0 && fp.lod <= top_lod, "{what}: lod {} outside [0, {top_lod}]", fp.lod);
    assert!(fp.probes >= 1 && fp.probes <= f.max_aniso && fp.probes.is_power_of_two(), "{what}: N = {}", fp.probes);
    assert!(fp.axes[0] >= fp.axes[1] && fp.axes[1] >= 0.0, "{what}: axes {:?}", fp.axes);
    assert!(fp.uv.iter().all(|c| c.abs() <= 1.0 + uv_slack), "{what}: uv {:?}", fp.uv);
    let (a, b, c) = (fp.k[0], fp.k[1], fp.k[2]);
    assert!(a >= 0.0 && c >= 0.0, "{what}: K diagonal {a} {c}");
    // PSD within rounding of the entries' own magnitude.
    assert!(a * c - b * b >= -psd_slack * (a + c) * (a + c), "{what}: K indefinite {:?}", fp.k);
    assert!(fp.face < 6, "{what}: face {}", fp.face);
}

/// What [`assert_well_formed`] allows a format: its mantissa resolution, largest plain
/// value and whether it uses fast approximations.
pub struct Limits {
    /// The unit in the last place of a block mantissa.
    pub resolution: f64,
    /// The largest plain value.
    pub plain_max: f64,
    /// Fast approximations (f32fast): uv may leave the face by 15 %.
    pub fast: bool,
}

impl From<Format> for Limits {
    fn from(f: Format) -> Self {
        Limits { resolution: f.resolution(), plain_max: f.plain_max(), fast: f == Format::F32fast }
    }
}

/// A vector with components uniform in [-1, 1] scaled by 10^[lo, hi).
pub fn vector(lo: f64, hi: f64) -> impl Strategy<Value = DVec3> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, lo..hi).prop_map(|(x, y, z, e)| DVec3::new(x, y, z) * 10f64.powf(e))
}

/// A rotation matrix.
pub fn rotation() -> impl Strategy<Value = DMat3> {
    (vector(0.0, 0.1), 0.0..std::f64::consts::TAU).prop_filter_map("axis", |(axis, angle)| {
        (axis.length() > 1e-3).then(|| DMat3::from_quat(DQuat::from_axis_angle(axis.normalize(), angle)))
    })
}

/// Fragments of scene-like shape with the effects of `effects`: a camera of focal
/// distance 200..2000 pixels, a normal facing it, arbitrary group scales.
pub fn fragments(effects: EffectSet) -> impl Strategy<Value = FragmentF64> {
    let camera = (200.0..2000.0f64, -0.9..0.9f64, -0.9..0.9f64, -3.0..3.0f64, rotation());
    let normal = (vector(0.0, 0.01), -3.0..3.0f64);
    let curvature = (vector(-5.0, -1.0), vector(-5.0, -1.0));
    let bump = (vector(-2.0, 2.0), -0.3..0.3f64, -0.3..0.3f64, 0.0..0.05f64, -0.02..0.02f64, 0.0..0.05f64);
    let extras = (rotation(), 6u32..=11, prop_oneof![Just(1u32), Just(4), Just(16)], 0.5..1.5f64);
    (camera, normal, curvature, bump, extras).prop_filter_map(
        "normal facing the viewer",
        move |((z0, x, y, scale, pose), (n, n_scale), (dnx, dny), (h, b1, b2, d1, d2, d3), (rot, fs, aniso, rho))| {
            let v = DVec3::new(x * z0, y * z0, -z0);
            if n.length() < 1e-3 {
                return None;
            }
            let n = if n.dot(v) > 0.0 { -n } else { n };
            let s = 10f64.powf(scale);
            let ns = 10f64.powf(n_scale);
            let mut f = FragmentF64::new(pose * v * s, pose * n * ns);
            f.dv_dx = pose * DVec3::X * s;
            f.dv_dy = pose * DVec3::Y * s;
            if effects.curvature {
                f.dn_dx = pose * dnx * ns;
                f.dn_dy = pose * dny * ns;
            }
            if effects.bump {
                f.bump = Some(BumpF64 { h, b: [b1, b2], rough: [d1, d2, d3] });
            }
            if effects.rotation {
                f.rotation = Some(rot);
            }
            f.face_size = 1 << fs;
            f.max_aniso = aniso;
            f.pixel_radius = rho;
            Some(f)
        },
    )
}

/// Every effect set.
pub fn effect_sets() -> impl Strategy<Value = EffectSet> {
    (any::<bool>(), any::<bool>(), any::<bool>()).prop_map(|(curvature, bump, rotation)| EffectSet {
        curvature,
        bump,
        rotation,
    })
}

/// `x * 2^k` for k in [-1074, 1023], in two exact steps (one rounding, at a subnormal).
fn times_pow2(x: f64, k: i32) -> f64 {
    x * 2f64.powi(k / 2) * 2f64.powi(k - k / 2)
}

/// Finite f64s over the whole range, +-0 and subnormals included: uniform over the bit
/// patterns of finite doubles (so mostly huge or tiny), the subnormals alone (rare among
/// all bit patterns), the ends of the range, and scene-like magnitudes. For robustness
/// properties: the accuracy properties keep [`fragments`], whose bounds assume sane inputs.
pub fn finite_f64() -> impl Strategy<Value = f64> {
    let signed = |(bits, negative): (u64, bool)| f64::from_bits(bits | u64::from(negative) << 63);
    prop_oneof![
        4 => (0u64..0x7ff0_0000_0000_0000, any::<bool>()).prop_map(signed),
        1 => (0u64..1 << 52, any::<bool>()).prop_map(signed),
        1 => prop::sample::select(vec![0.0, -0.0, 5e-324, -5e-324, f64::MIN_POSITIVE, f64::MAX, -f64::MAX, 1.0, -1.0]),
        2 => (-1.0..1.0f64, -6.0..6.0f64).prop_map(|(x, e)| x * 10f64.powf(e)),
    ]
}

/// Vectors over the whole range: independent [`finite_f64`] components (mixed magnitudes in
/// one vector), a uniform direction scaled by any power of two, or zero.
pub fn finite_vector() -> impl Strategy<Value = DVec3> {
    prop_oneof![
        4 => [finite_f64(), finite_f64(), finite_f64()].prop_map(DVec3::from_array),
        4 => ([-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64], -1074i32..=1023)
            .prop_map(|(x, k)| DVec3::from_array(x.map(|c| times_pow2(c, k)))),
        1 => Just(DVec3::ZERO),
    ]
}

/// Fragments whose every number is any finite f64 (each vector from [`finite_vector`],
/// independently: mixed magnitudes inside one group), with random effects, any face size
/// and anisotropy the command line accepts, and any positive pixel radius; rotations are
/// rotations (anything else is an input error).
pub fn whole_range_fragments() -> impl Strategy<Value = FragmentF64> {
    let view = (finite_vector(), finite_vector(), finite_vector());
    let normal = (finite_vector(), prop::option::of((finite_vector(), finite_vector())));
    let bump =
        prop::option::of((finite_vector(), [finite_f64(), finite_f64()], [finite_f64(), finite_f64(), finite_f64()]));
    let extras = (prop::option::of(rotation()), 1u32..=31, 0u32..=31, finite_f64());
    (view, normal, bump, extras).prop_map(|((v, dv_dx, dv_dy), (n, dn), bump, (rotation, fs, aniso, rho))| {
        let mut f = FragmentF64::new(v, n);
        (f.dv_dx, f.dv_dy) = (dv_dx, dv_dy);
        if let Some((dn_dx, dn_dy)) = dn {
            (f.dn_dx, f.dn_dy) = (dn_dx, dn_dy);
        }
        f.bump = bump.map(|(h, b, rough)| BumpF64 { h, b, rough });
        f.rotation = rotation;
        f.face_size = 1 << fs;
        f.max_aniso = 1 << aniso;
        f.pixel_radius = if rho == 0.0 { 5e-324 } else { rho.abs() };
        f
    })
}
