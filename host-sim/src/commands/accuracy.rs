//! `footprint accuracy`: what accuracy costs. A fixed corpus (random fragments, every
//! built-in scene's pixels, the hard cases), every format x table x effect set against the
//! f64 reference, and the cost of each configuration in instructions per fragment
//! (callgrind, repeatable) — written as CSV, a Markdown table and a Pareto plot (SVG).

use crate::numeric::compare::{compare, quantile};
use crate::numeric::convert::{self, HostNum};
use crate::numeric::corpus;
use crate::numeric::formats::{Format, TableMode};
use crate::numeric::fragment::{FootprintF64, FragmentF64};
use crate::numeric::hard;
use crate::numeric::reference;
use crate::scene::world::{self, Params};
use footprint_core::mixed::{self, Eigenvectors, Num};
use footprint_core::{with_effects, EffectSet, Effects, Flags};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The effect sets of the study: each adds one stage to the previous.
pub const EFFECT_SETS: [EffectSet; 4] = [
    EffectSet { curvature: false, bump: false, rotation: false },
    EffectSet { curvature: true, bump: false, rotation: false },
    EffectSet { curvature: true, bump: true, rotation: false },
    EffectSet::FULL,
];

/// The label of the scene corpus's rows (each scene with its own effect set).
pub const SCENES: &str = "scenes";

/// The corpus: fragments with the effect set each runs under.
pub struct Corpus {
    /// Random fragments per effect set of [`EFFECT_SETS`] (with the hard cases).
    pub synthetic: Vec<Vec<FragmentF64>>,
    /// Fragments from the built-in scenes' pixels, with each scene's effect set.
    pub scenes: Vec<(FragmentF64, EffectSet)>,
}

/// Builds the corpus from `seed`: `count` random fragments per effect set, every
/// `stride`-th hit pixel of each built-in scene at the quick size, and the hard cases.
pub fn corpus(seed: u64, count: usize, stride: usize) -> Result<Corpus, String> {
    let mut synthetic = Vec::new();
    for (i, set) in EFFECT_SETS.iter().enumerate() {
        let mut frags = corpus::random_fragments(seed + i as u64, count, *set);
        frags.extend(
            hard::cases().into_iter().map(|c| c.fragment).filter(|f| crate::numeric::formats::effects_of(f) == *set),
        );
        synthetic.push(frags);
    }
    let mut scenes = Vec::new();
    for world in world::load_worlds(&world::builtin_scenes()?, true)? {
        scenes.extend(world.fragments(stride, &Params::default()).into_iter().map(|f| (f, world.effects)));
    }
    Ok(Corpus { synthetic, scenes })
}

/// Accuracy of one configuration against the reference.
#[derive(Clone, Debug, Default)]
pub struct Accuracy {
    /// Fragments compared.
    pub fragments: usize,
    /// lod error: max, p99, mean (levels).
    pub lod: [f64; 3],
    /// Fragments whose integer mip level differs.
    pub level_changes: usize,
    /// Major-axis angle error, degrees mod 180, where lambda1/lambda2 >= 1.5 and the
    /// reference lays more than one probe (only then does r1 steer anything): p99, max.
    pub angle: [f64; 2],
    /// Relative axis-ratio error where the reference's lambda1 is at least one texel, p99.
    pub ratio_p99: f64,
    /// Share of fragments whose probe count differs.
    pub probe_disagreement: f64,
    /// Fragments whose face differs (counted, not dropped).
    pub face_mismatches: usize,
    /// K relative error where the reference's lambda1 is at least one texel, p99.
    pub k_rel_p99: f64,
    /// Share of fragments with each flag (bit order of method.md 2b).
    pub flag_rates: [f64; 9],
}

/// The accuracy of `format` and `mode` on `frags` (each with its effect set).
pub fn accuracy(frags: &[(FragmentF64, EffectSet)], format: Format, mode: TableMode) -> Accuracy {
    accuracy_of(frags, |f, e| crate::numeric::formats::evaluate(f, e, format, mode))
}

/// The accuracy of `eval` (a fragment and its effect set to a footprint) on `frags`.
fn accuracy_of(frags: &[(FragmentF64, EffectSet)], eval: impl Fn(&FragmentF64, EffectSet) -> FootprintF64) -> Accuracy {
    let mut a = Accuracy { fragments: frags.len(), ..Accuracy::default() };
    let (mut lods, mut angles, mut ratios, mut ks) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut probes_differ = 0;
    for (f, e) in frags {
        let r = reference::footprint(f);
        let fp = eval(f, *e);
        let err = compare(&fp, &r);
        for (bit, rate) in a.flag_rates.iter_mut().enumerate() {
            *rate += f64::from(u8::from(fp.flags & (1 << bit) != 0));
        }
        a.face_mismatches += usize::from(err.face_mismatch);
        probes_differ += usize::from(err.probes_differ);
        if Flags(r.flags).contains(Flags::DEGENERATE) {
            continue;
        }
        lods.push(err.lod_abs);
        a.level_changes += usize::from(fp.lod.floor() != r.lod.floor());
        // Below one level-0 texel the footprint is floored away (lod 0, N 1): its K and
        // direction are rounding noise that no output depends on (the paraboloid).
        let resolvable = r.axes[0] * f.face_size as f64 / 2.0 >= 1.0;
        if r.probes > 1 {
            angles.extend(err.angle_deg);
        }
        if resolvable && err.k_rel.is_finite() {
            ks.push(err.k_rel);
        }
        if resolvable && r.axes[1] > 0.0 && fp.axes[1] > 0.0 {
            let (rr, fr) = (r.axes[0] / r.axes[1], fp.axes[0] / fp.axes[1]);
            ratios.push((fr / rr - 1.0).abs());
        }
    }
    let n = frags.len().max(1) as f64;
    a.flag_rates.iter_mut().for_each(|r| *r /= n);
    a.probe_disagreement = probes_differ as f64 / n;
    let mean = if lods.is_empty() { 0.0 } else { lods.iter().sum::<f64>() / lods.len() as f64 };
    a.lod = [quantile(&mut lods.clone(), 1.0), quantile(&mut lods, 0.99), mean];
    a.angle = [quantile(&mut angles.clone(), 0.99), quantile(&mut angles, 1.0)];
    a.ratio_p99 = quantile(&mut ratios, 0.99);
    a.k_rel_p99 = quantile(&mut ks, 0.99);
    a
}

/// One row of the study.
pub struct Row {
    /// Format.
    pub format: Format,
    /// Table mode.
    pub mode: TableMode,
    /// The effect set's name, or [`SCENES`] for the scene corpus with each scene's own set.
    pub effects: &'static str,
    /// Accuracy.
    pub accuracy: Accuracy,
    /// Instructions per fragment (callgrind), if measured.
    pub instructions: Option<f64>,
}

/// The CSV of the rows.
pub fn csv(rows: &[Row]) -> String {
    let mut s = String::from("format,table,effects,fragments,lod_max,lod_p99,lod_mean,level_changes,angle_p99_deg,angle_max_deg,ratio_p99,probe_disagreement,face_mismatches,k_rel_p99,saturated_rate,instructions_per_fragment\n");
    for r in rows {
        let a = &r.accuracy;
        let _ = writeln!(
            s,
            "{},{},{},{},{:e},{:e},{:e},{},{:e},{:e},{:e},{:e},{},{:e},{:e},{}",
            r.format.name(),
            r.mode.name(),
            r.effects,
            a.fragments,
            a.lod[0],
            a.lod[1],
            a.lod[2],
            a.level_changes,
            a.angle[0],
            a.angle[1],
            a.ratio_p99,
            a.probe_disagreement,
            a.face_mismatches,
            a.k_rel_p99,
            a.flag_rates[0],
            r.instructions.map_or(String::new(), |i| format!("{i:.0}"))
        );
    }
    s
}

/// The Markdown table of the rows of one corpus.
pub fn markdown(rows: &[Row]) -> String {
    let mut s = String::from("| format | table | effects | lod err max | lod p99 | angle p99 (deg) | angle max | ratio err p99 | probes differ | faces differ | K rel p99 | saturated | instr./fragment |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let a = &r.accuracy;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.4} | {:.4} | {:.3} | {:.3} | {:.2e} | {:.2}% | {} | {:.2e} | {:.2}% | {} |",
            r.format.name(),
            r.mode.name(),
            r.effects,
            a.lod[0],
            a.lod[1],
            a.angle[0],
            a.angle[1],
            a.ratio_p99,
            100.0 * a.probe_disagreement,
            a.face_mismatches,
            a.k_rel_p99,
            100.0 * a.flag_rates[0],
            r.instructions.map_or("-".to_string(), |i| format!("{i:.0}"))
        );
    }
    s
}

/// The cheapest row (by instructions) of the scene corpus meeting lod p99 < 0.1 and angle
/// p99 < 1 degree.
pub fn cheapest(rows: &[Row]) -> Option<&Row> {
    rows.iter()
        .filter(|r| r.effects == SCENES && r.accuracy.lod[1] < 0.1 && r.accuracy.angle[0] < 1.0)
        .filter(|r| r.instructions.is_some())
        .min_by(|a, b| a.instructions.partial_cmp(&b.instructions).unwrap_or(std::cmp::Ordering::Equal))
}

/// DejaVu Sans, where Debian's fonts-dejavu-core puts it: the PNG plot's text.
const FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// The Pareto plot: angle error p99 against instructions per fragment on the scene corpus,
/// one series per table size, as `pareto.png` and `pareto.svg` (plotters, text in DejaVu
/// Sans). Without the font no plot is written (and the study says so).
pub fn plot(rows: &[Row], dir: &Path) -> Result<(), String> {
    use plotters::prelude::*;
    let pts: Vec<&Row> = rows.iter().filter(|r| r.effects == SCENES && r.instructions.is_some()).collect();
    if pts.is_empty() {
        return Ok(());
    }
    // Text is laid out with the font in both backends.
    let Ok(font) = std::fs::read(FONT) else {
        eprintln!("footprint accuracy: {FONT} missing (Debian fonts-dejavu-core): no plot");
        return Ok(());
    };
    plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(font.into_boxed_slice()))
        .map_err(|_| format!("{FONT}: not a usable font"))?;
    let mut svg = String::new();
    draw(SVGBackend::with_string(&mut svg, (900, 560)).into_drawing_area(), &pts)?;
    crate::imaging::write_atomic(&dir.join("pareto.svg"), svg.as_bytes())?;
    let (w, h) = (900u32, 560u32);
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    draw(BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area(), &pts)?;
    crate::imaging::write_png_rgb8(&dir.join("pareto.png"), w, h, &rgb)
}

fn draw<DB: plotters::prelude::DrawingBackend>(
    root: plotters::drawing::DrawingArea<DB, plotters::coord::Shift>,
    pts: &[&Row],
) -> Result<(), String> {
    use plotters::prelude::*;
    let xs: Vec<f64> = pts.iter().filter_map(|r| r.instructions).collect();
    let ys: Vec<f64> = pts.iter().map(|r| r.accuracy.angle[0].max(1e-3)).collect();
    let (x0, x1) =
        (xs.iter().cloned().fold(f64::INFINITY, f64::min) * 0.95, xs.iter().cloned().fold(0.0, f64::max) * 1.05);
    let (y0, y1) =
        (ys.iter().cloned().fold(f64::INFINITY, f64::min) * 0.5, ys.iter().cloned().fold(0.0, f64::max) * 2.0);
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    // The formats whose lod misses 0.01 level (p99) on the scenes, named in the caption.
    let mut coarse: Vec<&str> = pts.iter().filter(|r| r.accuracy.lod[1] >= 0.01).map(|r| r.format.name()).collect();
    coarse.dedup();
    let lod = if coarse.is_empty() { String::new() } else { format!(" except {}", coarse.join(", ")) };
    let caption = format!("Angle error p99 on the scene corpus (lod p99 < 0.01{lod}) against cost");
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("instructions per fragment (callgrind, x86_64, all effects)")
        .y_desc("angle error p99 (degrees; 0 shown at 0.001)")
        .draw()
        .map_err(err)?;
    for (i, mode) in TableMode::ALL.iter().enumerate() {
        let colour = Palette99::pick(i).to_rgba();
        let series: Vec<(f64, f64, &str)> = pts
            .iter()
            .filter(|r| r.mode == *mode)
            .map(|r| (r.instructions.unwrap_or(1.0), r.accuracy.angle[0].max(1e-3), r.format.name()))
            .collect();
        chart
            .draw_series(series.iter().map(|(x, y, _)| Circle::new((*x, *y), 5, colour.filled())))
            .map_err(err)?
            .label(format!("table {}", mode.name()))
            .legend(move |(x, y)| Circle::new((x, y), 5, colour.filled()));
        chart
            .draw_series(series.iter().map(|(x, y, n)| Text::new(n.to_string(), (*x, *y), ("sans-serif", 11))))
            .map_err(err)?;
    }
    chart.configure_series_labels().border_style(BLACK).background_style(WHITE).draw().map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// The fragments whose cost is measured (by `footprint cost` under callgrind and by the
/// criterion bench): 64 random fragments of `effects` from seed 5.
pub fn cost_fragments(effects: EffectSet) -> Vec<FragmentF64> {
    corpus::random_fragments(5, 64, effects)
}

/// What `footprint cost` runs under callgrind: [`cost_fragments`] converted to the format,
/// then [`measured`] over `count` of them (cycling). Only [`measured`] is counted.
pub fn cost_loop(format: Format, mode: TableMode, effects: EffectSet, count: usize) {
    fn inner<F: HostNum, V: Eigenvectors>(effects: EffectSet, count: usize) {
        let frags: Vec<mixed::Fragment<F>> =
            cost_fragments(effects).iter().map(|f| convert::fragment::<F>(f).0).collect();
        with_effects!(effects, E => measured::<F, E, V>(&frags, count))
    }
    crate::with_format!(format, F => footprint_core::with_table!(mode, V => inner::<F, V>(effects, count)))
}

/// The measured loop: the pipeline alone on fragments converted before it, `count` calls.
/// Callgrind counts only what runs inside this function ([`MEASURED`]).
#[inline(never)]
pub fn measured<F: Num, E: Effects, V: Eigenvectors>(frags: &[mixed::Fragment<F>], count: usize) {
    for f in frags.iter().cycle().take(count) {
        std::hint::black_box(mixed::footprint::<F, E, V>(std::hint::black_box(f)));
    }
}

/// Where callgrind writes no profile.
const NULL: &str = "/dev/null";

/// Callgrind's `--toggle-collect` pattern naming [`measured`].
const MEASURED: &str = "footprint_sim::commands::accuracy::measured*";

/// The binary whose `footprint cost` loop is measured, and how it was built.
pub struct CostBuild {
    /// The executable.
    pub exe: PathBuf,
    /// What it is, for the study's report.
    pub description: String,
}

/// The cargo profile overrides of the measurement build: the release profile with one
/// codegen unit and fat LTO, as the firmware is built. Without them the core's
/// non-generic leaves (libm's `sqrtf`, `sqrt`, `ilogb` and `log2`) stay calls from the
/// pipeline monomorphised in this crate.
pub const MEASUREMENT_PROFILE: [(&str, &str); 2] =
    [("CARGO_PROFILE_RELEASE_LTO", "fat"), ("CARGO_PROFILE_RELEASE_CODEGEN_UNITS", "1")];

impl CostBuild {
    /// This very binary (the quick study: CI measures the build it tests).
    pub fn this() -> Result<Self, String> {
        let exe = std::env::current_exe().map_err(|e| format!("current_exe: {e}"))?;
        let profile =
            if cfg!(debug_assertions) { "with debug assertions: the test or dev profile" } else { "optimised" };
        Ok(CostBuild {
            description: format!("this binary ({}, {profile}; README quotes the measurement build)", exe.display()),
            exe,
        })
    }

    /// The measurement build: `footprint` built by cargo from this source tree with
    /// [`MEASUREMENT_PROFILE`] into `target/measure` (the first time takes minutes; later
    /// cargo finds it up to date).
    pub fn measurement() -> Result<Self, String> {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap_or(Path::new(".")).to_path_buf();
        let target = root.join("target/measure");
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let mut cmd = std::process::Command::new(&cargo);
        cmd.args(["build", "--release", "--locked", "-p", "footprint-sim", "--bin", "footprint"])
            .arg("--manifest-path")
            .arg(root.join("Cargo.toml"))
            .arg("--target-dir")
            .arg(&target)
            .envs(MEASUREMENT_PROFILE);
        let settings: Vec<String> = MEASUREMENT_PROFILE.iter().map(|(k, v)| format!("{k}={v}")).collect();
        let shown = format!(
            "{} cargo build --release -p footprint-sim --bin footprint --target-dir {}",
            settings.join(" "),
            target.display()
        );
        eprintln!("footprint accuracy: the measurement build: {shown}");
        let status = cmd.status().map_err(|e| format!("{}: {e}", Path::new(&cargo).display()))?;
        if !status.success() {
            return Err(format!("the measurement build failed: {shown}"));
        }
        Ok(CostBuild {
            exe: target.join("release/footprint"),
            description: format!(
                "the measurement build (release profile, lto = \"fat\", codegen-units = 1: `{shown}`)"
            ),
        })
    }
}

/// Whether valgrind runs here.
pub fn valgrind_present() -> bool {
    std::process::Command::new("valgrind").arg("--version").output().is_ok_and(|o| o.status.success())
}

/// Callgrind's count of the instructions executed inside [`measured`] for `count` fragments
/// of a configuration, run by `build`; the profile goes to `profile` (`/dev/null`: none).
fn collected(
    build: &CostBuild,
    format: Format,
    mode: TableMode,
    effects: EffectSet,
    count: usize,
    profile: &Path,
) -> Result<u64, String> {
    let out = std::process::Command::new("valgrind")
        .args(["--tool=callgrind", &format!("--toggle-collect={MEASURED}")])
        .arg(format!("--callgrind-out-file={}", profile.display()))
        .arg(&build.exe)
        // A fixed-width count: the arguments' length moves the stack, and with it the
        // instruction count of memcpy on the pipeline's values (12 per fragment here).
        .args(["cost", format.name(), mode.name(), effects.name(), &format!("{count:09}")])
        .output()
        .map_err(|e| format!("valgrind: {e}"))?;
    let text = String::from_utf8_lossy(&out.stderr);
    let what =
        format!("callgrind of `{} cost {} {} {effects} {count}`", build.exe.display(), format.name(), mode.name());
    if !out.status.success() {
        return Err(format!("{what} failed: {}", text.lines().last().unwrap_or("")));
    }
    let n: u64 = text
        .lines()
        .find(|l| l.contains("Collected :"))
        .and_then(|l| l.rsplit(':').next()?.trim().parse().ok())
        .ok_or_else(|| format!("{what}: no `Collected` line"))?;
    if n == 0 {
        return Err(format!("{what}: nothing collected inside {MEASURED}"));
    }
    Ok(n)
}

/// Instructions per fragment of a configuration: callgrind's count inside [`measured`] at 64
/// and 320 fragments, differenced (each of the 64 fragments four times; what is not per
/// fragment cancels). The count at 64 must be 64 times that within a call's worth, or more
/// than the pipeline runs in the measured loop. `Ok(None)` without valgrind.
pub fn instructions(
    build: &CostBuild,
    format: Format,
    mode: TableMode,
    effects: EffectSet,
) -> Result<Option<f64>, String> {
    if !valgrind_present() {
        return Ok(None);
    }
    let (a, b) = (
        collected(build, format, mode, effects, 64, NULL.as_ref())?,
        collected(build, format, mode, effects, 320, NULL.as_ref())?,
    );
    let per = (b as f64 - a as f64) / 256.0;
    if (a as f64 - 64.0 * per).abs() > 200.0 {
        return Err(format!(
            "{} {} {effects}: {a} instructions for 64 fragments but {per:.0} per fragment differenced: the measured loop holds more than the pipeline",
            format.name(),
            mode.name()
        ));
    }
    Ok(Some(per))
}

/// Callgrind's instructions per fragment in each function (self cost, inlined code counted
/// where it was inlined) inside [`measured`] for `count` fragments of one configuration, the
/// top 15 with their share; `Ok(None)` without valgrind or callgrind_annotate.
pub fn per_function(
    build: &CostBuild,
    format: Format,
    mode: TableMode,
    effects: EffectSet,
    count: usize,
) -> Result<Option<String>, String> {
    if !valgrind_present() {
        return Ok(None);
    }
    let file = std::env::temp_dir().join(format!("footprint-callgrind-{}.out", std::process::id()));
    let total = collected(build, format, mode, effects, count, &file);
    let out = std::process::Command::new("callgrind_annotate")
        .args(["--inclusive=no", "--threshold=100", "--auto=no"])
        .arg(&file)
        .output();
    let _ = std::fs::remove_file(&file);
    let total = total?;
    let Ok(out) = out else { return Ok(None) };
    let sums = function_counts(&String::from_utf8_lossy(&out.stdout));
    let mut s = format!("{:>12}  function\n", "instr./frag.");
    for (function, n) in sums.iter().take(15) {
        let _ =
            writeln!(s, "{:>12.0}  ({:4.1} %)  {function}", *n as f64 / count as f64, 100.0 * *n as f64 / total as f64);
    }
    Ok(Some(s))
}

/// Self cost per function from `callgrind_annotate --inclusive=no --auto=no`, largest first:
/// its lines `N (p%)  file:function [object]` come one per function and source file its code
/// came from (inlining) and are summed per function.
fn function_counts(annotate: &str) -> Vec<(String, u64)> {
    let mut sums: Vec<(String, u64)> = Vec::new();
    let lines = annotate.lines().skip_while(|l| !l.contains("file:function")).skip(2);
    for line in lines.take_while(|l| !l.trim().is_empty()) {
        let Some((n, rest)) = line.trim().split_once(' ') else { continue };
        let Ok(n) = n.replace(',', "").parse::<u64>() else { continue };
        let rest = rest.split_once(')').map_or(rest, |(_, r)| r).trim();
        let rest = rest.rsplit_once(" [").map_or(rest, |(f, _)| f);
        let function = rest.split_once(':').map_or(rest, |(_, f)| f);
        match sums.iter_mut().find(|(f, _)| f == function) {
            Some((_, s)) => *s += n,
            None => sums.push((function.to_string(), n)),
        }
    }
    sums.sort_by_key(|s| std::cmp::Reverse(s.1));
    sums
}

/// Runs the study and writes `accuracy.csv`, `accuracy.md`, `pareto.png` and `pareto.svg`
/// into `out`.
/// Returns the Markdown text.
pub fn run(quick: bool, out: &Path) -> Result<String, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let (count, stride) = if quick { (200, 97) } else { (2000, 13) };
    let corpus = corpus(2026, count, stride)?;
    let formats: Vec<Format> = Format::ALL.to_vec();
    let tables: Vec<TableMode> = TableMode::ALL.to_vec();
    // The quick study (CI) measures the binary it runs; the full one, whose figures README
    // quotes, the measurement build.
    let build = match (valgrind_present(), quick) {
        (false, _) => None,
        (true, true) => Some(CostBuild::this()?),
        (true, false) => Some(CostBuild::measurement()?),
    };
    let cost = |format: Format, mode: TableMode, effects: EffectSet| match &build {
        Some(b) => instructions(b, format, mode, effects),
        None => Ok(None),
    };
    let mut rows = Vec::new();
    // The scene corpus: each scene's own effect set; cost taken at the full set.
    for &format in &formats {
        for &mode in &tables {
            let measured = !quick || mode == TableMode::Table10 || format == Format::Fx32;
            let instructions = if measured { cost(format, mode, EffectSet::FULL)? } else { None };
            rows.push(Row {
                format,
                mode,
                effects: SCENES,
                accuracy: accuracy(&corpus.scenes, format, mode),
                instructions,
            });
        }
    }
    for (i, set) in EFFECT_SETS.iter().enumerate() {
        let name = set.name();
        let frags: Vec<_> = corpus.synthetic[i].iter().map(|f| (*f, *set)).collect();
        for &format in &formats {
            for &mode in &tables {
                if quick && mode != TableMode::Table10 {
                    continue;
                }
                let instructions = if quick { None } else { cost(format, mode, *set)? };
                rows.push(Row { format, mode, effects: name, accuracy: accuracy(&frags, format, mode), instructions });
            }
        }
    }
    let scenes: Vec<Row> = rows.iter().filter(|r| r.effects == SCENES).map(clone_row).collect();
    let synthetic: Vec<Row> = rows.iter().filter(|r| r.effects != SCENES).map(clone_row).collect();
    let mut md = String::new();
    let _ = writeln!(md, "Corpus: {} scene fragments (every {stride}th pixel of each built-in scene at the quick size, each with its scene's effect set), {count} random fragments per effect set plus the hard cases (seed 2026). Instructions per fragment: the full effect set for scene rows; {}.\n", corpus.scenes.len(), cost_note(build.as_ref()));
    let _ = writeln!(md, "### Scene corpus\n\n{}", markdown(&scenes));
    match cheapest(&rows) {
        Some(r) => {
            let _ = writeln!(md, "Cheapest configuration with lod error p99 < 0.1 level and angle error p99 < 1 degree on the scene corpus: **{} with table {}** ({:.0} instructions per fragment).\n", r.format.name(), r.mode.name(), r.instructions.unwrap_or(0.0));
        }
        None => {
            let _ =
                writeln!(md, "No measured configuration meets lod error p99 < 0.1 and angle error p99 < 1 degree.\n");
        }
    }
    let _ = writeln!(md, "### Random and hard fragments, per effect set\n\n{}", markdown(&synthetic));
    let functions = match &build {
        Some(b) => per_function(b, Format::Fx32, TableMode::Table10, EffectSet::FULL, 2048)?,
        None => None,
    };
    if let Some(f) = functions {
        let _ = writeln!(md, "### Per-function instructions (callgrind, fx32, table 10, all effects, 2048 fragments: per fragment, self cost)\n\n```\n{f}```\n");
    }
    let _ = writeln!(
        md,
        "### Operations per stage (one fragment, table 10)\n\n{OPS_NOTE}\n\n{}",
        crate::numeric::ops::table(&EFFECT_SETS)
    );
    crate::imaging::write_atomic(&out.join("accuracy.csv"), csv(&rows).as_bytes())?;
    crate::imaging::write_atomic(&out.join("accuracy.md"), md.as_bytes())?;
    plot(&rows, out)?;
    Ok(md)
}

/// What the operations per stage are, for the report.
const OPS_NOTE: &str = "Counted by an instrumented float format (an f64 inside, computing what f64 computes) \
    run through the mixed pipeline's stage functions: each multiply, add or negation, quotient, square root, \
    log2 and normalisation (one per block formed, the values of a group scaled together: a leading-bit search \
    and one shift per value in fixed point, the identity in floats), each stage given what was counted since \
    the stage before it (`trace`'s sink; calls: how often the stage ran). Exponent changes, shifts, comparisons \
    and divisor preparation are not counted. The output check is the float formats' overflow \
    test (a multiply and an add on each of six outputs), which fixed point does not make (their input check \
    runs only where a non-finite input can have gone, so a fragment that runs through counts none); fixed point's stages differ from \
    these float counts only in a few places (the frame's exact parallel test, skipped where its shortcut \
    holds; the exact eigenvectors' rounding to nearest).";

/// What the instructions per fragment are, for the report.
fn cost_note(build: Option<&CostBuild>) -> String {
    match build {
        None => "not measured (no valgrind)".to_string(),
        Some(b) => format!(
            "callgrind counts of the pipeline alone (`footprint_core::mixed::footprint` on 64 fragments converted before the loop; \
             64 and 320 calls, differenced) in {}",
            b.description
        ),
    }
}

fn clone_row(r: &Row) -> Row {
    Row {
        format: r.format,
        mode: r.mode,
        effects: r.effects,
        accuracy: r.accuracy.clone(),
        instructions: r.instructions,
    }
}

#[cfg(test)]
mod tests {
    use super::function_counts;

    #[test]
    fn function_counts_sum_each_function_over_its_source_files() {
        let annotate = "\
--------------------------------------------------------------------------------
95,051,292 (100.0%)  PROGRAM TOTALS

--------------------------------------------------------------------------------
Ir                   file:function
--------------------------------------------------------------------------------
23,973,376 (25.22%)  core/src/scalar.rs:footprint_core::scalar::shift_i128 [/t/footprint]
 5,687,296 ( 5.98%)  core/src/math.rs:footprint_core::math::normalise [/t/footprint]
 4,855,808 ( 5.11%)  core/src/scalar.rs:footprint_core::math::normalise
   726,000 ( 0.76%)  /rustc/x/cmp.rs:<core::ops::try_trait::Wrapped<T,A,F> as core::ops::function::FnMut<(A,)>>::call_mut
         .           host-sim/src/main.rs:footprint::main [/t/footprint]

--------------------------------------------------------------------------------
-- Auto-annotated source: core/src/math.rs
--------------------------------------------------------------------------------
 5,000,000 (5.00%)  => core/src/math.rs:footprint_core::math::sum (12,288x)
";
        let counts = function_counts(annotate);
        assert_eq!(
            counts,
            [
                ("footprint_core::scalar::shift_i128".to_string(), 23_973_376),
                ("footprint_core::math::normalise".to_string(), 10_543_104),
                (
                    "<core::ops::try_trait::Wrapped<T,A,F> as core::ops::function::FnMut<(A,)>>::call_mut".to_string(),
                    726_000
                ),
            ]
        );
    }
}
