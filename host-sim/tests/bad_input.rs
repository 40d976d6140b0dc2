//! Bad input everywhere gets a clear error naming the problem and where, a non-zero exit
//! status, and no partial output: scene files, the files they name, and flags. Extreme but
//! finite input is not bad: `eval` answers every such line in every format, and the lines
//! after it still get theirs.

mod common;

use footprint_sim::numeric::formats::Format;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const GOOD: &str = r#"name = "t"
[camera]
resolution = [32, 24]
fov_deg = 40.0
eye = [0.0, 0.0, 6.0]
target = [0.0, 0.0, 0.0]
[object.sphere]
centre = [0.0, 0.0, 0.0]
radius = 1.5
[environment.map.checker]
face_size = 16
cells = 8
"#;

/// A fresh folder under the target dir.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bad-input").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `footprint render` on `scene` text (with extra files written first); returns the
/// exit code, stderr, and the files the output folder holds afterwards.
fn render(name: &str, scene: &str, files: &[(&str, &[u8])], flags: &[&str]) -> (i32, String, Vec<String>) {
    let dir = scratch(name);
    for (file, bytes) in files {
        std::fs::write(dir.join(file), bytes).unwrap();
    }
    let path = dir.join("scene.toml");
    std::fs::write(&path, scene).unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_footprint"))
        .arg("render")
        .arg(&path)
        .args(["--quick", "--spp", "4", "--out"])
        .arg(&out)
        .args(flags)
        .output()
        .unwrap();
    let written = std::fs::read_dir(&out)
        .map(|d| d.filter_map(|e| e.ok()).map(|e| e.file_name().to_string_lossy().into_owned()).collect())
        .unwrap_or_default();
    (o.status.code().unwrap_or(-1), String::from_utf8_lossy(&o.stderr).into_owned(), written)
}

fn assert_rejected(name: &str, scene: &str, files: &[(&str, &[u8])], want: &[&str]) {
    let (code, err, written) = render(name, scene, files, &[]);
    assert_ne!(code, 0, "{name}: accepted");
    for w in want {
        assert!(err.contains(w), "{name}: error {err:?} lacks {w:?}");
    }
    assert!(written.is_empty(), "{name}: partial output {written:?}");
}

#[test]
fn a_good_scene_renders() {
    let (code, err, written) = render("good", GOOD, &[], &["--method", "reference"]);
    assert_eq!(code, 0, "{err}");
    assert!(written.contains(&"report.md".to_string()), "{written:?}");
}

#[test]
fn syntax_errors_name_the_line() {
    assert_rejected("syntax", &GOOD.replace("[camera]", "[camera"), &[], &["scene.toml:2:"]);
}

#[test]
fn wrong_types_name_the_line_and_column() {
    assert_rejected("type", &GOOD.replace("radius = 1.5", "radius = \"big\""), &[], &["scene.toml:9:10:"]);
}

#[test]
fn unknown_keys_are_errors() {
    assert_rejected("key", &GOOD.replace("cells = 8", "cells = 8\nshiny = true"), &[], &["scene.toml:13:", "shiny"]);
}

#[test]
fn absurd_sizes_are_errors() {
    assert_rejected("frame", &GOOD.replace("[32, 24]", "[1000000, 1000000]"), &[], &["scene.toml:3:", "8192"]);
    assert_rejected("face", &GOOD.replace("face_size = 16", "face_size = 0"), &[], &["scene.toml:11:", "power of two"]);
}

#[test]
fn missing_files_are_named() {
    let mesh =
        GOOD.replace("[object.sphere]\ncentre = [0.0, 0.0, 0.0]\nradius = 1.5", "[object.mesh]\nobj = \"nowhere.obj\"");
    assert_rejected("mesh", &mesh, &[], &["nowhere.obj"]);
    let faces = GOOD.replace(
        "[environment.map.checker]\nface_size = 16\ncells = 8",
        "[environment.map.faces]\nfiles = [\"a.png\", \"a.png\", \"a.png\", \"a.png\", \"a.png\", \"b.png\"]",
    );
    assert_rejected("faces", &faces, &[], &["a.png"]);
}

#[test]
fn truncated_and_non_images_are_named() {
    let png = {
        let mut bytes = Vec::new();
        let img = image::RgbImage::from_pixel(8, 8, image::Rgb([200, 10, 10]));
        img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png).unwrap();
        bytes
    };
    let equirect = |file: &str| {
        GOOD.replace(
            "[environment.map.checker]\nface_size = 16\ncells = 8",
            &format!("[environment.map.equirect]\nfile = \"{file}\"\nface_size = 16"),
        )
    };
    assert_rejected("truncated", &equirect("cut.png"), &[("cut.png", &png[..png.len() / 2])], &["cut.png"]);
    assert_rejected("text", &equirect("words.png"), &[("words.png", b"this is not an image")], &["words.png"]);
    let heights = GOOD.replace(
        "[environment.map.checker]",
        "[material.bump]\ntexel_size = 0.01\n[material.bump.source.heightmap]\npath = \"h.png\"\nheight_scale = 0.01\n[environment.map.checker]",
    );
    assert_rejected("heightmap", &heights, &[("h.png", b"\x89PNG\r\n\x1a\n broken")], &["h.png"]);
}

#[test]
fn bad_flags_exit_2() {
    for flags in [&["--spp", "5"][..], &["--method", "magic"][..], &["--format", "i9f9"][..], &["--table", "11"][..]] {
        let (code, err, written) = render("flags", GOOD, &[], flags);
        assert_ne!(code, 0, "{flags:?} accepted");
        assert!(err.contains("spp") || err.contains("invalid value"), "{flags:?}: {err}");
        assert!(written.is_empty());
    }
    let (code, _, _) = render("flags-usage", GOOD, &[], &["--method", "magic"]);
    assert_eq!(code, 2);
}

/// Runs `footprint eval ARGS` on `lines` (one per line); returns the exit code and the
/// output lines as JSON.
fn eval(args: &[&str], lines: &[String]) -> (i32, Vec<Value>) {
    let (code, out, _) = common::eval(args, &(lines.join("\n") + "\n"));
    (code, out)
}

/// The core issue's example: a sentinel after every extreme line.
const SENTINEL: &str = r#"{"v":[100,50,-800],"n":[0.2,0.1,1],"dn_dx":[0.001,0,0],"dn_dy":[0,0.001,0]}"#;

/// Finite, valid, not degenerate (v != 0 and n != 0) and extreme: subnormals, values near
/// f64::MAX, mixed magnitudes inside one vector and inside one group, huge and tiny dn,
/// rough, b, h, pixel radius, sizes.
const EXTREME: [&str; 18] = [
    r#"{"v":[0,0,-1],"n":[1e-320,0,1e-320]}"#,
    r#"{"v":[5e-324,0,-1e-310],"n":[0,0,1]}"#,
    r#"{"v":[1.7e308,-1.7e308,-1.7e308],"n":[1.7e308,0,1.7e308],"dv_dx":[1.7e308,0,0],"dv_dy":[0,1.7e308,0]}"#,
    r#"{"v":[1e-320,1.7e308,-1],"n":[5e-324,-1e300,1e-300],"dv_dx":[1.7e308,5e-324,-1e-310]}"#,
    r#"{"v":[1e-320,0,-1e-320],"n":[0,0,1],"dv_dx":[1e300,0,0],"dv_dy":[0,1.7e308,0]}"#,
    r#"{"v":[1e300,50,-1.7e308],"n":[0,0,1],"dv_dx":[5e-324,0,0],"dv_dy":[0,1e-320,0]}"#,
    r#"{"v":[1e-318,5e-319,-8e-318],"n":[2e-311,1e-311,1e-310],"dv_dx":[1e-320,0,0],"dv_dy":[0,1e-320,0]}"#,
    r#"{"v":[100,50,-800],"n":[0.2,0.1,1],"dn_dx":[1e300,0,0],"dn_dy":[0,1e-320,0]}"#,
    r#"{"v":[100,50,-800],"n":[0.2,0.1,1],"dn_dx":[5e-324,0,0],"dn_dy":[0,-5e-324,0]}"#,
    r#"{"v":[100,50,-800],"n":[1e-320,5e-321,5e-320],"dn_dx":[1.7e308,0,0],"dn_dy":[0,1.7e308,0]}"#,
    r#"{"v":[100,50,-800],"n":[0.2,0.1,1],"bump":{"h":[1e-320,1,0],"b":[1e300,1e-320],"rough":[1e308,5e-324,1]}}"#,
    r#"{"v":[100,50,-800],"n":[0.2,0.1,1],"bump":{"h":[1.7e308,1e308,0],"b":[5e-324,-5e-324],"rough":[5e-324,0,1.7e308]}}"#,
    r#"{"v":[100,50,-800],"n":[0.2,0.1,1],"bump":{"h":[0,1,0],"b":[0.1,0],"rough":[1e-310,1e-320,5e-324]}}"#,
    r#"{"v":[100,50,-800],"n":[0.2,0.1,1],"pixel_radius":5e-324}"#,
    r#"{"v":[100,50,-800],"n":[0.2,0.1,1],"pixel_radius":1.7e308}"#,
    r#"{"v":[100,50,-800],"n":[0.2,0.1,1],"rotation":[[1,5e-324,0],[-5e-324,1,0],[0,0,1]]}"#,
    r#"{"v":[1e-320,50,-800],"n":[0.2,0.1,1],"face_size":2147483648,"max_aniso":2147483648}"#,
    r#"{"v":[-0.0,0,-1],"n":[0,-0.0,1],"dv_dx":[-0.0,1,0],"dv_dy":[1,-0.0,0]}"#,
];

/// The extreme lines, each followed by the sentinel.
fn extreme_with_sentinels() -> Vec<String> {
    EXTREME.iter().flat_map(|l| [l.to_string(), SENTINEL.to_string()]).collect()
}

/// Whether a JSON value holds a null anywhere (serde_json prints a non-finite f64 so).
fn has_null(v: &Value) -> bool {
    match v {
        Value::Null => true,
        Value::Array(a) => a.iter().any(has_null),
        Value::Object(o) => o.values().any(has_null),
        _ => false,
    }
}

fn flags(o: &Value) -> Vec<&str> {
    o["flags"].as_array().unwrap_or_else(|| panic!("no flags in {o}")).iter().map(|f| f.as_str().unwrap()).collect()
}

/// Every format answers every extreme line with a footprint (no error record, no null),
/// none of them `degenerate`, and the sentinel after each gets exactly the answer it gets
/// alone: nothing ends the stream or leaks into the next line.
#[test]
fn eval_answers_every_finite_line_in_every_format() {
    let input = extreme_with_sentinels();
    for format in Format::ALL {
        for table in ["10", "exact"] {
            let args = ["--format", format.name(), "--table", table];
            let (_, alone) = eval(&args, &[SENTINEL.to_string()]);
            let (code, out) = eval(&args, &input);
            let what = format!("{} table {table}", format.name());
            assert_eq!(out.len(), input.len(), "{what}: {} answers to {} lines: {out:?}", out.len(), input.len());
            for (i, o) in out.iter().enumerate() {
                let line = &input[i];
                assert!(o.get("error").is_none(), "{what}: line {} {line} failed: {o}", i + 1);
                assert!(!has_null(o), "{what}: line {} {line}: non-finite output {o}", i + 1);
                assert!(!flags(o).contains(&"degenerate"), "{what}: line {} {line} called degenerate: {o}", i + 1);
                if i % 2 == 1 {
                    assert_eq!(o, &alone[0], "{what}: the sentinel after {} differs", input[i - 1]);
                }
            }
            assert_eq!(code, 0, "{what}");
        }
    }
}

/// A normal of subnormal components is a normal: v = -z reflects off n ~ (1, 0, 1) to +x,
/// in every format, with the footprint n = (1, 0, 1) gives.
#[test]
fn a_subnormal_normal_is_not_degenerate() {
    let lines = [r#"{"v":[0,0,-1],"n":[1e-320,0,1e-320]}"#, r#"{"v":[0,0,-1],"n":[1,0,1]}"#].map(String::from);
    for format in Format::ALL {
        let (code, out) = eval(&["--format", format.name()], &lines);
        assert_eq!((code, out.len()), (0, 2), "{format:?}: {out:?}");
        for o in &out {
            assert_eq!(
                (o["face"].as_str(), o["uv"][0].as_f64(), o["uv"][1].as_f64()),
                (Some("+x"), Some(0.0), Some(0.0))
            );
            assert!(!flags(o).contains(&"degenerate"), "{format:?}: {o}");
        }
        // Equal up to the rounding of the mantissas (1e-320 is not a power of two), and
        // f32fast's approximations (sqrt ~6 %, 1/x ~12.5 %, decision 16).
        let tol = if format == Format::F32fast { 0.15 } else { 1e-3 };
        for i in 0..2 {
            let (a, b) = (out[0]["axes"][i].as_f64().unwrap(), out[1]["axes"][i].as_f64().unwrap());
            assert!((a - b).abs() <= tol * b, "{format:?}: axes {} vs {}", out[0]["axes"], out[1]["axes"]);
        }
    }
}

/// A line with its groups (v, dv_dx, dv_dy), (n, dn_dx, dn_dy) and h scaled by 2^kv, 2^kn
/// and 2^kh; integer entries, so that the scaled values are exact even as subnormals.
fn scaled_line(kv: i32, kn: i32, kh: i32) -> String {
    let s = |x: f64, k: i32| format!("{:e}", libm::scalbn(x, k));
    let vec = |x: [f64; 3], k: i32| format!("[{},{},{}]", s(x[0], k), s(x[1], k), s(x[2], k));
    format!(
        r#"{{"v":{},"dv_dx":{},"dv_dy":{},"n":{},"dn_dx":{},"dn_dy":{},"bump":{{"h":{},"b":[0.125,-0.0625],"rough":[0.03125,0.0078125,0.015625]}}}}"#,
        vec([100.0, 50.0, -800.0], kv),
        vec([1.0, 0.0, 0.0], kv),
        vec([0.0, 1.0, 0.0], kv),
        vec([256.0, 128.0, 1280.0], kn),
        vec([1.0, 0.0, 0.0], kn),
        vec([0.0, 1.0, 0.0], kn),
        vec([1.0, 3.0, 0.0], kh),
    )
}

/// The method is homogeneous of degree 0 in each group (method.md section 1) and the
/// conversion rescales exactly: scaling a group by 2^-1070 (its entries subnormal) gives
/// the same output line, bit for bit, in every format; so does scaling every vector so that
/// its largest entry is 2^1023 or 2^-1074, alone or mixed.
#[test]
fn scaling_a_group_to_the_ends_of_f64_changes_no_bit() {
    let lines = [(0, 0, 0), (-1070, 0, 0), (0, -1070, 0), (0, 0, -1070), (-1070, -1070, -1070)]
        .map(|(kv, kn, kh)| scaled_line(kv, kn, kh));
    // Shortest decimals of 2^1023 and 2^-1074, read exactly: each vector's entries are 0 or
    // +-its largest entry.
    let ends = |v: &str, n: &str| {
        format!(
            r#"{{"v":[{v},-{v},-{v}],"dv_dx":[{v},0,0],"dv_dy":[0,{v},0],"n":[{n},0,{n}],"dn_dx":[0,{n},0],"dn_dy":[{n},0,0]}}"#
        )
    };
    let (max, min) = ("8.98846567431158e307", "5e-324");
    let ends = [ends("1", "1"), ends(max, max), ends(min, min), ends(max, min), ends(min, max)];
    for format in Format::ALL {
        for table in ["10", "exact"] {
            for set in [&lines[..], &ends[..]] {
                let (code, out) = eval(&["--format", format.name(), "--table", table], set);
                assert_eq!((code, out.len()), (0, set.len()), "{format:?}: {out:?}");
                for (o, line) in out.iter().zip(set).skip(1) {
                    assert_eq!(o, &out[0], "{format:?} table {table}: {line}\nvs {}", set[0]);
                }
                assert!(!flags(&out[0]).contains(&"degenerate"), "{format:?}: {}", out[0]);
            }
        }
    }
}

/// The group scaled by 2^1013 (its largest entry near f64::MAX) through the command line:
/// the same output as unscaled, as [`scaling_a_group_to_the_ends_of_f64_changes_no_bit`]
/// finds for 2^-1070. serde_json without its `float_roundtrip` feature (now on) read the
/// shortest decimal of e.g. 800 * 2^1013 (7.022238808055922e307) one ulp off, so the core
/// saw another fragment.
#[test]
fn scaling_a_group_near_f64_max_changes_no_bit() {
    let lines = [scaled_line(0, 0, 0), scaled_line(1013, 1013, 1013)];
    for format in Format::ALL {
        let (code, out) = eval(&["--format", format.name()], &lines);
        assert_eq!((code, out.len()), (0, 2), "{format:?}: {out:?}");
        assert_eq!(out[1], out[0], "{format:?}: {}", lines[1]);
    }
}

/// f64::MAX written out in full (`format!("{}", f64::MAX)`, 309 digits) is a finite f64 and
/// must be accepted. serde_json without `float_roundtrip` (now on) computed it as
/// 17976931348623157 * 10^292, which overflows: "number out of range".
#[test]
fn f64_max_written_out_in_full_is_accepted() {
    let lines = [format!(r#"{{"v":[0,0,-1],"n":[0,0,{}]}}"#, f64::MAX), r#"{"v":[0,0,-1],"n":[0,0,1]}"#.to_string()];
    let (code, out) = eval(&[], &lines);
    assert_eq!((code, out.len()), (0, 2), "{out:?}");
    assert_eq!(out[0], out[1]);
}

/// A group whose true footprint is beyond any format (v subnormal, dv/dx near f64::MAX)
/// saturates and says so in every format; the f64 reference cannot represent it either and
/// answers with an error record naming the line; the next line is answered as usual.
#[test]
fn beyond_every_format_saturates_and_the_reference_says_so() {
    let lines = [r#"{"v":[5e-324,0,-1e-310],"n":[0,0,1],"dv_dx":[1.7e308,0,0]}"#.to_string(), SENTINEL.to_string()];
    for format in Format::ALL {
        let (code, out) = eval(&["--format", format.name()], &lines);
        assert_eq!((code, out.len()), (0, 2), "{format:?}: {out:?}");
        assert!(flags(&out[0]).contains(&"saturated") && !has_null(&out[0]), "{format:?}: {}", out[0]);
        assert_eq!(out[1]["face"], "+z");
    }
    let (code, out) = eval(&["--reference"], &lines);
    assert_eq!((code, out.len()), (1, 2), "{out:?}");
    assert_eq!(out[0]["line"], 1);
    assert!(out[0]["error"].as_str().unwrap().contains("not finite"), "{}", out[0]);
    assert_eq!(out[1]["face"], "+z");
}

/// The reference scales each group by a power of two first, so a subnormal normal (whose
/// n.n underflows in plain f64) gives the footprint of its scaled twin, as the core does.
#[test]
fn reference_computes_a_subnormal_normal_as_its_scaled_twin() {
    let lines = [r#"{"v":[0,0,-1],"n":[1e-320,0,1e-320]}"#.to_string(), r#"{"v":[0,0,-1],"n":[1,0,1]}"#.to_string()];
    let (code, out) = eval(&["--reference"], &lines);
    assert_eq!((code, out.len()), (0, 2), "{out:?}");
    assert!(!flags(&out[0]).contains(&"degenerate"), "{}", out[0]);
    assert_eq!(out[0], out[1]);
}

/// The reference and `--trace` answer every extreme line too (a footprint, or an error record
/// naming the line: the reference where f64 overflows, a trace where an input saturates),
/// and the sentinel after each as it answers it alone.
#[test]
fn reference_and_trace_answer_every_line() {
    let input = extreme_with_sentinels();
    let mut runs = vec![vec!["--reference"]];
    runs.extend(Format::ALL[3..].iter().map(|f| vec!["--trace", "--format", f.name()]));
    for args in runs {
        let (_, alone) = eval(&args, &[SENTINEL.to_string()]);
        let (_, out) = eval(&args, &input);
        assert_eq!(out.len(), input.len(), "{args:?}: {out:?}");
        for (i, o) in out.iter().enumerate() {
            if let Some(e) = o.get("error") {
                assert_eq!(o["line"], i + 1, "{args:?}: {o}");
                assert!(i % 2 == 0, "{args:?}: the sentinel failed: {o}");
                let e = e.as_str().unwrap();
                assert!(e.contains("not finite") || e.contains("saturates"), "{args:?}: line {}: {e}", i + 1);
            } else if i % 2 == 1 {
                assert_eq!(o, &alone[0], "{args:?}: the sentinel after {} differs", input[i - 1]);
            } else if args[0] == "--reference" {
                // (A trace prints a decoded value beyond f64 as null; its hex is exact.)
                assert!(!has_null(o), "{args:?}: line {}: non-finite output {o}", i + 1);
            }
        }
    }
}
