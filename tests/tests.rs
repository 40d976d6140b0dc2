//! End-to-end and cross-crate tests of the workspace, linked once (one test binary).

mod support;

mod derivatives;
mod flags;
mod hard_cases;
mod invariants;
mod probe_rules;
mod reduced;
mod reference_agreement;
mod scenes;
mod stability;
mod tiles;
mod whole_range;
