//! Per-fragment math of Schilling's antialiased environment mapping ("Antialiasing of
//! Environment Maps", CGF 2001): from a pixel's view ray, the reflecting surface's normal
//! and curvature and its bump roughness to the footprint matrix K, its eigen-decomposition
//! and the parameters of footprint assembly.
//!
//! `#![no_std]`, no allocation, no panics, no unsafe. The pipeline is [`mixed`] (decisions
//! 39-43), generic over one small trait, [`Num`]: native words `i64`, `i32` and `i16` (the
//! fixed formats fx64, fx32 and fx16, bit-exact by definition, products and sums in the
//! next native width, a block exponent only where ranges need one) and `f64`, `f32` and
//! [`F32Fast`] (plain float arithmetic through the same stage functions). Each stage of
//! method.md section 2 is its own function; [`footprint`] runs them all for a compile-time
//! effect set ([`effects`]) and eigenvector mode ([`eigen`]), and [`trace`] also tells a
//! [`Sink`](mixed::pipeline::Sink) each stage's inputs and outputs. [`face`] holds the cube
//! faces, [`flags`] the status flags, [`table`] the eigenvector table's constants, and
//! [`intmath`] divides and takes square roots of integers by multiplication only, exactly
//! (for 32-bit targets, whose 64-bit divide is a software routine). [`names`] gives each
//! vocabulary (effect sets, faces, table modes, stages) one spelling, with serde behind the
//! `serde` feature.
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs, rust_2018_idioms, unused_qualifications)]

pub mod effects;
pub mod eigen;
pub mod face;
pub mod flags;
pub mod intmath;
pub mod mixed;
pub mod names;
pub mod table;

pub use effects::{Aperture, Curved, EffectSet, Effects, Full, With};
pub use eigen::{Exact, Table, TableMode};
pub use face::Face;
pub use flags::Flags;
pub use mixed::num::{Exponent, F32Fast, Implicit};
pub use mixed::pipeline::{trace, StageKind};
pub use mixed::{footprint, Footprint, Fragment, Num};
pub use names::UnknownName;
