//! The op count of the pipeline: an instrumented format (`Counted`, f64 inside) that counts
//! every multiply, add, divide, square root, logarithm and rounding of each stage (the
//! stages announce themselves through `Scalar::stage`). The floor any implementation pays.

use footprint_core::Scalar;
use std::cell::RefCell;

/// Operations of one stage.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Ops {
    /// Exact products.
    pub mul: u64,
    /// Wide additions (and negations).
    pub add: u64,
    /// Divisions.
    pub div: u64,
    /// Square roots.
    pub sqrt: u64,
    /// Logarithm fractions.
    pub log2: u64,
    /// Roundings and shifts (normalisation).
    pub round: u64,
}

thread_local! {
    static COUNTS: RefCell<(Option<&'static str>, Vec<(&'static str, Ops)>)> = const { RefCell::new((None, Vec::new())) };
}

fn count(f: impl FnOnce(&mut Ops)) {
    COUNTS.with(|c| {
        let mut c = c.borrow_mut();
        let stage = c.0.unwrap_or("(outside a stage)");
        let list = &mut c.1;
        match list.iter_mut().find(|(s, _)| *s == stage) {
            Some((_, ops)) => f(ops),
            None => {
                let mut ops = Ops::default();
                f(&mut ops);
                list.push((stage, ops));
            }
        }
    });
}

/// An f64 that counts its operations per stage.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Counted(pub f64);

impl Scalar for Counted {
    type Wide = f64;
    type Exp = footprint_core::Implicit;
    const NAME: &'static str = "counted";
    const ZERO: Self = Counted(0.0);
    const WIDE_ZERO: f64 = 0.0;
    const IS_FIXED: bool = false;
    fn from_q62(bits: i64) -> Self {
        Counted(<f64 as Scalar>::from_q62(bits))
    }
    fn saturated(negative: bool) -> Self {
        Counted(<f64 as Scalar>::saturated(negative))
    }
    fn is_finite(self) -> bool {
        self.0.is_finite()
    }
    fn neg(self) -> (Self, bool) {
        (Counted(-self.0), false)
    }
    fn mul_wide(a: Self, b: Self) -> f64 {
        count(|o| o.mul += 1);
        a.0 * b.0
    }
    fn widen(a: Self) -> f64 {
        a.0
    }
    fn wide_add(a: f64, b: f64) -> (f64, bool) {
        count(|o| o.add += 1);
        <f64 as Scalar>::wide_add(a, b)
    }
    fn wide_neg(a: f64) -> f64 {
        -a
    }
    fn wide_shift(a: f64, k: i32) -> (f64, bool) {
        <f64 as Scalar>::wide_shift(a, k)
    }
    fn wide_lead(a: f64) -> Option<i32> {
        <f64 as Scalar>::wide_lead(a)
    }
    fn round(a: f64, k: i32) -> (Self, bool) {
        count(|o| o.round += 1);
        let (v, s) = <f64 as Scalar>::round(a, k);
        (Counted(v), s)
    }
    fn sqrt(a: f64) -> (Self, bool) {
        count(|o| o.sqrt += 1);
        let (v, s) = <f64 as Scalar>::sqrt(a);
        (Counted(v), s)
    }
    fn div(a: f64, b: Self) -> Option<(Self, bool)> {
        count(|o| o.div += 1);
        <f64 as Scalar>::div(a, b.0).map(|(v, s)| (Counted(v), s))
    }
    fn log2(m: Self) -> Self {
        count(|o| o.log2 += 1);
        Counted(<f64 as Scalar>::log2(m.0))
    }
    fn stage(name: &'static str) {
        COUNTS.with(|c| c.borrow_mut().0 = Some(name));
    }
}

/// The operations of each stage for `f` (in stage order), run with effect set `E`.
pub fn count_ops<E: footprint_core::Effects, V: footprint_core::eigen::Eigenvectors>(
    f: &crate::fragment::FragmentF64,
) -> Vec<(&'static str, Ops)> {
    let frag = to_counted(f);
    COUNTS.with(|c| *c.borrow_mut() = (None, Vec::new()));
    let _ = footprint_core::footprint::<Counted, E, V>(&frag);
    COUNTS.with(|c| std::mem::take(&mut c.borrow_mut().1))
}

fn to_counted(f: &crate::fragment::FragmentF64) -> footprint_core::Fragment<Counted> {
    let (g, _) = crate::convert::fragment::<f64>(f);
    let b3 = |b: footprint_core::mixed::Block<f64, 3>| footprint_core::math::Block::from_parts(b.m.map(Counted), 0);
    footprint_core::Fragment {
        v: b3(g.v),
        dv_dx: b3(g.dv_dx),
        dv_dy: b3(g.dv_dy),
        n: b3(g.n),
        dn_dx: b3(g.dn_dx),
        dn_dy: b3(g.dn_dy),
        h: b3(g.h),
        b: footprint_core::math::Block::from_parts(g.b.m.map(Counted), 0),
        rough: b3(g.rough),
        rotation: g.rotation.map(|r| r.map(Counted)),
        face_size_log2: g.face_size_log2,
        max_aniso_log2: g.max_aniso_log2,
        pixel_radius: footprint_core::math::Block::from_parts(g.pixel_radius.m.map(Counted), 0),
    }
}

/// The Markdown table of op counts per stage for each effect set of the study (table 10).
pub fn table() -> String {
    use crate::accuracy::EFFECT_SETS;
    use footprint_core::{with_effects, Table};
    let f = crate::corpus::random_fragments(3, 1, footprint_core::EffectSet::FULL)[0];
    let mut s = String::from("| effects | stage | multiplies | adds | divides | square roots | log2 | roundings |\n|---|---|---|---|---|---|---|---|\n");
    for (name, set) in EFFECT_SETS {
        let mut g = f;
        if !set.curvature {
            g.dn_dx = glam::DVec3::ZERO;
            g.dn_dy = glam::DVec3::ZERO;
        }
        let stages = with_effects!(set, E => count_ops::<E, Table<10>>(&g));
        let mut total = Ops::default();
        for (stage, o) in &stages {
            s.push_str(&format!(
                "| {name} | {stage} | {} | {} | {} | {} | {} | {} |\n",
                o.mul, o.add, o.div, o.sqrt, o.log2, o.round
            ));
            total = Ops {
                mul: total.mul + o.mul,
                add: total.add + o.add,
                div: total.div + o.div,
                sqrt: total.sqrt + o.sqrt,
                log2: total.log2 + o.log2,
                round: total.round + o.round,
            };
        }
        s.push_str(&format!(
            "| {name} | **total** | **{}** | **{}** | **{}** | **{}** | **{}** | **{}** |\n",
            total.mul, total.add, total.div, total.sqrt, total.log2, total.round
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use footprint_core::{Aperture, Full, Table};

    /// Step 3 counted by hand: n.n and v.n (3 products, 3 adds each), three components of
    /// two products each (2 adds each), the two dots and three components rounded once.
    #[test]
    fn reflection_stage_matches_a_hand_count() {
        let f = crate::corpus::random_fragments(1, 1, footprint_core::EffectSet::FULL)[0];
        let stages = count_ops::<Aperture, Table<10>>(&f);
        let (_, refl) = stages.iter().find(|(s, _)| *s == "3 reflection").expect("stage 3");
        assert_eq!(*refl, Ops { mul: 12, add: 12, div: 0, sqrt: 0, log2: 0, round: 5 });
        assert!(!stages.iter().any(|(s, _)| *s == "1 local frame"), "aperture runs no frame stage");
        let full = count_ops::<Full, Table<10>>(&f);
        assert!(full.iter().any(|(s, _)| *s == "1 local frame") && full.iter().any(|(s, _)| *s == "rotation"));
        assert!(!full.iter().any(|(s, _)| *s == "(outside a stage)"), "{full:?}");
    }
}
