//! The representation floats compute in (decisions 37 and 39): a float block is its values,
//! and every operation the mixed pipeline makes is the plain float operation. (That floats
//! carry no exponent and fx32 and fx16 sum in 64 bits at most is checked on the types, in
//! nostd-proof/src/lib.rs.)

use footprint_core::mixed::wide::{self, Wide};
use footprint_core::mixed::{Block, Num, Real};
use footprint_core::{F32Fast, Implicit};

/// A sum is the float sum, normalising changes nothing, a product, quotient and root are
/// the float ones, a power-of-two scaling is exact.
#[test]
fn float_arithmetic_is_plain() {
    let t = |a: f32| Wide::<f32> { a, e: Implicit };
    let terms = [t(3.0e-30), t(-1.5e20), t(7.25)];
    assert_eq!(wide::sum(&terms).a, 3.0e-30 + -1.5e20 + 7.25);
    assert_eq!(wide::normalise(terms).m, [3.0e-30, -1.5e20, 7.25]);
    let b = Block::<f32, 3>::new([1.0e-30, 3.0, -5.0e25], 40);
    assert_eq!((b.m, b.exponent()), ([1.0e-30, 3.0, -5.0e25], 0));
    assert_eq!(b.normalised(), b);
    assert_eq!(Wide::<f32>::product(1.0e-20, 3, 3.0e-5, 7, Implicit).a, 1.0e-20 * 3.0e-5);
    let third = <f32 as Num>::divisor(3.0).expect("nonzero");
    assert_eq!(<f32 as Num>::quotient(1.0e-20, &third), 1.0e-20 / 3.0);
    assert_eq!(<f32 as Num>::sqrt(2.0e-30), 2.0e-30f32.sqrt());
    assert_eq!(<f64 as Num>::sqrt(2.0), 2f64.sqrt());
    assert_eq!(Real::<f32>::new([0.75], 0).scaled(-3).v(), 0.75 / 8.0);
    assert_eq!(<F32Fast as Num>::add(1.5, 2.25), 3.75);
    assert_eq!(<f32 as Num>::constant(1 << 61, 30), 0.5);
}
