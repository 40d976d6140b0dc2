//! Cube-face coordinates (method.md section 1) on the core's face table
//! ([`Face::axes`]): the face and (u, v) of a direction, and the inverse, for lookups and for
//! probes that continue on another face. The major axis is the largest |component|, ties z
//! over y over x, the same rule as the core's `select_face`.

use footprint_core::Face;
use glam::DVec3;

/// `x` with the table's sign `sign` (+1 or -1).
fn signed(x: f64, sign: i8) -> f64 {
    if sign < 0 {
        -x
    } else {
        x
    }
}

/// The face and face coordinates (u, v) in [-1, 1] of direction `dir` (method.md section 1:
/// major axis the largest |component|, ties z over y over x; `u = sc/|ma|`, `v = tc/|ma|`
/// with sc and tc read by [`Face::axes`]). A zero or non-finite `dir` gives face +z,
/// uv (0, 0).
pub fn face_uv(dir: DVec3) -> (u8, [f64; 2]) {
    let a = dir.abs();
    if !dir.is_finite() || a.max_element() == 0.0 {
        return (Face::PosZ.code(), [0.0, 0.0]);
    }
    let major = if a.z >= a.y && a.z >= a.x {
        2
    } else if a.y >= a.x {
        1
    } else {
        0
    };
    let face = Face::from_major(major, dir[major] < 0.0);
    let axes = face.axes();
    let coord = |axis: usize, sign: i8| signed(dir[axis], sign) / a[major];
    (face.code(), [coord(axes.s_axis, axes.s_sign), coord(axes.t_axis, axes.t_sign)])
}

/// The inverse of [`face_uv`]: the (unnormalised) direction of face coordinates `uv` on
/// `face`, `sign(ma) e_m + s_i u e_i + s_j v e_j` (for +x: (1, -v, -u)); valid for uv beyond
/// [-1, 1] too. Zero for a face code above 5.
pub fn face_dir(face: u8, uv: [f64; 2]) -> DVec3 {
    let Some(face) = Face::from_code(face) else {
        return DVec3::ZERO;
    };
    let axes = face.axes();
    let mut r = DVec3::ZERO;
    r[axes.major] = if face.is_negative() { -1.0 } else { 1.0 };
    r[axes.s_axis] = signed(uv[0], axes.s_sign);
    r[axes.t_axis] = signed(uv[1], axes.t_sign);
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::testing::spiral;

    #[test]
    fn face_uv_table() {
        let axes =
            [(DVec3::X, 0), (DVec3::NEG_X, 1), (DVec3::Y, 2), (DVec3::NEG_Y, 3), (DVec3::Z, 4), (DVec3::NEG_Z, 5)];
        for (d, f) in axes {
            assert_eq!(face_uv(2.5 * d), (f, [0.0, 0.0]), "{d}");
        }
        let cases = [
            (DVec3::new(1.0, 0.5, -0.25), 0, [0.25, -0.5]),
            (DVec3::new(-2.0, 0.5, 1.0), 1, [0.5, -0.25]),
            (DVec3::new(0.4, 0.8, -0.2), 2, [0.5, -0.25]),
            (DVec3::new(0.3, -0.9, 0.6), 3, [1.0 / 3.0, -2.0 / 3.0]),
            (DVec3::new(0.5, 0.25, 1.0), 4, [0.5, -0.25]),
            (DVec3::new(-0.2, 0.4, -0.8), 5, [0.25, -0.5]),
            // Ties: z over y over x.
            (DVec3::new(1.0, 1.0, 0.0), 2, [1.0, 0.0]),
            (DVec3::new(1.0, 1.0, 1.0), 4, [1.0, -1.0]),
            (DVec3::new(-1.0, 0.0, 1.0), 4, [-1.0, 0.0]),
            (DVec3::new(0.0, -1.0, -1.0), 5, [0.0, 1.0]),
        ];
        for (d, f, uv) in cases {
            let (g, w) = face_uv(d);
            assert_eq!(g, f, "{d}");
            assert!((w[0] - uv[0]).abs() < 1e-15 && (w[1] - uv[1]).abs() < 1e-15, "{d}: {w:?}");
        }
        assert_eq!(face_uv(DVec3::ZERO), (4, [0.0, 0.0]));
        assert_eq!(face_uv(DVec3::new(f64::NAN, 1.0, 0.0)), (4, [0.0, 0.0]));
        assert_eq!(face_dir(0, [0.3, 0.7]), DVec3::new(1.0, -0.7, -0.3));
    }

    #[test]
    fn inverse_is_parallel() {
        for r in spiral(2000) {
            let (f, uv) = face_uv(r);
            assert!(uv[0].abs() <= 1.0 && uv[1].abs() <= 1.0);
            let back = face_dir(f, uv);
            assert!(back.normalize().dot(r) > 1.0 - 1e-12, "{r} -> {back}");
            assert_eq!(face_uv(back).0, f);
        }
    }
}
