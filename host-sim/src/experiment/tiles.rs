//! `footprint tiles`: what the tile mode (decision 60) costs. Every scene rendered with
//! Schilling's f64 reference and the core (fx32, table 10) per pixel and tiled at
//! [`TILE_SIZES`], each tiled frame compared with the per-pixel frame and with the ground
//! truth as `footprint demo` compares its methods, with its evaluations per pixel.

use crate::experiment::demo::DemoError;
use crate::experiment::render::{self, Method, TileCount};
use crate::experiment::study::{self, Quality};
use crate::imaging;
use crate::numeric::formats::{Format, TableMode};
use crate::scene::world::{self, Params, World};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The tile sizes measured, in pixels.
pub const TILE_SIZES: [u32; 3] = [4, 8, 16];

/// The methods tiled: the f64 reference and the default fixed format with its table.
pub const METHODS: [Method; 2] = [Method::Reference, Method::Core(Format::Fx32, TableMode::Table10)];

/// One method at one tile size on one scene.
#[derive(Clone, Debug)]
pub struct TileRow {
    /// Scene name.
    pub scene: String,
    /// The method tiled.
    pub method: Method,
    /// Tile size in pixels.
    pub tile: u32,
    /// Against the same method per pixel.
    pub against_per_pixel: Quality,
    /// Against the ground truth.
    pub against_ground_truth: Quality,
    /// The per-pixel method against the ground truth.
    pub per_pixel_against_ground_truth: Quality,
    /// Evaluations and fallbacks.
    pub count: TileCount,
}

/// The rows of one scene, with a ground truth of `spp` rays per pixel.
pub fn scene_rows(world: &World, spp: u32) -> Vec<TileRow> {
    let interior = study::interior_mask(world);
    let gt = render::render(world, Method::Supersample(spp), &Params::default(), 1);
    let params = render::derived_params();
    let mut rows = Vec::new();
    for method in METHODS {
        let per_pixel = render::render(world, method, &params, 1);
        let per_pixel_against_ground_truth = study::quality(&per_pixel.image, &gt.image, &interior, world);
        for tile in TILE_SIZES {
            let (frame, count) = render::render_tiled(world, method, &params, 1, tile);
            rows.push(TileRow {
                scene: world.scene.name.clone(),
                method,
                tile,
                against_per_pixel: study::quality(&frame.image, &per_pixel.image, &interior, world),
                against_ground_truth: study::quality(&frame.image, &gt.image, &interior, world),
                per_pixel_against_ground_truth,
                count: count.unwrap_or_default(),
            });
        }
    }
    rows
}

/// The Markdown table of `rows`.
pub fn table(rows: &[TileRow]) -> String {
    let mut s = String::from(
        "| scene | method | tile | PSNR / SSIM vs per pixel | PSNR / SSIM vs ground truth | per pixel vs ground truth | evaluations per pixel | fallbacks |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.2} / {:.4} | {:.2} / {:.4} | {:.2} / {:.4} | {:.4} | {:.2} % |",
            r.scene,
            r.method.name(),
            r.tile,
            r.against_per_pixel.psnr,
            r.against_per_pixel.ssim,
            r.against_ground_truth.psnr,
            r.against_ground_truth.ssim,
            r.per_pixel_against_ground_truth.psnr,
            r.per_pixel_against_ground_truth.ssim,
            r.count.evaluations_per_pixel(),
            100.0 * r.count.fallback_share()
        );
    }
    s
}

/// Loads every scene of `scenes` (a quarter of the resolution when `quick`), measures each
/// with a ground truth of `spp` rays per pixel, writes `out/tiles.md` and returns its text.
pub fn run(scenes: &[PathBuf], quick: bool, spp: u32, out: &Path, command: &str) -> Result<String, DemoError> {
    let start = std::time::Instant::now();
    let worlds = world::load_worlds(scenes, quick)?;
    imaging::create_dir(out)?;
    let mut rows = Vec::new();
    for w in &worlds {
        eprintln!("tiles: {}", w.scene.name);
        rows.extend(scene_rows(w, spp));
    }
    let text = format!(
        "# footprint tiles\n\nCommand: `{command}`. Schilling's methods with the footprint evaluated once per tile corner and K interpolated between (decision 60), against the same method per pixel and against a ground truth of {spp} rays per pixel with the {} (PSNR in dB on interior pixels, SSIM with silhouettes from the reference image, as `footprint demo`). Evaluations per pixel: tile corners that hit the object plus fallbacks, over the pixels that hit it; fallbacks: the pixels evaluated on their own. {:.0} s for {} scenes.\n\n{}",
        render::FILTER,
        start.elapsed().as_secs_f64(),
        worlds.len(),
        table(&rows)
    );
    imaging::write_atomic(&out.join("tiles.md"), text.as_bytes())?;
    Ok(text)
}
