//! Rendering a frame with each method, side by side on the same pixels: point sampling,
//! the GPU-style peer, Schilling's method (f64 reference or the core in a format), and
//! ground truth by massive supersampling.

use crate::imaging::Image;
use crate::numeric::formats::{self, Format, TableMode};
use crate::numeric::fragment::FootprintF64;
use crate::numeric::reference;
use crate::scene::cubeface::face_uv;
use crate::scene::hit::Hit;
use crate::scene::shading;
use crate::scene::shapes::intersect;
use crate::scene::world::{Params, World};
use footprint_core::Face;
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use rayon::prelude::*;

/// The ground truth's pixel filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Filter {
    /// Uniform over the pixel square.
    Box,
    /// A tent of radius 1 pixel: weight (1 - |dx|)(1 - |dy|) over [-1, 1]^2.
    Tent,
}

impl Filter {
    /// Name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Filter::Box => "box",
            Filter::Tent => "tent",
        }
    }
}

/// A way to colour a pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// One reflected ray through the pixel centre, level-0 bilinear (the aliased baseline).
    Point,
    /// Finite differences of the reflected vector over 2x2 quads, Vulkan's cube derivative,
    /// N and lod rules, trilinear probes along the larger derivative.
    Gpu,
    /// Schilling's method with the plain f64 reference.
    Reference,
    /// Schilling's method with the core.
    Core(Format, TableMode),
    /// Stratified supersampling with `spp` (a square) sub-pixel rays.
    Supersample(u32, Filter),
}

impl Method {
    /// Name in file names and reports.
    pub fn name(&self) -> String {
        match self {
            Method::Point => "point".into(),
            Method::Gpu => "gpu".into(),
            Method::Reference => "schilling-f64".into(),
            Method::Core(f, t) => format!("schilling-{}-t{}", f.name(), t.name()),
            Method::Supersample(spp, filter) => format!("ss{spp}-{}", filter.name()),
        }
    }
}

/// Per-pixel footprint maps of a Schilling or GPU frame (row 0 at the top; NaN or 0 where
/// the pixel misses the object).
#[derive(Clone, Debug, Default)]
pub struct Maps {
    /// Level of detail.
    pub lod: Vec<f32>,
    /// lambda1 in level-0 texels.
    pub lambda1: Vec<f32>,
    /// lambda2 in level-0 texels.
    pub lambda2: Vec<f32>,
    /// Face code (255: no hit).
    pub face: Vec<u8>,
    /// Major-axis angle in degrees in [0, 180).
    pub angle: Vec<f32>,
    /// Probe count (0: no hit).
    pub probes: Vec<i32>,
    /// Flag bits.
    pub flags: Vec<u16>,
}

/// A rendered frame.
pub struct Frame {
    /// The colours.
    pub image: Image,
    /// Footprint maps (Schilling and GPU methods).
    pub maps: Option<Maps>,
    /// Wall time of the render in seconds.
    pub seconds: f64,
}

/// What one pixel of a footprint method produced.
struct PixelOut {
    colour: [f32; 3],
    fp: Option<FootprintF64>,
}

/// Grey shown where no ray hits the object.
pub const BACKGROUND: [f32; 3] = [0.18, 0.18, 0.18];

/// The reflected ray of eq. 4 (world frame, before the cube's rotation).
fn reflected(v: DVec3, n: DVec3) -> DVec3 {
    shading::reflect(v, n)
}

/// The ray in the cube's frame.
fn to_cube(world: &World, r: DVec3) -> DVec3 {
    world.rotation.map_or(r, |a| a * r)
}

/// The colour of a footprint: the mean of its N trilinear probes.
fn shade(world: &World, fp: &FootprintF64) -> [f32; 3] {
    let probes = shading::probes(fp);
    let mut sum = [0.0f32; 3];
    for (face, uv) in &probes {
        let c = world.env.trilinear(*face, *uv, fp.lod);
        for i in 0..3 {
            sum[i] += c[i];
        }
    }
    let n = probes.len().max(1) as f32;
    sum.map(|s| s / n)
}

/// Runs `pixel` over every pixel, rows in parallel.
fn per_pixel<T: Send>(world: &World, pixel: impl Fn(u32, u32) -> T + Sync) -> Vec<T> {
    let (w, h) = (world.camera.width, world.camera.height);
    (0..h)
        .into_par_iter()
        .flat_map_iter(|y| (0..w).map(move |x| (x, y)).collect::<Vec<_>>())
        .map(|(x, y)| pixel(x, y))
        .collect()
}

/// The seed of the ground truth's jitter (a supersampling ladder uses others).
pub const GROUND_TRUTH_SEED: u64 = 0x5eed;

/// A supersampled frame with its own jitter seed (for the ladder against the ground truth).
pub fn render_supersampled(world: &World, spp: u32, filter: Filter, seed: u64) -> Frame {
    let start = std::time::Instant::now();
    let pixels = per_pixel(world, |x, y| supersample(world, x, y, spp, filter, seed));
    let seconds = start.elapsed().as_secs_f64();
    let mut image = Image::new(world.camera.width, world.camera.height);
    image.pixels = pixels;
    Frame { image, maps: None, seconds }
}

/// Renders a frame with `method`.
pub fn render(world: &World, method: Method, params: &Params) -> Frame {
    let start = std::time::Instant::now();
    let (w, h) = (world.camera.width, world.camera.height);
    let outs: Vec<PixelOut> = match method {
        Method::Point => per_pixel(world, |x, y| PixelOut { colour: point_sample(world, x, y), fp: None }),
        Method::Gpu => gpu_frame(world),
        Method::Reference => per_pixel(world, |x, y| footprint_pixel(world, x, y, params, None)),
        Method::Core(format, table) => {
            per_pixel(world, |x, y| footprint_pixel(world, x, y, params, Some((format, table))))
        }
        Method::Supersample(spp, filter) => per_pixel(world, |x, y| PixelOut {
            colour: supersample(world, x, y, spp, filter, GROUND_TRUTH_SEED),
            fp: None,
        }),
    };
    let seconds = start.elapsed().as_secs_f64();
    let mut image = Image::new(w, h);
    for (i, o) in outs.iter().enumerate() {
        image.pixels[i] = o.colour;
    }
    let maps = outs.iter().any(|o| o.fp.is_some()).then(|| maps(world, &outs));
    Frame { image, maps, seconds }
}

fn maps(world: &World, outs: &[PixelOut]) -> Maps {
    let texels = world.env.face_size() as f64 / 2.0;
    let mut m = Maps::default();
    for o in outs {
        match &o.fp {
            Some(fp) => {
                m.lod.push(fp.lod as f32);
                m.lambda1.push((fp.axes[0] * texels) as f32);
                m.lambda2.push((fp.axes[1] * texels) as f32);
                m.face.push(fp.face);
                m.angle.push(fp.major[1].atan2(fp.major[0]).to_degrees().rem_euclid(180.0) as f32);
                m.probes.push(fp.probes as i32);
                m.flags.push(fp.flags);
            }
            None => {
                m.lod.push(f32::NAN);
                m.lambda1.push(f32::NAN);
                m.lambda2.push(f32::NAN);
                m.face.push(255);
                m.angle.push(f32::NAN);
                m.probes.push(0);
                m.flags.push(0);
            }
        }
    }
    m
}

fn footprint_pixel(world: &World, x: u32, y: u32, params: &Params, core: Option<(Format, TableMode)>) -> PixelOut {
    let Some((f, _)) = world.fragment(x, y, params) else {
        return PixelOut { colour: BACKGROUND, fp: None };
    };
    let fp = match core {
        None => reference::footprint(&f),
        Some((format, table)) => formats::evaluate(&f, world.effects, format, table),
    };
    PixelOut { colour: shade(world, &fp), fp: Some(fp) }
}

/// The perturbed unit normal a sub-ray sees: the exact surface normal with the level-0
/// bump geometry when the scene has a bump map.
fn fine_normal(world: &World, hit: &Hit) -> DVec3 {
    match (&world.bump, world.effects.bump) {
        (Some(b), true) => b.fine_normal(hit),
        _ => hit.normal,
    }
}

/// One ray through raster position (x, y): its colour at level 0, or None on a miss.
fn ray_colour(world: &World, x: f64, y: f64) -> Option<[f32; 3]> {
    let cam = &world.camera;
    let v = cam.view(x, y);
    let hit = intersect(&world.shape, cam.eye, v)?;
    let r = to_cube(world, reflected(v, fine_normal(world, &hit)));
    Some(world.env.bilinear_dir(r, 0))
}

fn point_sample(world: &World, x: u32, y: u32) -> [f32; 3] {
    ray_colour(world, x as f64 + 0.5, y as f64 + 0.5).unwrap_or(BACKGROUND)
}

/// Stratified supersampling of pixel (x, y) with `spp` (a square number) rays.
pub fn supersample(world: &World, x: u32, y: u32, spp: u32, filter: Filter, seed: u64) -> [f32; 3] {
    let n = (spp as f64).sqrt().round().max(1.0) as u32;
    let mut rng = Pcg64::seed_from_u64(seed ^ ((y as u64) << 32 | x as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let mut sum = [0.0f64; 3];
    let mut weight = 0.0;
    for i in 0..n {
        for j in 0..n {
            let sx = (i as f64 + rng.random::<f64>()) / n as f64;
            let sy = (j as f64 + rng.random::<f64>()) / n as f64;
            let (dx, dy, w) = match filter {
                Filter::Box => (sx - 0.5, sy - 0.5, 1.0),
                Filter::Tent => {
                    let (dx, dy) = (2.0 * sx - 1.0, 2.0 * sy - 1.0);
                    (dx, dy, (1.0 - dx.abs()) * (1.0 - dy.abs()))
                }
            };
            let c = ray_colour(world, x as f64 + 0.5 + dx, y as f64 + 0.5 + dy).unwrap_or(BACKGROUND);
            for k in 0..3 {
                sum[k] += w * c[k] as f64;
            }
            weight += w;
        }
    }
    sum.map(|s| (s / weight.max(1e-300)) as f32)
}

/// Whether every ray within one pixel of the centre of (x, y) hits the object: metrics
/// count only such interior pixels, so silhouettes (geometry aliasing) do not mix in.
pub fn interior(world: &World, x: u32, y: u32) -> bool {
    let cam = &world.camera;
    [(0.5, 0.5), (-0.5, -0.5), (1.5, -0.5), (-0.5, 1.5), (1.5, 1.5)]
        .iter()
        .all(|(dx, dy)| intersect(&world.shape, cam.eye, cam.view(x as f64 + dx, y as f64 + dy)).is_some())
}

/// The GPU peer's footprint from the reflected vectors of a pixel and the finite
/// differences across its quad: Vulkan's cube face derivative
/// `du/dx = (d sc/dx - u d|ma|/dx) / |ma|` on the pixel's own face, `P = |d(u,v)| size/2`
/// texels, `N = min(ceil(Pmax / Pmin), max_aniso)`, `lod = log2(Pmax / N)`.
pub struct GpuFootprint {
    /// Face of the pixel's reflected vector.
    pub face: u8,
    /// Its face coordinates.
    pub uv: [f64; 2],
    /// The larger derivative of (u, v), per pixel: the probe line.
    pub axis: [f64; 2],
    /// Probe count.
    pub probes: u32,
    /// Level of detail.
    pub lod: f64,
}

/// The GPU peer's footprint for reflected vector `r` with quad differences `dr_dx`, `dr_dy`.
pub fn gpu_footprint(r: DVec3, dr_dx: DVec3, dr_dy: DVec3, face_size: u32, max_aniso: u32) -> GpuFootprint {
    let (face, uv) = face_uv(r);
    let axes = Face::from_code(face).unwrap_or(Face::PosZ).axes();
    let ma = r[axes.major].abs().max(1e-300);
    let sign_m = if r[axes.major] < 0.0 { -1.0 } else { 1.0 };
    let d = |dr: DVec3| {
        let dma = sign_m * dr[axes.major];
        let du = (axes.s_sign as f64 * dr[axes.s_axis] - uv[0] * dma) / ma;
        let dv = (axes.t_sign as f64 * dr[axes.t_axis] - uv[1] * dma) / ma;
        [du, dv]
    };
    let (dx, dy) = (d(dr_dx), d(dr_dy));
    let texels = face_size as f64 / 2.0;
    let px = dx[0].hypot(dx[1]) * texels;
    let py = dy[0].hypot(dy[1]) * texels;
    let (pmax, pmin, axis) = if px >= py { (px, py, dx) } else { (py, px, dy) };
    let ratio = if pmin > 0.0 { (pmax / pmin).ceil() } else { max_aniso as f64 };
    let probes = ratio.clamp(1.0, max_aniso as f64) as u32;
    let top = face_size.max(1).trailing_zeros() as f64;
    let lod = if pmax > 0.0 { (pmax / probes as f64).log2().clamp(0.0, top) } else { 0.0 };
    GpuFootprint { face, uv, axis, probes, lod }
}

/// The GPU peer over the frame: each pixel's reflected vector (with the bump's mean slope,
/// as a mip-mapped normal map gives), coarse derivatives per 2x2 quad; a quad partner that
/// misses the object is replaced by the pixel on the other side, or the derivative is 0.
fn gpu_frame(world: &World) -> Vec<PixelOut> {
    let (w, h) = (world.camera.width, world.camera.height);
    let params = Params::default();
    let rays: Vec<Option<DVec3>> = per_pixel(world, |x, y| {
        world.fragment(x, y, &params).map(|(f, _)| {
            let n = match (&f.bump, world.effects.bump) {
                (Some(b), true) => shading::bumped_normal(f.n, b),
                _ => f.n,
            };
            to_cube(world, reflected(f.v, n))
        })
    });
    let at = |x: i64, y: i64| -> Option<DVec3> {
        if x < 0 || y < 0 || x >= w as i64 || y >= h as i64 {
            None
        } else {
            rays[(y * w as i64 + x) as usize]
        }
    };
    let diff = |x: i64, y: i64, dx: i64, dy: i64| -> DVec3 {
        // The quad partner along (dx, dy): x ^ 1 in a quad of even origin.
        let (qx, qy) = (x - x.rem_euclid(2), y - y.rem_euclid(2));
        let (a, b) = if dx == 1 { ((qx, y), (qx + 1, y)) } else { ((x, qy), (x, qy + 1)) };
        match (at(a.0, a.1), at(b.0, b.1)) {
            (Some(p), Some(q)) => q - p,
            _ => {
                let (o, p) = ((x - dx, y - dy), (x + dx, y + dy));
                match (at(x, y), at(p.0, p.1), at(o.0, o.1)) {
                    (Some(c), Some(n), _) => n - c,
                    (Some(c), None, Some(m)) => c - m,
                    _ => DVec3::ZERO,
                }
            }
        }
    };
    let size = world.env.face_size();
    (0..(w * h) as i64)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (i % w as i64, i / w as i64);
            let Some(r) = at(x, y) else {
                return PixelOut { colour: BACKGROUND, fp: None };
            };
            // Raster y grows downwards; dv/dy is one pixel up.
            let g = gpu_footprint(r, diff(x, y, 1, 0), -diff(x, y, 0, 1), size, world.max_aniso);
            let mut sum = [0.0f32; 3];
            for k in 0..g.probes {
                let t = (k as f64 + 0.5) / g.probes as f64 - 0.5;
                let uv = [g.uv[0] + t * g.axis[0], g.uv[1] + t * g.axis[1]];
                let c = world.env.trilinear(g.face, uv, g.lod);
                for j in 0..3 {
                    sum[j] += c[j];
                }
            }
            let len = g.axis[0].hypot(g.axis[1]) / 2.0;
            let fp = FootprintF64 {
                face: g.face,
                uv: g.uv,
                k: [0.0; 3],
                axes: [len, len / g.probes as f64],
                major: if len > 0.0 { [g.axis[0] / (2.0 * len), g.axis[1] / (2.0 * len)] } else { [0.0, 1.0] },
                probes: g.probes,
                lod: g.lod,
                flags: 0,
            };
            PixelOut { colour: sum.map(|s| s / g.probes as f32), fp: Some(fp) }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hand-computed GPU case: r = (0.01 x, 0.001 y, 1) on +z gives du/dx = 0.01 and
    /// dv/dy = -0.001 (tc = -ry); at a 512 face Px = 2.56 and Py = 0.256 texels, so
    /// N = ceil(10) = 10 and lod = log2(0.256) < 0 -> 0.
    #[test]
    fn gpu_rules_on_a_hand_computed_case() {
        let r = DVec3::new(0.3, 0.2, 1.0);
        let g = gpu_footprint(r, DVec3::new(0.01, 0.0, 0.0), DVec3::new(0.0, 0.001, 0.0), 512, 16);
        assert_eq!((g.face, g.probes, g.lod), (4, 10, 0.0));
        assert!((g.axis[0] - 0.01).abs() < 1e-12 && g.axis[1].abs() < 1e-12, "{:?}", g.axis);
        // Anisotropy above 16 clamps N; lod = log2(Pmax / 16): Px = 25.6 texels.
        let g = gpu_footprint(r, DVec3::new(0.1, 0.0, 0.0), DVec3::new(0.0, 0.001, 0.0), 512, 16);
        assert_eq!(g.probes, 16);
        assert!((g.lod - (25.6f64 / 16.0).log2()).abs() < 1e-12, "{}", g.lod);
        // A derivative through the major axis: d|ma| enters with -u.
        let g = gpu_footprint(r, DVec3::new(0.0, 0.0, 0.1), DVec3::new(0.0, 0.001, 0.0), 512, 16);
        assert!((g.axis[0] + 0.3 * 0.1).abs() < 1e-12 && (g.axis[1] - 0.2 * 0.1).abs() < 1e-12, "{:?}", g.axis);
    }
}
