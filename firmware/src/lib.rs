//! A fixed, deterministic batch of fragments run through the mixed pipeline of
//! `footprint-core` (`footprint_core::mixed`, decisions 39 and 42) in every number format,
//! shared by the firmware images (Cortex-M4F, RV32IMAC under QEMU) and the host
//! digest program, so that `firmware/run` can compare them line by line.
//!
//! - The batch ([`raw_fragment`]) is made with integer arithmetic only: splitmix64 draws
//!   Q62 mantissas and block exponents, and a cube rotation composed of three plane
//!   rotations by Pythagorean angles (cos, sin = a/c, b/c) in Q62; [`RawFragment::to`] turns
//!   the same integers into a [`mixed::Fragment`] of any format with [`mixed::Num::constant`]
//!   (round to nearest at the format's mantissa point) and [`mixed::Block::new`]
//!   (normalised), so every format sees the same fragments up to that rounding.
//! - Every measured (format, effect set, eigenvector mode) is a [`Pipeline`] with its own
//!   non-inlined entry, `<footprint_firmware::pipelines::FORMAT::SET as Pipeline>::footprint`
//!   (a symbol of its own: `firmware/run` reads each pipeline's code size from it).
//! - Each result is reduced to a 64-bit digest of every output field's raw bits
//!   ([`digest`]): face, uv, K mantissas and exponent, axes, major, probe count, lod, probe
//!   step and flags (the mixed pipeline has no probe iterator yet).
//! - [`run`] prints `result FORMAT EFFECTS TABLE INDEX DIGEST` per fragment and, when the
//!   counter counts, `cost FORMAT EFFECTS TABLE TARGET MEDIAN MIN MAX` per batch (instructions
//!   per fragment, net of the empty measuring window) and, when the target meters its stack,
//!   `stack FORMAT EFFECTS TABLE TARGET BYTES` (the most any fragment of the batch used), then
//!   `done`. FORMAT is [`mixed::Num::NAME`], EFFECTS [`EffectSet::name`] (e.g.
//!   `aperture+curvature`), TABLE [`TableMode::name`] (`10` or `exact`): the core's spellings.
//! - [`intmath_costs`] measures `footprint_core::intmath` instead, in the `intmath` images
//!   (`firmware/intmath-costs`).
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs, rust_2018_idioms)]

use core::fmt::{self, Write};

pub mod intmath_costs;
use core::hint::black_box;
use footprint_core::mixed::{self, pipeline::Eigenvectors};
use footprint_core::{EffectSet, Effects, Exact, F32Fast, Table, TableMode, With};

/// Fragments per batch.
pub const N: usize = 64;
/// The batch's seed.
pub const SEED: u64 = 0x466f_6f74_7072_696e;
/// Curvature and bump, no cube rotation.
pub type CurvedBump = With<true, true, false>;
/// The eigenvector mode of every run but the `exact` one: the paper's 10-entry table.
pub type Eig = Table<10>;

/// 1 in Q62.
const ONE: i64 = 1 << 62;
/// 1/2 in Q62.
const HALF: i64 = 1 << 61;

/// splitmix64 (Steele, Lea, Flood 2014): the batch's only source of numbers.
#[derive(Clone, Debug)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        mix(self.0)
    }

    /// A Q62 value uniform in [lo, hi) (`lo < hi`), by a 64x64 high product.
    fn between(&mut self, lo: i64, hi: i64) -> i64 {
        let span = (hi - lo) as u64;
        lo + ((self.next_u64() as u128 * span as u128) >> 64) as i64
    }

    /// A Q62 value uniform in [-1, 1) times `scale` (a Q62 fraction).
    fn signed(&mut self, scale: i64) -> i64 {
        self.between(-scale, scale)
    }

    /// An integer uniform in [0, n).
    fn below(&mut self, n: u32) -> i32 {
        (((self.next_u64() >> 32) * n as u64) >> 32) as i32
    }
}

/// The splitmix64 finaliser (a bijection of u64).
pub const fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A block as integers: Q62 mantissas (each in [-1, 1)) and the exponent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RawBlock<const K: usize> {
    /// Mantissas in Q62.
    pub q62: [i64; K],
    /// The block exponent.
    pub exp: i32,
}

impl<const K: usize> RawBlock<K> {
    /// The block in format `F`: each mantissa rounded to nearest at the mantissa point `m`,
    /// the block normalised ([`mixed::Block::new`]).
    pub fn to<F: mixed::Num>(&self, m: i32) -> mixed::Block<F, K> {
        mixed::Block::new(self.q62.map(|x| F::constant(x, m)), self.exp)
    }
}

/// One fragment of the batch, format-independent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RawFragment {
    /// View ray: |z| dominant and negative.
    pub v: RawBlock<3>,
    /// dv/dx, about 2^-9 of v.
    pub dv_dx: RawBlock<3>,
    /// dv/dy, about 2^-9 of v.
    pub dv_dy: RawBlock<3>,
    /// Normal facing the viewer (+z dominant).
    pub n: RawBlock<3>,
    /// dn/dx, 2^-8 to 2^-11 of n.
    pub dn_dx: RawBlock<3>,
    /// dn/dy, 2^-8 to 2^-11 of n.
    pub dn_dy: RawBlock<3>,
    /// Bump main direction (x dominant, so never parallel to n).
    pub h: RawBlock<3>,
    /// Bump slope offsets, below 2^-5.
    pub b: RawBlock<2>,
    /// Roughness (d1, d2, d3), about 2^-7 to 2^-10.
    pub rough: RawBlock<3>,
    /// log2 face size.
    pub face_size_log2: u32,
    /// log2 maximum anisotropy.
    pub max_aniso_log2: u32,
    /// Pixel radius.
    pub pixel_radius: RawBlock<1>,
    /// Cube rotation A, row-major, Q62 (orthogonal up to the Q62 rounding).
    pub rotation: [[i64; 3]; 3],
}

/// Q62 fraction `num / den` (den a power of two is exact).
const fn q(num: i64, den: i64) -> i64 {
    ONE / den * num
}

/// Pythagorean triples (a, b, c): an angle with cos a/c and sin b/c.
const TRIPLES: [(i64, i64, i64); 5] = [(3, 4, 5), (5, 12, 13), (8, 15, 17), (7, 24, 25), (20, 21, 29)];

/// `num / den` in Q62, rounded to nearest (0 <= num <= den).
fn ratio(num: i64, den: i64) -> i64 {
    ((((num as i128) << 62) + (den as i128 >> 1)) / den as i128) as i64
}

/// A 3x3 Q62 matrix.
type Mat = [[i64; 3]; 3];

/// A rotation about coordinate axis `axis` by a random Pythagorean angle (either of the
/// triple's two acute angles, either sign), in Q62.
fn plane_rotation(r: &mut SplitMix64, axis: usize) -> Mat {
    let (a, b, c) = TRIPLES[r.below(TRIPLES.len() as u32) as usize];
    let (cos, sin) = if r.below(2) == 0 { (a, b) } else { (b, a) };
    let (cos, sin) = (ratio(cos, c), if r.below(2) == 0 { ratio(sin, c) } else { -ratio(sin, c) });
    let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
    let mut m = [[0; 3]; 3];
    m[axis][axis] = ONE;
    m[i][i] = cos;
    m[j][j] = cos;
    m[i][j] = -sin;
    m[j][i] = sin;
    m
}

/// `a b` in Q62, each entry rounded to nearest and kept in [-1, 1].
fn mat_mul(a: &Mat, b: &Mat) -> Mat {
    let mut m = [[0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            let sum: i128 = (0..3).map(|k| a[i][k] as i128 * b[k][j] as i128).sum();
            *x = ((sum + (1 << 61)) >> 62).clamp(-(ONE as i128), ONE as i128) as i64;
        }
    }
    m
}

/// Fragment `index` of the batch: its own splitmix64 stream, so fragments are independent of
/// one another and of the order they are made in. The rotation is drawn last, so the other
/// fields are those of the batch before it had one.
pub fn raw_fragment(index: usize) -> RawFragment {
    let mut r = SplitMix64(SEED ^ mix(index as u64 + 1));
    let v_exp = 9 + r.below(3);
    let v = RawBlock { q62: [r.signed(q(2, 5)), r.signed(q(2, 5)), -r.between(q(3, 5), ONE - 1)], exp: v_exp };
    let small = q(1, 16);
    let dv_dx = RawBlock { q62: [r.between(HALF, ONE - 1), r.signed(small), r.signed(small)], exp: v_exp - 9 };
    let dv_dy =
        RawBlock { q62: [r.signed(small), r.between(HALF, ONE - 1), r.signed(small)], exp: v_exp - 9 - r.below(2) };
    let n_exp = r.below(5) - 2;
    let n = RawBlock { q62: [r.signed(q(3, 10)), r.signed(q(3, 10)), r.between(q(11, 20), ONE - 1)], exp: n_exp };
    let dn_dx =
        RawBlock { q62: [r.signed(ONE - 1), r.signed(ONE - 1), r.signed(ONE - 1)], exp: n_exp - 8 - r.below(4) };
    let dn_dy =
        RawBlock { q62: [r.signed(ONE - 1), r.signed(ONE - 1), r.signed(ONE - 1)], exp: n_exp - 8 - r.below(4) };
    let h = RawBlock { q62: [r.between(HALF, ONE - 1), r.signed(HALF), r.signed(q(1, 4))], exp: 0 };
    let b = RawBlock { q62: [r.signed(ONE - 1), r.signed(ONE - 1)], exp: -5 - r.below(3) };
    let rough = RawBlock {
        q62: [r.between(q(1, 4), ONE - 1), r.signed(q(1, 4)), r.between(q(1, 4), ONE - 1)],
        exp: -7 - r.below(4),
    };
    let rotation =
        mat_mul(&mat_mul(&plane_rotation(&mut r, 2), &plane_rotation(&mut r, 1)), &plane_rotation(&mut r, 0));
    RawFragment {
        v,
        dv_dx,
        dv_dy,
        n,
        dn_dx,
        dn_dy,
        h,
        b,
        rough,
        face_size_log2: 9,
        max_aniso_log2: 4,
        pixel_radius: RawBlock { q62: [HALF], exp: 1 },
        rotation,
    }
}

impl RawFragment {
    /// The fragment in format `F`: each mantissa rounded to nearest at the mantissa point,
    /// each block normalised ([`mixed::Block::new`]).
    pub fn to<F: mixed::Num>(&self) -> mixed::Fragment<F> {
        let m = mixed::wide::m_frac::<F>();
        mixed::Fragment {
            v: self.v.to(m),
            dv_dx: self.dv_dx.to(m),
            dv_dy: self.dv_dy.to(m),
            n: self.n.to(m),
            dn_dx: self.dn_dx.to(m),
            dn_dy: self.dn_dy.to(m),
            h: self.h.to(m),
            b: self.b.to(m),
            rough: self.rough.to(m),
            rotation: self.rotation.map(|row| row.map(|x| F::constant(x, m))),
            face_size_log2: self.face_size_log2,
            max_aniso_log2: self.max_aniso_log2,
            pixel_radius: self.pixel_radius.to(m),
        }
    }
}

/// A format the batch runs in: a format of the mixed pipeline, labelled by its name
/// ([`mixed::Num::NAME`]: `fx64`, `fx32`, `fx16`, `f64`, `f32`, `f32fast`).
pub trait Format: mixed::Num {
    /// The raw bits (fixed: the word sign-extended; floats: `to_bits`).
    fn raw(self) -> u64;
}

macro_rules! fixed_format {
    ($($t:ty),*) => {$(
        impl Format for $t {
            fn raw(self) -> u64 {
                self as i64 as u64
            }
        }
    )*};
}
fixed_format!(i64, i32, i16);

impl Format for f64 {
    fn raw(self) -> u64 {
        self.to_bits()
    }
}

impl Format for f32 {
    fn raw(self) -> u64 {
        self.to_bits() as u64
    }
}

impl Format for F32Fast {
    fn raw(self) -> u64 {
        self.0.to_bits() as u64
    }
}

/// A 64-bit running digest of words.
struct Digest(u64);

impl Digest {
    fn word(&mut self, w: u64) {
        self.0 = mix(self.0 ^ w).wrapping_add(0x9e37_79b9_7f4a_7c15);
    }
    fn int(&mut self, i: i64) {
        self.word(i as u64);
    }
}

/// The digest of every output field's raw bits.
pub fn digest<F: Format>(fp: &mixed::Footprint<F>) -> u64 {
    let mut d = Digest(0x666f_6f74_7072_696e);
    d.word(fp.face.code() as u64);
    fp.uv.iter().for_each(|x| d.word(x.raw()));
    fp.k.m.iter().for_each(|x| d.word(x.raw()));
    d.int(fp.k.exponent() as i64);
    fp.axes.m.iter().for_each(|x| d.word(x.raw()));
    d.int(fp.axes.exponent() as i64);
    fp.major.iter().for_each(|x| d.word(x.raw()));
    d.word(fp.probes as u64);
    d.word(fp.probes_log2 as u64);
    d.word(fp.lod.raw());
    fp.step.iter().for_each(|x| d.word(x.raw()));
    d.word(fp.flags.0 as u64);
    d.0
}

/// An instruction counter read around each fragment, and optionally a stack meter.
pub trait Counter {
    /// Whether the readings count instructions (false on the host: no `cost` lines).
    const COUNTS: bool;
    /// Whether [`Counter::paint`] and [`Counter::stack_used`] meter the stack (`stack` lines).
    const METERS_STACK: bool = false;
    /// Called before each window (e.g. to reload a short down-counter).
    fn arm(&mut self) {}
    /// A raw reading.
    fn read(&mut self) -> u32;
    /// Instructions between two readings; `None` if the counter cannot tell (it wrapped).
    fn instructions(&mut self, start: u32, end: u32) -> Option<u32>;
    /// Called in the measuring function before the window, in its frame (an implementation
    /// is `#[inline(always)]`): marks the stack pointer there and paints the stack below it.
    fn paint(&mut self) {}
    /// Called after the window: the bytes below the mark the pipeline call wrote (the
    /// deepest word no longer painted), `None` if it reached the bottom of the painted
    /// window (it may have used more).
    fn stack_used(&mut self) -> Option<u32> {
        Some(0)
    }
}

/// A counter that counts nothing (the host).
pub struct NoCounter;

impl Counter for NoCounter {
    const COUNTS: bool = false;
    fn read(&mut self) -> u32 {
        0
    }
    fn instructions(&mut self, _: u32, _: u32) -> Option<u32> {
        Some(0)
    }
}

/// One line of output, formatted into a fixed buffer (no allocation).
pub struct Line {
    buf: [u8; 160],
    len: usize,
}

impl Line {
    /// An empty line.
    pub const fn new() -> Self {
        Line { buf: [0; 160], len: 0 }
    }
    /// The text so far.
    pub fn as_str(&self) -> &str {
        core::str::from_utf8(&self.buf[..self.len]).unwrap_or("?")
    }
}

impl Default for Line {
    fn default() -> Self {
        Line::new()
    }
}

impl Write for Line {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let end = self.len + s.len();
        let dst = self.buf.get_mut(self.len..end).ok_or(fmt::Error)?;
        dst.copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

/// Formats one line (newline added) and hands it to `out`.
fn emit(out: &mut dyn FnMut(&str), args: fmt::Arguments<'_>) {
    let mut line = Line::new();
    if line.write_fmt(args).is_err() || line.write_str("\n").is_err() {
        out("error line too long\n");
        return;
    }
    out(line.as_str());
}

/// The pipeline on `f`, between two readings: the call and its inputs and result pass
/// through `black_box`, so the work stays inside the window; not inlined, so that nothing
/// of the caller (the next fragment, the digest) is scheduled into it. The stack is painted
/// before the window and scanned after it, outside the count.
#[inline(never)]
fn measured<P: Pipeline, C: Counter>(c: &mut C, f: &P::Input) -> (P::Output, Option<u32>, Option<u32>) {
    c.paint();
    c.arm();
    let t0 = c.read();
    let fp = black_box(P::footprint(black_box(f)));
    let t1 = c.read();
    let insns = c.instructions(t0, t1);
    (fp, insns, c.stack_used())
}

/// The instructions of one window around `f`, the window's own included. Not inlined, so
/// that every window has the same shape and nothing of the caller is scheduled into it.
#[inline(never)]
pub fn count<C: Counter>(c: &mut C, f: impl FnOnce()) -> Option<u32> {
    c.arm();
    let t0 = c.read();
    f();
    let t1 = c.read();
    c.instructions(t0, t1)
}

/// The instructions of an empty window (the smallest of a few), subtracted from every cost.
pub fn overhead<C: Counter>(c: &mut C) -> u32 {
    let mut least = u32::MAX;
    for _ in 0..8 {
        least = least.min(count(c, || {}).unwrap_or(u32::MAX));
    }
    least
}

/// Prints `calibration TARGET nops DIFF`: the difference between a window of 2000 `nop`s
/// and one of 1000 (each counted by the caller with [`count`]). The run script requires
/// DIFF = 1000, which checks the counter and its conversion to instructions (the
/// difference cancels whatever the compiler schedules into a window).
pub fn calibration(target: &str, nops_1000: Option<u32>, nops_2000: Option<u32>, out: &mut dyn FnMut(&str)) {
    match (nops_1000, nops_2000) {
        (Some(a), Some(b)) => emit(out, format_args!("calibration {} nops {}", target, b.wrapping_sub(a))),
        _ => emit(out, format_args!("calibration {} nops wrapped", target)),
    }
}

/// Sorts a small array (insertion sort: no allocation, no panic path).
fn sort(a: &mut [u32; N]) {
    for i in 1..N {
        let mut j = i;
        while j > 0 && a[j - 1] > a[j] {
            a.swap(j - 1, j);
            j -= 1;
        }
    }
}

/// One measured pipeline: a format, an effect set and an eigenvector mode, with an entry of
/// its own that is never inlined (so that it has a symbol of its own, whose code and callees
/// `firmware/run` sizes, and so that every fragment's window holds one call).
pub trait Pipeline {
    /// The fragment it takes.
    type Input;
    /// The footprint it gives.
    type Output;
    /// Label of the format in `result`, `cost` and `stack` lines.
    const FORMAT: &'static str;
    /// The effect set, whose [`name`](EffectSet::name) labels the lines after the format.
    const EFFECTS: EffectSet;
    /// The eigenvector mode, whose [`name`](TableMode::name) labels the lines after the
    /// effect set.
    const TABLE: TableMode;
    /// A fragment of the batch in the pipeline's format.
    fn input(raw: &RawFragment) -> Self::Input;
    /// `footprint_core::mixed::footprint` of this pipeline.
    fn footprint(f: &Self::Input) -> Self::Output;
    /// The digest of a result.
    fn digest(fp: &Self::Output) -> u64;
}

/// An eigenvector type the firmware measures, with its run-time [`TableMode`] (as
/// [`Effects::SET`](footprint_core::Effects::SET) is an effect set's).
pub trait Eigen: Eigenvectors {
    /// The mode whose [`name`](TableMode::name) labels the pipeline's lines.
    const MODE: TableMode;
}

impl Eigen for Eig {
    const MODE: TableMode = TableMode::Table10;
}

impl Eigen for Exact {
    const MODE: TableMode = TableMode::Exact;
}

macro_rules! pipeline {
    ($name:ident, $t:ty, $effects:ty, $eig:ty, $doc:expr) => {
        #[doc = $doc]
        #[derive(Clone, Copy, Debug)]
        pub struct $name;

        impl Pipeline for $name {
            type Input = mixed::Fragment<$t>;
            type Output = mixed::Footprint<$t>;
            const FORMAT: &'static str = <$t as mixed::Num>::NAME;
            const EFFECTS: EffectSet = <$effects as Effects>::SET;
            const TABLE: TableMode = <$eig as Eigen>::MODE;
            fn input(raw: &RawFragment) -> mixed::Fragment<$t> {
                raw.to::<$t>()
            }
            #[inline(never)]
            fn footprint(f: &mixed::Fragment<$t>) -> mixed::Footprint<$t> {
                footprint_core::mixed::footprint::<$t, $effects, $eig>(f)
            }
            fn digest(fp: &mixed::Footprint<$t>) -> u64 {
                digest(fp)
            }
        }
    };
}

macro_rules! pipelines {
    ($($format:ident: $t:ty;)*) => {$(
        #[doc = concat!("The measured pipelines in `", stringify!($format), "`.")]
        pub mod $format {
            use super::super::*;
            use footprint_core::effects;
            pipeline!(Aperture, $t, effects::Aperture, Eig, "Aperture only, table 10.");
            pipeline!(Curvature, $t, effects::Curved, Eig, "Aperture and curvature, table 10.");
            pipeline!(CurvatureBump, $t, CurvedBump, Eig, "Curvature and bump, table 10.");
            pipeline!(All, $t, effects::Full, Eig, "Every effect, table 10.");
            pipeline!(AllExact, $t, effects::Full, Exact, "Every effect, exact eigenvectors.");
        }
    )*};
}

/// Every measured pipeline: a module per format, a type per effect set.
pub mod pipelines {
    pipelines! {
        fx32: i32;
        fx16: i16;
        fx64: i64;
        float32: f32;
        f32fast: footprint_core::F32Fast;
        float64: f64;
    }
}

/// Something done for every measured pipeline in turn ([`each_pipeline`]).
pub trait Visit {
    /// Visits pipeline `P`; returns whether all went well.
    fn visit<P: Pipeline>(&mut self) -> bool;
}

/// Which formats an image runs (all, unless a build limits them).
#[derive(Clone, Copy, Debug)]
pub struct Formats {
    /// f32 and f32fast (hardware on the M4F, soft on RV32).
    pub f32: bool,
    /// f64 (soft on both targets).
    pub f64: bool,
}

/// Visits every pipeline the build runs: effect set by effect set (aperture only, then
/// curvature, bump and rotation added in turn, all with table 10), then every effect with
/// exact eigenvectors, each in every format (fixed point first: fx32, fx16, fx64, then f32,
/// f32fast, f64). Returns whether every visit went well.
pub fn each_pipeline(v: &mut impl Visit, formats: Formats) -> bool {
    use pipelines::*;
    macro_rules! every_format {
        ($set:ident) => {{
            let mut ok = v.visit::<fx32::$set>();
            ok &= v.visit::<fx16::$set>();
            ok &= v.visit::<fx64::$set>();
            if formats.f32 {
                ok &= v.visit::<float32::$set>();
                ok &= v.visit::<f32fast::$set>();
            }
            if formats.f64 {
                ok &= v.visit::<float64::$set>();
            }
            ok
        }};
    }
    let mut ok = every_format!(Aperture);
    ok &= every_format!(Curvature);
    ok &= every_format!(CurvatureBump);
    ok &= every_format!(All);
    ok &= every_format!(AllExact);
    ok
}

/// Runs the batch through pipeline `P`: one `result` line per fragment, then (when the
/// counter counts) one `cost` line and (when it meters the stack) one `stack` line, `stack
/// ... overflow` if a fragment reached the bottom of the painted window (for the run script
/// to fail on; the results stay comparable). Returns whether every count was valid.
pub fn batch<P: Pipeline, C: Counter>(c: &mut C, target: &str, empty: u32, out: &mut dyn FnMut(&str)) -> bool {
    let (format, effects, table) = (P::FORMAT, P::EFFECTS.name(), P::TABLE.name());
    let mut costs = [0u32; N];
    let mut valid = true;
    let mut stack = Some(0u32);
    for (i, cost) in costs.iter_mut().enumerate() {
        let f = P::input(&raw_fragment(i));
        let (fp, insns, used) = measured::<P, C>(c, &f);
        match insns {
            Some(n) => *cost = n.saturating_sub(empty),
            None => valid = false,
        }
        stack = match (stack, used) {
            (Some(a), Some(b)) => Some(a.max(b)),
            _ => None,
        };
        emit(out, format_args!("result {} {} {} {} {:016x}", format, effects, table, i, P::digest(&fp)));
    }
    if C::COUNTS {
        sort(&mut costs);
        let median = (costs[N / 2 - 1] + costs[N / 2]) / 2;
        if valid {
            emit(out, format_args!("cost {format} {effects} {table} {target} {median} {} {}", costs[0], costs[N - 1]));
        } else {
            emit(out, format_args!("cost {} {} {} {} wrapped", format, effects, table, target));
        }
    }
    if C::METERS_STACK {
        match stack {
            Some(bytes) => emit(out, format_args!("stack {} {} {} {} {}", format, effects, table, target, bytes)),
            None => emit(out, format_args!("stack {} {} {} {} overflow", format, effects, table, target)),
        }
    }
    valid
}

/// [`batch`] for every pipeline.
struct Batches<'a, C> {
    c: &'a mut C,
    target: &'a str,
    empty: u32,
    out: &'a mut dyn FnMut(&str),
}

impl<C: Counter> Visit for Batches<'_, C> {
    fn visit<P: Pipeline>(&mut self) -> bool {
        batch::<P, C>(self.c, self.target, self.empty, self.out)
    }
}

/// Every batch: every pipeline of [`each_pipeline`]; the `overhead` line first, then `done`.
/// Returns whether every count was valid.
pub fn run<C: Counter>(c: &mut C, target: &str, formats: Formats, out: &mut dyn FnMut(&str)) -> bool {
    let empty = if C::COUNTS { overhead(c) } else { 0 };
    if C::COUNTS {
        emit(out, format_args!("overhead {} {}", target, empty));
    }
    let ok = each_pipeline(&mut Batches { c, target, empty, out: &mut *out }, formats);
    out("done\n");
    ok
}
