//! Runs every stage of footprint-core's pipeline (the mixed pipeline, decisions 39 and 42) on
//! inputs the compiler cannot see (`black_box`), in every effect set and eigenvector mode,
//! for one format at a time. The entry points the binaries call are `#[inline]` or generic:
//! compiled in each binary, not also in this library, which each negative control's
//! feature set rebuilds (28 s each otherwise).
#![no_std]
#![deny(unsafe_code)]

use core::hint::black_box;
use core::mem::size_of;
use footprint_core::mixed::pipeline::{Sink, Stage};
use footprint_core::mixed::wide::Wide;
use footprint_core::mixed::{self, Num};
use footprint_core::{Aperture, Curved, Exact, Exponent, F32Fast, Full, Table, With};

/// Whether format `F`'s blocks and wide terms hold their values alone: no exponent carried,
/// none stored.
const fn carries_no_exponent<F: Num>() -> bool {
    !<F::Exp as Exponent>::CARRIED
        && size_of::<F::Exp>() == 0
        && size_of::<mixed::Block<F, 3>>() == 3 * size_of::<F>()
        && size_of::<Wide<F>>() == size_of::<F::Acc>()
}

// Issue 10: a float pipeline that regains a per-vector exponent, or a fixed format of 32
// bits or less whose sums leave 64 bits, fails this crate's build (that fx32 and fx16 code
// computes nothing else in i128 either is nostd-proof/check's test of proof-narrow's IR).
const _: () = assert!(
    carries_no_exponent::<f32>() && carries_no_exponent::<F32Fast>() && carries_no_exponent::<f64>(),
    "a float pipeline carries an exponent"
);
const _: () = assert!(
    size_of::<mixed::Block<f32, 3>>() == 12
        && size_of::<mixed::Block<F32Fast, 3>>() == 12
        && size_of::<mixed::Block<f64, 3>>() == 24,
    "a float block holds more than its values"
);
const _: () = assert!(
    size_of::<<i32 as Num>::Acc>() == 8 && size_of::<<i16 as Num>::Acc>() == 4,
    "fx32 or fx16 sums in more than 64 bits"
);
// Negative control: fx32 carries an exponent, so this must fail the build.
#[cfg(feature = "planted-exponent")]
const _: () = assert!(carries_no_exponent::<i32>(), "a float pipeline carries an exponent");

/// A mixed-pipeline fragment whose every mantissa and exponent comes through `black_box`.
pub fn opaque_mixed<F: Num>(seed: F) -> mixed::Fragment<F> {
    let m = |_: u8| black_box(seed);
    let v3 = |i| mixed::Block::new([m(i), m(i + 1), m(i + 2)], black_box(i as i32 - 20));
    mixed::Fragment {
        v: v3(0),
        dv_dx: v3(3),
        dv_dy: v3(6),
        n: v3(9),
        dn_dx: v3(12),
        dn_dy: v3(15),
        h: v3(18),
        b: mixed::Block::new([m(21), m(22)], black_box(0)),
        rough: v3(23),
        rotation: [[m(26), m(27), m(28)], [m(29), m(30), m(31)], [m(32), m(33), m(34)]],
        face_size_log2: black_box(9),
        max_aniso_log2: black_box(4),
        pixel_radius: mixed::Block::new([m(35)], black_box(0)),
    }
}

/// A sink that builds and keeps every stage `trace` tells.
pub struct Kept(pub u32);

impl<F: Num> Sink<F> for Kept {
    #[inline(always)]
    fn put(&mut self, stage: impl FnOnce() -> Stage<F>) {
        black_box(stage());
        self.0 = self.0.wrapping_add(1);
    }
}

/// The mixed pipeline in every effect set (curvature, bump and rotation each on or off),
/// every eigenvector mode, and `trace` into a sink that keeps every stage.
pub fn exercise_mixed_all<F: Num>(seed: F) {
    let f = opaque_mixed(seed);
    black_box(mixed::footprint::<F, Aperture, Table<10>>(&f));
    black_box(mixed::footprint::<F, Curved, Table<16>>(&f));
    black_box(mixed::footprint::<F, With<false, true, false>, Table<32>>(&f));
    black_box(mixed::footprint::<F, With<false, false, true>, Table<64>>(&f));
    black_box(mixed::footprint::<F, With<true, true, false>, Exact>(&f));
    black_box(mixed::footprint::<F, With<true, false, true>, Table<10>>(&f));
    black_box(mixed::footprint::<F, With<false, true, true>, Exact>(&f));
    black_box(mixed::footprint::<F, Full, Exact>(&f));
    black_box(mixed::footprint::<F, Full, Table<10>>(&f));
    let mut kept = Kept(0);
    black_box(mixed::pipeline::trace::<F, Full, Table<10>, _>(&f, &mut kept));
    black_box(mixed::pipeline::trace::<F, Full, Exact, _>(&f, &mut kept));
    black_box(kept.0);
}

/// The mixed pipeline in the fixed formats of 32 bits or less alone (fx32, fx16): its code
/// must compute nothing in i128 (decision 39).
#[inline]
pub fn exercise_narrow() {
    exercise_mixed_all(1i32 << 29);
    exercise_mixed_all(1i16 << 13);
}

/// The same in fx64, whose sums are i128: the i128 check's positive control.
#[inline]
pub fn exercise_fx64() {
    exercise_mixed_all(1i64 << 61);
}

/// Planted faults for the negative controls.
#[inline]
pub fn planted() {
    #[cfg(feature = "planted-panic")]
    {
        let table = [1u8, 2, 3];
        black_box(table[black_box(7usize)]);
    }
    #[cfg(feature = "planted-float")]
    {
        black_box(black_box(1.5f32) * black_box(2.5f32) + black_box(0.5f32));
    }
    #[cfg(feature = "planted-i128")]
    {
        black_box((black_box(3i128) * black_box(5i128)) << black_box(7u32));
    }
}

/// `intmath` on integers the compiler cannot see.
#[inline]
pub fn exercise_intmath() {
    use footprint_core::intmath;
    if let Some(reciprocal) = intmath::Reciprocal::new(black_box(3 << 27)) {
        black_box(reciprocal.quotient(black_box(1 << 40)));
    }
    black_box(intmath::normalised_inverse(black_box(3 << 30)));
    black_box(intmath::sqrt_floor(black_box(1 << 40)));
}

/// The core in every fixed format (fx64, fx32, fx16), and `intmath`.
#[inline]
pub fn exercise_fixed() {
    exercise_intmath();
    exercise_mixed_all(1i64 << 61);
    exercise_mixed_all(1i32 << 29);
    exercise_mixed_all(1i16 << 13);
}

/// The core in every float format (f64, f32, f32fast).
#[inline]
pub fn exercise_floats() {
    exercise_mixed_all(0.25f64);
    exercise_mixed_all(0.25f32);
    exercise_mixed_all(F32Fast(0.25));
}

/// Calls a function that is never defined: any panic path left after optimisation fails
/// the release link (the bins' panic handler).
#[allow(unsafe_code)]
pub fn unreachable_panic() -> ! {
    extern "C" {
        /// Never defined.
        fn footprint_core_has_a_reachable_panic() -> !;
    }
    // SAFETY: never linked; a binary that reaches this does not link at all.
    unsafe { footprint_core_has_a_reachable_panic() }
}
