//! The op count of the pipeline: an instrumented float format (`Counted`, an f64 inside,
//! computing exactly what `f64` computes) counts every multiply, add or negation,
//! quotient, square root, log2 and normalisation the mixed pipeline's stage functions make,
//! and a [`Sink`] given to [`trace`] gives each stage the operations made since the stage
//! before it. Exponent changes, shifts, comparisons and conversions are not counted.

use crate::numeric::fragment::FragmentF64;
use footprint_core::mixed::num::TableIn;
use footprint_core::mixed::pipeline::{trace, Eigenvectors, Sink, Stage};
use footprint_core::mixed::{Block, Fragment, Num};
use footprint_core::{EffectSet, Effects, Implicit};
use std::cell::Cell;

/// Operations of one stage (or of all).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Ops {
    /// Products (`Num::mul`).
    pub mul: u64,
    /// Additions and negations (`Num::add`, `Num::neg`).
    pub add: u64,
    /// Quotients (`Num::quotient`; a divisor shared by several is prepared once, uncounted).
    pub quotient: u64,
    /// Square roots.
    pub sqrt: u64,
    /// Logarithms of a mantissa (the level of detail's).
    pub log2: u64,
    /// Normalisations: one per group of values scaled together into a block (fixed point:
    /// one leading-bit search and a shift per value; floats: the identity).
    pub normalise: u64,
}

impl std::ops::AddAssign for Ops {
    fn add_assign(&mut self, o: Ops) {
        self.mul += o.mul;
        self.add += o.add;
        self.quotient += o.quotient;
        self.sqrt += o.sqrt;
        self.log2 += o.log2;
        self.normalise += o.normalise;
    }
}

thread_local! {
    /// The operations counted since the last [`take`].
    static COUNTED: Cell<Ops> = const { Cell::new(Ops { mul: 0, add: 0, quotient: 0, sqrt: 0, log2: 0, normalise: 0 }) };
}

/// Counts one operation.
fn tally(f: impl FnOnce(&mut Ops)) {
    COUNTED.with(|c| {
        let mut ops = c.get();
        f(&mut ops);
        c.set(ops);
    });
}

/// The operations counted since the last call.
fn take() -> Ops {
    COUNTED.with(|c| c.replace(Ops::default()))
}

/// An f64 that counts its operations: each method is `f64`'s, plus a count.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Counted(pub f64);

/// The eigenvector table in [`Counted`]: `f64`'s constants ([`TableIn::F64`]), wrapped.
struct CountedTable<const T: usize>;

impl<const T: usize> CountedTable<T> {
    const VALUES: TableIn<Counted, T> = {
        let f = TableIn::<f64, T>::F64;
        let zero = Counted(0.0);
        let mut t = TableIn { sin: [zero; T], cos: [zero; T], split_sin: [zero; T], split_cos: [zero; T] };
        let mut j = 0;
        while j < T {
            t.sin[j] = Counted(f.sin[j]);
            t.cos[j] = Counted(f.cos[j]);
            t.split_sin[j] = Counted(f.split_sin[j]);
            t.split_cos[j] = Counted(f.split_cos[j]);
            j += 1;
        }
        t
    };
}

impl Num for Counted {
    type Acc = f64;
    type Exp = Implicit;
    type Divisor = <f64 as Num>::Divisor;
    const NAME: &'static str = "counted";
    const BITS: i32 = <f64 as Num>::BITS;
    const ZERO: Self = Counted(<f64 as Num>::ZERO);
    const ACC_ZERO: f64 = <f64 as Num>::ACC_ZERO;

    fn mul(a: Self, b: Self) -> f64 {
        tally(|o| o.mul += 1);
        <f64 as Num>::mul(a.0, b.0)
    }
    fn widen(a: Self) -> f64 {
        <f64 as Num>::widen(a.0)
    }
    fn add(a: f64, b: f64) -> f64 {
        tally(|o| o.add += 1);
        <f64 as Num>::add(a, b)
    }
    fn neg(a: f64) -> f64 {
        tally(|o| o.add += 1);
        <f64 as Num>::neg(a)
    }
    fn abs(a: f64) -> f64 {
        <f64 as Num>::abs(a)
    }
    fn requant(a: f64, k: i32) -> f64 {
        <f64 as Num>::requant(a, k)
    }
    fn times_pow2(a: f64, k: i32) -> f64 {
        <f64 as Num>::times_pow2(a, k)
    }
    fn shr(a: f64, k: u32) -> f64 {
        <f64 as Num>::shr(a, k)
    }
    fn narrow(a: f64) -> Self {
        Counted(<f64 as Num>::narrow(a))
    }
    fn normalise<const N: usize>(a: [f64; N], frac: i32) -> Option<([Self; N], i32)> {
        tally(|o| o.normalise += 1);
        <f64 as Num>::normalise(a, frac).map(|(m, k)| (m.map(Counted), k))
    }
    fn lead(a: f64) -> i32 {
        <f64 as Num>::lead(a)
    }
    fn sqrt(a: f64) -> Self {
        tally(|o| o.sqrt += 1);
        Counted(<f64 as Num>::sqrt(a))
    }
    fn divisor(d: Self) -> Option<Self::Divisor> {
        <f64 as Num>::divisor(d.0)
    }
    fn quotient(n: f64, d: &Self::Divisor) -> Self {
        tally(|o| o.quotient += 1);
        Counted(<f64 as Num>::quotient(n, d))
    }
    fn constant(bits: i64, frac: i32) -> Self {
        Counted(<f64 as Num>::constant(bits, frac))
    }
    fn table<const T: usize>() -> &'static TableIn<Self, T> {
        &CountedTable::<T>::VALUES
    }
    fn int(i: i32, frac: i32) -> Self {
        Counted(<f64 as Num>::int(i, frac))
    }
    fn is_finite(self) -> bool {
        <f64 as Num>::is_finite(self.0)
    }
    fn log2_mantissa(m: Self, bits: u32, frac: i32) -> Self {
        tally(|o| o.log2 += 1);
        Counted(<f64 as Num>::log2_mantissa(m.0, bits, frac))
    }
    fn saturated(negative: bool) -> Self {
        Counted(<f64 as Num>::saturated(negative))
    }
}

/// The name of the row of the float formats' output check (one multiply and one add on
/// each of the six outputs the others follow from), made after the last stage. Their
/// input check is made only where a non-finite input can have gone (an early return, a
/// non-finite output or the frame fallback), so a fragment that runs through counts none.
pub const OUTPUT_CHECK: &str = "output check";

/// The operations of one stage, summed over its calls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StageOps {
    /// The stage's name ([`Stage::name`]), or [`OUTPUT_CHECK`].
    pub stage: &'static str,
    /// How often it ran (derivatives twice, each projection to the face once per column).
    pub calls: u32,
    /// Its operations over all calls.
    pub ops: Ops,
}

/// The sink that gives each stage the operations counted since the stage before it.
#[derive(Default)]
struct PerStage(Vec<StageOps>);

impl PerStage {
    fn add(&mut self, stage: &'static str, ops: Ops) {
        match self.0.iter_mut().find(|s| s.stage == stage) {
            Some(s) => {
                s.calls += 1;
                s.ops += ops;
            }
            None => self.0.push(StageOps { stage, calls: 1, ops }),
        }
    }
}

impl Sink<Counted> for PerStage {
    fn put(&mut self, stage: impl FnOnce() -> Stage<Counted>) {
        let ops = take();
        self.add(stage().name(), ops);
    }
}

/// A block's values as [`Counted`].
fn counted_block<const N: usize>(b: Block<f64, N>) -> Block<Counted, N> {
    Block { m: b.m.map(Counted), e: b.e }
}

/// `f` as the f64 pipeline sees it, in [`Counted`].
fn counted_fragment(f: &FragmentF64) -> Fragment<Counted> {
    let (g, _) = crate::numeric::convert::fragment::<f64>(f);
    Fragment {
        v: counted_block(g.v),
        dv_dx: counted_block(g.dv_dx),
        dv_dy: counted_block(g.dv_dy),
        n: counted_block(g.n),
        dn_dx: counted_block(g.dn_dx),
        dn_dy: counted_block(g.dn_dy),
        h: counted_block(g.h),
        b: counted_block(g.b),
        rough: counted_block(g.rough),
        rotation: g.rotation.map(|r| r.map(Counted)),
        face_size_log2: g.face_size_log2,
        max_aniso_log2: g.max_aniso_log2,
        pixel_radius: counted_block(g.pixel_radius),
    }
}

/// The operations of each stage for `f` run with effect set `E` and eigenvector mode `V`,
/// in stage order: each stage `trace` told (its operations those made since the stage
/// before), the output check last.
pub fn count_ops<E: Effects, V: Eigenvectors>(f: &FragmentF64) -> Vec<StageOps> {
    let frag = counted_fragment(f);
    let mut stages = PerStage::default();
    take();
    trace::<Counted, E, V, _>(&frag, &mut stages);
    let output = take();
    let mut rows = stages.0;
    rows.push(StageOps { stage: OUTPUT_CHECK, calls: 1, ops: output });
    rows
}

/// The Markdown table of op counts per stage for each of `effect_sets` (name and set), on
/// one random fragment, table 10.
pub fn table(effect_sets: &[EffectSet]) -> String {
    use footprint_core::{with_effects, Table};
    let f = crate::numeric::corpus::random_fragments(3, 1, EffectSet::FULL)[0];
    let mut s = String::from(
        "| effects | stage | calls | multiplies | adds | quotients | square roots | log2 | normalisations |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for set in effect_sets {
        let name = set.name();
        let mut g = f;
        if !set.curvature {
            g.dn_dx = glam::DVec3::ZERO;
            g.dn_dy = glam::DVec3::ZERO;
        }
        let stages = with_effects!(*set, E => count_ops::<E, Table<10>>(&g));
        let mut total = Ops::default();
        for StageOps { stage, calls, ops: o } in &stages {
            s.push_str(&format!(
                "| {name} | {stage} | {calls} | {} | {} | {} | {} | {} | {} |\n",
                o.mul, o.add, o.quotient, o.sqrt, o.log2, o.normalise
            ));
            total += *o;
        }
        s.push_str(&format!(
            "| {name} | **total** | | **{}** | **{}** | **{}** | **{}** | **{}** | **{}** |\n",
            total.mul, total.add, total.quotient, total.sqrt, total.log2, total.normalise
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::corpus::random_fragments;
    use footprint_core::mixed::footprint;
    use footprint_core::{Aperture, Exact, Full, Table};

    fn stage(rows: &[StageOps], name: &str) -> Option<StageOps> {
        rows.iter().find(|s| s.stage == name).copied()
    }

    fn total(rows: &[StageOps]) -> Ops {
        let mut t = Ops::default();
        rows.iter().for_each(|s| t += s.ops);
        t
    }

    fn ops(mul: u64, add: u64, normalise: u64) -> Ops {
        Ops { mul, add, normalise, ..Ops::default() }
    }

    /// Counts read off the stage functions (mixed/pipeline.rs), per call: `rotate` is three
    /// dot products of three (a product and an add each) normalised together; `reflect` is
    /// n.n and v.n (3 + 3 each), then per component `prod - prod` (2 products, an add and a
    /// negation), one normalisation; an aperture `derivative` is n.dv (3 + 3) and per
    /// component the same `prod - prod`, one normalisation. The output check is one
    /// multiply-add per value checked (uv, K, lambda1: 6); a fragment that runs through
    /// makes no input check, so reflect, the first stage without bump, counts its own.
    #[test]
    fn stages_match_a_count_by_hand() {
        for f in random_fragments(11, 20, EffectSet::FULL) {
            let full = count_ops::<Full, Table<10>>(&f);
            let rotate = stage(&full, "rotate").expect("rotate");
            assert_eq!((rotate.calls, rotate.ops), (1, ops(9, 9, 1)));
            assert_eq!(stage(&full, "reflect").map(|s| s.ops), Some(ops(12, 12, 1)));
            assert_eq!(stage(&full, OUTPUT_CHECK).map(|s| s.ops), Some(ops(6, 6, 0)));
            let aperture = count_ops::<Aperture, Table<10>>(&f);
            assert_eq!(stage(&aperture, "reflect").map(|s| s.ops), Some(ops(12, 12, 1)));
            assert_eq!(stage(&aperture, OUTPUT_CHECK).map(|s| s.ops), Some(ops(6, 6, 0)));
            let derivative = stage(&aperture, "derivative").expect("derivative");
            assert_eq!((derivative.calls, derivative.ops), (2, ops(18, 18, 2)));
        }
    }

    /// Aperture alone runs no frame, normal, bump, rotation or Jacobian stage and counts
    /// nothing there; every effect set's stages are those of its effects, and each effect
    /// added costs operations.
    #[test]
    fn effect_sets_count_their_stages_only() {
        let bump_stages = ["frame", "normal", "bump_derivative", "rotate", "jacobian", "transform"];
        for f in random_fragments(12, 20, EffectSet::FULL) {
            let aperture = count_ops::<Aperture, Table<10>>(&f);
            let names: Vec<_> = aperture.iter().map(|s| s.stage).collect();
            assert_eq!(
                names,
                ["reflect", "derivative", "face", "project", "factor", "eigen", "assembly", OUTPUT_CHECK]
            );
            assert!(bump_stages.iter().all(|s| stage(&aperture, s).is_none()), "{names:?}");
            assert_eq!(stage(&aperture, "project").map(|s| s.calls), Some(2));
            let full = count_ops::<Full, Table<10>>(&f);
            assert!(bump_stages.iter().all(|s| stage(&full, s).is_some()), "{full:?}");
            assert_eq!(stage(&full, "project"), None, "with rotation, P takes the derivatives to the face");
            assert_eq!(stage(&full, "transform").map(|s| s.calls), Some(4));
            let (a, t) = (total(&aperture), total(&full));
            assert!(t.mul > a.mul && t.add > a.add && t.normalise > a.normalise, "{a:?} {t:?}");
            assert!(t.quotient > a.quotient && t.sqrt > a.sqrt, "the frame divides and takes roots: {a:?} {t:?}");
        }
    }

    /// Counted computes what f64 computes (every method delegates): the same footprint, and
    /// the same table constants.
    #[test]
    fn counted_is_f64() {
        for f in random_fragments(13, 50, EffectSet::FULL) {
            let g = crate::numeric::convert::fragment::<f64>(&f).0;
            let c = footprint::<Counted, Full, Table<10>>(&counted_fragment(&f));
            let d = footprint::<f64, Full, Table<10>>(&g);
            let plain = |x: [Counted; 2]| x.map(|v| v.0);
            assert_eq!(
                (c.face, plain(c.uv), plain(c.major), c.lod.0, plain(c.step)),
                (d.face, d.uv, d.major, d.lod, d.step)
            );
            assert_eq!((c.k.m.map(|v| v.0), plain(c.axes.m), c.probes, c.flags), (d.k.m, d.axes.m, d.probes, d.flags));
            let e = footprint::<Counted, Full, Exact>(&counted_fragment(&f));
            assert_eq!(plain(e.major), footprint::<f64, Full, Exact>(&g).major);
        }
        fn same<const T: usize>() {
            let (c, d) = (Counted::table::<T>(), <f64 as Num>::table::<T>());
            for (x, y) in
                [(&c.sin, &d.sin), (&c.cos, &d.cos), (&c.split_sin, &d.split_sin), (&c.split_cos, &d.split_cos)]
            {
                assert!(x.iter().zip(y).all(|(x, y)| x.0.to_bits() == y.to_bits()), "T = {T}");
            }
        }
        same::<10>();
        same::<16>();
        same::<32>();
        same::<64>();
    }
}
