//! A reduced pipeline gives the same bits as the full one on neutral inputs (b = 0, zero
//! roughness, h not parallel to n, identity rotation, dn = 0): the effects switched off at
//! compile time change nothing but the work done. I1F15 cannot hold the identity's 1.0, so
//! its rotation is not neutral and is left out of its comparison.

use crate::support::{config, fragments};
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
    let config = config(200);
    let rotation = format != Format::I1f15;
    proptest!(config, |(f in fragments(EffectSet::default()))| {
        let same = footprint_sim::with_format!(format, S => neutral::<S>(&f, rotation));
        prop_assert!(same);
    });
}

/// The fragment proptest found (committed in reduced.proptest-regressions, kept here so it
/// runs wherever the file is not found): in I4F12 a derivative of the ray floors to a
/// mantissa of -1, which a renormalisation by magnitude shifted once more, so the identity
/// rotation lost a bit (decision 36).
fn floored_to_minus_one(format: Format) {
    let mut f = FragmentF64::new(
        glam::DVec3::new(17.32898648030619, -52.155667705801164, 22.681156724245724),
        glam::DVec3::new(23.340508725526234, 16.316670638368237, -55.01470300576377),
    );
    f.dv_dx = glam::DVec3::new(-0.08625587385043058, -0.13706884952835732, -0.24929021767977722);
    f.dv_dy = glam::DVec3::new(-0.2709725776365429, -0.03975357290336718, 0.11561606084789404);
    f.face_size = 64;
    f.max_aniso = 1;
    f.pixel_radius = 1.0656733751754843;
    let rotation = format != Format::I1f15;
    assert!(footprint_sim::with_format!(format, S => neutral::<S>(&f, rotation)));
}

crate::format_tests!(reduced_pipeline_is_bit_identical, floored_to_minus_one);
