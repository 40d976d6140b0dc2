//! Numerical stability at the hard cases of method.md section 3: proptest strategies that
//! concentrate inputs there, run in every format and every table size. Each checks survival
//! (finite outputs inside the documented ranges, no panic), the flag and its defined output,
//! and stability: agreement with the f64 reference within the format's bounds where no
//! guard fired, and continuity (a tiny change gives a tiny change).

use crate::support::{self, assert_well_formed, config};
use footprint_core::Flags;
use footprint_sim::numeric::bounds::bounds;
use footprint_sim::numeric::compare::compare;
use footprint_sim::numeric::formats::{Format, TableMode};
use footprint_sim::numeric::fragment::{BumpF64, FootprintF64, FragmentF64};
use footprint_sim::numeric::reference;
use glam::DVec3;
use proptest::prelude::*;

/// A unit vector from two angles.
fn direction() -> impl Strategy<Value = DVec3> {
    (0.0..std::f64::consts::TAU, -1.0..1.0f64).prop_map(|(phi, z)| {
        let s = (1.0 - z * z).sqrt();
        DVec3::new(s * phi.cos(), s * phi.sin(), z)
    })
}

/// A vector perpendicular to `n` (unit).
fn perpendicular(n: DVec3, angle: f64) -> DVec3 {
    let a = n.any_orthonormal_pair();
    a.0 * angle.cos() + a.1 * angle.sin()
}

/// Survival and, where no guard fired, the format's bound against the reference.
fn check(f: &FragmentF64, format: Format, mode: TableMode, what: &str) -> Result<FootprintF64, TestCaseError> {
    let fp = support::core_with(f, format, mode);
    assert_well_formed(&fp, f, format, what);
    Ok(fp)
}

fn within_bounds(f: &FragmentF64, fp: &FootprintF64, format: Format) -> Result<(), TestCaseError> {
    let Some(b) = bounds(format).map(|b| b.conditioned(f)) else { return Ok(()) };
    let r = reference::footprint(f);
    let guards = Flags::SATURATED.0 | Flags::DEGENERATE.0 | Flags::FRAME_FALLBACK.0 | Flags::FACE_TIE.0;
    if (fp.flags | r.flags) & guards != 0 || fp.face != r.face {
        return Ok(());
    }
    let e = compare(fp, &r);
    prop_assert!(e.k_rel <= b.k_rel && e.axes_rel <= b.axes_rel, "{e:?}\ncore {fp:?}\nref  {r:?}");
    prop_assert!(e.lod_abs <= b.lod_abs, "lod {} vs {}", fp.lod, r.lod);
    Ok(())
}

const MODES: [TableMode; 5] = TableMode::ALL;

/// 3.1: grazing reflection, v.n = -eps |v||n| with eps from 1e-6 to 1e-1, and normals the
/// bump turns away from the viewer (backfacing, computed as usual).
fn grazing(format: Format) {
    proptest!(config(64), |(v in direction(), e in -6.0..-1.0f64, angle in 0.0..6.3f64, mode in 0..5usize, b in 0.2..0.9f64)| {
        let eps = 10f64.powf(e);
        // n = eps (-v) + sqrt(1 - eps^2) p, p perpendicular to v: v.n = -eps.
        let n = -v * eps + perpendicular(v, angle) * (1.0 - eps * eps).sqrt();
        let mut f = FragmentF64::new(v * 500.0, n);
        f.dv_dx = perpendicular(v, 0.3);
        f.dv_dy = perpendicular(v, 1.9);
        let fp = check(&f, format, MODES[mode], "grazing")?;
        if eps > 64.0 * format.resolution() {
            prop_assert!(fp.flags & Flags::BACKFACING.0 == 0, "front-facing flagged backfacing at eps {eps}");
            within_bounds(&f, &fp, format)?;
        }
        // The bump tilts the normal past the view ray: backfacing, still well formed.
        f.bump = Some(BumpF64 { h: perpendicular(n, 0.0), b: [b, 0.0], rough: [0.01, 0.0, 0.01] });
        let r = reference::footprint(&f);
        let fp = check(&f, format, MODES[mode], "bumped away")?;
        if r.flags & Flags::BACKFACING.0 != 0 && format.mantissa_bits() >= 15 && eps > 1e-3 {
            prop_assert!(fp.flags & Flags::BACKFACING.0 != 0);
        }
    });
}

/// 3.2: face edges and corners: with n = z, v = (x, y, -1) reflects exactly into
/// r = (x, y, 1) in every format, so ties are exact: on the tie the flag is raised and z
/// wins (z over y over x); a few units of resolution off it, the larger component's face
/// wins and no flag is raised. The reference agrees.
fn face_edges(format: Format) {
    proptest!(config(64), |(a in -0.9..0.9f64, units in -4i32..=4, corner in any::<bool>(), mode in 0..5usize)| {
        // (1 + d)/2 is exact in a block mantissa and in the f64 input: d is a multiple of
        // twice the coarser of the two resolutions.
        let d = 2.0 * units as f64 * format.resolution().max(f64::EPSILON);
        let y = if corner { 1.0 } else { a };
        let f = FragmentF64::new(DVec3::new(1.0 + d, y, -1.0), DVec3::Z);
        let fp = check(&f, format, MODES[mode], "edge")?;
        let rf = reference::footprint(&f);
        let tie = units == 0 || (corner && units < 0);
        let face = if units > 0 { 0 } else { 4 };
        prop_assert_eq!((fp.face, rf.face), (face, face));
        prop_assert_eq!(Flags(fp.flags).contains(Flags::FACE_TIE), tie);
        prop_assert_eq!(Flags(rf.flags).contains(Flags::FACE_TIE), tie);
    });
}

/// 3.3: |v_r| -> 0: the normal group scaled down to 1e-300 gives the same result as at unit
/// scale (block exponents); exactly zero is degenerate with its defined output.
fn vanishing_reflection(format: Format) {
    proptest!(config(48), |(f in support::fragments(footprint_core::EffectSet::default()), e in -300.0..-1.0f64)| {
        let mut g = f;
        let s = 10f64.powf(e);
        g.n *= s;
        let (a, b) = (support::core(&f, format), support::core(&g, format));
        let tol = bounds(format).map_or(f64::INFINITY, |b| b.k_rel);
        let e = compare(&a, &b);
        prop_assert!(e.k_rel <= tol || a.face != b.face, "scale {s}: {e:?}");
        let mut z = f;
        z.n = DVec3::ZERO;
        let d = support::core(&z, format);
        prop_assert!(Flags(d.flags).contains(Flags::DEGENERATE) && d.k == [0.0; 3] && d.probes == 1);
    });
}

/// 3.4: h nearly parallel to n, around the 2^-20 guard: fallback on one side, not on the
/// other; continuous in h away from it.
fn bump_direction_near_normal(format: Format) {
    proptest!(config(64), |(n in direction(), angle in 0.0..6.3f64, side in prop_oneof![Just(0.5), Just(2.0)], mode in 0..5usize)| {
        // |h x n|^2 / (|h|^2 |n|^2) = sin^2(tilt); the guard is at sin^2 = 2^-20.
        let tilt = 2f64.powi(-10) * side;
        let h = n * tilt.cos() + perpendicular(n, angle) * tilt.sin();
        let mut f = FragmentF64::new(DVec3::new(0.2, 0.1, -1.0) * 400.0 - n * 100.0, n);
        f.bump = Some(BumpF64 { h, b: [0.05, -0.03], rough: [0.01, 0.002, 0.02] });
        let fp = check(&f, format, MODES[mode], "h near n")?;
        if format.mantissa_bits() >= 15 {
            prop_assert_eq!(Flags(fp.flags).contains(Flags::FRAME_FALLBACK), side < 1.0, "tilt {}", tilt);
        }
    });
}

/// 3.5: isotropic and near-isotropic K: a head-on mirror with orthonormal pixel steps
/// (a = c, b = 0 exactly) and tiny distortions of it.
fn near_isotropic(format: Format) {
    proptest!(config(64), |(theta in 0.0..6.3f64, e in -9.0..-2.0f64, exact in any::<bool>(), mode in 0..5usize)| {
        // Exactly isotropic: axis-aligned orthonormal steps (exact in every format).
        let (d, theta) = if exact { (0.0, 0.0) } else { (10f64.powf(e), theta) };
        let mut f = FragmentF64::new(DVec3::new(0.0, 0.0, -256.0), DVec3::Z);
        f.dv_dx = DVec3::new(theta.cos(), theta.sin(), 0.0) * (1.0 + d);
        f.dv_dy = DVec3::new(-theta.sin(), theta.cos(), 0.0);
        let fp = check(&f, format, MODES[mode], "isotropic")?;
        prop_assert!(fp.axes[1] >= fp.axes[0] * (1.0 - 1e-2), "near-isotropic axes {:?}", fp.axes);
        let isotropic = Flags(fp.flags).contains(Flags::ISOTROPIC);
        // A distortion below the format's resolution may round away (then K is isotropic).
        prop_assert!(isotropic == exact || d < 16.0 * format.resolution(), "{:?}", fp);
        if exact {
            prop_assert_eq!(fp.major, [0.0, fp.major[1]]);
        }
        within_bounds(&f, &fp, format)?;
    });
}

/// 3.6 and 3.7: thin ellipses up to axis ratio 1e6 and derivatives from 1e-6 to 1e6
/// texels per pixel.
fn thin_and_wide(format: Format) {
    proptest!(config(64), |(ratio in 0.0..6.0f64, scale in -6.0..6.0f64, theta in 0.0..6.3f64, mode in 0..5usize)| {
        let texel = 2.0 / 512.0 * 256.0;
        let s = 10f64.powf(scale) * texel;
        let mut f = FragmentF64::new(DVec3::new(0.0, 0.0, -256.0), DVec3::Z);
        f.dv_dx = DVec3::new(theta.cos(), theta.sin(), 0.0) * s;
        f.dv_dy = DVec3::new(-theta.sin(), theta.cos(), 0.0) * s / 10f64.powf(ratio);
        let fp = check(&f, format, MODES[mode], "thin/wide")?;
        let r = reference::footprint(&f);
        // N = 16 iff the axis ratio exceeds 8 (N is the next power of two, at most 16): near
        // 8 the format's axes bound allows either (f32fast has none: its square root and
        // reciprocal err by up to 12.5 %).
        let tolerance = bounds(format).map_or(0.25, |b| 4.0 * b.axes_rel);
        if (support::axis_ratio(&f, &r) / (f.max_aniso as f64 / 2.0) - 1.0).abs() > tolerance {
            prop_assert_eq!(fp.probes == 16, r.probes == 16, "N = 16 differs: {:?} vs {:?}", fp, r);
        }
        within_bounds(&f, &fp, format)?;
    });
}

/// 3.8: the paraboloid seen from its focus at random pixels: lod 0, N 1, far below a texel.
fn paraboloid_cancellation(format: Format) {
    proptest!(config(64), |(x in -400.0..400.0f64, y in -300.0..300.0f64, z0 in 200.0..1200.0f64)| {
        let v = DVec3::new(x, y, -z0);
        let s = z0 + v.length();
        let (dsx, dsy) = (x / v.length(), y / v.length());
        let mut f = FragmentF64::new(v, DVec3::new(-x / s, -y / s, 1.0));
        f.dn_dx = DVec3::new(-1.0 / s + x * dsx / (s * s), y * dsx / (s * s), 0.0);
        f.dn_dy = DVec3::new(x * dsy / (s * s), -1.0 / s + y * dsy / (s * s), 0.0);
        let fp = check(&f, format, TableMode::Table10, "paraboloid")?;
        prop_assert_eq!((fp.lod, fp.probes), (0.0, 1));
    });
}

/// 3.9: K made indefinite by rounding: nearly parallel pixel steps (rank-one D).
fn nearly_rank_one(format: Format) {
    proptest!(config(64), |(theta in 0.0..6.3f64, e in -12.0..-3.0f64, mode in 0..5usize)| {
        let u = DVec3::new(theta.cos(), theta.sin(), 0.0);
        let mut f = FragmentF64::new(DVec3::new(0.0, 0.0, -256.0), DVec3::Z);
        f.dv_dx = u;
        f.dv_dy = u * 1.7 + DVec3::new(-theta.sin(), theta.cos(), 0.0) * 10f64.powf(e);
        let fp = check(&f, format, MODES[mode], "rank one")?;
        prop_assert!(fp.axes[1] >= 0.0 && fp.axes[1] <= fp.axes[0]);
    });
}

/// Continuity: a relative change of 1e-9 in v (f64; a few units of resolution in the other
/// formats) changes K, the axes and lod by little, except across the documented
/// discontinuities (a face change, a guard switching).
fn continuity(format: Format) {
    proptest!(config(64), |(f in support::fragments(footprint_core::EffectSet::FULL), d in direction())| {
        let step = (4.0 * format.resolution()).max(1e-9);
        let mut g = f;
        g.v += d * f.v.length() * step;
        let (a, b) = (support::core(&f, format), support::core(&g, format));
        let switched = (a.flags ^ b.flags) != 0 || a.face != b.face;
        if let (false, Some(bd)) = (switched, bounds(format)) {
            let e = compare(&b, &a);
            prop_assert!(e.k_rel <= 2.0 * bd.k_rel + 1e-6, "K jumped: {e:?}");
            prop_assert!(e.lod_abs <= 2.0 * bd.lod_abs + 1e-6, "lod jumped: {e:?}");
        }
    });
}

/// The clamping guards from both sides: an axis ratio just under and just over max_aniso,
/// and a footprint just under and just over the whole face (lod = log2 face_size).
fn clamps_from_both_sides(format: Format) {
    proptest!(config(32), |(theta in 0.0..6.3f64, side in prop_oneof![Just(0.98), Just(1.02)], mode in 0..5usize)| {
        // Axis ratio 16 * side with the minor axis at 2 texels: N = 16 unclamped below.
        let (c, s) = (theta.cos(), theta.sin());
        let texel = 256.0 * (2.0 / 512.0);
        let mut f = FragmentF64::new(DVec3::new(0.0, 0.0, -256.0), DVec3::Z);
        f.dv_dx = DVec3::new(c, s, 0.0) * 32.0 * side * texel;
        f.dv_dy = DVec3::new(-s, c, 0.0) * 2.0 * texel;
        let fp = check(&f, format, MODES[mode], "aniso clamp")?;
        prop_assert_eq!(Flags(fp.flags).contains(Flags::ANISO_CLAMPED), side > 1.0);
        prop_assert_eq!(fp.probes, 16);
        // lod = log2(L2) = log2(512 * side): clamped to 9 only above.
        let mut g = FragmentF64::new(DVec3::new(0.0, 0.0, -256.0), DVec3::Z);
        g.dv_dx = DVec3::new(c, s, 0.0) * 512.0 * side * texel;
        g.dv_dy = DVec3::new(-s, c, 0.0) * 512.0 * side * texel;
        let gp = check(&g, format, MODES[mode], "lod clamp")?;
        prop_assert_eq!(Flags(gp.flags).contains(Flags::LOD_CLAMPED), side > 1.0);
        if bounds(format).is_some() {
            let want = (512.0 * side).log2().min(9.0);
            prop_assert!((gp.lod - want).abs() <= 1e-2, "lod {} vs {}", gp.lod, want);
        }
    });
}

crate::format_tests!(
    clamps_from_both_sides,
    grazing,
    face_edges,
    vanishing_reflection,
    bump_direction_near_normal,
    near_isotropic,
    thin_and_wide,
    paraboloid_cancellation,
    nearly_rank_one,
    continuity,
);
