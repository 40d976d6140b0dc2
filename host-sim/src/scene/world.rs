//! A scene made ready to render: camera, shape, bump map, cube map, rotation and the effect
//! set the scene calls for. Every file is loaded and checked here, before any pixel.

use super::SceneError;
use crate::imaging::ToneMap;
use crate::numeric::fragment::FragmentF64;
use crate::scene::bump::BumpMap;
use crate::scene::camera::Camera;
use crate::scene::differential::pixel_derivatives;
use crate::scene::envmap::CubeMap;
use crate::scene::file;
use crate::scene::file::{BumpSourceSpec, EnvironmentContent, ObjectSpec, Scene};
use crate::scene::heights::{self, BumpSource};
use crate::scene::hit::Hit;
use crate::scene::mesh::load_obj;
use crate::scene::pattern::Pattern;
use crate::scene::shapes::{intersect, tessellate_torus, Shape};
use footprint_core::EffectSet;
use glam::{DMat3, DVec3};
use std::path::{Path, PathBuf};

/// Everything a frame needs.
pub struct World {
    /// The scene as written.
    pub scene: Scene,
    /// The camera (resolution possibly reduced by `scale`).
    pub camera: Camera,
    /// The reflecting object.
    pub shape: Shape,
    /// The bump map, if the material has one.
    pub bump: Option<BumpMap>,
    /// The environment.
    pub env: CubeMap,
    /// The cube's rotation against the world (v_r' = A v_r), if any.
    pub rotation: Option<DMat3>,
    /// The effect set the scene calls for (or states).
    pub effects: EffectSet,
    /// Maximum anisotropy.
    pub max_aniso: u32,
    /// How the environment's values are shown (HDR maps: Reinhard).
    pub tone_map: ToneMap,
}

fn dvec(v: [f64; 3]) -> DVec3 {
    DVec3::from_array(v)
}

/// The rotation of Euler angles in degrees, applied x first, then y, then z.
pub fn euler_deg(r: [f64; 3]) -> DMat3 {
    DMat3::from_rotation_z(r[2].to_radians())
        * DMat3::from_rotation_y(r[1].to_radians())
        * DMat3::from_rotation_x(r[0].to_radians())
}

/// Builds the world of `scene`, its resolution divided by `downscale` (>= 1).
pub fn build(scene: Scene, downscale: u32) -> Result<World, SceneError> {
    let c = &scene.camera;
    let [w, h] = c.resolution.0;
    let d = downscale.max(1);
    let (w, h) = ((w / d).max(8), (h / d).max(8));
    let camera = Camera::look_at(w, h, c.fov_deg.0, dvec(c.eye), dvec(c.target), dvec(c.up))
        .map_err(|e| e.within(format_args!("{}: [camera]", scene.name)))?;
    let shape = match &scene.object {
        ObjectSpec::Sphere { centre, radius } => Shape::Sphere { centre: dvec(*centre), radius: radius.0 },
        ObjectSpec::Cylinder { base, axis, radius, height } => {
            Shape::Cylinder { base: dvec(*base), axis: dvec(*axis).normalize(), radius: radius.0, height: height.0 }
        }
        ObjectSpec::Torus { centre, axis, major, minor, tessellate } => match tessellate {
            Some([segments, rings]) => Shape::Mesh(tessellate_torus(
                dvec(*centre),
                dvec(*axis).normalize(),
                major.0,
                minor.0,
                segments.0,
                rings.0,
            )),
            None => {
                Shape::Torus { centre: dvec(*centre), axis: dvec(*axis).normalize(), major: major.0, minor: minor.0 }
            }
        },
        ObjectSpec::Plane { point, normal, extent } => {
            Shape::Plane { point: dvec(*point), normal: dvec(*normal).normalize(), extent: extent.0 }
        }
        ObjectSpec::Paraboloid { focus, axis, focal_length, radius } => Shape::Paraboloid {
            focus: dvec(*focus),
            axis: dvec(*axis).normalize(),
            focal_length: focal_length.0,
            radius: radius.0,
        },
        ObjectSpec::Mesh { obj } => Shape::Mesh(load_obj(scene.resolve(obj))?),
    };
    let bump = match &scene.material.bump {
        None => None,
        Some(b) => {
            let source = match &b.source {
                BumpSourceSpec::Waves { amplitude, wavelength, directions, seed } => BumpSource::Waves {
                    amplitude: amplitude.0,
                    wavelength: wavelength.0,
                    directions: directions.0,
                    seed: *seed,
                },
                BumpSourceSpec::Scratches { count, depth, width, seed } => {
                    BumpSource::Scratches { count: count.0, depth: depth.0, width: width.0, seed: *seed }
                }
                BumpSourceSpec::Noise { amplitude, feature_size, seed } => {
                    BumpSource::Noise { amplitude: amplitude.0, feature_size: feature_size.0, seed: *seed }
                }
                BumpSourceSpec::Heightmap { path, height_scale } => {
                    BumpSource::HeightMap { path: scene.resolve(path), height_scale: height_scale.0 }
                }
            };
            Some(heights::build(&source, b.resolution.0, b.texel_size.0)?)
        }
    };
    let (env, tone_map) = match &scene.environment.map {
        EnvironmentContent::Checker { face_size, cells } => {
            (CubeMap::procedural(Pattern::Checker { cells: cells.0 }, face_size.0), ToneMap::Clamp)
        }
        EnvironmentContent::Stripes { face_size, count } => {
            (CubeMap::procedural(Pattern::Stripes { count: count.0 }, face_size.0), ToneMap::Clamp)
        }
        EnvironmentContent::Grid { face_size, lines, width_deg } => {
            (CubeMap::procedural(Pattern::Grid { lines: lines.0, width: width_deg.0 }, face_size.0), ToneMap::Clamp)
        }
        EnvironmentContent::Glyphs { face_size, rows } => {
            (CubeMap::procedural(Pattern::Glyphs { rows: rows.0 }, face_size.0), ToneMap::Clamp)
        }
        EnvironmentContent::Faces { files } => {
            let paths = files.clone().map(|p| scene.resolve(&p));
            (CubeMap::load_faces([&paths[0], &paths[1], &paths[2], &paths[3], &paths[4], &paths[5]])?, ToneMap::Clamp)
        }
        EnvironmentContent::Equirect { file, face_size } => {
            let path = scene.resolve(file);
            let hdr = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("hdr") || e.eq_ignore_ascii_case("exr"));
            (CubeMap::load_equirect(&path, face_size.0)?, if hdr { ToneMap::Reinhard } else { ToneMap::Clamp })
        }
    };
    let rotation = scene.environment.rotation_deg.filter(|r| r.iter().any(|a| *a != 0.0)).map(euler_deg);
    let curved = !matches!(shape, Shape::Plane { .. });
    let effects = match scene.effects {
        Some(e) => EffectSet {
            curvature: e.curvature,
            bump: e.bump && bump.is_some(),
            rotation: e.rotation && rotation.is_some(),
        },
        None => EffectSet { curvature: curved, bump: bump.is_some(), rotation: rotation.is_some() },
    };
    Ok(World { max_aniso: scene.environment.max_aniso.0, scene, camera, shape, bump, env, rotation, effects, tone_map })
}

/// Parameters of Schilling's method that the study varies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Pixel radius rho (K12 = rho^2 D D^T).
    pub pixel_radius: f64,
    /// Scale on K3's 1-sigma weight (bump scenes).
    pub k3_scale: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params { pixel_radius: 1.0, k3_scale: 1.0 }
    }
}

impl World {
    /// The fragment of pixel (px, py): view ray, normal and their pixel derivatives, the bump,
    /// the rotation: each only when the effect set has it.
    pub fn fragment(&self, px: u32, py: u32, params: &Params) -> Option<(FragmentF64, Hit)> {
        let cam = &self.camera;
        let v = cam.view(px as f64 + 0.5, py as f64 + 0.5);
        let hit = intersect(&self.shape, cam.eye, v)?;
        let mut f = FragmentF64::new(v, hit.normal);
        f.dv_dx = cam.right;
        f.dv_dy = cam.up;
        let d = pixel_derivatives(&self.shape, &hit, cam, v, cam.right, cam.up);
        if self.effects.curvature {
            f.dn_dx = d.dn_dx;
            f.dn_dy = d.dn_dy;
        }
        if self.effects.bump {
            if let Some(b) = &self.bump {
                f.bump = Some(b.fragment_bump(&hit, d.dp_dx, d.dp_dy, params.k3_scale));
            }
        }
        if self.effects.rotation {
            f.rotation = self.rotation;
        }
        f.face_size = self.env.face_size();
        f.max_aniso = self.max_aniso;
        f.pixel_radius = params.pixel_radius;
        Some((f, hit))
    }

    /// The fragments of every `stride`-th pixel (row-major) that hits the object.
    pub fn fragments(&self, stride: usize, params: &Params) -> Vec<FragmentF64> {
        let (w, h) = (self.camera.width, self.camera.height);
        (0..(w * h) as usize)
            .step_by(stride.max(1))
            .filter_map(|i| self.fragment(i as u32 % w, i as u32 / w, params).map(|(f, _)| f))
            .collect()
    }
}

/// The built-in scenes' folder.
pub fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

/// The built-in scene files, sorted by name.
pub fn builtin_scenes() -> Result<Vec<PathBuf>, SceneError> {
    let dir = scenes_dir();
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map_err(SceneError::read(&dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    Ok(files)
}

/// Loads and builds every scene before anything renders: one bad file stops the run.
pub fn load_worlds(paths: &[PathBuf], quick: bool) -> Result<Vec<World>, SceneError> {
    paths.iter().map(|p| build(file::load(p)?, if quick { 4 } else { 1 })).collect()
}
