//! The mixed pipeline (decision 39): method.md section 2 with block exponents only where
//! range needs them (docs/site-ranges.md) and plain words of a fixed binary point between.
//! Points are written `@p`: a word @p holds `raw 2^-p`; `M` is the mantissa point, `T` the
//! wide point ([`super::wide`]). Every static site's range is stated where it is formed.

use super::num::{Exponent, Num};
use super::wide::{self, m_frac, t_frac, Block, Real, Wide};
use crate::effects::Effects;
use crate::eigen::{Exact, Table};
use crate::face::{Face, FaceAxes};
use crate::flags::Flags;
use crate::names::{lookup, spelled, UnknownName};
use core::cmp::Ordering;

/// The point of the plain outputs lod and step: `|x| < 32` (5 integer bits and a sign).
#[inline(always)]
pub const fn p_frac<F: Num>() -> i32 {
    F::BITS - 6
}

/// Fraction bits the level of detail keeps (method.md step 10; issue 10: at least 12 in
/// 32-bit words): 12, or all the point holds.
#[inline(always)]
pub const fn lod_bits<F: Num>() -> u32 {
    let p = p_frac::<F>();
    if p < 12 {
        p as u32
    } else {
        12
    }
}

/// One fragment's inputs: every vector a normalised block of its own exponent (as
/// [`Block::new`] makes them; the ranges of every site assume it), the rotation plain @M. Only relative exponents matter within (v, dv/dx, dv/dy) and
/// (n_I, dn_I/dx, dn_I/dy); fields of effects the pipeline lacks are ignored.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment<F: Num> {
    /// View ray v.
    pub v: Block<F, 3>,
    /// dv/dx.
    pub dv_dx: Block<F, 3>,
    /// dv/dy.
    pub dv_dy: Block<F, 3>,
    /// Interpolated normal n_I.
    pub n: Block<F, 3>,
    /// dn_I/dx.
    pub dn_dx: Block<F, 3>,
    /// dn_I/dy.
    pub dn_dy: Block<F, 3>,
    /// Bump main direction h.
    pub h: Block<F, 3>,
    /// Bump slopes (b1, b2).
    pub b: Block<F, 2>,
    /// Roughness (d1, d2, d3).
    pub rough: Block<F, 3>,
    /// Cube rotation A, row-major, @M.
    pub rotation: [[F; 3]; 3],
    /// log2 of the face size (taken as at most 30).
    pub face_size_log2: u32,
    /// log2 of the maximum anisotropy (taken as at most 16).
    pub max_aniso_log2: u32,
    /// Pixel radius rho.
    pub pixel_radius: Real<F>,
}

/// The footprint (method.md steps 5-10).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint<F: Num> {
    /// The centre ray's face.
    pub face: Face,
    /// Face coordinates @M.
    pub uv: [F; 2],
    /// K = (a, b, c), one block, face units squared.
    pub k: Block<F, 3>,
    /// Semi-axes (lambda1, lambda2), one block, face units.
    pub axes: Block<F, 2>,
    /// r1 @M.
    pub major: [F; 2],
    /// Probe count N.
    pub probes: u32,
    /// log2 N.
    pub probes_log2: u32,
    /// Level of detail @P ([`p_frac`]).
    pub lod: F,
    /// Probe step `(lambda1 / N) r1` @P, face units.
    pub step: [F; 2],
    /// Status flags of method.md 2b.
    pub flags: Flags,
}

/// How r1 is found in the mixed pipeline: the table or exactly.
pub trait Eigenvectors: Copy + Default + Send + Sync + 'static {
    /// r1 @M from the normalised pair (c - a, 2b) and q = |(c - a, 2b)| @M (same exponent).
    fn major<F: Num>(d: F, b2: F, q: F) -> [F; 2];
}

/// The frame of the bump: e1, e2 @M (unit), |n_I| @(M-1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame<F: Num> {
    /// e1.
    pub e1: [F; 3],
    /// e2.
    pub e2: [F; 3],
    /// |n_I|.
    pub n_len: F,
}

/// `sum a_i b_i` of mantissas @M: @2M, exact (|.| < 8 for |a_i|, |b_i| <= 1, n <= 4).
#[inline(always)]
fn dot<F: Num, const N: usize>(a: &[F; N], b: &[F; N]) -> F::Acc {
    (0..N).fold(F::ACC_ZERO, |acc, i| F::add(acc, F::mul(a[i], b[i])))
}

/// `a x b` of mantissas @M: @2M, exact (|.| <= 2).
#[inline(always)]
fn cross<F: Num>(a: &[F; 3], b: &[F; 3]) -> [F::Acc; 3] {
    let minor = |i: usize, j: usize| F::add(F::mul(a[i], b[j]), F::neg(F::mul(a[j], b[i])));
    [minor(1, 2), minor(2, 0), minor(0, 1)]
}

/// An accumulator @`from` as a word @`to` (floor), the site's range keeping it inside.
#[inline(always)]
fn word<F: Num>(a: F::Acc, from: i32, to: i32) -> F {
    F::narrow(F::requant(a, to - from))
}

/// Accumulators @`frac` with exponent `e`, normalised into a block.
#[inline(always)]
fn block<F: Num, const N: usize>(a: [F::Acc; N], frac: i32, e: i32) -> Block<F, N> {
    match F::normalise(a, frac) {
        Some((m, k)) => Block { m, e: F::Exp::new(e).plus(k) },
        None => Block::ZERO,
    }
}

/// `x_i / d` for words `x` @`fx` and a positive divisor `d` @`fd`, quotients @`to`
/// (truncated), one prepared divisor for all.
#[inline(always)]
fn quotients<F: Num, const N: usize>(x: [F::Acc; N], fx: i32, d: F, fd: i32, to: i32) -> [F; N] {
    match F::divisor(d) {
        Some(div) => x.map(|a| F::quotient(F::requant(a, to + fd - fx), &div)),
        None => [F::ZERO; N],
    }
}

/// `x / |x|` of a nonzero pair of accumulators @`frac`: normalised, the root of the exact
/// square rounded to nearest (in [1/2, sqrt 2) @M), quotients @M rounded to nearest (ties
/// away from zero): r1 within about one unit of a unit vector.
#[inline(always)]
fn unit2<F: Num>(x: [F::Acc; 2], frac: i32) -> [F; 2] {
    let m_f = m_frac::<F>();
    let Some((m, _)) = F::normalise(x, frac) else {
        return [F::ZERO; 2];
    };
    // Floats normalise nothing: a pair that small (K from a subnormal rho) would square to
    // zero, so it is scaled by a power of two first (the quotient is scale-free).
    let m = if F::Exp::CARRIED {
        m
    } else {
        let top = F::widen(if F::abs(F::widen(m[0])) > F::abs(F::widen(m[1])) { m[0] } else { m[1] });
        // (Zero, infinite and NaN tops: ilogb's extremes; a clamped factor changes nothing.)
        let k = F::lead(top).saturating_neg();
        m.map(|x| F::narrow(F::times_pow2(F::widen(x), k)))
    };
    let mm = dot(&m, &m);
    let len = F::sqrt(mm);
    // round(sqrt(a)) = r + 1 where a - r^2 > r (r the floor root): (r + 1/2)^2 = r^2 + r + 1/4.
    let len = if F::Exp::CARRIED && F::add(mm, F::neg(F::mul(len, len))) > F::widen(len) {
        F::narrow(F::add(F::widen(len), F::widen(F::int(1, 0))))
    } else {
        len
    };
    let half = F::shr(F::widen(len), 1);
    let rounded = m.map(|x| {
        let n = F::requant(F::widen(x), m_f);
        if !F::Exp::CARRIED {
            n
        } else if x < F::ZERO {
            F::add(n, F::neg(half))
        } else {
            F::add(n, half)
        }
    });
    quotients(rounded, 2 * m_f, len, m_f, m_f)
}

/// Step 1 (Appendix A): e1 = (h x n)/|h x n|, e2 = n x e1 / |n|, |n_I|; the frame fallback
/// when `|h x n|^2 <= 2^-20 |h|^2 |n|^2` (method.md 2b).
#[inline(always)]
fn frame<F: Num>(n: &[F; 3], h: &[F; 3], flags: &mut Flags) -> Frame<F> {
    let (m, t) = (m_frac::<F>(), t_frac::<F>());
    let nn = dot(n, n); // @2M, [1/4, 3)
    let normalised_cross = |a: &[F; 3]| F::normalise(cross(a, n), 2 * m);
    let parallel = match normalised_cross(h) {
        None => None,
        // |c|^2 >= 1/4 (c normalised, floored @T exactly there) and |h|^2 |n|^2 2^-20 <
        // 9 2^-20 (h, n normalised): for k >= -7 the test passes without comparing.
        Some((c, k)) if F::Exp::CARRIED && k >= -7 => Some(c),
        Some((c, k)) => {
            // |c|^2 2^2k against |h|^2 |n|^2 2^-20: both @T, compared exactly.
            let cc = Wide { a: F::requant(dot(&c, &c), t - 2 * m), e: F::Exp::new(2 * k) };
            let (hh, nn) = (word::<F>(dot(h, h), 2 * m, m - 2), word::<F>(nn, 2 * m, m - 2));
            let bound = Wide::product(hh, m - 2, nn, m - 2, F::Exp::ZERO).scaled(-20);
            wide::cmp(&cc, &bound).is_gt().then_some(c)
        }
    };
    let c = parallel.unwrap_or_else(|| {
        flags.insert(Flags::FRAME_FALLBACK);
        // The axis of n's smallest |component|, ties x over y over z.
        let mag = |i: usize| magnitude::<F>(n[i]);
        let axis = if mag(0) <= mag(1) && mag(0) <= mag(2) {
            0
        } else if mag(1) <= mag(2) {
            1
        } else {
            2
        };
        let mut a = [F::ZERO; 3];
        a[axis] = F::int(1, m);
        normalised_cross(&a).map_or([F::ZERO; 3], |(c, _)| c)
    });
    let c_len = F::sqrt(F::requant(dot(&c, &c), -2)); // @(M-1), [1/2, sqrt 3)
    let e1 = quotients(c.map(F::widen), m, c_len, m - 1, m);
    let n_len = F::sqrt(F::requant(nn, -2)); // @(M-1)
    let e2 = quotients(cross(n, &e1), 2 * m, n_len, m - 1, m);
    Frame { e1, e2, n_len }
}

/// `x y 2^k` for words `x` @`fx` and `y` @`fy`, at the wide point (floor; exact where
/// `fx + fy - k <= T`): one shift in fixed point; in floats `x (y 2^k)`, the factor on `y`
/// (every caller's `y` is a dot product shared by the components, so it is scaled once).
#[inline(always)]
fn prod<F: Num>(x: F, fx: i32, y: F, fy: i32, k: i32) -> F::Acc {
    if F::Exp::CARRIED {
        F::requant(F::mul(x, y), t_frac::<F>() - fx - fy + k)
    } else {
        F::mul(x, F::narrow(F::times_pow2(F::widen(y), k)))
    }
}

/// Two groups of accumulators @T with one exponent each, aligned (one floor shift for the
/// smaller group), added and normalised; an all-zero group does not count.
#[inline(always)]
fn add_groups<F: Num, const N: usize>(a: [F::Acc; N], ea: F::Exp, b: [F::Acc; N], eb: F::Exp) -> Block<F, N> {
    let t = t_frac::<F>();
    if !F::Exp::CARRIED {
        return block(core::array::from_fn(|i| F::add(a[i], b[i])), t, 0);
    }
    let zero = |x: &[F::Acc; N]| x.iter().all(|v| *v == F::ACC_ZERO);
    let (ea, eb) = (ea.get(), eb.get());
    let (exp, sa, sb) = match (zero(&a), zero(&b)) {
        (_, true) => (ea, 0, u32::MAX),
        (true, false) => (eb, u32::MAX, 0),
        _ if ea >= eb => (ea, 0, ea.saturating_sub(eb) as u32),
        _ => (eb, eb.saturating_sub(ea) as u32, 0),
    };
    block(core::array::from_fn(|i| F::add(F::shr(a[i], sa), F::shr(b[i], sb))), t, exp)
}

/// Step 2: `n_mod = n_I + |n_I| (b1 e1 + b2 e2)`: `|n_I| b` @(M-1), the tangent part
/// @T (< 3.5) with b's exponent, n_I @T with exponent 0, aligned, normalised.
#[inline(always)]
fn perturbed_normal<F: Num>(n: &[F; 3], fr: &Frame<F>, b: &Block<F, 2>) -> Block<F, 3> {
    let m = m_frac::<F>();
    let nb = b.m.map(|x| word::<F>(F::mul(fr.n_len, x), 2 * m - 1, m - 1)); // < 1.74
    let tangent = each3(|k| F::add(prod(nb[0], m - 1, fr.e1[k], m, 0), prod(nb[1], m - 1, fr.e2[k], m, 0)));
    add_groups(each3(|k| prod(n[k], m, F::int(1, m), m, 0)), F::Exp::ZERO, tangent, b.e)
}

/// `[f(0), f(1), f(2)]`, written out (so that every component inlines).
#[inline(always)]
fn each3<T>(mut f: impl FnMut(usize) -> T) -> [T; 3] {
    [f(0), f(1), f(2)]
}

/// Wide terms normalised into a block.
#[inline(always)]
fn block_of<F: Num, const N: usize>(t: [Wide<F>; N]) -> Block<F, N> {
    wide::normalise(t)
}

/// An accumulator @2M with exponent `e`, normalised into a real.
#[inline(always)]
fn real<F: Num>(a: F::Acc, e: F::Exp) -> Real<F> {
    block([a], 2 * m_frac::<F>(), e.get())
}

/// A dot product of mantissas @2M (|.| < 4) as a word @(M-2).
#[inline(always)]
fn dot_word<F: Num>(a: &[F; 3], b: &[F; 3]) -> F {
    let m = m_frac::<F>();
    word::<F>(dot(a, b), 2 * m, m - 2)
}

/// Step 3 (eq. 4) values reused by the derivatives, all with n's exponent e_n counted in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reflection<F: Num> {
    /// v_r.
    pub ray: Block<F, 3>,
    /// n.n @(M-2) (value times 2^(2 e_n)).
    pub nn: F,
    /// v.n @(M-2) (value times 2^e_n).
    pub vn: F,
}

/// Step 3 (eq. 4): `v_r = v (n.n) - 2 n (v.n)`, both dot products @(M-2), both terms of
/// exponent 2 e_n. Raises `backfacing` when v.n >= 0.
#[inline(always)]
fn reflect<F: Num>(v: &[F; 3], n: &Block<F, 3>, flags: &mut Flags) -> Reflection<F> {
    let m = m_frac::<F>();
    let nn = dot_word(&n.m, &n.m); // [1/4, 3)
    let vn = dot_word(v, &n.m); // (-3, 3)
    flags.raise_if(vn >= F::ZERO, Flags::BACKFACING);
    let terms = each3(|k| F::add(prod(v[k], m, nn, m - 2, 0), F::neg(prod(n.m[k], m, vn, m - 2, 1))));
    Reflection { ray: block(terms, t_frac::<F>(), n.e.add(n.e).get()), nn, vn }
}

/// Step 4 (eq. 5, 8, 9): the aperture part `(n.n) v_x - 2 n (n.v_x)` (exponent 2 e_n +
/// e_dv) plus, with curvature, `2 v (n.n_x) - 2 (v.n) n_x - 2 n (v.n_x)` (exponent e_n +
/// e_dn); each part exact @T from dot products @(M-2) (|.| < 9 and < 18), the two aligned
/// by one shift, normalised.
#[inline(always)]
fn derivative<F: Num, E: Effects>(
    v: &[F; 3],
    dv: &Block<F, 3>,
    n: &Block<F, 3>,
    dn: &Block<F, 3>,
    r: &Reflection<F>,
) -> Block<F, 3> {
    let m = m_frac::<F>();
    let ndv = dot_word(&n.m, &dv.m);
    let aperture = each3(|k| F::add(prod(r.nn, m - 2, dv.m[k], m, 0), F::neg(prod(n.m[k], m, ndv, m - 2, 1))));
    let ea = n.e.add(n.e).add(dv.e);
    if !E::CURVATURE {
        return block(aperture, t_frac::<F>(), ea.get());
    }
    let (ndn, vdn) = (dot_word(&n.m, &dn.m), dot_word(v, &dn.m));
    let curvature = each3(|k| {
        let t = F::add(prod(v[k], m, ndn, m - 2, 1), F::neg(prod(r.vn, m - 2, dn.m[k], m, 1)));
        F::add(t, F::neg(prod(n.m[k], m, vdn, m - 2, 1)))
    });
    add_groups(aperture, ea, curvature, n.e.add(dn.e))
}

/// Step 7 (eq. 10-12): `2 v (n.w) - 2 (v.n) w - 2 n (v.w)` for a frame vector w @M: every
/// term of exponent e_n, exact @T (|.| < 18), normalised.
#[inline(always)]
fn bump_derivative<F: Num>(v: &[F; 3], n: &Block<F, 3>, w: &[F; 3], r: &Reflection<F>) -> Block<F, 3> {
    let m = m_frac::<F>();
    let (nw, vw) = (dot_word(&n.m, w), dot_word(v, w));
    let terms = each3(|k| {
        let t = F::add(prod(v[k], m, nw, m - 2, 1), F::neg(prod(r.vn, m - 2, w[k], m, 1)));
        F::add(t, F::neg(prod(n.m[k], m, vw, m - 2, 1)))
    });
    block(terms, t_frac::<F>(), n.exponent())
}

/// The cube rotation A applied to a block: each component an exact dot product with a row
/// of A @M, normalised together.
#[inline(always)]
fn rotate<F: Num>(a: &[[F; 3]; 3], x: &Block<F, 3>) -> Block<F, 3> {
    block(each3(|i| dot(&a[i], &x.m)), 2 * m_frac::<F>(), x.e.get())
}

/// Step 5: the face of a ray, its coordinates @M and `1/|r_m|` @(M-1) (in (1, 2]) with its
/// exponent `-e_r`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceSample<F: Num> {
    /// The face.
    pub face: Face,
    /// (u, v) @M.
    pub uv: [F; 2],
    /// `1/|r_m|` @(M-1), times `2^inv_e`.
    pub inv: F,
    /// The exponent of `1/|r_m|`.
    pub inv_e: F::Exp,
}

/// `|x|` of a word as an accumulator.
#[inline(always)]
fn magnitude<F: Num>(x: F) -> F::Acc {
    F::abs(F::widen(x))
}

/// `s x` for a table sign s.
#[inline(always)]
fn signed<F: Num>(a: F::Acc, sign: i8) -> F::Acc {
    if sign < 0 {
        F::neg(a)
    } else {
        a
    }
}

/// Step 5 (method.md section 1): the major axis (ties z over y over x, `face_tie`), one
/// reciprocal of `|r_m|` (in [1/2, 1] @M, normalised), `u = s_i r_i (1/|r_m|)` floored.
#[inline(always)]
fn select_face<F: Num>(r: &Block<F, 3>, flags: &mut Flags) -> FaceSample<F> {
    let m = m_frac::<F>();
    let [x, y, z] = r.m.map(magnitude::<F>);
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
    flags.raise_if(largest == second && largest != F::ACC_ZERO, Flags::FACE_TIE);
    let face = Face::from_major(major, r.at(major) < F::ZERO);
    let FaceAxes { s_axis, s_sign, t_axis, t_sign, .. } = face.axes();
    let one = F::widen(F::int(1, m));
    let [inv] = quotients([one], m, F::narrow(largest), m, m - 1);
    let coord = |axis: usize, sign: i8| word::<F>(signed::<F>(F::mul(r.at(axis), inv), sign), 2 * m - 1, m);
    FaceSample { face, uv: [coord(s_axis, s_sign), coord(t_axis, t_sign)], inv, inv_e: F::Exp::ZERO.minus(r.e) }
}

/// `J0 x` (eq. 6 without `1/|r_m|`) of mantissas x: row u `s_i x_i - sgn(r_m) u x_m`,
/// likewise v, exact @2M (|.| < 2 |x|).
#[inline(always)]
fn j0<F: Num>(s: &FaceSample<F>, x: &[F; 3]) -> [F::Acc; 2] {
    let m = m_frac::<F>();
    let FaceAxes { major, s_axis, s_sign, t_axis, t_sign } = s.face.axes();
    let negate = !s.face.is_negative();
    let at = |i: usize| x.get(i).copied().unwrap_or(F::ZERO);
    let row = |axis: usize, sign: i8, coord: F| {
        let along = signed::<F>(F::requant(F::widen(at(axis)), m), sign);
        let across = F::mul(coord, at(major));
        F::add(along, if negate { F::neg(across) } else { across })
    };
    [row(s_axis, s_sign, s.uv[0]), row(t_axis, t_sign, s.uv[1])]
}

/// `J0 x` of a block, normalised together (|.| <= 2 @2M).
#[inline(always)]
fn project<F: Num>(s: &FaceSample<F>, x: &Block<F, 3>) -> Block<F, 2> {
    block(j0(s, &x.m), 2 * m_frac::<F>(), x.e.get())
}

/// `P = J0 A` (eq. 6 without `1/|r_m|`, after the cube rotation A): column j is J0 of A's
/// column j, exact @2M (|.| < 4 for |A| < 2, |u| <= 1), floored to words @(M-1). Formed
/// once, it takes each derivative in world space to the face (decision 41): one product
/// per entry, where rotating each first cost a normalisation more.
#[inline(always)]
fn jacobian<F: Num>(s: &FaceSample<F>, a: &[[F; 3]; 3]) -> [[F; 3]; 2] {
    let m = m_frac::<F>();
    // Row by row (the same entries as J0 of each column): A's rows picked by the face's
    // axes, no column gathered. (One row builder for this and `j0`, with the signs as
    // factors in both, gave the same bits at up to 30 more x86 instructions per fragment:
    // `j0`'s shift and negation are cheaper than a product by the word +-1.)
    let FaceAxes { major, s_axis, s_sign, t_axis, t_sign } = s.face.axes();
    let negate = !s.face.is_negative();
    let a_row = |i: usize| a.get(i).copied().unwrap_or([F::ZERO; 3]);
    let a_major = a_row(major);
    // The signs go into the factors, once per row, both products exact: `s_i A_ij` as A_ij
    // times the word `s_i` @M (the shift to 2M as a multiply), `-sgn(r_m) u A_mj` as A_mj
    // times `-sgn(r_m) u` (|u| <= 1: its negation fits).
    let row = |axis: usize, sign: i8, coord: F| {
        let a_axis = a_row(axis);
        let s = F::int(if sign < 0 { -1 } else { 1 }, m);
        let coord = if negate { F::narrow(F::neg(F::widen(coord))) } else { coord };
        each3(|j| word::<F>(F::add(F::mul(s, a_axis[j]), F::mul(coord, a_major[j])), 2 * m, m - 1))
    };
    [row(s_axis, s_sign, s.uv[0]), row(t_axis, t_sign, s.uv[1])]
}

/// `P x` for P from [`jacobian`]: each row an exact dot product @(2M-1) (|.| < 12),
/// normalised together.
#[inline(always)]
fn transform<F: Num>(p: &[[F; 3]; 2], x: &Block<F, 3>) -> Block<F, 2> {
    block([dot(&p[0], &x.m), dot(&p[1], &x.m)], 2 * m_frac::<F>() - 1, x.e.get())
}

/// The bump columns' inputs: J0 (dv_r/dn) e1, J0 (dv_r/dn) e2, and |n_I| (d1, d2, d3).
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BumpColumns<F: Num> {
    pub m_e: [Block<F, 2>; 2],
    pub rough: Block<F, 3>,
    pub n_len: F,
}

/// Steps 6-7: `F = [rho D | B']` with `D = (1/|r_m|) J0 dv_r`, `B'[:,0] = d1 M e1`,
/// `B'[:,1] = d2 M e1 + d3 M e2` (times |n_I|, M = (1/|r_m|) J0 dv_r/dn): `rho/|r_m|` @(M-1)
/// and `|n_I| d_i/|r_m|` @(M-2) formed once, one product per entry, normalised together.
#[inline(always)]
fn factor<F: Num>(
    s: &FaceSample<F>,
    d: &[Block<F, 2>; 2],
    rho: &Real<F>,
    bump: Option<&BumpColumns<F>>,
) -> Block<F, 8> {
    let m = m_frac::<F>();
    let rho_inv = word::<F>(F::mul(rho.v(), s.inv), 2 * m - 1, m - 1); // < 2
    let rho_e = rho.e.add(s.inv_e);
    let mut terms = [Wide::ZERO; 8];
    for row in 0..2 {
        terms[row * 4] = Wide::product(rho_inv, m - 1, d[0].m[row], m, rho_e.add(d[0].e));
        terms[row * 4 + 1] = Wide::product(rho_inv, m - 1, d[1].m[row], m, rho_e.add(d[1].e));
    }
    if let Some(b) = bump {
        let g = b.rough.m.map(|x| {
            let rn = word::<F>(F::mul(b.n_len, x), 2 * m - 1, m - 1); // < 1.74
            word::<F>(F::mul(rn, s.inv), 2 * m - 2, m - 2) // < 3.5
        });
        let g_e = b.rough.e.add(s.inv_e);
        for row in 0..2 {
            let me = |j: usize, i: usize| Wide::product(g[i], m - 2, b.m_e[j].m[row], m, g_e.add(b.m_e[j].e));
            terms[row * 4 + 2] = me(0, 0);
            terms[row * 4 + 3] = wide::sum(&[me(0, 1), me(1, 2)]);
        }
    }
    block_of(terms)
}

/// Steps 6-9 from F: K (normalised), its eigenvalues and r1 @M.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eigen<F: Num> {
    /// K = (a, b, c).
    pub k: Block<F, 3>,
    /// lambda1^2.
    pub lambda1_sq: Real<F>,
    /// lambda2^2.
    pub lambda2_sq: Real<F>,
    /// r1.
    pub major: [F; 2],
    /// The normalised pair (c - a, 2b) r1 comes from (fixed point: ((c - a)/2, b) with one
    /// more in the exponent).
    pub pair: Block<F, 2>,
}

/// Steps 6-9 (eq. 3, 12-20): `K = F F^T` exact @2M (|.| <= 4), (c - a, 2b) normalised,
/// `q` its floor root @M, `lambda1^2 = (a + c + q)/2`, det K from F's six 2x2 minors
/// (normalised, squared, summed), `lambda2^2 = min(lambda1^2, det / lambda1^2)`.
#[inline(always)]
fn eigen<F: Num, E: Effects, V: Eigenvectors>(f: &Block<F, 8>, flags: &mut Flags) -> Eigen<F> {
    let (m, t) = (m_frac::<F>(), t_frac::<F>());
    let [u0, u1, u2, u3, v0, v1, v2, v3] = f.m;
    let (u, v) = ([u0, u1, u2, u3], [v0, v1, v2, v3]);
    let cols = if E::BUMP { 4 } else { 2 };
    let entry = |x: &[F; 4], y: &[F; 4]| (0..cols).fold(F::ACC_ZERO, |acc, j| F::add(acc, F::mul(x[j], y[j])));
    let (a, b, c) = (entry(&u, &u), entry(&u, &v), entry(&v, &v));
    let ke = f.e.add(f.e);
    let k = block([a, b, c], 2 * m, ke.get());
    let at = |x: F::Acc| Wide { a: F::requant(x, t - 2 * m), e: ke };
    // (c - a, 2b): in fixed point as ((c - a)/2, b) @2M (|.| <= 4) with one more in the
    // exponent, floats compute it.
    let d = F::add(c, F::neg(a));
    let (d, b2) = if F::Exp::CARRIED { (F::times_pow2(d, -1), b) } else { (d, F::times_pow2(b, 1)) };
    let pair = block([d, b2], 2 * m, ke.get().saturating_add(1));
    let q = F::sqrt(dot(&pair.m, &pair.m)); // [1/2, sqrt 2) @M
    let lambda1_sq = block_of([wide::sum(&[at(a), at(c), Wide::of(q, m, pair.e)]).scaled(-1)]);
    // F's 2x2 minors u_i v_j - u_j v_i, exact @2M.
    let minor = |i: usize, j: usize| F::add(F::mul(u[i], v[j]), F::neg(F::mul(u[j], v[i])));
    let det = if E::BUMP {
        let mn: Block<F, 6> =
            block([minor(0, 1), minor(0, 2), minor(0, 3), minor(1, 2), minor(1, 3), minor(2, 3)], 2 * m, ke.get());
        real(dot(&mn.m, &mn.m), mn.e.add(mn.e))
    } else {
        let mn: Real<F> = block([minor(0, 1)], 2 * m, ke.get());
        real(F::mul(mn.v(), mn.v()), mn.e.add(mn.e))
    };
    let lambda2_sq = if lambda1_sq.is_zero() {
        Real::ZERO
    } else {
        // det / lambda1^2 for mantissas in [1/2, 1): in (1/2, 2) @M.
        let [ratio] = quotients([F::widen(det.v())], m, lambda1_sq.v(), m, m);
        let ratio = Block { m: [ratio], e: det.e.minus(lambda1_sq.e) }.halved_below_one();
        // (Floats: a sum of squares over a positive value, never negative.)
        let ratio = if F::Exp::CARRIED && ratio.v() < F::ZERO { Real::ZERO } else { ratio };
        if wide::cmp_reals(&ratio, &lambda1_sq) == Ordering::Greater {
            lambda1_sq
        } else {
            ratio
        }
    };
    let [d, b2] = pair.m;
    let major = if pair.is_zero() {
        flags.insert(Flags::ISOTROPIC);
        [F::ZERO, F::int(1, m)]
    } else {
        V::major(d, b2, q)
    };
    Eigen { k, lambda1_sq, lambda2_sq, major, pair }
}

/// The table entry of a nonzero normalised pair (c - a, 2b) @M: the number of split angles
/// g_k with `|2b| cos 2g_k > |c - a| sin 2g_k` (exact products @2M). The test holds for a
/// prefix of the T - 1 increasing splits, so the count is one of T values and a binary
/// search finds it in ceil(log2 T) comparisons (issue 10): the count lies in
/// `[base, base + n)`, and each comparison, of split `base + n/2 - 1`, keeps it in a range
/// of `n - n/2` values. The halvings depend on T alone, so the loop unrolls branch-free:
/// 4 comparisons for T = 10 and T = 16.
#[inline(always)]
pub fn table_entry<F: Num, const T: usize>(d: F, b2: F) -> usize {
    let consts = F::table::<T>();
    let (ad, ab) = (F::narrow(magnitude(d)), F::narrow(magnitude(b2)));
    let passes = |k: usize| {
        let cos = consts.split_cos.get(k).copied().unwrap_or(F::ZERO);
        let sin = consts.split_sin.get(k).copied().unwrap_or(F::ZERO);
        F::mul(ab, cos) > F::mul(ad, sin)
    };
    let (mut base, mut n) = (0, T);
    while n > 1 {
        let half = n / 2;
        // Split base + half - 1 passes exactly when the count is at least base + half.
        if passes(base + half - 1) {
            base += half;
        }
        n -= half;
    }
    base
}

impl<const T: usize> Eigenvectors for Table<T> {
    /// `r1 = (sin, cos)` or `(cos, -sin)` of [`table_entry`] with the sign of alpha.
    #[inline(always)]
    fn major<F: Num>(d: F, b2: F, _q: F) -> [F; 2] {
        let consts = F::table::<T>();
        let j = table_entry::<F, T>(d, b2);
        let (sin, cos) = (consts.sin.get(j).copied().unwrap_or(F::ZERO), consts.cos.get(j).copied().unwrap_or(F::ZERO));
        let neg = |x: F| F::narrow(F::neg(F::widen(x)));
        // sin carries alpha's sign, negative where 2b and c - a have opposite signs
        // (b = 0: positive, so (cos, -sin) for c < a).
        if d >= F::ZERO {
            [if b2 < F::ZERO { neg(sin) } else { sin }, cos]
        } else {
            [cos, if b2 > F::ZERO { sin } else { neg(sin) }]
        }
    }
}

impl Eigenvectors for Exact {
    /// `r1 = unit(2b, d + q)` if `d = c - a >= 0`, else `unit(q - d, 2b)`.
    #[inline(always)]
    fn major<F: Num>(d: F, b2: F, q: F) -> [F; 2] {
        let m = m_frac::<F>();
        let (d, b2, q) = (F::widen(d), F::widen(b2), F::widen(q));
        let v = if d >= F::ACC_ZERO { [b2, F::add(d, q)] } else { [F::add(q, F::neg(d)), b2] };
        unit2(v, m)
    }
}

/// Step 10: N (smallest power of two p <= max_aniso with p max(L2, 1) >= max(L1, 1)), lod
/// (`log2 max(L2, L1/max_aniso)`, 0 under one texel, clamped to log2 face size), the step
/// `(lambda1/N) r1` @P; `L = lambda face_size / 2`.
#[inline(always)]
fn assemble<F: Num>(axes: &[Real<F>; 2], major: &[F; 2], fs: u32, aniso: u32, flags: &mut Flags) -> (u32, F, [F; 2]) {
    let p = p_frac::<F>();
    // Normalised reals compare by exponent, then mantissa (wide::cmp_reals).
    let (l1, l2) = (axes[0].scaled(fs as i32 - 1), axes[1].scaled(fs as i32 - 1));
    let one = Real::one();
    let at_least_one = |l: Real<F>| if wide::cmp_reals(&l, &one) == Ordering::Less { one } else { l };
    let (c1, c2) = (at_least_one(l1), at_least_one(l2));
    let k0 = c1.lead().saturating_sub(c2.lead()).max(0);
    let k = if wide::cmp_reals(&c2.scaled(k0), &c1) != Ordering::Less { k0 } else { k0.saturating_add(1) };
    let k = if k > aniso as i32 {
        flags.insert(Flags::ANISO_CLAMPED);
        aniso
    } else {
        k as u32
    };
    let scaled_major = l1.scaled(-(aniso as i32));
    let arg = if wide::cmp_reals(&l2, &scaled_major) == Ordering::Less { scaled_major } else { l2 };
    let lod = if wide::cmp_reals(&arg, &one) != Ordering::Greater {
        F::ZERO
    } else {
        // arg = m 2^(e - M), m in [1/2, 1): log2 arg = e + log2 m (floats: e = 0).
        let e = arg.exponent();
        if e > fs as i32 + 1 {
            flags.insert(Flags::LOD_CLAMPED);
            F::int(fs as i32, p)
        } else {
            let lod =
                F::narrow(F::add(F::widen(F::int(e, p)), F::widen(F::log2_mantissa(arg.v(), lod_bits::<F>(), p))));
            if lod > F::int(fs as i32, p) {
                flags.insert(Flags::LOD_CLAMPED);
                F::int(fs as i32, p)
            } else {
                lod
            }
        }
    };
    let m = m_frac::<F>();
    // Written out, not `major.map`: LLVM kept the map out of line.
    let step_of = |r: F| Wide::product(axes[0].v(), m, r, m, axes[0].e).scaled(-(k as i32));
    let step = [plain(step_of(major[0]), p, flags), plain(step_of(major[1]), p, flags)];
    (k, lod, step)
}

/// A term as a word @`p` (|x| < 32), floor; beyond, the largest word of its sign and
/// `saturated`.
#[inline(always)]
fn plain<F: Num>(t: Wide<F>, p: i32, flags: &mut Flags) -> F {
    if !F::Exp::CARRIED {
        return F::narrow(t.a);
    }
    if t.is_zero() {
        return F::ZERO;
    }
    if t.lead() >= 5 {
        flags.insert(Flags::SATURATED);
        return F::saturated(t.a < F::ACC_ZERO);
    }
    F::narrow(F::times_pow2(t.a, t.e.get().saturating_add(p - t_frac::<F>())))
}

/// The defined output of a degenerate fragment (method.md 2b): face +z, uv (0,0), K 0,
/// axes (0,0), r1 (0,1), N 1, lod log2(face_size); only `degenerate` and `saturated`.
pub fn degenerate<F: Num>(face_size_log2: u32, flags: Flags) -> Footprint<F> {
    let flags = Flags(flags.0 & Flags::SATURATED.0) | Flags::DEGENERATE;
    Footprint {
        face: Face::PosZ,
        uv: [F::ZERO; 2],
        k: Block::ZERO,
        axes: Block::ZERO,
        major: [F::ZERO, F::int(1, m_frac::<F>())],
        probes: 1,
        probes_log2: 0,
        lod: F::int(face_size_log2.min(30) as i32, p_frac::<F>()),
        step: [F::ZERO; 2],
        flags,
    }
}

/// `acc` plus `x 0` for every value: a float's `x 0` is exactly (+-)0 when x is finite and
/// NaN otherwise, so one comparison of the sum with 0 checks them all (one multiply-add per
/// value, VMLA on the M4F; the sum of zeros is never NaN by itself). Fixed point: `acc`.
#[inline(always)]
fn zero_or_nan<F: Num>(acc: F::Acc, xs: &[F]) -> F::Acc {
    if F::Exp::CARRIED {
        return acc;
    }
    xs.iter().fold(acc, |acc, x| F::add(acc, F::mul(*x, F::ZERO)))
}

/// Whether every value is finite (always, in fixed point), by [`zero_or_nan`].
#[inline(always)]
fn finite<F: Num>(xs: &[F]) -> bool {
    F::Exp::CARRIED || zero_or_nan(F::ACC_ZERO, xs) == F::ACC_ZERO
}

/// Whether every value the effect set reads is finite (always, in fixed point): one sum of
/// [`zero_or_nan`] over all of them, one comparison.
#[inline(always)]
fn inputs_finite<F: Num, E: Effects>(f: &Fragment<F>) -> bool {
    if F::Exp::CARRIED {
        return true;
    }
    let mut acc = F::ACC_ZERO;
    for xs in [&f.v.m, &f.dv_dx.m, &f.dv_dy.m, &f.n.m] {
        acc = zero_or_nan(acc, xs);
    }
    acc = zero_or_nan(acc, &f.pixel_radius.m);
    if E::CURVATURE {
        acc = zero_or_nan(zero_or_nan(acc, &f.dn_dx.m), &f.dn_dy.m);
    }
    if E::BUMP {
        acc = zero_or_nan(zero_or_nan(zero_or_nan(acc, &f.h.m), &f.b.m), &f.rough.m);
    }
    if E::ROTATION {
        acc = zero_or_nan(acc, f.rotation.as_flattened());
    }
    acc == F::ACC_ZERO
}

/// A block with its exponent made relative to `base` (the group's base vector).
#[inline(always)]
fn relative<F: Num, const N: usize>(x: &Block<F, N>, base: F::Exp) -> Block<F, N> {
    Block { m: x.m, e: F::Exp::new(x.e.get().saturating_sub(base.get())) }
}

/// Step 10's outputs with the semi-axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Assembly<F: Num> {
    /// (lambda1, lambda2), one block.
    pub axes: Block<F, 2>,
    /// log2 N.
    pub probes_log2: u32,
    /// Level of detail @P.
    pub lod: F,
    /// Probe step @P.
    pub step: [F; 2],
}

/// Steps 9-10 from the eigenvalues: the semi-axes (floor roots of lambda^2), then
/// [`assemble`], the axes normalised together for the output.
#[inline(always)]
fn assembly<F: Num>(
    l1sq: &Real<F>,
    l2sq: &Real<F>,
    major: &[F; 2],
    fs: u32,
    aniso: u32,
    flags: &mut Flags,
) -> Assembly<F> {
    let axes = [wide::sqrt(l1sq), wide::sqrt(l2sq)];
    let (probes_log2, lod, step) = assemble(&axes, major, fs, aniso, flags);
    Assembly { axes: wide::join(&axes[0], &axes[1]), probes_log2, lod, step }
}

/// One stage's inputs and outputs, as [`trace`] tells a [`Sink`] (`hdl-tests/INTERFACE.md`
/// names the same fields); `flags` is what the stage alone raised (each flag has one stage
/// that raises it, so that is what it added). The fields are the
/// stage function's arguments and results, named as there.
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stage<F: Num> {
    /// Step 1, `frame`: n_I's and h's mantissas.
    Frame { n: [F; 3], h: [F; 3], frame: Frame<F>, flags: Flags },
    /// Step 2, `perturbed_normal`.
    Normal { n: [F; 3], frame: Frame<F>, b: Block<F, 2>, n_mod: Block<F, 3> },
    /// Step 3, `reflect`: v's mantissas.
    Reflect { v: [F; 3], n: Block<F, 3>, reflection: Reflection<F>, flags: Flags },
    /// Step 4, `derivative`: dv's exponent relative to v's, dn's to n_I's.
    Derivative { v: [F; 3], dv: Block<F, 3>, n: Block<F, 3>, dn: Block<F, 3>, nn: F, vn: F, dr: Block<F, 3> },
    /// Step 7, `bump_derivative` of a frame vector w.
    BumpDerivative { v: [F; 3], n: Block<F, 3>, w: [F; 3], vn: F, dr: Block<F, 3> },
    /// `rotate` (the centre ray).
    Rotate { a: [[F; 3]; 3], x: Block<F, 3>, y: Block<F, 3> },
    /// Step 5, `select_face`.
    Face { ray: Block<F, 3>, sample: FaceSample<F>, flags: Flags },
    /// `project` (without rotation).
    Project { face: Face, uv: [F; 2], x: Block<F, 3>, y: Block<F, 2> },
    /// `jacobian` (with rotation).
    Jacobian { face: Face, uv: [F; 2], a: [[F; 3]; 3], p: [[F; 3]; 2] },
    /// `transform` (with rotation).
    Transform { p: [[F; 3]; 2], x: Block<F, 3>, y: Block<F, 2> },
    /// Steps 6-7, `factor`; `bump` is none without the bump columns.
    Factor { inv: F, inv_e: F::Exp, d: [Block<F, 2>; 2], rho: Real<F>, bump: Option<BumpColumns<F>>, f: Block<F, 8> },
    /// Steps 6-9, `eigen`.
    Eigen { f: Block<F, 8>, eigen: Eigen<F>, flags: Flags },
    /// Steps 9-10, `assembly`: fs and aniso as clamped.
    Assembly { l1sq: Real<F>, l2sq: Real<F>, major: [F; 2], fs: u32, aniso: u32, out: Assembly<F>, flags: Flags },
}

/// [`StageKind`] from one list of `Variant = "name"`, in pipeline order: the enum (each
/// variant names the [`Stage`] variant of the same identifier), [`StageKind::ALL`] in that
/// order, [`StageKind::name`], `FromStr` (and `Display`, serde) by that name, and
/// [`Stage::kind`]. A new stage is one line of the list (and its [`Stage`] variant).
macro_rules! stage_kinds {
    ($($kind:ident = $name:literal,)+) => {
        /// The stages, in the order [`trace`] reaches them: the vocabulary of stage names
        /// (`hdl-tests/INTERFACE.md`, the files of `footprint vectors`, the RTL's modules).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum StageKind {
            $(#[doc = concat!("[`Stage::", stringify!($kind), "`].")] $kind,)+
        }

        impl StageKind {
            /// Every stage, in pipeline order.
            pub const ALL: [StageKind; [$($name),+].len()] = [$(StageKind::$kind),+];

            /// The stage's name.
            pub const fn name(self) -> &'static str {
                match self {
                    $(StageKind::$kind => $name,)+
                }
            }
        }

        spelled!(StageKind);

        /// Reads a stage's [`name`](StageKind::name).
        impl core::str::FromStr for StageKind {
            type Err = UnknownName;

            fn from_str(s: &str) -> Result<StageKind, UnknownName> {
                lookup(s, &StageKind::ALL, StageKind::name)
                    .ok_or(UnknownName { what: "stage", expected: stage_kinds!(@or [] $($name),+) })
            }
        }

        impl<F: Num> Stage<F> {
            /// Which stage this is.
            pub const fn kind(&self) -> StageKind {
                match self {
                    $(Stage::$kind { .. } => StageKind::$kind,)+
                }
            }
        }
    };
    // The names as a list for a message: `a, b or c`.
    (@or [$($done:tt)*] $last:literal) => { concat!($($done)* $last) };
    (@or [$($done:tt)*] $a:literal, $last:literal) => { concat!($($done)* $a, " or ", $last) };
    (@or [$($done:tt)*] $a:literal, $($rest:literal),+) => { stage_kinds!(@or [$($done)* $a, ", ",] $($rest),+) };
}

stage_kinds! {
    Frame = "frame",
    Normal = "normal",
    Reflect = "reflect",
    Derivative = "derivative",
    BumpDerivative = "bump_derivative",
    Rotate = "rotate",
    Face = "face",
    Project = "project",
    Jacobian = "jacobian",
    Transform = "transform",
    Factor = "factor",
    Eigen = "eigen",
    Assembly = "assembly",
}

impl<F: Num> Stage<F> {
    /// The stage's name ([`StageKind::name`]).
    pub const fn name(&self) -> &'static str {
        self.kind().name()
    }
}

/// Where [`trace`] tells each stage's values.
pub trait Sink<F: Num> {
    /// Receives a stage (built only when the sink wants it).
    fn put(&mut self, stage: impl FnOnce() -> Stage<F>);
}

/// The sink of [`footprint`]: nothing is built or stored.
impl<F: Num> Sink<F> for () {
    #[inline(always)]
    fn put(&mut self, _: impl FnOnce() -> Stage<F>) {}
}

/// [`derivative`], told to the sink (plain functions, not closures: LLVM kept repeated
/// closures of a stage out of line).
#[inline(always)]
fn traced_derivative<F: Num, E: Effects, S: Sink<F>>(
    v: &[F; 3],
    dv: &Block<F, 3>,
    n: &Block<F, 3>,
    dn: &Block<F, 3>,
    r: &Reflection<F>,
    sink: &mut S,
) -> Block<F, 3> {
    let dr = derivative::<F, E>(v, dv, n, dn, r);
    sink.put(|| Stage::Derivative { v: *v, dv: *dv, n: *n, dn: *dn, nn: r.nn, vn: r.vn, dr });
    dr
}

/// [`bump_derivative`], told to the sink.
#[inline(always)]
fn traced_bump<F: Num, S: Sink<F>>(
    v: &[F; 3],
    n: &Block<F, 3>,
    w: &[F; 3],
    r: &Reflection<F>,
    sink: &mut S,
) -> Block<F, 3> {
    let dr = bump_derivative(v, n, w, r);
    sink.put(|| Stage::BumpDerivative { v: *v, n: *n, w: *w, vn: r.vn, dr });
    dr
}

/// [`rotate`], told to the sink.
#[inline(always)]
fn traced_rotate<F: Num, S: Sink<F>>(a: &[[F; 3]; 3], x: &Block<F, 3>, sink: &mut S) -> Block<F, 3> {
    let y = rotate(a, x);
    sink.put(|| Stage::Rotate { a: *a, x: *x, y });
    y
}

/// A world-space derivative on the face: [`transform`] by P with rotation, else
/// [`project`]; told to the sink.
#[inline(always)]
fn traced_to_face<F: Num, E: Effects, S: Sink<F>>(
    s: &FaceSample<F>,
    p: &[[F; 3]; 2],
    x: &Block<F, 3>,
    sink: &mut S,
) -> Block<F, 2> {
    if E::ROTATION {
        let y = transform(p, x);
        sink.put(|| Stage::Transform { p: *p, x: *x, y });
        y
    } else {
        let y = project(s, x);
        sink.put(|| Stage::Project { face: s.face, uv: s.uv, x: *x, y });
        y
    }
}

/// Single stages run from chosen inputs, told as [`trace`] tells them: the directed vectors
/// of `footprint vectors --boundary` put a stage exactly on a table split, a face tie or a
/// clamp, which no fragment's rounded values reach exactly. Each is the stage function and
/// the flags it raised, nothing else.
pub mod alone {
    use super::*;

    /// Step 1, [`frame`] of n_I's and h's mantissas.
    pub fn frame<F: Num>(n: &[F; 3], h: &[F; 3]) -> Stage<F> {
        let mut flags = Flags::NONE;
        let frame = super::frame(n, h, &mut flags);
        Stage::Frame { n: *n, h: *h, frame, flags }
    }

    /// [`rotate`] of a ray.
    pub fn rotate<F: Num>(a: &[[F; 3]; 3], x: &Block<F, 3>) -> Stage<F> {
        Stage::Rotate { a: *a, x: *x, y: super::rotate(a, x) }
    }

    /// Step 3, [`reflect`] of v's mantissas about n.
    pub fn reflect<F: Num>(v: &[F; 3], n: &Block<F, 3>) -> Stage<F> {
        let mut flags = Flags::NONE;
        let reflection = super::reflect(v, n, &mut flags);
        Stage::Reflect { v: *v, n: *n, reflection, flags }
    }

    /// Step 5, [`select_face`] of a ray.
    pub fn face<F: Num>(ray: &Block<F, 3>) -> Stage<F> {
        let mut flags = Flags::NONE;
        let sample = select_face(ray, &mut flags);
        Stage::Face { ray: *ray, sample, flags }
    }

    /// Steps 6-9, [`eigen`] of F.
    pub fn eigen<F: Num, E: Effects, V: Eigenvectors>(f: &Block<F, 8>) -> Stage<F> {
        let mut flags = Flags::NONE;
        let eigen = super::eigen::<F, E, V>(f, &mut flags);
        Stage::Eigen { f: *f, eigen, flags }
    }

    /// Steps 9-10, [`assembly`] of the eigenvalues, with fs and aniso clamped as [`trace`]
    /// clamps them.
    pub fn assembly<F: Num>(l1sq: &Real<F>, l2sq: &Real<F>, major: &[F; 2], fs: u32, aniso: u32) -> Stage<F> {
        let mut flags = Flags::NONE;
        let (fs, aniso) = (fs.min(30), aniso.min(16));
        let out = super::assembly(l1sq, l2sq, major, fs, aniso, &mut flags);
        Stage::Assembly { l1sq: *l1sq, l2sq: *l2sq, major: *major, fs, aniso, out, flags }
    }
}

/// The footprint of one fragment in the mixed pipeline with effect set `E` and eigenvector
/// mode `V`. A non-finite float input gives the degenerate output with `saturated`; a float
/// run that overflows has its non-finite outputs saturated and flagged.
pub fn footprint<F: Num, E: Effects, V: Eigenvectors>(frag: &Fragment<F>) -> Footprint<F> {
    trace::<F, E, V, ()>(frag, &mut ())
}

/// [`footprint`], telling `sink` every stage's inputs and outputs.
#[inline(always)]
pub fn trace<F: Num, E: Effects, V: Eigenvectors, S: Sink<F>>(frag: &Fragment<F>, sink: &mut S) -> Footprint<F> {
    let mut flags = Flags::NONE;
    let (fs, aniso) = (frag.face_size_log2.min(30), frag.max_aniso_log2.min(16));
    // Floats check their inputs only where a non-finite one can have gone: an early
    // return, a non-finite output or the frame fallback (see `rechecked`).
    let early = |flags: Flags| degenerate(fs, if inputs_finite::<F, E>(frag) { flags } else { Flags::SATURATED });
    // Each group's base vector's exponent drops out (the method is homogeneous in each
    // group); the derivatives keep theirs relative to it.
    let (v, n_i) = (frag.v, frag.n);
    if n_i.is_zero() {
        return early(flags);
    }
    let (v_e, n_e) = (v.e, n_i.e);
    let (v, n_i) = (v.m, n_i.m);
    let fr = if E::BUMP {
        let before = flags;
        let fr = frame(&n_i, &frag.h.m, &mut flags);
        sink.put(|| Stage::Frame { n: n_i, h: frag.h.m, frame: fr, flags: flags.since(before) });
        Some(fr)
    } else {
        None
    };
    // The derivatives are read after the frame: read before its roots (calls on the M4F)
    // they were spilled to the stack around them. (Where they are read moves f32's x86
    // and M4F counts by up to 25 instructions, each its own way: this place was the best
    // for both of the places tried.)
    let (dv_dx, dv_dy) = (relative(&frag.dv_dx, v_e), relative(&frag.dv_dy, v_e));
    let (dn_dx, dn_dy) = if E::CURVATURE {
        (relative(&frag.dn_dx, n_e), relative(&frag.dn_dy, n_e))
    } else {
        (Block::ZERO, Block::ZERO)
    };
    let n = match &fr {
        Some(fr) => {
            let n = perturbed_normal(&n_i, fr, &frag.b);
            sink.put(|| Stage::Normal { n: n_i, frame: *fr, b: frag.b, n_mod: n });
            n
        }
        None => Block { m: n_i, e: F::Exp::ZERO },
    };
    let before = flags;
    let r = reflect(&v, &n, &mut flags);
    sink.put(|| Stage::Reflect { v, n, reflection: r, flags: flags.since(before) });
    // v = 0 gives v_r = 0; a float's n.n may overflow first (0 times infinity is NaN).
    if r.ray.is_zero() || (!F::Exp::CARRIED && v == [F::ZERO; 3]) {
        return early(flags);
    }
    let dr = [
        traced_derivative::<F, E, S>(&v, &dv_dx, &n, &dn_dx, &r, sink),
        traced_derivative::<F, E, S>(&v, &dv_dy, &n, &dn_dy, &r, sink),
    ];
    let bump = match &fr {
        Some(fr) => Some([traced_bump(&v, &n, &fr.e1, &r, sink), traced_bump(&v, &n, &fr.e2, &r, sink)]),
        None => None,
    };
    let a = &frag.rotation;
    let ray = if E::ROTATION { traced_rotate(a, &r.ray, sink) } else { r.ray };
    let before = flags;
    let sample = select_face(&ray, &mut flags);
    sink.put(|| Stage::Face { ray, sample, flags: flags.since(before) });
    let p = if E::ROTATION {
        let p = jacobian(&sample, a);
        sink.put(|| Stage::Jacobian { face: sample.face, uv: sample.uv, a: *a, p });
        p
    } else {
        [[F::ZERO; 3]; 2]
    };
    let d =
        [traced_to_face::<F, E, S>(&sample, &p, &dr[0], sink), traced_to_face::<F, E, S>(&sample, &p, &dr[1], sink)];
    let columns = match (bump, fr) {
        (Some([b1, b2]), Some(fr)) => Some(BumpColumns {
            m_e: [traced_to_face::<F, E, S>(&sample, &p, &b1, sink), traced_to_face::<F, E, S>(&sample, &p, &b2, sink)],
            rough: frag.rough,
            n_len: fr.n_len,
        }),
        _ => None,
    };
    let f = factor(&sample, &d, &frag.pixel_radius, columns.as_ref());
    sink.put(|| Stage::Factor { inv: sample.inv, inv_e: sample.inv_e, d, rho: frag.pixel_radius, bump: columns, f });
    let before = flags;
    let eig = eigen::<F, E, V>(&f, &mut flags);
    sink.put(|| Stage::Eigen { f, eigen: eig, flags: flags.since(before) });
    let before = flags;
    let out = assembly(&eig.lambda1_sq, &eig.lambda2_sq, &eig.major, fs, aniso, &mut flags);
    sink.put(|| Stage::Assembly {
        l1sq: eig.lambda1_sq,
        l2sq: eig.lambda2_sq,
        major: eig.major,
        fs,
        aniso,
        out,
        flags: flags.since(before),
    });
    let mut fp = Footprint {
        face: sample.face,
        uv: sample.uv,
        k: eig.k,
        axes: out.axes,
        major: eig.major,
        probes: 1 << out.probes_log2,
        probes_log2: out.probes_log2,
        lod: out.lod,
        step: out.step,
        flags,
    };
    if !F::Exp::CARRIED && (!outputs_finite(&fp) || fp.flags.contains(Flags::FRAME_FALLBACK)) {
        rechecked::<F, E>(&mut fp, frag, fs);
    }
    fp
}

/// Floats: the footprint of a fragment with a non-finite input is the degenerate one with
/// `saturated`. Such an input reaches an output as infinity or NaN, except in h, where the
/// frame test fails for it and raises `frame_fallback` (every input the effect set reads
/// feeds the outputs through arithmetic; `tests/non_finite.rs` replaces each in turn); so
/// [`trace`] checks the inputs, here, only when an output is not finite or the frame fell
/// back. A finite run's non-finite outputs are an overflow, saturated.
#[cold]
fn rechecked<F: Num, E: Effects>(fp: &mut Footprint<F>, frag: &Fragment<F>, fs: u32) {
    if !inputs_finite::<F, E>(frag) {
        *fp = degenerate(fs, Flags::SATURATED);
    } else if !outputs_finite(fp) {
        saturate_overflow(fp);
    }
}

/// Whether every float output is finite, from the six the others follow from: uv, K and
/// lambda1. With K finite, F's entries are (a and c bound their squares), so d = c - a is
/// (|d| <= max(a, c)), the minors are finite or infinite and det K, a sum of their squares,
/// is never NaN; q = |(d, 2b)| is finite or +inf, and so is lambda1^2 = (a + c + q)/2 >= q/2,
/// never NaN. With lambda1 finite too, q is, so r1 is (a table entry, or the unit vector of
/// a finite nonzero pair); lambda2^2 lies in [0, lambda1^2], the step `(lambda1 / N) r1` is finite and lod's
/// argument lies in [0, lambda1]. (`tests/whole_range.rs` drives finite inputs over the
/// whole f64 range and finds no NaN among the outputs.)
#[inline(always)]
fn outputs_finite<F: Num>(fp: &Footprint<F>) -> bool {
    let ([u, v], [a, b, c]) = (fp.uv, fp.k.m);
    finite(&[u, v, a, b, c, fp.axes.m[0]])
}

/// Floats: an overflow shows as an infinite or NaN output; each becomes the largest finite
/// value of its sign (NaN: 0) with `saturated`, a non-finite or zero r1 the isotropic
/// (0, 1).
#[inline(always)]
fn saturate_overflow<F: Num>(fp: &mut Footprint<F>) {
    let [r1, r2] = fp.major;
    fp.flags.insert(Flags::SATURATED);
    let fix = |x: &mut F| {
        if !x.is_finite() {
            *x = match (*x).partial_cmp(&F::ZERO) {
                None => F::ZERO,
                Some(order) => F::saturated(order.is_lt()),
            };
        }
    };
    fp.uv.iter_mut().chain(&mut fp.k.m).chain(&mut fp.axes.m).chain(&mut fp.step).for_each(fix);
    fix(&mut fp.lod);
    if !(r1.is_finite() && r2.is_finite()) || (r1 == F::ZERO && r2 == F::ZERO) {
        fp.major = [F::ZERO, F::int(1, m_frac::<F>())];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// xorshift64: the tests' numbers.
    fn next(r: &mut u64) -> u64 {
        *r ^= *r << 13;
        *r ^= *r >> 7;
        *r ^= *r << 17;
        *r
    }

    /// The unrolled table search counts the splits the test passes, as a linear scan does,
    /// for pairs of every sign and size (fixed and float; the tables of 10, 16, 32 and 64
    /// entries, the smallest, 2 and 3, and an odd 33), and for pairs on and beside each
    /// split of the 10-entry table.
    macro_rules! table_search_counts_the_passing_splits {
        ($name:ident, $t:ty, $make:expr, $nudge:expr) => {
            #[test]
            fn $name() {
                fn check<const T: usize>(d: $t, b2: $t) {
                    let consts = <$t as Num>::table::<T>();
                    let (ad, ab) = (<$t as Num>::narrow(magnitude(d)), <$t as Num>::narrow(magnitude(b2)));
                    let linear = (0..T - 1)
                        .take_while(|&k| {
                            <$t as Num>::mul(ab, consts.split_cos[k]) > <$t as Num>::mul(ad, consts.split_sin[k])
                        })
                        .count();
                    assert_eq!(table_entry::<$t, T>(d, b2), linear, "{d:?} {b2:?}");
                }
                let make: fn(u64) -> $t = $make;
                let mut r = 0x9e37_79b9_7f4a_7c15u64;
                for _ in 0..20_000 {
                    let (d, b2) = (make(next(&mut r)), make(next(&mut r)));
                    check::<2>(d, b2);
                    check::<3>(d, b2);
                    check::<10>(d, b2);
                    check::<16>(d, b2);
                    check::<32>(d, b2);
                    check::<33>(d, b2);
                    check::<64>(d, b2);
                }
                // Pairs on each split of the 10-entry table and a step either side.
                let consts = <$t as Num>::table::<10>();
                for k in 0..9 {
                    let (sin, cos) = (consts.split_sin[k], consts.split_cos[k]);
                    for step in [-1i8, 0, 1] {
                        let nudge: fn($t, i8) -> $t = $nudge;
                        check::<10>(sin, nudge(cos, step));
                        check::<10>(nudge(sin, step), cos);
                    }
                }
            }
        };
    }
    // Normalised pairs (the larger magnitude in [1/2, 1) @M, the other anything below it);
    // a split's constants nudged by `step` units of the last place.
    table_search_counts_the_passing_splits!(table_search_fx32, i32, |x| (x as i32) >> (x % 8 + 1), |x, step| x
        + i32::from(step));
    table_search_counts_the_passing_splits!(table_search_fx16, i16, |x| (x as i16) >> (x % 4 + 1), |x, step| x
        + i16::from(step));
    table_search_counts_the_passing_splits!(
        table_search_f32,
        f32,
        |x| (x as i32 as f32) / 2f32.powi(31 + (x % 8) as i32),
        |x, step| f32::from_bits(x.to_bits().wrapping_add_signed(i32::from(step)))
    );

    /// N from the leading bits and one comparison is the smallest k of the doubling loop
    /// (`2^k max(L2, 1) >= max(L1, 1)` for k <= max_aniso_log2, else max_aniso_log2 with
    /// `aniso_clamped`), on a grid of axes from 2^-6 to 2^20 texels with mantissas across
    /// [1/2, 1), in every fixed format and f32 and f64.
    macro_rules! probe_count_is_the_doubling_loop {
        ($name:ident, $t:ty) => {
            #[test]
            fn $name() {
                type F = $t;
                let one = Real::<F>::one();
                let at_least_one = |l: Real<F>| if wide::cmp_reals(&l, &one) == Ordering::Less { one } else { l };
                // m / 256 times 2^e (an exponent change in fixed point, exact in floats).
                let real = |m: i64, e: i32| Block::<F, 1>::new([F::constant(m << 54, m_frac::<F>())], 0).scaled(e);
                let major = [<F as Num>::ZERO, F::int(1, m_frac::<F>())];
                for (m1, m2) in [(128, 128), (128, 255), (255, 128), (200, 129), (129, 200), (255, 255)] {
                    for e1 in -6..20 {
                        for e2 in -6..=e1 {
                            for aniso in [0, 1, 4, 16] {
                                let axes = [real(m1, e1), real(m2, e2)];
                                let mut flags = Flags::NONE;
                                // Face size 2: L = lambda 2^(fs - 1) is lambda itself.
                                let (k, _, _) = assemble(&axes, &major, 1, aniso, &mut flags);
                                let (c1, c2) = (at_least_one(axes[0]), at_least_one(axes[1]));
                                let looped =
                                    (0..=aniso).find(|&j| wide::cmp_reals(&c2.scaled(j as i32), &c1) != Ordering::Less);
                                assert_eq!(k, looped.unwrap_or(aniso), "{m1}@{e1} {m2}@{e2} aniso {aniso}");
                                let clamped = flags.contains(Flags::ANISO_CLAMPED);
                                assert_eq!(clamped, looped.is_none(), "{m1}@{e1} {m2}@{e2} aniso {aniso}");
                            }
                        }
                    }
                }
            }
        };
    }
    probe_count_is_the_doubling_loop!(probe_count_fx64, i64);
    probe_count_is_the_doubling_loop!(probe_count_fx32, i32);
    probe_count_is_the_doubling_loop!(probe_count_fx16, i16);
    probe_count_is_the_doubling_loop!(probe_count_f64, f64);
    probe_count_is_the_doubling_loop!(probe_count_f32, f32);

    /// The frame test's shortcut: for normalised h and n whose normalised cross product has
    /// exponent k >= -7, the exact comparison passes (it is skipped there).
    macro_rules! frame_shortcut_is_a_pass {
        ($name:ident, $t:ty) => {
            #[test]
            fn $name() {
                let (m, t) = (m_frac::<$t>(), t_frac::<$t>());
                let mut r = 0x2545_f491_4f6c_dd1du64;
                let mut exact = 0;
                for i in 0..50_000u32 {
                    // Inputs normalised as `Block::new` makes them, some nearly parallel.
                    let mut v = || (next(&mut r) as $t) >> 1;
                    let n = Block::<$t, 3>::new([v(), v(), v()], 0).m;
                    let mut h = Block::<$t, 3>::new([v(), v(), v()], 0).m;
                    if i % 2 == 0 {
                        let k = (next(&mut r) % 24) as u32 + 1;
                        h = Block::<$t, 3>::new(
                            core::array::from_fn(|j| {
                                n[j].wrapping_add(((next(&mut r) as $t) >> 2) >> k.min(<$t>::BITS - 3))
                            }),
                            0,
                        )
                        .m;
                    }
                    let Some((c, k)) = <$t as Num>::normalise(cross(&h, &n), 2 * m) else { continue };
                    let cc = Wide { a: <$t as Num>::requant(dot(&c, &c), t - 2 * m), e: 2 * k };
                    let (hh, nn) = (word::<$t>(dot(&h, &h), 2 * m, m - 2), word::<$t>(dot(&n, &n), 2 * m, m - 2));
                    let bound = Wide::product(hh, m - 2, nn, m - 2, 0).scaled(-20);
                    if k >= -7 {
                        assert!(wide::cmp(&cc, &bound).is_gt(), "{h:?} {n:?}");
                    } else {
                        exact += 1;
                    }
                }
                assert!(exact > 0, "no case below the shortcut");
            }
        };
    }
    frame_shortcut_is_a_pass!(frame_shortcut_fx32, i32);
    frame_shortcut_is_a_pass!(frame_shortcut_fx16, i16);
}
