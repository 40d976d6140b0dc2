//! Host simulation of the footprint pipeline: the plain f64 reference, conversions between
//! f64 and the core's formats, and the `footprint` command line.

pub mod convert;
pub mod formats;
pub mod fragment;
pub mod reference;
