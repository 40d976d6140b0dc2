//! `footprint eval`: one fragment per JSON line in, one footprint per JSON line out.

use crate::formats::{self, Format, TableMode};
use crate::fragment::{BumpF64, FootprintF64, FragmentF64};
use crate::reference;
use footprint_core::{Face, Flags};
use glam::{DMat3, DVec3};
use serde::Deserialize;
use std::io::{BufRead, Write};

/// The bump of an input line.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BumpLine {
    h: [f64; 3],
    b: [f64; 2],
    rough: [f64; 3],
}

/// One input line; absent keys take the defaults of the command's help.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InputLine {
    v: [f64; 3],
    n: [f64; 3],
    dv_dx: Option<[f64; 3]>,
    dv_dy: Option<[f64; 3]>,
    dn_dx: Option<[f64; 3]>,
    dn_dy: Option<[f64; 3]>,
    bump: Option<BumpLine>,
    rotation: Option<[[f64; 3]; 3]>,
    face_size: Option<u32>,
    max_aniso: Option<u32>,
    pixel_radius: Option<f64>,
}

/// What `eval` computes with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Engine {
    /// The plain f64 reference (exact eigenvectors).
    Reference,
    /// The core in a format with an eigenvector mode.
    Core(Format, TableMode),
    /// Every stage's values and raw bits (a fixed format, a table size): the stage vectors
    /// of `footprint vectors` for this one fragment.
    Trace(Format, usize),
}

/// A parsed line: the fragment and the effect set its keys call for.
pub struct ParsedLine {
    /// The fragment.
    pub fragment: FragmentF64,
    /// The effects its keys call for.
    pub effects: footprint_core::EffectSet,
}

fn finite<const N: usize>(name: &str, x: [f64; N]) -> Result<[f64; N], String> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(x)
    } else {
        Err(format!("{name} holds a non-finite number"))
    }
}

fn dvec(name: &str, x: [f64; 3]) -> Result<DVec3, String> {
    finite(name, x).map(DVec3::from_array)
}

/// Parses and checks one input line (method.md sections 1 and 2; the rules of `eval`).
pub fn parse_line(text: &str) -> Result<ParsedLine, String> {
    let line: InputLine = serde_json::from_str(text).map_err(|e| format!("not a valid fragment: {e}"))?;
    let mut f = FragmentF64::new(dvec("v", line.v)?, dvec("n", line.n)?);
    let mut effects = footprint_core::EffectSet::default();
    if let Some(x) = line.dv_dx {
        f.dv_dx = dvec("dv_dx", x)?;
    }
    if let Some(x) = line.dv_dy {
        f.dv_dy = dvec("dv_dy", x)?;
    }
    if let Some(x) = line.dn_dx {
        f.dn_dx = dvec("dn_dx", x)?;
        effects.curvature = true;
    }
    if let Some(x) = line.dn_dy {
        f.dn_dy = dvec("dn_dy", x)?;
        effects.curvature = true;
    }
    if let Some(b) = line.bump {
        f.bump =
            Some(BumpF64 { h: dvec("bump.h", b.h)?, b: finite("bump.b", b.b)?, rough: finite("bump.rough", b.rough)? });
        effects.bump = true;
    }
    if let Some(rows) = line.rotation {
        for (i, row) in rows.iter().enumerate() {
            finite(&format!("rotation row {i}"), *row)?;
        }
        let a = DMat3::from_cols_array_2d(&rows).transpose();
        let off = (a * a.transpose() - DMat3::IDENTITY).to_cols_array().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if off > 1e-6 || a.determinant() <= 0.0 {
            return Err(format!(
                "rotation is not a rotation (|A A^T - I| = {off:.3e}, det A = {:.6})",
                a.determinant()
            ));
        }
        f.rotation = Some(a);
        effects.rotation = true;
    }
    if let Some(s) = line.face_size {
        if !s.is_power_of_two() || s < 2 {
            return Err(format!("face_size must be a power of two >= 2, not {s}"));
        }
        f.face_size = s;
    }
    if let Some(a) = line.max_aniso {
        if !a.is_power_of_two() {
            return Err(format!("max_aniso must be a power of two, not {a}"));
        }
        f.max_aniso = a;
    }
    if let Some(r) = line.pixel_radius {
        if !(r.is_finite() && r > 0.0) {
            return Err(format!("pixel_radius must be a positive finite number, not {r}"));
        }
        f.pixel_radius = r;
    }
    Ok(ParsedLine { fragment: f, effects })
}

/// The footprint of one parsed line.
pub fn evaluate(line: &ParsedLine, engine: Engine) -> FootprintF64 {
    match engine {
        Engine::Reference => reference::footprint(&line.fragment),
        Engine::Core(format, mode) => formats::evaluate(&line.fragment, line.effects, format, mode),
        Engine::Trace(format, table) => {
            formats::evaluate(&line.fragment, line.effects, format, TableMode::Table(table))
        }
    }
}

/// The output line of a footprint.
pub fn output_json(fp: &FootprintF64) -> serde_json::Value {
    let face = Face::from_code(fp.face).map_or("?", Face::name);
    let flags: Vec<&str> = Flags(fp.flags).names().collect();
    serde_json::json!({
        "face": face,
        "uv": fp.uv,
        "k": fp.k,
        "axes": fp.axes,
        "major": fp.major,
        "probes": fp.probes,
        "lod": fp.lod,
        "flags": flags,
    })
}

/// Runs `eval` over `input`, writing one line per input line (blank lines are skipped,
/// keeping the numbering). Returns how many lines failed.
pub fn run(input: impl BufRead, mut output: impl Write, engine: Engine) -> std::io::Result<usize> {
    let mut failed = 0;
    for (i, bytes) in input.split(b'\n').enumerate() {
        let bytes = bytes?;
        let parsed = std::str::from_utf8(&bytes).map_err(|e| format!("not UTF-8: {e}"));
        let line = match parsed {
            Ok(l) if l.trim().is_empty() => continue,
            Ok(l) => l.trim_end_matches('\r'),
            Err(e) => {
                failed += 1;
                writeln!(output, "{}", serde_json::json!({"line": i + 1, "error": e}))?;
                continue;
            }
        };
        let out = match parse_line(line) {
            Ok(parsed) => match engine {
                Engine::Trace(format, table) => {
                    crate::vectors::trace_fragment(&parsed.fragment, parsed.effects, format, table).unwrap_or_else(
                        |e| {
                            failed += 1;
                            serde_json::json!({"line": i + 1, "error": e})
                        },
                    )
                }
                _ => output_json(&evaluate(&parsed, engine)),
            },
            Err(e) => {
                failed += 1;
                serde_json::json!({"line": i + 1, "error": e})
            }
        };
        writeln!(output, "{out}")?;
    }
    output.flush()?;
    Ok(failed)
}
