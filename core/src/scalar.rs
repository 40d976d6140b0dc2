//! The one small trait every format implements: mantissa arithmetic with an exact wide
//! accumulator. Block exponents, dot products and every stage are built on it in
//! [`crate::math`]; nothing else calls these methods.
//!
//! Fixed point (`FixedI16/32/64<Frac>`, at least one integer bit): the mantissa is the raw
//! two's-complement word with `Frac` fraction bits; the wide accumulator has `2 * Frac`
//! fraction bits, so a product of two mantissas is exact. It is the next native width
//! (decision 37): `i64` for 16- and 32-bit words (`Frac <= 29` in 32-bit words), `i128` only
//! for 64-bit words. Rounding: products are exact, [`Scalar::round`] floors, [`Scalar::div`]
//! truncates toward zero, [`Scalar::sqrt`] floors; every overflow saturates and is reported.
//! No float is used. Blocks carry an `i32` exponent.
//!
//! Floats (`f32`, `f64`, [`F32Fast`]): the wide type is the float itself and blocks carry no
//! exponent ([`Implicit`]): a float holds its own, so the pipeline runs plain float
//! arithmetic (decision 37). No operation checks for overflow or reports saturation: an
//! overflow shows as an infinite or NaN value, and the pipeline checks its outputs once
//! (`pipeline::saturate_overflow`). `libm` gives correctly rounded `sqrt` (bit-identical on
//! host and targets); `F32Fast` uses micromath's fast `sqrt`, reciprocal and `log2` instead.

use crate::effects::Effects;
use crate::eigen::Eigenvectors;
use crate::intmath;
use crate::pipeline::{Footprint, Fragment};
use core::fmt::Debug;
use fixed::types::extra::{LeEqU16, LeEqU32, LeEqU64};
use fixed::{FixedI16, FixedI32, FixedI64};

/// Fraction bits of the level of detail computed by fixed formats (method.md step 10: at
/// least 4). The fraction comes from the bit-by-bit squaring recurrence of [`Scalar::log2`].
pub const LOD_FRAC_BITS: u32 = 8;

/// A block's power-of-two exponent, as a format keeps it: fixed point carries an `i32`,
/// floats carry none ([`Implicit`]), since each float value holds its own.
pub trait Exponent: Copy + PartialEq + Debug + Send + Sync + 'static {
    /// Whether blocks carry an exponent (false: mantissas are the values themselves).
    const CARRIED: bool;
    /// Exponent 0.
    const ZERO: Self;
    /// The exponent `k` (ignored when not carried).
    fn new(k: i32) -> Self;
    /// Its value (0 when not carried).
    fn get(self) -> i32;
    /// `self + k`, saturating (nothing when not carried).
    #[inline(always)]
    fn plus(self, k: i32) -> Self {
        Self::new(self.get().saturating_add(k))
    }
    /// `self + other`, saturating.
    #[inline(always)]
    fn add(self, other: Self) -> Self {
        self.plus(other.get())
    }
}

impl Exponent for i32 {
    const CARRIED: bool = true;
    const ZERO: Self = 0;
    #[inline(always)]
    fn new(k: i32) -> Self {
        k
    }
    #[inline(always)]
    fn get(self) -> i32 {
        self
    }
}

/// The exponent of a format whose values carry their own (floats): nothing is stored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Implicit;

impl Exponent for Implicit {
    const CARRIED: bool = false;
    const ZERO: Self = Implicit;
    #[inline(always)]
    fn new(_: i32) -> Self {
        Implicit
    }
    #[inline(always)]
    fn get(self) -> i32 {
        0
    }
    #[inline(always)]
    fn plus(self, _: i32) -> Self {
        Implicit
    }
}

/// A number format the pipeline runs in.
pub trait Scalar: Copy + PartialEq + PartialOrd + Debug + Send + Sync + 'static {
    /// Exact products and their sums (fixed point); the float itself for floats.
    type Wide: Copy + PartialEq + PartialOrd + Debug;
    /// How blocks of this format keep their exponent.
    type Exp: Exponent;
    /// Name used on the command line and in reports (`i16f16`, `f32`, ...).
    const NAME: &'static str;
    /// Zero.
    const ZERO: Self;
    /// Zero of the wide type.
    const WIDE_ZERO: Self::Wide;
    /// Whether the format is fixed point (bit-exact by definition).
    const IS_FIXED: bool;

    /// A constant given in Q62 (`bits / 2^62`), rounded to nearest (ties up).
    fn from_q62(bits: i64) -> Self;
    /// The largest value, negated when `negative`: the saturated quotient of method.md 2b.
    fn saturated(negative: bool) -> Self;
    /// Whether the value is finite (always true in fixed point).
    fn is_finite(self) -> bool;
    /// `-self`, saturating; `true` when it saturated.
    fn neg(self) -> (Self, bool);

    /// The exact product `a * b`.
    fn mul_wide(a: Self, b: Self) -> Self::Wide;
    /// `a` as a wide value (exact).
    fn widen(a: Self) -> Self::Wide;
    /// `a + b`, saturating; `true` when it saturated (floats: plain, never `true`).
    fn wide_add(a: Self::Wide, b: Self::Wide) -> (Self::Wide, bool);
    /// `-a`, saturating.
    fn wide_neg(a: Self::Wide) -> Self::Wide;
    /// `a * 2^k`: exact for `k >= 0` unless it saturates (`true`), floor for `k < 0`.
    fn wide_shift(a: Self::Wide, k: i32) -> (Self::Wide, bool);
    /// The position of `a`'s leading bit in two's complement, `None` for zero: the `k` with
    /// `2^k <= a < 2^(k+1)`, or `-2^(k+1) <= a < -2^k`, so that `a * 2^-(k+1)` lies in
    /// [1/2, 1) or [-1, -1/2) (`floor(log2 |a|)`, one less at a negative power of two).
    fn wide_lead(a: Self::Wide) -> Option<i32>;
    /// `floor(a * 2^k)` in the format, saturating; `true` when it saturated.
    fn round(a: Self::Wide, k: i32) -> (Self, bool);
    /// Wide values normalised together (method.md 2b): `None` if all are zero, else
    /// `(m, k)` with `m_i = floor(w_i * 2^k)`, `k = -(t + 1)` for the largest leading bit t
    /// ([`Scalar::wide_lead`]), so the largest |m_i| lies in [1/2, 1). Never saturates.
    /// This is the definition; fixed point implements it with one leading-bit search.
    fn normalise_wide<const N: usize>(w: [Self::Wide; N]) -> Option<([Self; N], i32)> {
        let top = w.iter().filter_map(|x| Self::wide_lead(*x)).max()?;
        Some((w.map(|x| Self::round(x, -(top + 1)).0), -(top + 1)))
    }
    /// `floor(sqrt(a))` in the format (0 for `a <= 0`), saturating; `true` when it saturated.
    fn sqrt(a: Self::Wide) -> (Self, bool);
    /// The wide `a` divided by `b`, truncated toward zero, saturating
    /// (`Some((q, saturated))`); `None` if `b == 0`.
    fn div(a: Self::Wide, b: Self) -> Option<(Self, bool)>;
    /// `log2 m`. Fixed point takes a mantissa `m` in [1/2, 1) and keeps [`LOD_FRAC_BITS`]
    /// fraction bits of the result in [-1, 0), floored, by the squaring recurrence on `2m`
    /// (`t = m^2`; bit 1 and `m = t` if `t >= 1/2`, else bit 0 and `m = 2t`); floats take any
    /// positive value and compute it.
    fn log2(m: Self) -> Self;
    /// Called by [`crate::pipeline::trace`] as each stage of method.md section 2 begins, so
    /// that an instrumented format can attribute its operations (the host's op counter).
    /// A no-op for every real format.
    #[inline(always)]
    fn stage(_name: &'static str) {}
    /// Floats: the footprint of a fragment whose plain run overflowed (an infinite or NaN
    /// value reached an output), recomputed with an overflow check in every rounding and
    /// quotient, each overflowed value saturating to the largest finite one (decision 37).
    /// `None` (the default) for formats whose every operation saturates already.
    #[inline(always)]
    fn rerun_checked<E: Effects, V: Eigenvectors>(_fragment: &Fragment<Self>) -> Option<Footprint<Self>> {
        None
    }
}

/// The native integers used as wide accumulators: shifts, leading bits and saturation.
trait WideInt: Copy + Ord {
    /// `a * 2^k`: arithmetic (floor) shift right for `k < 0`, checked shift left.
    fn shift(self, k: i32) -> (Self, bool);
    /// The number of significant bits below the sign (0 for 0 and -1).
    fn significant_bits(self) -> u32;
}

macro_rules! wide_int {
    ($($t:ty: $u:ty),*) => {$(
        impl WideInt for $t {
            #[inline]
            fn shift(self, k: i32) -> (Self, bool) {
                if k <= 0 {
                    (self >> k.unsigned_abs().min(<$t>::BITS - 1), false)
                } else {
                    let k = k as u32;
                    if self == 0 {
                        return (0, false);
                    }
                    if k < <$t>::BITS - 1 {
                        let shifted = self << k;
                        if shifted >> k == self {
                            return (shifted, false);
                        }
                    }
                    (if self < 0 { <$t>::MIN } else { <$t>::MAX }, true)
                }
            }
            #[inline]
            fn significant_bits(self) -> u32 {
                // The bits below the sign that differ from it: `!a` is `-a - 1` for a < 0.
                let significant = if self < 0 { !self } else { self } as $u;
                <$u>::BITS - significant.leading_zeros()
            }
        }
    )*};
}
wide_int!(i64: u64, i128: u128);

/// Saturates a wide integer to the raw integer type `T`; `true` when it saturated.
#[inline]
fn saturate<W: Copy + Ord + Default, T: TryFrom<W> + Bounded>(raw: W) -> (T, bool) {
    match T::try_from(raw) {
        Ok(v) => (v, false),
        Err(_) => (if raw < W::default() { T::MIN_VALUE } else { T::MAX_VALUE }, true),
    }
}

/// Bounds of the raw integer types, for [`saturate`].
trait Bounded {
    const MIN_VALUE: Self;
    const MAX_VALUE: Self;
}
macro_rules! bounded {
    ($($t:ty),*) => {$(impl Bounded for $t { const MIN_VALUE: $t = <$t>::MIN; const MAX_VALUE: $t = <$t>::MAX; })*};
}
bounded!(i16, i32, i64);

/// `floor(sqrt(a))` of a nonnegative `u64`, in 32-bit arithmetic when `a` fits, else by
/// [`intmath::sqrt_floor`] (multiplies only; exact).
#[inline]
fn isqrt_u64(a: u64) -> u64 {
    match u32::try_from(a) {
        Ok(small) => small.isqrt() as u64,
        Err(_) => intmath::sqrt_floor(a) as u64,
    }
}

/// `a / d` truncated toward zero, `None` if `d == 0`; an overflowing quotient
/// (`i64::MIN / -1`) saturates. In 32-bit arithmetic when both fit: a native divide on the
/// M4 and RV32IMAC, where 64-bit divides are software routines; there a wider numerator is
/// divided by [`intmath::quotient`] (multiplies only, exact; a quotient beyond `i32` comes
/// back as the saturated `i64` of its sign, as every word of 32 bits or less would
/// saturate it). 64-bit hosts divide natively.
#[inline]
fn div_i64(a: i64, d: i64) -> Option<i64> {
    if d == 0 {
        return None;
    }
    Some(match (i32::try_from(a), i32::try_from(d)) {
        (Ok(a32), Ok(d32)) => a32.checked_div(d32).map_or(-(a32 as i64), |q| q as i64),
        (Err(_), Ok(d32)) if cfg!(target_pointer_width = "32") => {
            // A saturated i32 quotient stays out of every narrower word's range, flagged.
            intmath::quotient(a, d32).map_or(0, |(q, saturated)| match (saturated, q < 0) {
                (false, _) => q as i64,
                (true, true) => i64::MIN,
                (true, false) => i64::MAX,
            })
        }
        _ => a.checked_div(d).unwrap_or(i64::MAX),
    })
}

/// `a / d` truncated toward zero, `None` if `d == 0`; an overflowing quotient saturates.
#[inline]
fn div_i128(a: i128, d: i128) -> Option<i128> {
    if d == 0 {
        return None;
    }
    Some(a.checked_div(d).unwrap_or(i128::MAX))
}

/// `floor(sqrt(a))` of a nonnegative `u128`.
#[inline]
fn isqrt_u128(a: u128) -> u128 {
    match u64::try_from(a) {
        Ok(small) => isqrt_u64(small) as u128,
        Err(_) => a.isqrt(),
    }
}

macro_rules! impl_fixed {
    ($fixed:ident, $leq:ident, $int:ty, $bits:expr, $name:expr,
     wide: $wide:ty, unsigned: $uwide:ty, max_frac: $max_frac:expr, div: $div:path, isqrt: $isqrt:path) => {
        impl<Frac: $leq + Send + Sync + 'static> Scalar for $fixed<Frac> {
            type Wide = $wide;
            type Exp = i32;
            const NAME: &'static str = $name;
            const ZERO: Self = $fixed::<Frac>::ZERO;
            const WIDE_ZERO: $wide = 0;
            const IS_FIXED: bool = true;

            #[inline]
            fn from_q62(bits: i64) -> Self {
                let frac = Self::FRAC_NBITS;
                // Round to nearest, ties up: `(bits + 2^(61 - frac)) >> (62 - frac)` without
                // overflowing (bits / 2^62 lies in [-2, 2)).
                let raw = if frac >= 62 {
                    (bits as $wide) << (frac - 62)
                } else {
                    (((bits >> (61 - frac)) + 1) >> 1) as $wide
                };
                Self::from_bits(saturate::<$wide, $int>(raw).0)
            }
            fn saturated(negative: bool) -> Self {
                if negative {
                    Self::MIN
                } else {
                    Self::MAX
                }
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                true
            }
            #[inline]
            fn neg(self) -> (Self, bool) {
                let (raw, sat) = match self.to_bits().checked_neg() {
                    Some(r) => (r, false),
                    None => (<$int>::MAX, true),
                };
                (Self::from_bits(raw), sat)
            }
            #[inline(always)]
            fn mul_wide(a: Self, b: Self) -> $wide {
                a.to_bits() as $wide * b.to_bits() as $wide
            }
            #[inline(always)]
            fn widen(a: Self) -> $wide {
                // Block mantissas in [1/2, 1) need an integer bit: a format without one does
                // not compile. The wide type holds every sum of the pipeline exactly only up
                // to `max_frac` fraction bits (decision 37).
                const { assert!(Frac::U32 < $bits, "a fixed format needs at least one integer bit") };
                const { assert!(Frac::U32 <= $max_frac, "too many fraction bits for this word's wide accumulator") };
                (a.to_bits() as $wide) << Self::FRAC_NBITS
            }
            #[inline(always)]
            fn wide_add(a: $wide, b: $wide) -> ($wide, bool) {
                match a.checked_add(b) {
                    Some(s) => (s, false),
                    None => (if a < 0 { <$wide>::MIN } else { <$wide>::MAX }, true),
                }
            }
            #[inline(always)]
            fn wide_neg(a: $wide) -> $wide {
                a.checked_neg().unwrap_or(<$wide>::MAX)
            }
            #[inline(always)]
            fn wide_shift(a: $wide, k: i32) -> ($wide, bool) {
                a.shift(k)
            }
            #[inline]
            fn wide_lead(a: $wide) -> Option<i32> {
                if a == 0 {
                    return None;
                }
                Some(a.significant_bits() as i32 - 1 - 2 * Self::FRAC_NBITS as i32)
            }
            #[inline]
            fn round(a: $wide, k: i32) -> (Self, bool) {
                let (raw, sat_shift) = a.shift(k.saturating_sub(Self::FRAC_NBITS as i32));
                let (bits, sat) = saturate::<$wide, $int>(raw);
                (Self::from_bits(bits), sat || sat_shift)
            }
            #[inline]
            fn normalise_wide<const N: usize>(w: [$wide; N]) -> Option<([Self; N], i32)> {
                // One leading-bit search on the OR of the magnitudes (`!x` for x < 0 has the
                // bits that differ from the sign), then one shift for all: the result has
                // Frac significant bits, so it fits the word.
                if w.iter().all(|x| *x == 0) {
                    return None;
                }
                let bits = w.iter().fold(0, |acc, x| acc | (*x ^ (*x >> (<$wide>::BITS - 1))) as $uwide);
                let significant = (<$uwide>::BITS - bits.leading_zeros()) as i32;
                let frac = Self::FRAC_NBITS as i32;
                let m = w.map(|x| {
                    let raw = if significant > frac { x >> (significant - frac) } else { x << (frac - significant) };
                    Self::from_bits(raw as $int)
                });
                Some((m, 2 * frac - significant))
            }
            #[inline]
            fn sqrt(a: $wide) -> (Self, bool) {
                if a <= 0 {
                    return (Self::ZERO, false);
                }
                let (bits, sat) = saturate::<$wide, $int>($isqrt(a as $uwide) as $wide);
                (Self::from_bits(bits), sat)
            }
            #[inline]
            fn div(a: $wide, b: Self) -> Option<(Self, bool)> {
                let q = $div(a, b.to_bits() as $wide)?;
                let (bits, sat) = saturate::<$wide, $int>(q);
                Some((Self::from_bits(bits), sat))
            }
            fn log2(m: Self) -> Self {
                let frac = Self::FRAC_NBITS;
                let half: $wide = 1 << (frac - 1);
                let mut y = m.to_bits() as $wide;
                // log2 m = log2(2m) - 1: the recurrence gives the bits of log2(2m) in [0, 1).
                let mut out: $wide = -(1 << frac);
                let mut bit = 1;
                while bit <= LOD_FRAC_BITS && bit <= frac {
                    let t = (y * y) >> frac;
                    if t >= half {
                        y = t;
                        out |= 1 << (frac - bit);
                    } else {
                        y = t << 1;
                    }
                    bit += 1;
                }
                Self::from_bits(saturate::<$wide, $int>(out).0)
            }
        }
    };
}

impl_fixed!(FixedI16, LeEqU16, i16, 16, "fixed16", wide: i64, unsigned: u64, max_frac: 15, div: div_i64, isqrt: isqrt_u64);
impl_fixed!(FixedI32, LeEqU32, i32, 32, "fixed32", wide: i64, unsigned: u64, max_frac: 29, div: div_i64, isqrt: isqrt_u64);
impl_fixed!(FixedI64, LeEqU64, i64, 64, "fixed64", wide: i128, unsigned: u128, max_frac: 61, div: div_i128, isqrt: isqrt_u128);

/// An `f32` that computes square roots, reciprocals and `log2` with micromath's fast
/// approximations (for MCUs; not bit-exact, sqrt within about 6 %, 1/x within 12.5 %).
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Default)]
pub struct F32Fast(pub f32);

macro_rules! impl_float {
    ($t:ty, $raw:ty, $name:expr, |$x:ident| $get:expr, |$v:ident| $make:expr,
     sqrt: $sqrt:expr, div: $div:expr, log2: $log2:expr, q62: $q62:expr,
     checked: $check:path, rerun: |$f:ident| $rerun:expr) => {
        impl Scalar for $t {
            type Wide = $raw;
            type Exp = Implicit;
            const NAME: &'static str = $name;
            const ZERO: Self = {
                let $v: $raw = 0.0;
                $make
            };
            const WIDE_ZERO: $raw = 0.0;
            const IS_FIXED: bool = false;

            #[inline]
            fn from_q62(bits: i64) -> Self {
                let $v: $raw = $q62(bits);
                $make
            }
            #[inline]
            fn saturated(negative: bool) -> Self {
                let $v = if negative { <$raw>::MIN } else { <$raw>::MAX };
                $make
            }
            #[inline]
            fn is_finite(self) -> bool {
                let $x = self;
                ($get).is_finite()
            }
            #[inline]
            fn neg(self) -> (Self, bool) {
                let $x = self;
                let $v = -($get);
                ($make, false)
            }
            #[inline]
            fn mul_wide(a: Self, b: Self) -> $raw {
                let lhs = {
                    let $x = a;
                    $get
                };
                let rhs = {
                    let $x = b;
                    $get
                };
                lhs * rhs
            }
            #[inline]
            fn widen(a: Self) -> $raw {
                let $x = a;
                $get
            }
            #[inline(always)]
            fn wide_add(a: $raw, b: $raw) -> ($raw, bool) {
                (a + b, false)
            }
            #[inline]
            fn wide_neg(a: $raw) -> $raw {
                -a
            }
            #[inline(always)]
            fn wide_shift(a: $raw, k: i32) -> ($raw, bool) {
                $check(a.times_pow2(k))
            }
            #[inline]
            fn wide_lead(a: $raw) -> Option<i32> {
                a.lead()
            }
            #[inline(always)]
            fn round(a: $raw, k: i32) -> (Self, bool) {
                let (w, sat) = $check(a.times_pow2(k));
                let $v = w;
                ($make, sat)
            }
            #[inline]
            fn sqrt(a: $raw) -> (Self, bool) {
                let $v: $raw = if a > 0.0 { $sqrt(a) } else { 0.0 };
                ($make, false)
            }
            #[inline]
            fn div(num: $raw, b: Self) -> Option<(Self, bool)> {
                let $x = b;
                let den = $get;
                if den == 0.0 {
                    return None;
                }
                let (q, sat) = $check($div(num, den));
                let $v = q;
                Some(($make, sat))
            }
            #[inline]
            fn log2(m: Self) -> Self {
                let $x = m;
                let arg = $get;
                let $v: $raw = if arg > 0.0 { $log2(arg) } else { 0.0 };
                $make
            }
            #[inline(never)]
            fn rerun_checked<E: Effects, V: Eigenvectors>($f: &Fragment<Self>) -> Option<Footprint<Self>> {
                $rerun
            }
        }
    };
}

/// A float result as it is, never flagged: the plain formats' operations.
#[inline(always)]
fn plain<F>(x: F) -> (F, bool) {
    (x, false)
}

/// A float result, or the largest finite value of its sign (NaN: 0) and `true` when it
/// is not finite: the operations of the checked formats ([`Checked`]).
#[inline]
fn finite_or_saturated<F: FloatBits>(x: F) -> (F, bool) {
    if x.finite() {
        (x, false)
    } else {
        (x.saturate(), true)
    }
}

/// What the float formats need of a float beyond its operators.
trait FloatBits: Copy {
    /// `self * 2^k`, exact unless it leaves the range: one multiply by a constant power of
    /// two where `2^k` is a normal number (a constant `k` folds), `scalbn` beyond.
    fn times_pow2(self, k: i32) -> Self;
    /// `(m, e)` with `self = m 2^e` and `|m|` in [1/2, 1) (`frexp`): from the bits for a
    /// normal number, by libm for zero, subnormals and non-finite values.
    fn split(self) -> (Self, i32);
    /// [`Scalar::wide_lead`]: `None` for zero and non-finite values.
    fn lead(self) -> Option<i32>;
    /// Whether the value is finite.
    fn finite(self) -> bool;
    /// The largest finite value of the sign of a non-finite one (NaN: 0).
    fn saturate(self) -> Self;
}

macro_rules! float_bits {
    ($t:ty, $bits:ty, $frac:expr, $exp_mask:expr, $bias:expr, $lo:expr, $hi:expr, $scalbn:path, $frexp:path) => {
        impl FloatBits for $t {
            #[inline(always)]
            fn times_pow2(self, k: i32) -> $t {
                // k = 0 multiplies by 1.0, which folds away where k is a constant.
                if ($lo..=$hi).contains(&k) {
                    self * <$t>::from_bits(((k + $bias) as $bits) << $frac)
                } else {
                    $scalbn(self, k)
                }
            }
            #[inline]
            fn split(self) -> ($t, i32) {
                let bits = self.to_bits();
                let field = ((bits >> $frac) & $exp_mask) as i32;
                if field == 0 || field == $exp_mask as i32 {
                    return $frexp(self);
                }
                // The significand with the exponent of [1/2, 1): biased exponent bias - 1.
                let m = (bits & !(($exp_mask as $bits) << $frac)) | ((($bias - 1) as $bits) << $frac);
                (<$t>::from_bits(m), field - ($bias - 1))
            }
            #[inline]
            fn lead(self) -> Option<i32> {
                if self == 0.0 || !self.is_finite() {
                    return None;
                }
                let (m, e) = self.split();
                Some(if m == -0.5 { e - 2 } else { e - 1 })
            }
            #[inline(always)]
            fn finite(self) -> bool {
                self.is_finite()
            }
            #[inline]
            fn saturate(self) -> $t {
                if self.is_nan() {
                    0.0
                } else if self < 0.0 {
                    <$t>::MIN
                } else {
                    <$t>::MAX
                }
            }
        }
    };
}
float_bits!(f32, u32, 23, 0xff, 127, -126, 127, libm::scalbnf, libm::frexpf);
float_bits!(f64, u64, 52, 0x7ff, 1023, -1022, 1023, libm::scalbn, libm::frexp);

fn q62_to_f64(bits: i64) -> f64 {
    bits as f64 * (1.0 / 4_611_686_018_427_387_904.0)
}
fn q62_to_f32(bits: i64) -> f32 {
    // Round to Q30 first: an i32 converts to f32 in one instruction on FPU-equipped MCUs.
    let q30 = ((bits >> 31) + 1) >> 1;
    q30 as i32 as f32 * (1.0 / 1_073_741_824.0)
}

/// `a / b` by micromath's fast reciprocal of b's significand in [1/2, 1) and an exact
/// power of two (the range micromath's 12.5 % is rated on; its bit trick overflows for
/// |b| >= 2^127). A non-finite b divides plainly.
fn fast_div(a: f32, b: f32) -> f32 {
    if !b.is_finite() {
        return a / b;
    }
    let (m, e) = b.split();
    (a * micromath::F32Ext::inv(m)).times_pow2(-e)
}

/// micromath's fast `log2` on the significand in [1/2, 1), plus the exponent from the bits
/// (micromath's approximation is kept to the range it was rated on).
fn fast_log2(x: f32) -> f32 {
    let (m, e) = x.split();
    micromath::F32Ext::log2(m) + e as f32
}

/// A float format with an overflow check in every rounding and quotient, as floats computed
/// before decision 37's plain path: what [`Scalar::rerun_checked`] recomputes an overflowed
/// fragment in. Internal to the pipeline.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Default)]
pub(crate) struct Checked<F>(pub(crate) F);

/// [`Scalar::rerun_checked`] of a plain float format: the fragment's values in `$checked`
/// (exactly), its footprint there, and that footprint's values back (exactly).
macro_rules! rerun_in {
    ($f:ident, $checked:ty) => {
        Some(crate::pipeline::footprint::<$checked, E, V>(&$f.map_values(Checked)).map_values(|c: $checked| c.0))
    };
}

impl_float!(f64, f64, "f64", |x| x, |v| v,
    sqrt: libm::sqrt, div: |a: f64, b: f64| a / b, log2: libm::log2,
    q62: q62_to_f64, checked: plain, rerun: |f| rerun_in!(f, Checked<f64>));
impl_float!(f32, f32, "f32", |x| x, |v| v,
    sqrt: libm::sqrtf, div: |a: f32, b: f32| a / b, log2: libm::log2f,
    q62: q62_to_f32, checked: plain, rerun: |f| rerun_in!(f, Checked<f32>));
impl_float!(F32Fast, f32, "f32fast", |x| x.0, |v| F32Fast(v),
    sqrt: micromath::F32Ext::sqrt, div: fast_div,
    log2: fast_log2, q62: q62_to_f32,
    checked: plain, rerun: |f| rerun_in!(f, Checked<F32Fast>));
impl_float!(Checked<f64>, f64, "f64", |x| x.0, |v| Checked(v),
    sqrt: libm::sqrt, div: |a: f64, b: f64| a / b, log2: libm::log2,
    q62: q62_to_f64, checked: finite_or_saturated, rerun: |_f| None);
impl_float!(Checked<f32>, f32, "f32", |x| x.0, |v| Checked(v),
    sqrt: libm::sqrtf, div: |a: f32, b: f32| a / b, log2: libm::log2f,
    q62: q62_to_f32, checked: finite_or_saturated, rerun: |_f| None);
impl_float!(Checked<F32Fast>, f32, "f32fast", |x| x.0 .0, |v| Checked(F32Fast(v)),
    sqrt: micromath::F32Ext::sqrt, div: fast_div,
    log2: fast_log2, q62: q62_to_f32,
    checked: finite_or_saturated, rerun: |_f| None);
