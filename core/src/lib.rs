//! Per-fragment math of Schilling's antialiased environment mapping ("Antialiasing of
//! Environment Maps", CGF 2001): from a pixel's view ray, the reflecting surface's normal
//! and curvature and its bump roughness to the footprint matrix K, its eigen-decomposition
//! and the parameters of footprint assembly.
//!
//! `#![no_std]`, no allocation, no panics, no unsafe. Generic over a small [`Scalar`]
//! trait implemented for `f32`, `f64`, [`F32Fast`] and every `fixed` `FixedI16/32/64`
//! format with an integer bit; fixed point is bit-exact by definition (see [`math`]).
//! Each stage of method.md section 2 is its own function; [`pipeline::footprint`] runs
//! them all for a compile-time effect set ([`effects`]) and eigenvector mode ([`eigen`]).
//! [`intmath`] divides and takes square roots of integers by multiplication only, exactly.
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs, rust_2018_idioms, unused_qualifications)]

pub mod assembly;
pub mod covariance;
pub mod cube;
pub mod effects;
pub mod eigen;
pub mod face;
pub mod flags;
pub mod frame;
pub mod intmath;
pub mod math;
pub mod mixed;
pub mod normal;
pub mod pipeline;
pub mod reflect;
pub mod scalar;
pub mod table;

pub use effects::{Aperture, Curved, EffectSet, Effects, Full, With};
pub use eigen::{DefaultTable, Exact, Table};
pub use face::Face;
pub use flags::Flags;
pub use pipeline::{footprint, trace, Footprint, Fragment};
pub use scalar::{Exponent, F32Fast, Implicit, Scalar};

/// The fixed format the RTL implements first: 16 integer and 16 fraction bits (block
/// mantissas in [1/2, 1) fit a 17-bit signed multiplier).
pub type DefaultFixed = fixed::types::I16F16;
