//! Median time per fragment of the pipeline alone: each format at table 10 with every effect
//! (f64, f32, f32fast, fx64, fx32, fx16), and each table size at the default fixed format
//! (fx32). The loop timed is `accuracy::measured`, the one callgrind counts
//! for the study, on the same 64 fragments (`accuracy::cost_fragments`), converted to the
//! format before timing starts. For figures comparable with the study's instruction counts,
//! build as the study's measurement build does (fat LTO, one codegen unit):
//! `CARGO_PROFILE_BENCH_LTO=fat CARGO_PROFILE_BENCH_CODEGEN_UNITS=1 cargo bench -p footprint-sim`.

// criterion_group! defines an undocumented `pub fn benches`.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use footprint_core::mixed::{self, Eigenvectors};
use footprint_core::{EffectSet, Full};
use footprint_sim::commands::accuracy::{cost_fragments, measured};
use footprint_sim::numeric::convert::{self, HostNum};
use footprint_sim::numeric::formats::{Format, TableMode};

fn bench_one<F: HostNum, V: Eigenvectors>(c: &mut Criterion, name: &str) {
    let frags: Vec<mixed::Fragment<F>> =
        cost_fragments(EffectSet::FULL).iter().map(|f| convert::fragment::<F>(f).0).collect();
    let mut group = c.benchmark_group("footprint");
    // scripts/merge-costs divides the median by this count.
    group.throughput(Throughput::Elements(frags.len() as u64));
    group.bench_function(name, |b| b.iter(|| measured::<F, Full, V>(&frags, frags.len())));
    group.finish();
}

fn formats(c: &mut Criterion) {
    for format in Format::ALL {
        let name = format!("{}-t10", format.name());
        footprint_sim::with_format!(format, F => bench_one::<F, footprint_core::Table<10>>(c, &name));
    }
    for mode in TableMode::ALL.into_iter().filter(|m| *m != TableMode::Table10) {
        let name = format!("fx32-t{}", mode.name());
        footprint_sim::footprint_core::with_table!(mode, V => bench_one::<i32, V>(c, &name));
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = formats
}
criterion_main!(benches);
