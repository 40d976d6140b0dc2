//! Regressions of `fuzz/fuzz_targets/core_bits.rs` in the mixed pipeline: inputs at the ends
//! of a format's range go through without a panic (overflow checks are on in tests) and
//! come out flagged or finite.

use footprint_core::mixed::{self, Block, Num};
use footprint_core::{Aperture, F32Fast, Table, With};

/// A fragment with the view ray `v` seen through unit derivatives, normal (0, 0, 1), rho 1
/// at the given exponents; every other field zero.
fn fragment<F: Num>(one: F, v: [F; 3], v_exp: i32, rest_exp: i32) -> mixed::Fragment<F> {
    let zero3 = Block::new([F::ZERO; 3], 0);
    mixed::Fragment {
        v: Block::new(v, v_exp),
        dv_dx: Block::new([one, F::ZERO, F::ZERO], rest_exp),
        dv_dy: Block::new([F::ZERO, one, F::ZERO], rest_exp),
        n: Block::new([F::ZERO, F::ZERO, one], rest_exp),
        dn_dx: zero3,
        dn_dy: zero3,
        h: zero3,
        b: Block::new([F::ZERO; 2], 0),
        rough: zero3,
        rotation: [[F::ZERO; 3]; 3],
        face_size_log2: 0,
        max_aniso_log2: 0,
        pixel_radius: Block::new([one], rest_exp),
    }
}

/// K's exponent is twice the derivatives': at |e| near 2^30 doubling it overflowed an i32
/// in the eigen stage's minors (fx32, found by core_bits).
#[test]
fn doubled_exponents_saturate() {
    let half = 1i32 << 29;
    let f = fragment(half, [0, 0, -half], -(1 << 30), 0);
    let fp = mixed::footprint::<i32, Aperture, Table<10>>(&f);
    assert!(fp.uv.iter().all(|&u| u.unsigned_abs() <= 1 << 30), "{fp:?}");
}

/// f32fast's bit-trick reciprocal has no answer for |b| >= 2^127: the quotient falls back
/// to the exact one there (found by core_bits, a ray of length 3e38 unnormalised).
#[test]
fn f32fast_quotient_of_huge_divisors() {
    let one = F32Fast(1.0);
    let f = fragment(one, [F32Fast(0.0), F32Fast(0.0), F32Fast(-3e38)], 0, 0);
    let fp = mixed::footprint::<F32Fast, Aperture, Table<10>>(&f);
    assert!(fp.uv.iter().all(|u| u.0.is_finite()), "{fp:?}");
}

/// The reflection's exponent is twice the perturbed normal's: a bump slope of exponent
/// 2^30 overflowed doubling it in `reflect` and `derivative` (fx16, fx64, found by
/// core_bits with the bump alone).
#[test]
fn doubled_normal_exponents_saturate() {
    fn run<F: Num>(half: F) {
        let mut f = fragment(half, [F::ZERO, F::ZERO, half], 0, 0);
        f.v = Block::new([F::ZERO, F::ZERO, half], 0);
        f.h = Block::new([half, F::ZERO, F::ZERO], 0);
        f.b = Block::new([half, F::ZERO], (1 << 30) + 8);
        let fp = mixed::footprint::<F, With<false, true, false>, Table<10>>(&f);
        assert!(fp.probes >= 1, "{fp:?}");
    }
    run(1i16 << 13);
    run(1i32 << 29);
    run(1i64 << 61);
}
