//! Where range is needed: the leading bit of every group the pipeline normalises, per stage
//! and site, over a random corpus with every effect, its derivatives scaled from 1e-6 to 1e6
//! texels per pixel and stretched to axis ratios up to 1e6 (the ranges `tests/stability.rs`
//! drives), plus the hard cases. The input for choosing, per site, a plain Q format (a
//! narrow range: a static shift loses at most its width in bits) or a block exponent (a wide
//! one); see issue 10 item 3.
//! `cargo run --release -p footprint-sim --example site_ranges [COUNT] [SEED]`.
//!
//! A site is the n-th normalisation inside a stage (in the order the pipeline runs them);
//! its lead is the position of the group's leading bit relative to the unit of its common
//! exponent (the sum of the normalised inputs' exponents the terms carry): the group's
//! largest |value| lies in [2^(lead-1), 2^lead) there. The input stage lists instead each
//! input vector's exponent relative to its group's base vector (dv/dx to v, dn/dx to n).

use footprint_core::{with_effects, EffectSet, Exact, Fragment, Scalar, Table};
use footprint_sim::convert;
use footprint_sim::corpus::random_fragments;
use footprint_sim::fixed::types::I8F24;
use footprint_sim::fragment::FragmentF64;
use std::cell::RefCell;
use std::collections::BTreeMap;

/// Recorded leads per (stage, site).
type Leads = BTreeMap<(&'static str, usize), Vec<i32>>;

thread_local! {
    static LEADS: RefCell<(&'static str, usize, Leads)> = const { RefCell::new(("(input)", 0, BTreeMap::new())) };
}

fn record(lead: i32) {
    LEADS.with(|l| {
        let (stage, site, leads) = &mut *l.borrow_mut();
        leads.entry((*stage, *site)).or_default().push(lead);
        *site += 1;
    });
}

/// I8F24 that records the leading bit of every group it normalises.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
struct Ranged(I8F24);

type Inner = I8F24;

impl Scalar for Ranged {
    type Wide = i64;
    type Exp = i32;
    const NAME: &'static str = "ranged";
    const ZERO: Self = Ranged(I8F24::ZERO);
    const WIDE_ZERO: i64 = 0;
    const IS_FIXED: bool = true;
    fn from_q62(bits: i64) -> Self {
        Ranged(Inner::from_q62(bits))
    }
    fn saturated(negative: bool) -> Self {
        Ranged(Inner::saturated(negative))
    }
    fn is_finite(self) -> bool {
        true
    }
    fn neg(self) -> (Self, bool) {
        let (v, s) = Scalar::neg(self.0);
        (Ranged(v), s)
    }
    fn mul_wide(a: Self, b: Self) -> i64 {
        Inner::mul_wide(a.0, b.0)
    }
    fn widen(a: Self) -> i64 {
        Inner::widen(a.0)
    }
    fn wide_add(a: i64, b: i64) -> (i64, bool) {
        Inner::wide_add(a, b)
    }
    fn wide_neg(a: i64) -> i64 {
        Inner::wide_neg(a)
    }
    fn wide_shift(a: i64, k: i32) -> (i64, bool) {
        Inner::wide_shift(a, k)
    }
    fn wide_lead(a: i64) -> Option<i32> {
        Inner::wide_lead(a)
    }
    fn round(a: i64, k: i32) -> (Self, bool) {
        let (v, s) = <Inner as Scalar>::round(a, k);
        (Ranged(v), s)
    }
    fn normalise_wide<const N: usize>(w: [i64; N]) -> Option<([Self; N], i32)> {
        let (m, k) = Inner::normalise_wide(w)?;
        // k = -(t + 1) for the leading bit t at the common exponent: the lead is t + 1.
        record(-k);
        Some((m.map(Ranged), k))
    }
    fn sqrt(a: i64) -> (Self, bool) {
        let (v, s) = Scalar::sqrt(a);
        (Ranged(v), s)
    }
    fn div(a: i64, b: Self) -> Option<(Self, bool)> {
        Scalar::div(a, b.0).map(|(v, s)| (Ranged(v), s))
    }
    fn log2(m: Self) -> Self {
        Ranged(Scalar::log2(m.0))
    }
    fn stage(name: &'static str) {
        LEADS.with(|l| {
            let mut l = l.borrow_mut();
            l.0 = name;
            l.1 = 0;
        });
    }
}

/// `f` with its derivatives scaled by `scale` and dv/dy, dn/dy also by `stretch`.
fn scaled(f: &FragmentF64, scale: f64, stretch: f64) -> FragmentF64 {
    let mut g = *f;
    g.dv_dx *= scale;
    g.dv_dy *= scale * stretch;
    g.dn_dx *= scale;
    g.dn_dy *= scale * stretch;
    g
}

fn main() {
    let mut args = std::env::args().skip(1);
    let count: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(20_000);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let mut corpus = random_fragments(seed, count, EffectSet::FULL);
    // Every fourth fragment scaled over 1e-6..1e6 and every eighth stretched to 1e6.
    for (i, f) in corpus.iter_mut().enumerate() {
        if i % 4 == 1 {
            let t = (i / 4 % 25) as f64 / 24.0;
            let stretch = if i % 8 == 1 { 10f64.powf(6.0 * t) } else { 1.0 };
            *f = scaled(f, 10f64.powf(-6.0 + 12.0 * t), stretch);
        }
    }
    corpus.extend(footprint_sim::hard::cases().iter().map(|c| c.fragment));
    let mut inputs: BTreeMap<&str, Vec<i32>> = BTreeMap::new();
    for f in &corpus {
        let (frag, _) = convert::fragment::<I8F24>(f);
        for (name, x, base) in [
            ("dv/dx - v", frag.dv_dx.exp, frag.v.exp),
            ("dv/dy - v", frag.dv_dy.exp, frag.v.exp),
            ("dn/dx - n", frag.dn_dx.exp, frag.n.exp),
            ("dn/dy - n", frag.dn_dy.exp, frag.n.exp),
            ("b (slopes)", frag.b.exp, 0),
            ("rough", frag.rough.exp, 0),
            ("pixel radius", frag.pixel_radius.exp, 0),
        ] {
            inputs.entry(name).or_default().push(x - base);
        }
        let ranged = Fragment {
            v: map(frag.v),
            dv_dx: map(frag.dv_dx),
            dv_dy: map(frag.dv_dy),
            n: map(frag.n),
            dn_dx: map(frag.dn_dx),
            dn_dy: map(frag.dn_dy),
            h: map(frag.h),
            b: map(frag.b),
            rough: map(frag.rough),
            rotation: frag.rotation.map(|r| r.map(Ranged)),
            face_size_log2: frag.face_size_log2,
            max_aniso_log2: frag.max_aniso_log2,
            pixel_radius: map(frag.pixel_radius),
        };
        Ranged::stage("(before stage 0)");
        with_effects!(EffectSet::FULL, E => {
            footprint_core::footprint::<Ranged, E, Table<10>>(&ranged);
            Ranged::stage("exact-mode r1 (a second run)");
            footprint_core::footprint::<Ranged, E, Exact>(&ranged);
        });
    }
    println!("{} fragments (seed {seed}; a quarter scaled 1e-6..1e6, an eighth stretched to 1e6; hard cases), all effects, table 10 and exact", corpus.len());
    println!();
    println!("| stage | site | groups | min | p0.1 | p50 | p99.9 | max |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|");
    for (name, mut v) in inputs {
        row("input exponents", name, &mut v);
    }
    let leads = LEADS.with(|l| std::mem::take(&mut l.borrow_mut().2));
    for ((stage, site), mut v) in leads {
        row(stage, &site.to_string(), &mut v);
    }
}

fn map<const N: usize>(b: footprint_core::math::Block<I8F24, N>) -> footprint_core::math::Block<Ranged, N> {
    footprint_core::math::Block { mantissa: b.mantissa.map(Ranged), exp: b.exp }
}

fn row(stage: &str, site: &str, v: &mut [i32]) {
    v.sort_unstable();
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    println!(
        "| {stage} | {site} | {} | {} | {} | {} | {} | {} |",
        v.len(),
        v[0],
        q(0.001),
        q(0.5),
        q(0.999),
        v[v.len() - 1]
    );
}
