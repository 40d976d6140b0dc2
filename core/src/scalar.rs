//! The one small trait every format implements: mantissa arithmetic with an exact wide
//! accumulator. Block exponents, dot products and every stage are built on it in
//! [`crate::math`]; nothing else calls these methods.
//!
//! Fixed point (`FixedI16/32/64<Frac>`, at least one integer bit): the mantissa is the raw
//! two's-complement word with `Frac` fraction bits; the wide accumulator is an `i128` with
//! `2 * Frac` fraction bits, so a product of two mantissas is exact. Rounding: products are
//! exact, [`Scalar::round`] floors, [`Scalar::div`] truncates toward zero, [`Scalar::sqrt`]
//! floors; every overflow saturates and is reported. No float is used.
//!
//! Floats (`f32`, `f64`, [`F32Fast`]): the wide type is the float itself; `libm` gives
//! correctly rounded `sqrt` (bit-identical on host and targets); `F32Fast` uses micromath's
//! fast `sqrt`, reciprocal and `log2` instead.

use core::fmt::Debug;
use fixed::types::extra::{LeEqU16, LeEqU32, LeEqU64};
use fixed::{FixedI16, FixedI32, FixedI64};

/// Fraction bits of the level of detail computed by fixed formats (method.md step 10: at
/// least 4). The fraction comes from the bit-by-bit squaring recurrence of [`Scalar::log2`].
pub const LOD_FRAC_BITS: u32 = 8;

/// A number format the pipeline runs in.
pub trait Scalar: Copy + PartialEq + PartialOrd + Debug + Send + Sync + 'static {
    /// Exact products and their sums (fixed point); the float itself for floats.
    type Wide: Copy + PartialEq + PartialOrd + Debug;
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
    /// `a + b`, saturating; `true` when it saturated.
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
    /// `floor(sqrt(a))` in the format (0 for `a <= 0`), saturating; `true` when it saturated.
    fn sqrt(a: Self::Wide) -> (Self, bool);
    /// The wide `a` divided by `b`, truncated toward zero, saturating
    /// (`Some((q, saturated))`); `None` if `b == 0`.
    fn div(a: Self::Wide, b: Self) -> Option<(Self, bool)>;
    /// `log2(2 m)` for a mantissa `m` in [1/2, 1): the fraction of a logarithm, in [0, 1).
    /// Fixed point keeps [`LOD_FRAC_BITS`] bits, floored, by the squaring recurrence
    /// (`t = m^2`; bit 1 and `m = t` if `t >= 1/2`, else bit 0 and `m = 2t`); floats compute it.
    fn log2(m: Self) -> Self;
    /// Called by [`crate::pipeline::trace`] as each stage of method.md section 2 begins, so
    /// that an instrumented format can attribute its operations (the host's op counter).
    /// A no-op for every real format.
    #[inline(always)]
    fn stage(_name: &'static str) {}
}

macro_rules! impl_fixed {
    ($fixed:ident, $leq:ident, $int:ty, $bits:expr, $name:expr) => {
        impl<Frac: $leq + Send + Sync + 'static> Scalar for $fixed<Frac> {
            type Wide = i128;
            const NAME: &'static str = $name;
            const ZERO: Self = $fixed::<Frac>::ZERO;
            const WIDE_ZERO: i128 = 0;
            const IS_FIXED: bool = true;

            fn from_q62(bits: i64) -> Self {
                let frac = Self::FRAC_NBITS;
                let wide = bits as i128;
                let raw = if frac >= 62 { wide << (frac - 62) } else { (wide + (1i128 << (61 - frac))) >> (62 - frac) };
                Self::from_bits(saturate::<$int>(raw).0)
            }
            fn saturated(negative: bool) -> Self {
                if negative {
                    Self::MIN
                } else {
                    Self::MAX
                }
            }
            fn is_finite(self) -> bool {
                true
            }
            fn neg(self) -> (Self, bool) {
                let (raw, sat) = match self.to_bits().checked_neg() {
                    Some(r) => (r, false),
                    None => (<$int>::MAX, true),
                };
                (Self::from_bits(raw), sat)
            }
            fn mul_wide(a: Self, b: Self) -> i128 {
                a.to_bits() as i128 * b.to_bits() as i128
            }
            fn widen(a: Self) -> i128 {
                // Block mantissas in [1/2, 1) need an integer bit: a format without one
                // does not compile.
                const { assert!(Frac::U32 < $bits, "a fixed format needs at least one integer bit") };
                (a.to_bits() as i128) << Self::FRAC_NBITS
            }
            fn wide_add(a: i128, b: i128) -> (i128, bool) {
                match a.checked_add(b) {
                    Some(s) => (s, false),
                    None => (if a < 0 { i128::MIN } else { i128::MAX }, true),
                }
            }
            fn wide_neg(a: i128) -> i128 {
                a.checked_neg().unwrap_or(i128::MAX)
            }
            fn wide_shift(a: i128, k: i32) -> (i128, bool) {
                shift_i128(a, k)
            }
            fn wide_lead(a: i128) -> Option<i32> {
                if a == 0 {
                    return None;
                }
                // The bits below the sign that differ from it: `!a` is `-a - 1` for a < 0.
                let significant = if a < 0 { !a } else { a } as u128;
                let bits = (u128::BITS - significant.leading_zeros()) as i32;
                Some(bits - 1 - 2 * Self::FRAC_NBITS as i32)
            }
            fn round(a: i128, k: i32) -> (Self, bool) {
                let (raw, sat_shift) = shift_i128(a, k.saturating_sub(Self::FRAC_NBITS as i32));
                let (bits, sat) = saturate::<$int>(raw);
                (Self::from_bits(bits), sat || sat_shift)
            }
            fn sqrt(a: i128) -> (Self, bool) {
                if a <= 0 {
                    return (Self::ZERO, false);
                }
                let (bits, sat) = saturate::<$int>((a as u128).isqrt() as i128);
                (Self::from_bits(bits), sat)
            }
            fn div(a: i128, b: Self) -> Option<(Self, bool)> {
                let q = a.checked_div(b.to_bits() as i128)?;
                let (bits, sat) = saturate::<$int>(q);
                Some((Self::from_bits(bits), sat))
            }
            fn log2(m: Self) -> Self {
                let frac = Self::FRAC_NBITS;
                let half = 1i128 << (frac - 1);
                let mut y = m.to_bits() as i128;
                let mut out: i128 = 0;
                let mut bit = 1;
                while bit <= LOD_FRAC_BITS && bit <= frac {
                    let t = (y * y) >> frac;
                    if t >= half {
                        y = t;
                        out |= 1i128 << (frac - bit);
                    } else {
                        y = t << 1;
                    }
                    bit += 1;
                }
                Self::from_bits(saturate::<$int>(out).0)
            }
        }
    };
}

/// Saturates an `i128` to the raw integer type `T`; `true` when it saturated.
fn saturate<T: TryFrom<i128> + Bounded>(raw: i128) -> (T, bool) {
    match T::try_from(raw) {
        Ok(v) => (v, false),
        Err(_) => (if raw < 0 { T::MIN_VALUE } else { T::MAX_VALUE }, true),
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

/// `a * 2^k` on an `i128`: arithmetic (floor) shift right for `k < 0`, checked shift left.
fn shift_i128(a: i128, k: i32) -> (i128, bool) {
    if k >= 0 {
        let k = k as u32;
        if a == 0 {
            return (0, false);
        }
        if k < 127 {
            let shifted = a << k;
            if shifted >> k == a {
                return (shifted, false);
            }
        }
        (if a < 0 { i128::MIN } else { i128::MAX }, true)
    } else {
        let k = k.unsigned_abs().min(127);
        (a >> k, false)
    }
}

impl_fixed!(FixedI16, LeEqU16, i16, 16, "fixed16");
impl_fixed!(FixedI32, LeEqU32, i32, 32, "fixed32");
impl_fixed!(FixedI64, LeEqU64, i64, 64, "fixed64");

/// An `f32` that computes square roots, reciprocals and `log2` with micromath's fast
/// approximations (for MCUs; not bit-exact, sqrt within about 6 %, 1/x within 12.5 %).
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Default)]
pub struct F32Fast(pub f32);

macro_rules! impl_float {
    ($t:ty, $raw:ty, $name:expr, |$x:ident| $get:expr, |$v:ident| $make:expr,
     sqrt: $sqrt:expr, div: $div:expr, log2: $log2:expr, scalbn: $scalbn:path,
     frexp: $frexp:path, q62: $q62:expr) => {
        impl Scalar for $t {
            type Wide = $raw;
            const NAME: &'static str = $name;
            const ZERO: Self = {
                let $v: $raw = 0.0;
                $make
            };
            const WIDE_ZERO: $raw = 0.0;
            const IS_FIXED: bool = false;

            fn from_q62(bits: i64) -> Self {
                let $v: $raw = $q62(bits);
                $make
            }
            fn saturated(negative: bool) -> Self {
                let $v = if negative { <$raw>::MIN } else { <$raw>::MAX };
                $make
            }
            fn is_finite(self) -> bool {
                let $x = self;
                ($get).is_finite()
            }
            fn neg(self) -> (Self, bool) {
                let $x = self;
                let $v = -($get);
                ($make, false)
            }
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
            fn widen(a: Self) -> $raw {
                let $x = a;
                $get
            }
            fn wide_add(a: $raw, b: $raw) -> ($raw, bool) {
                finite_or_saturated(a + b)
            }
            fn wide_neg(a: $raw) -> $raw {
                -a
            }
            fn wide_shift(a: $raw, k: i32) -> ($raw, bool) {
                finite_or_saturated($scalbn(a, k))
            }
            fn wide_lead(a: $raw) -> Option<i32> {
                if a == 0.0 || !a.is_finite() {
                    None
                } else {
                    let (m, e) = $frexp(a);
                    Some(if m == -0.5 { e - 2 } else { e - 1 })
                }
            }
            fn round(a: $raw, k: i32) -> (Self, bool) {
                let (w, sat) = finite_or_saturated($scalbn(a, k));
                let $v = w;
                ($make, sat)
            }
            fn sqrt(a: $raw) -> (Self, bool) {
                let $v: $raw = if a > 0.0 { $sqrt(a) } else { 0.0 };
                ($make, false)
            }
            fn div(num: $raw, b: Self) -> Option<(Self, bool)> {
                let $x = b;
                let den = $get;
                if den == 0.0 {
                    return None;
                }
                let (q, sat) = finite_or_saturated($div(num, den));
                let $v = q;
                Some(($make, sat))
            }
            fn log2(m: Self) -> Self {
                let $x = m;
                let arg = $get;
                let $v: $raw = $log2(arg) + 1.0;
                $make
            }
        }
    };
}

/// A float result, or the largest finite value of its sign and `true` when it overflowed.
fn finite_or_saturated<F: FloatBits>(x: F) -> (F, bool) {
    if x.finite() {
        (x, false)
    } else {
        (x.saturate(), true)
    }
}

/// What [`finite_or_saturated`] needs of a float.
trait FloatBits: Copy {
    fn finite(self) -> bool;
    fn saturate(self) -> Self;
}
impl FloatBits for f32 {
    fn finite(self) -> bool {
        self.is_finite()
    }
    fn saturate(self) -> f32 {
        if self.is_nan() {
            0.0
        } else if self < 0.0 {
            f32::MIN
        } else {
            f32::MAX
        }
    }
}
impl FloatBits for f64 {
    fn finite(self) -> bool {
        self.is_finite()
    }
    fn saturate(self) -> f64 {
        if self.is_nan() {
            0.0
        } else if self < 0.0 {
            f64::MIN
        } else {
            f64::MAX
        }
    }
}

fn q62_to_f64(bits: i64) -> f64 {
    bits as f64 * (1.0 / 4_611_686_018_427_387_904.0)
}
fn q62_to_f32(bits: i64) -> f32 {
    // Round to Q30 first: an i32 converts to f32 in one instruction on FPU-equipped MCUs.
    let q30 = ((bits >> 31) + 1) >> 1;
    q30 as i32 as f32 * (1.0 / 1_073_741_824.0)
}

impl_float!(f64, f64, "f64", |x| x, |v| v,
    sqrt: libm::sqrt, div: |a: f64, b: f64| a / b, log2: libm::log2,
    scalbn: libm::scalbn, frexp: libm::frexp, q62: q62_to_f64);
impl_float!(f32, f32, "f32", |x| x, |v| v,
    sqrt: libm::sqrtf, div: |a: f32, b: f32| a / b, log2: libm::log2f,
    scalbn: libm::scalbnf, frexp: libm::frexpf, q62: q62_to_f32);
impl_float!(F32Fast, f32, "f32fast", |x| x.0, |v| F32Fast(v),
    sqrt: micromath::F32Ext::sqrt, div: |a: f32, b: f32| a * micromath::F32Ext::inv(b),
    log2: micromath::F32Ext::log2, scalbn: libm::scalbnf, frexp: libm::frexpf, q62: q62_to_f32);
