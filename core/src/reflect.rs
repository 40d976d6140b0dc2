//! Steps 3 and 4: the reflected ray and its derivatives.

use crate::effects::Effects;
use crate::flags::Flags;
use crate::math::{self, Block, Real, Vec3};
use crate::scalar::Scalar;

/// The reflected ray of eq. 4 with the dot products its derivatives reuse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reflection<S: Scalar> {
    /// v_r (normalised block).
    pub ray: Vec3<S>,
    /// n . n (rounded once).
    pub n_dot_n: Real<S>,
    /// v . n (rounded once).
    pub v_dot_n: Real<S>,
}

/// Step 3 (eq. 4): `v_r = v (n.n) - 2 n (v.n)`, |v_r| = |v| |n|^2, n = n_mod. Rounding: the
/// two dot products rounded once each, each component's exact products summed and rounded
/// once. Raises `backfacing` when `v . n >= 0` and `degenerate` when v_r = 0.
pub fn reflect<S: Scalar>(v: &Vec3<S>, n: &Vec3<S>, flags: &mut Flags) -> Reflection<S> {
    let n_dot_n = math::real(math::dot(n, n, flags), flags);
    let v_dot_n = math::real(math::dot(v, n, flags), flags);
    flags.raise_if(v_dot_n.m() >= S::ZERO, Flags::BACKFACING);
    let terms = core::array::from_fn(|k| {
        math::sum(&[math::product_of(v, k, &n_dot_n, 0), math::product_of(n, k, &v_dot_n, 0).scaled(1).neg()], flags)
    });
    let ray = math::normalise(terms, flags);
    flags.raise_if(ray.is_zero(), Flags::DEGENERATE);
    Reflection { ray, n_dot_n, v_dot_n }
}

/// Step 4 (eq. 5, 8, 9): the derivative of v_r along one pixel step,
/// `(n.n) v_x - 2 n (n.v_x)` (contribution 1, pixel aperture) plus, when `E::CURVATURE`,
/// `2 v (n.n_x) - 2 (v.n) n_x - 2 n (v.n_x)` (contribution 2, curvature); n = n_mod, n_x =
/// dn_I/dx (the bump's own curvature is ignored, footnote 2). Rounding: each dot product
/// once, each component's exact products summed and rounded once. Raises only `saturated`.
pub fn reflected_derivative<S: Scalar, E: Effects>(
    v: &Vec3<S>,
    dv: &Vec3<S>,
    n: &Vec3<S>,
    dn: &Vec3<S>,
    refl: &Reflection<S>,
    flags: &mut Flags,
) -> Vec3<S> {
    let n_dv = math::real(math::dot(n, dv, flags), flags);
    let (n_dn, v_dn) = if E::CURVATURE {
        (math::real(math::dot(n, dn, flags), flags), math::real(math::dot(v, dn, flags), flags))
    } else {
        (Real::ZERO, Real::ZERO)
    };
    let terms = core::array::from_fn(|k| {
        let aperture = [math::product_of(&refl.n_dot_n, 0, dv, k), math::product_of(n, k, &n_dv, 0).scaled(1).neg()];
        if E::CURVATURE {
            let curvature = [
                math::product_of(v, k, &n_dn, 0).scaled(1),
                math::product_of(&refl.v_dot_n, 0, dn, k).scaled(1).neg(),
                math::product_of(n, k, &v_dn, 0).scaled(1).neg(),
            ];
            math::sum(&[aperture[0], aperture[1], curvature[0], curvature[1], curvature[2]], flags)
        } else {
            math::sum(&aperture, flags)
        }
    });
    math::normalise(terms, flags)
}

/// Step 7 (eq. 10-12): `(dv_r/dn) w = 2 v (n.w) - 2 (v.n) w - 2 n (v.w)` for a direction
/// w (a frame vector), n = n_mod. Rounding as [`reflected_derivative`].
pub fn bump_derivative<S: Scalar>(
    v: &Vec3<S>,
    n: &Vec3<S>,
    w: &Vec3<S>,
    refl: &Reflection<S>,
    flags: &mut Flags,
) -> Vec3<S> {
    let n_w = math::real(math::dot(n, w, flags), flags);
    let v_w = math::real(math::dot(v, w, flags), flags);
    let terms = core::array::from_fn(|k| {
        math::sum(
            &[
                math::product_of(v, k, &n_w, 0).scaled(1),
                math::product_of(&refl.v_dot_n, 0, w, k).scaled(1).neg(),
                math::product_of(n, k, &v_w, 0).scaled(1).neg(),
            ],
            flags,
        )
    });
    math::normalise(terms, flags)
}

/// The cube rotation A applied to a vector (`v_r' = A v_r`, section 2): each component an
/// exact 3-term dot product with a row of the plain matrix A, rounded once.
pub fn rotate<S: Scalar>(a: &[[S; 3]; 3], x: &Vec3<S>, flags: &mut Flags) -> Vec3<S> {
    let terms = core::array::from_fn(|i| math::dot(&Block::plain(a[i]), x, flags));
    math::normalise(terms, flags)
}
