//! Instructions per call of `footprint_core::intmath` next to the plain operations it
//! replaces (`i64 /`: `__aeabi_ldivmod` on the M4F, `__divdi3` on RV32; `u64::isqrt`), on
//! [`N`] deterministic inputs of the fixed-point format's domain: numerators `|a| < 2^61`,
//! divisors in `[2^28, 2^29)`, squares below `2^62`. Each call is its own window (inputs
//! and result through `black_box`), net of the empty window. Prints
//! `intmath TARGET OPERATION MEDIAN MIN MAX` per operation and
//! `intmath TARGET mismatches K` (results that differ from the plain operations'; 0 expected).
//! Built only into the `intmath` images (`firmware/intmath-costs`).

use crate::{count, emit, overhead, sort, Counter, N};
use core::hint::black_box;
use footprint_core::intmath::{sqrt_floor, Reciprocal};

/// splitmix64.
fn next(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The measured operations, in the order printed.
pub const OPERATIONS: [&str; 5] = ["i64-div", "reciprocal-new", "reciprocal-quotient", "u64-isqrt", "sqrt-floor"];

/// The inputs: numerator, divisor, radicand.
pub fn inputs() -> [(i64, i32, u64); N] {
    let mut state = 0x0069_6e74_6d61_7468; // "intmath"
    let mut all = [(0, 0, 0); N];
    for slot in all.iter_mut() {
        let a = (next(&mut state) as i64) >> 3; // |a| < 2^61
        let d = (1 << 28) | (next(&mut state) as i32 & ((1 << 28) - 1));
        let s = next(&mut state) >> 2; // < 2^62
        *slot = (a, d, s);
    }
    all
}

/// Median, least and most instructions of one call per input, net of the empty window.
fn measure<C: Counter>(c: &mut C, empty: u32, mut call: impl FnMut(&mut C, usize) -> Option<u32>) -> Option<[u32; 3]> {
    let mut counts = [0u32; N];
    for (i, slot) in counts.iter_mut().enumerate() {
        *slot = call(c, i)?.saturating_sub(empty);
    }
    sort(&mut counts);
    Some([counts[N / 2], counts[0], counts[N - 1]])
}

/// Measures and prints every operation; `true` if every result equals the plain one.
pub fn run<C: Counter>(c: &mut C, target: &str, out: &mut dyn FnMut(&str)) -> bool {
    let empty = overhead(c);
    let all = inputs();
    let mut mismatches = 0u32;
    for (a, d, s) in all {
        let want = (a / d as i64).clamp(i32::MIN as i64, i32::MAX as i64) as i32;
        mismatches += (Reciprocal::new(d).map(|r| r.quotient(a).0) != Some(want)) as u32;
        mismatches += (sqrt_floor(s) as u64 != s.isqrt()) as u32;
    }
    let reciprocals = all.map(|(_, d, _)| Reciprocal::new(d));
    let rows: [(&str, Option<[u32; 3]>); 5] = [
        (
            OPERATIONS[0],
            measure(c, empty, |c, i| {
                count(c, || {
                    black_box(black_box(all[i].0) / black_box(all[i].1 as i64));
                })
            }),
        ),
        (
            OPERATIONS[1],
            measure(c, empty, |c, i| {
                count(c, || {
                    black_box(Reciprocal::new(black_box(all[i].1)));
                })
            }),
        ),
        (
            OPERATIONS[2],
            measure(c, empty, |c, i| {
                let r = reciprocals[i];
                count(c, || {
                    if let Some(r) = black_box(r) {
                        black_box(r.quotient(black_box(all[i].0)));
                    }
                })
            }),
        ),
        (
            OPERATIONS[3],
            measure(c, empty, |c, i| {
                count(c, || {
                    black_box(black_box(all[i].2).isqrt());
                })
            }),
        ),
        (
            OPERATIONS[4],
            measure(c, empty, |c, i| {
                count(c, || {
                    black_box(sqrt_floor(black_box(all[i].2)));
                })
            }),
        ),
    ];
    for (name, row) in rows {
        match row {
            Some([median, least, most]) => emit(out, format_args!("intmath {target} {name} {median} {least} {most}")),
            None => emit(out, format_args!("intmath {target} {name} wrapped")),
        }
    }
    emit(out, format_args!("intmath {target} mismatches {mismatches}"));
    out("done\n");
    mismatches == 0
}
