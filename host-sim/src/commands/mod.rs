//! The commands that are not experiments: `eval` (JSON lines), `vectors` (test vectors of the RTL), `accuracy` (the format x table x effects study).

pub mod accuracy;
pub mod eval;
pub mod vectors;
