//! `footprint eval` fed arbitrary bytes: it must answer every line (a result or an error
//! line) and never panic, in every format. The engine comes from a format name as the
//! command line gives it (the formats' own names and the replaced formats', in any case):
//! the core, `--trace` (decision 40), or the reference. The first byte picks the engine
//! and how the rest becomes input:
//! - below 128, raw: the rest is the input text as it is (any bytes, any JSON or none);
//! - from 128, structured: the rest is read as valid fragments, one JSON line each, whose
//!   numbers are any finite f64 (8 raw bytes each as `f64::from_bits`, a NaN or infinity
//!   mapped to a finite value; or a 16-bit mantissa with a shared 16-bit exponent per
//!   vector: subnormals to f64::MAX, mixed magnitudes inside a vector and inside a group),
//!   so that libFuzzer need not spell `1e-320` to reach them. Every such line must get a
//!   result: from the core always, from the reference unless f64 overflows, from `--trace`
//!   unless an input saturates (or the format is a float); and the footprint `--trace`
//!   evaluates (floats included) is finite.
//!
//! `eval` catches a panic per line (its backstop), but libFuzzer's panic hook aborts first,
//! so a panic is still a crash here.
#![no_main]

use footprint_sim::commands::eval::{self, Engine};
use footprint_sim::numeric::formats::{Format, TableMode};
use libfuzzer_sys::fuzz_target;
use std::fmt::Write;

/// The names `--format` takes: the formats' own and the replaced formats' (aliases of their
/// successors, decision 42), some in other cases (names ignore case).
const NAMES: [&str; 14] = [
    "f64", "f32", "f32fast", "fx64", "fx32", "fx16", "i32f32", "i16f16", "i8f24", "i4f12", "i1f15", "FX32", "Fx16",
    "I4F12",
];

/// The engine `eval` runs for format `name`: the core, or (`trace`) every stage's vectors,
/// in the format the name parses to (`Format::parse`, as `footprint eval --format`).
fn engine(name: &str, trace: bool, table: TableMode) -> Engine {
    let format = Format::parse(name).unwrap_or_else(|e| panic!("{name}: {e}"));
    match (trace, table) {
        (false, _) => Engine::Core(format, table),
        // `--trace` takes a table size (exact: refused on the command line).
        (true, TableMode::Exact) => Engine::Trace(format, TableMode::Table64),
        (true, _) => Engine::Trace(format, table),
    }
}

/// The fuzzer's bytes, read from the front; zeros past the end.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut b = [0u8; N];
        let n = N.min(self.0.len());
        b[..n].copy_from_slice(&self.0[..n]);
        self.0 = &self.0[n..];
        b
    }

    fn byte(&mut self) -> u8 {
        self.take::<1>()[0]
    }

    /// Any finite f64, from 8 raw bytes: an all-ones exponent (infinity, NaN) loses its top
    /// bit, leaving sign and mantissa (a value in +-[1, 2)).
    fn finite(&mut self) -> f64 {
        let bits = u64::from_le_bytes(self.take());
        let x = f64::from_bits(bits);
        if x.is_finite() {
            x
        } else {
            f64::from_bits(bits & !(1 << 62))
        }
    }

    /// A vector: three [`Bytes::finite`] components, or (`scaled`) three 16-bit mantissas
    /// times one power of two in [-1074, 1023] (in two exact steps).
    fn vector(&mut self, scaled: bool) -> [f64; 3] {
        if !scaled {
            return [self.finite(), self.finite(), self.finite()];
        }
        let m = [0; 3].map(|_| f64::from(i16::from_le_bytes(self.take())) / 32768.0);
        let k = (i32::from(i16::from_le_bytes(self.take())) % 1100).clamp(-1074, 1023);
        m.map(|x| x * 2f64.powi(k / 2) * 2f64.powi(k - k / 2))
    }
}

/// A number as JSON: shortest round-trip exponent form, or (`long`) Rust's plain decimal,
/// hundreds of digits for a subnormal. Below 1e300 only: until serde_json's
/// `float_roundtrip` is on, f64::MAX in full is rejected ("number out of range", see
/// host-sim/tests/bad_input.rs, `f64_max_written_out_in_full_is_accepted`).
fn number(out: &mut String, x: f64, long: bool) {
    if long && x.abs() < 1e300 {
        write!(out, "{x}").unwrap();
    } else {
        write!(out, "{x:e}").unwrap();
    }
}

fn list(out: &mut String, xs: &[f64], long: bool) {
    out.push('[');
    for (i, x) in xs.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        number(out, *x, long);
    }
    out.push(']');
}

/// A rotation from four numbers as a quaternion (rescaled first, so that any magnitudes
/// give a unit quaternion); all zero gives none.
fn rotation(q: [f64; 4]) -> Option<[[f64; 3]; 3]> {
    let top = q.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if top == 0.0 {
        return None;
    }
    let q = q.map(|x| x / top);
    let len = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    let [w, x, y, z] = q.map(|c| c / len);
    Some([
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
        [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
        [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
    ])
}

/// One valid fragment line from the bytes: a key mask, a style byte, then the numbers.
fn line(b: &mut Bytes<'_>) -> String {
    let (keys, style) = (b.byte(), b.byte());
    let (long, scaled) = (style & 1 != 0, style & 2 != 0);
    let mut out = String::from("{");
    let vector = |out: &mut String, name: &str, b: &mut Bytes<'_>| {
        if out.len() > 1 {
            out.push(',');
        }
        write!(out, "\"{name}\":").unwrap();
        list(out, &b.vector(scaled), long);
    };
    vector(&mut out, "v", b);
    vector(&mut out, "n", b);
    if keys & 1 != 0 {
        vector(&mut out, "dv_dx", b);
    }
    if keys & 2 != 0 {
        vector(&mut out, "dv_dy", b);
    }
    if keys & 4 != 0 {
        vector(&mut out, "dn_dx", b);
        vector(&mut out, "dn_dy", b);
    }
    if keys & 8 != 0 {
        out.push_str(",\"bump\":{\"h\":");
        list(&mut out, &b.vector(scaled), long);
        out.push_str(",\"b\":");
        list(&mut out, &[b.finite(), b.finite()], long);
        out.push_str(",\"rough\":");
        list(&mut out, &b.vector(scaled), long);
        out.push('}');
    }
    if keys & 16 != 0 {
        if let Some(rows) = rotation([b.finite(), b.finite(), b.finite(), b.finite()]) {
            out.push_str(",\"rotation\":[");
            for (i, row) in rows.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                list(&mut out, row, false);
            }
            out.push(']');
        }
    }
    if keys & 32 != 0 {
        write!(out, ",\"face_size\":{}", 1u32 << (1 + b.byte() % 31)).unwrap();
    }
    if keys & 64 != 0 {
        write!(out, ",\"max_aniso\":{}", 1u32 << (b.byte() % 32)).unwrap();
    }
    if keys & 128 != 0 {
        let r = b.finite().abs();
        out.push_str(",\"pixel_radius\":");
        number(&mut out, if r == 0.0 { 1.0 } else { r }, long);
    }
    out.push('}');
    out
}

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else { return };
    let mut out = Vec::new();
    if which < 128 {
        let k = which as usize;
        let engine = match k % (NAMES.len() + 1) {
            0 => Engine::Reference,
            i => engine(NAMES[i - 1], k / (NAMES.len() + 1) % 2 == 1, TableMode::ALL[k % TableMode::ALL.len()]),
        };
        let failed = eval::run(rest, &mut out, engine).expect("writing to memory cannot fail");
        let text = String::from_utf8(out).expect("output is UTF-8");
        let answered = text.lines().count();
        // One answer per line that is not blank (eval skips those).
        let lines =
            rest.split(|&c| c == b'\n').filter(|l| !matches!(std::str::from_utf8(l), Ok(s) if s.trim().is_empty()));
        assert_eq!(answered, lines.count(), "every line answered");
        assert!(failed <= answered, "{failed} failures but {answered} answers");
        return;
    }
    let mut bytes = Bytes(rest);
    let e = bytes.byte() as usize;
    let (name, table) = (NAMES[e % NAMES.len()], TableMode::ALL[(e / (3 * NAMES.len())) % TableMode::ALL.len()]);
    let engine = match (e / NAMES.len()) % 3 {
        0 => engine(name, false, table),
        1 => Engine::Reference,
        _ => engine(name, true, table),
    };
    let mut input = String::new();
    let mut count = 0;
    while !bytes.0.is_empty() && count < 64 {
        input += &line(&mut bytes);
        input.push('\n');
        count += 1;
    }
    let failed = eval::run(input.as_bytes(), &mut out, engine).expect("writing to memory cannot fail");
    let text = String::from_utf8(out).expect("output is UTF-8");
    assert_eq!(text.lines().count(), count, "every line answered:\n{input}\n{text}");
    for (answer, line) in text.lines().zip(input.lines()) {
        if let Engine::Trace(..) = engine {
            // What the trace evaluates: the core in the name's format.
            let parsed = eval::parse_line(line).unwrap_or_else(|e| panic!("a valid line failed to parse: {e}\n{line}"));
            let fp = eval::evaluate(&parsed, engine);
            if let Err(e) = eval::checked_output(&fp, engine) {
                panic!("{engine:?}: the core's footprint: {e}\n{line}");
            }
        }
        if answer.starts_with("{\"line\":") {
            let allowed = match engine {
                Engine::Core(..) => false,
                Engine::Reference => answer.contains("not finite"),
                Engine::Trace(..) => answer.contains("saturates") || answer.contains("need a fixed-point format"),
            };
            assert!(allowed, "{engine:?}: a valid line failed:\n{line}\n{answer}");
        } else if !matches!(engine, Engine::Trace(..)) {
            // A result holds no null (a non-finite number); a trace's decoded values may.
            assert!(
                !answer.contains(":null") && !answer.contains("[null") && !answer.contains(",null"),
                "{line}\n{answer}"
            );
        }
    }
    assert!(failed <= count);
});
