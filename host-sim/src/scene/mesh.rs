//! Triangle meshes: indexed vertices with normals and uvs, a bounding volume hierarchy,
//! ray intersection with the paper's screen-space normal (method.md section 2 inputs: "we
//! need no normalized n and can omit the perspective division"), grids for the
//! tessellators, and Wavefront OBJ loading.

use super::SceneError;
use crate::scene::hit::{Hit, T_MIN};
use glam::{DVec2, DVec3};
use std::path::Path;

/// The most triangles in one BVH leaf.
const LEAF_SIZE: usize = 4;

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
    ) -> Result<Mesh, SceneError> {
        let n = positions.len();
        if normals.len() != n || uvs.len() != n {
            return Err(SceneError::invalid(
                "mesh",
                format!("{n} positions but {} normals and {} uvs", normals.len(), uvs.len()),
            ));
        }
        if triangles.is_empty() {
            return Err(SceneError::invalid("mesh", "no triangles"));
        }
        if let Some(t) = triangles.iter().find(|t| t.iter().any(|&i| i as usize >= n)) {
            return Err(SceneError::invalid("mesh", format!("triangle {t:?} indexes past {n} vertices")));
        }
        if positions.iter().any(|p| !p.is_finite()) {
            return Err(SceneError::invalid("mesh", "non-finite vertex position"));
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
    pub(super) fn corners(&self, i: u32) -> Option<([DVec3; 3], [DVec3; 3], [DVec2; 3])> {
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
    /// barycentrics: for a camera ray (dir =
    /// [`Camera::view`](crate::scene::camera::Camera::view), so t = depth/z0) this is
    /// `z0 sum_i lambda_i n_i / w_i`, the paper's screen-space interpolation without the
    /// perspective divide (times the constant z0).
    pub(super) fn intersect(&self, origin: DVec3, dir: DVec3) -> Option<Hit> {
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

/// A grid mesh over angles (phi, theta) in [-pi, pi] x [theta0, theta1]: `segments + 1`
/// columns by `rings + 1` rows (the seam duplicated), two triangles per cell, counter-
/// clockwise about the outward normal.
pub(super) fn grid_mesh(
    segments: u32,
    rings: u32,
    theta: (f64, f64),
    vertex: impl Fn(f64, f64) -> (DVec3, DVec3, DVec2),
) -> Mesh {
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

/// Vertex `i` of a flat xyz array.
fn vec3<T: Copy + Into<f64>>(s: &[T], i: usize) -> DVec3 {
    DVec3::new(s[3 * i].into(), s[3 * i + 1].into(), s[3 * i + 2].into())
}

/// Loads a Wavefront OBJ (all models merged, faces triangulated). Vertex normals are
/// required; texture coordinates are optional (zeros without). Errors name the file.
pub fn load_obj(path: impl AsRef<Path>) -> Result<Mesh, SceneError> {
    let path = path.as_ref();
    let name = path.display();
    let (models, _materials) = tobj::load_obj(path, &tobj::GPU_LOAD_OPTIONS)
        .map_err(|source| SceneError::Obj { path: path.to_path_buf(), source })?;
    let (mut positions, mut normals, mut uvs, mut triangles) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for model in &models {
        let m = &model.mesh;
        let count = m.positions.len() / 3;
        if m.indices.is_empty() {
            continue;
        }
        if m.normals.len() != 3 * count {
            return Err(SceneError::invalid(name, format!("model '{}' has no vertex normals (vn)", model.name)));
        }
        let base = u32::try_from(positions.len() + count)
            .map_err(|_| SceneError::invalid(&name, "too many vertices"))?
            - count as u32;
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
                return Err(SceneError::invalid(name, format!("face index past {count} vertices")));
            }
            triangles.push([t[0] + base, t[1] + base, t[2] + base]);
        }
    }
    Mesh::new(positions, normals, uvs, triangles).map_err(|e| e.within(name))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::shapes::{intersect, Shape};
    use crate::scene::testing::{camera, close, torus_mesh};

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
        let mesh = |e: SceneError| matches!(e, SceneError::Invalid { part, .. } if part == "mesh");
        assert!(Mesh::new(p.clone(), vec![DVec3::Z; 2], vec![DVec2::ZERO; 3], tri).is_err_and(mesh));
        assert!(Mesh::new(p, vec![DVec3::Z; 3], vec![DVec2::ZERO; 3], vec![[0, 1, 3]]).is_err_and(mesh));

        let tmp = tempfile::tempdir().expect("temporary directory");
        let dir = tmp.path();
        let missing = dir.join("missing.obj");
        let err = load_obj(&missing).unwrap_err();
        assert!(matches!(&err, SceneError::Obj { path, .. } if path == &missing), "{err:?}");
        let quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
        let bare = dir.join("bare.obj");
        std::fs::write(&bare, format!("{quad}f 1 2 3 4\n")).unwrap();
        let err = load_obj(&bare).unwrap_err();
        let named = matches!(&err, SceneError::Invalid { part, problem } if *part == bare.display().to_string() && problem.contains("normals"));
        assert!(named, "{err:?}");
        let good = dir.join("good.obj");
        std::fs::write(&good, format!("{quad}vn 0 0 1\nf 1//1 2//1 3//1 4//1\n")).unwrap();
        let mesh = load_obj(&good).unwrap();
        assert_eq!((mesh.positions.len(), mesh.triangles.len()), (4, 2));
        assert!(mesh.uvs.iter().all(|&uv| uv == DVec2::ZERO));
        let hit = intersect(&Shape::Mesh(mesh), DVec3::new(0.3, 0.6, 2.0), -DVec3::Z).unwrap();
        assert!((hit.t - 2.0).abs() < 1e-12 && close(hit.unit_normal, DVec3::Z, 1e-12));
        // Without uvs the tangents are still a right-handed frame.
        assert!(hit.dp_du.cross(hit.dp_dv).dot(hit.normal) > 0.0);
    }
}
