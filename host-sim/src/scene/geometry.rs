//! Scene geometry for the host renderer: a pinhole camera whose view rays follow method.md
//! section 1, analytic shapes and triangle meshes, ray intersection, and the per-pixel
//! derivatives dP/dx and dn_I/dx that are the curvature inputs of method.md section 2.
//!
//! Derivatives are exact differential geometry, not finite differences. Analytic shapes use
//! the shape operator of their normal field. Meshes follow the paper ("we need no normalized
//! n and can omit the perspective division", section 2 inputs): n_I is interpolated affinely
//! in screen space, so dn_I/dx is constant across a triangle.

use glam::{DMat3, DVec2, DVec3};
use std::path::Path;

/// The smallest ray parameter that counts as a hit.
const T_MIN: f64 = 1e-9;
/// The most triangles in one BVH leaf.
const LEAF_SIZE: usize = 4;

/// A pinhole camera. `right`, `up` and `forward` are orthonormal (right = forward x up), and
/// `z0` is the focal distance in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Raster width W in pixels.
    pub width: u32,
    /// Raster height H in pixels.
    pub height: u32,
    /// Eye position.
    pub eye: DVec3,
    /// World direction of +x in the raster (one pixel to the right).
    pub right: DVec3,
    /// World direction of +y in the raster (one pixel up).
    pub up: DVec3,
    /// Viewing direction.
    pub forward: DVec3,
    /// Focal distance in pixels.
    pub z0: f64,
}

impl Camera {
    /// A camera at `eye` looking at `target`, with `up` tilted into the image plane and
    /// `z0 = (height/2) / tan(fov_y/2)`. Errors on an empty raster, a field of view outside
    /// (0, 180) degrees, non-finite vectors, `target == eye` or `up` parallel to the view.
    pub fn look_at(
        width: u32,
        height: u32,
        fov_y_deg: f64,
        eye: DVec3,
        target: DVec3,
        up: DVec3,
    ) -> Result<Camera, String> {
        if width == 0 || height == 0 {
            return Err(format!("camera: raster {width}x{height} is empty"));
        }
        if !(fov_y_deg > 0.0 && fov_y_deg < 180.0) {
            return Err(format!("camera: fov_y {fov_y_deg} degrees is not in (0, 180)"));
        }
        if !(eye.is_finite() && target.is_finite() && up.is_finite()) {
            return Err("camera: eye, target and up must be finite".into());
        }
        let forward = (target - eye).normalize_or_zero();
        if forward == DVec3::ZERO {
            return Err("camera: target equals eye".into());
        }
        let right = forward.cross(up).normalize_or_zero();
        if right == DVec3::ZERO {
            return Err("camera: up is zero or parallel to the view direction".into());
        }
        Ok(Camera {
            width,
            height,
            eye,
            right,
            up: right.cross(forward),
            forward,
            z0: f64::from(height) / 2.0 / (fov_y_deg.to_radians() / 2.0).tan(),
        })
    }

    /// The unnormalised view ray of method.md section 1 in world space for raster position
    /// (px, py) (integer + 0.5 is a pixel centre): `x = px - W/2`, `y = H/2 - py`,
    /// `v = right x + up y + forward z0`. Per-pixel steps: dv/dx = right, dv/dy = up.
    pub fn view(&self, px: f64, py: f64) -> DVec3 {
        let x = px - f64::from(self.width) / 2.0;
        let y = f64::from(self.height) / 2.0 - py;
        self.right * x + self.up * y + self.forward * self.z0
    }

    /// The raster position (px, py) of `p` and its depth along `forward`; None unless the
    /// depth is positive. Inverse of [`Camera::view`]: `p = eye + s view(px, py)` projects to
    /// (px, py, s z0).
    pub fn project(&self, p: DVec3) -> Option<(f64, f64, f64)> {
        let d = p - self.eye;
        let depth = d.dot(self.forward);
        let s = self.z0 / depth;
        (depth > 0.0).then(|| {
            (
                d.dot(self.right) * s + f64::from(self.width) / 2.0,
                f64::from(self.height) / 2.0 - d.dot(self.up) * s,
                depth,
            )
        })
    }
}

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
    pub fn validate(&self) -> Result<(), String> {
        let unit = |name: &str, a: DVec3| {
            if a.is_finite() && (a.length() - 1.0).abs() <= 1e-9 {
                Ok(())
            } else {
                Err(format!("{name} {a} is not a unit vector"))
            }
        };
        let positive = |name: &str, x: f64| {
            if x > 0.0 && x.is_finite() {
                Ok(())
            } else {
                Err(format!("{name} {x} is not positive and finite"))
            }
        };
        let finite = |name: &str, p: DVec3| {
            if p.is_finite() {
                Ok(())
            } else {
                Err(format!("{name} {p} is not finite"))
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
                    Err(format!("torus major radius {major} is not above minor {minor}"))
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

/// An indexed triangle mesh with per-vertex normals and uvs and a bounding volume hierarchy.
/// Build it with [`Mesh::new`], [`load_obj`] or the tessellators; the fields are for reading
/// (the hierarchy is built from them once).
#[derive(Clone, Debug)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Vertex normals (any length; interpolated unnormalised, method.md section 2).
    pub normals: Vec<DVec3>,
    /// Vertex surface parameters (for bump maps: world length per unit is best).
    pub uvs: Vec<DVec2>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
    bvh: Vec<Node>,
    order: Vec<u32>,
}

/// A BVH node: a leaf holds `order[first..first + count]`; an inner node (count 0) has its
/// children at the next index and at `first`.
#[derive(Clone, Copy, Debug)]
struct Node {
    lo: DVec3,
    hi: DVec3,
    first: u32,
    count: u32,
}

impl Mesh {
    /// A mesh from per-vertex arrays of equal length and triangles indexing them. Errors on
    /// mismatched lengths, an index out of range, non-finite positions, or no triangles.
    pub fn new(
        positions: Vec<DVec3>,
        normals: Vec<DVec3>,
        uvs: Vec<DVec2>,
        triangles: Vec<[u32; 3]>,
    ) -> Result<Mesh, String> {
        let n = positions.len();
        if normals.len() != n || uvs.len() != n {
            return Err(format!("mesh: {n} positions but {} normals and {} uvs", normals.len(), uvs.len()));
        }
        if triangles.is_empty() {
            return Err("mesh: no triangles".into());
        }
        if let Some(t) = triangles.iter().find(|t| t.iter().any(|&i| i as usize >= n)) {
            return Err(format!("mesh: triangle {t:?} indexes past {n} vertices"));
        }
        if positions.iter().any(|p| !p.is_finite()) {
            return Err("mesh: non-finite vertex position".into());
        }
        Ok(Mesh::build(positions, normals, uvs, triangles))
    }

    /// Builds the hierarchy (median split on the longest centroid axis) over valid data.
    fn build(positions: Vec<DVec3>, normals: Vec<DVec3>, uvs: Vec<DVec2>, triangles: Vec<[u32; 3]>) -> Mesh {
        let bounds: Vec<(DVec3, DVec3)> = triangles
            .iter()
            .map(|t| {
                let p = t.map(|i| positions[i as usize]);
                (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]))
            })
            .collect();
        let mut order: Vec<u32> = (0..triangles.len() as u32).collect();
        let mut bvh = Vec::with_capacity(2 * triangles.len() / LEAF_SIZE + 1);
        build_node(&mut bvh, &mut order, 0, &bounds);
        Mesh { positions, normals, uvs, triangles, bvh, order }
    }

    /// Corner positions, normals and uvs of triangle `i` (None if out of range).
    fn corners(&self, i: u32) -> Option<([DVec3; 3], [DVec3; 3], [DVec2; 3])> {
        let t = self.triangles.get(i as usize)?;
        let mut out = ([DVec3::ZERO; 3], [DVec3::ZERO; 3], [DVec2::ZERO; 3]);
        for (k, &v) in t.iter().enumerate() {
            let v = v as usize;
            out.0[k] = *self.positions.get(v)?;
            out.1[k] = *self.normals.get(v)?;
            out.2[k] = *self.uvs.get(v)?;
        }
        Some(out)
    }

    /// Nearest hit along the ray. `normal` = `sum b_i n_i / t` with b the perspective-correct
    /// barycentrics: for a camera ray (dir = [`Camera::view`], so t = depth/z0) this is
    /// `z0 sum_i lambda_i n_i / w_i`, the paper's screen-space interpolation without the
    /// perspective divide (times the constant z0).
    fn intersect(&self, origin: DVec3, dir: DVec3) -> Option<Hit> {
        let inv = dir.recip();
        let mut best: Option<(f64, u32, f64, f64)> = None;
        let mut stack = Vec::with_capacity(64);
        stack.push(0u32);
        while let Some(k) = stack.pop() {
            let Some(node) = self.bvh.get(k as usize) else {
                continue;
            };
            let t_max = best.map_or(f64::INFINITY, |b| b.0);
            if !box_hit(node.lo, node.hi, origin, inv, t_max) {
                continue;
            }
            if node.count == 0 {
                stack.push(k + 1);
                stack.push(node.first);
                continue;
            }
            let leaf = node.first as usize..(node.first + node.count) as usize;
            for &tri in self.order.get(leaf).unwrap_or(&[]) {
                let Some((p, _, _)) = self.corners(tri) else {
                    continue;
                };
                if let Some((t, b1, b2)) = triangle_hit(p, origin, dir) {
                    if t < best.map_or(f64::INFINITY, |b| b.0) {
                        best = Some((t, tri, b1, b2));
                    }
                }
            }
        }
        let (t, tri, b1, b2) = best?;
        let (p, n, uv) = self.corners(tri)?;
        let b = [1.0 - b1 - b2, b1, b2];
        let normal = (b[0] * n[0] + b[1] * n[1] + b[2] * n[2]) / t;
        let unit_normal = normal.normalize_or_zero();
        let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
        let (d1, d2) = (uv[1] - uv[0], uv[2] - uv[0]);
        let det = d1.perp_dot(d2);
        let (dp_du, dp_dv) = if det != 0.0 && det.is_finite() {
            ((e1 * d2.y - e2 * d1.y) / det, (e2 * d1.x - e1 * d2.x) / det)
        } else {
            let du = e1.normalize_or_zero();
            (du, unit_normal.cross(du))
        };
        Some(Hit {
            t,
            point: origin + t * dir,
            normal,
            unit_normal,
            uv: b[0] * uv[0] + b[1] * uv[1] + b[2] * uv[2],
            dp_du,
            dp_dv,
            triangle: Some(tri),
        })
    }
}

fn build_node(nodes: &mut Vec<Node>, order: &mut [u32], first: u32, bounds: &[(DVec3, DVec3)]) {
    let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    let (mut clo, mut chi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    let centroid = |i: u32| (bounds[i as usize].0 + bounds[i as usize].1) / 2.0;
    for &i in order.iter() {
        lo = lo.min(bounds[i as usize].0);
        hi = hi.max(bounds[i as usize].1);
        clo = clo.min(centroid(i));
        chi = chi.max(centroid(i));
    }
    let here = nodes.len();
    nodes.push(Node { lo, hi, first, count: order.len() as u32 });
    let extent = chi - clo;
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let splittable = extent[axis] > 0.0;
    if order.len() <= LEAF_SIZE || !splittable {
        return;
    }
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |&a, &b| centroid(a)[axis].total_cmp(&centroid(b)[axis]));
    let (left, right) = order.split_at_mut(mid);
    build_node(nodes, left, first, bounds);
    let second = nodes.len() as u32;
    build_node(nodes, right, first + mid as u32, bounds);
    nodes[here].first = second;
    nodes[here].count = 0;
}

/// Slab test: does the ray enter the box before `t_max`?
fn box_hit(lo: DVec3, hi: DVec3, origin: DVec3, inv: DVec3, t_max: f64) -> bool {
    let (a, b) = ((lo - origin) * inv, (hi - origin) * inv);
    let enter = a.min(b).max_element().max(T_MIN);
    let exit = a.max(b).min_element().min(t_max);
    enter <= exit
}

/// Moeller-Trumbore: (t, b1, b2) with the hit at `(1 - b1 - b2) p0 + b1 p1 + b2 p2`.
fn triangle_hit(p: [DVec3; 3], origin: DVec3, dir: DVec3) -> Option<(f64, f64, f64)> {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let pv = dir.cross(e2);
    let det = e1.dot(pv);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let s = origin - p[0];
    let b1 = s.dot(pv) / det;
    if !(0.0..=1.0).contains(&b1) {
        return None;
    }
    let q = s.cross(e1);
    let b2 = dir.dot(q) / det;
    if !(b2 >= 0.0 && b1 + b2 <= 1.0) {
        return None;
    }
    let t = e2.dot(q) / det;
    (t > T_MIN).then_some((t, b1, b2))
}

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
    /// Surface parameters (u, v) (see [`Shape`]).
    pub uv: DVec2,
    /// dP/du (the main direction h of a bump map).
    pub dp_du: DVec3,
    /// dP/dv.
    pub dp_dv: DVec3,
    /// Index of the triangle hit, for meshes.
    pub triangle: Option<u32>,
}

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

/// dP and dn_I for one-pixel steps, where `v` is the ray direction given to [`intersect`]
/// (from `camera.eye`) and `dv_dx`, `dv_dy` its per-pixel steps (the camera's right and up).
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

/// The component of `x` perpendicular to the unit `axis`.
fn perp(x: DVec3, axis: DVec3) -> DVec3 {
    x - axis * axis.dot(x)
}

/// A right-handed orthonormal (ex, ey) with ex x ey = axis.
fn frame(axis: DVec3) -> (DVec3, DVec3) {
    let ex = axis.any_orthonormal_vector();
    (ex, axis.cross(ex))
}

/// Real roots of `a t^2 + b t + c`, ascending (a = 0: the linear root).
fn quadratic(a: f64, b: f64, c: f64) -> ([f64; 2], usize) {
    if a == 0.0 {
        return if b != 0.0 { ([-c / b, 0.0], 1) } else { ([0.0; 2], 0) };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return ([0.0; 2], 0);
    }
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    if q == 0.0 {
        return ([0.0; 2], 2);
    }
    let (r1, r2) = (q / a, c / q);
    ([r1.min(r2), r1.max(r2)], 2)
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

/// `(p(x), p'(x))` for ascending coefficients.
fn horner(c: &[f64], x: f64) -> (f64, f64) {
    c.iter().rev().fold((0.0, 0.0), |(f, df), &ci| (f * x + ci, df * x + f))
}

/// Real roots in (lo, hi] of the polynomial with ascending coefficients `c` (degree 1 to 4),
/// ascending: the roots of the derivative (found the same way) split [lo, hi] into monotonic
/// pieces, and each piece with a sign change holds one root, refined by Newton steps kept
/// inside the bracket.
fn real_roots(c: &[f64], lo: f64, hi: f64) -> ([f64; 4], usize) {
    let mut out = ([0.0; 4], 0);
    let deg = c.len().saturating_sub(1).min(4);
    if deg == 0 {
        return out;
    }
    let mut dc = [0.0; 4];
    for (i, d) in dc.iter_mut().enumerate().take(deg) {
        *d = (i + 1) as f64 * c[i + 1];
    }
    let (crit, nc) = real_roots(&dc[..deg], lo, hi);
    let mut a = lo;
    for b in crit[..nc].iter().copied().chain(std::iter::once(hi)) {
        if let Some(r) = bracketed_root(&c[..=deg], a, b) {
            out.0[out.1] = r;
            out.1 += 1;
        }
        a = b;
    }
    out
}

/// The root in (a, b] of a polynomial monotonic there, if its sign changes.
fn bracketed_root(c: &[f64], mut a: f64, mut b: f64) -> Option<f64> {
    let fb = horner(c, b).0;
    if fb == 0.0 {
        return Some(b);
    }
    let fa = horner(c, a).0;
    if fa == 0.0 || (fa < 0.0) == (fb < 0.0) {
        return None;
    }
    let a_negative = fa < 0.0;
    let mut x = 0.5 * (a + b);
    for _ in 0..100 {
        let (f, df) = horner(c, x);
        if f == 0.0 {
            break;
        }
        if (f < 0.0) == a_negative {
            a = x;
        } else {
            b = x;
        }
        let newton = x - f / df;
        let next = if newton > a && newton < b { newton } else { 0.5 * (a + b) };
        if next == x {
            break;
        }
        x = next;
    }
    Some(x)
}

/// The unflipped normal field of an analytic shape at a surface point (zero for meshes,
/// which [`Mesh::intersect`] handles).
fn normal_field(shape: &Shape, p: DVec3) -> DVec3 {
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
fn shape_operator(shape: &Shape, p: DVec3, dp: DVec3) -> DVec3 {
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

/// A grid mesh over angles (phi, theta) in [-pi, pi] x [theta0, theta1]: `segments + 1`
/// columns by `rings + 1` rows (the seam duplicated), two triangles per cell, counter-
/// clockwise about the outward normal.
fn grid_mesh(segments: u32, rings: u32, theta: (f64, f64), vertex: impl Fn(f64, f64) -> (DVec3, DVec3, DVec2)) -> Mesh {
    let (segments, rings) = (segments.clamp(3, 4096), rings.clamp(3, 4096));
    let (mut positions, mut normals, mut uvs) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..=rings {
        let th = theta.0 + (theta.1 - theta.0) * f64::from(j) / f64::from(rings);
        for i in 0..=segments {
            let phi = -std::f64::consts::PI + std::f64::consts::TAU * f64::from(i) / f64::from(segments);
            let (p, n, uv) = vertex(phi, th);
            positions.push(p);
            normals.push(n);
            uvs.push(uv);
        }
    }
    let row = segments + 1;
    let mut triangles = Vec::new();
    for j in 0..rings {
        for i in 0..segments {
            let a = j * row + i;
            let (b, c, d) = (a + 1, a + row + 1, a + row);
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    Mesh::build(positions, normals, uvs, triangles)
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

/// Vertex `i` of a flat xyz array.
fn vec3<T: Copy + Into<f64>>(s: &[T], i: usize) -> DVec3 {
    DVec3::new(s[3 * i].into(), s[3 * i + 1].into(), s[3 * i + 2].into())
}

/// Loads a Wavefront OBJ (all models merged, faces triangulated). Vertex normals are
/// required; texture coordinates are optional (zeros without). Errors name the file.
pub fn load_obj(path: impl AsRef<Path>) -> Result<Mesh, String> {
    let path = path.as_ref();
    let name = path.display();
    let (models, _materials) = tobj::load_obj(path, &tobj::GPU_LOAD_OPTIONS).map_err(|e| format!("{name}: {e}"))?;
    let (mut positions, mut normals, mut uvs, mut triangles) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for model in &models {
        let m = &model.mesh;
        let count = m.positions.len() / 3;
        if m.indices.is_empty() {
            continue;
        }
        if m.normals.len() != 3 * count {
            return Err(format!("{name}: model '{}' has no vertex normals (vn)", model.name));
        }
        let base =
            u32::try_from(positions.len() + count).map_err(|_| format!("{name}: too many vertices"))? - count as u32;
        for i in 0..count {
            positions.push(vec3(&m.positions, i));
            normals.push(vec3(&m.normals, i));
            uvs.push(if m.texcoords.len() == 2 * count {
                DVec2::new(m.texcoords[2 * i].into(), m.texcoords[2 * i + 1].into())
            } else {
                DVec2::ZERO
            });
        }
        for t in m.indices.chunks_exact(3) {
            if t.iter().any(|&i| i as usize >= count) {
                return Err(format!("{name}: face index past {count} vertices"));
            }
            triangles.push([t[0] + base, t[1] + base, t[2] + base]);
        }
    }
    Mesh::new(positions, normals, uvs, triangles).map_err(|e| format!("{name}: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::reference::{reflect, reflected_derivative};

    fn camera(eye: DVec3, target: DVec3) -> Camera {
        Camera::look_at(32, 24, 40.0, eye, target, DVec3::Y).unwrap()
    }

    fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
        (a - b).length() <= tol
    }

    #[test]
    fn camera_rays_and_projection() {
        let cam = Camera::look_at(200, 100, 90.0, DVec3::ZERO, -DVec3::Z, DVec3::Y).unwrap();
        assert!(close(cam.right, DVec3::X, 1e-15) && close(cam.up, DVec3::Y, 1e-15));
        assert!((cam.z0 - 50.0).abs() < 1e-12);
        assert!(close(cam.view(100.0, 50.0), DVec3::new(0.0, 0.0, -50.0), 1e-12));
        assert!(close(cam.view(100.5, 49.5), DVec3::new(0.5, 0.5, -50.0), 1e-12));
        let (px, py, depth) = cam.project(cam.eye + 3.0 * cam.view(10.25, 20.5)).unwrap();
        assert!((px - 10.25).abs() < 1e-9 && (py - 20.5).abs() < 1e-9);
        assert!((depth - 150.0).abs() < 1e-9);
        assert_eq!(cam.project(DVec3::new(0.0, 0.0, 1.0)), None);
        let bad = [
            Camera::look_at(0, 10, 45.0, DVec3::ZERO, DVec3::Z, DVec3::Y),
            Camera::look_at(10, 10, 180.0, DVec3::ZERO, DVec3::Z, DVec3::Y),
            Camera::look_at(10, 10, 45.0, DVec3::ZERO, DVec3::ZERO, DVec3::Y),
            Camera::look_at(10, 10, 45.0, DVec3::ZERO, DVec3::Y, DVec3::Y),
            Camera::look_at(10, 10, f64::NAN, DVec3::ZERO, DVec3::Z, DVec3::Y),
        ];
        assert!(bad.iter().all(Result::is_err));
    }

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

    fn torus_mesh(segments: u32, rings: u32) -> Mesh {
        let axis = DVec3::new(0.1, 1.0, 0.3).normalize();
        tessellate_torus(DVec3::ZERO, axis, 1.0, 0.35, segments, rings)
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

    #[test]
    fn bvh_agrees_with_brute_force_and_the_analytic_torus() {
        let mesh = torus_mesh(48, 24);
        let axis = DVec3::new(0.1, 1.0, 0.3).normalize();
        let exact = Shape::Torus { centre: DVec3::ZERO, axis, major: 1.0, minor: 0.35 };
        let shape = Shape::Mesh(mesh.clone());
        let cam = camera(DVec3::new(0.0, 2.5, 4.0), DVec3::ZERO);
        let mut hits = 0;
        for j in 0..cam.height {
            for i in 0..cam.width {
                let v = cam.view(f64::from(i) + 0.5, f64::from(j) + 0.5);
                let brute = (0..mesh.triangles.len() as u32)
                    .filter_map(|k| {
                        let (p, _, _) = mesh.corners(k)?;
                        triangle_hit(p, cam.eye, v).map(|h| (h.0, k))
                    })
                    .min_by(|a, b| a.0.total_cmp(&b.0));
                let got = intersect(&shape, cam.eye, v);
                assert_eq!(got.map(|h| (h.t, h.triangle.unwrap())), brute);
                let exact_hit = intersect(&exact, cam.eye, v);
                let facing = exact_hit.is_some_and(|a| a.normal.dot(v.normalize()) < -0.3);
                if let (Some(m), Some(a), true) = (got, exact_hit, facing) {
                    // Within the tessellation's sagitta (r (1 - cos(pi/24)) ~ 3e-3).
                    assert!((m.point - a.point).length() < 0.02);
                    assert!(m.unit_normal.dot(a.normal) > 0.98);
                    hits += 1;
                }
            }
        }
        assert!(hits > 50);
    }

    #[test]
    fn mesh_validation_and_obj_loading() {
        let tri = vec![[0, 1, 2]];
        let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y];
        assert!(Mesh::new(p.clone(), vec![DVec3::Z; 3], vec![DVec2::ZERO; 3], tri.clone()).is_ok());
        assert!(Mesh::new(p.clone(), vec![DVec3::Z; 2], vec![DVec2::ZERO; 3], tri).is_err());
        assert!(Mesh::new(p, vec![DVec3::Z; 3], vec![DVec2::ZERO; 3], vec![[0, 1, 3]]).is_err());

        let dir = std::env::temp_dir().join(format!("footprint-geometry-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let missing = dir.join("missing.obj");
        let err = load_obj(&missing).unwrap_err();
        assert!(err.contains("missing.obj"), "{err}");
        let quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
        let bare = dir.join("bare.obj");
        std::fs::write(&bare, format!("{quad}f 1 2 3 4\n")).unwrap();
        let err = load_obj(&bare).unwrap_err();
        assert!(err.contains("bare.obj") && err.contains("normals"), "{err}");
        let good = dir.join("good.obj");
        std::fs::write(&good, format!("{quad}vn 0 0 1\nf 1//1 2//1 3//1 4//1\n")).unwrap();
        let mesh = load_obj(&good).unwrap();
        assert_eq!((mesh.positions.len(), mesh.triangles.len()), (4, 2));
        assert!(mesh.uvs.iter().all(|&uv| uv == DVec2::ZERO));
        let hit = intersect(&Shape::Mesh(mesh), DVec3::new(0.3, 0.6, 2.0), -DVec3::Z).unwrap();
        assert!((hit.t - 2.0).abs() < 1e-12 && close(hit.unit_normal, DVec3::Z, 1e-12));
        // Without uvs the tangents are still a right-handed frame.
        assert!(hit.dp_du.cross(hit.dp_dv).dot(hit.normal) > 0.0);
        std::fs::remove_dir_all(&dir).unwrap();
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
