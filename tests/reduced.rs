//! A reduced pipeline gives the same bits as the full one on neutral inputs (b = 0, zero
//! roughness, h not parallel to n, dn = 0): the effects switched off at compile time change
//! nothing but the work done. An identity rotation is not neutral since decision 41: with
//! rotation the face Jacobian `P = J0 A` is rounded to words @(M-1), where the pipeline
//! without rotation projects with `J0` exactly (decision 42).

use crate::support::{config, fragments};
use footprint_core::mixed::{self, Block};
use footprint_core::{Aperture, EffectSet, Exact, Table, With};
use footprint_sim::numeric::convert::{self, HostNum};
use footprint_sim::numeric::formats::Format;
use footprint_sim::numeric::fragment::FragmentF64;
use proptest::prelude::*;

fn neutral<F: HostNum>(f: &FragmentF64) -> bool {
    let (aperture, _) = convert::fragment::<F>(f);
    let mut full = aperture;
    let mut flags = footprint_core::Flags::NONE;
    // h perpendicular to n, no slope, no roughness, dn = 0.
    full.h = convert::block(f.n.normalize().any_orthonormal_vector().to_array(), &mut flags);
    full.b = Block::ZERO;
    full.rough = Block::ZERO;
    full.dn_dx = Block::ZERO;
    full.dn_dy = Block::ZERO;
    let reduced = mixed::footprint::<F, Aperture, Table<10>>(&aperture);
    let same_table = mixed::footprint::<F, With<true, true, false>, Table<10>>(&full) == reduced;
    let exact_a = mixed::footprint::<F, Aperture, Exact>(&aperture);
    let exact_f = mixed::footprint::<F, With<true, true, false>, Exact>(&full);
    if !(same_table && exact_a == exact_f) {
        eprintln!("aperture {:?}\nfull     {:?}", exact_a, exact_f);
    }
    same_table && exact_a == exact_f
}

fn reduced_pipeline_is_bit_identical(format: Format) {
    proptest!(config(200), |(f in fragments(EffectSet::default()))| {
        let same = footprint_sim::with_format!(format, F => neutral::<F>(&f));
        prop_assert!(same);
    });
}

/// The fragment proptest found in the pipeline decision 42 replaced (committed in
/// reduced.proptest-regressions, kept here so it runs wherever the file is not found): a
/// derivative of the ray floored to a mantissa of -1, which a renormalisation by magnitude
/// shifted once more (decision 36).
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
    assert!(footprint_sim::with_format!(format, F => neutral::<F>(&f)));
}

crate::format_tests!(reduced_pipeline_is_bit_identical, floored_to_minus_one);
