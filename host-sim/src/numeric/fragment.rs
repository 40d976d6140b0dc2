//! One fragment's inputs and one footprint's outputs in plain f64, in the units of
//! method.md section 1 (face units for uv, K and the axes). Shared by the f64 reference,
//! the CLI and the cross-checks.

use glam::{DMat3, DVec3};

/// The optional bump of method.md section 2: main direction h, slope offsets (b1, b2) and
/// roughness factor B = [[d1, d2], [0, d3]].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BumpF64 {
    /// Main direction h (any length; only its direction matters).
    pub h: DVec3,
    /// Slope offsets (b1, b2) relative to a unit normal.
    pub b: [f64; 2],
    /// Roughness factor (d1, d2, d3).
    pub rough: [f64; 3],
}

/// One fragment's inputs (method.md section 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FragmentF64 {
    /// View ray v.
    pub v: DVec3,
    /// dv/dx, one pixel to the right.
    pub dv_dx: DVec3,
    /// dv/dy, one pixel up.
    pub dv_dy: DVec3,
    /// Interpolated, unnormalised normal n_I.
    pub n: DVec3,
    /// dn_I/dx.
    pub dn_dx: DVec3,
    /// dn_I/dy.
    pub dn_dy: DVec3,
    /// Bump, when the effect set has it.
    pub bump: Option<BumpF64>,
    /// Rotation A of the environment cube (v_r' = A v_r), when the effect set has it.
    pub rotation: Option<DMat3>,
    /// Face size in texels, a power of two.
    pub face_size: u32,
    /// Maximum anisotropy, a power of two.
    pub max_aniso: u32,
    /// Pixel radius rho (K12 = rho^2 D D^T).
    pub pixel_radius: f64,
}

impl FragmentF64 {
    /// A fragment with the defaults of `footprint eval`: dv/dx = (1,0,0), dv/dy = (0,1,0),
    /// no curvature, no bump, no rotation, face 512, anisotropy 16, radius 1.
    pub fn new(v: DVec3, n: DVec3) -> Self {
        FragmentF64 {
            v,
            dv_dx: DVec3::X,
            dv_dy: DVec3::Y,
            n,
            dn_dx: DVec3::ZERO,
            dn_dy: DVec3::ZERO,
            bump: None,
            rotation: None,
            face_size: 512,
            max_aniso: 16,
            pixel_radius: 1.0,
        }
    }
}

/// One footprint (method.md steps 5-10) in f64 and face units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootprintF64 {
    /// Face code 0..6 (0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z).
    pub face: u8,
    /// Face coordinates (u, v) of the centre ray.
    pub uv: [f64; 2],
    /// K = [[a, b], [b, c]] as (a, b, c), in face units squared.
    pub k: [f64; 3],
    /// Semi-axes (lambda1, lambda2), lambda1 >= lambda2 >= 0, in face units.
    pub axes: [f64; 2],
    /// The major unit vector r1.
    pub major: [f64; 2],
    /// Probe count N.
    pub probes: u32,
    /// Level of detail.
    pub lod: f64,
    /// Flag bits of method.md 2b (`footprint_core::Flags`).
    pub flags: u16,
}
