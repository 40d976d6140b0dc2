//! Each flag of method.md 2b, raised in every format with its defined output.

use crate::support::{self, assert_well_formed, fragment};
use footprint_core::Flags;
use footprint_sim::numeric::bounds::bounds;
use footprint_sim::numeric::formats::{Format, TableMode};
use footprint_sim::numeric::fragment::{BumpF64, FootprintF64};
use glam::DVec3;

fn has(fp: &FootprintF64, flag: Flags) -> bool {
    Flags(fp.flags).contains(flag)
}

/// Degenerate: n_I = 0, or v = 0 (v_r = 0), or a bump on a zero normal: the defined output
/// and no flag but `degenerate`.
fn degenerate(format: Format) {
    let mut bumped = fragment([0.0, 0.0, -1.0], [0.0, 0.0, 0.0]);
    bumped.bump = Some(BumpF64 { h: DVec3::X, b: [0.5, 0.0], rough: [0.1, 0.0, 0.1] });
    for f in [fragment([1.0, 2.0, -3.0], [0.0; 3]), fragment([0.0; 3], [0.0, 0.0, 1.0]), bumped] {
        let fp = support::core(&f, format);
        // face +z, uv 0, K 0, axes 0, r1 (0, 1), N 1, lod log2(512) = 9.
        assert_eq!((fp.face, fp.uv, fp.k, fp.axes, fp.probes), (4, [0.0; 2], [0.0; 3], [0.0; 2], 1), "{fp:?}");
        assert_eq!(fp.major[0], 0.0);
        assert!(fp.major[1] > 0.999, "{:?}", fp.major);
        assert_eq!((fp.lod, fp.flags), (9.0, Flags::DEGENERATE.0));
    }
}

/// Backfacing: v . n >= 0, or a bump turning n_mod away (computed as usual).
fn backfacing(format: Format) {
    let f = fragment([0.0, 0.3, -1.0], [0.0, 0.0, -1.0]);
    let fp = support::core(&f, format);
    assert!(has(&fp, Flags::BACKFACING), "{fp:?}");
    assert_well_formed(&fp, &f, format, "backfacing");
    // Grazing view, the bump tilts the normal past the view ray.
    let mut g = fragment([0.0, 0.0, -1.0], [0.0, 1.0, 0.05]);
    g.bump = Some(BumpF64 { h: DVec3::X, b: [-0.3, 0.0], rough: [0.0; 3] });
    let gp = support::core(&g, format);
    let reference = footprint_sim::numeric::reference::footprint(&g);
    assert!(Flags(reference.flags).contains(Flags::BACKFACING), "reference: {reference:?}");
    assert!(has(&gp, Flags::BACKFACING), "{gp:?}");
    assert!(!has(&support::core(&fragment([0.0, 0.3, -1.0], [0.0, 0.0, 1.0]), format), Flags::BACKFACING));
}

/// Frame fallback: h parallel to n (and h = 0) uses the axis of n's smallest component.
fn frame_fallback(format: Format) {
    for h in [DVec3::new(0.0, 0.2, 1.0), DVec3::ZERO, DVec3::new(0.0, -0.4, -2.0)] {
        let mut f = fragment([0.1, 0.0, -1.0], [0.0, 0.2, 1.0]);
        f.bump = Some(BumpF64 { h, b: [0.1, 0.0], rough: [0.02, 0.0, 0.01] });
        let fp = support::core(&f, format);
        assert!(has(&fp, Flags::FRAME_FALLBACK), "h = {h}: {fp:?}");
        assert_well_formed(&fp, &f, format, "frame_fallback");
        // The fallback h is x (n's smallest component): the same frame as h = x given.
        let mut g = f;
        g.bump = Some(BumpF64 { h: DVec3::X, ..f.bump.unwrap() });
        let gp = support::core(&g, format);
        assert!(!has(&gp, Flags::FRAME_FALLBACK));
        assert_eq!((fp.k, fp.axes, fp.uv), (gp.k, gp.axes, gp.uv));
    }
}

/// Face tie: v_r = (1, 0, 1) picks +z (z over y over x); (0, 1, 1)·s picks z; (1, 1, 0) y.
fn face_tie(format: Format) {
    // v = (1, 0, -1), n = z: v_r = (1, 0, 1).
    for (v, face) in [([1.0, 0.0, -1.0], 4), ([0.0, -1.0, -1.0], 4), ([1.0, 1.0, -1.0], 4)] {
        let f = fragment(v, [0.0, 0.0, 1.0]);
        let fp = support::core(&f, format);
        assert_eq!(fp.face, face, "{v:?}");
        assert!(has(&fp, Flags::FACE_TIE), "{v:?}: {fp:?}");
        assert_well_formed(&fp, &f, format, "face_tie");
    }
    // n = x, v = (-1, 1, 0): v_r = (1, 1, 0): y beats x.
    let fp = support::core(&fragment([-1.0, 1.0, 0.0], [1.0, 0.0, 0.0]), format);
    assert_eq!(fp.face, 2);
    assert!(has(&fp, Flags::FACE_TIE));
}

/// Isotropic: a mirror seen head-on; K = a I exactly, r1 = (0, 1).
fn isotropic(format: Format) {
    let f = fragment([0.0, 0.0, -64.0], [0.0, 0.0, 1.0]);
    let fp = support::core_with(&f, format, TableMode::Table10);
    assert!(has(&fp, Flags::ISOTROPIC), "{fp:?}");
    assert_eq!(fp.major[0], 0.0);
    assert!(fp.major[1] > 0.999);
    // Hand computation: v_r = (0,0,64), dv_r/dx = (1,0,0): D = I/64, K = I/4096.
    if let Some(b) = bounds(format) {
        assert!(
            (fp.k[0] - 1.0 / 4096.0).abs() <= b.k_rel / 4096.0 && fp.k[1] == 0.0 && fp.k[0] == fp.k[2],
            "{:?}",
            fp.k
        );
        assert_eq!(fp.probes, 1);
    }
}

/// Anisotropy clamped: an axis ratio over 16 gives N = 16.
fn aniso_clamped(format: Format) {
    let mut f = fragment([0.0, 0.0, -64.0], [0.0, 0.0, 1.0]);
    f.dv_dx = DVec3::new(64.0, 0.0, 0.0);
    let fp = support::core(&f, format);
    assert!(has(&fp, Flags::ANISO_CLAMPED), "{fp:?}");
    assert_eq!(fp.probes, 16);
    // Ratio 64 / (1/64 * 256) ... L1 = 256 texels, L2 = 4: ratio 64 > 16; lod = log2(16).
    assert!((fp.lod - 4.0).abs() <= 1e-2, "lod {}", fp.lod);
}

/// Lod clamped: a footprint wider than the face gives lod = log2(face_size).
fn lod_clamped(format: Format) {
    let mut f = fragment([0.0, 0.0, -1.0], [0.0, 0.0, 1.0]);
    f.dv_dx = DVec3::new(4.0, 0.0, 0.0);
    f.dv_dy = DVec3::new(0.0, 4.0, 0.0);
    let fp = support::core(&f, format);
    assert!(has(&fp, Flags::LOD_CLAMPED), "{fp:?}");
    assert_eq!(fp.lod, 9.0);
    assert_well_formed(&fp, &f, format, "lod_clamped");
}

/// Saturated: a footprint of 2^1000 face units overflows the probe step in every format.
fn saturated(format: Format) {
    let mut f = fragment([0.0, 0.0, -1e-300], [0.0, 0.0, 1.0]);
    f.dv_dx = DVec3::new(1e300, 0.0, 0.0);
    let fp = support::core(&f, format);
    assert!(has(&fp, Flags::SATURATED), "{fp:?}");
    assert!(has(&fp, Flags::LOD_CLAMPED) && has(&fp, Flags::ANISO_CLAMPED));
    assert!(fp.lod.is_finite());
}

/// div_guard: unreachable through the pipeline (every divisor is positive by a guard before
/// it, decision 42): raised by no hard case nor any fragment of the other flag tests.
fn div_guard(format: Format) {
    let mut f = fragment([0.0, 0.0, -1e-300], [0.0, 0.0, 1.0]);
    f.dv_dx = DVec3::new(1e300, 0.0, 0.0);
    let cases = footprint_sim::numeric::hard::cases().into_iter().map(|c| c.fragment);
    for f in cases.chain([f, fragment([1.0, 2.0, -3.0], [0.0; 3]), fragment([0.0; 3], [0.0, 0.0, 1.0])]) {
        for mode in TableMode::ALL {
            let fp = support::core_with(&f, format, mode);
            assert!(!has(&fp, Flags::DIV_GUARD), "{f:?}: {fp:?}");
        }
    }
}

crate::format_tests!(
    degenerate,
    backfacing,
    frame_fallback,
    face_tie,
    isotropic,
    aniso_clamped,
    lod_clamped,
    saturated,
    div_guard
);
