//! The one small trait the mixed pipeline computes through: words, their exact products in
//! the next native width, and the few operations a stage needs. Fixed point: `i16`, `i32`
//! and `i64` words with `i32`, `i64` and `i128` accumulators (no `i128` for any word of 32
//! bits or less); the binary point of each value is fixed by its site ([`super`]), so every
//! shift below is a constant once inlined. Floats: every representation change is the
//! identity and every operation the plain float operation.

use crate::table::TableConstants;
use core::fmt::Debug;
use core::marker::PhantomData;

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
    /// `self - other`, saturating (`-other` would not fit for `other = i32::MIN`).
    #[inline(always)]
    fn minus(self, other: Self) -> Self {
        Self::new(self.get().saturating_sub(other.get()))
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

/// An `f32` that computes square roots, reciprocals and `log2` with micromath's fast
/// approximations (for MCUs; not bit-exact, sqrt within about 6 %, 1/x within 12.5 %).
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Default)]
pub struct F32Fast(pub f32);

/// A number format of the mixed pipeline.
pub trait Num: Copy + PartialEq + PartialOrd + Debug + Send + Sync + 'static {
    /// Products and sums: the next native width (fixed), the float itself (floats).
    type Acc: Copy + PartialEq + PartialOrd + Debug;
    /// How a block keeps its exponent: `i32` (fixed), nothing (floats).
    type Exp: Exponent;
    /// A divisor prepared for several quotients (one reciprocal per shared divisor).
    type Divisor: Copy;
    /// Name on the command line.
    const NAME: &'static str;
    /// Word bits (fixed), 0 (floats: no binary point).
    const BITS: i32;
    /// Zero.
    const ZERO: Self;
    /// Zero of the accumulator.
    const ACC_ZERO: Self::Acc;

    /// The exact product (floats: rounded).
    fn mul(a: Self, b: Self) -> Self::Acc;
    /// `a` as an accumulator of the same binary point.
    fn widen(a: Self) -> Self::Acc;
    /// `a + b` (fixed: wrapping, the sites' ranges keep it exact).
    fn add(a: Self::Acc, b: Self::Acc) -> Self::Acc;
    /// `-a` (fixed: wrapping).
    fn neg(a: Self::Acc) -> Self::Acc;
    /// `|a|` (fixed: wrapping).
    fn abs(a: Self::Acc) -> Self::Acc;
    /// The binary point moved: `floor(a * 2^k)` (fixed; `k > 0` exact where the site's range
    /// leaves room), the identity (floats).
    fn requant(a: Self::Acc, k: i32) -> Self::Acc;
    /// The value times `2^k`: a shift (fixed; floor for `k < 0`), a multiply (floats).
    fn times_pow2(a: Self::Acc, k: i32) -> Self::Acc;
    /// `floor(a 2^-k)` (fixed: an arithmetic shift, at most the width), `a 2^-k` (floats).
    fn shr(a: Self::Acc, k: u32) -> Self::Acc;
    /// The accumulator as a word (fixed: its low bits, the site's range keeps it exact).
    fn narrow(a: Self::Acc) -> Self;
    /// Accumulators at binary point `frac` normalised together: `None` if all are zero,
    /// else mantissas `m` at the mantissa point and `k` with `m * 2^(k - M) = floor(a *
    /// 2^-frac)` to the mantissa's last bit, the largest `|m|` in [1/2, 1) (or `m = -1`).
    /// Floats: the values and 0.
    fn normalise<const N: usize>(a: [Self::Acc; N], frac: i32) -> Option<([Self; N], i32)>;
    /// `floor(log2 |a|)` of a nonzero accumulator as an integer (fixed; the bits that differ
    /// from the sign), of its value (floats).
    fn lead(a: Self::Acc) -> i32;
    /// `floor(sqrt(a))` (0 for `a <= 0`), the range keeping it inside the word; floats: the
    /// rounded root (every caller's radicand is a sum of squares, never negative; a NaN
    /// stays NaN).
    fn sqrt(a: Self::Acc) -> Self;
    /// `d` prepared as a divisor, `None` for zero.
    fn divisor(d: Self) -> Option<Self::Divisor>;
    /// `trunc(n / d)` (floats: the rounded quotient), the range keeping it inside the word.
    fn quotient(n: Self::Acc, d: &Self::Divisor) -> Self;
    /// A constant `bits / 2^62` at binary point `frac`, rounded to nearest (ties up).
    fn constant(bits: i64, frac: i32) -> Self;
    /// The eigenvector table of `T` entries at the mantissa point, each constant as
    /// [`Num::constant`] gives it, converted at compile time.
    fn table<const T: usize>() -> &'static TableIn<Self, T>;
    /// A small integer at binary point `frac` (exact where it fits).
    fn int(i: i32, frac: i32) -> Self;
    /// Whether the value is finite (always, in fixed point).
    fn is_finite(self) -> bool;
    /// `log2 m` in [-1, 0) for a mantissa `m` in [1/2, 1) at binary point `frac`: fixed
    /// point by the chord of a 64-segment table (at most 4.4e-5 below the value), floored
    /// to `bits` fraction bits; floats compute it (f32: four series terms).
    fn log2_mantissa(m: Self, bits: u32, frac: i32) -> Self;
    /// The largest value of the sign of `negative`.
    fn saturated(negative: bool) -> Self;
}

/// The mantissa binary point of `F`: word bits minus 2 (a sign and one spare integer bit).
pub const fn mantissa_frac(bits: i32) -> i32 {
    bits - 2
}

/// Index bits of the level of detail's log2 table: 64 segments of [1, 2).
const LOG2_INDEX_BITS: u32 = 6;
/// Segments of [`LOG2_Q30`].
const LOG2_SEGMENTS: usize = 1 << LOG2_INDEX_BITS;

/// `log2(1 + j/64)` in Q30, j = 0..=64, rounded to nearest; the chord between neighbours
/// errs by at most `(1/64)^2 / (8 ln 2)` = 4.4e-5 (below the value: log2 is concave).
/// Computed at compile time by the squaring recurrence to 40 bits.
const LOG2_Q30: [i32; LOG2_SEGMENTS + 1] = {
    let mut table = [0; LOG2_SEGMENTS + 1];
    let mut j = 0;
    while j <= LOG2_SEGMENTS {
        // y = 1 + j/64 in Q62; each squaring doubles log2 y, a carry past 2 is one bit.
        let mut y = (1i128 << 62) + ((j as i128) << (62 - LOG2_INDEX_BITS));
        let mut q40 = 0i64;
        if j == LOG2_SEGMENTS {
            q40 = 1 << 40;
        } else {
            let mut bit = 0;
            while bit < 40 {
                y = (y * y) >> 62;
                q40 <<= 1;
                if y >= 2 << 62 {
                    y >>= 1;
                    q40 |= 1;
                }
                bit += 1;
            }
        }
        table[j] = ((q40 + (1 << 9)) >> 10) as i32;
        j += 1;
    }
    table
};

/// The constants of [`TableConstants`] in one format.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableIn<F, const T: usize> {
    /// sin(theta_j).
    pub sin: [F; T],
    /// cos(theta_j).
    pub cos: [F; T],
    /// sin(2 g_k).
    pub split_sin: [F; T],
    /// cos(2 g_k).
    pub split_cos: [F; T],
}

impl<const T: usize> TableIn<f64, T> {
    /// f64's table, the constant behind `<f64 as Num>::table` (for a format that wraps f64
    /// and must build its own in a constant, where no trait method runs).
    pub const F64: Self = Tables::<f64, T>::VALUES;
}

/// Where each format's [`TableIn`] is computed (one associated constant per format).
struct Tables<F, const T: usize>(PhantomData<F>);

/// [`Tables`]' constant for one format, from its const conversion of a Q62 constant.
macro_rules! tables {
    ($t:ty, $convert:path) => {
        impl<const T: usize> Tables<$t, T> {
            const VALUES: TableIn<$t, T> = {
                let q = TableConstants::<T>::VALUES;
                let frac = mantissa_frac(<$t as Num>::BITS);
                let zero = <$t as Num>::ZERO;
                let mut t = TableIn { sin: [zero; T], cos: [zero; T], split_sin: [zero; T], split_cos: [zero; T] };
                let mut j = 0;
                while j < T {
                    t.sin[j] = $convert(q.sin[j], frac);
                    t.cos[j] = $convert(q.cos[j], frac);
                    t.split_sin[j] = $convert(q.split_sin[j], frac);
                    t.split_cos[j] = $convert(q.split_cos[j], frac);
                    j += 1;
                }
                t
            };
        }
    };
}

/// `floor(sqrt(a))` of a `u64` below 2^63 (every caller's radicand is a positive
/// accumulator of at most 64 bits): on x86-64 the hardware double root, one step from the
/// floor (its error is below 2^-20), corrected by one comparison each way; below 2^63 the
/// conversions are the signed ones, one instruction each.
#[cfg(target_arch = "x86_64")]
#[inline]
fn sqrt_u64(a: u64) -> u64 {
    let r = libm::sqrt(a as i64 as f64) as i64 as u64; // below 2^31.5
    if r * r > a {
        r - 1
    } else if (r + 1) * (r + 1) <= a {
        r + 1
    } else {
        r
    }
}

/// `floor(sqrt(a))` of a `u64`, in 32-bit arithmetic when it fits, else multiply-only.
#[cfg(not(target_arch = "x86_64"))]
#[inline]
fn sqrt_u64(a: u64) -> u64 {
    match u32::try_from(a) {
        Ok(small) => small.isqrt() as u64,
        Err(_) => crate::intmath::sqrt_floor(a) as u64,
    }
}

/// The divisor of the 32-bit format: a reciprocal where 64-bit division is a software
/// routine (32-bit targets), the word itself where it is one instruction.
#[cfg(target_pointer_width = "32")]
type Divisor32 = crate::intmath::Reciprocal;
#[cfg(not(target_pointer_width = "32"))]
type Divisor32 = i64;

#[cfg(target_pointer_width = "32")]
#[inline]
fn divisor32(d: i32) -> Option<Divisor32> {
    crate::intmath::Reciprocal::new(d)
}
#[cfg(not(target_pointer_width = "32"))]
#[inline]
fn divisor32(d: i32) -> Option<Divisor32> {
    (d != 0).then_some(d as i64)
}

#[cfg(target_pointer_width = "32")]
#[inline]
fn quotient32(n: i64, d: &Divisor32) -> i32 {
    d.quotient(n).0
}
#[cfg(not(target_pointer_width = "32"))]
#[inline]
fn quotient32(n: i64, d: &Divisor32) -> i32 {
    n.checked_div(*d).unwrap_or(0) as i32
}

macro_rules! impl_fixed {
    ($word:ty, $acc:ty, $uacc:ty, $name:expr, $q62:ident, divisor: $div:ty, |$d:ident| $make:expr,
     |$n:ident, $q:ident| $quot:expr, sqrt: |$s:ident| $sqrt:expr) => {
        impl Num for $word {
            type Acc = $acc;
            type Exp = i32;
            type Divisor = $div;
            const NAME: &'static str = $name;
            const BITS: i32 = <$word>::BITS as i32;
            const ZERO: Self = 0;
            const ACC_ZERO: $acc = 0;

            #[inline(always)]
            fn mul(a: Self, b: Self) -> $acc {
                a as $acc * b as $acc
            }
            #[inline(always)]
            fn widen(a: Self) -> $acc {
                a as $acc
            }
            #[inline(always)]
            fn add(a: $acc, b: $acc) -> $acc {
                a.wrapping_add(b)
            }
            #[inline(always)]
            fn neg(a: $acc) -> $acc {
                a.wrapping_neg()
            }
            #[inline(always)]
            fn abs(a: $acc) -> $acc {
                a.wrapping_abs()
            }
            #[inline(always)]
            fn requant(a: $acc, k: i32) -> $acc {
                Self::times_pow2(a, k)
            }
            #[inline(always)]
            fn times_pow2(a: $acc, k: i32) -> $acc {
                const TOP: u32 = <$acc>::BITS - 1;
                if k >= 0 {
                    a << (k as u32).min(TOP)
                } else {
                    a >> k.unsigned_abs().min(TOP)
                }
            }
            #[inline(always)]
            fn shr(a: $acc, k: u32) -> $acc {
                a >> k.min(<$acc>::BITS - 1)
            }
            #[inline(always)]
            fn narrow(a: $acc) -> Self {
                a as $word
            }
            #[inline]
            fn normalise<const N: usize>(a: [$acc; N], frac: i32) -> Option<([Self; N], i32)> {
                // One leading-bit search on the OR of the magnitudes (`!x` for x < 0 holds
                // the bits that differ from the sign); each value shifted left until that
                // bit is the one below the sign (exact: the bits shifted out copy the sign),
                // then right by a constant to the mantissa's bit M - 1 (the floor).
                const TOP: u32 = <$acc>::BITS - 1;
                let bits = a.iter().fold(0, |acc, x| acc | (*x ^ (*x >> TOP)) as $uacc);
                // No significant bit: every value is 0 or -1 (then m = -1 below), the rare
                // case that needs a second look.
                if bits == 0 && a.iter().all(|x| *x == 0) {
                    return None;
                }
                let zeros = bits.leading_zeros(); // at least 1: the sign bit
                let to_mantissa = <$acc>::BITS - <$word>::BITS + 1;
                // A loop, not `a.map`: LLVM kept the map's closure out of line at some sites.
                let mut m = [0; N];
                for (out, x) in m.iter_mut().zip(a) {
                    *out = ((x << (zeros - 1)) >> to_mantissa) as $word;
                }
                Some((m, (<$acc>::BITS - zeros) as i32 - frac))
            }
            #[inline(always)]
            fn lead(a: $acc) -> i32 {
                let significant = (a ^ (a >> (<$acc>::BITS - 1))) as $uacc;
                (<$uacc>::BITS - significant.leading_zeros()) as i32 - 1
            }
            #[inline]
            fn sqrt(a: $acc) -> Self {
                if a <= 0 {
                    return 0;
                }
                let $s = a as $uacc;
                ($sqrt) as $word
            }
            #[inline(always)]
            fn divisor(d: Self) -> Option<$div> {
                let $d = d;
                $make
            }
            #[inline(always)]
            fn quotient(n: $acc, d: &$div) -> Self {
                let ($n, $q) = (n, d);
                $quot
            }
            #[inline]
            fn constant(bits: i64, frac: i32) -> Self {
                $q62(bits, frac)
            }
            #[inline(always)]
            fn table<const T: usize>() -> &'static TableIn<Self, T> {
                &Tables::<Self, T>::VALUES
            }
            #[inline(always)]
            fn int(i: i32, frac: i32) -> Self {
                ((i as $acc) << frac) as $word
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                true
            }
            #[inline]
            fn log2_mantissa(m: Self, bits: u32, frac: i32) -> Self {
                // log2 m = log2(1 + t) - 1 with t = 2m - 1 in [0, 1) @M: the table entry of
                // t's top LOG2_INDEX_BITS bits and the chord to the next, @(frac + 8) (the
                // sum fits the accumulator in every format), floored to `bits`.
                let mf = mantissa_frac(<Self as Num>::BITS);
                let q = frac + 8;
                let low = mf - LOG2_INDEX_BITS as i32; // bits of t below the index
                let t = ((m as $acc) << 1) - (1 << mf);
                let i = ((t >> low) as usize).min(LOG2_SEGMENTS - 1);
                let at = |j: usize| Self::times_pow2(LOG2_Q30.get(j).copied().unwrap_or(1 << 30) as $acc, q - 30);
                let (y0, y1) = (at(i), at(i + 1));
                let chord = ((y1 - y0) * (t & ((1 << low) - 1))) >> low;
                let log2 = y0 + chord - (1 << q);
                ((log2 >> (q - bits as i32)) << (frac - bits as i32)) as $word
            }
            #[inline]
            fn saturated(negative: bool) -> Self {
                if negative {
                    <$word>::MIN
                } else {
                    <$word>::MAX
                }
            }
        }

        /// A Q62 constant at binary point `frac`, rounded to nearest, ties up:
        /// `(bits + 2^(61 - frac)) >> (62 - frac)`.
        const fn $q62(bits: i64, frac: i32) -> $word {
            let raw =
                if frac >= 62 { (bits as $acc) << (frac - 62) } else { (((bits >> (61 - frac)) + 1) >> 1) as $acc };
            raw as $word
        }
        tables!($word, $q62);
    };
}

impl_fixed!(i16, i32, u32, "fx16", q62_i16, divisor: i32, |d| (d != 0).then_some(d as i32),
    |n, d| n.checked_div(*d).unwrap_or(0) as i16, sqrt: |a| sqrt_u64(a as u64));
impl_fixed!(i32, i64, u64, "fx32", q62_i32, divisor: Divisor32, |d| divisor32(d),
    |n, d| quotient32(n, d), sqrt: |a| sqrt_u64(a));
impl_fixed!(i64, i128, u128, "fx64", q62_i64, divisor: i128, |d| (d != 0).then_some(d as i128),
    |n, d| n.checked_div(*d).unwrap_or(0) as i64, sqrt: |a| a.isqrt());

macro_rules! impl_float {
    ($t:ty, $raw:ty, $name:expr, |$x:ident| $get:expr, |$v:ident| $make:expr,
     sqrt: $sqrt:expr, div: $div:expr, log2: $log2:expr, pow2: $pow2:path, ilogb: $ilogb:path,
     q62: $q62:path) => {
        impl Num for $t {
            type Acc = $raw;
            type Exp = Implicit;
            type Divisor = $raw;
            const NAME: &'static str = $name;
            const BITS: i32 = 0;
            const ZERO: Self = {
                let $v: $raw = 0.0;
                $make
            };
            const ACC_ZERO: $raw = 0.0;

            #[inline(always)]
            fn mul(a: Self, b: Self) -> $raw {
                let (l, r) = (
                    {
                        let $x = a;
                        $get
                    },
                    {
                        let $x = b;
                        $get
                    },
                );
                l * r
            }
            #[inline(always)]
            fn widen(a: Self) -> $raw {
                let $x = a;
                $get
            }
            #[inline(always)]
            fn add(a: $raw, b: $raw) -> $raw {
                a + b
            }
            #[inline(always)]
            fn neg(a: $raw) -> $raw {
                -a
            }
            #[inline(always)]
            fn abs(a: $raw) -> $raw {
                a.abs()
            }
            #[inline(always)]
            fn requant(a: $raw, _: i32) -> $raw {
                a
            }
            #[inline(always)]
            fn times_pow2(a: $raw, k: i32) -> $raw {
                $pow2(a, k)
            }
            #[inline(always)]
            fn shr(a: $raw, k: u32) -> $raw {
                $pow2(a, -(k.min(1024) as i32))
            }
            #[inline(always)]
            fn narrow(a: $raw) -> Self {
                let $v = a;
                $make
            }
            #[inline(always)]
            fn normalise<const N: usize>(a: [$raw; N], _: i32) -> Option<([Self; N], i32)> {
                Some((a.map(|$v| $make), 0))
            }
            #[inline(always)]
            fn lead(a: $raw) -> i32 {
                $ilogb(a)
            }
            #[inline(always)]
            fn sqrt(a: $raw) -> Self {
                let $v: $raw = $sqrt(a);
                $make
            }
            #[inline(always)]
            fn divisor(d: Self) -> Option<$raw> {
                let $x = d;
                let value: $raw = $get;
                (value != 0.0).then_some(value)
            }
            #[inline(always)]
            fn quotient(n: $raw, d: &$raw) -> Self {
                let $v: $raw = $div(n, *d);
                $make
            }
            #[inline(always)]
            fn constant(bits: i64, frac: i32) -> Self {
                $q62(bits, frac)
            }
            #[inline(always)]
            fn table<const T: usize>() -> &'static TableIn<Self, T> {
                &Tables::<Self, T>::VALUES
            }
            #[inline(always)]
            fn int(i: i32, _: i32) -> Self {
                let $v = i as $raw;
                $make
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                let $x = self;
                ($get).is_finite()
            }
            #[inline(always)]
            fn log2_mantissa(m: Self, _: u32, _: i32) -> Self {
                let $x = m;
                let $v: $raw = $log2($get);
                $make
            }
            #[inline]
            fn saturated(negative: bool) -> Self {
                let $v = if negative { <$raw>::MIN } else { <$raw>::MAX };
                $make
            }
        }
        tables!($t, $q62);
    };
}

/// A Q62 constant as f64.
#[inline(always)]
const fn q62_f64(bits: i64, _: i32) -> f64 {
    bits as f64 * (1.0 / 4_611_686_018_427_387_904.0)
}

/// A Q62 constant as f32, through Q30 (an i32 converts to f32 in one instruction on
/// FPU-equipped MCUs, where an i64 or f64 conversion is a software routine).
#[inline(always)]
const fn q62_f32(bits: i64, _: i32) -> f32 {
    let q30 = ((bits >> 31) + 1) >> 1;
    q30 as i32 as f32 * (1.0 / 1_073_741_824.0)
}

/// [`q62_f32`] for [`F32Fast`].
#[inline(always)]
const fn q62_f32fast(bits: i64, frac: i32) -> F32Fast {
    F32Fast(q62_f32(bits, frac))
}

/// `x * 2^k` for a small `k` (the pipeline's factors of 2, 1/2 and its exponent-free
/// constants): one multiply by a power of two built from its bits (folds for a constant k).
#[inline(always)]
fn pow2_f32(x: f32, k: i32) -> f32 {
    x * f32::from_bits(((k.clamp(-126, 127) + 127) as u32) << 23)
}
#[inline(always)]
fn pow2_f64(x: f64, k: i32) -> f64 {
    x * f64::from_bits(((k.clamp(-1022, 1023) + 1023) as u64) << 52)
}

/// `log2 x` of an f32: for a positive normal x, its exponent field k and mantissa m in
/// [sqrt(1/2), sqrt 2) (x = m 2^k), `k + 2/ln 2 (s + s^3/3 + s^5/5 + s^7/7)` with
/// `s = (m - 1)/(m + 1)`, |s| <= 0.172: the series' remainder is below 5e-8 (libm's
/// `log2f`, for every other x, costs twice the instructions).
#[inline(always)]
fn log2_f32(x: f32) -> f32 {
    let bits = x.to_bits();
    let biased = (bits >> 23) as i32; // sign bit included: negative x is not "normal" here
    if biased == 0 || biased >= 0xff {
        return libm::log2f(x);
    }
    // Mantissa bits with exponent 0 or -1, whichever puts m in [sqrt(1/2), sqrt 2).
    let frac = bits & 0x007f_ffff;
    let high = (frac >= 0x0035_04f3) as i32; // 1.4142135 = 0x3fb504f3
    let m = f32::from_bits(frac | ((127 - high as u32) << 23));
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    const C: f32 = 2.0 * core::f32::consts::LOG2_E;
    let series = s * (C + s2 * (C / 3.0 + s2 * (C / 5.0 + s2 * (C / 7.0))));
    (biased - 127 + high) as f32 + series
}

/// `floor(log2 |x|)` of a float from its biased exponent field `biased` (all ones, `ones`,
/// for infinities and NaN; bias `bias`): the field less the bias when it is a normal number
/// (one shift), `libm` (libm's `ilogb`) for zero, subnormals, infinities and NaN.
#[inline(always)]
fn ilogb(biased: i32, ones: i32, bias: i32, libm: impl FnOnce() -> i32) -> i32 {
    if biased == 0 || biased == ones {
        libm()
    } else {
        biased - bias
    }
}
#[inline(always)]
fn ilogb_f32(x: f32) -> i32 {
    ilogb(((x.to_bits() >> 23) & 0xff) as i32, 0xff, 127, || libm::ilogbf(x))
}
#[inline(always)]
fn ilogb_f64(x: f64) -> i32 {
    ilogb(((x.to_bits() >> 52) & 0x7ff) as i32, 0x7ff, 1023, || libm::ilogb(x))
}

/// f32fast's root: micromath's bit-trick root, whose root of zero is not zero (2^-63), 0
/// for zero and below.
#[inline(always)]
fn fast_sqrt_f32(a: f32) -> f32 {
    if a > 0.0 {
        micromath::F32Ext::sqrt(a)
    } else {
        0.0
    }
}

/// f32fast's quotient: `a` times micromath's bit-trick reciprocal of `b` (its sign carried by
/// the wrapping subtraction), and the exact quotient where the trick has no answer:
/// |b| >= 2^127, infinities and NaN.
#[inline(always)]
fn fast_div_f32(a: f32, b: f32) -> f32 {
    let bits = b.to_bits();
    if bits & 0x7fff_ffff >= 0x7f00_0000 {
        a / b
    } else {
        a * f32::from_bits(0x7f00_0000u32.wrapping_sub(bits))
    }
}

impl_float!(f64, f64, "f64", |x| x, |v| v, sqrt: libm::sqrt, div: |a: f64, b: f64| a / b,
    log2: libm::log2, pow2: pow2_f64, ilogb: ilogb_f64, q62: q62_f64);
impl_float!(f32, f32, "f32", |x| x, |v| v, sqrt: libm::sqrtf, div: |a: f32, b: f32| a / b,
    log2: log2_f32, pow2: pow2_f32, ilogb: ilogb_f32, q62: q62_f32);
impl_float!(F32Fast, f32, "f32fast", |x| x.0, |v| F32Fast(v), sqrt: fast_sqrt_f32,
    div: fast_div_f32, log2: micromath::F32Ext::log2, pow2: pow2_f32,
    ilogb: ilogb_f32, q62: q62_f32fast);

#[cfg(test)]
mod tests {
    use super::Num;

    /// The root every fixed format uses is the floor root, over its domain (below 2^63):
    /// around every square and at the ends (the x86-64 one corrects a hardware double root).
    #[test]
    fn sqrt_u64_is_the_floor_root() {
        let check = |a: u64| {
            let a = a.min(i64::MAX as u64);
            assert_eq!(super::sqrt_u64(a), a.isqrt(), "{a}");
        };
        // 3,037,000,499 is the floor root of 2^63 - 1.
        for r in (0u64..1 << 12).chain((0..4096).map(|i| 3_037_000_499 - i)).chain((20..32).map(|k| 1 << k)) {
            for a in [r * r, (r * r).wrapping_sub(1), r * r + 1, r * r + 2 * r] {
                check(a);
            }
        }
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..100_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            check(x >> 1);
            check(x >> (x % 64));
        }
        check(u64::MAX);
    }

    /// The f32 log2 of the lod errs by at most 1.5e-7 of max(|log2 x|, 1) (two units in the last
    /// place) over every binade (a wrong last series term gives 3.2e-7), and is libm's
    /// outside the normal positive range.
    #[test]
    fn log2_f32_is_close_to_f64() {
        let mut worst = 0.0f64;
        for e in -126..128 {
            for i in 0..4096u32 {
                let x = f32::from_bits((((e + 127) as u32) << 23) | (i * 2048 + i % 2048));
                let err = (super::log2_f32(x) as f64 - (x as f64).log2()).abs();
                worst = worst.max(err / (x as f64).log2().abs().max(1.0));
            }
        }
        assert!(worst < 1.5e-7, "{worst}");
        for x in [0.0f32, -1.0, 1e-40, f32::INFINITY, f32::NAN] {
            assert_eq!(super::log2_f32(x).to_bits(), libm::log2f(x).to_bits(), "{x}");
        }
    }

    /// The float formats' `floor(log2 |x|)` is libm's `ilogb` on every exponent field (zero,
    /// subnormals, normals, infinities, NaN), both signs, low and high mantissas.
    #[test]
    fn ilogb_is_libms() {
        for field in 0..=0xffu32 {
            for m in [0, 1, 0x40_0000, 0x7f_ffff] {
                for sign in [0, 1 << 31] {
                    let x = f32::from_bits(sign | (field << 23) | m);
                    assert_eq!(super::ilogb_f32(x), libm::ilogbf(x), "{x:e}");
                }
            }
        }
        for field in 0..=0x7ffu64 {
            for m in [0, 1, 1 << 51, (1 << 52) - 1] {
                for sign in [0, 1 << 63] {
                    let x = f64::from_bits(sign | (field << 52) | m);
                    assert_eq!(super::ilogb_f64(x), libm::ilogb(x), "{x:e}");
                }
            }
        }
    }

    /// `normalise` against its definition, written with the largest magnitude's bit count
    /// and a shift each way, on edge values and random arrays in every fixed format.
    macro_rules! normalise_matches_its_definition {
        ($name:ident, $word:ty, $acc:ty) => {
            #[test]
            fn $name() {
                let m = <$word>::BITS as i32 - 2;
                let check = |a: [$acc; 3], frac: i32| {
                    let significant =
                        a.iter().map(|x| <$acc>::BITS - (*x ^ (*x >> (<$acc>::BITS - 1))).leading_zeros()).max();
                    let want = significant.filter(|_| a.iter().any(|x| *x != 0)).map(|sig| {
                        let shift = sig as i32 - m;
                        let mant = a.map(|x| if shift >= 0 { (x >> shift) as $word } else { (x << -shift) as $word });
                        (mant, shift + m - frac)
                    });
                    assert_eq!(<$word as Num>::normalise(a, frac), want, "{a:?}");
                };
                let edges = [0, 1, -1, 2, -2, 3, <$acc>::MAX, <$acc>::MIN, <$acc>::MAX / 3, -(1 << 20), (1 << 20) - 1];
                for x in edges {
                    for y in edges {
                        check([x, y, 0], 7);
                        check([0, x, y], -3);
                    }
                }
                let mut r = 0x2545_f491_4f6c_dd1du64;
                for i in 0..20_000 {
                    let mut next = || {
                        r ^= r << 13;
                        r ^= r >> 7;
                        r ^= r << 17;
                        (r as $acc) >> (r % <$acc>::BITS as u64)
                    };
                    check([next(), next(), next()], i % 64);
                }
            }
        };
    }
    normalise_matches_its_definition!(normalise_matches_its_definition_fx16, i16, i32);
    normalise_matches_its_definition!(normalise_matches_its_definition_fx32, i32, i64);
    normalise_matches_its_definition!(normalise_matches_its_definition_fx64, i64, i128);

    /// The fixed log2 against f64: at most 4.4e-5 (the chord) plus one unit of the kept
    /// bits below it, never above, over every mantissa of fx16 and sweeps of fx32 and fx64.
    macro_rules! log2_mantissa_is_the_chord {
        ($name:ident, $word:ty, $step:expr) => {
            #[test]
            fn $name() {
                let (m, p) = (<$word>::BITS as i32 - 2, <$word>::BITS as i32 - 6);
                let bits = p.min(12) as u32;
                let mut x: $word = 1 << (m - 1);
                while x < 1 << m {
                    let exact = ((x as f64) / (2f64).powi(m)).log2();
                    let got = <$word as Num>::log2_mantissa(x, bits, p) as f64 / (2f64).powi(p);
                    let below = exact - got;
                    assert!((-1e-12..4.4e-5 + (2f64).powi(-(bits as i32))).contains(&below), "{x}: {got} for {exact}");
                    x += $step;
                }
            }
        };
    }
    log2_mantissa_is_the_chord!(log2_mantissa_is_the_chord_fx16, i16, 1);
    log2_mantissa_is_the_chord!(log2_mantissa_is_the_chord_fx32, i32, 4099);
    log2_mantissa_is_the_chord!(log2_mantissa_is_the_chord_fx64, i64, 1 << 44 | 12345);

    #[test]
    fn normalise_puts_the_largest_in_half_to_one() {
        let (m, k) = <i32 as Num>::normalise([3i64 << 40, -(1i64 << 38)], 60).unwrap();
        assert_eq!(m, [3 << 28, -(1 << 26)]);
        assert_eq!(k, -18);
    }
}
