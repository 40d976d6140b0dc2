//! One scene's experiment: ground truth, the pixel-radius study, every method side by side,
//! the core's footprint errors against the f64 reference, and the supersampling ladder.

use crate::experiment::render::{self, Filter, Frame, Maps, Method};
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
    /// Pixel radii of the study.
    pub radii: Vec<f64>,
    /// K3 weights of the study (bump scenes).
    pub k3_scales: Vec<f64>,
    /// Which methods besides the ground truth (point, gpu, reference, core).
    pub methods: Vec<String>,
}

impl Options {
    /// The full run: 1024 rays per pixel, ladder 1..1024.
    pub fn full() -> Self {
        Options {
            ground_truth_spp: 1024,
            ladder: vec![1, 4, 16, 64, 256, 1024],
            formats: vec![Format::Fx32, Format::Fx16, Format::F32],
            tables: vec![TableMode::Table10, TableMode::Exact],
            radii: vec![0.5, 0.75, 1.0],
            k3_scales: vec![0.5, 1.0, 2.0],
            methods: ["point", "gpu", "reference", "core"].map(String::from).to_vec(),
        }
    }

    /// The quick run (tests and CI): 64 rays per pixel, ladder to 64.
    pub fn quick() -> Self {
        Options {
            ground_truth_spp: 64,
            ladder: vec![1, 4, 16, 64],
            formats: vec![Format::Fx32],
            tables: vec![TableMode::Table10, TableMode::Exact],
            radii: vec![0.5, 0.75, 1.0],
            k3_scales: vec![1.0],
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

/// One method's results.
pub struct MethodResult {
    /// The method.
    pub method: Method,
    /// Its frame.
    pub frame: Frame,
    /// Against the box and the tent ground truth.
    pub quality: [Quality; 2],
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
    /// The ground truths (box, tent).
    pub ground_truth: [Frame; 2],
    /// The study: (pixel_radius, k3_scale, PSNR box, PSNR tent).
    pub radius_study: Vec<(f64, f64, f64, f64)>,
    /// The parameters the methods ran with (the study's best) and the filter they won on.
    pub best: (Params, Filter),
    /// Every method.
    pub methods: Vec<MethodResult>,
    /// The core against the reference, per format and table.
    pub core_errors: Vec<CoreErrors>,
    /// The ladder against the best filter's ground truth: (spp, PSNR, seconds).
    pub ladder: Vec<(u32, f64, f64)>,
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

/// The methods `opts` asks for, Schilling's with `params`.
fn methods(opts: &Options) -> Vec<Method> {
    let mut m = Vec::new();
    for name in &opts.methods {
        match name.as_str() {
            "point" => m.push(Method::Point),
            "gpu" => m.push(Method::Gpu),
            "reference" => m.push(Method::Reference),
            "core" => {
                for f in &opts.formats {
                    for t in &opts.tables {
                        m.push(Method::Core(*f, *t));
                    }
                }
            }
            _ => {}
        }
    }
    m
}

/// Runs the experiment; `progress` is told each step's name.
pub fn run(world: &World, opts: &Options, progress: &dyn Fn(&str)) -> SceneRun {
    let (w, h) = (world.camera.width, world.camera.height);
    progress("interior mask");
    let interior: Vec<bool> =
        (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| render::interior(world, x, y)).collect();
    progress("ground truth (box)");
    let gt_box = render::render(world, Method::Supersample(opts.ground_truth_spp, Filter::Box), &Params::default());
    progress("ground truth (tent)");
    let gt_tent = render::render(world, Method::Supersample(opts.ground_truth_spp, Filter::Tent), &Params::default());
    let k3s = if world.effects.bump { opts.k3_scales.clone() } else { vec![1.0] };
    let mut study = Vec::new();
    let mut best = (Params::default(), Filter::Tent, f64::NEG_INFINITY);
    for &pixel_radius in &opts.radii {
        for &k3_scale in &k3s {
            progress(&format!("study rho {pixel_radius} k3 {k3_scale}"));
            let params = Params { pixel_radius, k3_scale };
            let f = render::render(world, Method::Reference, &params);
            let b = quality(&f.image, &gt_box.image, &interior, world).psnr;
            let t = quality(&f.image, &gt_tent.image, &interior, world).psnr;
            study.push((pixel_radius, k3_scale, b, t));
            for (psnr, filter) in [(b, Filter::Box), (t, Filter::Tent)] {
                if psnr > best.2 {
                    best = (params, filter, psnr);
                }
            }
        }
    }
    let params = best.0;
    let mut results = Vec::new();
    for m in methods(opts) {
        progress(&m.name());
        let frame = render::render(world, m, &params);
        let quality = [
            quality(&frame.image, &gt_box.image, &interior, world),
            quality(&frame.image, &gt_tent.image, &interior, world),
        ];
        results.push(MethodResult { method: m, frame, quality });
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
    let gt_best = if best.1 == Filter::Box { &gt_box } else { &gt_tent };
    let mut ladder = Vec::new();
    for &spp in &opts.ladder {
        progress(&format!("ladder {spp} spp"));
        let f = render::render_supersampled(world, spp, best.1, 0xabc0 + spp as u64);
        ladder.push((spp, quality(&f.image, &gt_best.image, &interior, world).psnr, f.seconds));
    }
    SceneRun {
        size: (w, h),
        ground_truth: [gt_box, gt_tent],
        radius_study: study,
        best: (params, best.1),
        methods: results,
        core_errors,
        ladder,
        interior,
    }
}

impl SceneRun {
    /// The method's result, if it ran.
    pub fn result(&self, m: Method) -> Option<&MethodResult> {
        self.methods.iter().find(|r| r.method == m)
    }

    /// The headline: the smallest ladder rate reaching the f64 footprint method's PSNR on
    /// the best filter, and its time over the footprint method's (None if none reaches it).
    pub fn headline(&self) -> Option<(u32, f64)> {
        let r = self.result(Method::Reference)?;
        let i = usize::from(self.best.1 == Filter::Tent);
        let target = r.quality[i].psnr;
        self.ladder.iter().find(|(_, psnr, _)| *psnr >= target).map(|(spp, _, s)| (*spp, s / r.frame.seconds.max(1e-9)))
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
