//! Steps 6-8: the footprint factor F = [rho D | B'], K12, K3 and K (eq. 3, 10-13).

use crate::flags::Flags;
use crate::math::{self, Block, Real, Term};
use crate::scalar::Scalar;

/// F = [rho D | B'] (2x4, row-major), one block exponent e (method.md 2b): K = F F^T.
pub type Factor<S> = Block<S, 8>;

/// The bump part of F's input: the projected bump derivatives and the scaled roughness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BumpColumns<S: Scalar> {
    /// `M e1` and `M e2`: J (dv_r/dn) e_j, the columns of M [e1 e2].
    pub m_e: [Block<S, 2>; 2],
    /// `|n_I| (d1, d2, d3)`: the roughness factor B scaled by |n_I| (E = |n_I| [e1 e2]).
    pub rough: Block<S, 3>,
}

/// Steps 6-7: `F = [rho D | B']` with `B' = M |n_I| [e1 e2] B`, B = [[d1, d2], [0, d3]], so
/// `B'[:,0] = d1 M e1` and `B'[:,1] = d2 M e1 + d3 M e2` (times |n_I|). Without bump the
/// last two columns are zero. Rounding: each entry's exact products summed, the eight
/// entries normalised together and rounded once.
pub fn footprint_factor<S: Scalar>(
    d: &[Block<S, 2>; 2],
    rho: &Real<S>,
    bump: Option<&BumpColumns<S>>,
    flags: &mut Flags,
) -> Factor<S> {
    let mut terms = [Term::ZERO; 8];
    for row in 0..2 {
        terms[row * 4] = math::product_of(rho, 0, &d[0], row);
        terms[row * 4 + 1] = math::product_of(rho, 0, &d[1], row);
        if let Some(b) = bump {
            terms[row * 4 + 2] = math::product_of(&b.rough, 0, &b.m_e[0], row);
            terms[row * 4 + 3] = math::sum(
                &[math::product_of(&b.rough, 1, &b.m_e[0], row), math::product_of(&b.rough, 2, &b.m_e[1], row)],
                flags,
            );
        }
    }
    math::normalise(terms, flags)
}

/// `K = [[a, b], [b, c]]` as exact wide sums (a, b, c), exponent 2e.
pub type Covariance<S> = [Term<S>; 3];

/// `sum_j c_j c_j^T` of two columns `c_j = (u_j, v_j)` of F, exact.
fn outer<S: Scalar>(cols: [(S, S); 2], exp: S::Exp, flags: &mut Flags) -> Covariance<S> {
    let [(u0, v0), (u1, v1)] = cols;
    let mut entry = |a0: S, b0: S, a1: S, b1: S| {
        math::sum(&[math::product(a0, exp, b0, exp), math::product(a1, exp, b1, exp)], flags)
    };
    [entry(u0, u0, u1, u1), entry(u0, v0, u1, v1), entry(v0, v0, v1, v1)]
}

/// Step 6 (eq. 3): `K12 = rho^2 D D^T`, from F's first two columns, exact.
pub fn k12<S: Scalar>(f: &Factor<S>, flags: &mut Flags) -> Covariance<S> {
    let [u0, u1, _, _, v0, v1, _, _] = f.mantissa;
    outer([(u0, v0), (u1, v1)], f.exp, flags)
}

/// Step 7 (eq. 12): `K3 = B' B'^T`, from F's last two columns, exact.
pub fn k3<S: Scalar>(f: &Factor<S>, flags: &mut Flags) -> Covariance<S> {
    let [_, _, u2, u3, _, _, v2, v3] = f.mantissa;
    outer([(u2, v2), (u3, v3)], f.exp, flags)
}

/// Step 8 (eq. 13): `K = K12 + K3` (independent contributions), added exactly and rounded
/// once into one block (a, b, c).
pub fn covariance<S: Scalar>(k12: &Covariance<S>, k3: &Covariance<S>, flags: &mut Flags) -> Block<S, 3> {
    let terms = core::array::from_fn(|i| math::sum(&[k12[i], k3[i]], flags));
    math::normalise(terms, flags)
}

/// det K from its factor: the sum of F's six squared 2x2 minors (method.md 3.6), with the
/// minors exact, normalised together and rounded once, then squared and summed exactly.
pub fn determinant<S: Scalar>(f: &Factor<S>, flags: &mut Flags) -> Real<S> {
    let [u0, u1, u2, u3, v0, v1, v2, v3] = f.mantissa;
    let mut minor = |ui: S, vj: S, uj: S, vi: S| {
        let (p, q) = (math::product(ui, f.exp, vj, f.exp), math::product(uj, f.exp, vi, f.exp));
        math::sum(&[p, q.neg()], flags)
    };
    let minors = [
        minor(u0, v1, u1, v0),
        minor(u0, v2, u2, v0),
        minor(u0, v3, u3, v0),
        minor(u1, v2, u2, v1),
        minor(u1, v3, u3, v1),
        minor(u2, v3, u3, v2),
    ];
    let minors = math::normalise(minors, flags);
    math::real(math::dot(&minors, &minors, flags), flags)
}
