//! A ray-surface intersection, as every shape reports it, and what counts as one.

use glam::{DVec2, DVec3};

/// The smallest ray parameter that counts as a hit.
pub(super) const T_MIN: f64 = 1e-9;

/// A ray-surface intersection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter: point = origin + t dir.
    pub t: f64,
    /// Hit point.
    pub point: DVec3,
    /// The n_I of method.md section 2. Analytic shapes: the normal field (unit, except the
    /// paraboloid's `(-x/(2f), -y/(2f), 1)`), flipped to face the ray origin. Meshes: the
    /// screen-space interpolated vertex normal without the perspective divide (not flipped).
    pub normal: DVec3,
    /// `normal` normalised.
    pub unit_normal: DVec3,
    /// Surface parameters (u, v) (see [`Shape`](crate::scene::shapes::Shape)).
    pub uv: DVec2,
    /// dP/du (the main direction h of a bump map).
    pub dp_du: DVec3,
    /// dP/dv.
    pub dp_dv: DVec3,
    /// Index of the triangle hit, for meshes.
    pub triangle: Option<u32>,
}
