//! The method's numbers: fragments, conversion to the core's formats and the one dispatch, the plain f64 reference, error measures and bounds, the corpus and its hard cases, operation counts.

pub mod bounds;
pub mod compare;
pub mod convert;
pub mod corpus;
pub mod formats;
pub mod fragment;
pub mod hard;
pub mod ops;
pub mod reference;
