//! Runs every stage of footprint-core on inputs the compiler cannot see (`black_box`), in
//! every effect set and eigenvector mode, for one format at a time.
#![no_std]
#![deny(unsafe_code)]

use core::hint::black_box;
use fixed::types::{I16F16, I1F15, I32F32, I4F12, I8F24};
use footprint_core::math::Block;
use footprint_core::mixed::{self, Num};
use footprint_core::{Aperture, Curved, Exact, Footprint, Fragment, Full, Scalar, Table, With};

/// A fragment whose every mantissa comes through `black_box`.
pub fn opaque_fragment<S: Scalar>(seed: S) -> Fragment<S> {
    let m = |_: u8| black_box(seed);
    let v3 = |i| Block::from_parts([m(i), m(i + 1), m(i + 2)], black_box(0));
    Fragment {
        v: v3(0),
        dv_dx: v3(3),
        dv_dy: v3(6),
        n: v3(9),
        dn_dx: v3(12),
        dn_dy: v3(15),
        h: v3(18),
        b: Block::from_parts([m(21), m(22)], black_box(0)),
        rough: v3(23),
        rotation: [[m(26), m(27), m(28)], [m(29), m(30), m(31)], [m(32), m(33), m(34)]],
        face_size_log2: black_box(9),
        max_aniso_log2: black_box(4),
        pixel_radius: Block::from_parts([m(35)], black_box(0)),
    }
}

fn consume<S: Scalar>(fp: Footprint<S>) {
    black_box(fp);
    for probe in fp.probes() {
        black_box(probe);
    }
}

/// Every effect set (the four named, and curvature + bump) and every eigenvector mode.
pub fn exercise<S: Scalar>(seed: S) {
    let f = opaque_fragment(seed);
    consume(footprint_core::footprint::<S, Aperture, Table<10>>(&f));
    consume(footprint_core::footprint::<S, Curved, Table<16>>(&f));
    consume(footprint_core::footprint::<S, With<true, true, false>, Table<32>>(&f));
    consume(footprint_core::footprint::<S, With<false, false, true>, Table<64>>(&f));
    consume(footprint_core::footprint::<S, Full, Exact>(&f));
    consume(footprint_core::footprint::<S, Full, Table<10>>(&f));
    black_box(footprint_core::trace::<S, Full, Table<10>>(&f));
}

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

/// The mixed pipeline (decision 39) in every effect set and eigenvector mode.
pub fn exercise_mixed<F: Num>(seed: F) {
    let f = opaque_mixed(seed);
    black_box(mixed::footprint::<F, Aperture, Table<10>>(&f));
    black_box(mixed::footprint::<F, Curved, Table<16>>(&f));
    black_box(mixed::footprint::<F, With<true, true, false>, Table<32>>(&f));
    black_box(mixed::footprint::<F, With<false, false, true>, Table<64>>(&f));
    black_box(mixed::footprint::<F, Full, Exact>(&f));
    black_box(mixed::footprint::<F, Full, Table<10>>(&f));
}

/// Planted faults for the negative controls.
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
}

/// `intmath` on integers the compiler cannot see.
pub fn exercise_intmath() {
    use footprint_core::intmath;
    if let Some(reciprocal) = intmath::Reciprocal::new(black_box(3 << 27)) {
        black_box(reciprocal.quotient(black_box(1 << 40)));
    }
    black_box(intmath::quotient(black_box(-5), black_box(7)));
    black_box(intmath::normalised_inverse(black_box(3 << 30)));
    black_box(intmath::sqrt_floor(black_box(1 << 40)));
}

/// The core in every fixed format, and `intmath`.
pub fn exercise_fixed() {
    exercise_intmath();
    exercise(I32F32::from_bits(1 << 30));
    exercise(I16F16::from_bits(1 << 14));
    exercise(I8F24::from_bits(1 << 22));
    exercise(I4F12::from_bits(1 << 10));
    exercise(I1F15::from_bits(1 << 13));
    exercise_mixed(1i64 << 61);
    exercise_mixed(1i32 << 29);
    exercise_mixed(1i16 << 13);
}

/// The core in every float format.
pub fn exercise_floats() {
    exercise(0.25f64);
    exercise(0.25f32);
    exercise(footprint_core::F32Fast(0.25));
    exercise_mixed(0.25f64);
    exercise_mixed(0.25f32);
    exercise_mixed(footprint_core::F32Fast(0.25));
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
