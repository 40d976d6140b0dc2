//! Regressions of `fuzz/fuzz_targets/core_bits.rs` in the mixed pipeline: inputs at the ends
//! of a format's range go through without a panic (overflow checks are on in tests) and
//! come out flagged or finite.

use footprint_core::mixed::pipeline::{alone, Stage};
use footprint_core::mixed::{self, Block, Num};
use footprint_core::{Aperture, Exact, F32Fast, Full, Table, With};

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

/// Block exponents at the ends of i32 in every input and every sign combination, through
/// every stage of the full pipeline in both eigenvector modes: no overflow panic (overflow
/// checks are on in tests) and a probe count of 2^probes_log2 (a planted `t.exp - exp` in
/// an alignment was found this way, by fuzzing, in the pipeline the mixed one replaced).
#[test]
fn extreme_exponents_do_not_overflow() {
    fn run<F: Num>(m: F, neg: F) {
        let ends = [i32::MIN, i32::MIN + 1, -1, 0, 1, i32::MAX - 1, i32::MAX];
        for (i, &e) in ends.iter().enumerate() {
            for f in [i32::MIN, 0, i32::MAX] {
                let v3 = |x: i32| Block::new([m, neg, m], x);
                let frag = mixed::Fragment {
                    v: v3(e),
                    dv_dx: v3(f),
                    dv_dy: v3(e.wrapping_add(i as i32)),
                    n: v3(f),
                    dn_dx: v3(e),
                    dn_dy: v3(f),
                    h: v3(e),
                    b: Block::new([m, neg], f),
                    rough: v3(e),
                    rotation: [[m, neg, m], [neg, m, m], [m, m, neg]],
                    face_size_log2: u32::MAX,
                    max_aniso_log2: u32::MAX,
                    pixel_radius: Block::new([m], f),
                };
                let fp = mixed::footprint::<F, Full, Table<10>>(&frag);
                assert!(fp.probes >= 1 && fp.probes == 1 << fp.probes_log2, "{e} {f}: {fp:?}");
                let fp = mixed::footprint::<F, Full, Exact>(&frag);
                assert!(fp.probes >= 1 && fp.probes == 1 << fp.probes_log2, "{e} {f}: {fp:?}");
            }
        }
    }
    // 1/4 and -3/8 at the mantissa point.
    run(1i16 << 12, -(3i16 << 11));
    run(1i32 << 28, -(3i32 << 27));
    run(1i64 << 60, -(3i64 << 59));
}

/// A nonzero term of exponent i32::MIN is not zero: with K's exponent `2 e_F` saturated at
/// the bottom, lambda1^2 = (a + c)/2 = 9/16 2^(i32::MIN + 1) came out 0 while the common
/// exponent took i32::MIN for "no nonzero term" (found by the boundary vectors, against
/// the RTL).
#[test]
fn terms_at_the_lowest_exponent_are_not_zero() {
    let x = 3 << 28; // 3/4 @30
    let f = Block::new([x, 0, 0, 0, 0, x, 0, 0], -(1 << 30) - 1);
    let Stage::Eigen { eigen, .. } = alone::eigen::<i32, Full, Table<10>>(&f) else { unreachable!() };
    assert_eq!(eigen.lambda1_sq, Block::new([9 << 26], i32::MIN + 1));
    assert_eq!(eigen.lambda2_sq, eigen.lambda1_sq);
}

/// The face's `-e` of a ray at exponent i32::MIN saturates to i32::MAX (a plain negation
/// overflows: a panic here, overflow checks being on, and i32::MIN in the RTL).
#[test]
fn negated_lowest_exponent_saturates() {
    let ray = Block::new([3 << 28, 3 << 27, 0], i32::MIN);
    let Stage::Face { sample, .. } = alone::face::<i32>(&ray) else { unreachable!() };
    assert_eq!(sample.inv_e, i32::MAX);
}
