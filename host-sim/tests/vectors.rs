//! `footprint vectors` and `eval --trace`: the files follow hdl-tests/INTERFACE.md, the
//! generated Verilog headers, benches and set top agree with the manifest's field lists (the
//! one field table writes them all), hand-computed values, the effect set decides the stages,
//! bad flags are errors that write nothing.

use footprint_core::StageKind;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("vectors").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `footprint vectors ARGS --out DIR`; returns the exit code, stderr and DIR.
fn vectors(name: &str, args: &[&str]) -> (i32, String, PathBuf) {
    let out = scratch(name).join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_footprint"))
        .arg("vectors")
        .args(args)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    (o.status.code().unwrap_or(-1), String::from_utf8_lossy(&o.stderr).into_owned(), out)
}

fn manifest(out: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap()
}

#[test]
fn files_follow_the_interface() {
    let (code, err, out) = vectors("interface", &["--random", "300", "--seed", "3", "--hard"]);
    assert_eq!(code, 0, "{err}");
    let m = manifest(&out);
    assert_eq!(m["format"], "fx32", "the default fixed format");
    assert_eq!(m["word_bits"], 32);
    assert_eq!(m["mantissa_frac"], 30);
    let files = m["files"].as_array().unwrap();
    let stages: Vec<&str> = files.iter().map(|f| f["stage"].as_str().unwrap()).collect();
    // The core's vocabulary, as the manifest passes it on to the scripts.
    let vocabulary: Vec<&str> = StageKind::ALL.iter().map(|s| s.name()).collect();
    assert_eq!(m["stages"], serde_json::json!(vocabulary));
    assert_eq!(m["unit"], "unit");
    // Without rotation `project` takes the derivatives to the face; with it `jacobian` and
    // `transform` do.
    let mut all: Vec<&str> = vocabulary.into_iter().filter(|s| *s != "project").chain(["unit"]).collect();
    all.sort();
    assert_eq!(stages, all, "the full effect set has every stage");
    for f in files {
        let stage = f["stage"].as_str().unwrap();
        let fields = f["fields"].as_array().unwrap();
        assert_eq!(fields.len() as u64, f["fields_per_vector"].as_u64().unwrap(), "{stage}");
        let names: Vec<&str> = fields.iter().map(|x| x["name"].as_str().unwrap()).collect();
        let unique: std::collections::BTreeSet<&str> = names.iter().copied().collect();
        assert_eq!(unique.len(), names.len(), "{stage}: field names are unique");
        let inputs = fields.iter().take_while(|x| x["direction"] == "input").count();
        assert!(
            inputs > 0 && fields[inputs..].iter().all(|x| x["direction"] == "output"),
            "{stage}: inputs, then outputs"
        );
        let widths: Vec<usize> =
            f["fields"].as_array().unwrap().iter().map(|x| x["width"].as_u64().unwrap() as usize).collect();
        let text = std::fs::read_to_string(out.join(f["file"].as_str().unwrap())).unwrap();
        assert!(text.ends_with('\n'), "{stage}: a trailing newline (Verilator drops a last word without one)");
        let lines: Vec<&str> = text.lines().filter(|l| !l.starts_with("//")).collect();
        assert_eq!(lines.len() as u64, f["vectors"].as_u64().unwrap(), "{stage}");
        for line in &lines {
            let w: Vec<&str> = line.split(' ').collect();
            assert_eq!(w.len(), widths.len(), "{stage}: {line}");
            for (word, width) in w.iter().zip(&widths) {
                assert_eq!(word.len(), width.div_ceil(4), "{stage}: {line}");
                assert!(word.chars().all(|c| c.is_ascii_hexdigit() && !c.is_ascii_uppercase()), "{stage}: {line}");
            }
        }
    }
    // Each reflect vector gives one unit vector's worth of derivatives: 2 per fragment.
    let count = |s: &str| files.iter().find(|f| f["stage"] == s).unwrap()["vectors"].as_u64().unwrap();
    assert_eq!(count("derivative"), 2 * count("reflect") - 2 * degenerate_reflections(&out));
    // With rotation only the centre ray is rotated; P = J0 A takes the four derivatives.
    assert_eq!(count("rotate"), count("face"));
    assert_eq!(count("jacobian"), count("face"));
    assert_eq!(count("transform"), 4 * count("face"));
}

/// Reflect vectors whose ray is zero (ray.m0-2): no derivative follows them.
fn degenerate_reflections(out: &Path) -> u64 {
    let m = manifest(out);
    let reflect = m["files"].as_array().unwrap().iter().find(|f| f["stage"] == "reflect").unwrap();
    let ray: Vec<usize> = ["ray.m0", "ray.m1", "ray.m2"]
        .iter()
        .map(|n| reflect["fields"].as_array().unwrap().iter().position(|x| x["name"] == *n).unwrap())
        .collect();
    let text = std::fs::read_to_string(out.join("reflect.hex")).unwrap();
    text.lines()
        .filter(|l| !l.starts_with("//"))
        .filter(|l| {
            let w: Vec<&str> = l.split(' ').collect();
            ray.iter().all(|k| u64::from_str_radix(w[*k], 16).unwrap() == 0)
        })
        .count() as u64
}

/// The header's name of a field (`ray.m0`: `RAY_M0`).
fn ident(name: &str) -> String {
    name.to_uppercase().replace('.', "_")
}

/// The generated Verilog of a set against its manifest: each header gives every field's index
/// and width and the field count; each bench includes its header, instantiates its module with
/// the manifest's parameters and connects every port by name, drives every input field and
/// checks every output field once; the set's top runs every bench with the file's parameters
/// and vector count. Returns each file's header and bench text.
fn check_verilog(out: &Path) -> std::collections::BTreeMap<String, (String, String)> {
    let m = manifest(out);
    let word_bits = m["word_bits"].as_u64().unwrap();
    let read = |name: &str| std::fs::read_to_string(out.join(name)).unwrap();
    let top = read(m["set_bench"].as_str().unwrap());
    let mut texts = std::collections::BTreeMap::new();
    for f in m["files"].as_array().unwrap() {
        let stage = f["stage"].as_str().unwrap();
        let fields = f["fields"].as_array().unwrap();
        let (header, bench) = (read(f["header"].as_str().unwrap()), read(f["bench"].as_str().unwrap()));
        assert_eq!(f["header"], format!("fields_{stage}.vh"));
        assert_eq!(f["module"], format!("fp_{stage}"));
        // Header: `localparam integer F_<X> = k, W_<X> = w;` per field, in order, and NF.
        assert!(header.contains(&format!("localparam integer NF = {};", fields.len())), "{stage}");
        let decls: Vec<(String, usize, String)> = header
            .lines()
            .filter_map(|l| l.strip_prefix("localparam integer F_"))
            .map(|l| {
                let decl = l.split(';').next().unwrap();
                let (f_part, w_part) = decl.split_once(", W_").unwrap();
                let (id, k) = f_part.split_once(" = ").unwrap();
                let (wid, w) = w_part.split_once(" = ").unwrap();
                assert_eq!(id, wid, "{stage}: {l}");
                (id.to_string(), k.parse().unwrap(), w.to_string())
            })
            .collect();
        assert_eq!(decls.len(), fields.len(), "{stage}: one index per field");
        for (k, (x, (id, index, width))) in fields.iter().zip(&decls).enumerate() {
            let name = x["name"].as_str().unwrap();
            assert_eq!((id.as_str(), *index), (ident(name).as_str(), k), "{stage}: {name}");
            let word = !x["frac_bits"].is_null() && x["width"] == word_bits;
            let want = if word { "WB".to_string() } else { x["width"].to_string() };
            assert_eq!(*width, want, "{stage}: {name}");
            // Bench: an input is driven from its field, an output field checked once.
            let used = if x["direction"] == "input" {
                bench.matches(&format!("(F_{id})")).count()
            } else {
                bench.matches(&format!("check(\"{name}\", F_{id}, ")).count()
            };
            assert_eq!(used, 1, "{stage}: {name} in its bench");
        }
        assert!(bench.contains(&format!("module tb_{stage};")), "{stage}");
        assert!(bench.contains(&format!("`include \"fields_{stage}.vh\"")), "{stage}");
        let ports: std::collections::BTreeSet<&str> = fields.iter().map(|x| x["port"].as_str().unwrap()).collect();
        for port in &ports {
            assert!(bench.contains(&format!("        .{port}(")), "{stage}: port {port} connected by name");
        }
        let params = f["parameters"].as_object().unwrap();
        let module: Vec<String> = params.keys().filter(|k| *k != "LATENCY").map(|k| format!(".{k}({k})")).collect();
        assert!(bench.contains(&format!("fp_{stage} #({}) dut (", module.join(", "))), "{stage}");
        // The set's top: this file's bench with the set's parameters and the vector count.
        let values: Vec<String> = params.iter().map(|(k, v)| format!(".{k}({v})")).collect();
        let instance = format!(
            "tb_{stage} #({}, .NVEC({}), .VECTORS(\"{}\"), .STANDALONE(0)) t_{stage} ();",
            values.join(", "),
            f["vectors"],
            f["file"].as_str().unwrap()
        );
        assert!(top.contains(&instance), "{stage}: {instance}");
        texts.insert(stage.to_string(), (header, bench));
    }
    // fp_pipe's stall bench: the unit's vectors and ports behind the handshake.
    let pipe = &m["pipe"];
    let (unit_bench, pipe_bench) = (&texts["unit"].1, read(pipe["bench"].as_str().unwrap()));
    assert_eq!(
        (&pipe["module"], &pipe["file"], &pipe["header"]),
        (&"fp_pipe".into(), &"unit.hex".into(), &"fields_unit.vh".into())
    );
    assert_eq!(pipe["parameters"]["LATENCY"], m["pipe_latency_cycles"]);
    for port in ["rst", "in_valid", "in_ready", "out_valid", "out_ready"] {
        assert!(pipe_bench.contains(&format!("        .{port}({port})")), "pipe: {port}");
    }
    for line in unit_bench.lines().filter(|l| l.trim_start().starts_with("check(") || l.contains(" = w(")) {
        assert!(pipe_bench.contains(line.trim()), "pipe: {line}");
    }
    let unit = m["files"].as_array().unwrap().iter().find(|f| f["stage"] == "unit").unwrap();
    assert!(top.contains(&format!(".NVEC({}), .VECTORS(\"unit.hex\"), .STANDALONE(0)) t_pipe ();", unit["vectors"])));
    assert_eq!(top.matches(".STANDALONE(0)").count(), texts.len() + 1, "every file once, and the pipe");
    texts
}

/// The headers and benches follow the manifest in every format and effect set, and are the
/// same text in each (the parameters differ, given by the set's top): one bench per file
/// reads every set.
#[test]
fn verilog_follows_the_manifest() {
    let (code, err, full) = vectors("verilog-full", &["--random", "40", "--seed", "3", "--hard"]);
    assert_eq!(code, 0, "{err}");
    let args = ["--random", "40", "--effects", "aperture", "--format", "fx16", "--table", "16"];
    let (code, err, small) = vectors("verilog-small", &args);
    assert_eq!(code, 0, "{err}");
    let (a, b) = (check_verilog(&full), check_verilog(&small));
    assert!(b.contains_key("project"), "the set without rotation has project");
    for (stage, text) in &b {
        if let Some(other) = a.get(stage) {
            assert_eq!(text, other, "{stage}: the same header and bench in both sets");
        }
    }
    let p = manifest(&small)["files"].as_array().unwrap().iter().find(|f| f["stage"] == "unit").unwrap().clone();
    assert_eq!(
        p["parameters"],
        serde_json::json!({"WB": 16, "CURVATURE": 0, "BUMP": 0, "ROTATION": 0, "T": 16, "LATENCY": 1})
    );
}

#[test]
fn the_effect_set_decides_the_stages() {
    let (code, err, out) = vectors("aperture", &["--random", "50", "--effects", "aperture"]);
    assert_eq!(code, 0, "{err}");
    let m = manifest(&out);
    let stages: Vec<&str> = m["files"].as_array().unwrap().iter().map(|f| f["stage"].as_str().unwrap()).collect();
    let want = ["assembly", "derivative", "eigen", "face", "factor", "project", "reflect", "unit"];
    assert_eq!(stages, want);
    assert_eq!(m["effects"], serde_json::json!(["aperture"]));
    // A scene brings its own set: the flat mirror is aperture only, the water has bump.
    let (code, err, out) = vectors("scene", &["--scene", "scenes/water.toml", "--stride", "97"]);
    assert_eq!(code, 0, "{err}");
    let m = manifest(&out);
    assert_eq!(m["effects"], serde_json::json!(["aperture", "bump"]));
    assert!(m["source"]["scene"].as_str().unwrap().ends_with("water.toml"));
    assert!(m["fragments"].as_u64().unwrap() > 10);
}

#[test]
fn coverage_is_counted_and_required() {
    let (code, err, out) =
        vectors("coverage", &["--random", "2000", "--seed", "7", "--hard", "--require-coverage", "10"]);
    assert_eq!(code, 0, "{err}");
    let unit = manifest(&out)["files"].as_array().unwrap().iter().find(|f| f["stage"] == "unit").unwrap().clone();
    for flag in ["saturated", "degenerate", "backfacing", "frame_fallback", "face_tie", "isotropic"] {
        assert!(unit["flags"][flag].as_u64().unwrap() >= 10, "{flag}");
    }
    assert_eq!(unit["table_bins"].as_array().unwrap().len(), 10);
    // Asking for more than the vectors hold fails, names the gaps and writes nothing.
    let (code, err, out) = vectors("too-little", &["--random", "100", "--require-coverage", "50"]);
    assert_eq!(code, 1);
    assert!(err.contains("coverage below 50") && err.contains("face_tie"), "{err}");
    assert!(!out.exists());
}

/// `--boundary`: every split of every table size, every face tie, every power of two of the
/// N rule and every clamp, on the boundary and one unit either side, counted per rule; and
/// one point checked by hand.
#[test]
fn boundary_vectors_lie_on_every_split_tie_and_clamp() {
    for (format, table) in [("fx16", 10), ("fx32", 16), ("fx32", 64), ("fx64", 32)] {
        let t = table.to_string();
        let (code, err, out) =
            vectors(&format!("boundary-{format}-{t}"), &["--boundary", "--format", format, "--table", &t]);
        assert_eq!(code, 0, "{err}");
        let m = manifest(&out);
        let rules = |stage: &str| {
            m["files"].as_array().unwrap().iter().find(|f| f["stage"] == stage).unwrap()["boundary"].clone()
        };
        let sides = |v: &Value| ["below", "on", "above"].map(|s| v[s].as_u64().unwrap());
        let eigen = rules("eigen");
        for k in 0..table - 1 {
            assert_eq!(sides(&eigen[format!("eigen split {k}")]), [4, 4, 4], "{format} T {table} split {k}");
        }
        assert!(eigen[format!("eigen split {}", table - 1)].is_null());
        for tie in ["x=y", "y=z", "x=z"] {
            assert_eq!(sides(&rules("face")[format!("face tie {tie}")]), [8, 8, 8]);
            assert_eq!(sides(&rules("unit")[format!("face tie {tie}")]), [8, 8, 8]);
        }
        let assembly = rules("assembly");
        assert_eq!(sides(&assembly["assembly N 2^0"]), [0, 1, 1]);
        for k in 1..=16 {
            assert_eq!(sides(&assembly[format!("assembly N 2^{k}")]), [1, 1, 1], "N 2^{k}");
        }
        for a in 0..=15 {
            assert_eq!(sides(&assembly[format!("assembly aniso clamp {a}")]), [1, 1, 1], "aniso {a}");
        }
        assert_eq!(sides(&rules("frame")["frame fallback"]), [2, 0, 2]);
    }
    // By hand: T = 10's split 4 lies at 2g = 45 degrees, where sin = cos, so (D, B) = (1, 1)
    // scaled to 2^30 - 2: F's rows u = (B, 1 - D) = (0x3ffffffe, 0xc0000003) and v = (D + 1,
    // B) = (0x3fffffff, 0x3ffffffe). On the split the count stays 4: r1 is table entry 4,
    // theta = 4 * 90/18 = 20 degrees, (sin, cos) 20 degrees at 30 fraction bits.
    let (code, err, out) = vectors("boundary-hand", &["--boundary", "--effects", "aperture"]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(out.join("eigen.hex")).unwrap();
    let on = text
        .lines()
        .find(|l| l.starts_with("3ffffffe c0000003 00000000 00000000 3fffffff 3ffffffe 00000000 00000000 00000000 "))
        .expect("split 4 point");
    let round = |x: f64| format!("{:08x}", (x * 2f64.powi(30)).round() as i64);
    let (sin, cos) = (round(20f64.to_radians().sin()), round(20f64.to_radians().cos()));
    assert!(on.ends_with(&format!(" {sin} {cos} 000")), "{on}: major ({sin}, {cos})");
}

/// The replaced formats' names export their successors (decision 42).
#[test]
fn todays_names_are_aliases_of_their_successors() {
    for (old, new) in [("i1f15", "fx16"), ("i4f12", "fx16"), ("i8f24", "fx32"), ("i16f16", "fx32"), ("i32f32", "fx64")]
    {
        let (code, err, a) = vectors(&format!("alias-{old}"), &["--random", "40", "--format", old]);
        assert_eq!(code, 0, "{err}");
        let (code, err, b) = vectors(&format!("alias-{new}-{old}"), &["--random", "40", "--format", new]);
        assert_eq!(code, 0, "{err}");
        assert_eq!(manifest(&a)["format"], new, "{old}");
        let body = |d: &Path| {
            let text = std::fs::read_to_string(d.join("unit.hex")).unwrap();
            text.lines().filter(|l| !l.starts_with("//")).collect::<Vec<_>>().join("\n")
        };
        assert_eq!(body(&a), body(&b), "{old} is {new}");
        assert!(manifest(&a)["unrepresentable"].as_array().unwrap().is_empty(), "every finite input converts");
    }
}

#[test]
fn same_seed_same_vectors() {
    let (_, _, a) = vectors("seed-a", &["--random", "100", "--seed", "5"]);
    let (_, _, b) = vectors("seed-b", &["--random", "100", "--seed", "5"]);
    let (_, _, c) = vectors("seed-c", &["--random", "100", "--seed", "6"]);
    let read = |d: &Path| std::fs::read_to_string(d.join("unit.hex")).unwrap();
    assert_eq!(read(&a), read(&b));
    assert_ne!(read(&a), read(&c));
}

#[test]
fn bad_flags_are_errors_and_write_nothing() {
    for (name, args, code, want) in [
        ("float", &["--random", "5", "--format", "f32"][..], 1, "fixed-point"),
        ("table", &["--random", "5", "--table", "12"][..], 2, "[possible values: 10, 16, 32, 64]"),
        ("exact", &["--random", "5", "--table", "exact"][..], 2, "[possible values: 10, 16, 32, 64]"),
        ("source", &[][..], 1, "--scene, --random N, --hard or --boundary"),
        ("effects", &["--random", "5", "--effects", "glitter"][..], 2, "unknown effect"),
        ("both", &["--random", "5", "--scene", "scenes/water.toml"][..], 2, "cannot be used with"),
        ("scene", &["--scene", "no/such.toml"][..], 1, "no/such.toml"),
    ] {
        let (c, err, out) = vectors(name, args);
        assert_eq!(c, code, "{name}: {err}");
        assert!(err.contains(want), "{name}: {err}");
        assert!(!out.exists(), "{name}: wrote {}", out.display());
    }
}

/// `eval --trace` on v = (0, 0, -1), n = (0, 0, 1) in I16F16 (traced in its successor
/// fx32: M = 30), by hand: n converts to 0.5 * 2^1 (raw 0x20000000) and reaches the stage
/// with exponent 0 (a group's base exponent drops out), v to -1 * 2^0 (raw 0xc0000000: a
/// negative leading entry normalises to -1); n.n = 0.25 and v.n = -0.5 of the mantissas @28
/// (0x04000000, 0xf8000000); v_r = v (n.n) - 2 n (v.n) = (0, 0, 0.25) with exponent
/// 2 e_n = 0, normalised to 0.5 * 2^-1.
#[test]
fn trace_prints_hand_checked_stage_values() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_footprint"))
        .args(["eval", "--trace", "--format", "i16f16"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child.stdin.take().unwrap().write_all(b"{\"v\":[0,0,-1],\"n\":[0,0,1]}\n").unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success());
    let t: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(t["format"], "fx32");
    let r = &t["stages"]["reflect"][0];
    let hex = |k: &str| r[k]["hex"].as_str().unwrap().to_string();
    assert_eq!(hex("n.m2"), "20000000");
    assert_eq!(hex("n.e"), "00000000");
    assert_eq!(hex("v.m2"), "c0000000");
    assert_eq!(hex("nn"), "04000000");
    assert_eq!(hex("vn"), "f8000000");
    assert_eq!(r["vn"]["value"], -0.5);
    assert_eq!(hex("ray.m2"), "20000000");
    assert_eq!(hex("ray.e"), "ffffffff");
    assert_eq!(r["ray.m2"]["value"], 0.25);
    assert_eq!(r["flags"]["value"], serde_json::json!([]));
    // The head-on view of a flat mirror is isotropic.
    assert_eq!(t["stages"]["eigen"][0]["flags"]["value"], serde_json::json!(["isotropic"]));
    // A float format has no raw bits to trace.
    let o = Command::new(env!("CARGO_BIN_EXE_footprint"))
        .args(["eval", "--trace", "--format", "f32"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut o = o;
    o.stdin.take().unwrap().write_all(b"{\"v\":[0,0,-1],\"n\":[0,0,1]}\n").unwrap();
    let o = o.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stdout).contains("fixed-point"));
}
