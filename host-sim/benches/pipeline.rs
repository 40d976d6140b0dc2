//! Median time per fragment of the core: each format at table 10 with every effect, and
//! each table size at the default format (I16F16). `cargo bench -p footprint-sim`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use footprint_core::eigen::Eigenvectors;
use footprint_core::{EffectSet, Fragment, Full};
use footprint_sim::convert::{self, HostScalar};
use footprint_sim::corpus;
use footprint_sim::formats::{Format, TableMode};
use std::hint::black_box;

const BATCH: usize = 256;

fn batch<S: HostScalar>() -> Vec<Fragment<S>> {
    corpus::random_fragments(11, BATCH, EffectSet::FULL).iter().map(|f| convert::fragment::<S>(f).0).collect()
}

fn bench_one<S: HostScalar, V: Eigenvectors>(c: &mut Criterion, name: &str) {
    let frags = batch::<S>();
    let mut group = c.benchmark_group("footprint");
    group.throughput(Throughput::Elements(BATCH as u64));
    group.bench_function(name, |b| {
        b.iter(|| {
            for f in &frags {
                black_box(footprint_core::footprint::<S, Full, V>(black_box(f)));
            }
        })
    });
    group.finish();
}

fn formats(c: &mut Criterion) {
    for format in Format::ALL {
        let name = format!("{}-t10", format.name());
        footprint_sim::with_format!(format, S => bench_one::<S, footprint_core::Table<10>>(c, &name));
    }
    for mode in TableMode::ALL {
        let name = format!("i16f16-t{}", mode.name());
        footprint_sim::with_table!(mode, V => bench_one::<fixed::types::I16F16, V>(c, &name));
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = formats
}
criterion_main!(benches);
