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
use crate::scalar::{Exponent, Scalar};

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

    /// The footprint with every value mapped by `m` into a format of the same exponents.
    pub(crate) fn map_values<T: Scalar<Exp = S::Exp>>(&self, m: impl Fn(S) -> T + Copy) -> Footprint<T> {
        let a = &self.assembly;
        Footprint {
            face: self.face,
            uv: self.uv.map(m),
            k: mapped(&self.k, m),
            axes: mapped(&self.axes, m),
            major: self.major.map(m),
            assembly: Assembly { probes: a.probes, probes_log2: a.probes_log2, lod: m(a.lod), step: a.step.map(m) },
            flags: self.flags,
        }
    }
}

impl<S: Scalar> Fragment<S> {
    /// The fragment with every value mapped by `m` into a format of the same exponents.
    pub(crate) fn map_values<T: Scalar<Exp = S::Exp>>(&self, m: impl Fn(S) -> T + Copy) -> Fragment<T> {
        Fragment {
            v: mapped(&self.v, m),
            dv_dx: mapped(&self.dv_dx, m),
            dv_dy: mapped(&self.dv_dy, m),
            n: mapped(&self.n, m),
            dn_dx: mapped(&self.dn_dx, m),
            dn_dy: mapped(&self.dn_dy, m),
            h: mapped(&self.h, m),
            b: mapped(&self.b, m),
            rough: mapped(&self.rough, m),
            rotation: self.rotation.map(|row| row.map(m)),
            face_size_log2: self.face_size_log2,
            max_aniso_log2: self.max_aniso_log2,
            pixel_radius: mapped(&self.pixel_radius, m),
        }
    }
}

/// A block with its mantissas mapped by `m`, its exponent kept.
fn mapped<S: Scalar, T: Scalar<Exp = S::Exp>, const N: usize>(b: &Block<S, N>, m: impl Fn(S) -> T) -> Block<T, N> {
    Block { mantissa: b.mantissa.map(m), exp: b.exp }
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

/// Whether every mantissa of every input block the effect set `E` reads is finite (always,
/// in fixed point).
fn inputs_finite<S: Scalar, E: Effects>(f: &Fragment<S>) -> bool {
    // Without short cuts: passes the compiler can vectorise (and drops in fixed point).
    let finite = |xs: &[S]| xs.iter().fold(true, |ok, x| ok & x.is_finite());
    let mut ok = finite(&f.v.mantissa)
        & finite(&f.dv_dx.mantissa)
        & finite(&f.dv_dy.mantissa)
        & finite(&f.n.mantissa)
        & f.pixel_radius.m().is_finite();
    if E::CURVATURE {
        ok &= finite(&f.dn_dx.mantissa) & finite(&f.dn_dy.mantissa);
    }
    if E::BUMP {
        ok &= finite(&f.h.mantissa) & finite(&f.b.mantissa) & finite(&f.rough.mantissa);
    }
    if E::ROTATION {
        ok &= finite(f.rotation.as_flattened());
    }
    ok
}

/// The footprint of one fragment (method.md section 2) with effect set `E` and eigenvector
/// mode `V`. A non-finite float input is treated as degenerate (with `saturated`); the host
/// rejects such inputs before.
#[inline]
pub fn footprint<S: Scalar, E: Effects, V: Eigenvectors>(fragment: &Fragment<S>) -> Footprint<S> {
    finish::<S, E, V>(fragment, run::<S, E, V, _>(fragment, &mut NoTrace))
}

/// The plain run's footprint, or where it overflowed (floats) the checked rerun's
/// ([`Scalar::rerun_checked`]); without one, the overflowed outputs saturated.
#[inline(always)]
fn finish<S: Scalar, E: Effects, V: Eigenvectors>(fragment: &Fragment<S>, run: Run<S>) -> Footprint<S> {
    match run {
        Run::Done(fp) => fp,
        Run::Overflowed(mut fp) => S::rerun_checked::<E, V>(fragment).unwrap_or_else(|| {
            saturate_overflow(&mut fp);
            fp
        }),
    }
}

/// What [`run`] ends with.
enum Run<S: Scalar> {
    /// The footprint.
    Done(Footprint<S>),
    /// A float run whose outputs, det K or reflected ray hold an infinite or NaN value.
    Overflowed(Footprint<S>),
}

/// [`footprint`] with every stage's values.
#[inline(always)]
pub fn trace<S: Scalar, E: Effects, V: Eigenvectors>(fragment: &Fragment<S>) -> Trace<S> {
    let mut t = Trace {
        input: *fragment,
        frame: None,
        normal: fragment.n,
        reflection: Reflection { ray: Block::ZERO, n_dot_n: Block::ZERO, v_dot_n: Block::ZERO },
        ray_derivatives: [Block::ZERO; 2],
        bump_derivatives: None,
        ray: Block::ZERO,
        face: FaceSample { face: Face::PosZ, uv: [S::ZERO; 2], inv_major: Block::ZERO },
        d: [Block::ZERO; 2],
        factor: Block::ZERO,
        det: Block::ZERO,
        eigen: Eigen { lambda1_sq: Block::ZERO, lambda2_sq: Block::ZERO, major: [S::ZERO; 2] },
        footprint: degenerate(fragment.face_size_log2.min(30), Flags::NONE),
    };
    let run = run::<S, E, V, _>(fragment, &mut t);
    t.footprint = finish::<S, E, V>(fragment, run);
    t
}

/// Where [`run`] leaves each stage's values: nowhere for [`footprint`] (so nothing is
/// stored or copied), in a [`Trace`] for [`trace`].
trait Sink<S: Scalar> {
    /// Records what `put` writes into the trace.
    fn put(&mut self, put: impl FnOnce(&mut Trace<S>));
}

/// The sink of [`footprint`]: records nothing.
struct NoTrace;

impl<S: Scalar> Sink<S> for NoTrace {
    #[inline(always)]
    fn put(&mut self, _: impl FnOnce(&mut Trace<S>)) {}
}

impl<S: Scalar> Sink<S> for Trace<S> {
    #[inline(always)]
    fn put(&mut self, put: impl FnOnce(&mut Trace<S>)) {
        put(self)
    }
}

/// The pipeline, telling `sink` every stage's values.
#[inline(always)]
fn run<S: Scalar, E: Effects, V: Eigenvectors, T: Sink<S>>(fragment: &Fragment<S>, sink: &mut T) -> Run<S> {
    let mut flags = Flags::NONE;
    S::stage("0 input blocks");
    let normalised_input;
    let f = if S::Exp::CARRIED {
        normalised_input = renormalised::<S, E>(fragment);
        &normalised_input
    } else {
        // Floats: renormalising is the identity (and raises nothing), and no stage reads the
        // fields of absent effects, so the fragment is used as it is, not copied.
        fragment
    };
    // Bounded so that no shift, exponent or probe offset can overflow (absurd sizes anyway).
    let (fs, max_aniso_log2) = (f.face_size_log2.min(30), f.max_aniso_log2.min(16));
    sink.put(|t| {
        // Fixed point has renormalised the inputs above; floats do it only for the trace.
        t.input = if S::Exp::CARRIED { *f } else { renormalised::<S, E>(fragment) };
        t.normal = t.input.n;
    });
    if !inputs_finite::<S, E>(fragment) {
        return Run::Done(degenerate(fs, flags | Flags::SATURATED));
    }
    if f.n.is_zero() {
        return Run::Done(degenerate(fs, flags));
    }
    // Steps 1-2.
    let (frame, n) = if E::BUMP {
        S::stage("1 local frame");
        let fr = frame::local_frame(&f.n, &f.h, &mut flags);
        S::stage("2 perturbed normal");
        (Some(fr), normal::perturbed_normal(&f.n, &fr, &f.b, &mut flags))
    } else {
        (None, f.n)
    };
    sink.put(|t| {
        t.frame = frame;
        t.normal = n;
    });
    // Steps 3-4.
    S::stage("3 reflection");
    let reflection = reflect::reflect(&f.v, &n, &mut flags);
    sink.put(|t| t.reflection = reflection);
    if reflection.ray.is_zero() {
        return Run::Done(degenerate(fs, flags));
    }
    let derivative = |dv: &Vec3<S>, dn: &Vec3<S>, flags: &mut Flags| {
        reflect::reflected_derivative::<S, E>(&f.v, dv, &n, dn, &reflection, flags)
    };
    let mut ray = reflection.ray;
    S::stage("4 derivatives");
    let mut dr = [derivative(&f.dv_dx, &f.dn_dx, &mut flags), derivative(&f.dv_dy, &f.dn_dy, &mut flags)];
    S::stage("7 bump derivatives");
    let mut bump = frame.map(|fr| {
        [
            reflect::bump_derivative(&f.v, &n, &fr.e1, &reflection, &mut flags),
            reflect::bump_derivative(&f.v, &n, &fr.e2, &reflection, &mut flags),
        ]
    });
    if E::ROTATION {
        S::stage("rotation");
        let a = &f.rotation;
        ray = reflect::rotate(a, &ray, &mut flags);
        dr = dr.map(|x| reflect::rotate(a, &x, &mut flags));
        bump = bump.map(|m| m.map(|x| reflect::rotate(a, &x, &mut flags)));
    }
    sink.put(|t| {
        t.ray = ray;
        t.ray_derivatives = dr;
        t.bump_derivatives = bump;
    });
    // Step 5.
    S::stage("5 face and Jacobian");
    let face = cube::select_face(&ray, &mut flags);
    let jac = cube::face_jacobian(&face, &mut flags);
    let d = dr.map(|x| cube::project(&jac, &x, &mut flags));
    sink.put(|t| {
        t.face = face;
        t.d = d;
    });
    // Steps 6-8.
    S::stage("6-8 F, K12, K3, K");
    let columns = match (bump, frame) {
        (Some(m), Some(fr)) => Some(BumpColumns {
            m_e: m.map(|x| cube::project(&jac, &x, &mut flags)),
            rough: math::normalise(core::array::from_fn(|i| math::product_of(&fr.n_len, 0, &f.rough, i)), &mut flags),
        }),
        _ => None,
    };
    let factor = covariance::footprint_factor(&d, &f.pixel_radius, columns.as_ref(), &mut flags);
    let k12 = covariance::k12(&factor, &mut flags);
    let k = if E::BUMP {
        covariance::covariance(&k12, &covariance::k3(&factor, &mut flags), &mut flags)
    } else {
        math::normalise(k12, &mut flags)
    };
    S::stage("9 eigen");
    let det = covariance::determinant(&factor, &mut flags);
    // Steps 9-10.
    let eigen = eigen::eigen::<S, V>(&k, &det, &mut flags);
    sink.put(|t| {
        t.factor = factor;
        t.det = det;
        t.eigen = eigen;
    });
    let axes = eigen::semi_axes(&eigen, &mut flags);
    S::stage("10 assembly");
    let assembly = assembly::assemble(&axes, &eigen.major, fs, max_aniso_log2, &mut flags);
    let fp = Footprint { face: face.face, uv: face.uv, k, axes, major: eigen.major, assembly, flags };
    if !S::Exp::CARRIED && !all_finite(&fp, &det, &ray) {
        return Run::Overflowed(fp);
    }
    Run::Done(fp)
}

/// Whether a float run's outputs, det K and rotated reflected ray are finite. Floats compute
/// without a check per operation (decision 37): an overflow becomes an infinity, or a NaN
/// where infinities meet (inf - inf, 0 * inf), and reaches these (det K and the ray because
/// a clamp of lambda2^2 and the division by |r_m| could hide it from the outputs).
fn all_finite<S: Scalar>(fp: &Footprint<S>, det: &Real<S>, ray: &Vec3<S>) -> bool {
    let a = &fp.assembly;
    let values = [
        fp.uv[0],
        fp.uv[1],
        fp.k.mantissa[0],
        fp.k.mantissa[1],
        fp.k.mantissa[2],
        fp.axes.mantissa[0],
        fp.axes.mantissa[1],
        fp.major[0],
        fp.major[1],
        a.lod,
        a.step[0],
        a.step[1],
        det.m(),
        ray.mantissa[0],
        ray.mantissa[1],
        ray.mantissa[2],
    ];
    // Without short cuts: one pass the compiler can vectorise.
    values.iter().fold(true, |ok, x| ok & x.is_finite())
}

/// The last resort for an overflowed float run without a checked rerun (the checked formats
/// themselves, where some overflow escaped every check): `saturated`, and each non-finite
/// output becomes the largest finite value of its sign (NaN: 0); a non-finite r1 becomes
/// (0, 1), the isotropic r1, so that it stays a unit vector.
fn saturate_overflow<S: Scalar>(fp: &mut Footprint<S>) {
    fp.flags.insert(Flags::SATURATED);
    let saturate = |x: &mut S| {
        if !x.is_finite() {
            *x = match (*x).partial_cmp(&S::ZERO) {
                None => S::ZERO,
                Some(order) => S::saturated(order.is_lt()),
            };
        }
    };
    fp.uv.iter_mut().chain(&mut fp.k.mantissa).chain(&mut fp.axes.mantissa).for_each(saturate);
    fp.assembly.step.iter_mut().for_each(saturate);
    saturate(&mut fp.assembly.lod);
    if !(fp.major[0].is_finite() && fp.major[1].is_finite()) {
        fp.major = [S::ZERO, S::from_q62(1 << 62)];
    }
}

/// The inputs with every block renormalised (method.md 2b); fields of absent effects zeroed
/// so that they cannot reach any stage.
fn renormalised<S: Scalar, E: Effects>(f: &Fragment<S>) -> Fragment<S> {
    let mut g = *f;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eigen::{DefaultTable, Exact};
    use crate::scalar::Checked;

    /// A bumped, curved, rotated fragment with bump slopes `b` (plain values).
    fn fragment(b: [f32; 2]) -> Fragment<f32> {
        let v3 = |x: [f32; 3]| Block::plain(x);
        Fragment {
            v: v3([0.1, 0.05, -0.8]),
            dv_dx: v3([1e-3, 0.0, 0.0]),
            dv_dy: v3([0.0, 1e-3, 0.0]),
            n: v3([0.1, 0.05, 0.5]),
            dn_dx: v3([1e-3, 0.0, 0.0]),
            dn_dy: v3([0.0, 1e-3, 0.0]),
            h: v3([0.0, 0.5, 0.0]),
            b: Block::plain(b),
            rough: v3([0.01, 0.0, 0.02]),
            rotation: [[0.6, 0.8, 0.0], [-0.8, 0.6, 0.0], [0.0, 0.0, 1.0]],
            face_size_log2: 9,
            max_aniso_log2: 4,
            pixel_radius: Block::plain([1.0]),
        }
    }

    /// The checked format's footprint of `f` (every rounding and quotient saturating).
    fn in_checked<V: Eigenvectors>(f: &Fragment<f32>) -> Footprint<f32> {
        footprint::<Checked<f32>, Full, V>(&f.map_values(Checked)).map_values(|c: Checked<f32>| c.0)
    }

    /// Where nothing overflows the plain run is the result, and it equals the checked
    /// format's bit for bit.
    #[test]
    fn a_float_run_without_overflow_is_the_checked_result() {
        for b in [[0.0, 0.0], [0.3, -0.2], [1e3, 1e-3]] {
            let f = fragment(b);
            let Run::Done(fp) = run::<f32, Full, DefaultTable, _>(&f, &mut NoTrace) else {
                panic!("b = {b:?}: the plain run overflowed");
            };
            assert_eq!(fp, in_checked::<DefaultTable>(&f), "b = {b:?}");
            assert_eq!(footprint::<f32, Full, Exact>(&f), in_checked::<Exact>(&f), "b = {b:?}");
        }
    }

    /// |n_mod|^2 overflows f32 (b = 1e20): the plain run sees infinities, and the fragment is
    /// computed again in the checked format, which saturates and flags it.
    #[test]
    fn an_overflowed_float_run_is_computed_again_with_saturation() {
        let f = fragment([1e20, 0.0]);
        assert!(matches!(run::<f32, Full, DefaultTable, _>(&f, &mut NoTrace), Run::Overflowed(_)));
        let fp = footprint::<f32, Full, DefaultTable>(&f);
        assert_eq!(fp, in_checked::<DefaultTable>(&f));
        assert!(fp.flags.contains(Flags::SATURATED) && !fp.flags.contains(Flags::DEGENERATE), "{fp:?}");
        assert!(fp.uv.iter().chain(&fp.k.mantissa).chain(&fp.axes.mantissa).all(|x| x.is_finite()), "{fp:?}");
        assert_eq!(trace::<f32, Full, DefaultTable>(&f).footprint, fp);
    }
}
