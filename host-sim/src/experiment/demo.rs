//! `footprint render` and `footprint demo`: load and check every scene first, then run
//! each scene's experiment with a progress bar and write the images and one report.

use crate::experiment::report;
use crate::experiment::study::{self, Options};
use crate::imaging;
use crate::numeric::formats::{Format, TableMode};
use crate::scene::world::World;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::Path;

/// Runs `worlds` with `opts` and writes `out/report.md` and each scene's images.
pub fn run(worlds: &[World], opts: &Options, out: &Path, dump: bool, command: &str) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut sections = String::new();
    let mut rows = Vec::new();
    for w in worlds {
        let bar = ProgressBar::new_spinner().with_prefix(w.scene.name.clone());
        bar.set_style(
            ProgressStyle::with_template("{prefix:>12} {spinner} {elapsed:>4} {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
        let run = study::run(w, opts, &|step| bar.set_message(step.to_string()));
        bar.finish_with_message("done");
        sections.push_str(&report::write_scene(w, &run, out, dump)?);
        rows.push(report::headline_row(w, &run));
    }
    let text = report::header(command, opts.ground_truth_spp, &rows) + &sections;
    imaging::write_atomic(&out.join("report.md"), text.as_bytes())
}

/// Options for `render` from its flags.
pub fn render_options(
    quick: bool,
    methods: Vec<String>,
    formats: Vec<Format>,
    tables: Vec<TableMode>,
    spp: Option<u32>,
) -> Result<Options, String> {
    let mut o = if quick { Options::quick() } else { Options::full() };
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
        let root = (spp as f64).sqrt().round() as u32;
        if root * root != spp || spp == 0 || spp > 65536 {
            return Err(format!("--spp must be a square number from 1 to 65536, not {spp}"));
        }
        o.ground_truth_spp = spp;
        o.ladder.retain(|l| *l <= spp);
    }
    Ok(o)
}
