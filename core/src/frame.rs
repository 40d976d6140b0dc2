//! Step 1: the local frame of the bump (Appendix A).

use crate::flags::Flags;
use crate::math::{self, Block, Real, Term, Vec3};
use crate::scalar::Scalar;

/// The frame `e1 = (h x n)/|h x n|`, `e2 = n x e1` of a unit normal n, and |n_I|.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame<S: Scalar> {
    /// e1, perpendicular to the plane of n and h ("east"); a unit vector.
    pub e1: Vec3<S>,
    /// e2 = n x e1, in the plane of n and h ("north"); a unit vector.
    pub e2: Vec3<S>,
    /// |n_I|.
    pub n_len: Real<S>,
}

/// The cross product `a x b` as exact wide terms (each component a 2x2 minor).
pub fn cross<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>, flags: &mut Flags) -> [Term<S>; 3] {
    let minor = |i: usize, j: usize, flags: &mut Flags| {
        math::sum(&[math::product_of(a, i, b, j), math::product_of(a, j, b, i).neg()], flags)
    };
    [minor(1, 2, flags), minor(2, 0, flags), minor(0, 1, flags)]
}

/// Whether h is too close to parallel to n for a frame (method.md 2b, `frame_fallback`):
/// `|h x n|^2 <= 2^-20 |h|^2 |n|^2`, with `h x n` rounded once and the comparison exact.
/// h = 0 counts as parallel. Returns the rounded `h x n` too, which the frame reuses.
pub fn is_parallel<S: Scalar>(h: &Vec3<S>, n: &Vec3<S>, flags: &mut Flags) -> (bool, Vec3<S>) {
    let c = math::normalise(cross(h, n, flags), flags);
    let cc = math::dot(&c, &c, flags);
    let hh = math::real(math::dot(h, h, flags), flags);
    let nn = math::real(math::dot(n, n, flags), flags);
    let bound = math::product_of(&hh, 0, &nn, 0).scaled(-20);
    (math::cmp_terms(cc, bound).is_le(), c)
}

/// The fallback main direction: the axis of n's smallest |component|, ties x over y over z.
pub fn fallback_direction<S: Scalar>(n: &Vec3<S>) -> Vec3<S> {
    let mag = |i: usize| {
        let w = S::widen(n.mantissa[i]);
        if w < S::WIDE_ZERO {
            S::wide_neg(w)
        } else {
            w
        }
    };
    let (x, y, z) = (mag(0), mag(1), mag(2));
    let axis = if x <= y && x <= z {
        0
    } else if y <= z {
        1
    } else {
        2
    };
    let half = S::from_q62(1 << 61);
    let mut mantissa = [S::ZERO; 3];
    mantissa[axis] = half;
    Block::from_parts(mantissa, 1)
}

/// Step 1 (Appendix A): `e1 = (h x n)/|h x n|`, `e2 = n x e1 / |n|` and `|n_I|`, for a
/// nonzero normal n. Raises `frame_fallback` (and uses [`fallback_direction`]) when h is
/// parallel to n by [`is_parallel`]. Rounding: cross products exact, then rounded once;
/// lengths are floor square roots of exact sums; quotients truncate.
pub fn local_frame<S: Scalar>(n: &Vec3<S>, h: &Vec3<S>, flags: &mut Flags) -> Frame<S> {
    let c = match is_parallel(h, n, flags) {
        (true, _) => {
            flags.insert(Flags::FRAME_FALLBACK);
            math::normalise(cross(&fallback_direction(n), n, flags), flags)
        }
        (false, c) => c,
    };
    let c_len = math::sqrt_term(math::dot(&c, &c, flags), flags);
    let e1 = unit(&c, &c_len, flags);
    let n_len = math::sqrt_term(math::dot(n, n, flags), flags);
    let e2 = unit(&math::normalise(cross(n, &e1, flags), flags), &n_len, flags);
    Frame { e1, e2, n_len }
}

/// `x / len`: each component a truncated quotient, normalised together.
fn unit<S: Scalar>(x: &Vec3<S>, len: &Real<S>, flags: &mut Flags) -> Vec3<S> {
    let q: [Real<S>; 3] = core::array::from_fn(|i| math::div(x.term(i), len, flags));
    math::normalise(q.map(|r| r.term(0)), flags)
}
