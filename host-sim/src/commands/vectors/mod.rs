//! `footprint vectors`: `$readmemh` test vectors of the mixed pipeline (decision 39) in a
//! fixed format, for the RTL unit (`hdl-tests/`): one file per stage the effect set enables
//! plus the whole unit, and a JSON manifest. The stages, their fields and their order are
//! those of `hdl-tests/INTERFACE.md`; each stage's values are what
//! [`footprint_core::mixed::pipeline::trace`] passes it and gets back, and the traced
//! footprint must equal the untraced one.

use crate::imaging::write_atomic;
use crate::numeric::convert::{self, HostNum};
use crate::numeric::formats::Format;
use crate::numeric::fragment::FragmentF64;
use crate::numeric::{corpus, hard};
use crate::scene::world::{self, Params};
use footprint_core::mixed::pipeline::{self, p_frac, table_entry, BumpColumns, Sink, Stage};
use footprint_core::mixed::wide::{m_frac, t_frac};
use footprint_core::mixed::Block;
use footprint_core::mixed::{Eigenvectors, Num};
use footprint_core::table::TableConstants;
use footprint_core::{EffectSet, Effects, Exact, Exponent, Face, Flags, Table, TableMode};
use glam::{DMat3, DVec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Width of every exponent field (the core's `i32`).
const EXP_BITS: u32 = 32;
/// Width of the flags field (core/src/flags.rs).
const FLAG_BITS: u32 = 9;
/// The flags no input can raise in fixed point (method.md 2b: `div_guard` covers divisors
/// other guards already exclude; `degenerate` inputs of the mixed formats convert exactly),
/// left out of the coverage requirement.
const UNREACHABLE: &[&str] = &["div_guard"];
/// Clocks from a fragment's inputs to its footprint in the RTL unit (`hdl-tests/rtl/fp_unit.v`:
/// one combinational datapath, registered outputs); its testbench reads it from the manifest.
const UNIT_LATENCY: u32 = 1;

/// A fixed format of the mixed pipeline as raw words.
pub trait RawWord: HostNum {
    /// The raw two's-complement word.
    fn raw(self) -> i128;
}

macro_rules! raw_word {
    ($($t:ty),*) => {$(
        impl RawWord for $t {
            fn raw(self) -> i128 {
                self as i128
            }
        }
    )*};
}
raw_word!(i16, i32, i64);

/// What a field holds; signedness and rules follow from it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// A block mantissa @M (raw word).
    Mantissa,
    /// A block exponent (i32).
    Exponent,
    /// A word of a fixed binary point (raw word).
    Word,
    /// The 9 status flags.
    Flags,
    /// A face code.
    Face,
    /// A small unsigned integer.
    Count,
}

/// One field of a vector; `point` is the binary point of a mantissa or word.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Field {
    name: String,
    input: bool,
    kind: Kind,
    width: u32,
    point: i32,
}

impl Field {
    fn manifest(&self) -> Value {
        let (signed, rounding, overflow) = match self.kind {
            Kind::Mantissa | Kind::Word if self.input => (true, "as given", "none"),
            Kind::Mantissa => (
                true,
                "block-normalised (largest |m| in [1/2, 1)): exact products and sums, floor at each \
                 normalisation and alignment; quotients truncate, roots floor (decision 39)",
                "none",
            ),
            Kind::Word => (true, "floor at the site's point, exact where its range allows (decision 39)", "none"),
            Kind::Exponent => (true, "exact", "i32 saturating add"),
            Kind::Flags => (false, "bit set, core/src/flags.rs order", "none"),
            Kind::Face | Kind::Count => (false, "exact", "none"),
        };
        let point = matches!(self.kind, Kind::Mantissa | Kind::Word).then_some(self.point);
        json!({
            "name": self.name,
            "direction": if self.input { "input" } else { "output" },
            "signed": signed,
            "width": self.width,
            "frac_bits": point,
            "rounding": rounding,
            "overflow": overflow,
        })
    }
}

/// One vector being built: its fields and values in order.
#[derive(Default)]
struct Vector {
    fields: Vec<Field>,
    values: Vec<i128>,
    flags: Option<Flags>,
    face: Option<Face>,
}

impl Vector {
    fn push(&mut self, name: String, input: bool, kind: Kind, width: u32, point: i32, value: i128) -> &mut Self {
        self.fields.push(Field { name, input, kind, width, point });
        self.values.push(value);
        self
    }
    fn block<F: RawWord, const N: usize>(&mut self, name: &str, input: bool, b: &Block<F, N>) -> &mut Self {
        self.mantissas(name, input, &b.m).exponent(&format!("{name}.e"), input, b.exponent())
    }
    /// A block's mantissas (`name.m` for one, else `name.m0 ..`), alone where a stage reads
    /// only them.
    fn mantissas<F: RawWord>(&mut self, name: &str, input: bool, m: &[F]) -> &mut Self {
        for (i, x) in m.iter().enumerate() {
            let field = if m.len() == 1 { format!("{name}.m") } else { format!("{name}.m{i}") };
            self.push(field, input, Kind::Mantissa, F::BITS as u32, m_frac::<F>(), x.raw());
        }
        self
    }
    fn word<F: RawWord>(&mut self, name: &str, input: bool, x: F, point: i32) -> &mut Self {
        self.push(name.to_string(), input, Kind::Word, F::BITS as u32, point, x.raw())
    }
    /// Plain words `name.0 ..` at one point.
    fn words<F: RawWord>(&mut self, name: &str, input: bool, xs: &[F], point: i32) -> &mut Self {
        for (i, x) in xs.iter().enumerate() {
            self.word(&format!("{name}.{i}"), input, *x, point);
        }
        self
    }
    fn exponent(&mut self, name: &str, input: bool, e: i32) -> &mut Self {
        self.push(name.to_string(), input, Kind::Exponent, EXP_BITS, 0, e as i128)
    }
    fn count(&mut self, name: &str, input: bool, width: u32, x: u32) -> &mut Self {
        self.push(name.to_string(), input, Kind::Count, width, 0, x as i128)
    }
    fn face(&mut self, name: &str, input: bool, face: Face) -> &mut Self {
        if !input {
            self.face = Some(face);
        }
        self.push(name.to_string(), input, Kind::Face, 3, 0, face.code() as i128)
    }
    fn flags(&mut self, f: Flags) -> &mut Self {
        self.flags = Some(f);
        self.push("flags".to_string(), false, Kind::Flags, FLAG_BITS, 0, f.0 as i128)
    }
    fn line(&self) -> String {
        let words: Vec<String> = self
            .fields
            .iter()
            .zip(&self.values)
            .map(|(f, v)| format!("{:0w$x}", v & ((1i128 << f.width) - 1), w = f.width.div_ceil(4) as usize))
            .collect();
        words.join(" ")
    }
}

/// One stage's vectors and their counts.
struct StageFile {
    fields: Vec<Field>,
    lines: String,
    count: usize,
    flags: [usize; FLAG_BITS as usize],
    faces: [usize; 6],
    bins: Vec<usize>,
}

/// Everything one export writes.
pub struct Export {
    stages: BTreeMap<&'static str, StageFile>,
    table_size: usize,
    /// Fragments exported.
    pub fragments: usize,
    /// Fragments the format cannot represent (reported, not exported).
    pub unrepresentable: Vec<String>,
}

impl Export {
    fn new(table_size: usize) -> Self {
        Export { stages: BTreeMap::new(), table_size, fragments: 0, unrepresentable: Vec::new() }
    }

    fn add(&mut self, stage: &'static str, v: &Vector, bin: Option<usize>) -> Result<(), String> {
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
            return Err(format!("internal: stage {stage} vectors with different fields"));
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

/// Where the fragments come from.
pub enum Source {
    /// `count` steered random fragments from `seed`.
    Random {
        /// Fragment count.
        count: usize,
        /// Seed.
        seed: u64,
    },
    /// Every `stride`-th pixel of a scene.
    Scene {
        /// The scene file.
        path: PathBuf,
        /// Pixel stride.
        stride: usize,
    },
    /// No fragments but the hard cases.
    HardOnly,
}

/// What to export.
pub struct Options {
    /// The fragments.
    pub source: Source,
    /// Add the hard cases of method.md section 3.
    pub hard: bool,
    /// A fixed format of the mixed pipeline.
    pub format: Format,
    /// Eigenvector table (the RTL has no exact mode).
    pub table: TableMode,
    /// The effect set (random and hard fragments; a scene brings its own).
    pub effects: EffectSet,
    /// Output folder.
    pub out: PathBuf,
    /// Fail unless every reachable flag, face and table bin has this many unit vectors.
    pub require_coverage: Option<usize>,
}

/// One random fragment steered by `i` towards a guard, a face edge or a clamp (method.md
/// 2b, 3): plain random fragments for half of the indices, the rest cycling through the
/// cases that uniform inputs almost never reach.
pub fn steered_fragment(rng: &mut Pcg64, effects: EffectSet, i: usize) -> FragmentF64 {
    let mut f = corpus::random_fragment(rng, effects);
    let dv_scale = f.dv_dx.length();
    match i % 16 {
        8 => f.n = -f.n,
        9 => {
            if let Some(b) = f.bump.as_mut() {
                let tilt = DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 0.0);
                b.h = (f.n + tilt * f.n.length() * 2f64.powi(-rng.random_range(11..30))) * rng.random_range(0.1..10.0);
            }
        }
        10 => exact_geometry(rng, &mut f, true),
        11 => exact_geometry(rng, &mut f, false),
        12 => f.dv_dy *= 10f64.powf(rng.random_range(-6.0..-2.0)),
        13 => {
            let grow = f.v.length() / dv_scale * rng.random_range(1.0..100.0);
            f.dv_dx *= grow;
            f.dv_dy *= grow;
        }
        14 => {
            let grow = f.v.length() / dv_scale * 10f64.powf(rng.random_range(5.0..7.0));
            f.dv_dx *= grow;
        }
        15 => {
            if rng.random_bool(0.5) {
                f.n = DVec3::ZERO;
            } else {
                f.v = DVec3::ZERO;
            }
        }
        _ => {}
    }
    f
}

/// Geometry whose rounding is exact: n along z, dyadic v and derivatives, an axis
/// permutation for the cube, no bump slope. `tie`: the reflected ray lies exactly on a face
/// edge or corner; otherwise the footprint is exactly isotropic (no curvature, no roughness).
fn exact_geometry(rng: &mut Pcg64, f: &mut FragmentF64, tie: bool) {
    let dyadic = |rng: &mut Pcg64| rng.random_range(1..256) as f64 / 256.0;
    let sign = |rng: &mut Pcg64| if rng.random_bool(0.5) { 1.0 } else { -1.0 };
    let scale = 2f64.powi(rng.random_range(-8..12));
    f.n = DVec3::Z * 2f64.powi(rng.random_range(-8..8));
    if tie {
        let (a, b) = (dyadic(rng), dyadic(rng) * 0.5);
        // r = (v.x, v.y, -v.z): ties x = z, y = z, x = y or a corner.
        let v = match rng.random_range(0..4) {
            0 => DVec3::new(sign(rng) * a, sign(rng) * b * a, -a),
            1 => DVec3::new(sign(rng) * b * a, sign(rng) * a, -a),
            2 => DVec3::new(sign(rng) * a, sign(rng) * a, -b * a),
            _ => DVec3::new(sign(rng) * a, sign(rng) * a, -a),
        };
        f.v = v * scale;
        f.dv_dx = DVec3::new(dyadic(rng), dyadic(rng), 0.0) * scale / 64.0;
        f.dv_dy = DVec3::new(-dyadic(rng), dyadic(rng), 0.0) * scale / 64.0;
    } else {
        f.v = DVec3::new(0.0, 0.0, -1.0) * scale;
        let d = dyadic(rng) * scale / 64.0;
        f.dv_dx = DVec3::X * d;
        f.dv_dy = DVec3::Y * d;
        f.dn_dx = DVec3::ZERO;
        f.dn_dy = DVec3::ZERO;
    }
    if let Some(b) = f.bump.as_mut() {
        b.b = [0.0, 0.0];
        if !tie {
            b.rough = [0.0; 3];
        }
    }
    if f.rotation.is_some() {
        let perms =
            [DMat3::IDENTITY, DMat3::from_cols(DVec3::Y, DVec3::Z, DVec3::X), DMat3::from_diagonal(-DVec3::ONE)];
        f.rotation = Some(perms[rng.random_range(0..perms.len())]);
    }
}

/// The fragment as the effect set runs it: a rotation (identity) and a bump (flat) where
/// the set has them and the fragment does not.
fn completed(mut f: FragmentF64, effects: EffectSet) -> FragmentF64 {
    if effects.rotation && f.rotation.is_none() {
        f.rotation = Some(DMat3::IDENTITY);
    }
    if effects.bump && f.bump.is_none() {
        f.bump = Some(crate::numeric::fragment::BumpF64 { h: DVec3::X, b: [0.0; 2], rough: [0.0; 3] });
    }
    f
}

/// Runs an export and writes it; returns a one-line summary.
pub fn run(opts: &Options) -> Result<String, String> {
    let (fragments, effects, origin) = fragments(opts)?;
    let exported = export_format(&fragments, effects, opts.table, opts.format)?;
    let export = &exported.export;
    let coverage = coverage_gaps(export, opts.require_coverage);
    if !coverage.is_empty() {
        return Err(format!("coverage below {}: {}", opts.require_coverage.unwrap_or(0), coverage.join(", ")));
    }
    write(&exported, opts, effects, &origin)?;
    let vectors: usize = export.stages.values().map(|s| s.count).sum();
    Ok(format!(
        "{} fragments, {} vectors in {} files, {} unrepresentable, into {}",
        export.fragments,
        vectors,
        export.stages.len(),
        export.unrepresentable.len(),
        opts.out.display()
    ))
}

/// The fragments of `opts` with their effect set and a description of their origin.
fn fragments(opts: &Options) -> Result<(Vec<FragmentF64>, EffectSet, Value), String> {
    let mut out = Vec::new();
    let (effects, origin) = match &opts.source {
        Source::Random { count, seed } => {
            let mut rng = Pcg64::seed_from_u64(*seed);
            out.extend((0..*count).map(|i| steered_fragment(&mut rng, opts.effects, i)));
            (opts.effects, json!({"random": count, "seed": seed, "scene": Value::Null}))
        }
        Source::Scene { path, stride } => {
            let world = world::load_worlds(std::slice::from_ref(path), false)?.remove(0);
            out.extend(world.fragments(*stride, &Params::default()));
            (
                world.effects,
                json!({"random": 0, "seed": Value::Null, "scene": path.display().to_string(), "stride": stride}),
            )
        }
        Source::HardOnly => (opts.effects, json!({"random": 0, "seed": Value::Null, "scene": Value::Null})),
    };
    if opts.hard {
        out.extend(hard::cases().into_iter().map(|c| c.fragment));
    }
    let origin = match origin {
        Value::Object(mut m) => {
            m.insert("hard".into(), json!(opts.hard));
            Value::Object(m)
        }
        v => v,
    };
    Ok((out.into_iter().map(|f| completed(f, effects)).collect(), effects, origin))
}

/// An export in a fixed format, with what the manifest says of the format.
struct Exported {
    export: Export,
    word_bits: i32,
    /// The mantissa, wide and plain-output points.
    points: [i32; 3],
    /// The eigenvector table's constants (see [`table_constants`]).
    constants: Value,
}

/// The one dispatch from the run-time format to its word type: vectors are raw bits, so
/// fixed formats only; the RTL has tables only.
fn export_format(
    frags: &[FragmentF64],
    effects: EffectSet,
    table: TableMode,
    format: Format,
) -> Result<Exported, String> {
    fn export<F: RawWord>(frags: &[FragmentF64], effects: EffectSet, table: TableMode) -> Result<Exported, String> {
        let export = footprint_core::with_effects!(effects, E => footprint_core::with_table!(table, V => export_with::<F, E, V>(frags)))?;
        Ok(Exported {
            export,
            word_bits: F::BITS,
            points: [m_frac::<F>(), t_frac::<F>(), p_frac::<F>()],
            constants: footprint_core::with_table!(table, V => V::constants::<F>()),
        })
    }
    if table == TableMode::Exact {
        return Err("table exact: the RTL follows a table (10, 16, 32 or 64 entries)".into());
    }
    match format {
        Format::Fx64 => export::<i64>(frags, effects, table),
        Format::Fx32 => export::<i32>(frags, effects, table),
        Format::Fx16 => export::<i16>(frags, effects, table),
        f => Err(format!("format {}: vectors and traces need a fixed-point format (raw bits)", f.name())),
    }
}

/// What the exporter reads of an eigenvector mode: the table bin of r1 and the table's
/// constants (none for exact eigenvectors, which the RTL does not implement).
trait Recorded: Eigenvectors {
    /// The table's size (0: no table).
    const ENTRIES: usize;
    /// The table bin of the normalised pair (c - a, 2b).
    fn bin<F: Num>(d: F, b2: F) -> Option<usize>;
    /// The table's constants as Q62 integers and as raw words @M.
    fn constants<F: RawWord>() -> Value;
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
}

impl Recorded for Exact {
    const ENTRIES: usize = 0;

    fn bin<F: Num>(_: F, _: F) -> Option<usize> {
        None
    }

    fn constants<F: RawWord>() -> Value {
        Value::Null
    }
}

fn export_with<F: RawWord, E: Effects, V: Recorded>(frags: &[FragmentF64]) -> Result<Export, String> {
    let mut export = Export::new(V::ENTRIES);
    for (i, f) in frags.iter().enumerate() {
        let (frag, conversion) = convert::fragment::<F>(f);
        if conversion.contains(Flags::SATURATED) {
            export.unrepresentable.push(format!("fragment {i}: an input saturates in {}", F::NAME));
            continue;
        }
        fragment_vectors::<F, E, V>(&frag, &mut export).map_err(|e| format!("fragment {i}: {e}"))?;
        export.fragments += 1;
    }
    Ok(export)
}

/// The sink that turns each stage [`trace`](pipeline::trace) tells into its vector.
struct Recorder<'a, V> {
    export: &'a mut Export,
    mode: std::marker::PhantomData<V>,
    /// The table bin of the fragment's r1 (none when isotropic or not reached).
    bin: Option<usize>,
    error: Option<String>,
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
    let (m, p) = (m_frac::<F>(), p_frac::<F>());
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

/// Every stage vector of one fragment, and its unit vector.
fn fragment_vectors<F: RawWord, E: Effects, V: Recorded>(
    f: &pipeline::Fragment<F>,
    ex: &mut Export,
) -> Result<(), String> {
    let mut rec = Recorder::<V> { export: ex, mode: std::marker::PhantomData, bin: None, error: None };
    let fp = pipeline::trace::<F, E, V, _>(f, &mut rec);
    let (bin, error) = (rec.bin, rec.error);
    if let Some(e) = error {
        return Err(e);
    }
    if fp != pipeline::footprint::<F, E, V>(f) {
        return Err("internal: the traced footprint differs from the untraced one".into());
    }
    let (m, p) = (m_frac::<F>(), p_frac::<F>());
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
    ex.add("unit", &u, if degenerate { None } else { bin })
}

/// The reachable flags, faces and table bins of the unit file with fewer than `min` vectors.
fn coverage_gaps(ex: &Export, min: Option<usize>) -> Vec<String> {
    let Some(min) = min else { return Vec::new() };
    let Some(unit) = ex.stages.get("unit") else { return vec!["no unit vectors".into()] };
    let mut gaps = Vec::new();
    for (bit, (_, name)) in Flags::ALL.iter().enumerate() {
        if !UNREACHABLE.contains(name) && unit.flags[bit] < min {
            gaps.push(format!("flag {name} ({})", unit.flags[bit]));
        }
    }
    for face in Face::ALL {
        if unit.faces[face.code() as usize] < min {
            gaps.push(format!("face {} ({})", face.name(), unit.faces[face.code() as usize]));
        }
    }
    for (j, c) in unit.bins.iter().enumerate() {
        if *c < min {
            gaps.push(format!("table bin {j} ({c})"));
        }
    }
    gaps
}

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

fn write(exported: &Exported, opts: &Options, effects: EffectSet, origin: &Value) -> Result<(), String> {
    let Exported { export: ex, word_bits, points: [m, t, p], constants } = exported;
    let out = &opts.out;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let revision = git_revision();
    let mut files = Vec::new();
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
        write_atomic(&out.join(&name), text.as_bytes())?;
        let flags: BTreeMap<&str, usize> =
            Flags::ALL.iter().enumerate().map(|(b, (_, n))| (*n, file.flags[b])).collect();
        let has_faces = file.fields.iter().any(|f| f.kind == Kind::Face && !f.input);
        let faces: BTreeMap<&str, usize> =
            Face::ALL.iter().map(|f| (f.name(), file.faces[f.code() as usize])).collect();
        let has_bins = file.bins.iter().any(|c| *c > 0);
        files.push(json!({
            "stage": stage,
            "file": name,
            "vectors": file.count,
            "fields_per_vector": file.fields.len(),
            "fields": file.fields.iter().map(Field::manifest).collect::<Vec<_>>(),
            "flags": flags,
            "saturated": file.flags[0],
            "faces": if has_faces { json!(faces) } else { Value::Null },
            "table_bins": if has_bins { json!(file.bins) } else { Value::Null },
        }));
    }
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
        "files": files,
    });
    let text = serde_json::to_string_pretty(&manifest).map_err(|e| e.to_string())? + "\n";
    write_atomic(&out.join("manifest.json"), text.as_bytes())
}

/// The vectors of one fragment by stage, for `footprint eval --trace`: per stage, each
/// vector's fields as `{"hex": raw bits, "value": decoded}` (a mantissa decoded with its
/// block's exponent, a word at its point, an exponent or code as is).
pub fn trace_fragment(f: &FragmentF64, effects: EffectSet, format: Format, table: TableMode) -> Result<Value, String> {
    let frags = [completed(*f, effects)];
    let Exported { export: ex, .. } = export_format(&frags, effects, table, format)?;
    if let Some(e) = ex.unrepresentable.first() {
        return Err(e.clone());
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
                                json!(x as f64 * 2f64.powi(exp as i32 - field.point))
                            }
                            Kind::Word => json!(x as f64 * 2f64.powi(-field.point)),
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
