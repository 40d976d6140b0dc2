//! The representation each format computes in (decision 37), checked on the types: floats
//! carry no block exponent, and no fixed format of 32 bits or less accumulates in `i128`.
//! The link-level twin (no i128 routine in the firmware-sized build) is in nostd-proof.

use core::mem::size_of;
use fixed::types::{I16F16, I1F15, I32F32, I4F12, I8F24};
use footprint_core::eigen::{table_index, Shape};
use footprint_core::math::{self, Block, Real, Term, Vec3};
use footprint_core::table::TableConstants;
use footprint_core::{Exponent, F32Fast, Scalar};

/// A float block is its values: no exponent is stored or computed.
#[test]
fn float_blocks_carry_no_exponent() {
    fn plain<S: Scalar>() {
        assert!(!<S::Exp as Exponent>::CARRIED, "{} carries a block exponent", S::NAME);
        assert_eq!(size_of::<S::Exp>(), 0, "{}: exponent is stored", S::NAME);
        assert_eq!(size_of::<Vec3<S>>(), 3 * size_of::<S>(), "{}: a Vec3 is more than its values", S::NAME);
    }
    plain::<f32>();
    plain::<f64>();
    plain::<F32Fast>();
}

/// Fixed formats carry an exponent; those of 32 bits or less accumulate in 64 bits.
#[test]
fn narrow_fixed_formats_accumulate_in_64_bits() {
    fn narrow<S: Scalar>() {
        assert!(<S::Exp as Exponent>::CARRIED, "{}", S::NAME);
        assert!(size_of::<S>() <= 4);
        assert_eq!(size_of::<S::Wide>(), 8, "{}: the wide accumulator is not 64 bits", S::NAME);
    }
    narrow::<I16F16>();
    narrow::<I8F24>();
    narrow::<I4F12>();
    narrow::<I1F15>();
    // 64-bit words need the 128-bit accumulator (and have it).
    assert_eq!(size_of::<<I32F32 as Scalar>::Wide>(), 16);
}

/// A float pipeline computes plain float arithmetic: a sum is the float sum, a quotient the
/// float quotient, normalising changes nothing.
#[test]
fn float_arithmetic_is_plain() {
    let mut flags = footprint_core::Flags::NONE;
    let terms = [Term::<f32>::of(3.0e-30), Term::of(-1.5e20), Term::of(7.25)];
    assert_eq!(math::sum(&terms, &mut flags).wide, 3.0e-30 + -1.5e20 + 7.25);
    let b = Block::<f32, 3>::plain([1.0e-30, 3.0, -5.0e25]);
    assert_eq!(b.normalised(), b);
    let q = math::div(Term::of(1.0e-20), &Real::plain([3.0f32]), &mut flags);
    assert_eq!(q.m(), 1.0e-20 / 3.0);
    assert_eq!(Block::<f32, 1>::from_parts([0.75], -130).m(), 0.75 * 2f32.powi(-130));
    assert_eq!(flags, footprint_core::Flags::NONE);
}

/// The binary search of the table index finds the count of passing split angles that a
/// scan of all T - 1 comparisons finds, for every sign and a grid of (b, c - a), in the
/// 16-bit formats where rounded split constants lie closest together.
#[test]
fn table_index_search_equals_scan() {
    fn check<S: Scalar, const T: usize>() {
        let consts = TableConstants::<T>::VALUES;
        for bi in -96i32..96 {
            for di in -96i32..96 {
                let b = Block::<S, 1>::from_parts([S::from_q62((bi as i64) << 55)], 0);
                let d = Block::<S, 1>::from_parts([S::from_q62((di as i64) << 55)], 1);
                let shape = Shape { b, c_minus_a: d, q: Block::ZERO };
                let magnitude = |r: &Real<S>, extra: i32, c: S| {
                    let t = math::product(r.m(), r.exp, c, <S::Exp as Exponent>::ZERO).scaled(extra);
                    if r.m() < S::ZERO {
                        t.neg()
                    } else {
                        t
                    }
                };
                let scan = (0..T - 1)
                    .filter(|&k| {
                        let (cos, sin) = (S::from_q62(consts.split_cos[k]), S::from_q62(consts.split_sin[k]));
                        math::cmp_terms(magnitude(&b, 1, cos), magnitude(&d, 0, sin)).is_gt()
                    })
                    .count();
                assert_eq!(table_index::<S, T>(&shape), scan, "{} T={T} b={bi} d={di}", S::NAME);
            }
        }
    }
    check::<I4F12, 2>();
    check::<I4F12, 3>();
    check::<I4F12, 10>();
    check::<I1F15, 16>();
    check::<I4F12, 64>();
    check::<I16F16, 10>();
    check::<I16F16, 33>();
}

/// `normalise_wide`'s definition: the largest leading bit, then one floor rounding each.
fn normalised_by_definition<S: Scalar, const N: usize>(w: [S::Wide; N]) -> Option<([S; N], i32)> {
    let top = w.iter().filter_map(|x| S::wide_lead(*x)).max()?;
    Some((w.map(|x| S::round(x, -(top + 1)).0), -(top + 1)))
}

/// Fixed point's one-search normalisation equals the definition (largest leading bit of
/// each, floor rounding), for wide values of every magnitude, both signs, zeros, -1 and
/// the extremes of the wide type.
#[test]
fn fixed_normalisation_equals_its_definition() {
    fn check<S: Scalar<Wide = W>, W: Copy + From<i32> + core::fmt::Debug>(mut next: impl FnMut() -> W) {
        let edges = [0, 1, -1, 2, -2, i32::MAX, i32::MIN].map(W::from);
        for i in 0..20_000 {
            let w = match i % 4 {
                0 => [next(), next(), next()],
                1 => [next(), edges[i % edges.len()], W::from(0)],
                2 => [edges[i % edges.len()], edges[(i / 7) % edges.len()], edges[(i / 49) % edges.len()]],
                _ => [next(), W::from(-1), next()],
            };
            assert_eq!(S::normalise_wide(w), normalised_by_definition::<S, 3>(w), "{} {w:?}", S::NAME);
        }
    }
    // xorshift64*, with a random magnitude so every leading-bit position occurs.
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut bits = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        state.wrapping_mul(0x2545_F491_4F6C_DD1D)
    };
    let mut wide64 = || {
        let r = bits();
        (r as i64) >> (r % 64)
    };
    check::<I16F16, i64>(&mut wide64);
    check::<I8F24, i64>(&mut wide64);
    check::<I4F12, i64>(&mut wide64);
    check::<I1F15, i64>(&mut wide64);
    check::<I16F16, i64>(|| i64::MIN);
    check::<I16F16, i64>(|| i64::MAX);
    let mut wide128 = || {
        let r = ((bits() as u128) << 64 | bits() as u128) as i128;
        r >> (r as u128 % 128)
    };
    check::<I32F32, i128>(&mut wide128);
}

/// N from the leading bits and one comparison is the smallest k of the doubling loop
/// (`2^k max(L2, 1) >= max(L1, 1)`, k <= max_aniso_log2, else clamped), on a grid of axes
/// from 2^-6 to 2^20 texels with mantissas across [1/2, 1), in fixed point and floats.
#[test]
fn probe_count_equals_the_doubling_loop() {
    use footprint_core::assembly::probe_count_log2;
    use footprint_core::Flags;
    fn check<S: Scalar>() {
        let one = math::int_real::<S>(1);
        let max = |a: Real<S>| if math::cmp_reals(&a, &one).is_lt() { one } else { a };
        let real = |m: i64, e: i32| Block::<S, 1>::from_parts([S::from_q62(m << 54)], e);
        for (m1, m2) in [(128, 128), (128, 255), (255, 128), (200, 129), (129, 200), (255, 255)] {
            for e1 in -6..20 {
                for e2 in -6..=e1 {
                    for max_aniso_log2 in [0, 1, 4, 16] {
                        let l = [real(m1, e1), real(m2, e2)];
                        let mut flags = Flags::NONE;
                        let n = probe_count_log2(&l, max_aniso_log2, &mut flags);
                        let (l1, l2) = (max(l[0]), max(l[1]));
                        let looped = (0..=max_aniso_log2)
                            .find(|&k| math::cmp_terms(l2.term(0).scaled(k as i32), l1.term(0)).is_ge());
                        assert_eq!(
                            n,
                            looped.unwrap_or(max_aniso_log2),
                            "{} {m1}@{e1} {m2}@{e2} {max_aniso_log2}",
                            S::NAME
                        );
                        assert_eq!(flags.contains(Flags::ANISO_CLAMPED), looped.is_none(), "{}", S::NAME);
                    }
                }
            }
        }
    }
    check::<I16F16>();
    check::<I4F12>();
    check::<I1F15>();
    check::<I32F32>();
    check::<f32>();
    check::<f64>();
}
