//! `cargo xtask mixed-costs [FORMAT...]` (was scripts/mixed-costs): x86 instructions per
//! fragment of the mixed pipeline (decision 39), the way `footprint accuracy` measures them:
//! the pipeline alone on 64 converted fragments (`footprint cost`, callgrind counting only
//! `accuracy::measured*`), 320 calls minus 64 calls over 256; release with fat LTO and one
//! codegen unit, in target/measure as the full study builds it. Prints a Markdown table.

use std::path::Path;
use std::process::{Command, Stdio};

const FORMATS: [&str; 5] = ["fx32", "fx16", "fx64", "f32", "f64"];

/// Builds the measurement binary and prints the table for `formats` (default: every format).
pub fn run(root: &Path, formats: &[&str]) -> Result<(), String> {
    let formats = if formats.is_empty() { &FORMATS[..] } else { formats };
    let target = root.join("target/measure");
    let status = Command::new("cargo")
        .args(["build", "-q", "--locked", "--release", "-p", "footprint-sim", "--bin", "footprint", "--target-dir"])
        .arg(&target)
        .current_dir(root)
        .env("CARGO_PROFILE_RELEASE_LTO", "fat")
        .env("CARGO_PROFILE_RELEASE_CODEGEN_UNITS", "1")
        .status()
        .map_err(|e| format!("cargo: {e}"))?;
    if !status.success() {
        return Err(format!("the measurement build failed ({status})"));
    }
    let exe = target.join("release/footprint");
    let profile = std::env::temp_dir().join(format!("xtask-mixed-costs-{}.cg", std::process::id()));
    let result = table(&exe, &profile, formats);
    let _ = std::fs::remove_file(&profile);
    result
}

fn table(exe: &Path, profile: &Path, formats: &[&str]) -> Result<(), String> {
    println!("| format | aperture | + curvature | + bump | + rotation (all) | all, exact eigenvectors |");
    println!("|---|---:|---:|---:|---:|---:|");
    for f in formats {
        let mut row = format!("| {f}");
        for e in ["aperture", "+curvature", "+bump", "+rotation"] {
            row += &format!(" | {}", per_fragment(exe, profile, &[f, "10", e])?);
        }
        println!("{row} | {} |", per_fragment(exe, profile, &[f, "exact", "+rotation"])?);
    }
    Ok(())
}

/// (instructions at 320 calls - at 64) / 256, truncated as the shell's arithmetic did.
fn per_fragment(exe: &Path, profile: &Path, args: &[&str]) -> Result<i64, String> {
    Ok((count(exe, profile, args, 320)? - count(exe, profile, args, 64)?) / 256)
}

/// Callgrind's total inside `accuracy::cost::measured*` for `footprint cost ARGS CALLS`.
fn count(exe: &Path, profile: &Path, args: &[&str], calls: u32) -> Result<i64, String> {
    let shown = format!("footprint cost {} {calls}", args.join(" "));
    let status = Command::new("valgrind")
        .arg("--tool=callgrind")
        .arg(format!("--callgrind-out-file={}", profile.display()))
        // The measured loop's path: `MEASURED` in host-sim/src/commands/accuracy/cost.rs.
        .arg("--toggle-collect=footprint_sim::commands::accuracy::cost::measured*")
        .arg(exe)
        .arg("cost")
        .args(args)
        .arg(calls.to_string())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .map_err(|e| format!("valgrind: {e}"))?;
    if !status.success() {
        return Err(format!("callgrind of {shown}: {status}"));
    }
    let text = std::fs::read_to_string(profile).map_err(|e| format!("{}: {e}", profile.display()))?;
    text.lines()
        .find_map(|l| l.strip_prefix("summary:").or_else(|| l.strip_prefix("totals:")))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .ok_or_else(|| format!("callgrind of {shown}: no summary or totals line"))
}
