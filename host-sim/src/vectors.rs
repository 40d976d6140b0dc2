//! `footprint vectors`: `$readmemh` test vectors of the core's fixed-point pipeline for the
//! RTL unit (`hdl-tests/`), one file per stage the effect set enables plus the whole unit,
//! and a JSON manifest. The stages, their fields and their order are those of
//! `hdl-tests/INTERFACE.md`; every stage is recomputed from the values `trace` passes it,
//! with its own flags, and checked against the trace.

use crate::convert::{self, HostScalar};
use crate::formats::Format;
use crate::fragment::FragmentF64;
use crate::imaging::write_atomic;
use crate::{corpus, demo, hard, render};
use fixed::traits::Fixed;
use footprint_core::covariance::{self, BumpColumns};
use footprint_core::eigen::{self, Eigen};
use footprint_core::math::{self, Block};
use footprint_core::reflect::{self, Reflection};
use footprint_core::table::TableConstants;
use footprint_core::{assembly, cube, frame, normal, trace, EffectSet, Effects, Face, Flags, Fragment, Table};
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
/// The flags no input can raise (method.md 2b: `div_guard` covers divisors other guards
/// already exclude), left out of the coverage requirement.
const UNREACHABLE: &[&str] = &["div_guard"];
/// Clocks from a fragment's inputs to its footprint in the RTL unit (`hdl-tests/rtl/fp_unit.v`:
/// one combinational datapath, registered outputs); its testbench reads it from the manifest.
const UNIT_LATENCY: u32 = 1;

/// A fixed format as raw words.
pub trait RawWord: HostScalar {
    /// Bits of the raw word.
    const WORD_BITS: u32;
    /// Fraction bits.
    const FRAC: u32;
    /// The raw two's-complement word.
    fn raw(self) -> i64;
}

impl<T: HostScalar + Fixed> RawWord for T
where
    T::Bits: Into<i64>,
{
    const WORD_BITS: u32 = T::INT_NBITS + T::FRAC_NBITS;
    const FRAC: u32 = T::FRAC_NBITS;
    fn raw(self) -> i64 {
        self.to_bits().into()
    }
}

/// What a field holds; signedness, fraction bits and rules follow from it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// A block mantissa (raw word).
    Mantissa,
    /// A block exponent (i32).
    Exponent,
    /// A plain value of the format (raw word).
    Plain,
    /// The 9 status flags.
    Flags,
    /// A face code.
    Face,
    /// A small unsigned integer.
    Count,
}

/// One field of a vector.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Field {
    name: String,
    input: bool,
    kind: Kind,
    width: u32,
}

impl Field {
    fn manifest(&self, frac: u32) -> Value {
        let (signed, frac_bits, rounding, overflow) = match self.kind {
            Kind::Mantissa if self.input => (true, frac, "as given", "none"),
            Kind::Mantissa => (
                true,
                frac,
                "block-normalised: exact products and sums, one floor per normalisation; quotients \
                 truncate toward zero, roots floor (core/src/math.rs)",
                "none within a block (normalised); a saturating step raises flags bit 0",
            ),
            Kind::Exponent => (true, 0, "exact", "i32 saturating add and subtract"),
            Kind::Plain if self.input => (true, frac, "as given", "none"),
            Kind::Plain => (true, frac, "floor (math::to_plain)", "saturates to the word's range, flags bit 0"),
            Kind::Flags => (false, 0, "bit set, core/src/flags.rs order", "none"),
            Kind::Face | Kind::Count => (false, 0, "exact", "none"),
        };
        json!({
            "name": self.name,
            "direction": if self.input { "input" } else { "output" },
            "signed": signed,
            "width": self.width,
            "frac_bits": frac_bits,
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
    fn push(&mut self, name: String, input: bool, kind: Kind, width: u32, value: i128) {
        self.fields.push(Field { name, input, kind, width });
        self.values.push(value);
    }
    fn block<S: RawWord, const N: usize>(&mut self, name: &str, input: bool, b: &Block<S, N>) -> &mut Self {
        for (i, m) in b.mantissa.iter().enumerate() {
            let field = if N == 1 { format!("{name}.m") } else { format!("{name}.m{i}") };
            self.push(field, input, Kind::Mantissa, S::WORD_BITS, m.raw() as i128);
        }
        self.push(format!("{name}.e"), input, Kind::Exponent, EXP_BITS, b.exponent() as i128);
        self
    }
    fn plain<S: RawWord>(&mut self, name: &str, input: bool, x: S) -> &mut Self {
        self.push(name.to_string(), input, Kind::Plain, S::WORD_BITS, x.raw() as i128);
        self
    }
    /// The plain rotation A, row-major (`a00` .. `a22`), as inputs.
    fn rotation<S: RawWord>(&mut self, a: &[[S; 3]; 3]) -> &mut Self {
        for (r, row) in a.iter().enumerate() {
            for (c, x) in row.iter().enumerate() {
                self.plain(&format!("a{r}{c}"), true, *x);
            }
        }
        self
    }
    fn count(&mut self, name: &str, input: bool, width: u32, x: u32) -> &mut Self {
        self.push(name.to_string(), input, Kind::Count, width, x as i128);
        self
    }
    fn face(&mut self, name: &str, input: bool, face: Face) -> &mut Self {
        self.push(name.to_string(), input, Kind::Face, 3, face.code() as i128);
        if !input {
            self.face = Some(face);
        }
        self
    }
    fn flags(&mut self, f: Flags) -> &mut Self {
        self.push("flags".to_string(), false, Kind::Flags, FLAG_BITS, f.0 as i128);
        self.flags = Some(f);
        self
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
    /// A fixed format.
    pub format: Format,
    /// Eigenvector table size: 10, 16, 32 or 64.
    pub table: usize,
    /// The effect set (random and hard fragments; a scene brings its own).
    pub effects: EffectSet,
    /// Output folder.
    pub out: PathBuf,
    /// Fail unless every reachable flag, face and table bin has this many unit vectors.
    pub require_coverage: Option<usize>,
}

/// Parses `--effects`: `full`, `aperture`, or a comma list of curvature, bump, rotation.
pub fn parse_effects(s: &str) -> Result<EffectSet, String> {
    if s == "full" {
        return Ok(EffectSet::FULL);
    }
    let mut set = EffectSet::default();
    for name in s.split(',').map(str::trim) {
        match name {
            "aperture" => {}
            "curvature" => set.curvature = true,
            "bump" => set.bump = true,
            "rotation" => set.rotation = true,
            _ => return Err(format!("unknown effect {name:?} (aperture, curvature, bump, rotation, full)")),
        }
    }
    Ok(set)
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
        f.bump = Some(crate::fragment::BumpF64 { h: DVec3::X, b: [0.0; 2], rough: [0.0; 3] });
    }
    f
}

/// Runs an export and writes it; returns a one-line summary.
pub fn run(opts: &Options) -> Result<String, String> {
    if !matches!(opts.table, 10 | 16 | 32 | 64) {
        return Err(format!("--table {}: the RTL tables are 10, 16, 32 and 64", opts.table));
    }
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
            let world = demo::load_worlds(std::slice::from_ref(path), false)?.remove(0);
            let (w, h) = (world.camera.width, world.camera.height);
            for i in (0..(w * h) as usize).step_by((*stride).max(1)) {
                let (x, y) = (i as u32 % w, i as u32 / w);
                if let Some((f, _)) = render::fragment(&world, x, y, &render::Params::default()) {
                    out.push(f);
                }
            }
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
    word_bits: u32,
    frac: u32,
    /// The eigenvector table's constants (see [`table_constants`]).
    constants: Value,
}

/// The one dispatch from the run-time format to its type: vectors are raw bits, so fixed
/// formats only.
fn export_format(frags: &[FragmentF64], effects: EffectSet, table: usize, format: Format) -> Result<Exported, String> {
    fn export<S: RawWord>(
        frags: &[FragmentF64],
        effects: EffectSet,
        table: usize,
        format: Format,
    ) -> Result<Exported, String> {
        let export = footprint_core::with_effects!(effects, E => match table {
            16 => export_with::<S, E, 16>(frags, format),
            32 => export_with::<S, E, 32>(frags, format),
            64 => export_with::<S, E, 64>(frags, format),
            _ => export_with::<S, E, 10>(frags, format),
        })?;
        Ok(Exported { export, word_bits: S::WORD_BITS, frac: S::FRAC, constants: table_constants_in::<S>(table) })
    }
    match format {
        Format::I16f16 => export::<fixed::types::I16F16>(frags, effects, table, format),
        Format::I8f24 => export::<fixed::types::I8F24>(frags, effects, table, format),
        Format::I32f32 => export::<fixed::types::I32F32>(frags, effects, table, format),
        Format::I4f12 => export::<fixed::types::I4F12>(frags, effects, table, format),
        Format::I1f15 => export::<fixed::types::I1F15>(frags, effects, table, format),
        f => Err(format!("format {}: vectors and traces need a fixed-point format (raw bits)", f.name())),
    }
}

fn export_with<S: RawWord, E: Effects, const T: usize>(
    frags: &[FragmentF64],
    format: Format,
) -> Result<Export, String> {
    let mut export = Export::new(T);
    for (i, f) in frags.iter().enumerate() {
        let (frag, conversion) = convert::fragment::<S>(f);
        if conversion.contains(Flags::SATURATED) {
            export.unrepresentable.push(format!("fragment {i}: an input saturates in {}", format.name()));
            continue;
        }
        fragment_vectors::<S, E, T>(&frag, &mut export).map_err(|e| format!("fragment {i}: {e}"))?;
        export.fragments += 1;
    }
    Ok(export)
}

/// A stage's fresh result must equal what `trace` recorded.
fn same<X: PartialEq>(stage: &str, fresh: &X, traced: &X) -> Result<(), String> {
    if fresh == traced {
        Ok(())
    } else {
        Err(format!("internal: stage {stage} recomputed differs from the trace"))
    }
}

/// The table bin of K (None when isotropic: r1 comes from no bin).
fn table_bin<S: RawWord, const T: usize>(k: &Block<S, 3>) -> Option<usize> {
    let sh = eigen::shape(k, &mut Flags::default());
    if sh.c_minus_a.is_zero() && sh.b.is_zero() {
        return None;
    }
    Some(eigen::table_index::<S, T>(&sh).min(T - 1))
}

/// Every stage vector of one fragment, and its unit vector.
fn fragment_vectors<S: RawWord, E: Effects, const T: usize>(raw: &Fragment<S>, ex: &mut Export) -> Result<(), String> {
    let t = trace::<S, E, Table<T>>(raw);
    let f = t.input;
    let fp = t.footprint;
    // The unit, end to end.
    let mut u = Vector::default();
    for (name, b) in [("v", &raw.v), ("dv_dx", &raw.dv_dx), ("dv_dy", &raw.dv_dy), ("n", &raw.n)] {
        u.block(name, true, b);
    }
    for (name, b) in [("dn_dx", &raw.dn_dx), ("dn_dy", &raw.dn_dy), ("h", &raw.h)] {
        u.block(name, true, b);
    }
    u.block("b", true, &raw.b).block("rough", true, &raw.rough).rotation(&raw.rotation);
    u.count("face_size_log2", true, 32, raw.face_size_log2).count("max_aniso_log2", true, 32, raw.max_aniso_log2);
    u.block("rho", true, &raw.pixel_radius);
    u.face("face", false, fp.face).plain("u", false, fp.uv[0]).plain("v", false, fp.uv[1]);
    u.block("k", false, &fp.k).block("axes", false, &fp.axes);
    u.plain("major0", false, fp.major[0]).plain("major1", false, fp.major[1]);
    u.count("probes_log2", false, 5, fp.assembly.probes_log2).plain("lod", false, fp.assembly.lod);
    u.plain("step0", false, fp.assembly.step[0]).plain("step1", false, fp.assembly.step[1]).flags(fp.flags);
    let degenerate = fp.flags.contains(Flags::DEGENERATE);
    ex.add("unit", &u, if degenerate { None } else { table_bin::<S, T>(&fp.k) })?;

    // Input blocks.
    let mut inputs = vec![(&raw.v, &f.v), (&raw.dv_dx, &f.dv_dx), (&raw.dv_dy, &f.dv_dy), (&raw.n, &f.n)];
    if E::CURVATURE {
        inputs.extend([(&raw.dn_dx, &f.dn_dx), (&raw.dn_dy, &f.dn_dy)]);
    }
    if E::BUMP {
        inputs.extend([(&raw.h, &f.h), (&raw.rough, &f.rough)]);
    }
    for (x, traced) in inputs {
        let y = x.normalised();
        same("renormalise", &y, traced)?;
        ex.add("renormalise", Vector::default().block("x", true, x).block("y", false, &y).flags(Flags::NONE), None)?;
    }
    if f.n.is_zero() {
        return Ok(());
    }
    // Steps 1-2.
    let mut n = f.n;
    let fr = if E::BUMP {
        let mut fl = Flags::NONE;
        let fr = frame::local_frame(&f.n, &f.h, &mut fl);
        same("frame", &Some(fr), &t.frame)?;
        let mut v = Vector::default();
        v.block("n", true, &f.n).block("h", true, &f.h);
        ex.add(
            "frame",
            v.block("e1", false, &fr.e1).block("e2", false, &fr.e2).block("n_len", false, &fr.n_len).flags(fl),
            None,
        )?;
        let mut fl = Flags::NONE;
        n = normal::perturbed_normal(&f.n, &fr, &f.b, &mut fl);
        let mut v = Vector::default();
        v.block("n", true, &f.n).block("e1", true, &fr.e1).block("e2", true, &fr.e2).block("n_len", true, &fr.n_len);
        ex.add("normal", v.block("b", true, &f.b).block("n_mod", false, &n).flags(fl), None)?;
        Some(fr)
    } else {
        None
    };
    same("normal", &n, &t.normal)?;
    // Steps 3-4, 7.
    let mut fl = Flags::NONE;
    let refl = reflect::reflect(&f.v, &n, &mut fl);
    same("reflect", &refl, &t.reflection)?;
    let Reflection { ray, n_dot_n, v_dot_n } = refl;
    let mut v = Vector::default();
    v.block("v", true, &f.v).block("n", true, &n).block("ray", false, &ray);
    ex.add("reflect", v.block("n_dot_n", false, &n_dot_n).block("v_dot_n", false, &v_dot_n).flags(fl), None)?;
    if ray.is_zero() {
        return Ok(());
    }
    let mut dr = [Block::ZERO; 2];
    for (i, (dv, dn)) in [(&f.dv_dx, &f.dn_dx), (&f.dv_dy, &f.dn_dy)].into_iter().enumerate() {
        let mut fl = Flags::NONE;
        dr[i] = reflect::reflected_derivative::<S, E>(&f.v, dv, &n, dn, &refl, &mut fl);
        let mut v = Vector::default();
        v.block("v", true, &f.v).block("dv", true, dv).block("n", true, &n).block("dn", true, dn);
        v.block("n_dot_n", true, &n_dot_n).block("v_dot_n", true, &v_dot_n);
        ex.add("derivative", v.block("dr", false, &dr[i]).flags(fl), None)?;
    }
    let mut bump = fr.map(|fr| [fr.e1, fr.e2]);
    if let Some(ws) = bump.as_mut() {
        for w in ws.iter_mut() {
            let mut fl = Flags::NONE;
            let out = reflect::bump_derivative(&f.v, &n, w, &refl, &mut fl);
            let mut v = Vector::default();
            v.block("v", true, &f.v).block("n", true, &n).block("w", true, w).block("v_dot_n", true, &v_dot_n);
            ex.add("bump_derivative", v.block("dr", false, &out).flags(fl), None)?;
            *w = out;
        }
    }
    let mut ray = ray;
    if E::ROTATION {
        let mut rotate = |x: &mut Block<S, 3>| {
            let mut fl = Flags::NONE;
            let y = reflect::rotate(&f.rotation, x, &mut fl);
            let mut v = Vector::default();
            v.rotation(&f.rotation).block("x", true, x).block("y", false, &y).flags(fl);
            let result = ex.add("rotate", &v, None);
            *x = y;
            result
        };
        rotate(&mut ray)?;
        for x in dr.iter_mut().chain(bump.iter_mut().flatten()) {
            rotate(x)?;
        }
    }
    same("rotate", &ray, &t.ray)?;
    same("derivative", &dr, &t.ray_derivatives)?;
    same("bump_derivative", &bump, &t.bump_derivatives)?;
    // Step 5.
    let mut fl = Flags::NONE;
    let sample = cube::select_face(&ray, &mut fl);
    same("face", &sample, &t.face)?;
    let mut v = Vector::default();
    v.block("ray", true, &ray).face("face", false, sample.face).plain("u", false, sample.uv[0]);
    ex.add("face", v.plain("v", false, sample.uv[1]).block("inv_major", false, &sample.inv_major).flags(fl), None)?;
    let mut project = |x: &Block<S, 3>| -> Result<Block<S, 2>, String> {
        let mut fl = Flags::NONE;
        let jac = cube::face_jacobian(&sample, &mut fl);
        let y = cube::project(&jac, x, &mut fl);
        let mut v = Vector::default();
        v.face("face", true, sample.face).plain("u", true, sample.uv[0]).plain("v", true, sample.uv[1]);
        v.block("inv_major", true, &sample.inv_major).block("x", true, x);
        ex.add("project", v.block("y", false, &y).flags(fl), None)?;
        Ok(y)
    };
    let d = [project(&dr[0])?, project(&dr[1])?];
    same("project", &d, &t.d)?;
    let m_e = match bump {
        Some([a, b]) => Some([project(&a)?, project(&b)?]),
        None => None,
    };
    // Steps 6-8.
    let mut fl = Flags::NONE;
    let n_len = fr.map_or(Block::ZERO, |fr| fr.n_len);
    let columns = m_e.map(|m_e| BumpColumns {
        m_e,
        rough: math::normalise(core::array::from_fn(|i| math::product_of(&n_len, 0, &f.rough, i)), &mut fl),
    });
    let factor = covariance::footprint_factor(&d, &f.pixel_radius, columns.as_ref(), &mut fl);
    same("factor", &factor, &t.factor)?;
    let me = m_e.unwrap_or([Block::ZERO; 2]);
    let mut v = Vector::default();
    v.block("d0", true, &d[0]).block("d1", true, &d[1]).block("rho", true, &f.pixel_radius);
    v.block("me0", true, &me[0]).block("me1", true, &me[1]).block("n_len", true, &n_len);
    let rough = if E::BUMP { f.rough } else { Block::ZERO };
    ex.add("factor", v.block("rough", true, &rough).block("f", false, &factor).flags(fl), None)?;
    let mut fl = Flags::NONE;
    let k12 = covariance::k12(&factor, &mut fl);
    let k = if E::BUMP {
        covariance::covariance(&k12, &covariance::k3(&factor, &mut fl), &mut fl)
    } else {
        math::normalise(k12, &mut fl)
    };
    same("covariance", &k, &fp.k)?;
    ex.add("covariance", Vector::default().block("f", true, &factor).block("k", false, &k).flags(fl), None)?;
    let mut fl = Flags::NONE;
    let det = covariance::determinant(&factor, &mut fl);
    same("determinant", &det, &t.det)?;
    ex.add("determinant", Vector::default().block("f", true, &factor).block("det", false, &det).flags(fl), None)?;
    // Steps 9-10.
    let mut fl = Flags::NONE;
    let eig: Eigen<S> = eigen::eigen::<S, Table<T>>(&k, &det, &mut fl);
    let axes = eigen::semi_axes(&eig, &mut fl);
    same("eigen", &eig, &t.eigen)?;
    same("eigen", &axes, &fp.axes)?;
    let mut v = Vector::default();
    v.block("k", true, &k).block("det", true, &det).block("l1sq", false, &eig.lambda1_sq);
    v.block("l2sq", false, &eig.lambda2_sq).plain("major0", false, eig.major[0]).plain("major1", false, eig.major[1]);
    ex.add("eigen", v.block("axes", false, &axes).flags(fl), table_bin::<S, T>(&k))?;
    let mut fl = Flags::NONE;
    let asm = assembly::assemble(&axes, &eig.major, f.face_size_log2, f.max_aniso_log2, &mut fl);
    same("assembly", &asm, &fp.assembly)?;
    let mut v = Vector::default();
    v.block("axes", true, &axes).plain("major0", true, eig.major[0]).plain("major1", true, eig.major[1]);
    v.count("fs", true, 5, f.face_size_log2).count("ma", true, 5, f.max_aniso_log2);
    v.count("probes_log2", false, 5, asm.probes_log2).plain("lod", false, asm.lod);
    ex.add("assembly", v.plain("step0", false, asm.step[0]).plain("step1", false, asm.step[1]).flags(fl), None)?;
    Ok(())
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

/// The table's constants as Q62 integers and as raw words of the format.
fn table_constants<S: RawWord, const T: usize>() -> Value {
    let c = TableConstants::<T>::VALUES;
    let raw = |q: &[i64]| q.iter().map(|x| S::from_q62(*x).raw()).collect::<Vec<_>>();
    let splits = T - 1;
    json!({
        "entries": T,
        "q62": {"sin": &c.sin[..], "cos": &c.cos[..], "split_sin": &c.split_sin[..splits], "split_cos": &c.split_cos[..splits]},
        "raw": {"sin": raw(&c.sin), "cos": raw(&c.cos), "split_sin": raw(&c.split_sin[..splits]),
                "split_cos": raw(&c.split_cos[..splits])},
    })
}

fn table_constants_in<S: RawWord>(t: usize) -> Value {
    match t {
        16 => table_constants::<S, 16>(),
        32 => table_constants::<S, 32>(),
        64 => table_constants::<S, 64>(),
        _ => table_constants::<S, 10>(),
    }
}

fn write(exported: &Exported, opts: &Options, effects: EffectSet, origin: &Value) -> Result<(), String> {
    let Exported { export: ex, word_bits, frac, constants } = exported;
    let out = &opts.out;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let revision = git_revision();
    let mut files = Vec::new();
    for (stage, file) in &ex.stages {
        let names: Vec<&str> = file.fields.iter().map(|f| f.name.as_str()).collect();
        let mut text = format!(
            "// footprint vectors: stage {stage}, format {} (WB {word_bits}, F {frac}), table {}, {} vectors\n\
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
            "fields": file.fields.iter().map(|f| f.manifest(*frac)).collect::<Vec<_>>(),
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
        "word_bits": word_bits,
        "frac_bits": frac,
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
/// block's exponent, a plain value in the format's units, an exponent or code as is).
pub fn trace_fragment(f: &FragmentF64, effects: EffectSet, format: Format, table: usize) -> Result<Value, String> {
    let frags = [completed(*f, effects)];
    let Exported { export: ex, frac, .. } = export_format(&frags, effects, table, format)?;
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
                                // The block's exponent is the next exponent field.
                                let exp = file.fields[i..]
                                    .iter()
                                    .position(|g| g.kind == Kind::Exponent)
                                    .map_or(0, |j| decode(words[i + j], EXP_BITS));
                                json!(x as f64 * 2f64.powi(exp as i32 - frac as i32))
                            }
                            Kind::Plain => json!(x as f64 * 2f64.powi(-(frac as i32))),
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
        json!({"format": format.name(), "table": table, "effects": effects.names().collect::<Vec<_>>(), "stages": stages}),
    )
}
