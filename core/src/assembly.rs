//! Step 10: footprint assembly (Knittel, Schilling, Strasser, "Texram", 1996): probe count
//! N, level of detail, probe step and probe positions.

use crate::cube;
use crate::face::Face;
use crate::flags::Flags;
use crate::math::{self, Block, Real, Term};
use crate::scalar::{Exponent, Scalar};

/// The parameters footprint assembly needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Assembly<S> {
    /// Probe count N, a power of two in [1, max_aniso].
    pub probes: u32,
    /// log2 N.
    pub probes_log2: u32,
    /// Level of detail in [0, log2(face_size)] (plain).
    pub lod: S,
    /// `(lambda1 / N) r1` in face units (plain): probe k sits at `uv + (2k + 1 - N) step`.
    pub step: [S; 2],
}

/// The semi-axes in level-0 texels: `L = lambda face_size / 2` (exact: an exponent change).
pub fn texels<S: Scalar>(axes: &Block<S, 2>, face_size_log2: u32) -> [Real<S>; 2] {
    let l = axes.scaled(face_size_log2 as i32 - 1);
    [Block { mantissa: [l.mantissa[0]], exp: l.exp }, Block { mantissa: [l.mantissa[1]], exp: l.exp }]
}

/// The larger of two reals (exact comparison).
fn max_real<S: Scalar>(a: Real<S>, b: Real<S>) -> Real<S> {
    if math::cmp_reals(&a, &b).is_lt() {
        b
    } else {
        a
    }
}

/// Step 10, N: the smallest power of two `p <= max_aniso` with `p max(L2, 1) >= max(L1, 1)`
/// (no division); if none, N = max_aniso and `aniso_clamped`. Returns log2 N.
/// With the leading bits a of max(L1, 1) and b of max(L2, 1) (both positive), `2^k L2 >= L1`
/// holds for every k > a - b and for none below a - b, so one exact comparison at
/// `k0 = max(a - b, 0)` decides between k0 and k0 + 1.
pub fn probe_count_log2<S: Scalar>(l: &[Real<S>; 2], max_aniso_log2: u32, flags: &mut Flags) -> u32 {
    let one = math::int_real::<S>(1);
    let (l1, l2) = (max_real(l[0], one).term(0), max_real(l[1], one).term(0));
    let k0 = l1.lead_at().saturating_sub(l2.lead_at()).max(0);
    let k = if math::cmp_terms(l2.scaled(k0), l1).is_ge() { k0 } else { k0.saturating_add(1) };
    if k > max_aniso_log2 as i32 {
        flags.insert(Flags::ANISO_CLAMPED);
        return max_aniso_log2;
    }
    k as u32
}

/// Step 10, lod: `log2(max(L2, L1 / max_aniso))`, 0 when the argument is under one texel,
/// clamped to log2(face_size) (`lod_clamped` above). The integer part comes from the block
/// exponent (the leading one), the fraction from [`Scalar::log2`].
pub fn level_of_detail<S: Scalar>(l: &[Real<S>; 2], max_aniso_log2: u32, face_size_log2: u32, flags: &mut Flags) -> S {
    let minor = l[1];
    let major = l[0].scaled(-(max_aniso_log2 as i32));
    // The axes share one exponent: renormalise (exact) so the mantissa lies in [1/2, 1).
    let arg = max_real(minor, major).normalised();
    let one = math::int_real::<S>(1);
    if math::cmp_reals(&arg, &one).is_le() {
        return S::ZERO;
    }
    // arg = m 2^exp with m in [1/2, 1): log2 arg = exp + log2 m (floats: exp = 0, m = arg).
    let integer = math::int_real::<S>(arg.exponent());
    let lod = math::sum(&[integer.term(0), Term::of(S::log2(arg.m()))], flags);
    let top = math::int_real::<S>(face_size_log2 as i32).term(0);
    if math::cmp_terms(lod, top).is_gt() {
        flags.insert(Flags::LOD_CLAMPED);
        return math::term_to_plain(top, flags);
    }
    math::term_to_plain(lod, flags)
}

/// Step 10: N, lod and the probe step `(lambda1 / N) r1` from the semi-axes and r1.
pub fn assemble<S: Scalar>(
    axes: &Block<S, 2>,
    major: &[S; 2],
    face_size_log2: u32,
    max_aniso_log2: u32,
    flags: &mut Flags,
) -> Assembly<S> {
    let l = texels(axes, face_size_log2);
    let probes_log2 = probe_count_log2(&l, max_aniso_log2, flags);
    let lod = level_of_detail(&l, max_aniso_log2, face_size_log2, flags);
    let step = core::array::from_fn(|i| {
        let t = math::product(axes.mantissa[0], axes.exp, major[i], S::Exp::ZERO).scaled(-(probes_log2 as i32));
        math::term_to_plain(t, flags)
    });
    Assembly { probes: 1 << probes_log2, probes_log2, lod, step }
}

/// The probe positions `uv + (k + 1/2 - N/2)(2 lambda1 / N) r1`, k = 0..N, each continued
/// onto the neighbouring face when it leaves [-1, 1] (the inverse of method.md section 1,
/// then face selection again). Equal weights.
#[derive(Clone, Debug)]
pub struct Probes<S> {
    face: Face,
    uv: [S; 2],
    step: [S; 2],
    count: u32,
    next: u32,
}

impl<S: Scalar> Probes<S> {
    /// The probes of a footprint centred at `uv` on `face`.
    pub fn new(face: Face, uv: [S; 2], assembly: &Assembly<S>) -> Self {
        Probes { face, uv, step: assembly.step, count: assembly.probes, next: 0 }
    }
}

impl<S: Scalar> Iterator for Probes<S> {
    type Item = (Face, [S; 2], Flags);

    fn next(&mut self) -> Option<Self::Item> {
        if self.next >= self.count {
            return None;
        }
        let offset = math::int_real::<S>(2 * self.next as i32 + 1 - self.count as i32);
        self.next += 1;
        let mut flags = Flags::NONE;
        let uv: [S; 2] = core::array::from_fn(|i| {
            let shifted = math::product(offset.m(), offset.exp, self.step[i], S::Exp::ZERO);
            math::term_to_plain(math::sum(&[Term::of(self.uv[i]), shifted], &mut flags), &mut flags)
        });
        let one = math::int_real::<S>(1);
        let inside = uv.iter().all(|c| {
            let t = Term::of(*c);
            math::cmp_terms(t, one.term(0)).is_le() && math::cmp_terms(t, one.term(0).neg()).is_ge()
        });
        if inside {
            return Some((self.face, uv, flags));
        }
        let r = cube::direction(self.face, uv, &mut flags);
        let sample = cube::select_face(&r, &mut flags);
        Some((sample.face, sample.uv, flags))
    }
}
