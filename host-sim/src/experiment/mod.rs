//! Experiments on scenes: rendering with every method, the quality study, its report, the demo that drives them, and the tile mode's study.

pub mod demo;
pub mod render;
pub mod report;
pub mod study;
pub mod tiles;
