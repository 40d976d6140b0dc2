//! Measures each format's error against the f64 reference on a random corpus with every
//! effect (exact eigenvectors, so only arithmetic is measured):
//! `cargo run --release -p footprint-sim --example error_bounds [COUNT] [SEED]`.
//! Fragments where the reference's face differs (ties at an edge) are counted, not dropped.

use footprint_core::EffectSet;
use footprint_sim::numeric::compare::{compare, quantile};
use footprint_sim::numeric::corpus::random_fragments;
use footprint_sim::numeric::formats::{self, Format, TableMode};
use footprint_sim::numeric::reference;

fn main() {
    let mut args = std::env::args().skip(1);
    let count: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(20_000);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let corpus = random_fragments(seed, count, EffectSet::FULL);
    let refs: Vec<_> = corpus.iter().map(reference::footprint).collect();
    println!("{count} fragments, seed {seed}, all effects, exact eigenvectors");
    println!("| format | K rel max | K rel p99 | axes rel max | uv max | lod max | angle max (deg) | abs(r1) - 1 max | faces differ | saturated |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for format in Format::ALL {
        let (mut k, mut axes, mut uv, mut lod, mut angle, mut unit) = (vec![], vec![], vec![], vec![], vec![], vec![]);
        let (mut faces, mut saturated) = (0, 0);
        for (f, r) in corpus.iter().zip(&refs) {
            let fp = formats::evaluate(f, EffectSet::FULL, format, TableMode::Exact);
            saturated += (fp.flags & 1) as usize;
            let e = compare(&fp, r);
            if e.face_mismatch {
                faces += 1;
                continue;
            }
            k.push(e.k_rel);
            axes.push(e.axes_rel);
            uv.push(e.uv_abs);
            lod.push(e.lod_abs);
            angle.extend(e.angle_deg);
            unit.push((fp.major[0].hypot(fp.major[1]) - 1.0).abs());
        }
        println!(
            "| {} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {} | {} |",
            format.name(),
            quantile(&mut k, 1.0),
            quantile(&mut k, 0.99),
            quantile(&mut axes, 1.0),
            quantile(&mut uv, 1.0),
            quantile(&mut lod, 1.0),
            quantile(&mut angle, 1.0),
            quantile(&mut unit, 1.0),
            faces,
            saturated
        );
    }
}
