//! The hard cases of method.md section 3 as a fixed, named list of fragments (for the
//! accuracy study and test vectors; the property tests in `tests/` explore around them).

use crate::numeric::fragment::{BumpF64, FragmentF64};
use glam::{DMat3, DVec3};

/// One hard-case fragment with the name of its case.
pub struct HardCase {
    /// The case (method.md 3.N).
    pub case: &'static str,
    /// The fragment.
    pub fragment: FragmentF64,
}

fn f(v: [f64; 3], n: [f64; 3]) -> FragmentF64 {
    FragmentF64::new(DVec3::from_array(v), DVec3::from_array(n))
}

/// The paraboloid z = (x^2 + y^2)/(4f) - f seen from its focus, at pixel (x, y).
pub fn paraboloid(x: f64, y: f64, z0: f64) -> FragmentF64 {
    let v = DVec3::new(x, y, -z0);
    let s = z0 + v.length();
    let (dsx, dsy) = (x / v.length(), y / v.length());
    let mut fr = FragmentF64::new(v, DVec3::new(-x / s, -y / s, 1.0));
    fr.dn_dx = DVec3::new(-1.0 / s + x * dsx / (s * s), y * dsx / (s * s), 0.0);
    fr.dn_dy = DVec3::new(x * dsy / (s * s), -1.0 / s + y * dsy / (s * s), 0.0);
    fr
}

/// Every hard case, a few fragments each.
pub fn cases() -> Vec<HardCase> {
    let mut out = Vec::new();
    let mut push = |case, fragment| out.push(HardCase { case, fragment });
    for eps in [1e-2, 1e-4, 1e-6] {
        let mut g = f([0.0, 300.0, -800.0], [0.0, 800.0, 300.0 + eps * 800.0]);
        g.dn_dx = DVec3::X * 1e-3;
        push("3.1 grazing", g);
    }
    let mut away = f([0.0, 0.0, -1.0], [0.0, 1.0, 0.05]);
    away.bump = Some(BumpF64 { h: DVec3::X, b: [-0.3, 0.0], rough: [0.01, 0.0, 0.01] });
    push("3.1 bumped away", away);
    for v in [[1.0, 0.0, -1.0], [1.0, 1.0, -1.0], [1.0 + 2f64.powi(-20), 0.3, -1.0], [1.0, -1.0, -1.0]] {
        push("3.2 face edge or corner", f(v, [0.0, 0.0, 1.0]));
    }
    for s in [1e-30, 1e-150, 1e-300] {
        let mut t = f([30.0, -20.0, -500.0], [0.1 * s, 0.05 * s, s]);
        t.dn_dx = DVec3::X * s * 1e-3;
        push("3.3 vanishing reflection", t);
    }
    push("3.3 zero normal", f([30.0, -20.0, -500.0], [0.0; 3]));
    for tilt in [0.0, 2f64.powi(-11), 2f64.powi(-9)] {
        let mut h = f([50.0, 20.0, -600.0], [0.0, 0.0, 1.0]);
        h.bump = Some(BumpF64 { h: DVec3::new(tilt, 0.0, 1.0), b: [0.05, -0.02], rough: [0.01, 0.0, 0.02] });
        push("3.4 h parallel to n", h);
    }
    push("3.5 isotropic", f([0.0, 0.0, -64.0], [0.0, 0.0, 1.0]));
    let mut diag = f([0.0, 0.0, -100.0], [0.0, 0.0, 1.0]);
    diag.dv_dx = DVec3::new(1.0, 1.0, 0.0);
    diag.dv_dy = DVec3::new(0.5, -0.5, 0.0);
    push("3.5 a = c, b != 0", diag);
    let t = 30f64.to_radians();
    for ratio in [1e2, 1e4, 1e6] {
        let mut th = f([0.0, 0.0, -100.0], [0.0, 0.0, 1.0]);
        th.dv_dx = DVec3::new(t.cos(), t.sin(), 0.0);
        th.dv_dy = DVec3::new(-t.sin(), t.cos(), 0.0) / ratio;
        push("3.6 thin ellipse", th);
    }
    for scale in [1e-6, 1e-3, 1e3, 1e6] {
        let mut d = f([40.0, 10.0, -600.0], [0.1, 0.0, 1.0]);
        d.dv_dx = DVec3::X * scale * 600.0 / 256.0;
        d.dv_dy = DVec3::Y * scale * 300.0 / 256.0;
        push("3.7 dynamic range", d);
    }
    for (x, y) in [(10.0, 5.0), (-200.0, 130.0), (300.0, -280.0)] {
        push("3.8 paraboloid from its focus", paraboloid(x, y, 700.0));
    }
    let mut rank = f([10.0, 20.0, -300.0], [0.0, 0.1, 1.0]);
    rank.dv_dx = DVec3::new(1.0, 0.7, 0.0);
    rank.dv_dy = DVec3::new(3.0, 2.1, 0.0);
    push("3.9 rank-one K", rank);
    let mut rotated = f([40.0, 10.0, -600.0], [0.1, 0.0, 1.0]);
    rotated.rotation = Some(DMat3::from_rotation_y(0.7) * DMat3::from_rotation_x(0.2));
    rotated.dn_dx = DVec3::X * 1e-3;
    push("rotation", rotated);
    out
}
