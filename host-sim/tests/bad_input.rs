//! Bad input everywhere gets a clear error naming the problem and where, a non-zero exit
//! status, and no partial output: scene files, the files they name, and flags.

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
