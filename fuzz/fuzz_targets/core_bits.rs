//! The core fed raw bit patterns in each fixed format and in f32 and f64: every mantissa,
//! exponent and size field straight from the fuzzer's bytes (floats: any bit pattern,
//! non-finite included), every effect set and eigenvector mode. Any panic (overflow checks
//! are on) is a finding.
#![no_main]

use fixed::types::{I16F16, I1F15, I32F32, I4F12, I8F24};
use footprint_core::math::Block;
use footprint_core::{Exact, Fragment, Full, Scalar, Table, With};
use libfuzzer_sys::fuzz_target;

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

/// A fragment whose every mantissa, exponent and size comes from the input words.
fn fragment<S: Scalar>(w: &impl Fn(usize) -> u64, m: impl Fn(u64) -> S) -> Fragment<S> {
    let e = |i: usize| w(100 + i) as i32;
    let v3 = |i: usize, exp: i32| Block::from_parts([m(w(i)), m(w(i + 1)), m(w(i + 2))], exp);
    Fragment {
        v: v3(0, e(0)),
        dv_dx: v3(3, e(1)),
        dv_dy: v3(6, e(2)),
        n: v3(9, e(3)),
        dn_dx: v3(12, e(4)),
        dn_dy: v3(15, e(5)),
        h: v3(18, e(6)),
        b: Block::from_parts([m(w(21)), m(w(22))], e(7)),
        rough: v3(23, e(8)),
        rotation: [[m(w(26)), m(w(27)), m(w(28))], [m(w(29)), m(w(30)), m(w(31))], [m(w(32)), m(w(33)), m(w(34))]],
        face_size_log2: w(36) as u32,
        max_aniso_log2: (w(36) >> 32) as u32,
        pixel_radius: Block::from_parts([m(w(35))], e(9)),
    }
}

fn exercise<S: Scalar>(f: &Fragment<S>) {
    let fp = footprint_core::footprint::<S, Full, Table<10>>(f);
    for probe in fp.probes().take(64) {
        std::hint::black_box(probe);
    }
    std::hint::black_box(footprint_core::footprint::<S, With<true, false, false>, Exact>(f));
    std::hint::black_box(footprint_core::footprint::<S, With<false, true, false>, Table<64>>(f));
}

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else { return };
    let w = words(rest);
    match which % 7 {
        0 => exercise(&fragment(&w, |x| I16F16::from_bits(x as i32))),
        1 => exercise(&fragment(&w, |x| I8F24::from_bits(x as i32))),
        2 => exercise(&fragment(&w, |x| I32F32::from_bits(x as i64))),
        3 => exercise(&fragment(&w, |x| I4F12::from_bits(x as i16))),
        4 => exercise(&fragment(&w, |x| I1F15::from_bits(x as i16))),
        5 => exercise(&fragment(&w, |x| f32::from_bits(x as u32))),
        _ => exercise(&fragment(&w, f64::from_bits)),
    }
});
