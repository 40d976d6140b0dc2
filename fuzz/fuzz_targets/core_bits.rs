//! The core fed raw bit patterns: every mantissa, exponent and size field straight from the
//! fuzzer's bytes (floats: any bit pattern, non-finite included). Any panic (overflow checks
//! are on) is a finding. The pipeline is the mixed one (decisions 39 and 42,
//! `footprint_core::mixed`); the first byte picks its format (fx16, fx32, fx64, f32, f64,
//! f32fast: byte % 6) and whether blocks go in as the input gives them (unnormalised) or as
//! `Block::new` normalises them, the form the pipeline documents (byte / 6 % 2): it must not
//! panic on either. Every effect set runs, each with one of the eigenvector modes table 10,
//! table 64 and exact, through `footprint` and through `trace` with a sink that builds,
//! keeps and counts every stage; the traced footprint must equal the untraced one.
#![no_main]

use footprint_core::mixed::pipeline::{Sink, Stage};
use footprint_core::mixed::{self, Eigenvectors, Num};
use footprint_core::{Aperture, Curved, Effects, Exact, Exponent, F32Fast, Full, Table, With};
use libfuzzer_sys::fuzz_target;
use std::hint::black_box;

/// The input as little-endian 64-bit words, zero past its end.
fn words(data: &[u8]) -> impl Fn(usize) -> u64 + '_ {
    move |i| {
        let mut b = [0u8; 8];
        let start = (i * 8).min(data.len());
        let end = (start + 8).min(data.len());
        b[..end - start].copy_from_slice(&data[start..end]);
        u64::from_le_bytes(b)
    }
}

/// A mixed block of raw mantissas and exponent: as given, or normalised by `Block::new`.
fn mixed_block<F: Num, const N: usize>(m: [F; N], e: i32, normalise: bool) -> mixed::Block<F, N> {
    if normalise {
        mixed::Block::new(m, e)
    } else {
        mixed::Block { m, e: F::Exp::new(e) }
    }
}

/// A mixed-pipeline fragment from the input words: the mantissas (their low bits, or a
/// float's bit pattern) from words 0-35, the exponents (raw i32) from words 100-109, the
/// sizes (raw) from word 36.
fn mixed_fragment<F: Num>(w: &impl Fn(usize) -> u64, m: impl Fn(u64) -> F, normalise: bool) -> mixed::Fragment<F> {
    let e = |i: usize| w(100 + i) as i32;
    let v3 = |i: usize, exp: i32| mixed_block([m(w(i)), m(w(i + 1)), m(w(i + 2))], exp, normalise);
    mixed::Fragment {
        v: v3(0, e(0)),
        dv_dx: v3(3, e(1)),
        dv_dy: v3(6, e(2)),
        n: v3(9, e(3)),
        dn_dx: v3(12, e(4)),
        dn_dy: v3(15, e(5)),
        h: v3(18, e(6)),
        b: mixed_block([m(w(21)), m(w(22))], e(7), normalise),
        rough: v3(23, e(8)),
        rotation: [[m(w(26)), m(w(27)), m(w(28))], [m(w(29)), m(w(30)), m(w(31))], [m(w(32)), m(w(33)), m(w(34))]],
        face_size_log2: w(36) as u32,
        max_aniso_log2: (w(36) >> 32) as u32,
        pixel_radius: mixed_block([m(w(35))], e(9), normalise),
    }
}

/// A sink that builds, keeps (`black_box`) and counts every stage `trace` tells.
struct Stages(usize);

impl<F: Num> Sink<F> for Stages {
    fn put(&mut self, stage: impl FnOnce() -> Stage<F>) {
        black_box(stage());
        self.0 += 1;
    }
}

/// One effect set and mode: `footprint`, and `trace` into [`Stages`], which must agree.
fn mixed_run<F: Num, E: Effects, V: Eigenvectors>(f: &mixed::Fragment<F>) {
    let plain = mixed::footprint::<F, E, V>(f);
    let mut stages = Stages(0);
    let traced = mixed::pipeline::trace::<F, E, V, _>(f, &mut stages);
    black_box(stages.0);
    // Float outputs are finite (a run that overflows is saturated), so `==` is exact here.
    assert_eq!(plain, traced, "trace and footprint disagree");
    black_box(plain);
}

/// The mixed pipeline in format `F`: every effect set (aperture always on; curvature, bump,
/// rotation each on or off), each with one eigenvector mode, so that each mode meets several
/// sets (the cross product of sets and modes tripled the target's build time, to 80 s).
fn mixed_exercise<F: Num>(w: &impl Fn(usize) -> u64, m: impl Fn(u64) -> F, normalise: bool) {
    let f = mixed_fragment(w, m, normalise);
    mixed_run::<F, Aperture, Table<10>>(&f);
    mixed_run::<F, Curved, Table<64>>(&f);
    mixed_run::<F, With<false, true, false>, Exact>(&f);
    mixed_run::<F, With<false, false, true>, Table<64>>(&f);
    mixed_run::<F, With<true, true, false>, Table<10>>(&f);
    mixed_run::<F, With<true, false, true>, Exact>(&f);
    mixed_run::<F, With<false, true, true>, Table<10>>(&f);
    mixed_run::<F, Full, Exact>(&f);
}

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else { return };
    let w = words(rest);
    // Every selector byte: the format (6), then raw or normalised blocks.
    let normalise = which / 6 % 2 == 1;
    match which % 6 {
        0 => mixed_exercise(&w, |x| x as i16, normalise),
        1 => mixed_exercise(&w, |x| x as i32, normalise),
        2 => mixed_exercise(&w, |x| x as i64, normalise),
        3 => mixed_exercise(&w, |x| f32::from_bits(x as u32), normalise),
        4 => mixed_exercise(&w, f64::from_bits, normalise),
        _ => mixed_exercise(&w, |x| F32Fast(f32::from_bits(x as u32)), normalise),
    }
});
