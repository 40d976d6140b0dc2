//! Every built-in scene rendered small (the quick size), each checked for something that
//! can fail: the footprint method beats point sampling, the paraboloid's lod stays 0, a flat
//! plane runs no curvature stage, the rotated cube runs the rotation stage.

use footprint_sim::experiment::render::Method;
use footprint_sim::experiment::study::{self, Options, SceneRun};
use footprint_sim::scene::world;
use footprint_sim::scene::world::World;
use std::sync::OnceLock;

/// Each scene's quick experiment, run once for all tests.
fn runs() -> &'static Vec<(World, SceneRun)> {
    static RUNS: OnceLock<Vec<(World, SceneRun)>> = OnceLock::new();
    RUNS.get_or_init(|| {
        let paths = world::builtin_scenes().expect("scenes");
        let worlds = world::load_worlds(&paths, true).expect("load");
        worlds
            .into_iter()
            .map(|w| {
                // One timed frame per method: speed is the demo's to measure, not the tests'.
                let run = study::run(&w, &Options { frames: 1, ..Options::quick() }, &|_| {});
                (w, run)
            })
            .collect()
    })
}

fn scene(name: &str) -> &'static (World, SceneRun) {
    runs().iter().find(|(w, _)| w.scene.name == name).unwrap_or_else(|| panic!("no scene {name}"))
}

fn psnr(run: &SceneRun, m: Method) -> f64 {
    run.result(m).unwrap_or_else(|| panic!("{m:?} did not run")).quality.psnr
}

#[test]
fn at_least_seven_builtin_scenes() {
    assert!(runs().len() >= 7);
}

/// Where the environment aliases, Schilling's method beats point sampling clearly.
#[test]
fn footprint_beats_point_sampling() {
    for name in ["cylinder", "sphere", "torus-mesh", "rotated-cube", "scratched-sphere", "water", "flat-mirror"] {
        let (_, run) = scene(name);
        let (fp, point) = (psnr(run, Method::Reference), psnr(run, Method::Point));
        assert!(fp > point + 1.0, "{name}: Schilling {fp:.2} dB vs point {point:.2} dB");
    }
}

/// The core in the default format with exact eigenvectors renders what the reference
/// renders; the paper's table of 10 costs at most a little.
#[test]
fn core_matches_reference_in_quality() {
    use footprint_sim::numeric::formats::{Format, TableMode};
    for (w, run) in runs() {
        let r = psnr(run, Method::Reference);
        let exact = psnr(run, Method::Core(Format::Fx32, TableMode::Exact));
        let table = psnr(run, Method::Core(Format::Fx32, TableMode::Table10));
        let name = &w.scene.name;
        assert!((exact - r).abs() < 0.3 || exact > 50.0, "{name}: core {exact:.2} vs reference {r:.2}");
        assert!(table > r.min(50.0) - 3.0, "{name}: table of 10 {table:.2} vs exact {r:.2}");
    }
}

/// The paraboloid seen from its focus: every footprint is below a texel, lod 0, one probe.
#[test]
fn paraboloid_lod_stays_zero() {
    let (_, run) = scene("paraboloid");
    let maps = run.result(Method::Reference).and_then(|r| r.frame.maps.as_ref()).expect("maps");
    let hits: Vec<usize> = (0..maps.face.len()).filter(|i| maps.face[*i] != 255).collect();
    assert!(hits.len() > 1000, "{} hit pixels", hits.len());
    assert!(hits.iter().all(|i| maps.lod[*i] == 0.0 && maps.probes[*i] == 1));
    assert!(hits.iter().all(|i| maps.lambda1[*i] < 0.05), "a footprint of a twentieth of a texel or more");
}

/// Effect sets follow the scene: only what it calls for runs.
#[test]
fn effect_sets_follow_the_scenes() {
    let names = |s: &str| scene(s).0.effects.to_string();
    assert_eq!(names("flat-mirror"), "aperture");
    assert_eq!(names("water"), "aperture+bump");
    assert_eq!(names("cylinder"), "aperture+curvature");
    assert_eq!(names("rotated-cube"), "aperture+curvature+rotation");
    assert_eq!(names("scratched-sphere"), "aperture+curvature+bump");
}

/// The GPU peer beats point sampling too (it filters), and supersampling converges: more
/// rays, higher PSNR against the ground truth.
#[test]
fn gpu_filters_and_supersampling_converges() {
    for (w, run) in runs() {
        let name = &w.scene.name;
        if name != "paraboloid" {
            assert!(psnr(run, Method::Gpu) > psnr(run, Method::Point), "{name}: GPU does not beat point");
        }
        let l: Vec<(u32, f64)> = run.ladder.iter().map(|s| (s.spp, s.psnr)).collect();
        if name == "paraboloid" {
            // Every reflected ray is parallel to the axis: one colour, every rate exact.
            assert!(l.iter().all(|(_, p)| p.is_infinite()), "{l:?}");
            continue;
        }
        assert!(l.windows(2).all(|p| p[1].1 > p[0].1 - 0.5), "{name}: ladder {l:?}");
        assert!(l.last().unwrap().1 > l[0].1 + 3.0, "{name}: ladder {l:?}");
    }
}

/// The elliptical rule (decisions 51, 59) beats the paper's rule on the core's footprint and
/// the GPU peer on the long footprints and the flat mirror (the quick size; the full demo's
/// table is README's), and stays within 1 dB of the better of them on the sphere and the
/// water, where decision 59 records that it loses (0.3 and 0.9 dB here; at full size it
/// wins on the sphere and loses 0.5 dB on the water).
#[test]
fn elliptical_rule_beats_the_paper_rule_and_the_gpu_peer() {
    use footprint_sim::numeric::formats::{Format, TableMode};
    for name in ["cylinder", "sphere", "torus-mesh", "rotated-cube", "scratched-sphere", "water", "flat-mirror"] {
        let (_, run) = scene(name);
        let ellipse = psnr(run, Method::Elliptical(Format::Fx32, TableMode::Table10));
        let (paper, gpu) = (psnr(run, Method::Reference), psnr(run, Method::Gpu));
        let margin = if ["sphere", "water"].contains(&name) { -1.0 } else { 0.0 };
        assert!(ellipse > paper.max(gpu) + margin, "{name}: ellipse {ellipse:.2}, paper {paper:.2}, GPU {gpu:.2} dB");
    }
}

/// Texel fetches as counted: point sampling reads 4 per pixel on the object, the ladder 4
/// per ray, and every footprint pixel reads 4 or 8 per probe.
#[test]
fn texel_fetches_follow_the_lookups() {
    for (w, run) in runs() {
        let name = &w.scene.name;
        let point = run.result(Method::Point).expect("point");
        assert!(point.fetches.max == 4 && point.fetches.mean == 4.0, "{name}: point {:?}", point.fetches);
        for step in &run.ladder {
            assert!(
                step.fetches.max <= 4 * step.spp && step.fetches.mean > 3.9 * f64::from(step.spp),
                "{name}: {step:?}"
            );
        }
        for r in &run.methods {
            let Some(maps) = &r.frame.maps else { continue };
            for (i, f) in r.frame.fetches.iter().enumerate() {
                let probes = maps.probes[i] as u32;
                assert!(
                    *f == 4 * probes || *f == 8 * probes,
                    "{name} {}: {f} fetches, {probes} probes",
                    r.method.name()
                );
            }
        }
    }
}
