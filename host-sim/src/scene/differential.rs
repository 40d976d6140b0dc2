//! How a hit changes from pixel to pixel: dP/dx and dn_I/dx, the curvature inputs of
//! method.md section 2, as exact differential geometry, not finite differences. Analytic
//! shapes apply the shape operator of their normal field to dP/dx; meshes follow the paper
//! (n_I interpolated affinely in screen space, so dn_I/dx is constant across a triangle).

use crate::scene::camera::Camera;
use crate::scene::hit::Hit;
use crate::scene::shapes::{normal_field, shape_operator, Shape};
use glam::{DMat3, DVec3};

/// How the hit point and n_I change for a one-pixel step right (x) and up (y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelDerivatives {
    /// dn_I/dx, of the same field as [`Hit::normal`].
    pub dn_dx: DVec3,
    /// dn_I/dy.
    pub dn_dy: DVec3,
    /// dP/dx.
    pub dp_dx: DVec3,
    /// dP/dy.
    pub dp_dy: DVec3,
}

/// dP and dn_I for one-pixel steps, where `v` is the ray direction given to
/// [`intersect`](crate::scene::shapes::intersect) (from `camera.eye`) and `dv_dx`, `dv_dy` its
/// per-pixel steps (the camera's right and up).
///
/// `dP/dx = t dv_dx + (dt/dx) v` with `dt/dx = -t (dv_dx.N)/(v.N)` (N the geometric
/// normal; 0 for a grazing v.N = 0). Analytic shapes: `dn/dx = W(dP/dx)` with W the shape
/// operator of the field returned as [`Hit::normal`] (sphere dP/R; cylinder and paraboloid
/// from the component of dP perpendicular to the axis, over R and -2f; torus `(dP - dC)/r`
/// with C the nearest point of the core circle; plane 0). Meshes: `n_I = [n_0 n_1 n_2] M^-1 v`
/// with M's columns `P_i - eye` (that is `sum b_i n_i / t`), linear in v, so
/// `dn/dx = [n_0 n_1 n_2] M^-1 dv_dx`, constant per triangle (equal to
/// `z0 sum_i (d lambda_i/dx) n_i / w_i`).
pub fn pixel_derivatives(
    shape: &Shape,
    hit: &Hit,
    camera: &Camera,
    v: DVec3,
    dv_dx: DVec3,
    dv_dy: DVec3,
) -> PixelDerivatives {
    let mesh_tri = match shape {
        Shape::Mesh(mesh) => hit.triangle.and_then(|i| mesh.corners(i)),
        _ => None,
    };
    let geometric = match mesh_tri {
        Some((p, _, _)) => (p[1] - p[0]).cross(p[2] - p[0]),
        None => hit.unit_normal,
    };
    let step = |dv: DVec3| {
        let vn = v.dot(geometric);
        let dt = if vn != 0.0 { -hit.t * dv.dot(geometric) / vn } else { 0.0 };
        hit.t * dv + dt * v
    };
    let (dp_dx, dp_dy) = (step(dv_dx), step(dv_dy));
    let (dn_dx, dn_dy) = match (shape, mesh_tri) {
        (Shape::Mesh(_), Some((p, n, _))) => {
            let m = DMat3::from_cols(p[0] - camera.eye, p[1] - camera.eye, p[2] - camera.eye);
            let det = m.determinant();
            if det != 0.0 && det.is_finite() {
                let w = DMat3::from_cols(n[0], n[1], n[2]) * m.inverse();
                (w * dv_dx, w * dv_dy)
            } else {
                (DVec3::ZERO, DVec3::ZERO)
            }
        }
        (Shape::Mesh(_), None) => (DVec3::ZERO, DVec3::ZERO),
        _ => {
            let s = if hit.normal.dot(normal_field(shape, hit.point)) < 0.0 { -1.0 } else { 1.0 };
            (s * shape_operator(shape, hit.point, dp_dx), s * shape_operator(shape, hit.point, dp_dy))
        }
    };
    PixelDerivatives { dn_dx, dn_dy, dp_dx, dp_dy }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::reference::{reflect, reflected_derivative};
    use crate::scene::shapes::intersect;
    use crate::scene::testing::{camera, close, torus_mesh};

    /// Central differences of intersect() at sub-pixel neighbours against pixel_derivatives
    /// over a grid of pixels; returns how many pixels were checked.
    fn check_derivatives(shape: &Shape, cam: &Camera) -> usize {
        shape.validate().unwrap();
        let h = 1e-4;
        let mut checked = 0;
        for j in 0..cam.height {
            for i in 0..cam.width {
                let (px, py) = (f64::from(i) + 0.37, f64::from(j) + 0.61);
                let v = cam.view(px, py);
                let Some(hit) = intersect(shape, cam.eye, v) else {
                    continue;
                };
                if hit.unit_normal.dot(v.normalize()).abs() < 0.3 {
                    continue; // near the silhouette central differences lose accuracy
                }
                let at = |x: f64, y: f64| {
                    intersect(shape, cam.eye, cam.view(x, y)).filter(|n| (n.t - hit.t).abs() < 1e-2 * hit.t)
                };
                let (Some(r), Some(l), Some(u), Some(d)) =
                    (at(px + h, py), at(px - h, py), at(px, py - h), at(px, py + h))
                else {
                    continue;
                };
                let pd = pixel_derivatives(shape, &hit, cam, v, cam.right, cam.up);
                for (dn, dp, a, b) in [(pd.dn_dx, pd.dp_dx, r, l), (pd.dn_dy, pd.dp_dy, u, d)] {
                    let fd_n = (a.normal - b.normal) / (2.0 * h);
                    let fd_p = (a.point - b.point) / (2.0 * h);
                    let tol_n = 1e-6 * dn.length() + 1e-10 * hit.normal.length();
                    assert!(close(dn, fd_n, tol_n), "{shape:?} ({px}, {py}): dn {dn} vs {fd_n}");
                    assert!(close(dp, fd_p, 1e-6 * dp.length()), "dp {dp} vs {fd_p}");
                    // The tangents carry the uv change (away from the uv seam).
                    if (a.uv - b.uv).length() < 0.5 {
                        let fd_uv = (a.uv - b.uv) / (2.0 * h);
                        let chain = hit.dp_du * fd_uv.x + hit.dp_dv * fd_uv.y;
                        assert!(close(chain, fd_p, 1e-6 * dp.length()), "{chain} vs {fd_p}");
                    }
                }
                checked += 1;
            }
        }
        checked
    }

    #[test]
    fn analytic_derivatives_match_central_differences() {
        let tilted = DVec3::new(0.2, 1.0, 0.1).normalize();
        let scenes = [
            (
                Shape::Sphere { centre: DVec3::new(0.3, -0.2, 0.0), radius: 1.0 },
                camera(DVec3::new(0.5, 1.0, 5.0), DVec3::ZERO),
            ),
            (
                Shape::Cylinder { base: DVec3::new(0.0, -1.0, 0.0), axis: tilted, radius: 0.6, height: 2.0 },
                camera(DVec3::new(0.5, 0.8, 4.0), DVec3::ZERO),
            ),
            (
                // Looking into the open end: the inner wall, normal flipped.
                Shape::Cylinder { base: DVec3::new(0.0, -1.0, 0.0), axis: DVec3::Y, radius: 0.6, height: 2.0 },
                Camera::look_at(32, 24, 30.0, DVec3::new(0.1, 3.0, 0.3), DVec3::new(0.0, -1.0, 0.0), DVec3::X).unwrap(),
            ),
            (
                Shape::Torus {
                    centre: DVec3::ZERO,
                    axis: DVec3::new(0.1, 1.0, 0.3).normalize(),
                    major: 1.0,
                    minor: 0.35,
                },
                camera(DVec3::new(0.0, 2.5, 4.0), DVec3::ZERO),
            ),
            (
                Shape::Plane { point: DVec3::ZERO, normal: DVec3::new(0.1, 1.0, 0.2).normalize(), extent: 2.0 },
                camera(DVec3::new(0.5, 2.0, 3.0), DVec3::ZERO),
            ),
            (
                // Looking into the bowl.
                Shape::Paraboloid {
                    focus: DVec3::ZERO,
                    axis: DVec3::new(0.2, 0.1, 1.0).normalize(),
                    focal_length: 0.5,
                    radius: 1.5,
                },
                camera(DVec3::new(2.0, 1.0, 4.0), DVec3::ZERO),
            ),
            (
                // From behind: the exterior, normal flipped.
                Shape::Paraboloid {
                    focus: DVec3::ZERO,
                    axis: DVec3::new(0.2, 0.1, 1.0).normalize(),
                    focal_length: 0.5,
                    radius: 1.5,
                },
                camera(DVec3::new(1.0, -0.5, -4.0), DVec3::ZERO),
            ),
        ];
        for (shape, cam) in &scenes {
            let n = check_derivatives(shape, cam);
            assert!(n >= 40, "{shape:?}: only {n} pixels checked");
        }
    }

    #[test]
    fn parabolic_mirror_from_its_focus() {
        let axis = DVec3::new(0.3, -0.2, 1.0).normalize();
        let focus = DVec3::new(1.0, 2.0, -3.0);
        let shape = Shape::Paraboloid { focus, axis, focal_length: 1.0, radius: 2.0 };
        let cam = Camera::look_at(16, 16, 100.0, focus, focus - axis, DVec3::Y).unwrap();
        for j in 0..16 {
            for i in 0..16 {
                let v = cam.view(f64::from(i) + 0.5, f64::from(j) + 0.5);
                let hit = intersect(&shape, cam.eye, v).expect("the bowl fills the view");
                let n = hit.normal;
                let r = reflect(v, n);
                assert!(r.cross(axis).length() <= 1e-12 * r.length() && r.dot(axis) > 0.0);
                let pd = pixel_derivatives(&shape, &hit, &cam, v, cam.right, cam.up);
                for (dv, dn) in [(cam.right, pd.dn_dx), (cam.up, pd.dn_dy)] {
                    let dr = reflected_derivative(v, n, dv, dn);
                    let scale = n.dot(n) * dv.length();
                    assert!(dr.cross(r).length() <= 1e-9 * scale * r.length(), "{dr} vs {r}");
                    // Each contribution alone is far from parallel: they cancel.
                    let aperture = reflected_derivative(v, n, dv, DVec3::ZERO);
                    assert!(aperture.cross(r).length() >= 1e-2 * scale * r.length());
                }
            }
        }
    }

    #[test]
    fn mesh_normal_is_affine_in_screen_space() {
        let mesh = torus_mesh(24, 12);
        let shape = Shape::Mesh(mesh.clone());
        let cam = Camera::look_at(64, 48, 40.0, DVec3::new(0.0, 2.5, 4.0), DVec3::ZERO, DVec3::Y).unwrap();
        let mut checked = 0;
        for j in 0..cam.height {
            for i in 0..cam.width {
                let (px, py) = (f64::from(i) + 0.25, f64::from(j) + 0.5);
                let v = cam.view(px, py);
                let Some(hit) = intersect(&shape, cam.eye, v) else {
                    continue;
                };
                let pd = pixel_derivatives(&shape, &hit, &cam, v, cam.right, cam.up);
                let (p, n, _) = mesh.corners(hit.triangle.unwrap()).unwrap();
                // Perspective-correct barycentrics from sub-triangle areas.
                let area = |a: DVec3, b: DVec3, c: DVec3| (b - a).cross(c - a).length();
                let whole = area(p[0], p[1], p[2]);
                let b = [
                    area(hit.point, p[1], p[2]) / whole,
                    area(p[0], hit.point, p[2]) / whole,
                    area(p[0], p[1], hit.point) / whole,
                ];
                let interp = b[0] * n[0] + b[1] * n[1] + b[2] * n[2];
                assert!(interp.normalize().cross(hit.unit_normal).length() < 1e-9);
                // The paper's screen-space form: z0 sum (d lambda_i/dx) n_i / w_i.
                let q = p.map(|x| cam.project(x).unwrap());
                let (a, bb, c) = (q[0], q[1], q[2]);
                let det = (bb.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (bb.1 - a.1);
                let grad = [
                    ((bb.1 - c.1) / det, (c.0 - bb.0) / det),
                    ((c.1 - a.1) / det, (a.0 - c.0) / det),
                    ((a.1 - bb.1) / det, (bb.0 - a.0) / det),
                ];
                let (mut want_x, mut want_y) = (DVec3::ZERO, DVec3::ZERO);
                for k in 0..3 {
                    want_x += cam.z0 * grad[k].0 * n[k] / q[k].2;
                    want_y -= cam.z0 * grad[k].1 * n[k] / q[k].2; // y up = py down
                }
                assert!(close(pd.dn_dx, want_x, 1e-9 * want_x.length()), "{} {want_x}", pd.dn_dx);
                assert!(close(pd.dn_dy, want_y, 1e-9 * want_y.length()));
                // One pixel right and one up, inside the same triangle.
                for (x, y, dn) in [(px + 1.0, py, pd.dn_dx), (px, py - 1.0, pd.dn_dy)] {
                    let Some(next) = intersect(&shape, cam.eye, cam.view(x, y)) else {
                        continue;
                    };
                    if next.triangle != hit.triangle {
                        continue;
                    }
                    assert!(close(hit.normal, next.normal - dn, 1e-9 * hit.normal.length()));
                    checked += 1;
                }
            }
        }
        assert!(checked >= 10, "only {checked} neighbours in one triangle");
    }
}
