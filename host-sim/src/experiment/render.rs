//! Rendering a frame with each method, side by side on the same pixels: point sampling,
//! the GPU-style peer, Schilling's method (f64 reference or the core in a format), and
//! ground truth by massive supersampling.

use crate::imaging::Image;
use crate::numeric::formats::{self, Format, TableMode};
use crate::numeric::fragment::{FootprintF64, FragmentF64};
use crate::numeric::reference;
use crate::scene::cubeface::face_uv;
use crate::scene::hit::Hit;
use crate::scene::shading;
use crate::scene::shapes::intersect;
use crate::scene::world::{Params, World};
use footprint_core::{Face, Flags};
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use rayon::prelude::*;

/// The ground truth's pixel filter, the same for every scene and method (decision 50): a
/// tent of radius 1 pixel, weight (1 - |dx|)(1 - |dy|) over [-1, 1]^2.
pub const FILTER: &str = "tent of radius 1 pixel";

/// The filter's variance per pixel axis: 2 int_0^1 x^2 (1 - x) dx = 1/6.
pub const FILTER_VARIANCE: f64 = 1.0 / 6.0;

/// Schilling's parameters derived from the filter (decision 50): the paper's N equal probes
/// over +-lambda1 have variance lambda1^2/3 along the axis, lambda1 = rho |D r1| with K12 =
/// rho^2 D D^T, so rho^2/3 = 1/6 gives rho = sqrt(1/2); K3 is the slopes' 1-sigma
/// covariance, so its weight w needs w^2/3 = 1: w = sqrt(3).
pub fn derived_params() -> Params {
    Params { pixel_radius: (3.0 * FILTER_VARIANCE).sqrt(), k3_scale: 3f64.sqrt() }
}

/// The method names of `--method`, one per kind (`core` and `ellipse` in each format and
/// table asked for).
pub const METHOD_NAMES: [&str; 5] = ["point", "gpu", "reference", "ellipse", "core"];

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
    /// The elliptical probe rule (decisions 51, 59) on the core's footprint.
    Elliptical(Format, TableMode),
    /// Stratified supersampling with `spp` (a square) sub-pixel rays, the tent filter.
    Supersample(u32),
}

/// Where a Schilling method's footprint comes from and how it is probed.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Schilling {
    /// The core in a format and table, or (None) the f64 reference.
    core: Option<(Format, TableMode)>,
    /// The elliptical probes of decisions 51 and 59 instead of the paper's rule.
    elliptical: bool,
}

impl Method {
    /// The footprint source of Schilling's methods (None for the others).
    fn schilling(self) -> Option<Schilling> {
        match self {
            Method::Reference => Some(Schilling { core: None, elliptical: false }),
            Method::Core(f, t) => Some(Schilling { core: Some((f, t)), elliptical: false }),
            Method::Elliptical(f, t) => Some(Schilling { core: Some((f, t)), elliptical: true }),
            Method::Point | Method::Gpu | Method::Supersample(_) => None,
        }
    }

    /// Name in file names and reports.
    pub fn name(&self) -> String {
        match self {
            Method::Point => "point".into(),
            Method::Gpu => "gpu".into(),
            Method::Reference => "schilling-f64".into(),
            Method::Core(f, t) => format!("schilling-{}-t{}", f.name(), t.name()),
            Method::Elliptical(f, t) => format!("ellipse-{}-t{}", f.name(), t.name()),
            Method::Supersample(spp) => format!("ss{spp}"),
        }
    }
}

/// Per-pixel footprint maps of a footprint method's frame (row 0 at the top; NaN, 255 or 0
/// where the pixel misses the object); `report::MAPS` gives each one's meaning and unit.
#[derive(Clone, Debug, Default)]
pub struct Maps {
    /// Level of detail (levels).
    pub lod: Vec<f32>,
    /// Semi-axes lambda1, lambda2 of K in level-0 texels (Schilling's methods; empty for the
    /// GPU peer, which has no ellipse).
    pub lambda1: Vec<f32>,
    /// See `lambda1`.
    pub lambda2: Vec<f32>,
    /// Half the probe line: from the centre to the outermost probe plus half a spacing, in
    /// level-0 texels (Schilling: lambda1; GPU: Pmax/2).
    pub half_line: Vec<f32>,
    /// Face code (255: no hit).
    pub face: Vec<u8>,
    /// Probe line's angle in degrees in [0, 180).
    pub angle: Vec<f32>,
    /// Probe count (0: no hit).
    pub probes: Vec<i32>,
    /// Texel fetches.
    pub fetches: Vec<i32>,
    /// Flag bits.
    pub flags: Vec<u16>,
}

/// A rendered frame.
pub struct Frame {
    /// The colours.
    pub image: Image,
    /// Footprint maps (Schilling and GPU methods).
    pub maps: Option<Maps>,
    /// Texel fetches per pixel (0 off the object).
    pub fetches: Vec<u32>,
    /// Wall time of the render in seconds (the median over the frames timed).
    pub seconds: f64,
}

/// One pixel's footprint as the maps show it.
struct MapPixel {
    face: u8,
    lod: f64,
    /// Semi-axes in face units (Schilling's methods).
    axes: Option<[f64; 2]>,
    /// Half the probe line in face units.
    half_line: f64,
    /// Unit direction of the probe line.
    major: [f64; 2],
    probes: u32,
    flags: u16,
}

impl MapPixel {
    fn schilling(fp: &FootprintF64) -> MapPixel {
        MapPixel {
            face: fp.face,
            lod: fp.lod,
            axes: Some(fp.axes),
            half_line: fp.axes[0],
            major: fp.major,
            probes: fp.probes,
            flags: fp.flags,
        }
    }
}

/// What one pixel produced.
struct PixelOut {
    colour: [f32; 3],
    fetches: u32,
    map: Option<MapPixel>,
}

impl PixelOut {
    fn missed() -> PixelOut {
        PixelOut { colour: BACKGROUND, fetches: 0, map: None }
    }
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

/// The colour of a footprint by the paper's rule: the mean of its N trilinear probes, and
/// the texel fetches.
fn shade(world: &World, fp: &FootprintF64) -> ([f32; 3], u32) {
    let probes = shading::probes(fp);
    let mut sum = [0.0f32; 3];
    for (face, uv) in &probes {
        let c = world.env.trilinear(*face, *uv, fp.lod);
        for i in 0..3 {
            sum[i] += c[i];
        }
    }
    let n = probes.len().max(1) as f32;
    (sum.map(|s| s / n), probes.len() as u32 * world.env.trilinear_fetches(fp.lod))
}

/// The colour of a footprint by the elliptical rule (decisions 51, 59), its fetches and map.
fn shade_elliptical(world: &World, fp: &FootprintF64) -> PixelOut {
    let size = world.env.face_size();
    let e = shading::elliptical_probes(fp, size, world.max_aniso);
    let mut sum = [0.0f64; 3];
    for (face, uv, w) in &e.probes {
        let c = world.env.trilinear(*face, *uv, e.lod);
        for i in 0..3 {
            sum[i] += w * f64::from(c[i]);
        }
    }
    let n = e.probes.len() as u32;
    let texels = f64::from(size) / 2.0;
    let map = MapPixel {
        lod: e.lod,
        half_line: e.spacing * f64::from(n / e.rows) / 2.0 / texels,
        probes: n,
        ..MapPixel::schilling(fp)
    };
    PixelOut { colour: sum.map(|c| c as f32), fetches: n * world.env.trilinear_fetches(e.lod), map: Some(map) }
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

/// The texel fetches of one supersampling ray (a level-0 bilinear lookup).
pub const RAY_FETCHES: u32 = 4;

/// The median of `frames` (at least 1) timings of `render`, and its last output.
pub fn timed<T>(frames: u32, mut render: impl FnMut() -> T) -> (T, f64) {
    let mut seconds = Vec::new();
    let mut out = None;
    for _ in 0..frames.max(1) {
        let start = std::time::Instant::now();
        out = Some(render());
        seconds.push(start.elapsed().as_secs_f64());
    }
    seconds.sort_by(f64::total_cmp);
    let median = seconds[seconds.len() / 2];
    (out.unwrap_or_else(|| unreachable!("at least one frame")), median)
}

/// A supersampled frame with its own jitter seed (for the ladder against the ground truth),
/// timed over `frames` frames.
pub fn render_supersampled(world: &World, spp: u32, seed: u64, frames: u32) -> Frame {
    let (pixels, seconds) = timed(frames, || per_pixel(world, |x, y| supersample(world, x, y, spp, seed)));
    let fetches = pixels.iter().map(|(_, hits)| hits * RAY_FETCHES).collect();
    let mut image = Image::new(world.camera.width, world.camera.height);
    image.pixels = pixels.into_iter().map(|(c, _)| c).collect();
    Frame { image, maps: None, fetches, seconds }
}

/// Renders a frame with `method`, timed over `frames` frames.
pub fn render(world: &World, method: Method, params: &Params, frames: u32) -> Frame {
    if let Method::Supersample(spp) = method {
        return render_supersampled(world, spp, GROUND_TRUTH_SEED, frames);
    }
    let (outs, seconds): (Vec<PixelOut>, f64) = timed(frames, || match (method, method.schilling()) {
        (_, Some(s)) => per_pixel(world, |x, y| footprint_pixel(world, x, y, params, s)),
        (Method::Gpu, None) => gpu_frame(world),
        (Method::Point, None) => per_pixel(world, |x, y| point_sample(world, x, y)),
        (_, None) => unreachable!("supersampling is rendered above"),
    });
    frame(world, &outs, seconds)
}

/// The frame of per-pixel outputs (row-major) rendered in `seconds`.
fn frame(world: &World, outs: &[PixelOut], seconds: f64) -> Frame {
    let mut image = Image::new(world.camera.width, world.camera.height);
    for (i, o) in outs.iter().enumerate() {
        image.pixels[i] = o.colour;
    }
    let maps = outs.iter().any(|o| o.map.is_some()).then(|| maps(world, outs));
    Frame { image, maps, fetches: outs.iter().map(|o| o.fetches).collect(), seconds }
}

fn maps(world: &World, outs: &[PixelOut]) -> Maps {
    let texels = world.env.face_size() as f64 / 2.0;
    let ellipse = outs.iter().any(|o| o.map.as_ref().is_some_and(|m| m.axes.is_some()));
    let mut m = Maps::default();
    for o in outs {
        match &o.map {
            Some(p) => {
                m.lod.push(p.lod as f32);
                if ellipse {
                    let axes = p.axes.unwrap_or([f64::NAN; 2]);
                    m.lambda1.push((axes[0] * texels) as f32);
                    m.lambda2.push((axes[1] * texels) as f32);
                }
                m.half_line.push((p.half_line * texels) as f32);
                m.face.push(p.face);
                m.angle.push(p.major[1].atan2(p.major[0]).to_degrees().rem_euclid(180.0) as f32);
                m.probes.push(p.probes as i32);
                m.flags.push(p.flags);
            }
            None => {
                m.lod.push(f32::NAN);
                if ellipse {
                    m.lambda1.push(f32::NAN);
                    m.lambda2.push(f32::NAN);
                }
                m.half_line.push(f32::NAN);
                m.face.push(255);
                m.angle.push(f32::NAN);
                m.probes.push(0);
                m.flags.push(0);
            }
        }
        m.fetches.push(o.fetches as i32);
    }
    m
}

/// A Schilling pixel: the footprint from the reference or the core, its probes by the
/// paper's rule or decisions 51 and 59's.
fn footprint_pixel(world: &World, x: u32, y: u32, params: &Params, s: Schilling) -> PixelOut {
    match world.fragment(x, y, params) {
        Some((f, _)) => shaded(world, &evaluated(world, &f, s), s),
        None => PixelOut::missed(),
    }
}

/// The footprint of fragment `f` from the source of `s` (one evaluation).
fn evaluated(world: &World, f: &FragmentF64, s: Schilling) -> FootprintF64 {
    match s.core {
        None => reference::footprint(f),
        Some((format, table)) => formats::evaluate(f, world.effects, format, table),
    }
}

/// A footprint's pixel: its probes by the rule of `s`.
fn shaded(world: &World, fp: &FootprintF64, s: Schilling) -> PixelOut {
    if s.elliptical {
        return shade_elliptical(world, fp);
    }
    let (colour, fetches) = shade(world, fp);
    PixelOut { colour, fetches, map: Some(MapPixel::schilling(fp)) }
}

/// The largest tile of the tile mode, in pixels.
pub const MAX_TILE: u32 = 256;

/// The flags under which a footprint's K is not comparable with its neighbours' (decision
/// 60): the defined outputs of saturated, degenerate and div_guard, the substituted frame of
/// frame_fallback, the tie-broken face of face_tie.
const INCOMPARABLE: u16 =
    Flags::SATURATED.0 | Flags::DEGENERATE.0 | Flags::FRAME_FALLBACK.0 | Flags::FACE_TIE.0 | Flags::DIV_GUARD.0;

/// What the tile mode evaluated over a frame (decision 60).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TileCount {
    /// Pixels that hit the object.
    pub pixels: usize,
    /// Footprint evaluations: the tile corners that hit the object plus the fallbacks.
    pub evaluations: usize,
    /// Pixels between corners evaluated on their own: a corner of nonzero weight misses the
    /// object, is flagged incomparable or lies on another face than the pixel's ray.
    pub fallbacks: usize,
}

impl TileCount {
    /// Footprint evaluations per object pixel (1 when every pixel is evaluated).
    pub fn evaluations_per_pixel(&self) -> f64 {
        self.evaluations as f64 / self.pixels.max(1) as f64
    }

    /// The share of object pixels that fell back to their own evaluation.
    pub fn fallback_share(&self) -> f64 {
        self.fallbacks as f64 / self.pixels.max(1) as f64
    }
}

/// The footprints of the tile corners, pixels (i step, j step) for i < cols and j < rows,
/// row-major; None where a corner misses the object. The last row and column lie at or
/// beyond the raster's edge so that every pixel has four corners.
struct Corners {
    step: u32,
    cols: u32,
    footprints: Vec<Option<FootprintF64>>,
}

impl Corners {
    /// Every corner of `world`'s raster for tiles of `step` pixels, evaluated by `s`.
    fn evaluated(world: &World, params: &Params, s: Schilling, step: u32) -> Corners {
        let span = |pixels: u32| pixels.saturating_sub(1) / step + 2;
        let (cols, rows) = (span(world.camera.width), span(world.camera.height));
        let footprints = (0..cols * rows)
            .into_par_iter()
            .map(|i| world.fragment(i % cols * step, i / cols * step, params).map(|(f, _)| evaluated(world, &f, s)))
            .collect();
        Corners { step, cols, footprints }
    }

    /// The corner at pixel (x, y), if (x, y) is one.
    fn at(&self, x: u32, y: u32) -> Option<Option<&FootprintF64>> {
        (x % self.step == 0 && y % self.step == 0)
            .then(|| self.footprints[(y / self.step * self.cols + x / self.step) as usize].as_ref())
    }

    /// K at pixel (x, y), bilinear in the pixel position between its tile's corners (face
    /// units); None where a corner of nonzero weight misses the object, is flagged
    /// [`INCOMPARABLE`] or lies on another face than `face`.
    fn interpolated_k(&self, x: u32, y: u32, face: u8) -> Option<[f64; 3]> {
        let (i, j) = (x / self.step, y / self.step);
        let t = f64::from(x % self.step) / f64::from(self.step);
        let s = f64::from(y % self.step) / f64::from(self.step);
        let mut k = [0.0; 3];
        for (di, dj, weight) in
            [(0, 0, (1.0 - t) * (1.0 - s)), (1, 0, t * (1.0 - s)), (0, 1, (1.0 - t) * s), (1, 1, t * s)]
        {
            if weight == 0.0 {
                continue;
            }
            let corner = self.footprints[((j + dj) * self.cols + i + di) as usize].as_ref()?;
            if corner.face != face || corner.flags & INCOMPARABLE != 0 {
                return None;
            }
            for (k, c) in k.iter_mut().zip(corner.k) {
                *k += weight * c;
            }
        }
        Some(k)
    }
}

/// A pixel of a tiled frame, and whether it fell back to its own evaluation. A corner pixel
/// takes the corner's footprint; any other takes its own centre ray (steps 1-3 and the face
/// of section 1), K interpolated from the corners, steps 9-10 in f64 with det K = ac - b^2.
fn tiled_pixel(world: &World, x: u32, y: u32, params: &Params, s: Schilling, corners: &Corners) -> (PixelOut, bool) {
    if let Some(corner) = corners.at(x, y) {
        return (corner.map_or_else(PixelOut::missed, |fp| shaded(world, fp, s)), false);
    }
    let Some((f, _)) = world.fragment(x, y, params) else {
        return (PixelOut::missed(), false);
    };
    let shape = reference::centre(&f)
        .filter(|c| c.flags.0 & INCOMPARABLE == 0)
        .and_then(|c| corners.interpolated_k(x, y, c.face).map(|k| (c, k)));
    match shape {
        Some((c, k)) => {
            let det = k[0] * k[2] - k[1] * k[1];
            (shaded(world, &reference::shaped(c.face, c.uv, k, det, f.face_size, f.max_aniso, c.flags), s), false)
        }
        None => (shaded(world, &evaluated(world, &f, s), s), true),
    }
}

/// [`render`] in the tile mode (decision 60): Schilling's footprint evaluated once per tile
/// corner, every `tile` pixels in x and y, the corners shared between tiles, and K
/// interpolated for the pixels between; each pixel keeps its own probe centre. Returns the
/// counts for Schilling's methods; `tile` <= 1 and the other methods render per pixel.
pub fn render_tiled(
    world: &World,
    method: Method,
    params: &Params,
    frames: u32,
    tile: u32,
) -> (Frame, Option<TileCount>) {
    let Some(s) = method.schilling() else {
        return (render(world, method, params, frames), None);
    };
    if tile <= 1 {
        let frame = render(world, method, params, frames);
        let pixels = frame.maps.as_ref().map_or(0, |m| m.face.iter().filter(|f| **f != 255).count());
        return (frame, Some(TileCount { pixels, evaluations: pixels, fallbacks: 0 }));
    }
    let ((outs, corners), seconds) = timed(frames, || {
        let corners = Corners::evaluated(world, params, s, tile);
        (per_pixel(world, |x, y| tiled_pixel(world, x, y, params, s, &corners)), corners)
    });
    let fallbacks = outs.iter().filter(|(_, fell_back)| *fell_back).count();
    let count = TileCount {
        pixels: outs.iter().filter(|(o, _)| o.map.is_some()).count(),
        evaluations: corners.footprints.iter().flatten().count() + fallbacks,
        fallbacks,
    };
    let outs: Vec<PixelOut> = outs.into_iter().map(|(o, _)| o).collect();
    (frame(world, &outs, seconds), Some(count))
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

fn point_sample(world: &World, x: u32, y: u32) -> PixelOut {
    match ray_colour(world, x as f64 + 0.5, y as f64 + 0.5) {
        Some(colour) => PixelOut { colour, fetches: RAY_FETCHES, map: None },
        None => PixelOut::missed(),
    }
}

/// Stratified supersampling of pixel (x, y) with `spp` (a square number) rays weighted by
/// the tent filter: the colour and the rays that hit the object.
pub fn supersample(world: &World, x: u32, y: u32, spp: u32, seed: u64) -> ([f32; 3], u32) {
    let n = (spp as f64).sqrt().round().max(1.0) as u32;
    let mut rng = Pcg64::seed_from_u64(seed ^ ((y as u64) << 32 | x as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let mut sum = [0.0f64; 3];
    let (mut weight, mut hits) = (0.0, 0);
    for i in 0..n {
        for j in 0..n {
            let dx = 2.0 * (i as f64 + rng.random::<f64>()) / n as f64 - 1.0;
            let dy = 2.0 * (j as f64 + rng.random::<f64>()) / n as f64 - 1.0;
            let w = (1.0 - dx.abs()) * (1.0 - dy.abs());
            let c = match ray_colour(world, x as f64 + 0.5 + dx, y as f64 + 0.5 + dy) {
                Some(c) => {
                    hits += 1;
                    c
                }
                None => BACKGROUND,
            };
            for k in 0..3 {
                sum[k] += w * c[k] as f64;
            }
            weight += w;
        }
    }
    (sum.map(|s| (s / weight.max(1e-300)) as f32), hits)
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
/// as a mip-mapped normal map gives), fine derivatives per 2x2 quad (each pixel's own row
/// and column of its quad); a quad partner that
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
                return PixelOut::missed();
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
            // The probes span +-|axis|/2: Pmax/2 texels.
            let half_line = g.axis[0].hypot(g.axis[1]) / 2.0;
            let major = if half_line > 0.0 { g.axis.map(|a| a / (2.0 * half_line)) } else { [0.0, 1.0] };
            let map = MapPixel { face: g.face, lod: g.lod, axes: None, half_line, major, probes: g.probes, flags: 0 };
            let fetches = g.probes * world.env.trilinear_fetches(g.lod);
            PixelOut { colour: sum.map(|s| s / g.probes as f32), fetches, map: Some(map) }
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

    /// A corner grid of `step`-pixel tiles, 3 x 3 corners, with K affine in the pixel
    /// position and every corner on face `faces(i, j)`.
    fn grid(step: u32, k: impl Fn(f64, f64) -> [f64; 3], faces: impl Fn(u32, u32) -> u8) -> Corners {
        let footprints = (0..9)
            .map(|n| {
                let (i, j) = (n % 3, n / 3);
                Some(FootprintF64 {
                    face: faces(i, j),
                    uv: [0.0; 2],
                    k: k(f64::from(i * step), f64::from(j * step)),
                    axes: [0.0; 2],
                    major: [0.0, 1.0],
                    probes: 1,
                    lod: 0.0,
                    flags: 0,
                })
            })
            .collect();
        Corners { step, cols: 3, footprints }
    }

    /// Bilinear interpolation is exact for a K affine in the pixel position: every pixel of
    /// both tiles gets the affine value to rounding.
    #[test]
    fn interpolation_is_exact_for_affine_k() {
        let affine =
            |x: f64, y: f64| [1e-5 + 3e-7 * x - 2e-7 * y, -4e-7 + 1e-8 * x + 5e-8 * y, 2e-5 - 1e-7 * x + 6e-7 * y];
        let corners = grid(8, affine, |_, _| 4);
        for (x, y) in (0..16).flat_map(|x| (0..16).map(move |y| (x, y))) {
            let got = corners.interpolated_k(x, y, 4).expect("comparable corners");
            let want = affine(f64::from(x), f64::from(y));
            for (g, w) in got.iter().zip(want) {
                // A few units in the last place of K's largest entry (~2.6e-5).
                assert!((g - w).abs() <= 1e-19, "({x}, {y}): {got:?} vs {want:?}");
            }
        }
    }

    /// A tile with a corner on another face, or a flagged corner, has no interpolated K,
    /// except where that corner's weight is 0 (the tile's edges away from it).
    #[test]
    fn corners_on_another_face_or_flagged_are_not_interpolated() {
        let k = [2f64.powi(-16), 0.0, 2f64.powi(-16)];
        let mut corners = grid(4, |_, _| k, |i, j| if (i, j) == (1, 1) { 0 } else { 4 });
        assert_eq!(corners.interpolated_k(1, 1, 4), None);
        assert_eq!(corners.interpolated_k(1, 0, 4), Some(k));
        assert_eq!(corners.interpolated_k(6, 6, 0), None);
        corners.footprints[4] = corners.footprints[0].map(|fp| FootprintF64 { flags: Flags::FACE_TIE.0, ..fp });
        assert_eq!(corners.interpolated_k(1, 1, 4), None);
        assert_eq!(corners.interpolated_k(0, 1, 4), Some(k));
        corners.footprints[4] = None;
        assert_eq!(corners.interpolated_k(3, 3, 4), None);
    }
}
