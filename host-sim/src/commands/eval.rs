//! `footprint eval`: one fragment per JSON line in, one footprint per JSON line out.
//!
//! Every input line gets exactly one output line, in input order (blank lines are skipped,
//! keeping the numbering): its result, or an error record `{"line": N, "error": "..."}`
//! naming it; either way the lines after it are evaluated as usual. A line fails when it
//! is not UTF-8, is not a valid fragment by the rules of [`parse_line`] (unknown keys, a
//! number beyond f64's range: JSON has no NaN or infinity, serde_json refuses such a
//! number, so every number read is finite), when `--trace` cannot export it, or when its result holds a
//! number that is not finite (the plain f64 reference overflows or underflows where the
//! core's formats rescale; the core itself prints a value beyond f64's range as
//! +-f64::MAX). Any finite f64 is accepted in every field: the conversion rescales each
//! vector by an exact power of two (`convert::block`).
//!
//! The backstop: evaluating one line runs under `std::panic::catch_unwind`, so a panic (a
//! bug: the core and the conversion are meant never to panic) becomes that line's error
//! record, `internal error: ...`, not the end of the stream. The panic hook is left as it
//! is: the default hook still prints the message and its location on stderr, for the bug
//! report; the `eval_bytes` fuzz target's hook (libFuzzer's) aborts on it, so fuzzing still
//! reports such a panic as a crash. Only an I/O error (reading the input, writing the
//! output) ends the stream. [`run`] returns how many lines failed (`eval` then exits 1).

use crate::commands::vectors::{trace_fragment, VectorsError};
use crate::numeric::formats::{self, Format, TableMode};
use crate::numeric::fragment::{BumpF64, FootprintF64, FragmentF64};
use crate::numeric::reference;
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
    Trace(Format, TableMode),
}

/// Why one input line has no footprint: the `error` of its output record.
#[derive(Debug, thiserror::Error)]
pub enum LineError {
    /// The line is not UTF-8.
    #[error("not UTF-8: {0}")]
    NotUtf8(#[from] std::str::Utf8Error),
    /// The line is not JSON of a fragment (syntax, an unknown or missing key, a wrong type).
    #[error("not a valid fragment: {0}")]
    NotAFragment(#[from] serde_json::Error),
    /// `rotation` is not orthonormal with determinant +1 (within 1e-6).
    #[error("rotation is not a rotation (|A A^T - I| = {off:.3e}, det A = {det:.6})")]
    NotARotation {
        /// The largest entry of |A A^T - I|.
        off: f64,
        /// det A.
        det: f64,
    },
    /// A parameter outside its range.
    #[error("{key} must be {rule}, not {value}")]
    OutOfRange {
        /// The key.
        key: &'static str,
        /// Its range, in words.
        rule: &'static str,
        /// The value given.
        value: String,
    },
    /// A number of the result is not finite (JSON has none): the plain reference overflowed
    /// or underflowed, or (a core format) a bug.
    #[error("the result is not finite ({field} holds {value}): {}", if *by_reference { REFERENCE_RANGE } else { BUG })]
    ResultNotFinite {
        /// The output key.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Whether the plain f64 reference computed it.
        by_reference: bool,
    },
    /// `--trace` cannot export the fragment.
    #[error(transparent)]
    Trace(#[from] VectorsError),
    /// Answering the line panicked (a bug; the stream goes on).
    #[error("{BUG}: panicked: {0}")]
    Panicked(String),
}

/// Why the reference's result can be out of range.
const REFERENCE_RANGE: &str = "the plain f64 reference overflowed or underflowed (the core formats rescale)";
/// What a panic or a non-finite core result is.
const BUG: &str = "internal error (a bug; please report it)";

/// A parsed line: the fragment and the effect set its keys call for.
pub struct ParsedLine {
    /// The fragment.
    pub fragment: FragmentF64,
    /// The effects its keys call for.
    pub effects: footprint_core::EffectSet,
}

/// Parses and checks one input line (method.md sections 1 and 2; the rules of `eval`).
pub fn parse_line(text: &str) -> Result<ParsedLine, LineError> {
    let line: InputLine = serde_json::from_str(text)?;
    let mut f = FragmentF64::new(DVec3::from_array(line.v), DVec3::from_array(line.n));
    let mut effects = footprint_core::EffectSet::default();
    if let Some(x) = line.dv_dx {
        f.dv_dx = DVec3::from_array(x);
    }
    if let Some(x) = line.dv_dy {
        f.dv_dy = DVec3::from_array(x);
    }
    if let Some(x) = line.dn_dx {
        f.dn_dx = DVec3::from_array(x);
        effects.curvature = true;
    }
    if let Some(x) = line.dn_dy {
        f.dn_dy = DVec3::from_array(x);
        effects.curvature = true;
    }
    if let Some(b) = line.bump {
        f.bump = Some(BumpF64 { h: DVec3::from_array(b.h), b: b.b, rough: b.rough });
        effects.bump = true;
    }
    if let Some(rows) = line.rotation {
        let a = DMat3::from_cols_array_2d(&rows).transpose();
        let off = (a * a.transpose() - DMat3::IDENTITY).to_cols_array().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if off > 1e-6 || a.determinant() <= 0.0 {
            return Err(LineError::NotARotation { off, det: a.determinant() });
        }
        f.rotation = Some(a);
        effects.rotation = true;
    }
    if let Some(s) = line.face_size {
        if !s.is_power_of_two() || s < 2 {
            return Err(LineError::OutOfRange { key: "face_size", rule: "a power of two >= 2", value: s.to_string() });
        }
        f.face_size = s;
    }
    if let Some(a) = line.max_aniso {
        if !a.is_power_of_two() {
            return Err(LineError::OutOfRange { key: "max_aniso", rule: "a power of two", value: a.to_string() });
        }
        f.max_aniso = a;
    }
    if let Some(r) = line.pixel_radius {
        if r <= 0.0 {
            let rule = "a positive finite number";
            return Err(LineError::OutOfRange { key: "pixel_radius", rule, value: r.to_string() });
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
        Engine::Trace(format, table) => formats::evaluate(&line.fragment, line.effects, format, table),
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

/// The output line of a footprint, or an error when one of its numbers is not finite (JSON
/// has no such numbers: serde_json would print `null`).
pub fn checked_output(fp: &FootprintF64, engine: Engine) -> Result<serde_json::Value, LineError> {
    let fields: [(&str, &[f64]); 5] =
        [("uv", &fp.uv), ("k", &fp.k), ("axes", &fp.axes), ("major", &fp.major), ("lod", &[fp.lod])];
    for (name, values) in fields {
        if let Some(&value) = values.iter().find(|x| !x.is_finite()) {
            return Err(LineError::ResultNotFinite { field: name, value, by_reference: engine == Engine::Reference });
        }
    }
    Ok(output_json(fp))
}

/// The output of one (non-blank, UTF-8) input line: its result or its error.
pub fn answer(line: &str, engine: Engine) -> Result<serde_json::Value, LineError> {
    let parsed = parse_line(line)?;
    match engine {
        Engine::Trace(format, table) => Ok(trace_fragment(&parsed.fragment, parsed.effects, format, table)?),
        _ => checked_output(&evaluate(&parsed, engine), engine),
    }
}

/// A panic's message, as far as its payload tells.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(no message)")
}

/// Runs `eval` over `input`, writing one line per input line (blank lines are skipped,
/// keeping the numbering). Returns how many lines failed. See the module doc.
pub fn run(input: impl BufRead, output: impl Write, engine: Engine) -> std::io::Result<usize> {
    run_with(input, output, |line| answer(line, engine))
}

/// [`run`] with `answer` computing each line's output: the loop, its error records and
/// the panic backstop.
pub fn run_with(
    input: impl BufRead,
    mut output: impl Write,
    answer: impl Fn(&str) -> Result<serde_json::Value, LineError>,
) -> std::io::Result<usize> {
    let mut failed = 0;
    for (i, bytes) in input.split(b'\n').enumerate() {
        let bytes = bytes?;
        let out = match std::str::from_utf8(&bytes) {
            Ok(l) if l.trim().is_empty() => continue,
            Ok(l) => {
                let line = l.trim_end_matches('\r');
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| answer(line)))
                    .unwrap_or_else(|payload| Err(LineError::Panicked(panic_message(&*payload).to_string())))
            }
            Err(e) => Err(e.into()),
        };
        let out = out.unwrap_or_else(|e| {
            failed += 1;
            serde_json::json!({"line": i + 1, "error": e.to_string()})
        });
        writeln!(output, "{out}")?;
    }
    output.flush()?;
    Ok(failed)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A panic while answering one line is that line's error record; the lines after it
    /// are answered, and the count of failures includes it.
    #[test]
    fn a_panic_is_one_line_error_and_the_stream_goes_on() {
        let input: &[u8] = b"first\n\nboom\nnot\xffutf8\nlast\n";
        let mut out = Vec::new();
        let failed = run_with(input, &mut out, |line| {
            assert!(line != "boom", "the test's panic");
            Ok(serde_json::json!({ "echo": line }))
        })
        .unwrap();
        let lines: Vec<serde_json::Value> =
            String::from_utf8(out).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(failed, 2);
        assert_eq!(lines.len(), 4, "{lines:?}");
        assert_eq!(lines[0], serde_json::json!({"echo": "first"}));
        assert_eq!(lines[1]["line"], 3);
        let error = lines[1]["error"].as_str().unwrap();
        assert!(error.starts_with("internal error") && error.contains("the test's panic"), "{error}");
        assert_eq!(lines[2]["line"], 4);
        assert!(lines[2]["error"].as_str().unwrap().starts_with("not UTF-8"));
        assert_eq!(lines[3], serde_json::json!({"echo": "last"}));
    }

    /// Each bad line is refused as the kind of error it is, naming its key.
    #[test]
    fn bad_lines_are_refused_by_kind() {
        let base = r#""v":[0,0,-1],"n":[0,0,1]"#;
        let refused = |extra: &str| parse_line(&format!("{{{base}{extra}}}")).err();
        assert!(refused("").is_none());
        assert!(matches!(parse_line("{"), Err(LineError::NotAFragment(_))));
        assert!(matches!(refused(r#","zoom":2"#), Some(LineError::NotAFragment(_))));
        assert!(
            matches!(refused(r#","dn_dx":[0,1e999,0]"#), Some(LineError::NotAFragment(e)) if e.to_string().contains("out of range"))
        );
        let mirror = r#","rotation":[[1,0,0],[0,1,0],[0,0,-1]]"#;
        assert!(matches!(refused(mirror), Some(LineError::NotARotation { det, .. }) if det < 0.0));
        for (extra, name) in [(r#","face_size":3"#, "face_size"), (r#","max_aniso":6"#, "max_aniso")] {
            assert!(matches!(refused(extra), Some(LineError::OutOfRange { key, .. }) if key == name), "{extra}");
        }
        assert!(matches!(refused(r#","pixel_radius":-1"#), Some(LineError::OutOfRange { key: "pixel_radius", .. })));
    }

    /// A result with a number JSON cannot hold is an error naming the field, not `null`.
    #[test]
    fn non_finite_results_are_errors() {
        let mut fp = reference::footprint(&FragmentF64::new(DVec3::NEG_Z, DVec3::Z));
        assert!(checked_output(&fp, Engine::Reference).is_ok());
        fp.k[1] = f64::NAN;
        let e = checked_output(&fp, Engine::Reference).unwrap_err();
        assert!(
            matches!(e, LineError::ResultNotFinite { field: "k", value, by_reference: true } if value.is_nan()),
            "{e}"
        );
        assert!(e.to_string().contains("k holds NaN") && e.to_string().contains("reference"), "{e}");
        fp.k[1] = 0.0;
        fp.lod = f64::INFINITY;
        let e = checked_output(&fp, Engine::Core(Format::F64, TableMode::Exact)).unwrap_err();
        assert!(matches!(e, LineError::ResultNotFinite { field: "lod", by_reference: false, .. }), "{e}");
        assert!(e.to_string().contains("lod holds inf") && e.to_string().contains("internal error"), "{e}");
    }
}
