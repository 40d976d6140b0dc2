//! `footprint accuracy`: what accuracy costs. A fixed corpus (random fragments, every
//! built-in scene's pixels, the hard cases), every format x table x effect set against the
//! f64 reference, and the cost of each configuration in instructions per fragment
//! (callgrind, repeatable) — written as CSV, a Markdown table and a Pareto plot (SVG).

mod cost;
mod measure;
mod plot;
mod table;

pub use cost::{cost_fragments, cost_loop, measured, CostBuild, MEASUREMENT_PROFILE};
pub use measure::{accuracy, Accuracy};
pub use table::Row;

use crate::imaging::{self, WriteError};
use crate::numeric::corpus;
use crate::numeric::formats::{Format, TableMode};
use crate::numeric::fragment::FragmentF64;
use crate::numeric::hard;
use crate::scene::world::{self, Params};
use crate::scene::SceneError;
use cost::{instructions, per_function, valgrind_present};
use footprint_core::EffectSet;
use std::fmt::Write as _;
use std::path::Path;
use table::{cheapest, csv, markdown};

/// The effect sets of the study: each adds one stage to the previous.
pub const EFFECT_SETS: [EffectSet; 4] = [
    EffectSet { curvature: false, bump: false, rotation: false },
    EffectSet { curvature: true, bump: false, rotation: false },
    EffectSet { curvature: true, bump: true, rotation: false },
    EffectSet::FULL,
];

/// The label of the scene corpus's rows (each scene with its own effect set).
pub const SCENES: &str = "scenes";

/// Why `footprint accuracy` wrote no study.
#[derive(Debug, thiserror::Error)]
pub enum AccuracyError {
    /// A built-in scene does not load.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A file was not written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// The CSV writer refused a row.
    #[error("accuracy.csv: {0}")]
    Csv(#[from] ::csv::Error),
    /// plotters could not draw the Pareto plot.
    #[error("pareto plot: {0}")]
    Plot(String),
    /// A cost measurement (the measurement build, valgrind, callgrind) failed or told
    /// something that cannot be right.
    #[error("{step}: {problem}")]
    Measure {
        /// The step (`callgrind of ...`, `the measurement build`).
        step: String,
        /// What went wrong.
        problem: String,
    },
}

impl AccuracyError {
    /// [`AccuracyError::Measure`].
    fn measure(step: impl std::fmt::Display, problem: impl std::fmt::Display) -> Self {
        AccuracyError::Measure { step: step.to_string(), problem: problem.to_string() }
    }
}

/// The corpus: fragments with the effect set each runs under.
pub struct Corpus {
    /// Random fragments per effect set of [`EFFECT_SETS`] (with the hard cases).
    pub synthetic: Vec<Vec<FragmentF64>>,
    /// Fragments from the built-in scenes' pixels, with each scene's effect set.
    pub scenes: Vec<(FragmentF64, EffectSet)>,
}

/// Builds the corpus from `seed`: `count` random fragments per effect set, every
/// `stride`-th hit pixel of each built-in scene at the quick size, and the hard cases.
pub fn corpus(seed: u64, count: usize, stride: usize) -> Result<Corpus, SceneError> {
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

/// Runs the study and writes `accuracy.csv`, `accuracy.md`, `pareto.png` and `pareto.svg`
/// into `out`.
/// Returns the Markdown text.
pub fn run(quick: bool, out: &Path) -> Result<String, AccuracyError> {
    imaging::create_dir(out)?;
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
    imaging::write_atomic(&out.join("accuracy.csv"), &csv(&rows)?)?;
    imaging::write_atomic(&out.join("accuracy.md"), md.as_bytes())?;
    plot::plot(&rows, out)?;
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
