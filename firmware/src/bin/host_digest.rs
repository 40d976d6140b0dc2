//! The batch on the host (std): the same `result` lines as the firmware images, from the
//! same library code, for `firmware/run` to compare against.
//! `host-digest --show` prints a readable summary of the i16f16 and f64 results instead.

use footprint_core::{Aperture, Effects, Scalar};
use footprint_firmware::{raw_fragment, CurvedBump, Eig, Formats, NoCounter, N};
use std::io::Write;

fn show<S: Scalar, E: Effects>(label: &str) {
    for i in 0..N {
        let fp = footprint_core::footprint::<S, E, Eig>(&raw_fragment(i).to::<S>());
        let flags: Vec<_> = fp.flags.names().collect();
        println!(
            "{label} {i:2} face {} uv {:?} axes {:?}*2^{} probes {} lod {:?} flags {:?}",
            fp.face.name(),
            fp.uv,
            fp.axes.mantissa,
            fp.axes.exponent(),
            fp.assembly.probes,
            fp.assembly.lod,
            flags
        );
    }
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("--show") {
        show::<fixed::types::I16F16, Aperture>("i16f16 aperture");
        show::<f64, Aperture>("f64 aperture");
        show::<fixed::types::I16F16, CurvedBump>("i16f16 curvature+bump");
        show::<f64, CurvedBump>("f64 curvature+bump");
        return;
    }
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    footprint_firmware::run(&mut NoCounter, "host", Formats { f32: true, f64: true }, &mut |line: &str| {
        out.write_all(line.as_bytes()).expect("stdout");
    });
    out.flush().expect("stdout");
}
