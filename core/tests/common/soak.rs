//! The soak factor, one definition for the two test crates that read it: core/tests/intmath.rs
//! and tests/support.rs include this file (`#[path]`), since neither crate can reach the
//! other's test code and the core (no_std) has no place for an environment variable.

/// How many times its cases each property test runs: `FOOTPRINT_SOAK_FACTOR` (set by `cargo
/// xtask soak --factor N`), 1 when unset.
///
/// # Panics
/// When the variable is set to anything but a positive whole number.
pub fn soak_factor() -> u32 {
    match std::env::var("FOOTPRINT_SOAK_FACTOR") {
        Err(_) => 1,
        Ok(v) => v
            .parse()
            .ok()
            .filter(|&n| n > 0)
            .unwrap_or_else(|| panic!("FOOTPRINT_SOAK_FACTOR must be a positive whole number, not `{v}`")),
    }
}
