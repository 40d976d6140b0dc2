//! Host simulation of the footprint pipeline: the plain f64 reference, conversions between
//! f64 and the core's formats, and the `footprint` command line.

pub mod accuracy;
pub mod bounds;
pub mod bump;
pub mod compare;
pub mod convert;
pub mod corpus;
pub mod demo;
pub mod envmap;
pub mod eval;
pub mod formats;
pub mod fragment;
pub mod geometry;
pub mod hard;
pub mod imaging;
pub mod ops;
pub mod reference;
pub mod render;
pub mod report;
pub mod scene;
pub mod study;
pub mod vectors;
pub mod world;

pub use footprint_core;
