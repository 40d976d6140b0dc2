//! Writing a vector set: per file its `.hex` vectors, its Verilog header and bench
//! ([`bench`](super::bench)), the set's top, and `manifest.json`, all from the field tables.

use super::bench::{self, SetParameters, SET_TOP};
use super::boundary::Side;
use super::fields::{Kind, EXP_BITS};
use super::record::Exported;
use super::{pipe_latency, Options, VectorsError, UNIT, UNIT_LATENCY, UNREACHABLE};
use crate::imaging::{create_dir, write_atomic};
use footprint_core::{EffectSet, Face, Flags, StageKind};
use serde_json::{json, Value};
use std::collections::BTreeMap;

/// The revision of the working tree the vectors came from (`-dirty` with local changes).
fn git_revision() -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    match (git(&["rev-parse", "HEAD"]), git(&["status", "--porcelain"])) {
        (Some(rev), Some(status)) if !status.is_empty() => format!("{rev}-dirty"),
        (Some(rev), _) => rev,
        _ => "unknown".into(),
    }
}

/// Writes the set into `opts.out`: each file's vectors, header and bench, the set's top, the
/// manifest (last: a folder with a manifest is a whole set).
pub(super) fn write(
    exported: &Exported,
    opts: &Options,
    effects: EffectSet,
    origin: &Value,
) -> Result<(), VectorsError> {
    let Exported { export: ex, word_bits, points: [m, t, p], constants } = exported;
    let out = &opts.out;
    create_dir(out)?;
    let revision = git_revision();
    let entries = opts.table.entries().unwrap_or(0);
    let set = SetParameters { word_bits: *word_bits as u32, effects, entries, latency: UNIT_LATENCY };
    let put = |name: &str, text: &str| write_atomic(&out.join(name), text.as_bytes());
    let (mut files, mut benches, mut pipe) = (Vec::new(), Vec::new(), None);
    for (stage, file) in &ex.stages {
        let names: Vec<&str> = file.fields.iter().map(|f| f.name.as_str()).collect();
        let mut text = format!(
            "// footprint vectors: stage {stage}, format {} (WB {word_bits}, M {m}), table {}, {} vectors\n\
             // git {revision}; fields (inputs, then outputs): {}\n",
            opts.format.name(),
            opts.table,
            file.count,
            names.join(" ")
        );
        text.push_str(&file.lines);
        let name = format!("{stage}.hex");
        put(&name, &text)?;
        let (header, tb) = (format!("fields_{stage}.vh"), format!("tb_{stage}.v"));
        put(&header, &bench::header(stage, &file.fields)?)?;
        put(&tb, &bench::bench(stage, &file.fields)?)?;
        let parameters = bench::parameters(stage, &set);
        let flags: BTreeMap<&str, usize> =
            Flags::ALL.iter().enumerate().map(|(b, (_, n))| (*n, file.flags[b])).collect();
        let has_faces = file.fields.iter().any(|f| f.kind == Kind::Face && !f.input);
        let faces: BTreeMap<&str, usize> =
            Face::ALL.iter().map(|f| (f.name(), file.faces[f.code() as usize])).collect();
        let has_bins = file.bins.iter().any(|c| *c > 0);
        let boundary: BTreeMap<&str, Value> = ex
            .boundary
            .iter()
            .filter(|((s, _), _)| s == stage)
            .map(|((_, rule), counts)| {
                (
                    rule.as_str(),
                    json!(Side::ALL.iter().map(|s| (s.name(), counts[*s as usize])).collect::<BTreeMap<_, _>>()),
                )
            })
            .collect();
        files.push(json!({
            "stage": stage,
            "file": name,
            "vectors": file.count,
            "fields_per_vector": file.fields.len(),
            "fields": file.fields.iter().map(|f| f.manifest(*m, *p)).collect::<Vec<_>>(),
            "flags": flags,
            "saturated": file.flags[0],
            "faces": if has_faces { json!(faces) } else { Value::Null },
            "table_bins": if has_bins { json!(file.bins) } else { Value::Null },
            "boundary": if boundary.is_empty() { Value::Null } else { json!(boundary) },
            "module": format!("fp_{stage}"),
            "parameters": parameters.iter().map(|(k, v)| (k.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
            "header": header,
            "bench": tb,
        }));
        if *stage == UNIT {
            put(&format!("tb_{}.v", bench::PIPE), &bench::pipe_bench(&file.fields)?)?;
            pipe = Some((
                bench::PIPE,
                UNIT,
                file.count,
                bench::pipe_parameters(&set, pipe_latency(set.word_bits, set.effects.bump)),
            ));
        }
        benches.push((*stage, *stage, file.count, parameters));
    }
    let pipe = pipe.ok_or_else(|| VectorsError::Internal("no unit vectors".into()))?;
    let pipe_json = json!({
        "module": format!("fp_{}", pipe.0),
        "file": format!("{UNIT}.hex"),
        "header": format!("fields_{UNIT}.vh"),
        "bench": format!("tb_{}.v", pipe.0),
        "parameters": pipe.3.iter().map(|(k, v)| (k.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
    });
    benches.push(pipe);
    let top = format!("{SET_TOP}.v");
    put(&top, &bench::set_top(&benches))?;
    let manifest = json!({
        "generator": "footprint vectors",
        "git_revision": revision,
        "format": opts.format.name(),
        "pipeline": "mixed (decision 39)",
        "word_bits": word_bits,
        "accumulator_bits": 2 * word_bits,
        "mantissa_frac": m,
        "wide_frac": t,
        "plain_frac": p,
        "exponent_bits": EXP_BITS,
        "table": constants,
        "effects": effects.names().collect::<Vec<_>>(),
        "source": origin,
        "fragments": ex.fragments,
        "unrepresentable": ex.unrepresentable,
        "unreachable_flags": UNREACHABLE,
        "unit_latency_cycles": UNIT_LATENCY,
        "pipe_latency_cycles": pipe_latency(set.word_bits, set.effects.bump),
        "pipe": pipe_json,
        "files": files,
        "stages": StageKind::ALL.map(StageKind::name),
        "unit": UNIT,
        "set_bench": top,
    });
    let text = serde_json::to_string_pretty(&manifest).map_err(|e| VectorsError::Internal(e.to_string()))? + "\n";
    Ok(put("manifest.json", &text)?)
}
