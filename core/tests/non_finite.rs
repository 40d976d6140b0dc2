//! Float formats: a NaN or infinite value in any input the effect set reads gives the
//! degenerate output flagged `saturated` (method.md 2b), whatever the other inputs; a value
//! in a field the effect set ignores changes nothing. Every scalar of the fragment, each of
//! NaN, +inf and -inf, on random fragments (some with h nearly parallel to n, some with a
//! zero bump), in all eight effect sets and both eigenvector modes, in f32, f64 and f32fast.

use footprint_core::mixed::{self, Block, Num};
use footprint_core::{with_effects, EffectSet, Exact, F32Fast, Flags, Table};

/// The fragment's scalars in a fixed order, for the test to replace one at a time.
fn scalars<F: Num>(f: &mut mixed::Fragment<F>) -> Vec<&mut F> {
    let mut out: Vec<&mut F> = Vec::new();
    for group in [&mut f.v.m, &mut f.dv_dx.m, &mut f.dv_dy.m, &mut f.n.m, &mut f.dn_dx.m, &mut f.dn_dy.m, &mut f.h.m] {
        out.extend(group.iter_mut());
    }
    out.extend(f.b.m.iter_mut());
    out.extend(f.rough.m.iter_mut());
    out.extend(f.rotation.as_flattened_mut().iter_mut());
    out.extend(f.pixel_radius.m.iter_mut());
    out
}

/// Whether effect set `e` reads scalar `i` of [`scalars`]' order.
fn reads(e: EffectSet, i: usize) -> bool {
    match i {
        0..12 => true,         // v, dv/dx, dv/dy, n_I
        12..18 => e.curvature, // dn_I/dx, dn_I/dy
        18..26 => e.bump,      // h, b, rough
        26..35 => e.rotation,  // A
        _ => true,             // rho
    }
}

/// xorshift64.
fn next(r: &mut u64) -> u64 {
    *r ^= *r << 13;
    *r ^= *r >> 7;
    *r ^= *r << 17;
    *r
}

/// A random fragment of values in (-1, 1) (rho and the rotation's diagonal positive, the
/// view ray pointing down): every third has h nearly parallel to n (the frame fallback's
/// neighbourhood), every fifth a zero bump, every seventh a zero n_I, every eleventh a
/// zero v.
fn fragment<F: Num>(r: &mut u64, i: u32, of: fn(f64) -> F) -> mixed::Fragment<F> {
    let mut values = [0.0; 29];
    for x in &mut values {
        *x = (next(r) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
    }
    let v3 = |k: usize| [values[3 * k], values[3 * k + 1], values[3 * k + 2]];
    let (v, dv_dx, dv_dy, n, dn_dx, dn_dy, rough) = (v3(0), v3(1), v3(2), v3(3), v3(4), v3(5), v3(6));
    let h = if i % 3 == 0 { n.map(|c| c * (1.0 + 1e-4 * values[28])) } else { v3(7) };
    let b = if i % 5 == 0 { [0.0; 2] } else { [values[24], values[25]] };
    let rho = 0.01 + values[26].abs();
    let off = values[27];
    let rotation: [[f64; 3]; 3] = core::array::from_fn(|row| {
        core::array::from_fn(|col| if row == col { 0.9 } else { 0.3 * off * (row + 2 * col) as f64 / 6.0 })
    });
    // Degenerate ones too (n_I or v zero: the pipeline returns early).
    let n = if i % 7 == 6 { [0.0; 3] } else { n };
    let v = if i % 11 == 10 { [0.0; 3] } else { [v[0], v[1], -1.0] };
    let block = |x: [f64; 3]| Block::new(x.map(of), 0);
    mixed::Fragment {
        v: block(v),
        dv_dx: block(dv_dx),
        dv_dy: block(dv_dy),
        n: block(n),
        dn_dx: block(dn_dx),
        dn_dy: block(dn_dy),
        h: block(h),
        b: Block::new(b.map(of), 0),
        rough: block(rough),
        rotation: rotation.map(|row| row.map(of)),
        face_size_log2: 8,
        max_aniso_log2: 4,
        pixel_radius: Block::new([of(rho)], 0),
    }
}

fn check<F: Num>(name: &str, of: fn(f64) -> F) {
    let bad = [of(f64::NAN), of(f64::INFINITY), of(f64::NEG_INFINITY)];
    let mut r = 0x9e37_79b9_7f4a_7c15u64;
    let mut cases = 0;
    for i in 0..40 {
        let clean = fragment(&mut r, i, of);
        for bits in 0..8u8 {
            let set = EffectSet { curvature: bits & 1 != 0, bump: bits & 2 != 0, rotation: bits & 4 != 0 };
            let run = |f: &mixed::Fragment<F>, exact: bool| {
                with_effects!(set, E => if exact {
                    mixed::footprint::<F, E, Exact>(f)
                } else {
                    mixed::footprint::<F, E, Table<10>>(f)
                })
            };
            for exact in [false, true] {
                let expected_clean = run(&clean, exact);
                for k in 0..scalars(&mut clean.clone()).len() {
                    for x in bad {
                        let mut f = clean;
                        if let Some(s) = scalars(&mut f).into_iter().nth(k) {
                            *s = x;
                        }
                        let fp = run(&f, exact);
                        if reads(set, k) {
                            let want = mixed::pipeline::degenerate::<F>(8, Flags::SATURATED);
                            assert_eq!(fp, want, "{name} {set:?} exact {exact} fragment {i} scalar {k} = {x:?}");
                            cases += 1;
                        } else {
                            let same = format!("{fp:?}") == format!("{expected_clean:?}");
                            assert!(same, "{name} {set:?} scalar {k} unread but changed: {fp:?}");
                        }
                    }
                }
            }
        }
    }
    assert!(cases > 10_000, "{cases}");
}

#[test]
fn non_finite_f32_inputs_are_degenerate() {
    check::<f32>("f32", |x| x as f32);
}

#[test]
fn non_finite_f64_inputs_are_degenerate() {
    check::<f64>("f64", |x| x);
}

#[test]
fn non_finite_f32fast_inputs_are_degenerate() {
    check::<F32Fast>("f32fast", |x| F32Fast(x as f32));
}
