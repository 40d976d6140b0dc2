//! The numerically hard cases of method.md section 3, each a named test in every format:
//! no NaN, no panic, the flag, the defined output, and agreement with the reference where
//! the format's bounds promise it.

use crate::support::{self, assert_well_formed, fragment};
use footprint_core::Flags;
use footprint_sim::numeric::bounds::bounds;
use footprint_sim::numeric::compare::compare;
use footprint_sim::numeric::formats::{Format, TableMode};
use footprint_sim::numeric::fragment::{BumpF64, FragmentF64};
use footprint_sim::numeric::reference;
use glam::DVec3;
use std::f64::consts::FRAC_1_SQRT_2;

/// Well-formed, and within the format's bounds of the reference (unless saturated).
fn check_against_reference(f: &FragmentF64, format: Format, what: &str) {
    let fp = support::core(f, format);
    assert_well_formed(&fp, f, format, what);
    let r = reference::footprint(f);
    let Some(b) = bounds(format) else { return };
    if Flags(fp.flags).contains(Flags::SATURATED) {
        return;
    }
    let e = compare(&fp, &r);
    assert!(!e.face_mismatch, "{what}: face {} vs {}", fp.face, r.face);
    assert!(e.k_rel <= b.k_rel && e.axes_rel <= b.axes_rel, "{what}: {e:?}\n core {fp:?}\n ref  {r:?}");
    assert!(e.lod_abs <= b.lod_abs, "{what}: lod {} vs {}", fp.lod, r.lod);
}

/// 3.1: grazing reflection, v . n -> 0 from the front, down to 16 units of the format's
/// resolution (closer, the rounded inputs may graze exactly and are flagged backfacing).
fn grazing_reflection(format: Format) {
    for eps in [1e-2, 1e-4, 1e-6].into_iter().filter(|e| *e >= 16.0 * format.resolution()) {
        let mut f = fragment([0.0, 300.0, -800.0], [0.0, 800.0, 300.0 + eps * 800.0]);
        f.dn_dx = DVec3::new(1e-3, 0.0, 0.0);
        let fp = support::core(&f, format);
        assert!(!Flags(fp.flags).contains(Flags::BACKFACING), "eps {eps}: {fp:?}");
        check_against_reference(&f, format, &format!("grazing {eps}"));
    }
}

/// 3.2: face edges and corners: a tie is flagged and broken z over y over x; a hair off
/// the tie the faces split as the reference's.
fn face_edges_and_corners(format: Format) {
    let n = [0.0, 0.0, 1.0];
    for (v, face) in
        [([1.0, 0.0, -1.0], 4), ([1.0, 1.0, -1.0], 4), ([1.0 + 1e-3, 0.0, -1.0], 0), ([1.0 - 1e-3, 0.0, -1.0], 4)]
    {
        let f = fragment(v, n);
        let fp = support::core(&f, format);
        assert_eq!(fp.face, face, "{v:?}");
        assert_eq!(Flags(fp.flags).contains(Flags::FACE_TIE), v[0] == 1.0, "{v:?}");
        check_against_reference(&f, format, "edge");
    }
}

/// 3.3: |v_r| -> 0: opposite vertex normals cancelling to 1e-30 of their size are still a
/// direction (block exponents); exactly 0 is degenerate.
fn tiny_reflected_ray(format: Format) {
    let mut f = fragment([30.0, -20.0, -500.0], [0.1e-30, 0.05e-30, 1e-30]);
    f.dn_dx = DVec3::new(1e-33, 0.0, 0.0);
    let tiny = support::core(&f, format);
    let mut g = f;
    g.n *= 1e30;
    g.dn_dx *= 1e30;
    let unit = support::core(&g, format);
    assert_eq!((tiny.face, tiny.probes), (unit.face, unit.probes));
    assert!(Flags(tiny.flags) == Flags(unit.flags) && !Flags(tiny.flags).contains(Flags::DEGENERATE));
    check_against_reference(&f, format, "tiny n");
    let z = support::core(&fragment([30.0, -20.0, -500.0], [0.0; 3]), format);
    assert!(Flags(z.flags).contains(Flags::DEGENERATE));
}

/// 3.4: h parallel to n within 2^-10 (inside the guard) and 2^-9 (outside).
fn bump_direction_parallel_to_normal(format: Format) {
    let n = DVec3::new(0.0, 0.0, 1.0);
    for (tilt, fallback) in [(0.0, true), (2f64.powi(-11), true), (2f64.powi(-9), false)] {
        let mut f = fragment([50.0, 20.0, -600.0], n.to_array());
        f.bump = Some(BumpF64 { h: DVec3::new(tilt, 0.0, 1.0), b: [0.05, -0.02], rough: [0.01, 0.0, 0.02] });
        let fp = support::core(&f, format);
        assert_eq!(Flags(fp.flags).contains(Flags::FRAME_FALLBACK), fallback, "tilt {tilt}: {fp:?}");
        assert_well_formed(&fp, &f, format, "h parallel");
    }
}

/// 3.5: isotropic K (a = c, b = 0) gives r1 = (0, 1); a = c with b != 0 gives alpha = 45
/// degrees by sign(b).
fn isotropic_and_diagonal_k(format: Format) {
    let iso = support::core(&fragment([0.0, 0.0, -100.0], [0.0, 0.0, 1.0]), format);
    assert!(Flags(iso.flags).contains(Flags::ISOTROPIC));
    // D = [[1, 1], [0, 1]]/100-ish: dv_dx along x, dv_dy along x + y: a = 2, c = 1 ...
    // Build a = c, b != 0: dv_dx = (1, 1, 0)/sqrt 2-ish, dv_dy = (1, -1, 0) scaled apart.
    let mut f = fragment([0.0, 0.0, -100.0], [0.0, 0.0, 1.0]);
    f.dv_dx = DVec3::new(1.0, 1.0, 0.0);
    f.dv_dy = DVec3::new(0.5, -0.5, 0.0);
    // D columns (1, -1)/100 and (0.5, 0.5)/100: K = [[1.25, -0.75], [-0.75, 1.25]] / 1e4.
    for mode in [TableMode::Table10, TableMode::Exact] {
        let fp = support::core_with(&f, format, mode);
        assert!(!Flags(fp.flags).contains(Flags::ISOTROPIC));
        if bounds(format).is_some() {
            assert!((fp.k[0] - fp.k[2]).abs() <= 1e-3 * fp.k[0] && fp.k[1] < 0.0, "{:?}", fp.k);
            // b < 0 and c - a = 0: alpha = -45, r1 = (sin a, cos a) = (-0.7071, 0.7071).
            assert!(
                (fp.major[0] + FRAC_1_SQRT_2).abs() < 2e-3 && (fp.major[1] - FRAC_1_SQRT_2).abs() < 2e-3,
                "{mode:?}: {:?}",
                fp.major
            );
        }
    }
}

/// 3.6: thin ellipses up to axis ratio 1e6, turned 30 degrees so that a, b and c are all
/// large: lambda2 from det K / lambda1^2 (det from F's minors) keeps its accuracy where
/// (a + c - q)/2 cancels. Floats keep it relative to lambda2; a fixed-point F shares one
/// exponent, so there lambda2 is exact to F's resolution relative to lambda1.
fn thin_ellipse(format: Format) {
    let t = 30f64.to_radians();
    for ratio in [1e2, 1e4, 1e6] {
        let mut f = fragment([0.0, 0.0, -100.0], [0.0, 0.0, 1.0]);
        f.dv_dx = DVec3::new(t.cos(), t.sin(), 0.0);
        f.dv_dy = DVec3::new(-t.sin(), t.cos(), 0.0) / ratio;
        let fp = support::core(&f, format);
        let r = reference::footprint(&f);
        assert_well_formed(&fp, &f, format, "thin");
        assert!((r.axes[0] / r.axes[1] / ratio - 1.0).abs() < 1e-9, "reference {r:?}");
        let err = (fp.axes[1] - r.axes[1]).abs();
        let ok = match format {
            Format::F64 => err <= 1e-12 * r.axes[1],
            Format::F32 => err <= 1e-5 * r.axes[1],
            Format::F32fast => true,
            _ => err <= 8.0 * format.resolution() * r.axes[0],
        };
        assert!(ok, "ratio {ratio}: lambda2 {} vs {}", fp.axes[1], r.axes[1]);
        if format.mantissa_bits() >= 23 {
            assert!(fp.axes[1] > 0.0, "lambda2 cancelled to 0 at ratio {ratio}");
        }
    }
}

/// 3.7: dynamic range: derivatives from 1e-6 to 1e6 texels per pixel in one object.
fn dynamic_range(format: Format) {
    for scale in [1e-6, 1e-3, 1.0, 1e3, 1e6] {
        let mut f = fragment([40.0, 10.0, -600.0], [0.1, 0.0, 1.0]);
        let s = scale * 600.0 / 256.0;
        f.dv_dx = DVec3::new(s, 0.0, 0.0);
        f.dv_dy = DVec3::new(0.0, s * 0.5, 0.0);
        let fp = support::core(&f, format);
        assert_well_formed(&fp, &f, format, "range");
        if scale <= 1e-3 {
            assert_eq!((fp.lod, fp.probes), (0.0, 1));
        }
        if scale >= 1e3 {
            assert!(Flags(fp.flags).contains(Flags::LOD_CLAMPED));
        }
        check_against_reference(&f, format, &format!("range {scale}"));
    }
}

/// A paraboloid mirror z = (x^2 + y^2)/(4 f) - f seen from its focus (the origin): every
/// reflected ray is parallel to the axis, so contributions 1 and 2 cancel. Analytic normal
/// and its pixel derivatives (hit point P = 2 f v / (z0 + |v|)).
fn paraboloid_fragment(x: f64, y: f64, z0: f64) -> FragmentF64 {
    let v = DVec3::new(x, y, -z0);
    let s = z0 + v.length();
    let n = DVec3::new(-x / s, -y / s, 1.0);
    let ds_dx = x / v.length();
    let ds_dy = y / v.length();
    let mut f = FragmentF64::new(v, n);
    f.dn_dx = DVec3::new(-1.0 / s + x * ds_dx / (s * s), y * ds_dx / (s * s), 0.0);
    f.dn_dy = DVec3::new(x * ds_dy / (s * s), -1.0 / s + y * ds_dy / (s * s), 0.0);
    f
}

/// 3.8: the paraboloid from its focus: K12 -> 0, lod 0, N 1.
fn paraboloid_from_focus(format: Format) {
    for (x, y) in [(10.0, 5.0), (-200.0, 130.0), (300.0, -280.0)] {
        let f = paraboloid_fragment(x, y, 700.0);
        let fp = support::core(&f, format);
        assert_well_formed(&fp, &f, format, "paraboloid");
        assert_eq!((fp.lod, fp.probes), (0.0, 1), "{fp:?}");
        // The footprint is far below one texel: the cancellation leaves rounding only.
        let texel = 2.0 / f.face_size as f64;
        let limit = if format == Format::F32fast { 0.5 } else { 1e-2 };
        assert!(fp.axes[0] < limit * texel, "({x}, {y}): lambda1 {} texels", fp.axes[0] / texel);
    }
}

/// 3.9: K made indefinite by rounding: a rank-one D (parallel columns) gives lambda2 = 0,
/// never NaN.
fn rank_one_k(format: Format) {
    let mut f = fragment([10.0, 20.0, -300.0], [0.0, 0.1, 1.0]);
    f.dv_dx = DVec3::new(1.0, 0.7, 0.0);
    f.dv_dy = DVec3::new(3.0, 2.1, 0.0);
    let fp = support::core(&f, format);
    assert_well_formed(&fp, &f, format, "rank one");
    assert!(fp.axes[1] <= 1e-3 * fp.axes[0], "{:?}", fp.axes);
}

/// 3.11: the symmetric table of 10 errs by at most 45/9/2 = 2.5 degrees.
fn table_angle_error(format: Format) {
    if bounds(format).is_none() {
        return;
    }
    let mut worst: f64 = 0.0;
    for i in 0..90 {
        let t = (i as f64 * 2.0).to_radians();
        let mut f = fragment([0.0, 0.0, -100.0], [0.0, 0.0, 1.0]);
        f.dv_dx = DVec3::new(3.0 * t.cos(), 3.0 * t.sin(), 0.0);
        f.dv_dy = DVec3::new(-t.sin(), t.cos(), 0.0);
        let table = support::core_with(&f, format, TableMode::Table10);
        let exact = support::core_with(&f, format, TableMode::Exact);
        let d = (table.major[1].atan2(table.major[0]) - exact.major[1].atan2(exact.major[0]))
            .to_degrees()
            .rem_euclid(180.0);
        worst = worst.max(d.min(180.0 - d));
    }
    assert!(worst <= 2.5 + 0.1, "worst table error {worst} degrees");
    assert!(worst >= 2.0, "the sweep should meet the worst case, got {worst}");
}

/// Every fragment of the shared hard-case list (`footprint_sim::numeric::hard`, also the study's and
/// the vectors' hard corpus) is well formed in every format and table.
fn listed_hard_cases(format: Format) {
    for case in footprint_sim::numeric::hard::cases() {
        for mode in TableMode::ALL {
            let fp = support::core_with(&case.fragment, format, mode);
            assert_well_formed(&fp, &case.fragment, format, case.case);
        }
    }
}

crate::format_tests!(
    listed_hard_cases,
    grazing_reflection,
    face_edges_and_corners,
    tiny_reflected_ray,
    bump_direction_parallel_to_normal,
    isotropic_and_diagonal_k,
    thin_ellipse,
    dynamic_range,
    paraboloid_from_focus,
    rank_one_k,
    table_angle_error,
);
