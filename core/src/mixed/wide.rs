//! Blocks and wide terms: the only places the mixed pipeline carries a run-time exponent.
//!
//! A [`Block`] is `N` words at the mantissa point `M = bits - 2` sharing one exponent,
//! value `m_i 2^(e - M)`, normalised so that the largest `|m_i|` lies in [1/2, 1) (or is
//! -1). A [`Wide`] is an accumulator at the wide point `T = 2M - 3`, value `a 2^(e - T)`:
//! a product of two values whose points add up to at least `T` is floored to `T` once, so
//! sums of products of total weight under 64 are exact in the accumulator (decision 39).
//! Terms are aligned to the largest exponent among the nonzero ones by a floor shift, then
//! added. Floats carry no exponent ([`super::num::Implicit`]): every block is its plain
//! values, every term a plain float, normalising is the identity.

use super::num::{mantissa_frac, Exponent, Num};
use core::cmp::Ordering;

/// The mantissa point of `F`.
#[inline(always)]
pub const fn m_frac<F: Num>() -> i32 {
    mantissa_frac(F::BITS)
}

/// The wide point of `F`: `2M - 3`.
#[inline(always)]
pub const fn t_frac<F: Num>() -> i32 {
    2 * mantissa_frac(F::BITS) - 3
}

/// `N` mantissas with one exponent: value `m_i 2^(e - M)` (floats: `m_i`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Block<F: Num, const N: usize> {
    /// The mantissas.
    pub m: [F; N],
    /// The exponent (nothing, for floats).
    pub e: F::Exp,
}

/// One number with its own exponent.
pub type Real<F> = Block<F, 1>;

/// An accumulator at the wide point with an exponent: value `a 2^(e - T)` (floats: `a`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wide<F: Num> {
    /// The accumulator.
    pub a: F::Acc,
    /// The exponent (nothing, for floats).
    pub e: F::Exp,
}

impl<F: Num, const N: usize> Block<F, N> {
    /// All zero.
    pub const ZERO: Self = Block { m: [F::ZERO; N], e: F::Exp::ZERO };

    /// The block of mantissas `m` at the mantissa point with exponent `e`, normalised (the
    /// form every input of the pipeline must have); floats: the values `m` (`e` ignored).
    pub fn new(m: [F; N], e: i32) -> Self {
        Block { m, e: F::Exp::new(e) }.normalised()
    }

    /// The block renormalised (exact for mantissas in [-1, 1), else floored).
    #[inline]
    pub fn normalised(&self) -> Self {
        if !F::Exp::CARRIED {
            return *self;
        }
        match F::normalise(self.m.map(F::widen), m_frac::<F>()) {
            Some((m, k)) => Block { m, e: self.e.plus(k) },
            None => Block::ZERO,
        }
    }

    /// Whether every mantissa is zero.
    #[inline]
    pub fn is_zero(&self) -> bool {
        self.m.iter().all(|m| *m == F::ZERO)
    }

    /// Mantissa `i` (zero out of range: no panic path).
    #[inline(always)]
    pub fn at(&self, i: usize) -> F {
        self.m.get(i).copied().unwrap_or(F::ZERO)
    }

    /// Mantissa `i` as a wide term (exact).
    #[inline(always)]
    pub fn wide(&self, i: usize) -> Wide<F> {
        Wide::of(self.at(i), m_frac::<F>(), self.e)
    }

    /// The block's exponent (0 for floats).
    #[inline(always)]
    pub fn exponent(&self) -> i32 {
        self.e.get()
    }
}

impl<F: Num> Real<F> {
    /// The mantissa.
    #[inline(always)]
    pub fn v(&self) -> F {
        self.m[0]
    }

    /// One, normalised (`1/2 2^1`; floats: 1).
    #[inline(always)]
    pub fn one() -> Self {
        Block { m: [F::int(1, m_frac::<F>() - 1)], e: F::Exp::new(1) }
    }

    /// The value times `2^k` (fixed: an exponent change; floats: a multiply).
    #[inline(always)]
    pub fn scaled(self, k: i32) -> Self {
        if F::Exp::CARRIED {
            Block { m: self.m, e: self.e.plus(k) }
        } else {
            Block { m: [F::narrow(F::times_pow2(F::widen(self.v()), k))], e: self.e }
        }
    }

    /// The leading bit of a nonzero nonnegative normalised real: it lies in
    /// [2^lead, 2^(lead + 1)) (fixed: `e - 1`, the mantissa lying in [1/2, 1)).
    #[inline(always)]
    pub fn lead(&self) -> i32 {
        if F::Exp::CARRIED {
            self.e.get().saturating_sub(1)
        } else {
            F::lead(F::widen(self.v()))
        }
    }
}

/// Exact comparison of two nonnegative normalised reals: zero below everything, then by
/// exponent, then by mantissa (fixed point); by value (floats).
#[inline(always)]
pub fn cmp_reals<F: Num>(a: &Real<F>, b: &Real<F>) -> Ordering {
    if !F::Exp::CARRIED {
        return a.v().partial_cmp(&b.v()).unwrap_or(Ordering::Equal);
    }
    match (a.is_zero(), b.is_zero()) {
        (true, true) => Ordering::Equal,
        (true, false) => Ordering::Less,
        (false, true) => Ordering::Greater,
        _ => a.e.get().cmp(&b.e.get()).then(a.v().partial_cmp(&b.v()).unwrap_or(Ordering::Equal)),
    }
}

impl<F: Num> Wide<F> {
    /// Zero.
    pub const ZERO: Self = Wide { a: F::ACC_ZERO, e: F::Exp::ZERO };

    /// `x` at point `fx` with exponent `e`, as a term (exact for `fx <= T`).
    #[inline(always)]
    pub fn of(x: F, fx: i32, e: F::Exp) -> Self {
        Wide { a: F::requant(F::widen(x), t_frac::<F>() - fx), e }
    }

    /// The product of `x` at point `fx` and `y` at point `fy`, exponent `e`: exact, floored
    /// to the wide point when `fx + fy > T`.
    #[inline(always)]
    pub fn product(x: F, fx: i32, y: F, fy: i32, e: F::Exp) -> Self {
        Wide { a: F::requant(F::mul(x, y), t_frac::<F>() - fx - fy), e }
    }

    /// The value times `2^k` (fixed: an exponent change; floats: a multiply).
    #[inline(always)]
    pub fn scaled(self, k: i32) -> Self {
        if F::Exp::CARRIED {
            Wide { a: self.a, e: self.e.plus(k) }
        } else {
            Wide { a: F::times_pow2(self.a, k), e: self.e }
        }
    }

    /// Whether the value is zero.
    #[inline(always)]
    pub fn is_zero(&self) -> bool {
        self.a == F::ACC_ZERO
    }

    /// The leading bit of a nonzero value: a positive one lies in [2^lead, 2^(lead + 1)).
    #[inline]
    pub fn lead(&self) -> i32 {
        if !F::Exp::CARRIED {
            return F::lead(self.a);
        }
        if self.is_zero() {
            return i32::MIN / 2;
        }
        (F::lead(self.a) - t_frac::<F>()).saturating_add(self.e.get())
    }
}

/// The largest exponent among the nonzero terms (0 if all are zero).
#[inline(always)]
fn common_exp<F: Num>(terms: &[Wide<F>]) -> i32 {
    // (Not a fold from i32::MIN: a nonzero term may have exponent i32::MIN itself.)
    terms.iter().filter(|t| !t.is_zero()).map(|t| t.e.get()).max().unwrap_or(0)
}

/// `t`'s accumulator at exponent `exp >= t.e` (floor shift; floats: the value).
#[inline(always)]
fn aligned<F: Num>(t: &Wide<F>, exp: i32) -> F::Acc {
    if !F::Exp::CARRIED {
        return t.a;
    }
    // A nonzero term's exponent is at most `exp`; a zero term stays zero at any shift.
    F::shr(t.a, exp.saturating_sub(t.e.get()).max(0) as u32)
}

/// The sum of `terms`, aligned to their largest exponent (floor) and added.
#[inline(always)]
pub fn sum<F: Num>(terms: &[Wide<F>]) -> Wide<F> {
    let exp = if F::Exp::CARRIED { common_exp(terms) } else { 0 };
    let a = terms.iter().fold(F::ACC_ZERO, |acc, t| F::add(acc, aligned(t, exp)));
    Wide { a, e: F::Exp::new(exp) }
}

/// Terms normalised into one block: aligned, shifted so the largest mantissa lies in
/// [1/2, 1), floored once. All zero gives the zero block.
#[inline(always)]
pub fn normalise<F: Num, const N: usize>(terms: [Wide<F>; N]) -> Block<F, N> {
    let exp = if F::Exp::CARRIED { common_exp(&terms) } else { 0 };
    let acc = terms.map(|t| aligned(&t, exp));
    match F::normalise(acc, t_frac::<F>()) {
        Some((m, k)) => Block { m, e: F::Exp::new(exp.saturating_add(k)) },
        None => Block::ZERO,
    }
}

/// Two normalised reals as one block: the one of smaller exponent shifted down to the
/// other's (floor). The same as normalising their terms together ([`normalise`]), for one
/// shift.
#[inline(always)]
pub fn join<F: Num>(a: &Real<F>, b: &Real<F>) -> Block<F, 2> {
    if !F::Exp::CARRIED {
        return Block { m: [a.v(), b.v()], e: F::Exp::ZERO };
    }
    let (ea, eb) = (a.e.get(), b.e.get());
    let down = |x: &Real<F>, by: i32| F::narrow(F::shr(F::widen(x.v()), by as u32));
    match (a.is_zero(), b.is_zero()) {
        (true, true) => Block::ZERO,
        (false, true) => Block { m: [a.v(), F::ZERO], e: a.e },
        (true, false) => Block { m: [F::ZERO, b.v()], e: b.e },
        _ if ea >= eb => Block { m: [a.v(), down(b, ea.saturating_sub(eb))], e: a.e },
        _ => Block { m: [down(a, eb.saturating_sub(ea)), b.v()], e: b.e },
    }
}

/// Exact comparison of two nonnegative terms.
#[inline]
pub fn cmp<F: Num>(a: &Wide<F>, b: &Wide<F>) -> Ordering {
    if !F::Exp::CARRIED {
        return a.a.partial_cmp(&b.a).unwrap_or(Ordering::Equal);
    }
    match (a.is_zero(), b.is_zero()) {
        (true, true) => return Ordering::Equal,
        (true, false) => return Ordering::Less,
        (false, true) => return Ordering::Greater,
        _ => {}
    }
    let (la, lb) = (a.lead(), b.lead());
    if la != lb {
        return la.cmp(&lb);
    }
    // Equal leading bits: the one with the larger exponent shifted down to the smaller
    // stays inside the accumulator (it has the other's leading bit).
    let exp = a.e.get().min(b.e.get());
    let wa = F::times_pow2(a.a, a.e.get() - exp);
    let wb = F::times_pow2(b.a, b.e.get() - exp);
    wa.partial_cmp(&wb).unwrap_or(Ordering::Equal)
}

/// `sqrt` of a normalised real (as eigen gives lambda^2), floored: the mantissa `m` with an
/// even exponent first (`m 2^M` at point 2M, or `m 2^(M+1)` for an odd exponent), so the
/// root keeps the mantissa's precision; it lies in [1/2, 2) at point M, so one conditional
/// shift normalises it. Zero and negative reals give zero.
#[inline(always)]
pub fn sqrt<F: Num>(r: &Real<F>) -> Real<F> {
    if !F::Exp::CARRIED {
        return Block { m: [F::sqrt(F::widen(r.v()))], e: F::Exp::ZERO };
    }
    if r.v() <= F::ZERO {
        return Block::ZERO;
    }
    let k = r.e.get();
    let odd = k & 1;
    let root = F::sqrt(F::requant(F::widen(r.v()), m_frac::<F>() + odd));
    Block { m: [root], e: F::Exp::new((k - odd) / 2) }.halved_below_one()
}

impl<F: Num> Real<F> {
    /// A real whose mantissa lies in [1/2, 2) at point M (or is zero) normalised: halved
    /// (floor) if it is 1 or more, zero as [`Block::ZERO`]; the same as
    /// [`Block::normalised`] there, for one comparison.
    #[inline(always)]
    pub fn halved_below_one(self) -> Self {
        let m = self.v();
        if !F::Exp::CARRIED {
            self
        } else if m == F::ZERO {
            Block::ZERO
        } else if m >= F::int(1, m_frac::<F>()) {
            Block { m: [F::narrow(F::shr(F::widen(m), 1))], e: self.e.plus(1) }
        } else {
            self
        }
    }
}
