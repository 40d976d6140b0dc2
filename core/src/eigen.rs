//! Step 9: the eigen-decomposition of K (eq. 15-20), table-driven or exact.

use crate::flags::Flags;
use crate::math::{self, Block, Real, Vec3};
use crate::scalar::{Exponent, Scalar};
use crate::table::TableConstants;

/// Eigenvalues (squared semi-axes) and the major unit vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eigen<S: Scalar> {
    /// lambda1^2 = (a + c + q)/2.
    pub lambda1_sq: Real<S>,
    /// lambda2^2 = min(lambda1^2, max(0, det K / lambda1^2)).
    pub lambda2_sq: Real<S>,
    /// r1, the major unit vector (plain).
    pub major: [S; 2],
}

/// The quantities of K the eigenvectors are read from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape<S: Scalar> {
    /// b of K (with K's exponent).
    pub b: Real<S>,
    /// c - a, exact.
    pub c_minus_a: Real<S>,
    /// q = sqrt((c - a)^2 + 4 b^2), the floor root of the exact sum.
    pub q: Real<S>,
}

/// How r1 is found: the paper's table ([`Table`]) or exactly ([`Exact`]).
pub trait Eigenvectors: Copy + Default + Send + Sync + 'static {
    /// Table size, or `None` for the exact mode.
    const TABLE_SIZE: Option<usize>;
    /// r1 from K's shape; only called when K is not isotropic.
    fn major<S: Scalar>(shape: &Shape<S>, flags: &mut Flags) -> [S; 2];
}

/// The symmetric table of method.md step 9 with `T` entries over |alpha| in [0, 45].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Table<const T: usize>;

/// The paper's table size.
pub type DefaultTable = Table<10>;

/// Exact eigenvectors: r1 = normalise (b, lambda1^2 - a) if c >= a, else (lambda1^2 - c, b).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Exact;

/// The table index j of |alpha|: the number of k with `|2b| cos(2 g_k) > |c - a| sin(2 g_k)`,
/// products exact, a tie going to the lower entry. The split constants are monotone in k
/// (cos falling, sin rising, and rounding to nearest keeps that), so the k that pass form a
/// prefix and a binary search finds j in `ceil(log2 T)` exact comparisons.
pub fn table_index<S: Scalar, const T: usize>(shape: &Shape<S>) -> usize {
    let consts = TableConstants::<T>::VALUES;
    // |x| c for a mantissa x with its exponent and a positive constant c: exact.
    let magnitude_times = |r: &Real<S>, extra_exp: i32, c: S| {
        let t = math::product(r.m(), r.exp, c, S::Exp::ZERO).scaled(extra_exp);
        if r.m() < S::ZERO {
            t.neg()
        } else {
            t
        }
    };
    // k < T - 1 by the search below (`get` keeps the proof of that out of the panic path).
    let passes = |k: usize| {
        let cos = S::from_q62(consts.split_cos.get(k).copied().unwrap_or(0));
        let sin = S::from_q62(consts.split_sin.get(k).copied().unwrap_or(0));
        math::cmp_terms(magnitude_times(&shape.b, 1, cos), magnitude_times(&shape.c_minus_a, 0, sin)).is_gt()
    };
    // j lies in [lo, hi]: every k < lo passes, every k >= hi fails.
    let (mut lo, mut hi) = (0, T - 1);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if passes(mid) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo
}

impl<const T: usize> Eigenvectors for Table<T> {
    const TABLE_SIZE: Option<usize> = Some(T);
    fn major<S: Scalar>(shape: &Shape<S>, flags: &mut Flags) -> [S; 2] {
        let consts = TableConstants::<T>::VALUES;
        let j = table_index::<S, T>(shape).min(T - 1);
        let (sin, cos) = (S::from_q62(consts.sin[j]), S::from_q62(consts.cos[j]));
        // sign(alpha) = sign(b) sign(c - a), with sign(c - a) = + at c = a.
        let d_nonneg = shape.c_minus_a.m() >= S::ZERO;
        let negative = (shape.b.m() < S::ZERO) == d_nonneg;
        let neg = |x: S, flags: &mut Flags| {
            let (n, sat) = x.neg();
            flags.raise_if(sat, Flags::SATURATED);
            n
        };
        let sin_a = if negative && shape.b.m() != S::ZERO { neg(sin, flags) } else { sin };
        if d_nonneg {
            [sin_a, cos]
        } else {
            [cos, neg(sin_a, flags)]
        }
    }
}

impl Eigenvectors for Exact {
    const TABLE_SIZE: Option<usize> = None;
    fn major<S: Scalar>(shape: &Shape<S>, flags: &mut Flags) -> [S; 2] {
        // lambda1^2 - a = (d + q)/2 and lambda1^2 - c = (q - d)/2, exact.
        let d = shape.c_minus_a.term(0);
        let q = shape.q.term(0);
        let v = if shape.c_minus_a.m() >= S::ZERO {
            [shape.b.term(0), math::sum(&[d, q], flags).scaled(-1)]
        } else {
            [math::sum(&[q, d.neg()], flags).scaled(-1), shape.b.term(0)]
        };
        math::unit(v, flags)
    }
}

/// The shape of K: b, c - a (exact) and q (floor root of the exact wide sum).
pub fn shape<S: Scalar>(k: &Vec3<S>, flags: &mut Flags) -> Shape<S> {
    let b = Block { mantissa: [k.mantissa[1]], exp: k.exp };
    let c_minus_a = math::real(math::sum(&[k.term(2), k.term(0).neg()], flags), flags);
    let q_sq =
        math::sum(&[math::product_of(&c_minus_a, 0, &c_minus_a, 0), math::product_of(&b, 0, &b, 0).scaled(2)], flags);
    Shape { b, c_minus_a, q: math::sqrt_term(q_sq, flags) }
}

/// Step 9 (eq. 15-20): `lambda1^2 = (a + c + q)/2`, `lambda2^2 = min(lambda1^2, max(0,
/// det K / lambda1^2))` with det K from factors (never `(a + c - q)/2`, which cancels);
/// lambda1^2 = 0 gives lambda2^2 = 0 without dividing. r1 by `V`; K isotropic (c - a = 0
/// and b = 0 exactly) gives r1 = (0, 1) and raises `isotropic`.
pub fn eigen<S: Scalar, V: Eigenvectors>(k: &Vec3<S>, det: &Real<S>, flags: &mut Flags) -> Eigen<S> {
    let sh = shape(k, flags);
    let lambda1_sq = math::real(math::sum(&[k.term(0), k.term(2), sh.q.term(0)], flags).scaled(-1), flags);
    let lambda2_sq = if lambda1_sq.is_zero() {
        Real::ZERO
    } else {
        let q = math::div(det.term(0), &lambda1_sq, flags);
        let q = if q.m() < S::ZERO { Real::ZERO } else { q };
        if math::cmp_reals(&q, &lambda1_sq).is_gt() {
            lambda1_sq
        } else {
            q
        }
    };
    let major = if sh.c_minus_a.is_zero() && sh.b.is_zero() {
        flags.insert(Flags::ISOTROPIC);
        [S::ZERO, S::from_q62(1 << 62)]
    } else {
        V::major(&sh, flags)
    };
    Eigen { lambda1_sq, lambda2_sq, major }
}

/// The semi-axes (lambda1, lambda2) as one block: floor roots, normalised together.
pub fn semi_axes<S: Scalar>(e: &Eigen<S>, flags: &mut Flags) -> Block<S, 2> {
    let l1 = math::sqrt_term(e.lambda1_sq.term(0), flags);
    let l2 = math::sqrt_term(e.lambda2_sq.term(0), flags);
    math::normalise([l1.term(0), l2.term(0)], flags)
}
