//! Scene files (TOML, `host-sim/scenes/`): camera, object, material, environment and an
//! optional explicit effect set. Unknown keys, wrong types and out-of-range values are
//! errors that name the file, line and column; nothing is rendered from a bad file.
//!
//! ```toml
//! name = "sphere"
//! [camera]
//! resolution = [320, 240]
//! fov_deg = 40.0
//! eye = [0.0, 0.0, 6.0]
//! target = [0.0, 0.0, 0.0]
//! [object.sphere]
//! centre = [0.0, 0.0, 0.0]
//! radius = 1.5
//! [environment.map.checker]
//! face_size = 256
//! cells = 48
//! ```

use super::SceneError;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A scene as written in its file, validated.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Short name (used for output folders).
    pub name: String,
    /// One line for the report.
    #[serde(default)]
    pub description: String,
    /// The camera.
    pub camera: CameraSpec,
    /// The one reflecting object.
    pub object: ObjectSpec,
    /// Its surface.
    #[serde(default)]
    pub material: MaterialSpec,
    /// The cube environment map.
    pub environment: EnvironmentSpec,
    /// An explicit effect set; by default the scene's content decides it.
    #[serde(default)]
    pub effects: Option<footprint_core::EffectSet>,
    /// The folder of the scene file (for relative paths); set by [`load`].
    #[serde(skip)]
    pub dir: PathBuf,
}

/// A camera looking from `eye` at `target`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    /// Width and height in pixels.
    pub resolution: Resolution,
    /// Vertical field of view in degrees.
    pub fov_deg: FieldOfView,
    /// Eye position.
    pub eye: [f64; 3],
    /// Point looked at.
    pub target: [f64; 3],
    /// Up direction.
    #[serde(default = "default_up")]
    pub up: [f64; 3],
}

fn default_up() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}

/// The reflecting object (one table named after its kind).
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum ObjectSpec {
    /// A sphere.
    Sphere {
        /// Centre.
        centre: [f64; 3],
        /// Radius.
        radius: Positive,
    },
    /// A capped-off cylinder (curved in one direction only).
    Cylinder {
        /// Centre of the base.
        base: [f64; 3],
        /// Axis direction.
        axis: [f64; 3],
        /// Radius.
        radius: Positive,
        /// Height along the axis.
        height: Positive,
    },
    /// A torus, analytic or tessellated into a mesh.
    Torus {
        /// Centre.
        centre: [f64; 3],
        /// Axis of symmetry.
        axis: [f64; 3],
        /// Radius of the core circle.
        major: Positive,
        /// Radius of the tube.
        minor: Positive,
        /// Tessellate into `[segments, rings]` triangles' mesh with interpolated normals.
        #[serde(default)]
        tessellate: Option<[Count; 2]>,
    },
    /// A square patch of a plane.
    Plane {
        /// A point on it (the patch centre).
        point: [f64; 3],
        /// Its normal.
        normal: [f64; 3],
        /// Half the side of the patch.
        extent: Positive,
    },
    /// A paraboloid mirror; the camera should sit at its focus.
    Paraboloid {
        /// Focus.
        focus: [f64; 3],
        /// Axis from the vertex towards the focus.
        axis: [f64; 3],
        /// Focal length.
        focal_length: Positive,
        /// Rim radius.
        radius: Positive,
    },
    /// A triangle mesh from an OBJ file with vertex normals.
    Mesh {
        /// The OBJ file, relative to the scene file.
        obj: PathBuf,
    },
}

/// The surface's bump map.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// The bump map, if any.
    #[serde(default)]
    pub bump: Option<BumpSpec>,
}

/// A bump map and its sampling.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BumpSpec {
    /// Texels per side (a power of two; a height map's own size wins).
    #[serde(default = "default_bump_resolution")]
    pub resolution: FaceSize,
    /// World length of one texel.
    pub texel_size: Positive,
    /// The source of heights.
    pub source: BumpSourceSpec,
}

fn default_bump_resolution() -> FaceSize {
    FaceSize(512)
}

/// Where a bump map's heights come from.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum BumpSourceSpec {
    /// Superposed sine waves (water).
    Waves {
        /// Height amplitude (world units).
        amplitude: Positive,
        /// Wavelength (world units).
        wavelength: Positive,
        /// Number of wave directions.
        directions: Count,
        /// Random seed.
        #[serde(default)]
        seed: u64,
    },
    /// Fine scratches on a glossy surface.
    Scratches {
        /// Number of scratches.
        count: Count,
        /// Depth (world units).
        depth: Positive,
        /// Width (world units).
        width: Positive,
        /// Random seed.
        #[serde(default)]
        seed: u64,
    },
    /// Value noise.
    Noise {
        /// Height amplitude.
        amplitude: Positive,
        /// Feature size (world units).
        feature_size: Positive,
        /// Random seed.
        #[serde(default)]
        seed: u64,
    },
    /// A PNG height map.
    Heightmap {
        /// The PNG, relative to the scene file.
        path: PathBuf,
        /// World height of a full-white texel.
        height_scale: Positive,
    },
}

/// The cube environment map (one table named after its kind).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// The content (`[environment.map.<kind>]`).
    pub map: EnvironmentContent,
    /// The cube turned against the world: Euler angles in degrees (x, then y, then z).
    #[serde(default)]
    pub rotation_deg: Option<[f64; 3]>,
    /// Maximum anisotropy (a power of two).
    #[serde(default = "default_aniso")]
    pub max_aniso: FaceSize,
}

fn default_aniso() -> FaceSize {
    FaceSize(16)
}

/// The content of a cube map.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum EnvironmentContent {
    /// Fine checkers.
    Checker {
        /// Face size in texels.
        face_size: FaceSize,
        /// Checker cells around the equator.
        cells: Count,
    },
    /// Stripes.
    Stripes {
        /// Face size in texels.
        face_size: FaceSize,
        /// Number of stripes.
        count: Count,
    },
    /// A grid of thin lines.
    Grid {
        /// Face size in texels.
        face_size: FaceSize,
        /// Lines around the equator.
        lines: Count,
        /// Line width in degrees.
        width_deg: Positive,
    },
    /// Text-like glyphs.
    Glyphs {
        /// Face size in texels.
        face_size: FaceSize,
        /// Rows of glyphs from pole to pole.
        rows: Count,
    },
    /// Six PNG faces in the order +x, -x, +y, -y, +z, -z.
    Faces {
        /// The six files, relative to the scene file.
        files: [PathBuf; 6],
    },
    /// An equirectangular image (PNG, HDR or EXR) resampled to a cube.
    Equirect {
        /// The image, relative to the scene file.
        file: PathBuf,
        /// Face size of the cube.
        face_size: FaceSize,
    },
}

macro_rules! checked {
    ($(#[$doc:meta])* $name:ident($t:ty), $from:literal, |$v:ident| $ok:expr, $msg:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
        #[serde(try_from = $from)]
        pub struct $name(pub $t);
        impl TryFrom<$t> for $name {
            type Error = String;
            fn try_from($v: $t) -> Result<Self, String> {
                if $ok { Ok($name($v)) } else { Err(format!($msg, $v)) }
            }
        }
    };
}

checked!(
    /// A finite number > 0.
    Positive(f64), "f64", |v| v.is_finite() && v > 0.0, "must be a positive finite number, not {}");
checked!(
    /// A power of two from 1 to 8192 (face sizes, anisotropy, bump resolution).
    FaceSize(u32), "u32", |v| v.is_power_of_two() && v <= 8192, "must be a power of two from 1 to 8192, not {}");
checked!(
    /// A count from 1 to 100000.
    Count(u32), "u32", |v| (1..=100_000).contains(&v), "must be from 1 to 100000, not {}");
checked!(
    /// A field of view in (0, 170) degrees.
    FieldOfView(f64), "f64", |v| v > 0.0 && v < 170.0, "must be a field of view in degrees in (0, 170), not {}");

/// Width and height, each from 1 to 8192 pixels.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(try_from = "[u32; 2]")]
pub struct Resolution(pub [u32; 2]);

impl TryFrom<[u32; 2]> for Resolution {
    type Error = String;
    fn try_from(v: [u32; 2]) -> Result<Self, String> {
        if v.iter().all(|d| (1..=8192).contains(d)) {
            Ok(Resolution(v))
        } else {
            Err(format!("resolution must be [width, height] with each from 1 to 8192, not {v:?}"))
        }
    }
}

/// Parses and validates a scene from its text; `origin` names it in errors and gives the
/// folder relative paths start from.
pub fn parse(text: &str, origin: &Path) -> Result<Scene, SceneError> {
    let mut scene: Scene = toml::from_str(text).map_err(|e| syntax(text, origin, &e))?;
    scene.dir = origin.parent().map(Path::to_path_buf).unwrap_or_default();
    check(&scene).map_err(|e| e.within(origin.display()))?;
    Ok(scene)
}

/// Loads a scene file.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path).map_err(SceneError::read(path))?;
    parse(&text, path)
}

/// The [`SceneError::Syntax`] of a TOML error, with its line and column.
fn syntax(text: &str, origin: &Path, e: &toml::de::Error) -> SceneError {
    let at = e.span().map(|span| {
        let before = &text[..span.start.min(text.len())];
        let line = before.matches('\n').count() + 1;
        (line, before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1)
    });
    SceneError::Syntax { path: origin.to_path_buf(), at, message: e.message().trim().to_string() }
}

fn nonzero(v: [f64; 3], what: &str) -> Result<(), SceneError> {
    if v.iter().all(|x| x.is_finite()) && v.iter().any(|x| *x != 0.0) {
        Ok(())
    } else {
        Err(SceneError::invalid(what, format!("must be a finite nonzero vector, not {v:?}")))
    }
}

fn finite(v: [f64; 3], what: &str) -> Result<(), SceneError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(SceneError::invalid(what, format!("must be finite, not {v:?}")))
    }
}

/// The checks serde cannot make field by field.
fn check(s: &Scene) -> Result<(), SceneError> {
    let c = &s.camera;
    finite(c.eye, "[camera] eye")?;
    finite(c.target, "[camera] target")?;
    nonzero(c.up, "[camera] up")?;
    let view = [c.target[0] - c.eye[0], c.target[1] - c.eye[1], c.target[2] - c.eye[2]];
    nonzero(view, "[camera] target - eye")?;
    match &s.object {
        ObjectSpec::Sphere { centre, .. } => finite(*centre, "[object.sphere] centre")?,
        ObjectSpec::Cylinder { base, axis, .. } => {
            finite(*base, "[object.cylinder] base")?;
            nonzero(*axis, "[object.cylinder] axis")?;
        }
        ObjectSpec::Torus { centre, axis, major, minor, .. } => {
            finite(*centre, "[object.torus] centre")?;
            nonzero(*axis, "[object.torus] axis")?;
            if minor.0 >= major.0 {
                let problem = format!("minor ({}) must be smaller than major ({})", minor.0, major.0);
                return Err(SceneError::invalid("[object.torus]", problem));
            }
        }
        ObjectSpec::Plane { point, normal, .. } => {
            finite(*point, "[object.plane] point")?;
            nonzero(*normal, "[object.plane] normal")?;
        }
        ObjectSpec::Paraboloid { focus, axis, .. } => {
            finite(*focus, "[object.paraboloid] focus")?;
            nonzero(*axis, "[object.paraboloid] axis")?;
        }
        ObjectSpec::Mesh { .. } => {}
    }
    if let Some(r) = s.environment.rotation_deg {
        finite(r, "[environment] rotation_deg")?;
    }
    Ok(())
}

impl Scene {
    /// A path of the scene, relative to its file.
    pub fn resolve(&self, p: &Path) -> PathBuf {
        self.dir.join(p)
    }

    /// The scene's face size (for file-backed faces: known after loading).
    pub fn face_size(&self) -> Option<u32> {
        match &self.environment.map {
            EnvironmentContent::Checker { face_size, .. }
            | EnvironmentContent::Stripes { face_size, .. }
            | EnvironmentContent::Grid { face_size, .. }
            | EnvironmentContent::Glyphs { face_size, .. }
            | EnvironmentContent::Equirect { face_size, .. } => Some(face_size.0),
            EnvironmentContent::Faces { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
name = "t"
[camera]
resolution = [64, 48]
fov_deg = 40.0
eye = [0.0, 0.0, 6.0]
target = [0.0, 0.0, 0.0]
[object.sphere]
centre = [0.0, 0.0, 0.0]
radius = 1.5
[environment]
max_aniso = 16
[environment.map.checker]
face_size = 64
cells = 16
"#;

    /// The line, column and message of a syntax error in `scenes/t.toml` (panics on any
    /// other outcome).
    fn syntax(text: &str) -> (usize, usize, String) {
        match parse(text, Path::new("scenes/t.toml")) {
            Err(SceneError::Syntax { path, at: Some((line, column)), message })
                if path == Path::new("scenes/t.toml") =>
            {
                (line, column, message)
            }
            other => panic!("not a located syntax error: {other:?}"),
        }
    }

    #[test]
    fn a_good_scene_parses() {
        let s = parse(GOOD, Path::new("scenes/t.toml")).unwrap();
        assert_eq!(s.camera.resolution.0, [64, 48]);
        assert_eq!(s.dir, Path::new("scenes"));
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let (line, column, m) = syntax(&GOOD.replace("radius = 1.5", "radius = -1.5"));
        assert!((line, column) == (10, 10) && m.contains("positive"), "{line}:{column}: {m}");
        let (line, column, m) = syntax(&GOOD.replace("cells = 16", "cells = 16\ncolour = 3"));
        assert!((line, column) == (16, 1) && m.contains("colour"), "{line}:{column}: {m}");
        let (line, column, m) = syntax(&GOOD.replace("fov_deg = 40.0", "fov_deg = 40.0\nzoom = 2"));
        assert!((line, column) == (6, 1) && m.contains("zoom"), "{line}:{column}: {m}");
        assert_eq!(syntax(&GOOD.replace("fov_deg = 40.0", "fov_deg = \"wide\"")).0, 5);
        let (line, _, m) = syntax(&GOOD.replace("[64, 48]", "[1000000, 1000000]"));
        assert!(line == 4 && m.contains("8192"), "{line}: {m}");
        let (line, column, m) = syntax(&GOOD.replace("face_size = 64", "face_size = 0"));
        assert!((line, column) == (14, 13) && m.contains("power of two"), "{line}:{column}: {m}");
        let (_, _, m) = syntax(&GOOD.replace("[object.sphere]", "[object.cube]"));
        assert!(m.contains("cube"), "{m}");
        assert_eq!(syntax("name = \"t\"\n[camera\n").0, 2);
        let e = parse(GOOD, Path::new("scenes/t.toml")).map(drop).and_then(|()| load(Path::new("scenes/none.toml")));
        assert!(matches!(&e, Err(SceneError::Read { path, .. }) if path == Path::new("scenes/none.toml")), "{e:?}");
        let shown = SceneError::Syntax { path: "t.toml".into(), at: Some((3, 4)), message: "bad".into() }.to_string();
        assert_eq!(shown, "t.toml:3:4: bad");
    }

    #[test]
    fn builtin_scenes_parse() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                load(&path).unwrap_or_else(|e| panic!("{e}"));
                n += 1;
            }
        }
        assert!(n >= 7, "{n} scenes");
    }

    #[test]
    fn cross_field_errors_name_the_table() {
        let e = parse(&GOOD.replace("target = [0.0, 0.0, 0.0]", "target = [0.0, 0.0, 6.0]"), Path::new("t.toml"));
        assert!(
            matches!(&e, Err(SceneError::Invalid { part, problem }) if part == "t.toml: [camera] target - eye" && problem.contains("nonzero")),
            "{e:?}"
        );
    }
}
