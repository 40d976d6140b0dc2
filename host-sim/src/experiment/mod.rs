//! Experiments on scenes: rendering with every method, the quality study, its report, and the demo that drives them.

pub mod demo;
pub mod render;
pub mod report;
pub mod study;
