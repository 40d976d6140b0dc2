//! `footprint render` and `footprint demo`: load and check every scene first, then run
//! each scene's experiment with a progress bar and write the images and one report.

use crate::experiment::report;
use crate::experiment::study::{self, Options};
use crate::imaging::{self, WriteError};
use crate::numeric::formats::{Format, TableMode};
use crate::scene::world;
use crate::scene::SceneError;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};

/// Why `footprint render` or `footprint demo` wrote no report.
#[derive(Debug, thiserror::Error)]
pub enum DemoError {
    /// A scene does not load (checked before anything renders).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// An image, map or the report was not written.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// Loads every scene of `scenes` (at a quarter of the resolution when `quick`), then runs
/// each with `opts` and writes `out/report.md` and each scene's images.
pub fn run(
    scenes: &[PathBuf],
    quick: bool,
    opts: &Options,
    out: &Path,
    dump: bool,
    command: &str,
) -> Result<(), DemoError> {
    let worlds = world::load_worlds(scenes, quick)?;
    imaging::create_dir(out)?;
    let mut sections = String::new();
    let (mut rows, mut methods) = (Vec::new(), Vec::new());
    for w in &worlds {
        let bar = ProgressBar::new_spinner().with_prefix(w.scene.name.clone());
        bar.set_style(
            ProgressStyle::with_template("{prefix:>12} {spinner} {elapsed:>4} {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
        let run = study::run(w, opts, &|step| bar.set_message(step.to_string()));
        bar.finish_with_message("done");
        sections.push_str(&report::write_scene(w, &run, out, dump)?);
        rows.push(report::headline_rows(w, &run));
        if methods.is_empty() {
            methods = report::headline_methods(&run);
        }
    }
    let text = report::header(command, opts.ground_truth_spp, opts.tile, &methods, &rows) + &sections;
    Ok(imaging::write_atomic(&out.join("report.md"), text.as_bytes())?)
}

/// Reads `--spp`: a square number of rays per pixel from 1 to 65536.
pub fn square_spp(text: &str) -> Result<u32, String> {
    let spp: u32 = text.parse().map_err(|e| format!("{e}"))?;
    let root = f64::from(spp).sqrt().round() as u32;
    if root * root == spp && (1..=65536).contains(&spp) {
        Ok(spp)
    } else {
        Err(format!("--spp must be a square number from 1 to 65536, not {spp}"))
    }
}

/// Options for `render` from its flags (`spp` read by [`square_spp`]).
pub fn render_options(
    quick: bool,
    methods: Vec<String>,
    formats: Vec<Format>,
    tables: Vec<TableMode>,
    spp: Option<u32>,
    tile: u32,
) -> Options {
    let mut o = Options { tile, ..if quick { Options::quick() } else { Options::full() } };
    if !methods.is_empty() {
        o.methods = methods;
    }
    if !formats.is_empty() {
        o.formats = formats;
    }
    if !tables.is_empty() {
        o.tables = tables;
    }
    if let Some(spp) = spp {
        o.ground_truth_spp = spp;
        o.ladder.retain(|l| *l <= spp);
    }
    o
}
