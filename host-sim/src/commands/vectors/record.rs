//! Recording: [`trace`](pipeline::trace) of every fragment, each stage it tells turned into
//! its vector (the field table of [`fields`](super::fields)), the vectors gathered per file
//! with their flag, face and table-bin counts.

use super::boundary::{self, FragmentPoint, Side};
use super::fields::{Field, RawWord, Vector, FLAG_BITS, M, P};
use super::{VectorsError, UNIT};
use crate::numeric::convert;
use crate::numeric::formats::Format;
use crate::numeric::fragment::FragmentF64;
use footprint_core::mixed::pipeline::{self, p_frac, table_entry, BumpColumns, Sink, Stage};
use footprint_core::mixed::wide::{m_frac, t_frac};
use footprint_core::mixed::Block;
use footprint_core::mixed::{Eigenvectors, Num};
use footprint_core::table::TableConstants;
use footprint_core::{EffectSet, Effects, Exact, Exponent, Flags, Table, TableMode};
use serde_json::{json, Value};
use std::collections::BTreeMap;

/// One stage's vectors and their counts; `fields` is the stage's field table.
pub(super) struct StageFile {
    pub(super) fields: Vec<Field>,
    pub(super) lines: String,
    pub(super) count: usize,
    pub(super) flags: [usize; FLAG_BITS as usize],
    pub(super) faces: [usize; 6],
    pub(super) bins: Vec<usize>,
}

/// Everything one export writes: per file (a stage's name or [`UNIT`]) its vectors.
pub(super) struct Export {
    pub(super) stages: BTreeMap<&'static str, StageFile>,
    table_size: usize,
    /// Fragments exported.
    pub(super) fragments: usize,
    /// Fragments the format cannot represent (reported, not exported).
    pub(super) unrepresentable: Vec<String>,
    /// Per file and boundary rule, its directed vectors below, on and above the boundary.
    pub(super) boundary: BTreeMap<(&'static str, String), [usize; 3]>,
}

impl Export {
    fn new(table_size: usize) -> Self {
        Export {
            stages: BTreeMap::new(),
            table_size,
            fragments: 0,
            unrepresentable: Vec::new(),
            boundary: BTreeMap::new(),
        }
    }

    fn count_boundary(&mut self, stage: &'static str, rule: &str, side: Side) {
        self.boundary.entry((stage, rule.to_string())).or_default()[side as usize] += 1;
    }

    fn add(&mut self, stage: &'static str, v: &Vector, bin: Option<usize>) -> Result<(), VectorsError> {
        let t = self.table_size;
        let file = self.stages.entry(stage).or_insert_with(|| StageFile {
            fields: v.fields.clone(),
            lines: String::new(),
            count: 0,
            flags: [0; FLAG_BITS as usize],
            faces: [0; 6],
            bins: vec![0; t],
        });
        if file.fields != v.fields {
            return Err(VectorsError::Internal(format!("stage {stage} vectors with different fields")));
        }
        file.lines.push_str(&v.line());
        file.lines.push('\n');
        file.count += 1;
        if let Some(f) = v.flags {
            for (bit, c) in file.flags.iter_mut().enumerate() {
                *c += usize::from(f.0 & (1 << bit) != 0);
            }
        }
        if let Some(face) = v.face {
            file.faces[face.code() as usize] += 1;
        }
        if let Some(b) = bin {
            file.bins[b] += 1;
        }
        Ok(())
    }
}

/// An export in a fixed format, with what the manifest says of the format.
pub(super) struct Exported {
    pub(super) export: Export,
    pub(super) word_bits: i32,
    /// The mantissa, wide and plain-output points.
    pub(super) points: [i32; 3],
    /// The eigenvector table's constants and size (see [`Recorded::constants`]).
    pub(super) constants: Value,
}

/// The one dispatch from the run-time format to its word type: vectors are raw bits, so
/// fixed formats only; the RTL has tables only.
pub(super) fn export_format(
    frags: &[FragmentF64],
    points: Option<&[FragmentPoint]>,
    effects: EffectSet,
    table: TableMode,
    format: Format,
) -> Result<Exported, VectorsError> {
    fn export<F: RawWord>(
        frags: &[FragmentF64],
        points: Option<&[FragmentPoint]>,
        effects: EffectSet,
        table: TableMode,
    ) -> Result<Exported, VectorsError> {
        let export = footprint_core::with_effects!(effects, E => footprint_core::with_table!(table, V => export_with::<F, E, V>(frags, points)))?;
        Ok(Exported {
            export,
            word_bits: F::BITS,
            points: [m_frac::<F>(), t_frac::<F>(), p_frac::<F>()],
            constants: footprint_core::with_table!(table, V => V::constants::<F>()),
        })
    }
    if table == TableMode::Exact {
        return Err(VectorsError::ExactTable);
    }
    match format {
        Format::Fx64 => export::<i64>(frags, points, effects, table),
        Format::Fx32 => export::<i32>(frags, points, effects, table),
        Format::Fx16 => export::<i16>(frags, points, effects, table),
        f => Err(VectorsError::NotFixed(f)),
    }
}

/// What the exporter reads of an eigenvector mode: the table bin of r1 and the table's
/// constants (none for exact eigenvectors, which the RTL does not implement).
pub(super) trait Recorded: Eigenvectors {
    /// The table's size (0: no table).
    const ENTRIES: usize;
    /// The table bin of the normalised pair (c - a, 2b).
    fn bin<F: Num>(d: F, b2: F) -> Option<usize>;
    /// The table's constants as Q62 integers and as raw words @M.
    fn constants<F: RawWord>() -> Value;
    /// The split constants (sin 2g_k, cos 2g_k) @M, k < T - 1 (none for exact eigenvectors).
    fn splits<F: Num>() -> Vec<(F, F)>;
}

impl<const T: usize> Recorded for Table<T> {
    const ENTRIES: usize = T;

    fn bin<F: Num>(d: F, b2: F) -> Option<usize> {
        Some(table_entry::<F, T>(d, b2))
    }

    fn constants<F: RawWord>() -> Value {
        let c = TableConstants::<T>::VALUES;
        let raw = |q: &[i64]| q.iter().map(|x| F::constant(*x, m_frac::<F>()).raw() as i64).collect::<Vec<_>>();
        let splits = T - 1;
        json!({
            "entries": T,
            "q62": {"sin": &c.sin[..], "cos": &c.cos[..], "split_sin": &c.split_sin[..splits], "split_cos": &c.split_cos[..splits]},
            "raw": {"sin": raw(&c.sin), "cos": raw(&c.cos), "split_sin": raw(&c.split_sin[..splits]),
                    "split_cos": raw(&c.split_cos[..splits])},
        })
    }

    fn splits<F: Num>() -> Vec<(F, F)> {
        let c = F::table::<T>();
        c.split_sin.iter().zip(&c.split_cos).take(T - 1).map(|(s, c)| (*s, *c)).collect()
    }
}

impl Recorded for Exact {
    const ENTRIES: usize = 0;

    fn bin<F: Num>(_: F, _: F) -> Option<usize> {
        None
    }

    fn constants<F: RawWord>() -> Value {
        Value::Null
    }

    fn splits<F: Num>() -> Vec<(F, F)> {
        Vec::new()
    }
}

/// The vectors of `frags`, then (`--boundary`) the directed stage points and the boundary
/// fragments `points`, each counted under its rule and side.
fn export_with<F: RawWord, E: Effects, V: Recorded>(
    frags: &[FragmentF64],
    points: Option<&[FragmentPoint]>,
) -> Result<Export, VectorsError> {
    let mut export = Export::new(V::ENTRIES);
    let labelled = points.unwrap_or_default().iter().map(|p| (&p.fragment, Some(p)));
    for (i, (f, point)) in frags.iter().map(|f| (f, None)).chain(labelled).enumerate() {
        let (frag, conversion) = convert::fragment::<F>(f);
        if conversion.contains(Flags::SATURATED) {
            export.unrepresentable.push(format!("fragment {i}: an input saturates in {}", F::NAME));
            continue;
        }
        let flags = fragment_vectors::<F, E, V>(&frag, &mut export).map_err(|e| match e {
            VectorsError::Internal(why) => VectorsError::Internal(format!("fragment {i}: {why}")),
            other => other,
        })?;
        if let Some(p) = point {
            if p.side == Side::On && !flags.contains(p.raises) {
                return Err(VectorsError::Internal(format!(
                    "boundary fragment {} ({}) missed its flags",
                    p.rule,
                    p.side.name()
                )));
            }
            export.count_boundary(UNIT, &p.rule, p.side);
        }
        export.fragments += 1;
    }
    if points.is_some() {
        for p in boundary::points::<F, E, V>()? {
            let (name, v, bin) = stage_vector::<F, V>(&p.stage);
            export.add(name, &v, bin)?;
            export.count_boundary(name, &p.rule, p.side);
        }
    }
    Ok(export)
}

/// The sink that turns each stage [`trace`](pipeline::trace) tells into its vector.
struct Recorder<'a, V> {
    export: &'a mut Export,
    mode: std::marker::PhantomData<V>,
    /// The table bin of the fragment's r1 (none when isotropic or not reached).
    bin: Option<usize>,
    error: Option<VectorsError>,
}

impl<F: RawWord, V: Recorded> Sink<F> for Recorder<'_, V> {
    fn put(&mut self, stage: impl FnOnce() -> Stage<F>) {
        let (name, v, bin) = stage_vector::<F, V>(&stage());
        if name == "eigen" {
            self.bin = bin;
        }
        if let Err(e) = self.export.add(name, &v, bin) {
            self.error.get_or_insert(e);
        }
    }
}

/// A stage's file name and vector (hdl-tests/INTERFACE.md), with its table bin.
fn stage_vector<F: RawWord, V: Recorded>(stage: &Stage<F>) -> (&'static str, Vector, Option<usize>) {
    let (m, p) = (M, P);
    let mut v = Vector::default();
    let mut bin = None;
    match stage {
        Stage::Frame { n, h, frame, flags } => {
            v.mantissas("n", true, n).mantissas("h", true, h);
            v.words("e1", false, &frame.e1, m).words("e2", false, &frame.e2, m);
            v.word("n_len", false, frame.n_len, m - 1).flags(*flags);
        }
        Stage::Normal { n, frame, b, n_mod } => {
            v.mantissas("n", true, n).words("e1", true, &frame.e1, m).words("e2", true, &frame.e2, m);
            v.word("n_len", true, frame.n_len, m - 1).block("b", true, b).block("n_mod", false, n_mod);
        }
        Stage::Reflect { v: view, n, reflection, flags } => {
            v.mantissas("v", true, view).block("n", true, n).block("ray", false, &reflection.ray);
            v.word("nn", false, reflection.nn, m - 2).word("vn", false, reflection.vn, m - 2).flags(*flags);
        }
        Stage::Derivative { v: view, dv, n, dn, nn, vn, dr } => {
            v.mantissas("v", true, view).block("dv", true, dv).block("n", true, n).block("dn", true, dn);
            v.word("nn", true, *nn, m - 2).word("vn", true, *vn, m - 2).block("dr", false, dr);
        }
        Stage::BumpDerivative { v: view, n, w, vn, dr } => {
            v.mantissas("v", true, view).block("n", true, n).words("w", true, w, m);
            v.word("vn", true, *vn, m - 2).block("dr", false, dr);
        }
        Stage::Rotate { a, x, y } => {
            v.words("a", true, a.as_flattened(), m).block("x", true, x).block("y", false, y);
        }
        Stage::Face { ray, sample, flags } => {
            v.block("ray", true, ray).face("face", false, sample.face).words("uv", false, &sample.uv, m);
            v.word("inv", false, sample.inv, m - 1).exponent("inv_e", false, sample.inv_e.get()).flags(*flags);
        }
        Stage::Project { face, uv, x, y } => {
            v.face("face", true, *face).words("uv", true, uv, m).block("x", true, x).block("y", false, y);
        }
        Stage::Jacobian { face, uv, a, p: jac } => {
            v.face("face", true, *face).words("uv", true, uv, m).words("a", true, a.as_flattened(), m);
            v.words("p", false, jac.as_flattened(), m - 1);
        }
        Stage::Transform { p: jac, x, y } => {
            v.words("p", true, jac.as_flattened(), m - 1).block("x", true, x).block("y", false, y);
        }
        Stage::Factor { inv, inv_e, d, rho, bump, f } => {
            v.word("inv", true, *inv, m - 1).exponent("inv_e", true, inv_e.get());
            v.block("d0", true, &d[0]).block("d1", true, &d[1]).block("rho", true, rho);
            // Without bump the unit's factor stage reads zero bump columns (INTERFACE.md).
            let c = bump.unwrap_or(BumpColumns { m_e: [Block::ZERO; 2], rough: Block::ZERO, n_len: F::ZERO });
            v.block("me0", true, &c.m_e[0]).block("me1", true, &c.m_e[1]).block("rough", true, &c.rough);
            v.word("n_len", true, c.n_len, m - 1).block("f", false, f);
        }
        Stage::Eigen { f, eigen, flags } => {
            v.block("f", true, f).block("k", false, &eigen.k);
            v.block("l1sq", false, &eigen.lambda1_sq).block("l2sq", false, &eigen.lambda2_sq);
            v.words("major", false, &eigen.major, m).flags(*flags);
            bin = if eigen.pair.is_zero() { None } else { V::bin(eigen.pair.m[0], eigen.pair.m[1]) };
        }
        Stage::Assembly { l1sq, l2sq, major, fs, aniso, out, flags } => {
            v.block("l1sq", true, l1sq).block("l2sq", true, l2sq).words("major", true, major, m);
            v.count("fs", true, 5, *fs).count("ma", true, 5, *aniso).block("axes", false, &out.axes);
            v.count("probes_log2", false, 5, out.probes_log2).word("lod", false, out.lod, p);
            v.words("step", false, &out.step, p).flags(*flags);
        }
    }
    (stage.name(), v, bin)
}

/// Every stage vector of one fragment, and its unit vector; the footprint's flags.
fn fragment_vectors<F: RawWord, E: Effects, V: Recorded>(
    f: &pipeline::Fragment<F>,
    ex: &mut Export,
) -> Result<Flags, VectorsError> {
    let mut rec = Recorder::<V> { export: ex, mode: std::marker::PhantomData, bin: None, error: None };
    let fp = pipeline::trace::<F, E, V, _>(f, &mut rec);
    let (bin, error) = (rec.bin, rec.error);
    if let Some(e) = error {
        return Err(e);
    }
    if fp != pipeline::footprint::<F, E, V>(f) {
        return Err(VectorsError::Internal("the traced footprint differs from the untraced one".into()));
    }
    let (m, p) = (M, P);
    let mut u = Vector::default();
    for (name, b) in [("v", &f.v), ("dv_dx", &f.dv_dx), ("dv_dy", &f.dv_dy), ("n", &f.n)] {
        u.block(name, true, b);
    }
    for (name, b) in [("dn_dx", &f.dn_dx), ("dn_dy", &f.dn_dy), ("h", &f.h)] {
        u.block(name, true, b);
    }
    u.block("b", true, &f.b).block("rough", true, &f.rough).words("a", true, f.rotation.as_flattened(), m);
    u.count("face_size_log2", true, 32, f.face_size_log2).count("max_aniso_log2", true, 32, f.max_aniso_log2);
    u.block("rho", true, &f.pixel_radius);
    u.face("face", false, fp.face).words("uv", false, &fp.uv, m).block("k", false, &fp.k);
    u.block("axes", false, &fp.axes).words("major", false, &fp.major, m);
    u.count("probes_log2", false, 5, fp.probes_log2).word("lod", false, fp.lod, p);
    u.words("step", false, &fp.step, p).flags(fp.flags);
    let degenerate = fp.flags.contains(Flags::DEGENERATE);
    ex.add(UNIT, &u, if degenerate { None } else { bin })?;
    Ok(fp.flags)
}
