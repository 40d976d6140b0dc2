//! The batch on the host (std): the same `result` lines as the firmware images, from the
//! same library code, for `firmware/run` to compare against.
//! `host-digest --show` prints a readable summary of the fx32 and f64 results instead;
//! `host-digest --pipelines` prints `pipeline FORMAT EFFECTS TABLE TYPE` per measured pipeline
//! (in the order the images run them), the type whose `Pipeline::footprint` entry
//! `firmware/run` sizes in the images.

use footprint_core::mixed::{self, Num};
use footprint_core::{Aperture, Effects, Full};
use footprint_firmware::{each_pipeline, raw_fragment, Eig, Formats, NoCounter, Pipeline, Visit, N};
use std::io::Write;

/// Prints each pipeline's labels and type name.
struct List;

impl Visit for List {
    fn visit<P: Pipeline>(&mut self) -> bool {
        println!("pipeline {} {} {} {}", P::FORMAT, P::EFFECTS, P::TABLE, std::any::type_name::<P>());
        true
    }
}

fn show<F: Num, E: Effects>() {
    let label = format!("{} {}", F::NAME, E::SET);
    for i in 0..N {
        let fp = mixed::footprint::<F, E, Eig>(&raw_fragment(i).to::<F>());
        let flags: Vec<_> = fp.flags.names().collect();
        println!(
            "{label} {i:2} face {} uv {:?} axes {:?}*2^{} probes {} lod {:?} flags {:?}",
            fp.face.name(),
            fp.uv,
            fp.axes.m,
            fp.axes.exponent(),
            fp.probes,
            fp.lod,
            flags
        );
    }
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("--show") {
        show::<i32, Aperture>();
        show::<f64, Aperture>();
        show::<i32, Full>();
        show::<f64, Full>();
        return;
    }
    let all = Formats { f32: true, f64: true };
    if std::env::args().nth(1).as_deref() == Some("--pipelines") {
        each_pipeline(&mut List, all);
        return;
    }
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    footprint_firmware::run(&mut NoCounter, "host", all, &mut |line: &str| {
        out.write_all(line.as_bytes()).expect("stdout");
    });
    out.flush().expect("stdout");
}
