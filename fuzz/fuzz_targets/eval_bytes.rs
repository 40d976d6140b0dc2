//! `footprint eval` fed arbitrary bytes: it must answer every line (a result or an error
//! line) and never panic, in every format.
#![no_main]

use footprint_sim::eval::{self, Engine};
use footprint_sim::formats::{Format, TableMode};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else { return };
    let engine = match which as usize % (Format::ALL.len() + 1) {
        0 => Engine::Reference,
        i => Engine::Core(Format::ALL[i - 1], TableMode::ALL[which as usize % TableMode::ALL.len()]),
    };
    let mut out = Vec::new();
    let failed = eval::run(rest, &mut out, engine).expect("writing to memory cannot fail");
    let text = String::from_utf8(out).expect("output is UTF-8");
    let answered = text.lines().count();
    assert!(failed <= answered, "{failed} failures but {answered} answers");
});
