//! Integer division and square root by multiplication only, for targets whose 64-bit divide
//! is a software routine (`__aeabi_ldivmod` on the Cortex-M4F, `__divdi3` on RV32IMAC).
//!
//! - [`Reciprocal`]: `trunc(a / d)` for `a: i64`, `d: i32`, saturated to `i32`. The divisor's
//!   reciprocal is computed once ([`Reciprocal::new`]) and applied to any number of
//!   numerators ([`Reciprocal::quotient`]).
//! - [`sqrt_floor`]: `floor(sqrt(a))` for every `a: u64`.
//!
//! Both are exact for every input (no approximation is visible): a seed from a small table
//! built at compile time, Newton steps in `u32 x u32 -> u64` products, then a multiply-back
//! and a bounded number of +-1 fix-ups. No division, no float, no loop, no panic.
//!
//! Instructions per call on the M4F / RV32IMAC (`firmware/intmath-costs`, rustc 1.95):
//! `i64 /` 350 / 428; [`Reciprocal::new`] 55 / 84, [`Reciprocal::quotient`] 65 / 73;
//! `u64::isqrt` 165 / 204, [`sqrt_floor`] 81 / 123.

/// `round(2^25 / (2j + 1))` for `j` in `[256, 512)`: 1/X in Q15 at the midpoint of the
/// interval `X in [j/512, (j+1)/512)` that the top 9 bits of a normalised divisor select.
const RECIPROCAL_SEEDS: [u16; 256] = reciprocal_seeds();

const fn reciprocal_seeds() -> [u16; 256] {
    let mut table = [0u16; 256];
    let mut i = 0;
    while i < 256 {
        let odd = 2 * (256 + i as u32) + 1;
        table[i] = (((1u32 << 25) + odd / 2) / odd) as u16;
        i += 1;
    }
    table
}

/// `floor(sqrt(2^38 / (2i + 1)))` for `i` in `[32, 128)`: 1/sqrt(X) in Q15 at the midpoint of
/// the interval `X in [i/128, (i+1)/128)` that the top 7 bits of a normalised square select.
/// Entries below 32 are never selected (a normalised square has `X >= 1/4`) and repeat
/// entry 32, so that a 7-bit mask is the whole bounds check.
const INVERSE_SQRT_SEEDS: [u16; 128] = inverse_sqrt_seeds();

const fn inverse_sqrt_seeds() -> [u16; 128] {
    let mut table = [0u16; 128];
    let mut i = 0;
    while i < 128 {
        let odd = 2 * (if i < 32 { 32 } else { i as u64 }) + 1;
        table[i] = ((1u64 << 38) / odd).isqrt() as u16;
        i += 1;
    }
    table
}

/// `x.leading_zeros()` for `x != 0`, the cheapest way the target has: RV32IMAC without Zbb
/// has no count-leading-zeros instruction and LLVM expands one into a popcount (about 26
/// instructions), where smearing the leading one down and a de Bruijn multiply take 14.
#[inline(always)]
const fn leading_zeros(x: u32) -> u32 {
    if cfg!(all(target_arch = "riscv32", not(target_feature = "zbb"))) {
        leading_zeros_by_multiply(x)
    } else {
        x.leading_zeros()
    }
}

/// `x.leading_zeros()` for `x != 0`, as [`leading_zeros`] chooses.
#[inline(always)]
const fn leading_zeros_u64(x: u64) -> u32 {
    if cfg!(all(target_arch = "riscv32", not(target_feature = "zbb"))) {
        let high = (x >> 32) as u32;
        if high != 0 {
            leading_zeros_by_multiply(high)
        } else {
            32 + leading_zeros_by_multiply(x as u32)
        }
    } else {
        x.leading_zeros()
    }
}

/// `x.leading_zeros()` for `x != 0` (and 31 for 0) without a count-leading-zeros
/// instruction: `x` smeared to `2^k - 1` times a de Bruijn constant has 32 distinct top
/// five bits, which index a table built at compile time.
#[inline(always)]
const fn leading_zeros_by_multiply(x: u32) -> u32 {
    let mut x = x;
    x |= x >> 1;
    x |= x >> 2;
    x |= x >> 4;
    x |= x >> 8;
    x |= x >> 16;
    LEADING_ZEROS_OF_SMEARED[(x.wrapping_mul(DE_BRUIJN) >> 27) as usize & 31] as u32
}

/// A constant whose products with `2^k - 1` (`k` in `1..=32`) differ in their top five bits.
const DE_BRUIJN: u32 = 0x07c4_acdd;

/// `32 - k` at index `((2^k - 1) DE_BRUIJN) >> 27`; building it checks the indices differ.
const LEADING_ZEROS_OF_SMEARED: [u8; 32] = {
    let mut table = [u8::MAX; 32];
    let mut k = 1;
    while k <= 32 {
        let smeared = if k == 32 { u32::MAX } else { (1 << k) - 1 };
        let index = (smeared.wrapping_mul(DE_BRUIJN) >> 27) as usize;
        assert!(table[index] == u8::MAX, "DE_BRUIJN maps two smeared values to one index");
        table[index] = (32 - k) as u8;
        k += 1;
    }
    table
};

/// `floor((2^64 - 1) / d) - 2^32` for `d` in `[2^31, 2^32)` (the top bit of `divisor` is
/// taken as set): the reciprocal of Möller and Granlund's 2-by-1 division ("Improved
/// division by invariant integers", IEEE Trans. Computers 60(2), 2011), always in `[1, 2^32)`.
///
/// Error analysis, with `X = d / 2^32` in `[1/2, 1)` and `e_k = 1 - X y_k`:
/// the seed `y_0` has `|e_0| <= 1/513 + 2^-16 < 2^-8.99`; each Newton step
/// `y_{k+1} = y_k (1 + e_k)`, with `e_k` computed exactly from all 32 bits of `d`, gives
/// `e_{k+1} = e_k^2` plus its floors, which only lower `y` (so `y_{k+1} <= 1/X`):
/// `0 <= e_1 < 2^-17.9`, and the second step, in Q32, gives `v' <= floor(2^64 / d)` with
/// `2^64 / d * e_1^2 < 2^-2.8` and its floors under `1 + 2^-14`: `V - 1 <= v' <= V` for
/// `V = floor((2^64 - 1) / d)`. The remainder `2^64 - 1 - v' d` then lies in `[0, 2d)`, and
/// one compare with `d` makes `v'` exact.
#[inline]
pub const fn normalised_inverse(divisor: u32) -> u32 {
    let d = divisor | 1 << 31;
    // The seed, Q15; first step, Q31: e0 = 2^47 - d y0 (Q47, |e0| < 2^38.1).
    let y0 = RECIPROCAL_SEEDS[(d >> 23) as usize & 0xff] as u32;
    let e0 = (1i64 << 47) - wide(d, y0) as i64;
    let y1 = (((y0 as i64) << 16) + ((y0 as i64 * ((e0 >> 16) as i32 as i64)) >> 15)) as u32;
    // Second step, Q32: e1 = 2^63 - d y1 (Q63, 0 <= e1 < 2^45.1).
    let e1 = (1u64 << 63) - wide(d, y1);
    let v = 2 * y1 as u64 + (wide(y1, (e1 >> 16) as u32) >> 46);
    // v is V or V - 1: add 1 when the remainder 2^64 - 1 - v d is at least d.
    let v = v + ((u64::MAX - v * d as u64 >= d as u64) as u64);
    (v - (1 << 32)) as u32
}

/// `a b`, exact: one `umull` on the Cortex-M4, `mul` + `mulhu` on RV32.
#[inline(always)]
const fn wide(a: u32, b: u32) -> u64 {
    a as u64 * b as u64
}

/// `floor(u / d)` for a normalised `d` (`>= 2^31`), `u = u1 2^32 + u0 < d 2^32` and
/// `inverse = normalised_inverse(d)`: Möller and Granlund's 2-by-1 division (their
/// Algorithm 4), one `u32 x u32 -> u64` product, one multiply-back and two fix-ups.
///
/// With `V = 2^32 + inverse`, the candidate `q1 = floor((V u1 + u0 + 2^32) / 2^32)` and
/// `q0` its remainder, the remainder `r = u - q1 d` lies in `[m - 2^32, m)` for
/// `m = max(2^32 - d, q0)`, an interval of length 2^32: `r mod 2^32` compared with `q0`
/// tells its sign. So `q1` is at most 1 above and 1 below `floor(u / d)`: one -1 fix-up
/// when `r < 0`, one +1 when then `r >= d`.
#[inline]
const fn divide_normalised(u1: u32, u0: u32, d: u32, inverse: u32) -> u32 {
    let p = wide(inverse, u1).wrapping_add(((u1 as u64) << 32 | u0 as u64).wrapping_add(1 << 32));
    let mut q = (p >> 32) as u32;
    let mut r = u0.wrapping_sub(q.wrapping_mul(d));
    if r > p as u32 {
        q = q.wrapping_sub(1);
        r = r.wrapping_add(d);
    }
    if r >= d {
        q = q.wrapping_add(1);
    }
    q
}

/// A nonzero `i32` divisor prepared for division by multiplication: `trunc(a / d)` for any
/// `a: i64`, exact, in about a third of a software 64-bit divide on 32-bit targets.
///
/// ```
/// use footprint_core::intmath::Reciprocal;
/// let length = Reciprocal::new(3 << 27).unwrap();
/// assert_eq!(length.quotient(-7 << 55), (-(7 << 28) / 3, false));
/// assert_eq!(length.quotient(i64::MAX), (i32::MAX, true));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reciprocal {
    /// `|d| << shift`, in `[2^31, 2^32)`.
    normalised: u32,
    /// [`normalised_inverse`] of `normalised`.
    inverse: u32,
    /// `|d|.leading_zeros()`, in `[0, 32)`.
    shift: u32,
    /// `d < 0`.
    negative: bool,
}

impl Reciprocal {
    /// The reciprocal of `divisor`; `None` if it is 0.
    #[inline]
    pub const fn new(divisor: i32) -> Option<Self> {
        if divisor == 0 {
            return None;
        }
        let magnitude = divisor.unsigned_abs();
        let shift = leading_zeros(magnitude);
        let normalised = magnitude << shift;
        Some(Self { normalised, inverse: normalised_inverse(normalised), shift, negative: divisor < 0 })
    }

    /// `trunc(numerator / d)` (toward zero), exact; saturated to `i32::MIN`/`i32::MAX` with
    /// `true` when it does not fit an `i32`.
    #[inline]
    pub const fn quotient(self, numerator: i64) -> (i32, bool) {
        let negative = self.negative != (numerator < 0);
        let magnitude = numerator.unsigned_abs();
        let (high, low) = ((magnitude >> 32) as u32, magnitude as u32);
        // |q| >= 2^32 exactly when magnitude >= |d| 2^32, that is when high >= |d|;
        // otherwise magnitude << shift fits 64 bits (32-bit shifts: cheap on 32-bit targets).
        let shift = self.shift & 31;
        let q = if high >= self.normalised >> shift {
            u32::MAX
        } else {
            let u1 = high << shift | (low >> 1) >> (31 - shift);
            divide_normalised(u1, low << shift, self.normalised, self.inverse)
        };
        if negative {
            if q <= 1 << 31 {
                ((q as i32).wrapping_neg(), false)
            } else {
                (i32::MIN, true)
            }
        } else if q <= i32::MAX as u32 {
            (q as i32, false)
        } else {
            (i32::MAX, true)
        }
    }
}

/// `floor(sqrt(a))`, exact for every `a: u64`, without a loop.
///
/// `a` is shifted left by an even amount into `n` in `[2^62, 2^64)` (`X = n / 2^64` in
/// `[1/4, 1)`), whose root is then shifted back (flooring a floor is exact). Error
/// analysis, with `e_k = 1 - z_k sqrt(X)`: the seed has `|e_0| < 2^-7`; each inverse-root
/// step `z (3 - X z^2) / 2` gives `e' = 3/2 e^2 - e^3/2` plus floors under `2^-27`, so
/// `|e_1| < 2^-13`, `|e_2| < 2^-25.5`, and `y = X z_2 2^32` has relative error under `2^-25`.
/// One Heron step `y + (n - y^2) z_2 / 2^33` (`n - y^2` exact) leaves
/// `sqrt(n) (y_err^2 / 2 + e_2 y_err) < 2^-17` before its floor, so the estimate is
/// `floor(sqrt(n))` or one off; `n - y^2 < 0` or `> 2y` decides the one +-1 fix-up.
#[inline]
pub const fn sqrt_floor(a: u64) -> u32 {
    // `| 1`: 0 takes the shift of 1 and stays 0 all the way.
    let shift = leading_zeros_u64(a | 1) & !1;
    let n = a << shift;
    // X in Q32 (in [2^30, 2^32)), the seed z0 in Q15.
    let x = (n >> 32) as u32;
    let z0 = INVERSE_SQRT_SEEDS[(x >> 25) as usize & 127] as u32;
    // First step, Q30: X z0^2 in Q30, z1 = z0 (3 - X z0^2) / 2.
    let h = (wide(x, z0 * z0) >> 32) as u32;
    let z1 = (wide(z0, (3 << 30) - h) >> 16) as u32;
    // Second step, Q30, with X z1^2 in Q28.
    let h = (wide(x, (wide(z1, z1) >> 32) as u32) >> 32) as u32;
    let z2 = (wide(z1, (3 << 28) - h) >> 29) as u32;
    // sqrt(n) = X z 2^32, clamped into u32 (sqrt(n) < 2^32).
    let y = wide(x, z2) >> 30;
    let y = if y > u32::MAX as u64 { u32::MAX } else { y as u32 };
    // Heron: y + (n - y^2) / (2 sqrt(n)), 1 / (2 sqrt(n)) = z2 / 2^63; |n - y^2| < 2^40.
    let t = n.wrapping_sub(wide(y, y)) as i64;
    let y = y as i64 + ((((t >> 9) as i32) as i64 * z2 as i64) >> 54);
    let y = if y < 0 {
        0
    } else if y > u32::MAX as i64 {
        u32::MAX
    } else {
        y as u32
    };
    // Fix-up: (y + 1)^2 <= n exactly when n - y^2 > 2y.
    let e = n.wrapping_sub(wide(y, y)) as i64;
    let y = if e < 0 {
        y - 1
    } else if e > 2 * y as i64 {
        y + 1
    } else {
        y
    };
    y >> (shift / 2)
}

#[cfg(test)]
mod tests {
    use super::leading_zeros_by_multiply;

    /// Every value with one, two or three bits set (every leading-one position and the
    /// bits below it), against `leading_zeros`.
    #[test]
    fn leading_zeros_by_multiply_is_leading_zeros() {
        for i in 0..32 {
            for j in 0..=i {
                for k in 0..=j {
                    let x = 1u32 << i | 1 << j | 1 << k;
                    assert_eq!(leading_zeros_by_multiply(x), x.leading_zeros(), "{x:#x}");
                }
            }
            let below = (1u32 << i) | ((1u32 << i) - 1);
            assert_eq!(leading_zeros_by_multiply(below), below.leading_zeros(), "{below:#x}");
        }
    }
}
