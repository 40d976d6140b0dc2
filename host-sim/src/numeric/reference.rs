//! The plain f64 reference of method.md sections 2 and 2b, written straight from the
//! equations with glam and independent of the generic `footprint-core` pipeline. Eigenvectors
//! are exact (step 9 "Exact mode"); uv, K and the axes are in face units.

use crate::numeric::fragment::{FootprintF64, FragmentF64};
use footprint_core::Flags;
use glam::{DMat2, DVec2, DVec3};

/// Per face code (section 1): major axis m, then index and sign of sc (i, s_i) and of tc (j, s_j).
const FACES: [(usize, usize, f64, usize, f64); 6] = [
    (0, 2, -1.0, 1, -1.0), // +x: sc = -rz, tc = -ry
    (0, 2, 1.0, 1, -1.0),  // -x: sc = +rz, tc = -ry
    (1, 0, 1.0, 2, 1.0),   // +y: sc = +rx, tc = +rz
    (1, 0, 1.0, 2, -1.0),  // -y: sc = +rx, tc = -rz
    (2, 0, 1.0, 1, -1.0),  // +z: sc = +rx, tc = -ry
    (2, 0, -1.0, 1, -1.0), // -z: sc = -rx, tc = -ry
];

fn face_row(face: u8) -> (usize, usize, f64, usize, f64) {
    FACES[usize::from(face.min(5))]
}

/// Step 1 (Appendix A) with the frame_fallback guard of 2b: `n = n_I/|n_I|`,
/// `e1 = (h x n)/|h x n|`, `e2 = n x e1`. When `|h x n|^2 <= 2^-20 |h|^2 |n|^2` (h = 0
/// included), h is replaced by the axis of n's smallest-magnitude component (ties x, y, z)
/// and the third value is true.
pub fn local_frame(n_i: DVec3, h: DVec3) -> (DVec3, DVec3, bool) {
    let n = n_i.normalize_or_zero();
    let c = h.cross(n);
    let fallback = c.length_squared() <= (-20f64).exp2() * h.length_squared() * n.length_squared();
    let c = if fallback {
        let a = n.abs();
        let axis = if a.x <= a.y && a.x <= a.z {
            DVec3::X
        } else if a.y <= a.z {
            DVec3::Y
        } else {
            DVec3::Z
        };
        axis.cross(n)
    } else {
        c
    };
    let e1 = c.normalize_or_zero();
    (e1, n.cross(e1), fallback)
}

/// Step 2: `n_mod = n_I + |n_I| (b1 e1 + b2 e2)`.
pub fn perturbed_normal(n_i: DVec3, e1: DVec3, e2: DVec3, b: [f64; 2]) -> DVec3 {
    n_i + n_i.length() * (b[0] * e1 + b[1] * e2)
}

/// Step 3, eq. 4: `v_r = v (n.n) - 2 n (v.n)` (unnormalised, |v_r| = |v| |n|^2).
pub fn reflect(v: DVec3, n: DVec3) -> DVec3 {
    v * n.dot(n) - 2.0 * n * v.dot(n)
}

/// Step 7: the directional derivative of eq. 4 with respect to the normal,
/// `(dv_r/dn) w = 2 v (n.w) - 2 (v.n) w - 2 n (v.w)`.
pub fn bump_derivative(v: DVec3, n: DVec3, w: DVec3) -> DVec3 {
    2.0 * v * n.dot(w) - 2.0 * v.dot(n) * w - 2.0 * n * v.dot(w)
}

/// Step 4, eqs. 5, 8, 9: `dv_r/dx = (n.n) v_x - 2 n (n.v_x)` (aperture)
/// `+ 2 v (n.n_x) - 2 (v.n) n_x - 2 n (v.n_x)` (curvature), with n = n_mod and n_x = dn_I/dx.
pub fn reflected_derivative(v: DVec3, n: DVec3, v_x: DVec3, n_x: DVec3) -> DVec3 {
    n.dot(n) * v_x - 2.0 * n * n.dot(v_x) + bump_derivative(v, n, n_x)
}

/// Section 1: the face of r (major axis = largest |component|, ties z over y over x), its
/// face coordinates `u = sc/|ma|`, `v = tc/|ma|`, and the face_tie flag (the two largest
/// |components| are equal). r = 0 gives face +z, uv (0, 0) and a tie.
pub fn select_face(r: DVec3) -> (u8, [f64; 2], bool) {
    let a = r.abs();
    let (m, second) = if a.z >= a.y && a.z >= a.x {
        (2, a.x.max(a.y))
    } else if a.y >= a.x {
        (1, a.x.max(a.z))
    } else {
        (0, a.y.max(a.z))
    };
    let face = 2 * m as u8 + u8::from(r[m] < 0.0);
    let (_, i, si, j, sj) = face_row(face);
    let inv = if a[m] > 0.0 { 1.0 / a[m] } else { 0.0 };
    (face, [si * r[i] * inv, sj * r[j] * inv], second == a[m])
}

/// Step 5, eq. 6: the rows du/dr and dv/dr of the face Jacobian J,
/// `du/dr = (s/|r_m|) (e_i - (r_i/r_m) e_m)`, likewise v. Invalid codes are taken as -z;
/// r_m = 0 (unreachable once v_r != 0) gives zero rows.
pub fn face_jacobian(r: DVec3, face: u8) -> [DVec3; 2] {
    let (m, i, si, j, sj) = face_row(face);
    if r[m] == 0.0 {
        return [DVec3::ZERO; 2];
    }
    let row = |k: usize, s: f64| {
        let mut g = DVec3::ZERO;
        g[k] = 1.0;
        g[m] -= r[k] / r[m];
        g * (s / r[m].abs())
    };
    [row(i, si), row(j, sj)]
}

/// Steps 6-8, eqs. 3, 10-13: `K = K12 + K3` with `K12 = rho^2 D D^T`, `K3 = B' B'^T`,
/// `B' = (M |n_I| [e1 e2]) B`, B = [[d1, d2], [0, d3]]; `me` is M |n_I| [e1 e2] (2x2, zero
/// without bump). Returns K as (a, b, c) and det K from factors: the sum of the squared 2x2
/// minors of F = [rho D | B'] (step 7).
pub fn covariance(d: DMat2, me: DMat2, rough: [f64; 3], rho: f64) -> ([f64; 3], f64) {
    let b = DMat2::from_cols(DVec2::new(rough[0], 0.0), DVec2::new(rough[1], rough[2]));
    let (rd, bp) = (d * rho, me * b);
    let f = [rd.x_axis, rd.y_axis, bp.x_axis, bp.y_axis];
    let mut k = [0.0; 3];
    let mut det = 0.0;
    for (p, c) in f.iter().enumerate() {
        k[0] += c.x * c.x;
        k[1] += c.x * c.y;
        k[2] += c.y * c.y;
        for e in &f[p + 1..] {
            det += c.perp_dot(*e).powi(2);
        }
    }
    (k, det)
}

/// Step 9, eqs. 15-20, exact mode: `q = sqrt((c-a)^2 + 4b^2)`, `lambda1^2 = (a+c+q)/2`,
/// `lambda2^2 = min(lambda1^2, max(0, det K/lambda1^2))` (0 when lambda1^2 = 0); r1 =
/// normalise (b, lambda1^2 - a) if c >= a, else (lambda1^2 - c, b); isotropic K (c - a = 0,
/// b = 0) gives r1 = (0, 1) and true as the fourth value.
pub fn eigen(k: [f64; 3], det_k: f64) -> (f64, f64, [f64; 2], bool) {
    let [a, b, c] = k;
    let l1 = (a + c + ((c - a).powi(2) + 4.0 * b * b).sqrt()) / 2.0;
    let l2 = if l1 > 0.0 { l1.min((det_k / l1).max(0.0)) } else { 0.0 };
    let isotropic = c - a == 0.0 && b == 0.0;
    let r1 = if isotropic {
        DVec2::Y
    } else if c >= a {
        DVec2::new(b, l1 - a).normalize_or(DVec2::Y)
    } else {
        DVec2::new(l1 - c, b).normalize_or(DVec2::Y)
    };
    (l1, l2, r1.to_array(), isotropic)
}

/// Step 10 (Texram): `L = lambda face_size/2` texels; N = the smallest power of two
/// p <= max_aniso with `p max(L2, 1) >= max(L1, 1)`, else max_aniso and aniso_clamped;
/// `lod = log2(max(L2, L1/max_aniso))`, 0 for an argument under one texel, clamped to
/// log2(face_size) with lod_clamped. Returns (N, lod, aniso_clamped, lod_clamped).
pub fn assemble(lambda1: f64, lambda2: f64, face_size: u32, max_aniso: u32) -> (u32, f64, bool, bool) {
    let half = f64::from(face_size) / 2.0;
    let (t1, t2) = (lambda1 * half, lambda2 * half);
    let mut p = 1u32;
    let n = loop {
        if p > max_aniso {
            break None;
        }
        if f64::from(p) * t2.max(1.0) >= t1.max(1.0) {
            break Some(p);
        }
        match p.checked_mul(2) {
            Some(q) => p = q,
            None => break None,
        }
    };
    let arg = t2.max(t1 / f64::from(max_aniso));
    let lod = if arg < 1.0 { 0.0 } else { arg.log2() };
    let top = f64::from(face_size).log2();
    (n.unwrap_or(max_aniso), lod.min(top), n.is_none(), lod > top)
}

/// The defined output of a degenerate fragment (2b: n_I = 0 or v_r = 0).
fn degenerate(face_size: u32) -> FootprintF64 {
    FootprintF64 {
        face: 4,
        uv: [0.0; 2],
        k: [0.0; 3],
        axes: [0.0; 2],
        major: [0.0, 1.0],
        probes: 1,
        lod: f64::from(face_size).log2(),
        flags: Flags::DEGENERATE.0,
    }
}

/// Steps 1-2 of a fragment: the normal the ray reflects off and what the bump adds.
#[derive(Clone, Copy, Debug)]
pub struct Surface {
    /// n_mod with a bump, n_I without.
    pub n: DVec3,
    /// The bump columns |n_I| e1, |n_I| e2 (zero without a bump).
    pub bump_columns: [DVec3; 2],
    /// The roughness factor B (zero without a bump).
    pub rough: [f64; 3],
    /// The local frame fell back to an axis (h parallel to n).
    pub frame_fallback: bool,
}

/// Steps 1-2: the local frame and the perturbed normal, when the fragment has a bump.
pub fn surface(frag: &FragmentF64) -> Surface {
    match frag.bump {
        Some(bump) => {
            let (e1, e2, frame_fallback) = local_frame(frag.n, bump.h);
            let len_n = frag.n.length();
            Surface {
                n: perturbed_normal(frag.n, e1, e2, bump.b),
                bump_columns: [len_n * e1, len_n * e2],
                rough: bump.rough,
                frame_fallback,
            }
        }
        None => Surface { n: frag.n, bump_columns: [DVec3::ZERO; 2], rough: [0.0; 3], frame_fallback: false },
    }
}

/// `vs` times the power of two that puts the largest |component| of `vs[0]` (the group's
/// base vector) in [1/2, 1): exact, unless a component leaves f64's range (then the result
/// is not finite and `eval` says so); a zero base vector leaves the group as it is.
fn unit_scaled<const N: usize>(vs: [DVec3; N]) -> [DVec3; N] {
    let largest = vs[0].abs().max_element();
    if largest == 0.0 || !largest.is_finite() {
        return vs;
    }
    let (_, e) = libm::frexp(largest);
    vs.map(|v| DVec3::new(libm::scalbn(v.x, -e), libm::scalbn(v.y, -e), libm::scalbn(v.z, -e)))
}

/// The whole pipeline of method.md section 2 (steps 1-10, exact eigenvectors) with the
/// guards and flags of 2b. The footprint is the same for any scale of the groups (v, dv/dx,
/// dv/dy), (n_I, dn_I/dx, dn_I/dy) and h, so each is first scaled by a power of two that
/// puts its base vector's largest |component| near 1 (exact): a subnormal or huge v, n_I or
/// h is computed as its scaled twin, not underflowed to a degenerate fragment.
pub fn footprint(frag: &FragmentF64) -> FootprintF64 {
    unscaled_footprint(&scaled(frag))
}

/// `frag` with each group scaled by the power of two [`footprint`] scales it by (exact):
/// (v, dv/dx, dv/dy), (n_I, dn_I/dx, dn_I/dy) and h.
pub fn scaled(frag: &FragmentF64) -> FragmentF64 {
    let mut scaled = *frag;
    [scaled.v, scaled.dv_dx, scaled.dv_dy] = unit_scaled([frag.v, frag.dv_dx, frag.dv_dy]);
    [scaled.n, scaled.dn_dx, scaled.dn_dy] = unit_scaled([frag.n, frag.dn_dx, frag.dn_dy]);
    if let Some(bump) = scaled.bump.as_mut() {
        [bump.h] = unit_scaled([bump.h]);
    }
    scaled
}

/// Steps 1-3 and the face of section 1: what a fragment's centre ray needs, without K.
#[derive(Clone, Copy, Debug)]
pub struct Centre {
    /// The surface of steps 1-2.
    pub surface: Surface,
    /// The reflected ray of eq. 4, rotated by A when the fragment has a rotation.
    pub ray: DVec3,
    /// Its face code.
    pub face: u8,
    /// Its face coordinates.
    pub uv: [f64; 2],
    /// The flags these steps raise: frame_fallback, backfacing, face_tie.
    pub flags: Flags,
}

/// [`Centre`] of a fragment (groups scaled as [`footprint`] scales them); None where the
/// fragment is degenerate (2b: n_I = 0 or v_r = 0).
pub fn centre(frag: &FragmentF64) -> Option<Centre> {
    scaled_centre(&scaled(frag))
}

/// [`centre`] of a fragment whose groups are already scaled.
fn scaled_centre(frag: &FragmentF64) -> Option<Centre> {
    let mut flags = Flags::NONE;
    if frag.n.length() == 0.0 {
        return None;
    }
    let surface = surface(frag);
    flags.raise_if(surface.frame_fallback, Flags::FRAME_FALLBACK);
    let r = reflect(frag.v, surface.n);
    if r == DVec3::ZERO {
        return None;
    }
    flags.raise_if(frag.v.dot(surface.n) >= 0.0, Flags::BACKFACING);
    let ray = frag.rotation.map_or(r, |a| a * r);
    let (face, uv, tie) = select_face(ray);
    flags.raise_if(tie, Flags::FACE_TIE);
    Some(Centre { surface, ray, face, uv, flags })
}

/// [`footprint`] of a fragment whose groups are already scaled.
fn unscaled_footprint(frag: &FragmentF64) -> FootprintF64 {
    let Some(Centre { surface: Surface { n, bump_columns: w, rough, .. }, ray, face, uv, flags }) = scaled_centre(frag)
    else {
        return degenerate(frag.face_size);
    };
    let v = frag.v;
    let mut cols = [
        reflected_derivative(v, n, frag.dv_dx, frag.dn_dx),
        reflected_derivative(v, n, frag.dv_dy, frag.dn_dy),
        bump_derivative(v, n, w[0]),
        bump_derivative(v, n, w[1]),
    ];
    if let Some(a) = frag.rotation {
        cols = cols.map(|c| a * c);
    }
    let [ju, jv] = face_jacobian(ray, face);
    let [d0, d1, m0, m1] = cols.map(|c| DVec2::new(ju.dot(c), jv.dot(c)));
    let (k, det) = covariance(DMat2::from_cols(d0, d1), DMat2::from_cols(m0, m1), rough, frag.pixel_radius);
    shaped(face, uv, k, det, frag.face_size, frag.max_aniso, flags)
}

/// Steps 9-10 (exact eigenvectors) of K = (a, b, c) with determinant `det`: the footprint
/// centred at `uv` on `face`, with `flags` and those the two steps raise.
pub fn shaped(
    face: u8,
    uv: [f64; 2],
    k: [f64; 3],
    det: f64,
    face_size: u32,
    max_aniso: u32,
    flags: Flags,
) -> FootprintF64 {
    let mut flags = flags;
    let (l1, l2, major, isotropic) = eigen(k, det);
    flags.raise_if(isotropic, Flags::ISOTROPIC);
    let axes = [l1.sqrt(), l2.sqrt()];
    let (probes, lod, aniso_clamped, lod_clamped) = assemble(axes[0], axes[1], face_size, max_aniso);
    flags.raise_if(aniso_clamped, Flags::ANISO_CLAMPED);
    flags.raise_if(lod_clamped, Flags::LOD_CLAMPED);
    FootprintF64 { face, uv, k, axes, major, probes, lod, flags: flags.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::fragment::BumpF64;
    use glam::DMat3;

    fn close(x: f64, y: f64, rel: f64) -> bool {
        (x - y).abs() <= rel * y.abs().max(1e-300)
    }

    #[test]
    fn core_issue_example() {
        let mut f = FragmentF64::new(DVec3::new(100.0, 50.0, -800.0), DVec3::new(0.2, 0.1, 1.0));
        f.dn_dx = DVec3::new(0.001, 0.0, 0.0);
        f.dn_dy = DVec3::new(0.0, 0.001, 0.0);
        let fp = footprint(&f);
        assert_eq!((fp.face, fp.probes, fp.lod, fp.flags), (4, 2, 0.0, 0));
        let got = [fp.uv[0], fp.uv[1], fp.k[0], fp.k[1], fp.k[2], fp.axes[0], fp.axes[1], fp.major[0], fp.major[1]];
        let want = [0.58451, -0.29225, 1.8651e-5, -2.6207e-6, 1.4720e-5, 4.4679e-3, 3.6620e-3, 0.89443, -0.44721];
        for (g, w) in got.iter().zip(want) {
            assert!(close(*g, w, 5e-5), "{got:?}");
        }
    }

    /// Face coordinates of the (rotated) reflected ray, on a fixed face.
    fn uv_on(face: u8, v: DVec3, n: DVec3, a: DMat3) -> DVec2 {
        let r = a * reflect(v, n);
        let (m, i, si, j, sj) = face_row(face);
        DVec2::new(si * r[i], sj * r[j]) / r[m].abs()
    }

    #[test]
    fn derivatives_match_central_differences() {
        let a = DMat3::from_euler(glam::EulerRot::XYZ, 0.3, -0.2, 0.1);
        let cases = [
            (DVec3::new(100.0, 50.0, -800.0), DVec3::new(0.2, 0.1, 1.0), DMat3::IDENTITY),
            (DVec3::new(-300.0, 120.0, -500.0), DVec3::new(0.5, -0.3, 0.8), a),
            (DVec3::new(40.0, -260.0, -300.0), DVec3::new(-0.1, 0.7, 0.6), a),
        ];
        for (v, n, rot) in cases {
            let mut f = FragmentF64::new(v, n);
            f.dv_dx = DVec3::new(1.0, 0.1, 0.0);
            f.dn_dx = DVec3::new(0.004, -0.002, 0.001);
            f.dn_dy = DVec3::new(-0.001, 0.003, 0.002);
            f.rotation = Some(rot);
            let fp = footprint(&f);
            let h = 1e-4;
            let col = |dv: DVec3, dn: DVec3| {
                (uv_on(fp.face, v + h * dv, n + h * dn, rot) - uv_on(fp.face, v - h * dv, n - h * dn, rot)) / (2.0 * h)
            };
            let d = DMat2::from_cols(col(f.dv_dx, f.dn_dx), col(f.dv_dy, f.dn_dy));
            let k = d * d.transpose();
            let scale = k.x_axis.x + k.y_axis.y;
            for (g, w) in fp.k.iter().zip([k.x_axis.x, k.y_axis.x, k.y_axis.y]) {
                assert!((g - w).abs() <= 1e-6 * scale, "{:?} vs {k:?}", fp.k);
            }
            // The stage functions' D itself, entry by entry.
            let r = rot * reflect(v, n);
            let [ju, jv] = face_jacobian(r, fp.face);
            for (dv, dn, fd) in [(f.dv_dx, f.dn_dx, d.x_axis), (f.dv_dy, f.dn_dy, d.y_axis)] {
                let c = rot * reflected_derivative(v, n, dv, dn);
                let an = DVec2::new(ju.dot(c), jv.dot(c));
                assert!((an - fd).length() <= 1e-6 * fd.length(), "{an} vs {fd}");
            }
        }
    }

    #[test]
    fn bump_term_matches_central_differences() {
        let (v, n_i) = (DVec3::new(-120.0, 80.0, -600.0), DVec3::new(0.1, 0.3, 2.0));
        let mut f = FragmentF64::new(v, n_i);
        let bump = BumpF64 { h: DVec3::new(1.0, 0.2, 0.0), b: [0.05, -0.1], rough: [0.02, 0.01, 0.03] };
        f.bump = Some(bump);
        let fp = footprint(&f);
        let (e1, e2, _) = local_frame(n_i, bump.h);
        let nm = perturbed_normal(n_i, e1, e2, bump.b);
        let h = 1e-6;
        let col = |w: DVec3| {
            (uv_on(fp.face, v, nm + h * w, DMat3::IDENTITY) - uv_on(fp.face, v, nm - h * w, DMat3::IDENTITY))
                / (2.0 * h)
        };
        let bp = DMat2::from_cols(col(n_i.length() * e1), col(n_i.length() * e2))
            * DMat2::from_cols(DVec2::new(0.02, 0.0), DVec2::new(0.01, 0.03));
        let r = reflect(v, nm);
        let [ju, jv] = face_jacobian(r, fp.face);
        let dd = [f.dv_dx, f.dv_dy].map(|dv| {
            let c = reflected_derivative(v, nm, dv, DVec3::ZERO);
            DVec2::new(ju.dot(c), jv.dot(c))
        });
        let k = DMat2::from_cols(dd[0], dd[1]) * DMat2::from_cols(dd[0], dd[1]).transpose() + bp * bp.transpose();
        let scale = k.x_axis.x + k.y_axis.y;
        for (g, w) in fp.k.iter().zip([k.x_axis.x, k.y_axis.x, k.y_axis.y]) {
            assert!((g - w).abs() <= 1e-6 * scale, "{:?} vs {k:?}", fp.k);
        }
        assert_eq!(fp.flags, 0);
    }

    #[test]
    fn degenerate_inputs() {
        for (v, n) in [(DVec3::new(1.0, 2.0, -3.0), DVec3::ZERO), (DVec3::ZERO, DVec3::Z)] {
            let fp = footprint(&FragmentF64::new(v, n));
            let want = FootprintF64 {
                face: 4,
                uv: [0.0; 2],
                k: [0.0; 3],
                axes: [0.0; 2],
                major: [0.0, 1.0],
                probes: 1,
                lod: 9.0,
                flags: Flags::DEGENERATE.0,
            };
            assert_eq!(fp, want);
        }
    }

    #[test]
    fn face_tie_at_the_edge() {
        // v_r = (64, 0, 64): |x| = |z|, z wins; D = diag(4, -1)/64 by hand, L = (16, 4) texels.
        let mut f = FragmentF64::new(DVec3::new(64.0, 0.0, -64.0), DVec3::Z);
        f.dv_dx = DVec3::new(4.0, 0.0, 0.0);
        let fp = footprint(&f);
        assert_eq!((fp.face, fp.uv, fp.flags), (4, [1.0, 0.0], Flags::FACE_TIE.0));
        assert_eq!((fp.k, fp.axes, fp.major), ([1.0 / 256.0, 0.0, 1.0 / 4096.0], [1.0 / 16.0, 1.0 / 64.0], [1.0, 0.0]));
        assert_eq!((fp.probes, fp.lod), (4, 2.0));
    }

    #[test]
    fn isotropic_mirror_head_on() {
        // v_r = (0, 0, 64), D = diag(1, -1)/64: K = I/4096, L = 4 texels, lod 2.
        let fp = footprint(&FragmentF64::new(DVec3::new(0.0, 0.0, -64.0), DVec3::Z));
        assert_eq!((fp.face, fp.uv, fp.k), (4, [0.0, 0.0], [1.0 / 4096.0, 0.0, 1.0 / 4096.0]));
        assert_eq!((fp.axes, fp.major, fp.probes, fp.lod), ([1.0 / 64.0; 2], [0.0, 1.0], 1, 2.0));
        assert_eq!(fp.flags, Flags::ISOTROPIC.0);
    }

    #[test]
    fn frame_fallback_backfacing_and_clamps() {
        let (e1, e2, fb) = local_frame(DVec3::new(0.0, 0.0, 3.0), DVec3::Z);
        assert!(fb && e1 == -DVec3::Y && e2 == DVec3::X); // h := x (tie x over y): e1 = x cross z
        let mut f = FragmentF64::new(DVec3::new(0.0, 0.0, -1.0), DVec3::Z);
        f.bump = Some(BumpF64 { h: DVec3::ZERO, b: [0.0, 0.0], rough: [0.0; 3] });
        f.v = DVec3::new(0.0, 0.0, 1.0);
        let fp = footprint(&f);
        assert_eq!(fp.flags, (Flags::FRAME_FALLBACK | Flags::BACKFACING | Flags::ISOTROPIC).0);
        assert_eq!((fp.face, fp.probes, fp.lod), (5, 1, 8.0));
        assert_eq!(assemble(1.0, 1e-6, 512, 16), (16, 4.0, true, false));
        assert_eq!(assemble(8.0, 8.0, 512, 16), (1, 9.0, false, true));
        assert_eq!(assemble(0.0, 0.0, 512, 16), (1, 0.0, false, false));
    }
}
