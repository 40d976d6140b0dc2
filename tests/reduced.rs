//! A reduced pipeline gives the same bits as the full one on neutral inputs (b = 0, zero
//! roughness, h not parallel to n, identity rotation, dn = 0): the effects switched off at
//! compile time change nothing but the work done. I1F15 cannot hold the identity's 1.0, so
//! its rotation is not neutral and is left out of its comparison.

use crate::support::fragments;
use footprint_core::math::Block;
use footprint_core::{Aperture, EffectSet, Exact, Fragment, Table, With};
use footprint_sim::convert::{self, HostScalar};
use footprint_sim::formats::Format;
use footprint_sim::fragment::FragmentF64;
use proptest::prelude::*;

fn neutral<S: HostScalar>(f: &FragmentF64, rotation: bool) -> bool {
    let (aperture, _): (Fragment<S>, _) = convert::fragment::<S>(f);
    let mut full = aperture;
    let mut flags = footprint_core::Flags::NONE;
    // h perpendicular to n, no slope, no roughness, dn = 0, identity rotation.
    full.h = convert::block(f.n.normalize().any_orthonormal_vector().to_array(), &mut flags);
    full.b = Block::ZERO;
    full.rough = Block::ZERO;
    full.dn_dx = Block::ZERO;
    full.dn_dy = Block::ZERO;
    let one = S::from_f64(1.0).0;
    let zero = S::from_f64(0.0).0;
    full.rotation = [[one, zero, zero], [zero, one, zero], [zero, zero, one]];
    let reduced = footprint_core::footprint::<S, Aperture, Table<10>>(&aperture);
    let same_table = if rotation {
        footprint_core::footprint::<S, With<true, true, true>, Table<10>>(&full) == reduced
    } else {
        footprint_core::footprint::<S, With<true, true, false>, Table<10>>(&full) == reduced
    };
    let exact_a = footprint_core::footprint::<S, Aperture, Exact>(&aperture);
    let exact_f = footprint_core::footprint::<S, With<true, true, false>, Exact>(&full);
    if !(same_table && exact_a == exact_f) {
        eprintln!("aperture {:?}\nfull     {:?}", exact_a, exact_f);
    }
    same_table && exact_a == exact_f
}

fn reduced_pipeline_is_bit_identical(format: Format) {
    let config = ProptestConfig { cases: 200, ..ProptestConfig::default() };
    let rotation = format != Format::I1f15;
    proptest!(config, |(f in fragments(EffectSet::default()))| {
        let same = footprint_sim::with_format!(format, S => neutral::<S>(&f, rotation));
        prop_assert!(same);
    });
}

crate::format_tests!(reduced_pipeline_is_bit_identical);
