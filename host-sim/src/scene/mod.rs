//! Scenes: the scene file, the world it loads (camera, shapes, bump map, cube map), and scene-to-fragment.

pub mod bump;
pub mod camera;
pub mod cubeface;
pub mod differential;
pub mod envmap;
mod error;
pub mod file;
pub mod heights;
pub mod hit;
pub mod mesh;
pub mod pattern;
mod roots;
pub mod shading;
pub mod shapes;
#[cfg(test)]
mod testing;
pub mod world;

pub use error::SceneError;
