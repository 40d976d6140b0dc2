//! The analytic shapes (sphere, open cylinder, torus, square plane patch, paraboloid mirror)
//! and meshes behind one `Shape`: parameter checks, ray intersection, the normal field and
//! its shape operator (the exact curvature of method.md section 2's dn_I), surface parameters
//! (u, v) with their tangents, and tessellations of the analytic torus and sphere.

use super::SceneError;
use crate::scene::hit::{Hit, T_MIN};
use crate::scene::mesh::{grid_mesh, Mesh};
use crate::scene::roots::{quadratic, real_roots};
use glam::{DVec2, DVec3};

/// A scene object. Axes must be unit vectors ([`Shape::validate`] checks). Surface
/// parameters (u, v) are in world length, and (dp_du, dp_dv, unflipped normal) is
/// right-handed; the unflipped normal points outwards, for the paraboloid into the bowl.
#[derive(Clone, Debug)]
pub enum Shape {
    /// Sphere; u = longitude * radius, v = latitude * radius, the pole on world +y, longitude
    /// 0 on +x and increasing towards -z.
    Sphere {
        /// Centre.
        centre: DVec3,
        /// Radius.
        radius: f64,
    },
    /// Open tube (no caps) from `base` to `base + height axis`; u = angle * radius, v =
    /// distance along the axis.
    Cylinder {
        /// Centre of the bottom circle.
        base: DVec3,
        /// Unit axis.
        axis: DVec3,
        /// Radius.
        radius: f64,
        /// Length along the axis.
        height: f64,
    },
    /// Torus around `axis`; u = angle around the axis * major, v = angle around the tube *
    /// minor.
    Torus {
        /// Centre.
        centre: DVec3,
        /// Unit axis of symmetry.
        axis: DVec3,
        /// Radius of the core circle.
        major: f64,
        /// Radius of the tube.
        minor: f64,
    },
    /// Square patch `|(P - point).e_k| <= extent` in the plane; (u, v) are those two
    /// in-plane coordinates.
    Plane {
        /// Centre of the patch.
        point: DVec3,
        /// Unit normal.
        normal: DVec3,
        /// Half the side of the square.
        extent: f64,
    },
    /// Paraboloid mirror: in the frame at the focus with z along `axis`,
    /// `z = (x^2 + y^2)/(4f) - f`, cut at `x^2 + y^2 <= radius^2`; (u, v) = (x, y).
    Paraboloid {
        /// Focus.
        focus: DVec3,
        /// Unit axis, from the vertex to the focus.
        axis: DVec3,
        /// Focal length f (vertex to focus).
        focal_length: f64,
        /// Rim radius.
        radius: f64,
    },
    /// Triangle mesh.
    Mesh(Mesh),
}

impl Shape {
    /// Checks an analytic shape's parameters: finite, positive sizes, unit axes (within 1e-9),
    /// torus major > minor. A mesh was checked by [`Mesh::new`].
    pub fn validate(&self) -> Result<(), SceneError> {
        let unit = |name: &str, a: DVec3| {
            if a.is_finite() && (a.length() - 1.0).abs() <= 1e-9 {
                Ok(())
            } else {
                Err(SceneError::invalid("shape", format!("{name} {a} is not a unit vector")))
            }
        };
        let positive = |name: &str, x: f64| {
            if x > 0.0 && x.is_finite() {
                Ok(())
            } else {
                Err(SceneError::invalid("shape", format!("{name} {x} is not positive and finite")))
            }
        };
        let finite = |name: &str, p: DVec3| {
            if p.is_finite() {
                Ok(())
            } else {
                Err(SceneError::invalid("shape", format!("{name} {p} is not finite")))
            }
        };
        match self {
            Shape::Sphere { centre, radius } => {
                finite("sphere centre", *centre)?;
                positive("sphere radius", *radius)
            }
            Shape::Cylinder { base, axis, radius, height } => {
                finite("cylinder base", *base)?;
                unit("cylinder axis", *axis)?;
                positive("cylinder radius", *radius)?;
                positive("cylinder height", *height)
            }
            Shape::Torus { centre, axis, major, minor } => {
                finite("torus centre", *centre)?;
                unit("torus axis", *axis)?;
                positive("torus minor radius", *minor)?;
                positive("torus major radius", *major)?;
                if major > minor {
                    Ok(())
                } else {
                    Err(SceneError::invalid("shape", format!("torus major radius {major} is not above minor {minor}")))
                }
            }
            Shape::Plane { point, normal, extent } => {
                finite("plane point", *point)?;
                unit("plane normal", *normal)?;
                positive("plane extent", *extent)
            }
            Shape::Paraboloid { focus, axis, focal_length, radius } => {
                finite("paraboloid focus", *focus)?;
                unit("paraboloid axis", *axis)?;
                positive("paraboloid focal length", *focal_length)?;
                positive("paraboloid radius", *radius)
            }
            Shape::Mesh(_) => Ok(()),
        }
    }
}

/// The nearest hit of the ray `origin + t dir` (dir unnormalised) with t > 1e-9.
pub fn intersect(shape: &Shape, origin: DVec3, dir: DVec3) -> Option<Hit> {
    let t = match shape {
        Shape::Mesh(mesh) => return mesh.intersect(origin, dir),
        Shape::Sphere { centre, radius } => {
            let o = origin - *centre;
            first_root(quadratic(dir.dot(dir), 2.0 * o.dot(dir), o.dot(o) - radius * radius), |_| true)
        }
        Shape::Cylinder { base, axis, radius, height } => {
            let o = origin - *base;
            let (op, dp) = (perp(o, *axis), perp(dir, *axis));
            first_root(quadratic(dp.dot(dp), 2.0 * op.dot(dp), op.dot(op) - radius * radius), |t| {
                (0.0..=*height).contains(&(o + t * dir).dot(*axis))
            })
        }
        Shape::Torus { centre, axis, major, minor } => torus_root(origin - *centre, dir, *axis, *major, *minor),
        Shape::Plane { point, normal, extent } => {
            let t = (*point - origin).dot(*normal) / dir.dot(*normal);
            let (ex, ey) = frame(*normal);
            let q = origin + t * dir - *point;
            (t > T_MIN && q.dot(ex).abs() <= *extent && q.dot(ey).abs() <= *extent).then_some(t)
        }
        Shape::Paraboloid { focus, axis, focal_length: f, radius } => {
            let o = origin - *focus;
            let (op, dp) = (perp(o, *axis), perp(dir, *axis));
            first_root(
                quadratic(
                    dp.dot(dp),
                    2.0 * op.dot(dp) - 4.0 * f * dir.dot(*axis),
                    op.dot(op) - 4.0 * f * o.dot(*axis) - 4.0 * f * f,
                ),
                |t| perp(o + t * dir, *axis).length_squared() <= radius * radius,
            )
        }
    }?;
    let point = origin + t * dir;
    let field = normal_field(shape, point);
    let normal = if field.dot(dir) > 0.0 { -field } else { field };
    let (uv, dp_du, dp_dv) = parameters(shape, point);
    Some(Hit { t, point, normal, unit_normal: normal.normalize_or_zero(), uv, dp_du, dp_dv, triangle: None })
}

/// The component of `x` perpendicular to the unit `axis`.
fn perp(x: DVec3, axis: DVec3) -> DVec3 {
    x - axis * axis.dot(x)
}

/// A right-handed orthonormal (ex, ey) with ex x ey = axis.
fn frame(axis: DVec3) -> (DVec3, DVec3) {
    let ex = axis.any_orthonormal_vector();
    (ex, axis.cross(ex))
}

/// The smallest root above T_MIN that `accept` takes.
fn first_root((roots, n): ([f64; 2], usize), accept: impl Fn(f64) -> bool) -> Option<f64> {
    roots[..n].iter().copied().find(|&t| t > T_MIN && accept(t))
}

/// The torus's first ray parameter. The quartic `(|q|^2 + R^2 - r^2)^2 = 4 R^2 |q_perp|^2` is
/// solved in the unit distance s from the ray's closest approach to the centre, over the
/// bounding sphere of radius R + r.
fn torus_root(o: DVec3, dir: DVec3, axis: DVec3, major: f64, minor: f64) -> Option<f64> {
    let len = dir.length();
    let d = dir / len;
    let s0 = -o.dot(d);
    let c = o + s0 * d;
    let half = ((major + minor).powi(2) - c.length_squared()).sqrt();
    let lo = (-half).max(T_MIN * len - s0);
    let usable = len > 0.0 && lo < half;
    if !usable {
        return None;
    }
    let (b, k) = (c.dot(d), c.length_squared() + major * major - minor * minor);
    let (cp, dp) = (perp(c, axis), perp(d, axis));
    let r2 = 4.0 * major * major;
    let coeffs = [
        k * k - r2 * cp.dot(cp),
        4.0 * b * k - 2.0 * r2 * cp.dot(dp),
        4.0 * b * b + 2.0 * k - r2 * dp.dot(dp),
        4.0 * b,
        1.0,
    ];
    let (roots, n) = real_roots(&coeffs, lo, half);
    roots[..n].first().map(|s| (s0 + s) / len)
}

/// The unflipped normal field of an analytic shape at a surface point (zero for meshes,
/// whose hits carry their interpolated normal).
pub(super) fn normal_field(shape: &Shape, p: DVec3) -> DVec3 {
    match shape {
        Shape::Sphere { centre, radius } => (p - *centre) / *radius,
        Shape::Cylinder { base, axis, radius, .. } => perp(p - *base, *axis) / *radius,
        Shape::Torus { centre, axis, major, minor } => {
            let q = p - *centre;
            (q - *major * perp(q, *axis).normalize_or_zero()) / *minor
        }
        Shape::Plane { normal, .. } => *normal,
        Shape::Paraboloid { focus, axis, focal_length, .. } => *axis - perp(p - *focus, *axis) / (2.0 * focal_length),
        Shape::Mesh(_) => DVec3::ZERO,
    }
}

/// The derivative of [`normal_field`] along the surface step `dp` (zero for planes and
/// meshes).
pub(super) fn shape_operator(shape: &Shape, p: DVec3, dp: DVec3) -> DVec3 {
    match shape {
        Shape::Sphere { radius, .. } => dp / *radius,
        Shape::Cylinder { axis, radius, .. } => perp(dp, *axis) / *radius,
        Shape::Torus { centre, axis, major, minor } => {
            let qp = perp(p - *centre, *axis);
            let (rho, dqp) = (qp.length(), perp(dp, *axis));
            let chat = qp / rho;
            let dc = (*major / rho) * (dqp - chat * chat.dot(dqp));
            (dp - dc) / *minor
        }
        Shape::Paraboloid { axis, focal_length, .. } => -perp(dp, *axis) / (2.0 * focal_length),
        Shape::Plane { .. } | Shape::Mesh(_) => DVec3::ZERO,
    }
}

/// (uv, dp_du, dp_dv) of an analytic shape at a surface point (see [`Shape`]; zero for
/// meshes).
fn parameters(shape: &Shape, p: DVec3) -> (DVec2, DVec3, DVec3) {
    match shape {
        Shape::Sphere { centre, radius } => {
            let q = (p - *centre) / *radius;
            let (lat, lon) = (q.y.clamp(-1.0, 1.0).asin(), (-q.z).atan2(q.x));
            let (sl, cl, so, co) = (lat.sin(), lat.cos(), lon.sin(), lon.cos());
            (DVec2::new(lon, lat) * *radius, DVec3::new(-cl * so, 0.0, -cl * co), DVec3::new(-sl * co, cl, sl * so))
        }
        Shape::Cylinder { base, axis, radius, .. } => {
            let (ex, ey) = frame(*axis);
            let q = p - *base;
            let phi = q.dot(ey).atan2(q.dot(ex));
            (DVec2::new(phi * radius, q.dot(*axis)), ey * phi.cos() - ex * phi.sin(), *axis)
        }
        Shape::Torus { centre, axis, major, minor } => {
            let (ex, ey) = frame(*axis);
            let q = p - *centre;
            let phi = q.dot(ey).atan2(q.dot(ex));
            let theta = q.dot(*axis).atan2(perp(q, *axis).length() - major);
            let radial = ex * phi.cos() + ey * phi.sin();
            let tangent = ey * phi.cos() - ex * phi.sin();
            (
                DVec2::new(phi * major, theta * minor),
                tangent * ((major + minor * theta.cos()) / major),
                *axis * theta.cos() - radial * theta.sin(),
            )
        }
        Shape::Plane { point, normal, .. } => {
            let (ex, ey) = frame(*normal);
            let q = p - *point;
            (DVec2::new(q.dot(ex), q.dot(ey)), ex, ey)
        }
        Shape::Paraboloid { focus, axis, focal_length, .. } => {
            let (ex, ey) = frame(*axis);
            let q = p - *focus;
            let (x, y) = (q.dot(ex), q.dot(ey));
            (DVec2::new(x, y), ex + *axis * (x / (2.0 * focal_length)), ey + *axis * (y / (2.0 * focal_length)))
        }
        Shape::Mesh(_) => (DVec2::ZERO, DVec3::ZERO, DVec3::ZERO),
    }
}

/// A tessellated torus with the analytic torus's positions, unit normals and uvs at the
/// vertices: `segments` cells around the axis, `rings` around the tube (3 to 4096 each).
pub fn tessellate_torus(centre: DVec3, axis: DVec3, major: f64, minor: f64, segments: u32, rings: u32) -> Mesh {
    let (ex, ey) = frame(axis);
    grid_mesh(segments, rings, (-std::f64::consts::PI, std::f64::consts::PI), |phi, theta| {
        let radial = ex * phi.cos() + ey * phi.sin();
        let n = radial * theta.cos() + axis * theta.sin();
        (centre + radial * major + n * minor, n, DVec2::new(phi * major, theta * minor))
    })
}

/// A tessellated sphere with the analytic sphere's positions, unit normals and uvs at the
/// vertices: `segments` cells in longitude, `rings` in latitude (3 to 4096 each).
pub fn tessellate_sphere(centre: DVec3, radius: f64, segments: u32, rings: u32) -> Mesh {
    let half = std::f64::consts::FRAC_PI_2;
    grid_mesh(segments, rings, (-half, half), |lon, lat| {
        let n = DVec3::new(lat.cos() * lon.cos(), lat.sin(), -lat.cos() * lon.sin());
        (centre + n * radius, n, DVec2::new(lon, lat) * radius)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::testing::close;

    #[test]
    fn sphere_hit_by_hand() {
        // Sphere at (0, 0, -5), radius 3; the ray down -z through x = 0, y = 1.8 enters at
        // (0, 1.8, -2.6) = centre + 3 (0, 0.6, 0.8): t = 12.6, normal (0, 0.6, 0.8).
        let s = Shape::Sphere { centre: DVec3::new(0.0, 0.0, -5.0), radius: 3.0 };
        let hit = intersect(&s, DVec3::new(0.0, 1.8, 10.0), DVec3::new(0.0, 0.0, -2.0)).unwrap();
        assert!((hit.t - 6.3).abs() < 1e-12);
        assert!(close(hit.point, DVec3::new(0.0, 1.8, -2.6), 1e-12));
        assert!(close(hit.normal, DVec3::new(0.0, 0.6, 0.8), 1e-12));
        // Longitude atan2(-0.8, 0) = -pi/2, latitude asin(0.6), times the radius.
        let want = DVec2::new(-std::f64::consts::FRAC_PI_2, 0.6f64.asin()) * 3.0;
        assert!((hit.uv - want).length() < 1e-12);
        assert!(hit.dp_du.cross(hit.dp_dv).dot(hit.normal) > 0.0);
        // From inside the normal faces the origin.
        let inside = intersect(&s, DVec3::new(0.0, 0.0, -5.0), DVec3::Z).unwrap();
        assert!(close(inside.normal, -DVec3::Z, 1e-12) && (inside.t - 3.0).abs() < 1e-12);
        assert!(intersect(&s, DVec3::new(0.0, 3.1, 10.0), -DVec3::Z).is_none());
    }

    #[test]
    fn shape_validation() {
        let bad = [
            Shape::Sphere { centre: DVec3::ZERO, radius: 0.0 },
            Shape::Torus { centre: DVec3::ZERO, axis: DVec3::Y, major: 0.3, minor: 0.5 },
            Shape::Plane { point: DVec3::ZERO, normal: DVec3::new(0.0, 2.0, 0.0), extent: 1.0 },
        ];
        assert!(bad.iter().all(|s| s.validate().is_err()));
    }
}
