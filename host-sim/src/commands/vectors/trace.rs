//! `footprint eval --trace`: one fragment's stage vectors, decoded.

use super::fields::{Kind, EXP_BITS};
use super::record::{export_format, Exported};
use super::{completed, VectorsError};
use crate::numeric::formats::Format;
use crate::numeric::fragment::FragmentF64;
use footprint_core::{EffectSet, Face, Flags, TableMode};
use serde_json::{json, Value};

/// The vectors of one fragment by stage, for `footprint eval --trace`: per stage, each
/// vector's fields as `{"hex": raw bits, "value": decoded}` (a mantissa decoded with its
/// block's exponent, a word at its point, an exponent or code as is).
pub fn trace_fragment(
    f: &FragmentF64,
    effects: EffectSet,
    format: Format,
    table: TableMode,
) -> Result<Value, VectorsError> {
    let frags = [completed(*f, effects)];
    let Exported { export: ex, points: [m, _, p], .. } = export_format(&frags, None, effects, table, format)?;
    if let Some(e) = ex.unrepresentable.first() {
        return Err(VectorsError::Unrepresentable(e.clone()));
    }
    let decode = |hex: &str, width: u32| {
        let bits = u128::from_str_radix(hex, 16).unwrap_or(0) as i128;
        (bits << (128 - width)) >> (128 - width)
    };
    let stages: serde_json::Map<String, Value> = ex
        .stages
        .iter()
        .map(|(stage, file)| {
            let vectors: Vec<Value> = file
                .lines
                .lines()
                .map(|line| {
                    let words: Vec<&str> = line.split(' ').collect();
                    let fields = file.fields.iter().enumerate().map(|(i, field)| {
                        let x = decode(words[i], field.width);
                        let frac = field.point.map_or(0, |pt| pt.frac(m, p));
                        let value = match field.kind {
                            Kind::Mantissa => {
                                // The block's exponent field `<block>.e` (none: a stage that
                                // reads only the mantissas).
                                let block = field.name.split('.').next().unwrap_or("");
                                let exp = file
                                    .fields
                                    .iter()
                                    .position(|g| g.kind == Kind::Exponent && g.name == format!("{block}.e"))
                                    .map_or(0, |j| decode(words[j], EXP_BITS));
                                json!(x as f64 * 2f64.powi(exp as i32 - frac))
                            }
                            Kind::Word => json!(x as f64 * 2f64.powi(-frac)),
                            Kind::Flags => json!(Flags(x as u16).names().collect::<Vec<_>>()),
                            Kind::Face => json!(Face::from_code(x as u8).map_or("?", Face::name)),
                            Kind::Exponent | Kind::Count => json!(x),
                        };
                        (field.name.clone(), json!({"hex": words[i], "value": value}))
                    });
                    Value::Object(fields.collect())
                })
                .collect();
            (stage.to_string(), json!(vectors))
        })
        .collect();
    Ok(
        json!({"format": format.name(), "table": table.entries(), "effects": effects.names().collect::<Vec<_>>(), "stages": stages}),
    )
}
