//! Exhaustive sweeps where a domain is small (the cordic lesson): every fx16 word through
//! block normalisation, dense grids of the table search against atan and of the exact
//! comparisons against f64.

use core::cmp::Ordering;
use footprint_core::mixed::pipeline::table_entry;
use footprint_core::mixed::wide::{self, m_frac, t_frac, Wide};
use footprint_core::mixed::{Block, Real};

/// Every fx16 word as a one-value block: the mantissa lands in [1/2, 1) or [-1, -1/2)
/// (zero stays the zero block); the value is kept exactly in [-1, 1) and floored by one
/// unit of the shifted mantissa outside (the word's point, M = 14, holds [-2, 2)).
#[test]
fn normalise_every_fx16_word() {
    let m = m_frac::<i16>();
    let unit = |k: i32| 2f64.powi(k - m);
    for x in i16::MIN..=i16::MAX {
        let b = Block::<i16, 1>::new([x], 0);
        let value = b.m[0] as f64 * unit(b.e);
        let want = x as f64 * unit(0);
        if (-1.0..1.0).contains(&want) {
            assert_eq!(value, want, "{x}");
        } else {
            assert!(value <= want && want - value < unit(b.e), "{x}: {value}");
        }
        let mantissa = b.m[0] as f64 * unit(0);
        if x == 0 {
            assert_eq!(b, Block::ZERO);
        } else {
            assert!((0.5..1.0).contains(&mantissa) || (-1.0..-0.5).contains(&mantissa), "{x}: mantissa {mantissa}");
        }
    }
}

/// Normalising is idempotent (decision 36): a normalised block renormalises to itself, bit
/// for bit, for every fx16 word as the block's largest entry beside small and negative
/// companions, and after a floor (a word at the wide point plus one unit, which floors
/// -1/2 + 2^-T to a mantissa of -1); fx32 on a stride through its words.
#[test]
fn normalised_blocks_renormalise_to_themselves() {
    macro_rules! check {
        ($t:ty, $words:expr) => {
            for x in $words {
                let plain = Block::<$t, 3>::new([x, -1, x / 3], 0);
                assert_eq!(plain.normalised(), plain, "{x}");
                let term = Wide::<$t>::of(x, m_frac::<$t>(), 0);
                let floored = wide::normalise([Wide::<$t> { a: term.a + 1, e: 0 }]);
                assert_eq!(floored.normalised(), floored, "{x} + 2^-T");
            }
        };
    }
    check!(i16, i16::MIN..=i16::MAX);
    check!(i32, (i32::MIN..=i32::MAX).step_by(65_537).chain([i32::MAX, -1, 0, 1]));
}

/// The table entry of step 9 against atan for a 512 x 512 grid of (c - a, 2b): it counts
/// the split angles g_k below |alpha| = atan2(|2b|, |c - a|) / 2, so it is the bin of
/// |alpha| except exactly at a split (a tie goes to the lower entry); fx32 and f64.
#[test]
fn table_entry_matches_atan() {
    fn check<const T: usize>() {
        let step = 45.0 / (T - 1) as f64;
        for bi in -256i32..256 {
            for di in -256i32..256 {
                // |alpha| in degrees.
                let alpha = (bi as f64).abs().atan2((di as f64).abs()).to_degrees() / 2.0;
                let pos = alpha / step + 0.5;
                let want = (pos.floor() as usize).min(T - 1);
                let at_split = (pos - pos.round()).abs() < 1e-3;
                let m = m_frac::<i32>();
                let fixed = table_entry::<i32, T>(di << (m - 8), bi << (m - 8));
                let float = table_entry::<f64, T>(di as f64 / 256.0, bi as f64 / 256.0);
                for (name, j) in [("fx32", fixed), ("f64", float)] {
                    assert!(j == want || at_split, "{name} T={T} 2b={bi} c-a={di}: j {j}, want {want} (alpha {alpha})");
                }
            }
        }
    }
    check::<10>();
    check::<16>();
    check::<32>();
    check::<64>();
}

/// The exact comparisons of nonnegative terms and reals agree with f64 on a spread of
/// values and exponents (fx32 and fx16; every value exact in f64).
#[test]
fn comparisons_are_exact() {
    macro_rules! check {
        ($t:ty, $words:expr, $mantissas:expr) => {
            let t = t_frac::<$t>();
            let exps = [(0, 0), (3, -2), (-40, 10), (7, 7), (1, 0), (0, 1), (-900, 0), (20, 19)];
            let value = |a: i64, e: i32| a as f64 * 2f64.powi(e - t);
            for a in $words {
                for b in $words {
                    for (ea, eb) in exps {
                        let (wa, wb) = (Wide::<$t> { a: a.into(), e: ea }, Wide::<$t> { a: b.into(), e: eb });
                        let want = value(a.into(), ea).partial_cmp(&value(b.into(), eb)).unwrap();
                        assert_eq!(wide::cmp(&wa, &wb), want, "{a} 2^{ea} vs {b} 2^{eb}");
                    }
                }
            }
            let m = m_frac::<$t>();
            let reals = $mantissas.map(|x| Real::<$t>::new([x], 0));
            for (i, a) in reals.iter().enumerate() {
                for b in &reals {
                    for (ea, eb) in exps {
                        let (ra, rb) = (a.scaled(ea), b.scaled(eb));
                        let v = |r: &Real<$t>| r.v() as f64 * 2f64.powi(r.exponent() - m);
                        let want = v(&ra).partial_cmp(&v(&rb)).unwrap_or(Ordering::Equal);
                        assert_eq!(wide::cmp_reals(&ra, &rb), want, "{i}: {ra:?} vs {rb:?}");
                    }
                }
            }
        };
    }
    check!(
        i32,
        [0i64, 1, 2, 3, 5, 1 << 20, (1 << 20) + 1, (1 << 40) - 1, (1 << 50) + 3, 1 << 56],
        [0i32, 1, 3, 1 << 20, (1 << 29) + 7, (1 << 30) - 1]
    );
    check!(
        i16,
        [0i32, 1, 2, 3, 5, 1 << 10, (1 << 10) + 1, (1 << 20) - 1, (1 << 24) - 3, 1 << 24],
        [0i16, 1, 3, 1 << 8, (1 << 13) + 7, (1 << 14) - 1]
    );
}
