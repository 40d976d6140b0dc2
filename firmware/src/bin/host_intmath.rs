//! `footprint_core::intmath` and the plain operations on the host, for callgrind
//! (`firmware/intmath-costs`): `host-intmath OPERATION CALLS` makes CALLS calls of one
//! operation on the same inputs as the firmware images (inputs and results through
//! `black_box`); two runs, CALLS and 2 CALLS, differenced, give instructions per call.
//! `host-intmath time` prints nanoseconds per call of each operation instead.

use footprint_core::intmath::{sqrt_floor, Reciprocal};
use footprint_firmware::intmath_costs::{inputs, OPERATIONS};
use std::hint::black_box;
use std::time::Instant;

/// `calls` calls of `operation`, cycling through the inputs.
fn run(operation: &str, calls: usize) -> Option<()> {
    let all = inputs();
    let reciprocals = all.map(|(_, d, _)| Reciprocal::new(d));
    let n = all.len();
    match operation {
        "i64-div" => (0..calls).for_each(|i| {
            black_box(black_box(all[i % n].0) / black_box(all[i % n].1 as i64));
        }),
        "reciprocal-new" => (0..calls).for_each(|i| {
            black_box(Reciprocal::new(black_box(all[i % n].1)));
        }),
        "reciprocal-quotient" => (0..calls).for_each(|i| {
            if let Some(r) = black_box(reciprocals[i % n]) {
                black_box(r.quotient(black_box(all[i % n].0)));
            }
        }),
        "u64-isqrt" => (0..calls).for_each(|i| {
            black_box(black_box(all[i % n].2).isqrt());
        }),
        "sqrt-floor" => (0..calls).for_each(|i| {
            black_box(sqrt_floor(black_box(all[i % n].2)));
        }),
        "empty" => (0..calls).for_each(|i| {
            black_box(black_box(all[i % n]));
        }),
        _ => return None,
    }
    Some(())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.as_slice() {
        [time] if time == "time" => {
            for operation in OPERATIONS.iter().chain(&["empty"]) {
                let calls = 20_000_000;
                let start = Instant::now();
                run(operation, calls);
                println!("time {operation} {:.2} ns", start.elapsed().as_nanos() as f64 / calls as f64);
            }
        }
        [operation, calls] => {
            let calls = calls.parse().unwrap_or_else(|_| panic!("CALLS: a number, not {calls}"));
            run(operation, calls).unwrap_or_else(|| panic!("unknown operation {operation}"));
        }
        _ => panic!("usage: host-intmath OPERATION CALLS | time"),
    }
}
