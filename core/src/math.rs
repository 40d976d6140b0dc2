//! Block floating point on top of [`Scalar`]: the one module through which every stage
//! computes (glam's `math.rs` lesson), so tests exercise what ships.
//!
//! A [`Block`] is `N` mantissas sharing one power-of-two exponent: value `m_i * 2^exp`.
//! Only fixed point carries the exponent; a float's values carry their own ([`Implicit`]
//! exponent), so for floats every block is its plain values, normalising is the identity and
//! each operation below is the plain float operation (decision 37).
//! Normalised, its largest mantissa lies in [1/2, 1) or [-1, -1/2) (the two's-complement
//! leading bit, [`Scalar::wide_lead`]), or all are zero and `exp = 0` (method.md 2b, applied
//! at every stage boundary; decision 36: normalising a normalised block changes no bit).
//! A [`Term`] is an exact wide value with an exponent. Rules, the same in every format and
//! in RTL:
//! - products of mantissas are exact (wide); a factor 2 is an exponent increment;
//! - terms of a sum are aligned to the largest exponent among the nonzero terms by an
//!   arithmetic (floor) shift of the wide values, then added exactly (saturating);
//! - a group of wide results is normalised by one shift chosen from its leading bit and
//!   rounded once (floor) to the format;
//! - a divisor of zero gives the numerator's saturated sign (0 for 0/0) and `div_guard`.

use crate::flags::Flags;
use crate::scalar::{Exponent, Scalar};
use core::cmp::Ordering;

#[cfg(doc)]
use crate::scalar::Implicit;

/// `N` mantissas with one shared exponent: value `mantissa[i] * 2^exp`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Block<S: Scalar, const N: usize> {
    /// The mantissas.
    pub mantissa: [S; N],
    /// The shared power-of-two exponent (nothing, for floats).
    pub exp: S::Exp,
}

/// One real number with its own exponent.
pub type Real<S> = Block<S, 1>;
/// A 3-vector with one exponent.
pub type Vec3<S> = Block<S, 3>;

/// An exact wide value with an exponent: value `wide * 2^exp`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Term<S: Scalar> {
    /// The wide value.
    pub wide: S::Wide,
    /// Its exponent (nothing, for floats).
    pub exp: S::Exp,
}

impl<S: Scalar, const N: usize> Block<S, N> {
    /// All zero.
    pub const ZERO: Self = Block { mantissa: [S::ZERO; N], exp: S::Exp::ZERO };

    /// A block of plain values (exponent 0), not yet normalised.
    pub const fn plain(mantissa: [S; N]) -> Self {
        Block { mantissa, exp: S::Exp::ZERO }
    }

    /// A block of value `mantissa[i] * 2^exp`, not yet normalised (the constructor for hosts
    /// and firmware). A format whose values carry their own exponent applies it to each
    /// mantissa (exact unless it leaves the format's range).
    pub fn from_parts(mantissa: [S; N], exp: i32) -> Self {
        Block::plain(mantissa).scaled(exp)
    }

    /// The block's power-of-two exponent (0 for formats that carry none).
    pub fn exponent(&self) -> i32 {
        self.exp.get()
    }

    /// The block times `2^k` (exact: an exponent change, or for floats a multiply by a
    /// power of two, exact unless it leaves the range).
    pub fn scaled(&self, k: i32) -> Self {
        if S::Exp::CARRIED {
            Block { mantissa: self.mantissa, exp: self.exp.plus(k) }
        } else {
            // Saturating (silently, as before decision 37's plain roundings): hosts and
            // firmware build their input blocks by this.
            let saturated = |x: S| match x.partial_cmp(&S::ZERO) {
                _ if x.is_finite() => x,
                None => S::ZERO,
                Some(order) => S::saturated(order.is_lt()),
            };
            Block { mantissa: self.mantissa.map(|m| saturated(S::round(S::widen(m), k).0)), exp: self.exp }
        }
    }

    /// Whether every mantissa is zero.
    pub fn is_zero(&self) -> bool {
        self.mantissa.iter().all(|m| *m == S::ZERO)
    }

    /// Mantissa `i` widened, as a term (zero for an index out of range: no panic path).
    pub fn term(&self, i: usize) -> Term<S> {
        Term { wide: S::widen(self.at(i)), exp: self.exp }
    }

    /// Mantissa `i` (zero for an index out of range, so that indices computed from a face
    /// table leave no panic path).
    pub fn at(&self, i: usize) -> S {
        self.mantissa.get(i).copied().unwrap_or(S::ZERO)
    }

    /// The block renormalised (method.md 2b); exact unless a mantissa lay outside [-1, 1)
    /// (then floored; it never saturates). The identity for floats, which carry no exponent.
    pub fn normalised(&self) -> Self {
        if !S::Exp::CARRIED {
            return *self;
        }
        // The mantissas share one exponent already: no alignment (as `normalise` would find).
        match S::normalise_wide(self.mantissa.map(S::widen)) {
            Some((mantissa, shift)) => Block { mantissa, exp: self.exp.plus(-shift) },
            None => Block::ZERO,
        }
    }
}

impl<S: Scalar> Real<S> {
    /// The single mantissa.
    pub fn m(&self) -> S {
        self.mantissa[0]
    }
}

impl<S: Scalar> Term<S> {
    /// Zero.
    pub const ZERO: Self = Term { wide: S::WIDE_ZERO, exp: S::Exp::ZERO };

    /// A plain value (exponent 0) as a term, exactly.
    pub fn of(x: S) -> Self {
        Term { wide: S::widen(x), exp: S::Exp::ZERO }
    }

    /// `self * 2^k` (exact: an exponent change, or for floats a multiply by a power of two).
    pub fn scaled(self, k: i32) -> Self {
        if S::Exp::CARRIED {
            Term { wide: self.wide, exp: self.exp.plus(k) }
        } else {
            Term { wide: S::wide_shift(self.wide, k).0, exp: self.exp }
        }
    }

    /// `-self`.
    pub fn neg(self) -> Self {
        Term { wide: S::wide_neg(self.wide), exp: self.exp }
    }

    /// Whether the value is zero.
    pub fn is_zero(&self) -> bool {
        self.wide == S::WIDE_ZERO
    }
}

/// The exact product of mantissas `a * 2^ea` and `b * 2^eb`.
pub fn product<S: Scalar>(a: S, ea: S::Exp, b: S, eb: S::Exp) -> Term<S> {
    Term { wide: S::mul_wide(a, b), exp: ea.add(eb) }
}

/// The exact product of `a[i]` and `b[j]`.
pub fn product_of<S: Scalar, const N: usize, const M: usize>(
    a: &Block<S, N>,
    i: usize,
    b: &Block<S, M>,
    j: usize,
) -> Term<S> {
    product(a.at(i), a.exp, b.at(j), b.exp)
}

/// The largest exponent among the nonzero terms (0 if all are zero).
fn common_exp<S: Scalar>(terms: &[Term<S>]) -> i32 {
    let top = terms.iter().fold(i32::MIN, |m, t| if t.is_zero() { m } else { m.max(t.exp.get()) });
    if top == i32::MIN {
        0
    } else {
        top
    }
}

/// `t`'s wide value at exponent `exp >= t.exp` (floor shift; floats: the value itself).
fn aligned<S: Scalar>(t: &Term<S>, exp: i32) -> S::Wide {
    if !S::Exp::CARRIED {
        return t.wide;
    }
    // A nonzero term's exponent is at most `exp`; a zero term stays zero at any shift.
    S::wide_shift(t.wide, t.exp.get().saturating_sub(exp).clamp(-1024, 0)).0
}

/// The sum of `terms`, aligned to their largest exponent (floor) and added exactly.
pub fn sum<S: Scalar>(terms: &[Term<S>], flags: &mut Flags) -> Term<S> {
    let exp = if S::Exp::CARRIED { common_exp(terms) } else { 0 };
    let mut acc = S::WIDE_ZERO;
    let mut saturated = false;
    for t in terms {
        let (s, sat) = S::wide_add(acc, aligned(t, exp));
        saturated |= sat;
        acc = s;
    }
    flags.raise_if(saturated, Flags::SATURATED);
    Term { wide: acc, exp: S::Exp::new(exp) }
}

/// The exact dot product `a . b` of two blocks.
pub fn dot<S: Scalar, const N: usize>(a: &Block<S, N>, b: &Block<S, N>, flags: &mut Flags) -> Term<S> {
    let mut acc = S::WIDE_ZERO;
    let mut saturated = false;
    for i in 0..N {
        let (s, sat) = S::wide_add(acc, S::mul_wide(a.mantissa[i], b.mantissa[i]));
        saturated |= sat;
        acc = s;
    }
    flags.raise_if(saturated, Flags::SATURATED);
    Term { wide: acc, exp: a.exp.add(b.exp) }
}

/// Terms normalised into one block: aligned to a common exponent, shifted so the largest
/// lies in [1/2, 1) or [-1, -1/2), rounded once (floor, which stays in those ranges, so a
/// normalised block renormalises to itself). All zero gives exponent 0.
pub fn normalise<S: Scalar, const N: usize>(terms: [Term<S>; N], flags: &mut Flags) -> Block<S, N> {
    if !S::Exp::CARRIED {
        // Floats: the values themselves (overflow is checked once, on the pipeline's outputs).
        let mantissa = terms.map(|t| {
            let (m, sat) = S::round(t.wide, 0);
            flags.raise_if(sat, Flags::SATURATED);
            m
        });
        return Block { mantissa, exp: S::Exp::ZERO };
    }
    let exp = common_exp(&terms);
    let wide: [S::Wide; N] = core::array::from_fn(|i| aligned(&terms[i], exp));
    match S::normalise_wide(wide) {
        Some((mantissa, shift)) => Block { mantissa, exp: S::Exp::new(exp.saturating_sub(shift)) },
        None => Block::ZERO,
    }
}

/// One term normalised into a [`Real`].
pub fn real<S: Scalar>(t: Term<S>, flags: &mut Flags) -> Real<S> {
    normalise([t], flags)
}

/// The block's value `m * 2^exp` as a plain number of the format (saturating).
pub fn to_plain<S: Scalar, const N: usize>(b: &Block<S, N>, flags: &mut Flags) -> [S; N] {
    core::array::from_fn(|i| {
        let (m, sat) = S::round(S::widen(b.mantissa[i]), b.exp.get());
        flags.raise_if(sat, Flags::SATURATED);
        m
    })
}

/// A term as a plain number of the format (saturating, floor).
pub fn term_to_plain<S: Scalar>(t: Term<S>, flags: &mut Flags) -> S {
    let (m, sat) = S::round(t.wide, t.exp.get());
    flags.raise_if(sat, Flags::SATURATED);
    m
}

/// `a / b`, normalised: the numerator is first shifted into [1/4, 1/2) or [-1/2, -1/4)
/// (exact, or floor when it was larger), the divisor is a normalised mantissa, so the
/// quotient, truncated toward zero, lies in [1/4, 1) or [-1, -1/4] in every format. A zero
/// divisor gives the numerator's saturated sign (0 for 0/0) and raises `div_guard`
/// (method.md 2b).
pub fn div<S: Scalar>(a: Term<S>, b: &Real<S>, flags: &mut Flags) -> Real<S> {
    if !S::Exp::CARRIED {
        return match S::div(a.wide, b.m()) {
            Some((q, sat)) => {
                flags.raise_if(sat, Flags::SATURATED);
                Block::plain([q])
            }
            None => by_zero(&a, flags),
        };
    }
    let Some(top) = S::wide_lead(a.wide) else {
        return if b.is_zero() { by_zero(&a, flags) } else { Real::ZERO };
    };
    let shift = -(top + 2);
    let (num, sat) = S::wide_shift(a.wide, shift);
    flags.raise_if(sat, Flags::SATURATED);
    let exp = a.exp.get().saturating_sub(shift).saturating_sub(b.exp.get());
    match S::div(num, b.m()) {
        Some((q, sat)) => {
            flags.raise_if(sat, Flags::SATURATED);
            Block { mantissa: [q], exp: S::Exp::new(exp) }.normalised()
        }
        None => by_zero(&a, flags),
    }
}

/// The guarded quotient of `a / 0` (method.md 2b): the numerator's saturated sign, 0 for
/// 0/0, with `div_guard` (and `saturated` unless 0/0).
fn by_zero<S: Scalar>(a: &Term<S>, flags: &mut Flags) -> Real<S> {
    flags.insert(Flags::DIV_GUARD);
    if a.is_zero() {
        return Real::ZERO;
    }
    flags.insert(Flags::SATURATED);
    Block::plain([S::saturated(a.wide < S::WIDE_ZERO)])
}

/// `sqrt(t)` of a nonnegative term (floor; a negative one gives 0), normalised. An odd
/// exponent is made even by doubling the wide value first (exact).
pub fn sqrt_term<S: Scalar>(t: Term<S>, flags: &mut Flags) -> Real<S> {
    if !S::Exp::CARRIED {
        let (root, sat) = S::sqrt(t.wide);
        flags.raise_if(sat, Flags::SATURATED);
        return Block::plain([root]);
    }
    // Bring the wide value into [1/8, 1) with an even exponent, so that its floor root
    // lies in [1/2^1.5, 1) and keeps full precision in every format.
    let Some(top) = S::wide_lead(t.wide) else {
        return Real::ZERO;
    };
    let mut shift = -(top + 1);
    if (t.exp.get().saturating_sub(shift)) % 2 != 0 {
        shift -= 1;
    }
    let (wide, sat) = S::wide_shift(t.wide, shift);
    flags.raise_if(sat, Flags::SATURATED);
    let (root, sat) = S::sqrt(wide);
    flags.raise_if(sat, Flags::SATURATED);
    Block { mantissa: [root], exp: S::Exp::new(t.exp.get().saturating_sub(shift) / 2) }.normalised()
}

/// `x / |x|` as plain values (a unit vector; zero stays zero). Fixed point normalises the
/// terms together, takes the floor root of the exact squared length and truncates each
/// quotient. Floats first scale x by the power of two that puts its largest |component| in
/// [1/2, 1) (exact), so that the squared length neither under- nor overflows whatever x's
/// scale; an overflowed, infinite x counts as its infinite components' signs.
pub fn unit<S: Scalar, const N: usize>(x: [Term<S>; N], flags: &mut Flags) -> [S; N] {
    if !S::Exp::CARRIED {
        let magnitude = |w: S::Wide| if w < S::WIDE_ZERO { S::wide_neg(w) } else { w };
        let top = x.iter().map(|t| magnitude(t.wide)).fold(S::WIDE_ZERO, |m, w| if w > m { w } else { m });
        if top == S::WIDE_ZERO {
            return [S::ZERO; N];
        }
        let one = S::from_q62(1 << 62);
        let u: Block<S, N> = Block::plain(core::array::from_fn(|i| match S::wide_lead(top) {
            Some(lead) => S::round(x[i].wide, -(lead + 1)).0,
            None if magnitude(x[i].wide) == top && x[i].wide < S::WIDE_ZERO => one.neg().0,
            None if magnitude(x[i].wide) == top => one,
            None => S::ZERO,
        }));
        let len = sqrt_term(dot(&u, &u, flags), flags);
        return core::array::from_fn(|i| div(u.term(i), &len, flags).m());
    }
    let v = normalise(x, flags);
    let len = sqrt_term(dot(&v, &v, flags), flags);
    core::array::from_fn(|i| to_plain(&div(v.term(i), &len, flags), flags)[0])
}

/// Exact comparison of two terms' values.
pub fn cmp_terms<S: Scalar>(a: Term<S>, b: Term<S>) -> Ordering {
    if !S::Exp::CARRIED {
        return a.wide.partial_cmp(&b.wide).unwrap_or(Ordering::Equal);
    }
    let sign = |t: &Term<S>| {
        if t.wide > S::WIDE_ZERO {
            1
        } else if t.wide < S::WIDE_ZERO {
            -1
        } else {
            0
        }
    };
    let (sa, sb) = (sign(&a), sign(&b));
    if sa != sb || sa == 0 {
        return sa.cmp(&sb);
    }
    // Same sign, both nonzero: compare magnitudes by leading bit, then exactly.
    let (ma, mb) = (a.lead_at(), b.lead_at());
    let by_magnitude = if ma != mb {
        ma.cmp(&mb)
    } else {
        // Equal leading bits: shifting the larger exponent down to the smaller is exact.
        let exp = a.exp.get().min(b.exp.get());
        let wa = S::wide_shift(a.wide, a.exp.get().saturating_sub(exp)).0;
        let wb = S::wide_shift(b.wide, b.exp.get().saturating_sub(exp)).0;
        let (wa, wb) = if sa < 0 { (S::wide_neg(wa), S::wide_neg(wb)) } else { (wa, wb) };
        wa.partial_cmp(&wb).unwrap_or(Ordering::Equal)
    };
    if sa < 0 {
        by_magnitude.reverse()
    } else {
        by_magnitude
    }
}

impl<S: Scalar> Term<S> {
    /// The value's leading bit (meaningful for nonzero terms): for one sign it orders the
    /// magnitudes, as `floor(log2 |value|)` would; a positive value lies in
    /// [2^lead, 2^(lead+1)).
    pub fn lead_at(&self) -> i32 {
        S::wide_lead(self.wide).unwrap_or(i32::MIN / 2).saturating_add(self.exp.get())
    }
}

/// Exact comparison of two reals' values.
pub fn cmp_reals<S: Scalar>(a: &Real<S>, b: &Real<S>) -> Ordering {
    cmp_terms(a.term(0), b.term(0))
}

/// A small integer as a real: mantissa `i / 2^bits` from a Q62 constant, exponent `bits`
/// (exact for |i| < 2^Frac, so in every format with an integer bit or none).
pub fn int_real<S: Scalar>(i: i32) -> Real<S> {
    if i == 0 {
        return Real::ZERO;
    }
    let bits = 32 - i.unsigned_abs().leading_zeros();
    let q62 = (i as i64) << (62 - bits);
    Block::from_parts([S::from_q62(q62)], bits as i32)
}
