//! The `footprint` command line: see `footprint --help`.

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Parser, Subcommand};
use footprint_core::{EffectSet, TableMode, UnknownName};
use footprint_sim::commands::eval::{self, Engine};
use footprint_sim::experiment::demo::{self, DemoError};
use footprint_sim::experiment::render;
use footprint_sim::numeric::formats::Format;
use footprint_sim::scene::world;
use std::path::PathBuf;
use std::process::ExitCode;
use std::str::FromStr;

/// Antialiased environment mapping (Schilling 2001): reference, simulator and test vectors.
#[derive(Parser)]
#[command(name = "footprint", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Evaluate fragments: one JSON object per line on stdin, one per line on stdout.
    ///
    /// Input keys: "v", "n" (required, [x,y,z]); "dv_dx" [1,0,0], "dv_dy" [0,1,0],
    /// "dn_dx", "dn_dy" [0,0,0] (present: the curvature stage runs), "bump":
    /// {"h":[..],"b":[b1,b2],"rough":[d1,d2,d3]}, "rotation" (row-major 3x3 rotation),
    /// "face_size" 512, "max_aniso" 16, "pixel_radius" 1.0. Output keys: face, uv, k
    /// ([a,b,c] of K), axes ([lambda1, lambda2]), major, probes, lod, flags, in face units.
    /// A bad line gets {"line":N,"error":"..."}; the exit status is 1 if any line failed.
    Eval {
        /// Number format of the core: f64, f32, f32fast, fx64, fx32 (the default fixed
        /// format), fx16 (the 16-bit format), or a replaced format's name for its successor
        /// (i32f32: fx64; i16f16, i8f24: fx32; i4f12, i1f15: fx16).
        #[arg(long, default_value = "f64", value_parser = Format::parse)]
        format: Option<Format>,
        /// Eigenvector table size (10, 16, 32, 64) or `exact`.
        #[arg(long, default_value = "10", value_parser = vocabulary(&TableMode::ALL, TableMode::name))]
        table: TableMode,
        /// Use the plain f64 reference instead of the core (exact eigenvectors).
        #[arg(long, conflicts_with_all = ["format", "table"])]
        reference: bool,
        /// Print every stage's values and raw bits instead (the stage vectors of `footprint
        /// vectors` for each line's fragment; a fixed format and a table size).
        #[arg(long, conflicts_with = "reference")]
        trace: bool,
    },
    /// Export test vectors for the RTL unit (hdl-tests/): one $readmemh file per stage the
    /// effect set enables plus the whole unit, and manifest.json.
    Vectors {
        /// The fragments of a scene's pixels (its own effect set).
        #[arg(long, conflicts_with_all = ["random", "effects"])]
        scene: Option<PathBuf>,
        /// Every this many pixels of the scene.
        #[arg(long, default_value_t = 1, requires = "scene")]
        stride: usize,
        /// This many random fragments, steered towards the guards, faces and table bins.
        #[arg(long)]
        random: Option<usize>,
        /// Seed of the random fragments.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Effect set of random and hard fragments: aperture, full, or curvature, bump and
        /// rotation joined by + (or commas), e.g. `curvature+bump`.
        #[arg(long, default_value = "full", value_parser = named::<EffectSet>)]
        effects: EffectSet,
        /// Add the hard cases of method.md section 3.
        #[arg(long)]
        hard: bool,
        /// Fixed-point format: fx32, fx16, fx64, or a replaced format's name for its
        /// successor (i16f16 and i8f24: fx32; i4f12 and i1f15: fx16; i32f32: fx64).
        #[arg(long, default_value = "fx32", value_parser = Format::parse)]
        format: Format,
        /// Eigenvector table size: 10, 16, 32, 64.
        #[arg(long, default_value = "10", value_parser = vocabulary(&TableMode::ALL[..4], TableMode::name))]
        table: TableMode,
        /// Fail unless every reachable flag, face and table bin has at least this many unit
        /// vectors (with --boundary, also every boundary rule a vector below, on and above).
        #[arg(long)]
        require_coverage: Option<usize>,
        /// Add directed vectors on every table split, face tie, power of two of the N rule,
        /// clamp and guard threshold, and one unit either side.
        #[arg(long)]
        boundary: bool,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
    /// Render one scene with every method and write images and a report.
    Render {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Methods besides the ground truth, comma-separated: point, gpu, reference, ellipse
        /// (the elliptical probe rule on the core's footprint), core.
        #[arg(long, value_delimiter = ',', value_parser = render::METHOD_NAMES)]
        method: Vec<String>,
        /// Core formats for `core`, comma-separated (default: fx32,fx16,f32; quick: fx32).
        #[arg(long, value_delimiter = ',', value_parser = Format::parse)]
        format: Vec<Format>,
        /// Eigenvector tables for `core`, comma-separated: 10, 16, 32, 64, exact.
        #[arg(long, value_delimiter = ',', value_parser = vocabulary(&TableMode::ALL, TableMode::name))]
        table: Vec<TableMode>,
        /// Ground-truth rays per pixel, a square (default 1024; quick 64).
        #[arg(long, value_parser = demo::square_spp)]
        spp: Option<u32>,
        /// Also write per-pixel maps of each footprint method as .npy arrays (row 0 at the
        /// top) with a JSON of their parameters, meanings and units.
        #[arg(long)]
        dump: bool,
        /// A small, fast run: a quarter of the resolution, 64 rays per pixel, one format.
        #[arg(long)]
        quick: bool,
        /// Tile mode (decision 60): Schilling's methods evaluate the footprint at every N-th
        /// pixel in x and y and interpolate K between; 1 evaluates every pixel.
        #[arg(long, value_name = "N", default_value_t = 1, value_parser = tile_size())]
        tile: u32,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
    /// What the tile mode costs: every built-in scene with Schilling's f64 reference and the
    /// core (fx32, table 10) tiled at 4, 8 and 16 pixels against per-pixel evaluation and the
    /// ground truth; writes tiles.md.
    Tiles {
        /// Ground-truth rays per pixel, a square.
        #[arg(long, default_value_t = 1024, value_parser = demo::square_spp)]
        spp: u32,
        /// A quarter of the resolution.
        #[arg(long)]
        quick: bool,
        /// Output folder.
        #[arg(long, default_value = "out/tiles")]
        out: PathBuf,
    },
    /// What accuracy costs: every format x table x effect set against the f64 reference on a
    /// fixed corpus, with instructions per fragment (callgrind); writes accuracy.csv,
    /// accuracy.md and pareto.svg.
    Accuracy {
        /// A small run (fewer fragments; costs for table 10 and fx32 only).
        #[arg(long)]
        quick: bool,
        /// Output folder.
        #[arg(long, default_value = "out/accuracy")]
        out: PathBuf,
    },
    /// (Internal) what `accuracy` measures under callgrind: converts the cost fragments, then
    /// evaluates the pipeline alone `count` times in `accuracy::measured`, the one function
    /// callgrind counts.
    #[command(hide = true)]
    Cost {
        /// Format.
        #[arg(value_parser = Format::parse)]
        format: Format,
        /// Table.
        #[arg(value_parser = vocabulary(&TableMode::ALL, TableMode::name))]
        table: TableMode,
        /// Effect set.
        #[arg(value_parser = named::<EffectSet>)]
        effects: EffectSet,
        /// Fragments to evaluate.
        count: usize,
    },
    /// Render every built-in scene (host-sim/scenes) and write images and report.md.
    Demo {
        /// Output folder.
        #[arg(long, default_value = "out/demo")]
        out: PathBuf,
        /// A small, fast run: a quarter of the resolution, 64 rays per pixel, one format.
        #[arg(long)]
        quick: bool,
        /// Also write the per-pixel maps as .npy arrays.
        #[arg(long)]
        dump: bool,
    },
}

/// Reads a name of a core vocabulary.
fn named<T: FromStr<Err = UnknownName>>(s: &str) -> Result<T, UnknownName> {
    s.parse()
}

/// The value parser of a closed core vocabulary: its names are clap's possible values.
fn vocabulary<T>(all: &'static [T], name: fn(T) -> &'static str) -> impl TypedValueParser<Value = T>
where
    T: Copy + FromStr<Err = UnknownName> + Send + Sync + 'static,
{
    PossibleValuesParser::new(all.iter().map(|&v| name(v))).try_map(|s| s.parse::<T>())
}

/// The value parser of `--tile`: a whole number of pixels from 1 to [`render::MAX_TILE`].
fn tile_size() -> clap::builder::RangedI64ValueParser<u32> {
    clap::value_parser!(u32).range(1..=i64::from(render::MAX_TILE))
}

fn fail(e: impl std::fmt::Display) -> ExitCode {
    eprintln!("footprint: {e}");
    ExitCode::from(1)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Eval { format, table, reference, trace } => {
            let format = format.unwrap_or(Format::F64);
            let engine = match (reference, trace, table) {
                (true, _, _) => Engine::Reference,
                (_, true, TableMode::Exact) => return fail("--trace follows the RTL: a table size, not exact"),
                (_, true, table) => Engine::Trace(format, table),
                _ => Engine::Core(format, table),
            };
            let stdin = std::io::stdin().lock();
            let stdout = std::io::stdout().lock();
            match eval::run(stdin, stdout, engine) {
                Ok(0) => ExitCode::SUCCESS,
                Ok(_) => ExitCode::from(1),
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("footprint eval: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Render { scene, method, format, table, spp, dump, quick, tile, out } => {
            let command = std::env::args().collect::<Vec<_>>().join(" ");
            let opts = demo::render_options(quick, method, format, table, spp, tile);
            match demo::run(&[scene], quick, &opts, &out, dump, &command) {
                Ok(()) => {
                    println!("wrote {}", out.join("report.md").display());
                    ExitCode::SUCCESS
                }
                Err(e) => fail(e),
            }
        }
        Command::Tiles { spp, quick, out } => {
            let command = std::env::args().collect::<Vec<_>>().join(" ");
            let result = world::builtin_scenes()
                .map_err(DemoError::from)
                .and_then(|paths| footprint_sim::experiment::tiles::run(&paths, quick, spp, &out, &command));
            match result {
                Ok(text) => {
                    println!("{text}");
                    println!("wrote {}", out.join("tiles.md").display());
                    ExitCode::SUCCESS
                }
                Err(e) => fail(e),
            }
        }
        Command::Accuracy { quick, out } => match footprint_sim::commands::accuracy::run(quick, &out) {
            Ok(md) => {
                println!("{md}");
                println!("wrote {}", out.join("accuracy.md").display());
                ExitCode::SUCCESS
            }
            Err(e) => fail(e),
        },
        Command::Cost { format, table, effects, count } => {
            footprint_sim::commands::accuracy::cost_loop(format, table, effects, count);
            ExitCode::SUCCESS
        }
        Command::Vectors {
            scene,
            stride,
            random,
            seed,
            effects,
            hard,
            format,
            table,
            require_coverage,
            boundary,
            out,
        } => {
            use footprint_sim::commands::vectors::{self, Options, Source};
            let source = match (scene, random) {
                (Some(path), _) => Source::Scene { path, stride },
                (None, Some(count)) => Source::Random { count, seed },
                (None, None) if hard || boundary => Source::HardOnly,
                (None, None) => return fail("vectors: give --scene, --random N, --hard or --boundary"),
            };
            let opts = Options { source, hard, format, table, effects, out, require_coverage, boundary };
            match vectors::run(&opts) {
                Ok(summary) => {
                    println!("{summary}");
                    ExitCode::SUCCESS
                }
                Err(e) => fail(e),
            }
        }
        Command::Demo { out, quick, dump } => {
            let command = std::env::args().collect::<Vec<_>>().join(" ");
            let opts = if quick {
                footprint_sim::experiment::study::Options::quick()
            } else {
                footprint_sim::experiment::study::Options::full()
            };
            let result = world::builtin_scenes()
                .map_err(DemoError::from)
                .and_then(|paths| demo::run(&paths, quick, &opts, &out, dump, &command));
            match result {
                Ok(()) => {
                    println!("wrote {}", out.join("report.md").display());
                    ExitCode::SUCCESS
                }
                Err(e) => fail(e),
            }
        }
    }
}
