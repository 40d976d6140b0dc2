//! Step 2: the perturbed normal.

use crate::flags::Flags;
use crate::frame::Frame;
use crate::math::{self, Block, Vec3};
use crate::scalar::Scalar;

/// Step 2: `n_mod = n_I + |n_I| (b1 e1 + b2 e2)` (the paper's unnormalised variant; b are
/// slopes relative to a unit normal). Rounding: `|n_I| b` rounded once, then each
/// component's three exact products summed and rounded once. Raises only `saturated`.
pub fn perturbed_normal<S: Scalar>(n: &Vec3<S>, frame: &Frame<S>, b: &Block<S, 2>, flags: &mut Flags) -> Vec3<S> {
    let nb = math::normalise([math::product_of(&frame.n_len, 0, b, 0), math::product_of(&frame.n_len, 0, b, 1)], flags);
    let terms = core::array::from_fn(|k| {
        math::sum(&[n.term(k), math::product_of(&nb, 0, &frame.e1, k), math::product_of(&nb, 1, &frame.e2, k)], flags)
    });
    math::normalise(terms, flags)
}
