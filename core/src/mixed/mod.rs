//! The mixed pipeline (decision 39): arithmetic that follows the format. Fixed point runs
//! in native words (`i16`, `i32`, `i64`) with products and sums in the next native width;
//! a block exponent is carried only where sums of different range meet
//! (docs/site-ranges.md), everything between is a word of a fixed binary point whose range
//! is derived. Floats run the same stage functions as plain float arithmetic.

pub mod num;
pub mod pipeline;
pub mod wide;

pub use num::Num;
pub use pipeline::{footprint, Eigenvectors, Footprint, Fragment};
pub use wide::{Block, Real};
