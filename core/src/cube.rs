//! Step 5: face selection, face coordinates, the face Jacobian (eq. 6) and its inverse.

use crate::face::{Face, FaceAxes};
use crate::flags::Flags;
use crate::math::{self, Block, Real, Term, Vec3};
use crate::scalar::{Exponent, Scalar};

/// The centre ray's face and coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceSample<S: Scalar> {
    /// The face.
    pub face: Face,
    /// `(u, v) = (sc, tc) / |ma|`, plain, in [-1, 1].
    pub uv: [S; 2],
    /// `1 / |r_m|` (normalised).
    pub inv_major: Real<S>,
}

/// `|x|` of a mantissa as an exact wide value.
fn magnitude<S: Scalar>(x: S) -> S::Wide {
    let w = S::widen(x);
    if w < S::WIDE_ZERO {
        S::wide_neg(w)
    } else {
        w
    }
}

/// `s * x` for a table sign s = +-1, as an exact term.
fn signed<S: Scalar>(x: &Vec3<S>, i: usize, sign: i8) -> Term<S> {
    let t = x.term(i);
    if sign < 0 {
        t.neg()
    } else {
        t
    }
}

/// Step 5, face selection (method.md section 1): the major axis is the component of
/// largest magnitude, ties broken z over y over x; `u = sc/|ma|`, `v = tc/|ma|` (quotients
/// truncated). Raises `face_tie` when the two largest |components| are equal; r = 0 gives
/// face +z, uv (0, 0) and `div_guard` (callers treat it as degenerate first).
pub fn select_face<S: Scalar>(r: &Vec3<S>, flags: &mut Flags) -> FaceSample<S> {
    let [x, y, z] = r.mantissa.map(magnitude);
    let major = if z >= y && z >= x {
        2
    } else if y >= x {
        1
    } else {
        0
    };
    let (largest, second) = match major {
        2 => (z, if x > y { x } else { y }),
        1 => (y, if x > z { x } else { z }),
        _ => (x, if y > z { y } else { z }),
    };
    flags.raise_if(largest == second && largest != S::WIDE_ZERO, Flags::FACE_TIE);
    let major_value = r.at(major);
    let face = Face::from_major(major, major_value < S::ZERO);
    let FaceAxes { s_axis, s_sign, t_axis, t_sign, .. } = face.axes();
    let abs_major = Block { mantissa: [major_value], exp: r.exp };
    let abs_major = if major_value < S::ZERO { math::normalise([abs_major.term(0).neg()], flags) } else { abs_major };
    let coord = |axis: usize, sign: i8, flags: &mut Flags| {
        math::to_plain(&math::div(signed(r, axis, sign), &abs_major, flags), flags)[0]
    };
    let uv = [coord(s_axis, s_sign, flags), coord(t_axis, t_sign, flags)];
    let one = math::int_real::<S>(1);
    let inv_major = math::div(one.term(0), &abs_major, flags);
    FaceSample { face, uv, inv_major }
}

/// The face Jacobian of eq. 6 as `J = (1/|r_m|) J0`: row u of J0 is `s_i e_i - sgn(r_m) u
/// e_m`, row v `s_j e_j - sgn(r_m) v e_m` (since `r_i / r_m = sgn(r_m) s_i u`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceJacobian<S: Scalar> {
    /// The face, whose table gives i, j, m and the signs.
    pub face: Face,
    /// The major-axis coefficients `-sgn(r_m) u` and `-sgn(r_m) v` (plain).
    pub major_coeff: [S; 2],
    /// `1 / |r_m|`.
    pub inv_major: Real<S>,
}

/// Step 5 (eq. 6): `du/dr = (s_i/|r_m|) (e_i - (r_i/r_m) e_m)`, likewise v, from the face
/// sample. Exact apart from the sign change (saturating).
pub fn face_jacobian<S: Scalar>(sample: &FaceSample<S>, flags: &mut Flags) -> FaceJacobian<S> {
    let negate = !sample.face.is_negative();
    let coeff = |x: S, flags: &mut Flags| {
        if negate {
            let (n, sat) = x.neg();
            flags.raise_if(sat, Flags::SATURATED);
            n
        } else {
            x
        }
    };
    FaceJacobian {
        face: sample.face,
        major_coeff: [coeff(sample.uv[0], flags), coeff(sample.uv[1], flags)],
        inv_major: sample.inv_major,
    }
}

/// `J x` for a ray derivative x: eq. 1's D column (or a column of `M E`). Rounding: each
/// row of `J0 x` is exact then rounded once (jointly normalised), then scaled by `1/|r_m|`
/// and rounded once more.
pub fn project<S: Scalar>(jac: &FaceJacobian<S>, x: &Vec3<S>, flags: &mut Flags) -> Block<S, 2> {
    let FaceAxes { major, s_axis, s_sign, t_axis, t_sign } = jac.face.axes();
    let row = |axis: usize, sign: i8, coeff: S, flags: &mut Flags| {
        math::sum(&[signed(x, axis, sign), math::product(coeff, S::Exp::ZERO, x.at(major), x.exp)], flags)
    };
    let j0x = math::normalise(
        [row(s_axis, s_sign, jac.major_coeff[0], flags), row(t_axis, t_sign, jac.major_coeff[1], flags)],
        flags,
    );
    math::normalise([math::product_of(&jac.inv_major, 0, &j0x, 0), math::product_of(&jac.inv_major, 0, &j0x, 1)], flags)
}

/// The inverse of section 1 for a probe that left its face:
/// `r = sign(ma) e_m + s_i u e_i + s_j v e_j` (for +x: r = (1, -v, -u)), exact.
pub fn direction<S: Scalar>(face: Face, uv: [S; 2], flags: &mut Flags) -> Vec3<S> {
    let FaceAxes { major, s_axis, s_sign, t_sign, .. } = face.axes();
    let one = math::int_real::<S>(if face.is_negative() { -1 } else { 1 });
    let coord = |x: S, sign: i8| {
        let t = Term::of(x);
        if sign < 0 {
            t.neg()
        } else {
            t
        }
    };
    let terms = core::array::from_fn(|axis| {
        if axis == major {
            one.term(0)
        } else if axis == s_axis {
            coord(uv[0], s_sign)
        } else {
            coord(uv[1], t_sign)
        }
    });
    math::normalise(terms, flags)
}
