//! `cargo xtask RECIPE`: the project's one automation entry (`.cargo/config.toml` aliases
//! `cargo xtask` to this binary). Each recipe installs what its suite needs (tools.rs, the
//! only place that installs anything), then runs the suite's script. A tool that cannot be
//! installed skips the suite (`NAME: SKIPPED (reason)`), except under `CI=true`, where it
//! fails it.

mod mixed_costs;
mod tools;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

const HELP: &str = "\
cargo xtask RECIPE [ARGS]: the project's automation (xtask/src/main.rs)

Recipes (each installs the tools its suite needs first):
  test                     every suite CI runs, in order; ends `suites: N passed, M failed` (FUZZ_SECONDS: per fuzz target, default 30)
  hdl [--vectors DIR]      the RTL unit against the core's vectors: Verilator, iverilog, lint, yosys smoke (hdl-tests/run)
  firmware                 the core on Cortex-M4F and RV32IMAC under QEMU, bit-exact against the host; writes firmware/costs.md
  fuzz [SECONDS]           each fuzz target for SECONDS (default: FUZZ_SECONDS, else 30) (fuzz/run)
  nostd                    the no_std, panic-free and float-free proofs with their negative controls (nostd-proof/check)
  costs                    the full cost run: accuracy study, criterion benches, firmware, merged into README (scripts/merge-costs)
  mixed-costs [FORMAT...]  x86 instructions per fragment per effect set (callgrind, fat LTO) as a Markdown table
  intmath-costs            instructions per call of the core's intmath on both targets and x86 (firmware/intmath-costs)
  area [ARGS...]           yosys area per stage and format -> hdl-tests/area.md and README (hdl-tests/area ARGS)
  pnr [ARGS...]            fp_pipe placed and routed on ECP5 (pinned yowasp tools), 7-series paths -> hdl-tests/area.md (hdl-tests/pnr ARGS); not for CI
  install [TOOL...|--list] installs the tools (default: all; a recipe's name stands for its tools)
  soak [--factor N] [--fuzz-seconds S]  the workspace tests with N x every proptest's cases (default 10), then each fuzz target for S s (default 600); not for CI

A tool that cannot be installed skips its suite (`NAME: SKIPPED (reason)`); under CI=true it fails it.
";

/// Rust targets, for nostd and firmware.
const TARGETS: [&str; 2] = ["thumbv7em-none-eabihf", "riscv32imac-unknown-none-elf"];
const NOSTD_TOOLS: &[&str] = &[TARGETS[0], TARGETS[1], "binutils"];
const FIRMWARE_TOOLS: &[&str] =
    &[TARGETS[0], TARGETS[1], "llvm-tools", "qemu-system-arm", "qemu-system-riscv32", "python3"];
const HDL_TOOLS: &[&str] = &["iverilog", "verilator", "yosys", "python3"];
const FUZZ_TOOLS: &[&str] = &["cargo-fuzz"];
const COST_TOOLS: &[&str] =
    &["valgrind", TARGETS[0], TARGETS[1], "llvm-tools", "qemu-system-arm", "qemu-system-riscv32", "python3"];
const AREA_TOOLS: &[&str] = &["yosys", "python3"];
const PNR_TOOLS: &[&str] = &["yosys", "python3", "yowasp"];

/// The tools of a recipe, for `cargo xtask install RECIPE`.
fn recipe_tools(recipe: &str) -> Option<Vec<&'static str>> {
    let tools: &[&[&str]] = match recipe {
        "test" => &[&["valgrind"], NOSTD_TOOLS, FUZZ_TOOLS, HDL_TOOLS, FIRMWARE_TOOLS],
        "hdl" => &[HDL_TOOLS],
        "firmware" => &[FIRMWARE_TOOLS],
        "fuzz" | "soak" => &[FUZZ_TOOLS],
        "nostd" => &[NOSTD_TOOLS],
        "costs" | "intmath-costs" => &[COST_TOOLS],
        "mixed-costs" => &[&["valgrind"]],
        "area" => &[AREA_TOOLS],
        "pnr" => &[PNR_TOOLS],
        _ => return None,
    };
    Some(tools::in_order(&tools.concat()))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((recipe, rest)) = args.split_first() else {
        print!("{HELP}");
        return ExitCode::FAILURE;
    };
    let mut run = Runner::default();
    let rest: Vec<&str> = rest.iter().map(String::as_str).collect();
    let result = match recipe.as_str() {
        "-h" | "--help" | "help" => {
            print!("{HELP}");
            return ExitCode::SUCCESS;
        }
        "install" => return install(&rest),
        "test" => no_args(&rest).map(|()| test(&mut run)),
        "hdl" => {
            run.suite("hdl", HDL_TOOLS, hdl(&rest));
            Ok(())
        }
        "firmware" => no_args(&rest).map(|()| run.suite("firmware", FIRMWARE_TOOLS, firmware())),
        "fuzz" => fuzz_seconds(&rest).map(|s| run.suite("fuzz", FUZZ_TOOLS, fuzz(&s))),
        "nostd" => no_args(&rest).map(|()| run.suite("nostd-proof", NOSTD_TOOLS, nostd())),
        "costs" => no_args(&rest).map(|()| costs(&mut run)),
        "mixed-costs" => {
            run.quiet = true;
            run.step("mixed-costs", &["valgrind"], "mixed-costs", || mixed_costs::run(&root(), &rest));
            Ok(())
        }
        "intmath-costs" => no_args(&rest).map(|()| {
            run.suite("intmath-costs", COST_TOOLS, script("bash", &["firmware/intmath-costs"]).fixed_target())
        }),
        "area" => {
            run.suite("area", AREA_TOOLS, script("hdl-tests/area", &rest));
            Ok(())
        }
        "pnr" => {
            run.suite("pnr", PNR_TOOLS, script("hdl-tests/pnr", &rest));
            Ok(())
        }
        "soak" => soak(&mut run, &rest),
        other => Err(format!("unknown recipe `{other}` (cargo xtask --help lists them)")),
    };
    if let Err(e) = result {
        eprintln!("xtask: {e}");
        return ExitCode::from(2);
    }
    if run.failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn no_args(rest: &[&str]) -> Result<(), String> {
    match rest.first() {
        None => Ok(()),
        Some(a) => Err(format!("unexpected argument `{a}`")),
    }
}

/// The workspace root (this crate's parent folder).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask lives in the workspace").to_path_buf()
}

/// The workspace's target folder (CARGO_TARGET_DIR, relative to the current folder as cargo
/// takes it, else target/ at the root).
fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => std::env::current_dir().unwrap_or_default().join(d),
        _ => root().join("target"),
    }
}

/// Whether this is a CI run (`CI=true`): a suite that cannot install its tools fails.
fn ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true")
}

/// Suites run, counted.
#[derive(Default)]
struct Runner {
    passed: u32,
    failed: u32,
    skipped: u32,
    start: Option<Instant>,
    /// Whether the suite lines go to stderr (a recipe whose stdout is a table).
    quiet: bool,
}

/// A suite's command, run from the workspace root.
struct Script(Command);

fn script(program: &str, args: &[&str]) -> Script {
    let mut cmd = Command::new(program);
    cmd.args(args).current_dir(root());
    Script(cmd)
}

impl Script {
    /// For a command whose builds are read at fixed paths under a target/ folder: the
    /// scripts of the folders with their own workspace (nostd-proof, fuzz, firmware) under
    /// theirs, hdl-tests/run and scripts/merge-costs under the root's. A CARGO_TARGET_DIR
    /// (one elsewhere) would move those builds away from where they are read.
    fn fixed_target(mut self) -> Self {
        self.0.env_remove("CARGO_TARGET_DIR");
        self
    }

    fn env(mut self, key: &str, value: impl AsRef<std::ffi::OsStr>) -> Self {
        self.0.env(key, value);
        self
    }

    fn shown(&self) -> String {
        let mut s = self.0.get_program().to_string_lossy().into_owned();
        for a in self.0.get_args() {
            s.push(' ');
            s.push_str(&a.to_string_lossy());
        }
        s
    }
}

impl Runner {
    /// Installs `tools` if missing, then runs `script` as suite `name`.
    fn suite(&mut self, name: &str, tools: &[&str], mut script: Script) {
        let shown = script.shown();
        self.step(name, tools, &shown, || match script.0.status() {
            Ok(s) if s.success() => Ok(()),
            Ok(s) => Err(format!("{shown}: {s}")),
            Err(e) => Err(format!("{shown}: {e}")),
        });
    }

    /// Installs `tools` if missing, then runs `body` as suite `name`, counting the outcome.
    fn step(&mut self, name: &str, tools: &[&str], shown: &str, body: impl FnOnce() -> Result<(), String>) {
        self.start.get_or_insert_with(Instant::now);
        self.say(&format!("== {name}: {shown}"));
        let t = Instant::now();
        if let Err(reason) = tools::ensure(tools, &target_dir().join("xtask")) {
            if ci() {
                self.say(&format!("{name}: FAIL ({reason}; CI=true: cannot skip)"));
                self.say(&format!("== {name} FAILED"));
                self.failed += 1;
            } else {
                self.say(&format!("{name}: SKIPPED ({reason})"));
                self.skipped += 1;
            }
            return;
        }
        match body() {
            Ok(()) => {
                self.say(&format!("== {name}: passed in {} s", t.elapsed().as_secs()));
                self.passed += 1;
            }
            Err(e) => {
                self.say(&format!("{name}: {e}"));
                self.say(&format!("== {name} FAILED (after {} s)", t.elapsed().as_secs()));
                self.failed += 1;
            }
        }
    }

    fn say(&self, line: &str) {
        if self.quiet {
            eprintln!("{line}");
        } else {
            println!("{line}");
        }
    }

    /// The summary of a run of several suites: `suites: N passed, M failed`, then `, K
    /// skipped` when any was.
    fn summary(&self) {
        let secs = self.start.map_or(0, |s| s.elapsed().as_secs());
        println!("== took {} min {} s", secs / 60, secs % 60);
        let skipped = if self.skipped > 0 { format!(", {} skipped", self.skipped) } else { String::new() };
        println!("suites: {} passed, {} failed{skipped}", self.passed, self.failed);
    }
}

fn workspace_tests() -> Script {
    script("cargo", &["test", "--workspace", "--locked"])
}

fn nostd() -> Script {
    script("bash", &["nostd-proof/check"]).fixed_target()
}

fn fuzz(seconds: &str) -> Script {
    script("bash", &["fuzz/run", seconds]).fixed_target()
}

fn hdl(args: &[&str]) -> Script {
    script("hdl-tests/run", args).fixed_target()
}

fn firmware() -> Script {
    script("bash", &["firmware/run"]).fixed_target()
}

/// `fuzz [SECONDS]`: the argument, else FUZZ_SECONDS, else 30.
fn fuzz_seconds(rest: &[&str]) -> Result<String, String> {
    let s = match rest {
        [] => std::env::var("FUZZ_SECONDS").unwrap_or_else(|_| "30".into()),
        [s] => s.to_string(),
        [_, a, ..] => return Err(format!("unexpected argument `{a}`")),
    };
    s.parse::<u32>().map_err(|_| format!("fuzz: SECONDS must be a whole number, not `{s}`"))?;
    Ok(s)
}

/// Every suite CI runs (.ci/run calls this through `bash scripts/test`).
fn test(run: &mut Runner) {
    run.suite("workspace", &[], workspace_tests());
    // The test build leaves the binary in target/debug: the main job, at the quick size.
    let footprint = target_dir().join("debug/footprint");
    let footprint = footprint.to_string_lossy();
    let out = |name: &str| target_dir().join(name).to_string_lossy().into_owned();
    run.suite("demo", &[], script(&footprint, &["demo", "--quick", "--out", &out("ci-demo")]));
    // valgrind: the quick study counts instructions only where it runs.
    run.suite("accuracy", &["valgrind"], script(&footprint, &["accuracy", "--quick", "--out", &out("ci-accuracy")]));
    run.suite("nostd-proof", NOSTD_TOOLS, nostd());
    let seconds = fuzz_seconds(&[]).unwrap_or_else(|e| {
        eprintln!("xtask: FUZZ_SECONDS: {e}; 30 s");
        "30".into()
    });
    run.suite("fuzz", FUZZ_TOOLS, fuzz(&seconds));
    run.suite("hdl", HDL_TOOLS, hdl(&[]));
    run.suite("firmware", FIRMWARE_TOOLS, firmware());
    run.summary();
}

/// The full cost run README's cost table comes from; stops at the first failed step.
fn costs(run: &mut Runner) {
    let words = |line: &'static str| line.split(' ').collect::<Vec<_>>();
    let study = words("run --release --locked -p footprint-sim --bin footprint -- accuracy --out out/accuracy");
    let bench = script("cargo", &words("bench --locked -p footprint-sim --bench pipeline"))
        .env("CARGO_PROFILE_BENCH_LTO", "fat")
        .env("CARGO_PROFILE_BENCH_CODEGEN_UNITS", "1")
        .fixed_target();
    let steps = [
        ("accuracy", script("cargo", &study)),
        ("criterion", bench),
        ("firmware", firmware()),
        ("merge-costs", script("python3", &["scripts/merge-costs"])),
    ];
    for (name, step) in steps {
        run.suite(name, COST_TOOLS, step);
        if run.failed + run.skipped > 0 {
            break;
        }
    }
    run.summary();
}

/// `soak [--factor N] [--fuzz-seconds S]`: the workspace tests with every proptest's case
/// count multiplied by N (FOOTPRINT_SOAK_FACTOR, read by core/tests/common/soak.rs, which
/// tests/support.rs's `config` and core/tests/intmath.rs include; PROPTEST_CASES for any test
/// on proptest's default config), then each fuzz target for S seconds.
fn soak(run: &mut Runner, rest: &[&str]) -> Result<(), String> {
    let (mut factor, mut seconds) = (10u32, 600u32);
    let mut args = rest.iter();
    while let Some(a) = args.next() {
        let slot = match *a {
            "--factor" => &mut factor,
            "--fuzz-seconds" => &mut seconds,
            _ => return Err(format!("soak: unexpected argument `{a}`")),
        };
        let v = args.next().ok_or_else(|| format!("soak: {a} needs a value"))?;
        *slot = v
            .parse()
            .ok()
            .filter(|v| *v > 0)
            .ok_or_else(|| format!("soak: {a} takes a positive whole number, not `{v}`"))?;
    }
    println!("soak: {factor} x every proptest's cases, then {seconds} s per fuzz target");
    let tests = workspace_tests()
        .env("FOOTPRINT_SOAK_FACTOR", factor.to_string())
        .env("PROPTEST_CASES", (256 * factor).to_string());
    run.suite("workspace", &[], tests);
    run.suite("fuzz", FUZZ_TOOLS, fuzz(&seconds.to_string()));
    run.summary();
    Ok(())
}

/// `install [TOOL...|--list]`.
fn install(rest: &[&str]) -> ExitCode {
    if rest == ["--list"] {
        for t in tools::TOOLS {
            println!("{:<30} {:<8} {}", t.name, if t.present() { "present" } else { "missing" }, t.origin());
        }
        return ExitCode::SUCCESS;
    }
    let mut names: Vec<&str> = Vec::new();
    if rest.is_empty() {
        names.extend(tools::TOOLS.iter().map(|t| t.name));
    }
    for a in rest {
        match (tools::tool(a), recipe_tools(a)) {
            (Some(t), _) => names.push(t.name),
            (None, Some(ts)) => names.extend(ts),
            (None, None) => {
                eprintln!("xtask: unknown tool or recipe `{a}` (cargo xtask install --list lists the tools)");
                return ExitCode::from(2);
            }
        }
    }
    match tools::ensure(&tools::in_order(&names), &target_dir().join("xtask")) {
        Ok(()) => {
            println!("install: present: {}", names.join(" "));
            ExitCode::SUCCESS
        }
        Err(e) => {
            println!("install: FAIL ({e})");
            ExitCode::FAILURE
        }
    }
}
