//! Scenes: the scene file, the world it loads (camera, shapes, bump map, cube map), and scene-to-fragment.

pub mod bump;
pub mod envmap;
pub mod file;
pub mod geometry;
pub mod world;
