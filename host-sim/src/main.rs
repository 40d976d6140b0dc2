//! The `footprint` command line: see `footprint --help`.

use clap::{Parser, Subcommand};
use footprint_sim::eval::{self, Engine};
use footprint_sim::formats::{Format, TableMode};
use std::process::ExitCode;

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
        /// Number format of the core.
        #[arg(long, value_enum, default_value = "f64")]
        format: Option<Format>,
        /// Eigenvector table size (10, 16, 32, 64) or `exact`.
        #[arg(long, default_value = "10", value_parser = TableMode::parse)]
        table: TableMode,
        /// Use the plain f64 reference instead of the core (exact eigenvectors).
        #[arg(long, conflicts_with_all = ["format", "table"])]
        reference: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Eval { format, table, reference } => {
            let engine = if reference { Engine::Reference } else { Engine::Core(format.unwrap_or(Format::F64), table) };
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
    }
}
