//! The study's rows and how they are written: CSV (read by `scripts/merge-costs` by column
//! name) and Markdown.

use super::measure::Accuracy;
use super::SCENES;
use crate::numeric::formats::{Format, TableMode};
use std::fmt::Write as _;

/// One row of the study.
pub struct Row {
    /// Format.
    pub format: Format,
    /// Table mode.
    pub mode: TableMode,
    /// The effect set's name, or [`SCENES`] for the scene corpus with each scene's own set.
    pub effects: &'static str,
    /// Accuracy.
    pub accuracy: Accuracy,
    /// Instructions per fragment (callgrind), if measured.
    pub instructions: Option<f64>,
}

/// One CSV line of a [`Row`]: the columns by name.
#[derive(serde::Serialize)]
struct CsvRow<'a> {
    format: &'a str,
    table: &'a str,
    effects: &'a str,
    fragments: usize,
    lod_max: f64,
    lod_p99: f64,
    lod_mean: f64,
    level_changes: usize,
    angle_p99_deg: f64,
    angle_max_deg: f64,
    ratio_p99: f64,
    probe_disagreement: f64,
    face_mismatches: usize,
    k_rel_p99: f64,
    saturated_rate: f64,
    /// Rounded to whole instructions; empty where not measured.
    instructions_per_fragment: Option<u64>,
}

/// The CSV of the rows, with a header line.
pub fn csv(rows: &[Row]) -> Result<Vec<u8>, ::csv::Error> {
    let mut w = ::csv::Writer::from_writer(Vec::new());
    for r in rows {
        let a = &r.accuracy;
        w.serialize(CsvRow {
            format: r.format.name(),
            table: r.mode.name(),
            effects: r.effects,
            fragments: a.fragments,
            lod_max: a.lod[0],
            lod_p99: a.lod[1],
            lod_mean: a.lod[2],
            level_changes: a.level_changes,
            angle_p99_deg: a.angle[0],
            angle_max_deg: a.angle[1],
            ratio_p99: a.ratio_p99,
            probe_disagreement: a.probe_disagreement,
            face_mismatches: a.face_mismatches,
            k_rel_p99: a.k_rel_p99,
            saturated_rate: a.flag_rates[0],
            instructions_per_fragment: r.instructions.map(|i| i.round() as u64),
        })?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// The Markdown table of the rows of one corpus.
pub fn markdown(rows: &[Row]) -> String {
    let mut s = String::from("| format | table | effects | lod err max | lod p99 | angle p99 (deg) | angle max | ratio err p99 | probes differ | faces differ | K rel p99 | saturated | instr./fragment |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let a = &r.accuracy;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.4} | {:.4} | {:.3} | {:.3} | {:.2e} | {:.2}% | {} | {:.2e} | {:.2}% | {} |",
            r.format.name(),
            r.mode.name(),
            r.effects,
            a.lod[0],
            a.lod[1],
            a.angle[0],
            a.angle[1],
            a.ratio_p99,
            100.0 * a.probe_disagreement,
            a.face_mismatches,
            a.k_rel_p99,
            100.0 * a.flag_rates[0],
            r.instructions.map_or("-".to_string(), |i| format!("{i:.0}"))
        );
    }
    s
}

/// The cheapest row (by instructions) of the scene corpus meeting lod p99 < 0.1 and angle
/// p99 < 1 degree.
pub fn cheapest(rows: &[Row]) -> Option<&Row> {
    rows.iter()
        .filter(|r| r.effects == SCENES && r.accuracy.lod[1] < 0.1 && r.accuracy.angle[0] < 1.0)
        .filter(|r| r.instructions.is_some())
        .min_by(|a, b| a.instructions.partial_cmp(&b.instructions).unwrap_or(std::cmp::Ordering::Equal))
}
