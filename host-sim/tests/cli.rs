//! `footprint eval` end to end: the binary on stdin, as users run it.

use footprint_sim::numeric::bounds::bounds;
use footprint_sim::numeric::formats::Format;
use serde_json::Value;
mod common;

use common::eval;
use std::process::Command;

const EXAMPLE: &str = r#"{"v":[100,50,-800],"n":[0.2,0.1,1],"dn_dx":[0.001,0,0],"dn_dy":[0,0.001,0]}"#;

fn num(v: &Value, key: &str, i: usize) -> f64 {
    v[key][i].as_f64().unwrap_or_else(|| panic!("{key}[{i}] in {v}"))
}

/// The core issue's example, printed values (5 significant digits) from the issue text.
#[test]
fn core_issue_example() {
    for args in [&["--table", "exact"][..], &["--reference"][..], &["--format", "i32f32", "--table", "exact"][..]] {
        let (code, out, _) = eval(args, &format!("{EXAMPLE}\n"));
        assert_eq!((code, out.len()), (0, 1), "{args:?}");
        let o = &out[0];
        let close = |x: f64, want: f64| (x / want - 1.0).abs() < 5e-5;
        assert_eq!(o["face"], "+z");
        assert!(close(num(o, "uv", 0), 0.58451) && close(num(o, "uv", 1), -0.29225), "{o}");
        assert!(
            close(num(o, "k", 0), 1.8651e-5) && close(num(o, "k", 1), -2.6207e-6) && close(num(o, "k", 2), 1.4720e-5),
            "{o}"
        );
        assert!(close(num(o, "axes", 0), 4.4679e-3) && close(num(o, "axes", 1), 3.6620e-3), "{o}");
        assert!(close(num(o, "major", 0), 0.89443) && close(num(o, "major", 1), -0.44721), "{o}");
        assert_eq!((o["probes"].as_u64(), o["lod"].as_f64()), (Some(2), Some(0.0)));
        assert_eq!(o["flags"], serde_json::json!([]));
        // Keys in the documented order.
        let keys: Vec<_> = o.as_object().unwrap().keys().cloned().collect();
        assert_eq!(keys, ["face", "uv", "k", "axes", "major", "probes", "lod", "flags"]);
    }
}

/// Bad lines get an error naming their line; the others go on; exit status 1.
#[test]
fn bad_lines_are_reported_and_the_rest_go_on() {
    let input = [
        EXAMPLE,
        r#"{"v":[1,2],"n":[0,0,1]}"#,
        "not json",
        "",
        r#"{"n":[0,0,1]}"#,
        r#"{"v":[0,0,-1],"n":[0,0,1],"rotation":[[1,0,0],[0,1,0],[0,0,2]]}"#,
        r#"{"v":[0,0,-1],"n":[0,0,1],"rotation":[[1,0,0],[0,1,0],[0,0,-1]]}"#,
        r#"{"v":[0,0,-1],"n":[0,0,1],"face_size":300}"#,
        r#"{"v":[0,0,-1],"n":[0,0,1],"max_aniso":3}"#,
        r#"{"v":[0,0,-1],"n":[0,0,1],"pixel_radius":-1}"#,
        r#"{"v":[1e999,0,-1],"n":[0,0,1]}"#,
        r#"{"v":[0,0,-1],"n":[0,0,1],"colour":"red"}"#,
        EXAMPLE,
    ]
    .join("\n");
    let (code, out, _) = eval(&[], &input);
    assert_eq!(code, 1);
    let errors: Vec<_> = out
        .iter()
        .filter_map(|o| o.get("line").map(|l| (l.as_u64().unwrap(), o["error"].as_str().unwrap().to_string())))
        .collect();
    let lines: Vec<u64> = errors.iter().map(|e| e.0).collect();
    assert_eq!(lines, [2, 3, 5, 6, 7, 8, 9, 10, 11, 12], "{errors:?}");
    assert!(errors[3].1.contains("not a rotation") && errors[4].1.contains("not a rotation"), "{errors:?}");
    assert!(errors[5].1.contains("face_size") && errors[6].1.contains("max_aniso"));
    assert!(errors[9].1.contains("colour"), "{errors:?}");
    // 13 input lines, one blank: 12 output lines, the first and last computed.
    assert_eq!(out.len(), 12);
    assert_eq!((out[0]["face"].as_str(), out[11]["face"].as_str()), (Some("+z"), Some("+z")));
}

/// Bad flags exit with status 2 and a usage message.
#[test]
fn bad_flags_exit_2() {
    for args in [&["--reference", "--format", "f32"][..], &["--table", "7"][..], &["--format", "i9f9"][..]] {
        let (code, out, err) = eval(args, "");
        assert_eq!((code, out.len()), (2, 0), "{args:?}");
        assert!(err.contains("error"), "{err}");
    }
}

/// Any magnitude an f64 holds: scaling the (n, dn) group by 1e-12 or 1e9 changes nothing
/// beyond the format's rounding of the mantissas; a format that cannot hold a result
/// saturates and says so.
#[test]
fn any_magnitude_and_saturation() {
    let scaled = |s: f64| {
        format!(
            r#"{{"v":[100,50,-800],"n":[{},{},{}],"dn_dx":[{},0,0],"dn_dy":[0,{},0]}}"#,
            0.2 * s,
            0.1 * s,
            s,
            0.001 * s,
            0.001 * s
        )
    };
    let input = [scaled(1.0), scaled(1e-12), scaled(1e9)].join("\n");
    for format in [Format::F64, Format::Fx32, Format::Fx16] {
        // Non-power-of-two scales round the mantissas differently: within the bounds.
        let b = bounds(format).unwrap();
        let (code, out, _) = eval(&["--format", format.name()], &input);
        assert_eq!(code, 0);
        for o in &out[1..] {
            for key in ["uv", "k", "axes"] {
                let tol = match key {
                    "uv" => b.uv_abs,
                    "k" => b.k_rel,
                    _ => b.axes_rel,
                };
                let values =
                    |o: &Value| o[key].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect::<Vec<_>>();
                let (want, got) = (values(&out[0]), values(o));
                let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                for (a, g) in want.iter().zip(&got) {
                    let err = if key == "uv" { (a - g).abs() } else { (a - g).abs() / scale };
                    assert!(err <= tol, "{format:?} {key}: {a} vs {g}");
                }
            }
        }
    }
    let huge = r#"{"v":[0,0,-1e-300],"n":[0,0,1],"dv_dx":[1e300,0,0]}"#;
    let (code, out, _) = eval(&["--format", "i16f16"], huge);
    assert_eq!(code, 0);
    assert!(out[0]["flags"].as_array().unwrap().iter().any(|f| f == "saturated"), "{}", out[0]);
    assert!(out[0]["k"].as_array().unwrap().iter().all(|x| x.is_number()), "{}", out[0]);
}

/// `footprint render --dump` writes each footprint method's maps as .npy arrays of the
/// frame's shape, row 0 at the top, next to its images and the report, and a JSON of what
/// made them (decision 52): the GPU peer has no ellipse, so no lambda maps.
#[test]
fn render_dump_writes_npy_maps() {
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("render-dump");
    let _ = std::fs::remove_dir_all(&out);
    let scene = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/sphere.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_footprint"))
        .args(["render", "--quick", "--spp", "4", "--method", "reference,gpu", "--dump", "--out"])
        .arg(&out)
        .arg(&scene)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dir = out.join("sphere");
    for method in ["schilling-f64", "gpu"] {
        let ellipse = method != "gpu";
        let maps = [
            ("lod", "<f4"),
            ("lambda1", "<f4"),
            ("lambda2", "<f4"),
            ("half_line", "<f4"),
            ("face", "|u1"),
            ("angle", "<f4"),
            ("probes", "<i4"),
            ("fetches", "<i4"),
            ("flags", "<u2"),
        ];
        for (map, descr) in maps {
            let path = dir.join(format!("{method}-{map}.npy"));
            if map.starts_with("lambda") && !ellipse {
                assert!(!path.exists(), "{path:?}");
                continue;
            }
            let bytes = std::fs::read(path).unwrap();
            assert_eq!(&bytes[..6], b"\x93NUMPY");
            let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
            let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
            // The quick size: a quarter of 320 x 240.
            assert!(
                header.contains(&format!("'descr': '{descr}'"))
                    && header.replace(", )", ")").contains("'shape': (60, 80)"),
                "{header}"
            );
            let item = match descr {
                "|u1" => 1,
                "<u2" => 2,
                _ => 4,
            };
            assert_eq!(bytes.len(), 10 + header_len + 60 * 80 * item);
        }
        let json: Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join(format!("{method}.json"))).unwrap()).unwrap();
        assert_eq!(json["method"], method);
        assert!(json["face_size"].as_u64().is_some() && json["filter"].is_string(), "{json}");
        assert_eq!(json["maps"]["lambda1"].is_object(), ellipse, "{json}");
        assert_eq!(json["maps"]["fetches"]["unit"], "count", "{json}");
        if ellipse {
            let radius = json["pixel_radius"].as_f64().unwrap_or(0.0);
            assert!(json["format"] == "f64" && (radius - 0.5f64.sqrt()).abs() < 1e-12, "{json}");
        } else {
            assert!(json["pixel_radius"].is_null() && json["format"].is_null(), "{json}");
        }
        assert!(dir.join(format!("{method}.png")).exists());
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## sphere") && report.contains("aperture+curvature"), "{report}");
}
