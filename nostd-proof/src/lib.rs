//! Runs every stage of footprint-core on inputs the compiler cannot see (`black_box`), in
//! every effect set and eigenvector mode, for one format at a time.
#![no_std]
#![forbid(unsafe_code)]

use core::hint::black_box;
use footprint_core::math::Block;
use footprint_core::{Aperture, Curved, Exact, Footprint, Fragment, Full, Scalar, Table, With};

/// A fragment whose every mantissa comes through `black_box`.
pub fn opaque_fragment<S: Scalar>(seed: S) -> Fragment<S> {
    let m = |_: u8| black_box(seed);
    let v3 = |i| Block { mantissa: [m(i), m(i + 1), m(i + 2)], exp: black_box(0) };
    Fragment {
        v: v3(0),
        dv_dx: v3(3),
        dv_dy: v3(6),
        n: v3(9),
        dn_dx: v3(12),
        dn_dy: v3(15),
        h: v3(18),
        b: Block { mantissa: [m(21), m(22)], exp: black_box(0) },
        rough: v3(23),
        rotation: [[m(26), m(27), m(28)], [m(29), m(30), m(31)], [m(32), m(33), m(34)]],
        face_size_log2: black_box(9),
        max_aniso_log2: black_box(4),
        pixel_radius: Block { mantissa: [m(35)], exp: black_box(0) },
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
