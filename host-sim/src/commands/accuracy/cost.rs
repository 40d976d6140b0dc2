//! Instructions per fragment: the measured loop (`footprint cost`), its build, and callgrind.

use super::AccuracyError;
use crate::numeric::convert::{self, HostNum};
use crate::numeric::corpus;
use crate::numeric::formats::{Format, TableMode};
use crate::numeric::fragment::FragmentF64;
use footprint_core::mixed::{self, Eigenvectors, Num};
use footprint_core::{with_effects, EffectSet, Effects};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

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
const MEASURED: &str = "footprint_sim::commands::accuracy::cost::measured*";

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
    pub fn this() -> Result<Self, AccuracyError> {
        let exe = std::env::current_exe().map_err(|e| AccuracyError::measure("current_exe", e))?;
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
    pub fn measurement() -> Result<Self, AccuracyError> {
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
        let status = cmd.status().map_err(|e| AccuracyError::measure(Path::new(&cargo).display(), e))?;
        if !status.success() {
            return Err(AccuracyError::measure("the measurement build", format!("failed: {shown}")));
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
) -> Result<u64, AccuracyError> {
    let out = std::process::Command::new("valgrind")
        .args(["--tool=callgrind", &format!("--toggle-collect={MEASURED}")])
        .arg(format!("--callgrind-out-file={}", profile.display()))
        .arg(&build.exe)
        // A fixed-width count: the arguments' length moves the stack, and with it the
        // instruction count of memcpy on the pipeline's values (12 per fragment here).
        .args(["cost", format.name(), mode.name(), effects.name(), &format!("{count:09}")])
        .output()
        .map_err(|e| AccuracyError::measure("valgrind", e))?;
    let text = String::from_utf8_lossy(&out.stderr);
    let what =
        format!("callgrind of `{} cost {} {} {effects} {count}`", build.exe.display(), format.name(), mode.name());
    if !out.status.success() {
        return Err(AccuracyError::measure(what, format!("failed: {}", text.lines().last().unwrap_or(""))));
    }
    let n: u64 = text
        .lines()
        .find(|l| l.contains("Collected :"))
        .and_then(|l| l.rsplit(':').next()?.trim().parse().ok())
        .ok_or_else(|| AccuracyError::measure(&what, "no `Collected` line"))?;
    if n == 0 {
        return Err(AccuracyError::measure(what, format!("nothing collected inside {MEASURED}")));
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
) -> Result<Option<f64>, AccuracyError> {
    if !valgrind_present() {
        return Ok(None);
    }
    let (a, b) = (
        collected(build, format, mode, effects, 64, NULL.as_ref())?,
        collected(build, format, mode, effects, 320, NULL.as_ref())?,
    );
    let per = (b as f64 - a as f64) / 256.0;
    if (a as f64 - 64.0 * per).abs() > 200.0 {
        return Err(AccuracyError::measure(
            format_args!("{} {} {effects}", format.name(), mode.name()),
            format!(
                "{a} instructions for 64 fragments but {per:.0} per fragment differenced: the measured loop holds more than the pipeline"
            ),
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
) -> Result<Option<String>, AccuracyError> {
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
