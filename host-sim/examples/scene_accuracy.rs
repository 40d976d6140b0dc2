//! Each format's accuracy on the accuracy study's scene corpus (every 13th hit pixel of each
//! built-in scene, each scene's own effect set), at table 10 and exact:
//! `cargo run --release -p footprint-sim --example scene_accuracy`.

use footprint_sim::commands::accuracy::{accuracy, corpus};
use footprint_sim::numeric::formats::{Format, TableMode};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let c = corpus(2026, 0, 13)?;
    println!("{} scene fragments (accuracy study corpus, stride 13)", c.scenes.len());
    println!(
        "| format | table | lod p99 | lod max | angle p99 (deg) | angle max | K rel p99 | N differs | saturated |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for mode in [TableMode::Table10, TableMode::Exact] {
        for format in Format::ALL {
            let a = accuracy(&c.scenes, format, mode);
            println!(
                "| {} | {} | {:.2e} | {:.2e} | {:.3} | {:.3} | {:.2e} | {:.1} % | {:.2} % |",
                format.name(),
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
    }
    Ok(())
}
