//! One scene's experiment: ground truth (one pixel filter, decision 50), the pixel-radius
//! study, every method side by side with the derived parameters, the core's footprint
//! errors against the f64 reference, and the supersampling ladder.

use crate::experiment::render::{self, Frame, Maps, Method};
use crate::imaging::{self, Image};
use crate::numeric::compare::quantile;
use crate::numeric::formats::{Format, TableMode};
use crate::scene::world::Params;
use crate::scene::world::World;
use footprint_core::Flags;

/// How much work a run does.
#[derive(Clone, Debug)]
pub struct Options {
    /// Ground truth rays per pixel (a square).
    pub ground_truth_spp: u32,
    /// The supersampling ladder (squares, ascending).
    pub ladder: Vec<u32>,
    /// Core formats to render.
    pub formats: Vec<Format>,
    /// Eigenvector modes to render.
    pub tables: Vec<TableMode>,
    /// Pixel radii of the study (the derived one is always added).
    pub radii: Vec<f64>,
    /// K3 weights of the study on bump scenes (the derived one is always added).
    pub k3_scales: Vec<f64>,
    /// Which methods besides the ground truth ([`render::METHOD_NAMES`]).
    pub methods: Vec<String>,
    /// Frames timed per method and per matching supersampling rate (the median is kept).
    pub frames: u32,
    /// Schilling's methods evaluate the footprint once per `tile` x `tile` pixels (1: per
    /// pixel; [`render::render_tiled`]).
    pub tile: u32,
}

impl Options {
    /// The full run: 1024 rays per pixel, ladder 1..1024.
    pub fn full() -> Self {
        Options {
            ground_truth_spp: 1024,
            ladder: vec![1, 4, 16, 64, 256, 1024],
            formats: vec![Format::Fx32, Format::Fx16, Format::F32],
            tables: vec![TableMode::Table10, TableMode::Exact],
            radii: vec![0.5, 0.6, 0.8, 0.9, 1.0],
            k3_scales: vec![1.0, 2.0],
            methods: render::METHOD_NAMES.map(String::from).to_vec(),
            frames: 5,
            tile: 1,
        }
    }

    /// The quick run (tests and CI): 64 rays per pixel, ladder to 64.
    pub fn quick() -> Self {
        Options {
            ground_truth_spp: 64,
            ladder: vec![1, 4, 16, 64],
            formats: vec![Format::Fx32],
            tables: vec![TableMode::Table10, TableMode::Exact],
            radii: vec![0.5, 1.0],
            k3_scales: vec![],
            ..Options::full()
        }
    }
}

/// Quality of one frame against a ground truth.
#[derive(Clone, Copy, Debug, Default)]
pub struct Quality {
    /// PSNR in dB on the sRGB-encoded image (interior pixels).
    pub psnr: f64,
    /// SSIM on the sRGB-encoded image (silhouettes copied from the ground truth).
    pub ssim: f64,
}

/// Mean and max of a frame's texel fetches per pixel over the interior pixels.
#[derive(Clone, Copy, Debug, Default)]
pub struct Fetches {
    /// Mean per pixel.
    pub mean: f64,
    /// Max per pixel.
    pub max: u32,
}

impl Fetches {
    fn of(frame: &Frame, interior: &[bool]) -> Fetches {
        let counted: Vec<u32> = frame.fetches.iter().zip(interior).filter(|(_, i)| **i).map(|(f, _)| *f).collect();
        let mean = counted.iter().map(|f| f64::from(*f)).sum::<f64>() / counted.len().max(1) as f64;
        Fetches { mean, max: counted.into_iter().max().unwrap_or(0) }
    }
}

/// One method's results.
pub struct MethodResult {
    /// The method.
    pub method: Method,
    /// Its frame.
    pub frame: Frame,
    /// Against the ground truth.
    pub quality: Quality,
    /// Texel fetches per interior pixel.
    pub fetches: Fetches,
}

/// One rate of the supersampling ladder.
#[derive(Clone, Copy, Debug)]
pub struct LadderStep {
    /// Rays per pixel.
    pub spp: u32,
    /// PSNR against the ground truth.
    pub psnr: f64,
    /// Seconds per frame (the median of [`Options::frames`] where a method's match).
    pub seconds: f64,
    /// Texel fetches per interior pixel.
    pub fetches: Fetches,
}

/// The supersampling rate that matches a footprint method.
#[derive(Clone, Copy, Debug)]
pub struct Match {
    /// The smallest ladder rate whose PSNR reaches the method's.
    pub spp: u32,
    /// Its time per frame over the method's.
    pub time_ratio: f64,
    /// Its mean texel fetches over the method's.
    pub fetch_ratio: f64,
}

/// The core's footprints against the f64 reference's, per pixel.
#[derive(Clone, Debug, Default)]
pub struct CoreErrors {
    /// Format and table.
    pub name: String,
    /// lod error: max, p99, mean (levels).
    pub lod: [f64; 3],
    /// Pixels whose integer mip level differs.
    pub level_changes: usize,
    /// Major-axis angle error (degrees, mod 180) where lambda1/lambda2 >= 1.5 and the
    /// reference lays more than one probe: p99, max.
    pub angle: [f64; 2],
    /// Pixels whose face differs.
    pub face_mismatches: usize,
    /// Pixels compared.
    pub pixels: usize,
    /// Count of each flag (bit order of method.md 2b).
    pub flags: [usize; 9],
    /// Per-pixel lod error (NaN off the object).
    pub lod_error_map: Vec<f64>,
    /// Per-pixel angle error (NaN where not defined).
    pub angle_error_map: Vec<f64>,
}

/// A scene's whole experiment.
pub struct SceneRun {
    /// Frame size.
    pub size: (u32, u32),
    /// The ground truth (the tent filter).
    pub ground_truth: Frame,
    /// The study: (pixel_radius, k3_scale, PSNR) of Schilling's f64 method.
    pub radius_study: Vec<(f64, f64, f64)>,
    /// The parameters the methods ran with ([`render::derived_params`]).
    pub params: Params,
    /// Every method.
    pub methods: Vec<MethodResult>,
    /// The core against the reference, per format and table.
    pub core_errors: Vec<CoreErrors>,
    /// The ladder against the ground truth.
    pub ladder: Vec<LadderStep>,
    /// Interior pixels (metrics count these).
    pub interior: Vec<bool>,
}

/// Display values with the non-interior pixels taken from the ground truth.
fn masked(img: &Image, gt: &Image, interior: &[bool], world: &World) -> (Vec<[f32; 3]>, Vec<[f32; 3]>) {
    let a = imaging::display(img, world.tone_map);
    let b = imaging::display(gt, world.tone_map);
    let a = a.iter().zip(&b).zip(interior).map(|((p, q), i)| if *i { *p } else { *q }).collect();
    (a, b)
}

/// PSNR (interior pixels only) and SSIM (silhouettes replaced by the ground truth).
pub fn quality(img: &Image, gt: &Image, interior: &[bool], world: &World) -> Quality {
    let (a, b) = masked(img, gt, interior, world);
    let pick = |v: &[[f32; 3]]| v.iter().zip(interior).filter(|(_, i)| **i).map(|(p, _)| *p).collect::<Vec<_>>();
    let psnr = imaging::psnr(&pick(&a), &pick(&b));
    let ssim = imaging::ssim(&a, &b, img.width, img.height);
    Quality { psnr, ssim }
}

fn core_errors(name: String, core: &Maps, reference: &Maps) -> CoreErrors {
    let mut e = CoreErrors { name, ..CoreErrors::default() };
    let (mut lods, mut angles) = (Vec::new(), Vec::new());
    for i in 0..reference.lod.len() {
        if reference.face[i] == 255 || core.face[i] == 255 {
            e.lod_error_map.push(f64::NAN);
            e.angle_error_map.push(f64::NAN);
            continue;
        }
        e.pixels += 1;
        for (bit, count) in e.flags.iter_mut().enumerate() {
            *count += usize::from(core.flags[i] & (1 << bit) != 0);
        }
        if core.face[i] != reference.face[i] {
            e.face_mismatches += 1;
        }
        let dl = (core.lod[i] as f64 - reference.lod[i] as f64).abs();
        lods.push(dl);
        e.lod_error_map.push(dl);
        e.level_changes += usize::from(core.lod[i].floor() != reference.lod[i].floor());
        // r1 steers the probes only where there is more than one (method.md step 10).
        let anisotropic = reference.lambda1[i] >= 1.5 * reference.lambda2[i] && reference.probes[i] > 1;
        if anisotropic {
            let d = (core.angle[i] as f64 - reference.angle[i] as f64).rem_euclid(180.0);
            let d = d.min(180.0 - d);
            angles.push(d);
            e.angle_error_map.push(d);
        } else {
            e.angle_error_map.push(f64::NAN);
        }
    }
    let mean = if lods.is_empty() { 0.0 } else { lods.iter().sum::<f64>() / lods.len() as f64 };
    e.lod = [quantile(&mut lods.clone(), 1.0), quantile(&mut lods, 0.99), mean];
    e.angle = [quantile(&mut angles.clone(), 0.99), quantile(&mut angles, 1.0)];
    e
}

/// The methods `opts` asks for (names of [`render::METHOD_NAMES`]).
fn methods(opts: &Options) -> Vec<Method> {
    let mut m = Vec::new();
    for name in &opts.methods {
        let each = |kind: fn(Format, TableMode) -> Method| {
            opts.formats.iter().flat_map(move |f| opts.tables.iter().map(move |t| kind(*f, *t)))
        };
        match name.as_str() {
            "point" => m.push(Method::Point),
            "gpu" => m.push(Method::Gpu),
            "reference" => m.push(Method::Reference),
            "ellipse" => m.extend(each(Method::Elliptical)),
            "core" => m.extend(each(Method::Core)),
            _ => {}
        }
    }
    m
}

/// `values` with `derived` added, ascending, without repeats.
fn with_derived(values: &[f64], derived: f64) -> Vec<f64> {
    let mut v: Vec<f64> = values.iter().copied().chain([derived]).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// [`render::interior`] of every pixel, row-major.
pub fn interior_mask(world: &World) -> Vec<bool> {
    let (w, h) = (world.camera.width, world.camera.height);
    (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| render::interior(world, x, y)).collect()
}

/// Runs the experiment; `progress` is told each step's name.
pub fn run(world: &World, opts: &Options, progress: &dyn Fn(&str)) -> SceneRun {
    let (w, h) = (world.camera.width, world.camera.height);
    progress("interior mask");
    let interior = interior_mask(world);
    progress("ground truth");
    let gt = render::render(world, Method::Supersample(opts.ground_truth_spp), &Params::default(), 1);
    let params = render::derived_params();
    let k3s = if world.effects.bump { with_derived(&opts.k3_scales, params.k3_scale) } else { vec![params.k3_scale] };
    let mut study = Vec::new();
    for &pixel_radius in &with_derived(&opts.radii, params.pixel_radius) {
        for &k3_scale in &k3s {
            progress(&format!("study rho {pixel_radius:.3} k3 {k3_scale:.3}"));
            let f = render::render(world, Method::Reference, &Params { pixel_radius, k3_scale }, 1);
            study.push((pixel_radius, k3_scale, quality(&f.image, &gt.image, &interior, world).psnr));
        }
    }
    let mut results = Vec::new();
    for m in methods(opts) {
        progress(&m.name());
        let (frame, _) = render::render_tiled(world, m, &params, opts.frames, opts.tile);
        let quality = quality(&frame.image, &gt.image, &interior, world);
        let fetches = Fetches::of(&frame, &interior);
        results.push(MethodResult { method: m, frame, quality, fetches });
    }
    let reference_maps = results.iter().find(|r| r.method == Method::Reference).and_then(|r| r.frame.maps.clone());
    let core_errors = match &reference_maps {
        Some(rm) => results
            .iter()
            .filter_map(|r| match (&r.method, &r.frame.maps) {
                (Method::Core(..), Some(m)) => Some(core_errors(r.method.name(), m, rm)),
                _ => None,
            })
            .collect(),
        None => Vec::new(),
    };
    let mut ladder = Vec::new();
    for &spp in &opts.ladder {
        progress(&format!("ladder {spp} spp"));
        let f = render::render_supersampled(world, spp, 0xabc0 + spp as u64, 1);
        let psnr = quality(&f.image, &gt.image, &interior, world).psnr;
        ladder.push(LadderStep { spp, psnr, seconds: f.seconds, fetches: Fetches::of(&f, &interior) });
    }
    // The rates that match a footprint method are timed as the methods are.
    let matched: Vec<u32> = results
        .iter()
        .filter(|r| r.frame.maps.is_some())
        .filter_map(|r| first_match(&ladder, r.quality.psnr))
        .collect();
    for step in ladder.iter_mut().filter(|s| matched.contains(&s.spp)) {
        progress(&format!("timing {} spp", step.spp));
        step.seconds = render::render_supersampled(world, step.spp, 0xabc0 + step.spp as u64, opts.frames).seconds;
    }
    SceneRun {
        size: (w, h),
        ground_truth: gt,
        radius_study: study,
        params,
        methods: results,
        core_errors,
        ladder,
        interior,
    }
}

/// The smallest ladder rate whose PSNR reaches `psnr`.
fn first_match(ladder: &[LadderStep], psnr: f64) -> Option<u32> {
    ladder.iter().find(|s| s.psnr >= psnr).map(|s| s.spp)
}

impl SceneRun {
    /// The method's result, if it ran.
    pub fn result(&self, m: Method) -> Option<&MethodResult> {
        self.methods.iter().find(|r| r.method == m)
    }

    /// The supersampling rate that reaches method `m`'s PSNR, with its time and fetch ratios
    /// (None if `m` did not run or no rate reaches it).
    pub fn matching(&self, m: Method) -> Option<Match> {
        let r = self.result(m)?;
        let spp = first_match(&self.ladder, r.quality.psnr)?;
        let step = self.ladder.iter().find(|s| s.spp == spp)?;
        Some(Match {
            spp,
            time_ratio: step.seconds / r.frame.seconds.max(1e-9),
            fetch_ratio: step.fetches.mean / r.fetches.mean.max(1e-9),
        })
    }

    /// The flag names and their counts for a core run.
    pub fn flag_summary(e: &CoreErrors) -> String {
        let parts: Vec<String> = Flags::ALL
            .iter()
            .enumerate()
            .filter(|(i, _)| e.flags[*i] > 0)
            .map(|(i, (_, n))| format!("{n} {}", e.flags[i]))
            .collect();
        if parts.is_empty() {
            "none".into()
        } else {
            parts.join(", ")
        }
    }
}
