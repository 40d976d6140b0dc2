//! `footprint vectors`: `$readmemh` test vectors of the mixed pipeline (decision 39) in a
//! fixed format, for the RTL unit (`hdl-tests/`): one file per stage the effect set enables
//! plus the whole unit, a JSON manifest, and per file a Verilog header of its fields and a
//! testbench of its module, all from one field table (`fields`). Each stage's values are
//! what [`footprint_core::mixed::pipeline::trace`] passes it and gets back, and the traced
//! footprint must equal the untraced one.
//!
//! `steer` makes the random fragments, `record` turns each traced stage into a vector,
//! `manifest` writes the folder, `bench` the Verilog, `trace` decodes one fragment's vectors
//! for `eval --trace`.

mod bench;
mod boundary;
mod fields;
mod manifest;
mod record;
mod steer;
mod trace;

pub use fields::RawWord;
pub use steer::steered_fragment;
pub use trace::trace_fragment;

use crate::imaging::WriteError;
use crate::numeric::formats::Format;
use crate::numeric::fragment::FragmentF64;
use crate::numeric::hard;
use crate::scene::world::{self, Params};
use crate::scene::SceneError;
use boundary::Side;
use footprint_core::{EffectSet, Face, Flags, TableMode};
use glam::{DMat3, DVec3};
use rand::SeedableRng;
use rand_pcg::Pcg64;
use record::{export_format, Export};
use serde_json::{json, Value};
use std::path::PathBuf;

/// The flags no input can raise in fixed point (method.md 2b: `div_guard` covers divisors
/// other guards already exclude; `degenerate` inputs of the mixed formats convert exactly),
/// left out of the coverage requirement.
const UNREACHABLE: &[&str] = &["div_guard"];
/// Clocks from a fragment's inputs to its footprint in the RTL unit (`hdl-tests/rtl/fp_unit.v`:
/// one combinational datapath, registered outputs); its testbench reads it from the manifest.
const UNIT_LATENCY: u32 = 1;
/// Clocks from a fragment taken by `hdl-tests/rtl/fp_pipe.v` to its footprint offered, at
/// full rate: a register after each of its 11 stages and one into its output FIFO, plus the
/// digits of the pipelined operators (`hdl-tests/rtl/fp_schedule.vh`, one digit per clock:
/// a root WB clocks, a quotient 2 WB): the face a quotient, factor a register after each of
/// its levels (3, 4 with the bump), eigen a root and a quotient, assembly a root and a
/// register after three of its levels, and with the bump the frame a root and two quotients.
/// The stall bench requires it.
fn pipe_latency(word_bits: u32, bump: bool) -> u32 {
    let (root, quotient) = (word_bits, 2 * word_bits);
    let frame = if bump { root + 2 * quotient } else { 0 };
    let factor = if bump { 4 } else { 3 };
    12 + frame + quotient + factor + (root + quotient) + (root + 3)
}
/// The whole unit's file and module (`unit.hex`, `fp_unit`), beside the core's stages.
pub const UNIT: &str = "unit";

/// Where the fragments come from.
pub enum Source {
    /// `count` steered random fragments from `seed`.
    Random {
        /// Fragment count.
        count: usize,
        /// Seed.
        seed: u64,
    },
    /// Every `stride`-th pixel of a scene.
    Scene {
        /// The scene file.
        path: PathBuf,
        /// Pixel stride.
        stride: usize,
    },
    /// No fragments but the hard cases.
    HardOnly,
}

/// What to export.
pub struct Options {
    /// The fragments.
    pub source: Source,
    /// Add the hard cases of method.md section 3.
    pub hard: bool,
    /// A fixed format of the mixed pipeline.
    pub format: Format,
    /// Eigenvector table (the RTL has no exact mode).
    pub table: TableMode,
    /// The effect set (random and hard fragments; a scene brings its own).
    pub effects: EffectSet,
    /// Output folder.
    pub out: PathBuf,
    /// Fail unless every reachable flag, face and table bin has this many unit vectors (and,
    /// with `boundary`, every boundary rule a vector on each side).
    pub require_coverage: Option<usize>,
    /// Add the directed boundary vectors (`boundary`): every table split, face tie, power of
    /// two of the N rule, clamp and guard threshold, on it and one unit either side.
    pub boundary: bool,
}

/// Why `footprint vectors` (or `eval --trace`) exported nothing.
#[derive(Debug, thiserror::Error)]
pub enum VectorsError {
    /// The RTL has no exact eigenvectors.
    #[error("table exact: the RTL follows a table (10, 16, 32 or 64 entries)")]
    ExactTable,
    /// Vectors are raw bits: fixed point only.
    #[error("format {}: vectors and traces need a fixed-point format (raw bits)", .0.name())]
    NotFixed(Format),
    /// `eval --trace`: the fragment's input saturates in the format.
    #[error("{0}")]
    Unrepresentable(String),
    /// `--require-coverage N`: these flags, faces or table bins have fewer than N vectors.
    #[error("coverage below {min}: {}", gaps.join(", "))]
    Coverage {
        /// The required count.
        min: usize,
        /// What falls short, with its count (`flag frame_fallback (3)`, `table bin 4 (0)`).
        gaps: Vec<String>,
    },
    /// The scene does not load.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A file was not written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// The exporter contradicts itself (a bug).
    #[error("internal error (a bug; please report it): {0}")]
    Internal(String),
}

/// The fragment as the effect set runs it: a rotation (identity) and a bump (flat) where
/// the set has them and the fragment does not.
pub(super) fn completed(mut f: FragmentF64, effects: EffectSet) -> FragmentF64 {
    if effects.rotation && f.rotation.is_none() {
        f.rotation = Some(DMat3::IDENTITY);
    }
    if effects.bump && f.bump.is_none() {
        f.bump = Some(crate::numeric::fragment::BumpF64 { h: DVec3::X, b: [0.0; 2], rough: [0.0; 3] });
    }
    f
}

/// Runs an export and writes it; returns a one-line summary.
pub fn run(opts: &Options) -> Result<String, VectorsError> {
    let (fragments, effects, origin) = fragments(opts)?;
    let points: Option<Vec<_>> = opts.boundary.then(|| {
        // f64 holds the one-unit moves of fx64's mantissas only up to its own 52 bits.
        let mut points = boundary::face_fragments(opts.format.mantissa_bits().min(50) as i32);
        if effects.curvature {
            points.extend(boundary::aperture_fragments());
        }
        points.iter_mut().for_each(|p| p.fragment = completed(p.fragment, effects));
        points
    });
    let exported = export_format(&fragments, points.as_deref(), effects, opts.table, opts.format)?;
    let export = &exported.export;
    let gaps = coverage_gaps(export, opts.require_coverage);
    if !gaps.is_empty() {
        return Err(VectorsError::Coverage { min: opts.require_coverage.unwrap_or(0), gaps });
    }
    manifest::write(&exported, opts, effects, &origin)?;
    let vectors: usize = export.stages.values().map(|s| s.count).sum();
    Ok(format!(
        "{} fragments, {} vectors in {} files, {} unrepresentable, into {}",
        export.fragments,
        vectors,
        export.stages.len(),
        export.unrepresentable.len(),
        opts.out.display()
    ))
}

/// The fragments of `opts` with their effect set and a description of their origin.
fn fragments(opts: &Options) -> Result<(Vec<FragmentF64>, EffectSet, Value), VectorsError> {
    let mut out = Vec::new();
    let (effects, origin) = match &opts.source {
        Source::Random { count, seed } => {
            let mut rng = Pcg64::seed_from_u64(*seed);
            out.extend((0..*count).map(|i| steered_fragment(&mut rng, opts.effects, i)));
            (opts.effects, json!({"random": count, "seed": seed, "scene": Value::Null}))
        }
        Source::Scene { path, stride } => {
            let world = world::load_worlds(std::slice::from_ref(path), false)?.remove(0);
            out.extend(world.fragments(*stride, &Params::default()));
            (
                world.effects,
                json!({"random": 0, "seed": Value::Null, "scene": path.display().to_string(), "stride": stride}),
            )
        }
        Source::HardOnly => (opts.effects, json!({"random": 0, "seed": Value::Null, "scene": Value::Null})),
    };
    if opts.hard {
        out.extend(hard::cases().into_iter().map(|c| c.fragment));
    }
    let origin = match origin {
        Value::Object(mut m) => {
            m.insert("hard".into(), json!(opts.hard));
            Value::Object(m)
        }
        v => v,
    };
    Ok((out.into_iter().map(|f| completed(f, effects)).collect(), effects, origin))
}

/// The reachable flags, faces and table bins of the unit file with fewer than `min` vectors.
fn coverage_gaps(ex: &Export, min: Option<usize>) -> Vec<String> {
    let Some(min) = min else { return Vec::new() };
    let Some(unit) = ex.stages.get(UNIT) else { return vec!["no unit vectors".into()] };
    let mut gaps = Vec::new();
    for (bit, (_, name)) in Flags::ALL.iter().enumerate() {
        if !UNREACHABLE.contains(name) && unit.flags[bit] < min {
            gaps.push(format!("flag {name} ({})", unit.flags[bit]));
        }
    }
    for face in Face::ALL {
        if unit.faces[face.code() as usize] < min {
            gaps.push(format!("face {} ({})", face.name(), unit.faces[face.code() as usize]));
        }
    }
    for (j, c) in unit.bins.iter().enumerate() {
        if *c < min {
            gaps.push(format!("table bin {j} ({c})"));
        }
    }
    for ((stage, rule), counts) in &ex.boundary {
        for side in Side::ALL {
            if counts[side as usize] == 0 && !boundary::absent(rule, side) {
                gaps.push(format!("{stage}: {rule} {} (0)", side.name()));
            }
        }
    }
    gaps
}
