//! The `footprint` command line.
use footprint_sim::formats::{evaluate, effects_of, Format, TableMode};
use footprint_sim::fragment::FragmentF64;
fn main() {
    let f = FragmentF64::new(glam::DVec3::new(100.0, 50.0, -800.0), glam::DVec3::new(0.2, 0.1, 1.0));
    let mut f = f;
    f.dn_dx = glam::DVec3::new(0.001, 0.0, 0.0);
    f.dn_dy = glam::DVec3::new(0.0, 0.001, 0.0);
    for fmt in Format::ALL {
        println!("{} {:?}", fmt.name(), evaluate(&f, effects_of(&f), fmt, TableMode::Exact));
    }
    println!("ref {:?}", footprint_sim::reference::footprint(&f));
}
