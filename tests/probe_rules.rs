//! The probe rules: the paper's (step 10) renders what it rendered before the elliptical rule
//! existed, and the elliptical rule (decisions 51, 59) on hand-computed footprints.

use footprint_sim::experiment::render::{self, Method};
use footprint_sim::numeric::fragment::FootprintF64;
use footprint_sim::scene::shading::elliptical_probes;
use footprint_sim::scene::world::{self, Params};

/// FNV-1a over the f32 bits of every pixel: a frame's fingerprint.
fn fingerprint(pixels: &[[f32; 3]]) -> u64 {
    pixels
        .iter()
        .flatten()
        .flat_map(|c| c.to_bits().to_le_bytes())
        .fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

/// The paper rule's frames on two quick scenes (one with a bump), at the old default
/// parameters (pixel_radius 1, K3 weight 1), as commit 53d10d6 rendered them: the
/// fingerprints were printed by this test on that commit, before the elliptical rule.
#[test]
fn paper_rule_output_is_unchanged() {
    let paths = world::builtin_scenes().expect("scenes");
    let paths: Vec<_> =
        paths.into_iter().filter(|p| ["cylinder.toml", "water.toml"].iter().any(|n| p.ends_with(n))).collect();
    let worlds = world::load_worlds(&paths, true).expect("load");
    let got: Vec<(String, u64)> = worlds
        .iter()
        .map(|w| {
            (
                w.scene.name.clone(),
                fingerprint(&render::render(w, Method::Reference, &Params::default(), 1).image.pixels),
            )
        })
        .collect();
    let want = [("cylinder", 0xe675_e76a_ffea_5377), ("water", 0x6ee4_5285_8f3e_2ff6)];
    for ((name, f), (wn, wf)) in got.iter().zip(want) {
        assert_eq!((name.as_str(), *f), (wn, wf), "{name}: the paper rule's frame changed");
    }
}

/// A footprint on `face` at `uv` with semi-axes `texels` (level-0 texels of a 512 face:
/// lambda = L/256) along unit `major`.
fn footprint(face: u8, uv: [f64; 2], texels: [f64; 2], major: [f64; 2]) -> FootprintF64 {
    FootprintF64 { face, uv, k: [0.0; 3], axes: texels.map(|l| l / 256.0), major, probes: 1, lod: 0.0, flags: 0 }
}

fn near(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// A circle, L1 = L2 = sqrt(47)/2 = 3.42783 texels: sigma^2 = L^2/3 = 47/12, so
/// lod_minor = log2(4 * 47/12 + 1/3)/2 = log2(16)/2 = 2; one probe's variance there is
/// (16 - 1/3)/4 = 47/12 = sigma1^2, nothing is left for the line: one probe, weight 1, at
/// the centre, lod 2.
#[test]
fn elliptical_rule_on_a_circle() {
    let l = 47f64.sqrt() / 2.0;
    let e = elliptical_probes(&footprint(4, [0.25, -0.5], [l, l], [0.0, 1.0]), 512, 16);
    assert_eq!(e.probes, vec![(4, [0.25, -0.5], 1.0)]);
    assert!(near(e.lod, 2.0, 1e-12) && e.spacing == 0.0 && e.rows == 1, "{e:?}");
}

/// A smaller circle, L = sqrt(2) texels, between levels 0 and 1 (decision 59): sigma^2 =
/// 2/3, lod_minor = log2(8/3 + 1/3)/2 = log2(3)/2 = 0.79 in (1/2, 1) and sigma1^2 - 1/6 =
/// 1/2 <= SPACING^2/4 = 1: two rows on level 0 at +-offset, offset^2 = 2/3 - 1/6 = 1/2. The
/// row's rest 1/2, ratio 1.25 sqrt(1/2)/sqrt(1/6) = 2.17 -> 3, at most 2 in a row: u = +-1/2,
/// equal weights exp(-1), spread 1/4, spacing sqrt(2) texels. Four probes of weight 1/4 at
/// +-sqrt(2)/2 texels along r1 and r2 = (-r1y, r1x), lod 0.
#[test]
fn elliptical_rule_on_a_circle_between_levels_0_and_1() {
    let l = 2f64.sqrt();
    let major = [0.6, 0.8];
    let e = elliptical_probes(&footprint(4, [0.25, -0.5], [l, l], major), 512, 16);
    assert!(e.rows == 2 && e.lod == 0.0 && e.probes.len() == 4, "{e:?}");
    assert!(near(e.spacing, 2f64.sqrt(), 1e-12) && near(e.offset, 0.5f64.sqrt(), 1e-12), "{e:?}");
    let h = 0.5f64.sqrt() / 256.0;
    let minor = [-0.8, 0.6];
    // Row by row: the row at -offset first, each along r1 from -spacing/2.
    for (k, (face, uv, w)) in e.probes.iter().enumerate() {
        let (a, b) = (if k % 2 == 0 { -h } else { h }, if k < 2 { -h } else { h });
        let want = [0.25 + a * major[0] + b * minor[0], -0.5 + a * major[1] + b * minor[1]];
        assert!(*face == 4 && near(uv[0], want[0], 1e-15) && near(uv[1], want[1], 1e-15), "{:?}", e.probes);
        assert!(near(*w, 0.25, 1e-15), "{:?}", e.probes);
    }
}

/// A 16:1 ellipse at 30 degrees, L2 = sqrt(11/4) = 1.65831, L1 = 16 L2 = 26.5330 texels:
/// sigma2^2 = 11/12, lod_minor = log2(4 * 11/12 + 1/3)/2 = log2(4)/2 = 1, one probe's
/// variance (4 - 1/3)/4 = 11/12; rest = 256 * 11/12 - 11/12 = 233.75; ratio 1.25
/// sqrt(233.75)/sqrt(11/12) = 1.25 * 15.2889/0.957427 = 19.96 -> N = 16 (max_aniso).
/// u_k = k - 7.5, w_k = exp(-(2 u_k/15)^2) = exp(-4 u^2/225): for |u| = 0.5, 1.5, ..., 7.5
/// w = 0.995565, 0.960789, 0.894839, 0.804304, 0.697676, 0.584045, 0.471842, 0.367879; sum
/// over the half 5.776941, sum w u^2 over the half 90.279979, so spread = 15.627645 and d =
/// sqrt(233.75/15.627645) = 3.867489 texels; log2(d/2) = 0.95 < lod_minor: lod 1. Probe 0
/// weighs 0.367879/(2 * 5.776941) = 0.0318403 and sits -7.5 d/256 = -0.113305 face units
/// along (cos 30, sin 30) = (0.866025, 0.5); probe 7 (u = -0.5) weighs 0.995565/11.553882 =
/// 0.086167 (the hand sums carry 6 digits: tolerances 1e-5 to 1e-6).
#[test]
fn elliptical_rule_on_a_16_to_1_ellipse_at_30_degrees() {
    let l2 = 2.75f64.sqrt();
    let major = [3f64.sqrt() / 2.0, 0.5];
    let e = elliptical_probes(&footprint(4, [0.0, 0.0], [16.0 * l2, l2], major), 512, 16);
    assert_eq!(e.probes.len(), 16);
    assert!(near(e.spacing, 3.867489, 1e-6) && e.lod == 1.0 && e.rows == 1, "{e:?}");
    let (face, uv, w) = e.probes[0];
    assert!(face == 4 && near(w, 0.0318403, 1e-7), "{:?}", e.probes[0]);
    assert!(near(uv[0], -0.113305 * 0.866025, 1e-6) && near(uv[1], -0.113305 * 0.5, 1e-6), "{uv:?}");
    assert!(near(e.probes[7].2, 0.995565 / 11.553882, 1e-5), "{:?}", e.probes[7]);
    assert!(near(e.probes.iter().map(|p| p.2).sum::<f64>(), 1.0, 1e-12));
    for (a, b) in e.probes.iter().zip(e.probes.iter().rev()) {
        assert!(near(a.1[0], -b.1[0], 1e-15) && near(a.1[1], -b.1[1], 1e-15) && a.2 == b.2, "not symmetric");
    }
}

/// An ellipse straddling the +z/+x edge: centre u = 0.997 on +z, major along u, L2 = 0,
/// L1 = sqrt(2) texels. sigma1^2 = 2/3; lod_minor = log2(1/3)/2 < 0 -> 0 (one row), one
/// probe's variance 1/6, rest = 1/2; ratio 1.25 sqrt(1/2)/sqrt(1/6) = 2.165 -> N = 3. u =
/// -1, 0, 1, w = exp(-u^2) = 0.367879, 1, 0.367879: spread = 0.735759/1.735759 = 0.423883,
/// d = sqrt(0.5/0.423883) = 1.086080 texels, log2(d/2) < 0: lod 0. Probes at 0.997 + u
/// d/256: 0.992757 and 0.997 on +z, and 1.001243 beyond the edge, where
/// r = (1.001243, 0, 1) lies on +x with u = -rz/|rx| = -1/1.001243 = -0.998759, v = 0.
/// Weights 0.367879/1.735759 = 0.211942 at the ends, 0.576117 in the middle.
#[test]
fn elliptical_rule_across_a_face_edge() {
    let e = elliptical_probes(&footprint(4, [0.997, 0.0], [2f64.sqrt(), 0.0], [1.0, 0.0]), 512, 16);
    assert!(near(e.spacing, 1.086080, 1e-6) && e.lod == 0.0 && e.rows == 1, "{e:?}");
    let want = [(4, 0.992757, 0.211942), (4, 0.997, 0.576117), (0, -0.998759, 0.211942)];
    assert_eq!(e.probes.len(), 3);
    for ((face, uv, w), (wf, wu, ww)) in e.probes.iter().zip(want) {
        assert!(*face == wf && near(uv[0], wu, 1e-6) && uv[1].abs() < 1e-15 && near(*w, ww, 1e-6), "{:?}", e.probes);
    }
}
