//! Helpers shared by the scene modules' tests.

use crate::scene::camera::Camera;
use crate::scene::mesh::Mesh;
use crate::scene::shapes::tessellate_torus;
use glam::DVec3;

/// Whether `a` lies within `tol` of `b`.
pub(super) fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
    (a - b).length() <= tol
}

/// A 32 x 24 camera with a 40 degree field of view at `eye`, looking at `target`, +y up.
pub(super) fn camera(eye: DVec3, target: DVec3) -> Camera {
    Camera::look_at(32, 24, 40.0, eye, target, DVec3::Y).unwrap()
}

/// The tests' tilted torus (major 1, minor 0.35 at the origin), tessellated.
pub(super) fn torus_mesh(segments: u32, rings: u32) -> Mesh {
    let axis = DVec3::new(0.1, 1.0, 0.3).normalize();
    tessellate_torus(DVec3::ZERO, axis, 1.0, 0.35, segments, rings)
}

/// `n` unit directions spread over the sphere (a Fibonacci spiral).
pub(super) fn spiral(n: usize) -> impl Iterator<Item = DVec3> {
    (0..n).map(move |i| {
        let y = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
        let phi = i as f64 * 2.399_963_229_728_653;
        let r = (1.0 - y * y).sqrt();
        DVec3::new(r * phi.cos(), y, r * phi.sin())
    })
}
