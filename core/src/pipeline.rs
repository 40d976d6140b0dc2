//! The per-fragment pipeline of method.md section 2, one call from inputs to footprint,
//! with the effect set and the eigenvector mode chosen at compile time.

use crate::assembly::{self, Assembly, Probes};
use crate::covariance::{self, BumpColumns, Factor};
use crate::cube::{self, FaceSample};
pub use crate::effects::{Aperture, Curved, EffectSet, Effects, Full, With};
use crate::eigen::{self, Eigen, Eigenvectors};
use crate::face::Face;
use crate::flags::Flags;
use crate::frame::{self, Frame};
use crate::math::{self, Block, Real, Vec3};
use crate::normal;
use crate::reflect::{self, Reflection};
use crate::scalar::Scalar;

/// One fragment's inputs, every vector a block (mantissas and one exponent each); the
/// pipeline renormalises every block first, so any power-of-two scaling of the inputs is
/// accepted. Fields of effects the pipeline lacks are ignored. `face_size_log2` and
/// `max_aniso_log2` are taken as at most 30 and 16.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment<S: Scalar> {
    /// View ray v.
    pub v: Vec3<S>,
    /// dv/dx.
    pub dv_dx: Vec3<S>,
    /// dv/dy.
    pub dv_dy: Vec3<S>,
    /// Interpolated normal n_I (unnormalised).
    pub n: Vec3<S>,
    /// dn_I/dx (curvature).
    pub dn_dx: Vec3<S>,
    /// dn_I/dy (curvature).
    pub dn_dy: Vec3<S>,
    /// Bump main direction h.
    pub h: Vec3<S>,
    /// Bump slope offsets (b1, b2).
    pub b: Block<S, 2>,
    /// Roughness factor (d1, d2, d3): B = [[d1, d2], [0, d3]].
    pub rough: Block<S, 3>,
    /// Cube rotation A, row-major, plain entries in [-1, 1].
    pub rotation: [[S; 3]; 3],
    /// log2 of the face size in texels.
    pub face_size_log2: u32,
    /// log2 of the maximum anisotropy.
    pub max_aniso_log2: u32,
    /// Pixel radius rho.
    pub pixel_radius: Real<S>,
}

/// A pipeline's result (method.md steps 5-10) in the core's representation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint<S: Scalar> {
    /// The centre ray's face.
    pub face: Face,
    /// Face coordinates (plain).
    pub uv: [S; 2],
    /// K as (a, b, c) with one exponent, face units squared.
    pub k: Vec3<S>,
    /// Semi-axes (lambda1, lambda2) with one exponent, face units.
    pub axes: Block<S, 2>,
    /// r1, the major unit vector (plain).
    pub major: [S; 2],
    /// N, lod and probe step.
    pub assembly: Assembly<S>,
    /// Status flags of method.md 2b.
    pub flags: Flags,
}

impl<S: Scalar> Footprint<S> {
    /// The probe positions (see [`Probes`]).
    pub fn probes(&self) -> Probes<S> {
        Probes::new(self.face, self.uv, &self.assembly)
    }
}

/// Every stage's values for one fragment, for tracing and test vectors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trace<S: Scalar> {
    /// The inputs, renormalised.
    pub input: Fragment<S>,
    /// Step 1 (bump only).
    pub frame: Option<Frame<S>>,
    /// Step 2: n_mod (n_I without bump).
    pub normal: Vec3<S>,
    /// Step 3.
    pub reflection: Reflection<S>,
    /// Step 4: dv_r/dx and dv_r/dy (rotated when the set has rotation).
    pub ray_derivatives: [Vec3<S>; 2],
    /// Step 7: (dv_r/dn) e1 and (dv_r/dn) e2 (rotated when the set has rotation).
    pub bump_derivatives: Option<[Vec3<S>; 2]>,
    /// The reflected ray after rotation (v_r without rotation).
    pub ray: Vec3<S>,
    /// Step 5: face and coordinates.
    pub face: FaceSample<S>,
    /// Step 5: D's columns J dv_r/dx, J dv_r/dy.
    pub d: [Block<S, 2>; 2],
    /// Steps 6-7: F = [rho D | B'].
    pub factor: Factor<S>,
    /// det K from F's minors.
    pub det: Real<S>,
    /// Step 9.
    pub eigen: Eigen<S>,
    /// The result.
    pub footprint: Footprint<S>,
}

/// The defined output of a degenerate fragment (method.md 2b): face +z, uv (0,0), K 0,
/// axes (0,0), r1 (0,1), N 1, lod log2(face_size); only `degenerate` and `saturated`.
pub fn degenerate<S: Scalar>(face_size_log2: u32, flags: Flags) -> Footprint<S> {
    let mut flags = Flags(flags.0 & Flags::SATURATED.0) | Flags::DEGENERATE;
    let lod = math::term_to_plain(math::int_real::<S>(face_size_log2 as i32).term(0), &mut flags);
    Footprint {
        face: Face::PosZ,
        uv: [S::ZERO; 2],
        k: Block::ZERO,
        axes: Block::ZERO,
        major: [S::ZERO, S::from_q62(1 << 62)],
        assembly: Assembly { probes: 1, probes_log2: 0, lod, step: [S::ZERO; 2] },
        flags,
    }
}

/// Whether every mantissa of every input block is finite (always, in fixed point).
fn inputs_finite<S: Scalar>(f: &Fragment<S>) -> bool {
    // Without short cuts: one pass the compiler can vectorise (and drops in fixed point).
    let vectors = [&f.v, &f.dv_dx, &f.dv_dy, &f.n, &f.dn_dx, &f.dn_dy, &f.h, &f.rough];
    let finite = |ok: bool, m: &S| ok & m.is_finite();
    vectors.iter().flat_map(|b| b.mantissa.iter()).fold(true, finite)
        & f.b.mantissa.iter().fold(true, finite)
        & f.pixel_radius.m().is_finite()
        & f.rotation.iter().flatten().fold(true, finite)
}

/// The footprint of one fragment (method.md section 2) with effect set `E` and eigenvector
/// mode `V`.
pub fn footprint<S: Scalar, E: Effects, V: Eigenvectors>(fragment: &Fragment<S>) -> Footprint<S> {
    trace::<S, E, V>(fragment).footprint
}

/// [`footprint`] with every stage's values. A non-finite float input is treated as
/// degenerate (with `saturated`); the host rejects such inputs before.
#[inline(always)]
pub fn trace<S: Scalar, E: Effects, V: Eigenvectors>(fragment: &Fragment<S>) -> Trace<S> {
    let mut flags = Flags::NONE;
    S::stage("0 input blocks");
    let f = renormalised::<S, E>(fragment);
    let fs = f.face_size_log2;
    let mut t = Trace {
        input: f,
        frame: None,
        normal: f.n,
        reflection: Reflection { ray: Block::ZERO, n_dot_n: Block::ZERO, v_dot_n: Block::ZERO },
        ray_derivatives: [Block::ZERO; 2],
        bump_derivatives: None,
        ray: Block::ZERO,
        face: FaceSample { face: Face::PosZ, uv: [S::ZERO; 2], inv_major: Block::ZERO },
        d: [Block::ZERO; 2],
        factor: Block::ZERO,
        det: Block::ZERO,
        eigen: Eigen { lambda1_sq: Block::ZERO, lambda2_sq: Block::ZERO, major: [S::ZERO; 2] },
        footprint: degenerate(fs, flags),
    };
    if !inputs_finite(fragment) {
        t.footprint = degenerate(fs, flags | Flags::SATURATED);
        return t;
    }
    if f.n.is_zero() {
        return t;
    }
    // Steps 1-2.
    if E::BUMP {
        S::stage("1 local frame");
        let fr = frame::local_frame(&f.n, &f.h, &mut flags);
        S::stage("2 perturbed normal");
        t.normal = normal::perturbed_normal(&f.n, &fr, &f.b, &mut flags);
        t.frame = Some(fr);
    }
    let n = t.normal;
    // Steps 3-4.
    S::stage("3 reflection");
    t.reflection = reflect::reflect(&f.v, &n, &mut flags);
    if t.reflection.ray.is_zero() {
        t.footprint = degenerate(fs, flags);
        return t;
    }
    let derivative = |dv: &Vec3<S>, dn: &Vec3<S>, flags: &mut Flags| {
        reflect::reflected_derivative::<S, E>(&f.v, dv, &n, dn, &t.reflection, flags)
    };
    let mut ray = t.reflection.ray;
    S::stage("4 derivatives");
    let mut dr = [derivative(&f.dv_dx, &f.dn_dx, &mut flags), derivative(&f.dv_dy, &f.dn_dy, &mut flags)];
    S::stage("7 bump derivatives");
    let mut bump = t.frame.map(|fr| {
        [
            reflect::bump_derivative(&f.v, &n, &fr.e1, &t.reflection, &mut flags),
            reflect::bump_derivative(&f.v, &n, &fr.e2, &t.reflection, &mut flags),
        ]
    });
    if E::ROTATION {
        S::stage("rotation");
        let a = &f.rotation;
        ray = reflect::rotate(a, &ray, &mut flags);
        dr = dr.map(|x| reflect::rotate(a, &x, &mut flags));
        bump = bump.map(|m| m.map(|x| reflect::rotate(a, &x, &mut flags)));
    }
    t.ray = ray;
    t.ray_derivatives = dr;
    t.bump_derivatives = bump;
    // Step 5.
    S::stage("5 face and Jacobian");
    t.face = cube::select_face(&ray, &mut flags);
    let jac = cube::face_jacobian(&t.face, &mut flags);
    t.d = dr.map(|x| cube::project(&jac, &x, &mut flags));
    // Steps 6-8.
    S::stage("6-8 F, K12, K3, K");
    let columns = match (bump, t.frame) {
        (Some(m), Some(fr)) => Some(BumpColumns {
            m_e: m.map(|x| cube::project(&jac, &x, &mut flags)),
            rough: math::normalise(core::array::from_fn(|i| math::product_of(&fr.n_len, 0, &f.rough, i)), &mut flags),
        }),
        _ => None,
    };
    t.factor = covariance::footprint_factor(&t.d, &f.pixel_radius, columns.as_ref(), &mut flags);
    let k12 = covariance::k12(&t.factor, &mut flags);
    let k = if E::BUMP {
        covariance::covariance(&k12, &covariance::k3(&t.factor, &mut flags), &mut flags)
    } else {
        math::normalise(k12, &mut flags)
    };
    S::stage("9 eigen");
    t.det = covariance::determinant(&t.factor, &mut flags);
    // Steps 9-10.
    t.eigen = eigen::eigen::<S, V>(&k, &t.det, &mut flags);
    let axes = eigen::semi_axes(&t.eigen, &mut flags);
    S::stage("10 assembly");
    let assembly = assembly::assemble(&axes, &t.eigen.major, fs, f.max_aniso_log2, &mut flags);
    t.footprint = Footprint { face: t.face.face, uv: t.face.uv, k, axes, major: t.eigen.major, assembly, flags };
    t
}

/// The inputs with every block renormalised (method.md 2b); fields of absent effects zeroed
/// so that they cannot reach any stage.
fn renormalised<S: Scalar, E: Effects>(f: &Fragment<S>) -> Fragment<S> {
    let mut g = *f;
    // Bounded so that no shift, exponent or probe offset can overflow (absurd sizes anyway).
    g.face_size_log2 = f.face_size_log2.min(30);
    g.max_aniso_log2 = f.max_aniso_log2.min(16);
    g.v = f.v.normalised();
    g.dv_dx = f.dv_dx.normalised();
    g.dv_dy = f.dv_dy.normalised();
    g.n = f.n.normalised();
    g.pixel_radius = f.pixel_radius.normalised();
    if E::CURVATURE {
        g.dn_dx = f.dn_dx.normalised();
        g.dn_dy = f.dn_dy.normalised();
    } else {
        g.dn_dx = Block::ZERO;
        g.dn_dy = Block::ZERO;
    }
    if E::BUMP {
        g.h = f.h.normalised();
        g.b = f.b.normalised();
        g.rough = f.rough.normalised();
    } else {
        g.h = Block::ZERO;
        g.b = Block::ZERO;
        g.rough = Block::ZERO;
    }
    g
}

/// Runs `$body` with `$E` bound to the compile-time effect set matching the run-time
/// [`EffectSet`] `$set` (the host's dispatch: the matching pipeline, no runtime skipping).
#[macro_export]
macro_rules! with_effects {
    ($set:expr, $E:ident => $body:expr) => {{
        let set: $crate::effects::EffectSet = $set;
        match (set.curvature, set.bump, set.rotation) {
            (false, false, false) => {
                type $E = $crate::effects::With<false, false, false>;
                $body
            }
            (true, false, false) => {
                type $E = $crate::effects::With<true, false, false>;
                $body
            }
            (false, true, false) => {
                type $E = $crate::effects::With<false, true, false>;
                $body
            }
            (true, true, false) => {
                type $E = $crate::effects::With<true, true, false>;
                $body
            }
            (false, false, true) => {
                type $E = $crate::effects::With<false, false, true>;
                $body
            }
            (true, false, true) => {
                type $E = $crate::effects::With<true, false, true>;
                $body
            }
            (false, true, true) => {
                type $E = $crate::effects::With<false, true, true>;
                $body
            }
            (true, true, true) => {
                type $E = $crate::effects::With<true, true, true>;
                $body
            }
        }
    }};
}
