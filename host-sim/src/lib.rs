//! Host simulation of the footprint pipeline, in folders the way data flows
//! (ARCHITECTURE.md states which folder may import which):
//! [`numeric`] (fragments, conversion and dispatch to the core, the plain f64 reference,
//! errors and bounds) and [`imaging`] (images, metrics, files) under [`scene`] (scene files
//! to worlds to fragments), under [`experiment`] (render, study, report, demo), under
//! [`commands`] (eval, vectors, accuracy) and the `footprint` command line.

pub mod commands;
pub mod experiment;
pub mod imaging;
pub mod numeric;
pub mod scene;

pub use footprint_core;
