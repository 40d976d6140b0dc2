//! Exhaustive sweeps where a domain is small (the cordic lesson): every 16-bit mantissa
//! through the fixed-point primitives, every table bin against atan.

use fixed::types::{I16F16, I1F15, I4F12};
use footprint_core::eigen::{table_index, Shape};
use footprint_core::math::{self, Block, Term};
use footprint_core::scalar::LOD_FRAC_BITS;
use footprint_core::{Flags, Scalar};

macro_rules! per_format {
    ($($module:ident: $t:ty, $int:ty;)*) => {$(
        mod $module {
            use super::*;
            type S = $t;

            /// log2 m for every mantissa m in [1/2, 1): floor of the true value to
            /// LOD_FRAC_BITS bits, within one unit of that floor (the squarings round down).
            #[test]
            fn log2_fraction_every_mantissa() {
                let frac = S::FRAC_NBITS;
                let unit = 2f64.powi(-(LOD_FRAC_BITS.min(frac) as i32));
                for bits in (1 << (frac - 1))..(1i64 << frac) {
                    let m = S::from_bits(bits as $int);
                    let got = <S as Scalar>::log2(m).to_num::<f64>();
                    let want = m.to_num::<f64>().log2();
                    assert!(got <= want + 1e-12 && want - got < 2.0 * unit, "m = {m}: {got} vs {want}");
                    assert_eq!(got % unit, 0.0, "m = {m}: more bits than LOD_FRAC_BITS");
                }
            }

            /// The floor square root of every nonnegative wide value of a mantissa squared
            /// and of its neighbours is exact.
            #[test]
            fn sqrt_is_floor_every_mantissa() {
                let frac = S::FRAC_NBITS;
                for bits in 0..=(<$int>::MAX as i64) {
                    let x = S::from_bits(bits as $int);
                    let (root, sat) = <S as Scalar>::sqrt(S::widen(x));
                    let r = root.to_bits() as i128;
                    let wide = (bits as i128) << frac;
                    assert!(!sat && r * r <= wide && (r + 1) * (r + 1) > wide, "sqrt({x}) = {root}");
                }
            }

            /// Division truncates toward zero and saturates, for every numerator against a
            /// spread of divisors.
            #[test]
            fn div_truncates_toward_zero() {
                let frac = S::FRAC_NBITS;
                for den in [1i64, 3, 255, 1 << (frac - 1), (1 << frac) - 1] {
                    let d = S::from_bits(den as $int);
                    for num in (<$int>::MIN as i64..=<$int>::MAX as i64).step_by(7) {
                        let wide = (num as i64) << frac;
                        let (q, sat) = <S as Scalar>::div(wide, d).unwrap();
                        let exact = (num as i128 * (1i128 << frac)) / den as i128;
                        let clamped = exact.clamp(<$int>::MIN as i128, <$int>::MAX as i128);
                        assert_eq!((q.to_bits() as i128, sat), (clamped, exact != clamped), "{num}/{den}");
                    }
                }
                assert!(<S as Scalar>::div(1, S::ZERO).is_none());
            }

            /// Normalising any single mantissa lands in [1/2, 1) or [-1, -1/2); it is exact
            /// in [-1, 1), and a floor (one unit of the shifted mantissa) outside.
            #[test]
            fn normalise_every_mantissa() {
                for bits in <$int>::MIN..=<$int>::MAX {
                    let mut flags = Flags::NONE;
                    let x = S::from_bits(bits);
                    let b = Block::<S, 1>::plain([x]).normalised();
                    let value = b.mantissa[0].to_num::<f64>() * 2f64.powi(b.exp);
                    let x64 = x.to_num::<f64>();
                    if (-1.0..1.0).contains(&x64) {
                        assert_eq!(value, x64, "{x}");
                    } else {
                        let unit = 2f64.powi(b.exp - S::FRAC_NBITS as i32);
                        assert!(value <= x64 && x64 - value < unit, "{x}: {value}");
                    }
                    if bits != 0 {
                        let m = b.mantissa[0].to_num::<f64>();
                        assert!((0.5..1.0).contains(&m) || (-1.0..-0.5).contains(&m), "{x}: mantissa {m}");
                    }
                    assert_eq!(flags, Flags::NONE);
                }
            }

            /// Normalising is idempotent (decision 36): a normalised block renormalises to
            /// itself, bit for bit, for every mantissa as the block's largest entry beside
            /// small and negative companions, and after a floor (a mantissa plus one wide
            /// unit, which floors -1/2 + 2^-2F to a mantissa of -1).
            #[test]
            fn normalised_block_renormalises_to_itself() {
                for bits in <$int>::MIN..=<$int>::MAX {
                    let x = S::from_bits(bits);
                    let mut flags = Flags::NONE;
                    let plain = Block::<S, 3>::plain([x, S::from_bits(-1), S::from_bits(bits / 3)]).normalised();
                    let floored = math::normalise([Term::<S> { wide: S::widen(x) + 1, exp: 0 }], &mut flags);
                    assert_eq!(plain.normalised(), plain, "{x}");
                    assert_eq!(floored.normalised(), floored, "{x} + 2^-2F");
                    assert_eq!(flags, Flags::NONE);
                }
            }
        }
    )*};
}

per_format! {
    i1f15: I1F15, i16;
    i4f12: I4F12, i16;
}

/// The table index of step 9 against atan for a 512 x 512 grid of (b, c - a) mantissas:
/// j counts the split angles g_k below |alpha|, so it is the bin of |alpha| except exactly
/// at a split (a tie goes to the lower entry).
#[test]
fn table_index_matches_atan() {
    fn check<const T: usize>() {
        let step = 45.0 / (T - 1) as f64;
        for bi in -256i32..256 {
            for di in -256i32..256 {
                let b = Block { mantissa: [I16F16::from_num(bi) / 256], exp: 0 };
                let d = Block { mantissa: [I16F16::from_num(di) / 256], exp: 0 };
                let shape = Shape { b, c_minus_a: d, q: Block::ZERO };
                let j = table_index::<I16F16, T>(&shape);
                // |alpha| = atan2(|2b|, |c - a|) / 2 in degrees.
                let alpha = (2.0 * (bi as f64).abs()).atan2((di as f64).abs()).to_degrees() / 2.0;
                let want = ((alpha / step) + 0.5).floor() as usize;
                let pos = alpha / step + 0.5;
                let at_split = (pos - pos.round()).abs() < 1e-3;
                assert!(j == want.min(T - 1) || at_split, "T={T} b={bi} d={di}: j {j} want {want} (alpha {alpha})");
            }
        }
    }
    check::<10>();
    check::<16>();
    check::<64>();
}

/// Exact term comparison agrees with f64 on a spread of values and exponents.
#[test]
fn term_comparison_is_exact() {
    let values = [-3i64, -1, 0, 1, 2, 3, 1 << 20, -(1 << 20)];
    for a in values {
        for b in values {
            for (ea, eb) in [(0, 0), (3, -2), (-40, 10), (7, 7)] {
                let ta = Term::<I16F16> { wide: (a as i64) << 32, exp: ea };
                let tb = Term::<I16F16> { wide: (b as i64) << 32, exp: eb };
                let want = (a as f64 * 2f64.powi(ea)).partial_cmp(&(b as f64 * 2f64.powi(eb))).unwrap();
                assert_eq!(math::cmp_terms(ta, tb), want, "{a}*2^{ea} vs {b}*2^{eb}");
            }
        }
    }
}

/// Regression from fuzzing (a planted `t.exp - exp` in the alignment was found in seconds):
/// block exponents at the ends of i32 and every sign combination go through every stage
/// without an overflow panic (this test runs with overflow checks on).
#[test]
fn extreme_exponents_do_not_overflow() {
    use footprint_core::{Exact, Fragment, Full, Table};
    let m = I16F16::from_bits(0x4000);
    let neg = I16F16::from_bits(-0x6000);
    for (i, &e) in [i32::MIN, i32::MIN + 1, -1, 0, 1, i32::MAX - 1, i32::MAX].iter().enumerate() {
        for &f in &[i32::MIN, 0, i32::MAX] {
            let v3 = |a: i32| Block { mantissa: [m, neg, m], exp: a };
            let frag = Fragment {
                v: v3(e),
                dv_dx: v3(f),
                dv_dy: v3(e.wrapping_add(i as i32)),
                n: v3(f),
                dn_dx: v3(e),
                dn_dy: v3(f),
                h: v3(e),
                b: Block { mantissa: [m, neg], exp: f },
                rough: v3(e),
                rotation: [[m, neg, m], [neg, m, m], [m, m, neg]],
                face_size_log2: u32::MAX,
                max_aniso_log2: u32::MAX,
                pixel_radius: Block { mantissa: [m], exp: f },
            };
            let fp = footprint_core::footprint::<I16F16, Full, Table<10>>(&frag);
            assert!(fp.assembly.probes >= 1 && fp.probes().count() as u32 == fp.assembly.probes);
            let _ = footprint_core::footprint::<I16F16, Full, Exact>(&frag);
        }
    }
}
