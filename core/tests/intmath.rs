//! `intmath` against the plain operations: `i64 /` (saturated to `i32`) and `u64::isqrt`.
//! Exhaustive over every divisor of a normalised range, every small square root and every
//! perfect square's neighbourhood on a dense grid; proptest over the whole domains.
//! `cargo test --release -p footprint-core --test intmath -- --ignored` also checks the
//! reciprocal of every one of the 2^31 normalised divisors (about 10 s).

#[path = "common/soak.rs"]
mod soak;

use footprint_core::intmath::{normalised_inverse, sqrt_floor, Reciprocal};
use proptest::prelude::*;
use soak::soak_factor;

/// `trunc(a / d)` saturated to `i32`, by the plain 64-bit division.
fn reference_quotient(a: i64, d: i32) -> (i32, bool) {
    let q = (a as i128 / d as i128).clamp(i32::MIN as i128, i32::MAX as i128);
    let exact = a as i128 / d as i128;
    (q as i32, q != exact)
}

/// `trunc(a / d)` by a [`Reciprocal`] of `d` made for it; `None` if `d == 0`.
fn quotient(a: i64, d: i32) -> Option<(i32, bool)> {
    Reciprocal::new(d).map(|r| r.quotient(a))
}

/// A small deterministic generator (splitmix64), for sweeps that proptest would shrink.
struct Mix(u64);

impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

/// Numerators that stress a divisor `d`: zero, +-1, the ends of `|a| < 2^61`, the ends of
/// `i64`, and multiples of `d` and their neighbours where the quotient crosses `i32`'s ends.
fn edge_numerators(d: i32) -> impl Iterator<Item = i64> {
    let d = d as i64;
    let ends = [0, 1, -1, (1 << 61) - 1, -((1 << 61) - 1), i64::MAX, i64::MIN, i64::MIN + 1];
    let multiples = [0, 1, -1, 2, 7, 1 << 20, (1 << 31) - 1, 1 << 31, -(1 << 31), -(1 << 31) - 1, (1 << 32) - 1]
        .into_iter()
        .flat_map(move |k: i64| [k * d - 1, k * d, k * d + 1]);
    ends.into_iter().chain(multiples)
}

fn check_divisor(d: i32, mix: &mut Mix, random: usize) {
    let reciprocal = Reciprocal::new(d).unwrap();
    let randoms = (0..random).map(|i| {
        let bits = mix.next() as i64;
        // The whole i64 range, |a| < 2^61 (quotients that mostly fit i32), and exact
        // multiples of d (whose remainder is often exactly d before the last fix-up).
        match i % 3 {
            0 => bits >> 3,
            1 => (bits >> 33) * d as i64,
            _ => bits,
        }
    });
    for a in edge_numerators(d).chain(randoms) {
        assert_eq!(reciprocal.quotient(a), reference_quotient(a, d), "{a} / {d}");
    }
}

/// Every divisor in `[2^28, 2^28 + 2^16)` (the normalised mantissas' low end) and its
/// negation, against edge and random numerators.
#[test]
fn quotient_every_divisor_of_a_normalised_range() {
    let mut mix = Mix(1);
    for d in (1 << 28)..(1 << 28) + (1 << 16) {
        check_divisor(d, &mut mix, 8);
        check_divisor(-d, &mut mix, 2);
    }
}

/// The top of the normalised range, small divisors and the ends of `i32`.
#[test]
fn quotient_edge_divisors() {
    let mut mix = Mix(2);
    let top = ((1 << 29) - (1 << 12))..(1 << 29);
    let small = 1..(1 << 12);
    let ends = [i32::MAX, i32::MIN, i32::MIN + 1, 1 << 30, (1 << 30) + 1, -1, -2, -3];
    for d in top.chain(small).chain(ends) {
        check_divisor(d, &mut mix, 16);
        check_divisor(d.wrapping_neg().max(i32::MIN + 1), &mut mix, 4);
    }
    assert_eq!(quotient(5, 0), None);
    // Found by search: the 2-by-1 division's candidate is one low and its remainder exactly
    // d, so only the last fix-up (`r >= d`) makes them exact.
    for (d, k) in [(269_371_953, 1_168_395_645), (274_095_092, 2_018_402_229), (277_112_433, 1_962_007_218)] {
        assert_eq!(quotient(k * d as i64, d), Some((k as i32, false)), "{k} * {d}");
    }
}

/// The reciprocal equals `floor((2^64 - 1) / d) - 2^32` at both ends of the normalised range
/// and on a grid through it.
#[test]
fn inverse_is_exact_on_a_grid() {
    let ends = (1u32 << 31..(1 << 31) + (1 << 18)).chain(u32::MAX - (1 << 18)..=u32::MAX);
    let grid = (1u32 << 31..=u32::MAX).step_by(4099);
    for d in ends.chain(grid) {
        assert_eq!(normalised_inverse(d) as u64, u64::MAX / d as u64 - (1 << 32), "d = {d:#x}");
    }
}

/// Every normalised divisor (release build: about 10 s).
#[test]
#[ignore]
fn inverse_is_exact_for_every_divisor() {
    for d in 1u32 << 31..=u32::MAX {
        assert_eq!(normalised_inverse(d) as u64, u64::MAX / d as u64 - (1 << 32), "d = {d:#x}");
    }
}

/// Every `a < 2^22`.
#[test]
fn sqrt_every_small_input() {
    for a in 0..1u64 << 22 {
        assert_eq!(sqrt_floor(a) as u64, a.isqrt(), "sqrt({a})");
    }
}

/// `k^2 - 1`, `k^2` and `k^2 + 1` for every `k < 2^20` and on a dense grid through
/// `[2^20, 2^32)` (plus its top end): where a floor square root changes.
#[test]
fn sqrt_around_every_square_on_a_grid() {
    let ks = (1u64..1 << 20).chain((1 << 20..1 << 32).step_by(997)).chain((1 << 32) - (1 << 16)..1 << 32);
    for k in ks {
        let square = k * k;
        for a in [square - 1, square, square + 1, square + k, square + 2 * k] {
            assert_eq!(sqrt_floor(a) as u64, a.isqrt(), "sqrt({a}), k = {k}");
        }
    }
    assert_eq!(sqrt_floor(u64::MAX), u32::MAX);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(soak_factor().saturating_mul(20_000)))]

    #[test]
    fn quotient_any_numerator_any_divisor(a in any::<i64>(), d in any::<i32>().prop_filter("nonzero", |d| *d != 0)) {
        prop_assert_eq!(quotient(a, d), Some(reference_quotient(a, d)));
    }

    #[test]
    fn quotient_fixed_point_domain(a in -(1i64 << 61) + 1..1 << 61, d in 1i32 << 28..1 << 29) {
        prop_assert_eq!(quotient(a, d), Some(reference_quotient(a, d)));
    }

    /// Numerators next to multiples of the divisor, where a truncation can go wrong.
    #[test]
    fn quotient_next_to_multiples(k in -(1i64 << 32)..1 << 32, delta in -2i64..=2, d in any::<i32>().prop_filter("nonzero", |d| *d != 0)) {
        let a = k * d as i64 + delta;
        prop_assert_eq!(quotient(a, d), Some(reference_quotient(a, d)));
    }

    #[test]
    fn sqrt_any_input(a in any::<u64>()) {
        prop_assert_eq!(sqrt_floor(a) as u64, a.isqrt());
    }

    #[test]
    fn sqrt_next_to_squares(k in 1u64..1 << 32, delta in -2i64..=2) {
        let a = (k * k).wrapping_add_signed(delta);
        prop_assert_eq!(sqrt_floor(a) as u64, a.isqrt());
    }
}
