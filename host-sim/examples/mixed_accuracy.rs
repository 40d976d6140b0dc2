//! The mixed pipeline's formats (decision 39) beside the formats they succeed, on the
//! accuracy study's scene corpus (every 13th hit pixel of each built-in scene, each scene's
//! own effect set): `cargo run --release -p footprint-sim --example mixed_accuracy`.

use footprint_sim::accuracy::{accuracy, accuracy_mixed, corpus, Accuracy};
use footprint_sim::formats::TableMode;
use footprint_sim::mixed::MixedFormat;

fn row(name: &str, mode: TableMode, a: &Accuracy) {
    println!(
        "| {name} | {} | {:.2e} | {:.2e} | {:.3} | {:.3} | {:.2e} | {:.1} % | {:.2} % |",
        mode.name(),
        a.lod[1],
        a.lod[0],
        a.angle[0],
        a.angle[1],
        a.k_rel_p99,
        100.0 * a.probe_disagreement,
        100.0 * a.flag_rates[0]
    );
}

fn main() -> Result<(), String> {
    let c = corpus(2026, 0, 13)?;
    println!("{} scene fragments (accuracy study corpus, stride 13)", c.scenes.len());
    println!(
        "| format | table | lod p99 | lod max | angle p99 (deg) | angle max | K rel p99 | N differs | saturated |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for mode in [TableMode::Table(10), TableMode::Exact] {
        for m in [MixedFormat::F32, MixedFormat::Fx64, MixedFormat::Fx32, MixedFormat::Fx16] {
            for old in m.succeeds() {
                row(old.name(), mode, &accuracy(&c.scenes, *old, mode));
            }
            row(m.name(), mode, &accuracy_mixed(&c.scenes, m, mode));
        }
    }
    Ok(())
}
