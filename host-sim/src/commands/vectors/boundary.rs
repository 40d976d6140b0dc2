//! Directed boundary vectors (`footprint vectors --boundary`): inputs exactly on each
//! decision rule's boundary and one unit of the format either side, where random fragments
//! land only by chance. The stages whose boundaries no fragment's rounded values reach
//! exactly (eigen's table splits and isotropic test, face ties, assembly's power-of-two N
//! rule, anisotropy and lod clamps and step saturation, the frame fallback's threshold) are
//! run alone ([`alone`]) from constructed inputs; the face ties are also whole fragments.
//! Every point checks that the core puts it where it is meant to lie (the rule's output
//! changes between the two sides): a construction that misses its boundary is an error,
//! not a silent vector.

use super::fields::RawWord;
use super::record::Recorded;
use super::VectorsError;
use crate::numeric::fragment::FragmentF64;
use footprint_core::mixed::pipeline::{alone, Stage};
use footprint_core::mixed::wide::{self, m_frac};
use footprint_core::mixed::{Block, Num, Real};
use footprint_core::{Effects, Exponent, Flags};
use glam::DVec3;

/// Where a point lies against its rule's threshold: one unit below it, exactly on it, one
/// unit above it (in the quantity the rule compares).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Side {
    Below,
    On,
    Above,
}

impl Side {
    /// The three, in order.
    pub(super) const ALL: [Side; 3] = [Side::Below, Side::On, Side::Above];

    /// The manifest's name.
    pub(super) const fn name(self) -> &'static str {
        match self {
            Side::Below => "below",
            Side::On => "on",
            Side::Above => "above",
        }
    }

    /// The other side (a ratio's side when its divisor moves).
    const fn opposite(self) -> Side {
        match self {
            Side::Below => Side::Above,
            Side::On => Side::On,
            Side::Above => Side::Below,
        }
    }

    /// -1, 0, +1.
    const fn units(self) -> i128 {
        match self {
            Side::Below => -1,
            Side::On => 0,
            Side::Above => 1,
        }
    }
}

/// The sides some rules lack: the frame fallback's bisection and the lod clamp's first
/// clamped axis give the adjacent inputs that straddle their thresholds (the fallback's
/// exact tie in the RTL's words is the single point [`FRAME_TIE`]); below N = 2^0 the
/// minor axis would exceed the major.
const ABSENT: &[(&str, Side)] = &[
    ("frame fallback", Side::On),
    ("assembly lod clamp first", Side::On),
    ("assembly N 2^0", Side::Below),
    ("assembly N 2^0, minor under one texel", Side::Below),
    (FACE_EXPONENT, Side::Below),
];

/// The rules that are single points, on their case alone (a zero block, an extreme
/// exponent): no input lies one unit either side of them.
const SINGLE: &[&str] = &[
    PAIR_OF_MINUS_ONE,
    H_ZERO,
    ROTATED_MINUS_ONE,
    ROTATED_ONE,
    F_ZERO,
    F_MINUS_ONE,
    RANK_ONE,
    RAY_ZERO,
    MINOR_ZERO,
    AXES_ZERO,
    ASSEMBLY_EXPONENT_HIGH,
    ASSEMBLY_EXPONENT_LOW,
    LOD_ROUNDING,
    APERTURE_ZERO,
    FRAME_TIE,
];

/// Whether `rule` has no point on `side` by construction ([`ABSENT`], [`SINGLE`]).
pub(super) fn absent(rule: &str, side: Side) -> bool {
    ABSENT.contains(&(rule, side)) || (side != Side::On && SINGLE.contains(&rule))
}

/// F = 0 (rho and the roughness zero): lambda1^2 = 0, so lambda2^2 = 0 (eq. 20 divides by it).
const F_ZERO: &str = "eigen F zero";

/// F of eight -1 mantissas (normalise's one case without a leading bit): with four columns
/// K's a and c are 4 (2^M)^2 = 2^(A-2), an accumulator whose top two bits differ.
const F_MINUS_ONE: &str = "eigen F of -1";

/// F of rank one (equal rows): every minor of F is zero, so det K and lambda2^2 are 0.
const RANK_ONE: &str = "eigen rank one";

/// A zero ray (v = 0): the face's divisor, its largest |component|, is 0.
const RAY_ZERO: &str = "face zero ray";

/// lambda2^2 = 0 (F of rank one): L2 clamped to one texel from zero.
const MINOR_ZERO: &str = "assembly minor zero";

/// lambda1^2 = lambda2^2 = 0: both axes clamped to one texel from zero.
const AXES_ZERO: &str = "assembly axes zero";

/// The lod's log2 just across a rounding of its table (the log2 table's entries rounded to
/// Q30, then floored to the format's lod point): lambda1^2 = (mantissa, exponent) with
/// lambda2^2 = 0 at fs = 20, per format. Found by a search over the interpolation (38 of the
/// 64 segments hold such points at fx32), where no random fragment lands (a window of 2^-18
/// of a segment); they tell the table's rounding from a floor.
const LOD_ROUNDING: &str = "assembly lod rounding";
const LOD_ROUNDING_POINTS: &[(&str, i128, i32)] =
    &[("fx32", 0x2159_c819, -21), ("fx16", 0x21a6, -21), ("fx16", 0x2183, -21)];

/// A whole fragment whose aperture part is zero (dv/dx = dv/dy = 0) and whose curvature
/// part is not: the derivative's sum of groups with a zero first group, whose exponent
/// (2 e_n + e_dv, a small v making e_dv large) lies far above the second's (a small dn):
/// aligned to it, the second group would lose its bits.
const APERTURE_ZERO: &str = "derivative aperture zero";

/// Eigenvalues at K's saturated exponents (what eigen gives for e_F at +-2^30): lambda1^2
/// at i32::MAX over lambda2^2 at 0 (at fs 0 without anisotropy, and at fs 10 with 2^4),
/// and both at i32::MIN.
const ASSEMBLY_EXPONENT_HIGH: &str = "assembly exponent saturation high";
const ASSEMBLY_EXPONENT_LOW: &str = "assembly exponent saturation low";

/// The frame fallback's threshold exactly tied in the RTL's words, per format: n = (0, 0,
/// 2^(M-1)), h = (x, 0, z) raw with |c|^2 2^2k / 8 = 2 |h|^2 |n|^2 2^-20 in the floored dot
/// words (no real input ties, decision 48; these words do: found by a search over x near
/// z 2^-10). Not above the threshold: the frame falls back.
const FRAME_TIE: &str = "frame threshold tie";
const FRAME_TIE_POINTS: &[(&str, i128, i128)] = &[("fx32", 524_352, 536_936_192), ("fx16", 8, 8192)];

/// A single point: the frame of h = 0 (falls back).
const H_ZERO: &str = "frame h zero";

/// K's exponent `2 e_F` at the top and bottom of i32 (saturating there).
const EXPONENT_HIGH: &str = "eigen exponent saturation high";
const EXPONENT_LOW: &str = "eigen exponent saturation low";

/// The ray's exponent `2 e_n` at the top of i32 (saturating there).
const REFLECT_EXPONENT: &str = "reflect exponent saturation";

/// The face's `-e` of a ray of exponent i32::MIN (saturating to i32::MAX); nothing lies
/// below it.
const FACE_EXPONENT: &str = "face exponent negation";

/// Single points: a rotated ray of (-1, 0, 0) product units, and of (1, 0, 0) (its only
/// leading bit at bit 0).
const ROTATED_MINUS_ONE: &str = "rotate to (-1, 0, 0)";
const ROTATED_ONE: &str = "rotate to (1, 0, 0)";

/// A single point: K one unit of c - a from isotropic, the pair's block all 0 or -1
/// (normalise's one case without a leading bit).
const PAIR_OF_MINUS_ONE: &str = "eigen pair (-1, 0)";

/// One directed stage vector: its rule (`eigen split 3`, `face tie x=y`, ...), its side and
/// the stage as the core computes it.
pub(super) struct Point<F: Num> {
    pub(super) rule: String,
    pub(super) side: Side,
    pub(super) stage: Stage<F>,
}

/// A whole fragment on a boundary, with its rule and side (one unit of v's mantissa: the
/// reflection's rounding carries it to the ray, so only the tie itself is exact there).
pub(super) struct FragmentPoint {
    pub(super) rule: String,
    pub(super) side: Side,
    pub(super) fragment: FragmentF64,
    /// The flags the fragment raises on the boundary (the face ties' `FACE_TIE`): a
    /// construction that misses them is an internal error.
    pub(super) raises: Flags,
}

fn word<F: RawWord>(raw: i128) -> Result<F, VectorsError> {
    F::from_raw(raw).ok_or_else(|| VectorsError::Internal(format!("boundary word {raw} does not fit {}", F::NAME)))
}

fn miss(rule: &str, side: Side, why: &str) -> VectorsError {
    VectorsError::Internal(format!("boundary point {rule} ({}) missed: {why}", side.name()))
}

/// Every directed stage point of the effect set `E` and table `V` in format `F`.
pub(super) fn points<F: RawWord, E: Effects, V: Recorded>() -> Result<Vec<Point<F>>, VectorsError> {
    let mut out = Vec::new();
    eigen_points::<F, E, V>(&mut out)?;
    face_points::<F>(&mut out)?;
    exponent_points::<F>(&mut out)?;
    assembly_points::<F>(&mut out)?;
    if E::BUMP {
        frame_points::<F>(&mut out)?;
    }
    if E::ROTATION {
        rotate_points::<F>(&mut out)?;
    }
    Ok(out)
}

/// A rotated ray one unit from zero: with x = (x0, x1, 0), x0 and x1 coprime, Bezout's
/// (a00, a01) give `a00 x0 + a01 x1 = -1` exactly, so y = A x is (-1, 0, 0) in raw units of
/// the product, the block whose values are all 0 or -1 (normalise's one case without a
/// leading bit, normalised to a mantissa of -1); the negated row gives (1, 0, 0).
fn rotate_points<F: RawWord>(out: &mut Vec<Point<F>>) -> Result<(), VectorsError> {
    let m = m_frac::<F>();
    let x0 = 3i128 << (m - 2);
    let x1 = x0 - 1;
    let (g, p, q) = bezout(x0, x1);
    if g != 1 {
        return Err(miss(ROTATED_MINUS_ONE, Side::On, "x0 and x1 not coprime"));
    }
    let z = F::ZERO;
    let x = Block::new([word::<F>(x0)?, word(x1)?, z], 0);
    for (rule, sign) in [(ROTATED_MINUS_ONE, -1), (ROTATED_ONE, 1)] {
        let a = [[word::<F>(sign * p)?, word(sign * q)?, z], [z; 3], [z; 3]];
        let stage = alone::rotate(&a, &x);
        if !matches!(stage, Stage::Rotate { y, .. } if (y.m[0] > F::ZERO) == (sign > 0) && y.m[1] == F::ZERO) {
            return Err(miss(rule, Side::On, "y not (+-1, 0, 0)"));
        }
        out.push(Point { rule: rule.into(), side: Side::On, stage });
    }
    Ok(())
}

/// `(g, p, q)` with `p a + q b = g = gcd(a, b)`, for `a, b > 0`.
fn bezout(a: i128, b: i128) -> (i128, i128, i128) {
    if b == 0 {
        (a, 1, 0)
    } else {
        let (g, p, q) = bezout(b, a % b);
        (g, q, p - (a / b) * q)
    }
}

/// Table splits: the pair (d, b2) = (c - a, 2b)/2 normalised lies on split k when
/// `|b2| cos 2g_k = |d| sin 2g_k` exactly; with (D, B) = (cos, sin)/gcd scaled to just under
/// one, F's rows u = (B, 1 - D) and v = (D + 1, B) give K's pair exactly (2D, 2B) (c - a =
/// (D + 1)^2 - (1 - D)^2 = 4D, b = 2B), normalised exactly to (D, B). Below and above move
/// |b2| by one unit; each in the four sign quadrants. The isotropic test: F = x I (pair 0)
/// and one unit of c either side.
fn eigen_points<F: RawWord, E: Effects, V: Recorded>(out: &mut Vec<Point<F>>) -> Result<(), VectorsError> {
    let m = m_frac::<F>();
    let top = (1i128 << m) - 2;
    let run = |u: [i128; 2], v: [i128; 2]| -> Result<Stage<F>, VectorsError> {
        let z = F::ZERO;
        let f = Block::new([word(u[0])?, word(u[1])?, z, z, word(v[0])?, word(v[1])?, z, z], 0);
        Ok(alone::eigen::<F, E, V>(&f))
    };
    let entry = |stage: &Stage<F>| match stage {
        Stage::Eigen { eigen, .. } => V::bin(eigen.pair.m[0], eigen.pair.m[1]),
        _ => None,
    };
    for (k, (sin, cos)) in V::splits::<F>().into_iter().enumerate() {
        let (s, c) = (sin.raw(), cos.raw());
        let g = gcd(s, c);
        let (b0, d0) = (s / g, c / g);
        let t = top / b0.max(d0);
        let (d, b) = (d0 * t, b0 * t);
        let rule = format!("eigen split {k}");
        for side in Side::ALL {
            for (sd, sb) in [(1, 1), (1, -1), (-1, 1), (-1, -1)] {
                let (dd, bb) = (sd * d, sb * (b + side.units()));
                let stage = run([bb, 1 - dd], [dd + 1, bb])?;
                // On and below fail split k (the count stays k), above passes it.
                let want = if side == Side::Above { k + 1 } else { k };
                if entry(&stage) != Some(want) {
                    return Err(miss(&rule, side, &format!("table entry {:?}, not {want}", entry(&stage))));
                }
                out.push(Point { rule: rule.clone(), side, stage });
            }
        }
    }
    // With four columns K can be one unit from isotropic: u = (1 + s^2, 0, 0, 0) and v =
    // (0, s, s, s^2) give c - a = -1 (2s^2 + s^4 = (1 + s^2)^2 - 1), b = 0, so the pair
    // (floor(-1/2), 0) = (-1, 0) is the one block whose values are all 0 or -1.
    if E::BUMP {
        let s = isqrt(3i128 << (m - 2));
        let z = F::ZERO;
        let f = Block::new([word(1 + s * s)?, z, z, z, z, word(s)?, word(s)?, word(s * s)?], 0);
        let stage = alone::eigen::<F, E, V>(&f);
        if !matches!(stage, Stage::Eigen { eigen, .. } if eigen.pair.m[1] == F::ZERO && eigen.pair.m[0] < F::ZERO) {
            return Err(miss(PAIR_OF_MINUS_ONE, Side::On, "pair not (-1, 0)"));
        }
        out.push(Point { rule: PAIR_OF_MINUS_ONE.into(), side: Side::On, stage });
    }
    // K's exponent 2 e_F saturates (i32) from e_F = 2^30 up and below -2^30: F = x I there.
    for (rule, on) in [(EXPONENT_HIGH, 1 << 30), (EXPONENT_LOW, -(1 << 30) - 1)] {
        for (side, e) in exponent_sides(on) {
            let x = F::int(3, m - 2);
            let f = Block::new([x, F::ZERO, F::ZERO, F::ZERO, F::ZERO, x, F::ZERO, F::ZERO], e);
            out.push(Point { rule: rule.into(), side, stage: alone::eigen::<F, E, V>(&f) });
        }
    }
    let x = 3i128 << (m - 2);
    for side in Side::ALL {
        let stage = run([x, 0], [0, x + side.units()])?;
        let isotropic = matches!(stage, Stage::Eigen { flags, .. } if flags.contains(Flags::ISOTROPIC));
        if isotropic != (side == Side::On) {
            return Err(miss("eigen isotropic", side, "isotropic flag"));
        }
        out.push(Point { rule: "eigen isotropic".into(), side, stage });
    }
    let stage = alone::eigen::<F, E, V>(&Block::ZERO);
    if !matches!(stage, Stage::Eigen { eigen, .. } if eigen.lambda1_sq.is_zero() && eigen.lambda2_sq.is_zero()) {
        return Err(miss(F_ZERO, Side::On, "eigenvalues not zero"));
    }
    out.push(Point { rule: F_ZERO.into(), side: Side::On, stage });
    let stage = run([x, 0], [x, 0])?;
    if !matches!(stage, Stage::Eigen { eigen, .. } if eigen.lambda2_sq.is_zero() && !eigen.lambda1_sq.is_zero()) {
        return Err(miss(RANK_ONE, Side::On, "lambda2^2 not zero"));
    }
    out.push(Point { rule: RANK_ONE.into(), side: Side::On, stage });
    if E::BUMP {
        let stage = alone::eigen::<F, E, V>(&Block::new([F::int(-1, m); 8], 0));
        out.push(Point { rule: F_MINUS_ONE.into(), side: Side::On, stage });
    }
    Ok(())
}

/// The exponents one unit either side of `on` (and `on`), those that fit an i32.
fn exponent_sides(on: i64) -> impl Iterator<Item = (Side, i32)> {
    Side::ALL.into_iter().filter_map(move |side| Some((side, i32::try_from(on + side.units() as i64).ok()?)))
}

/// Exponent saturation outside eigen: the reflected ray's `2 e_n` from e_n = 2^30 up, and
/// the face's `-e` of a ray at i32::MIN. (Where the two sides of an exponent operation
/// differ, `wrapping` and `saturating` part: the RTL's `<< 1` and unary minus did.)
fn exponent_points<F: RawWord>(out: &mut Vec<Point<F>>) -> Result<(), VectorsError> {
    let m = m_frac::<F>();
    let (x, z) = (F::int(3, m - 2), F::ZERO);
    for (side, e) in exponent_sides(1 << 30) {
        let stage = alone::reflect(&[x, z, F::int(-3, m - 2)], &Block::new([z, z, x], e));
        out.push(Point { rule: REFLECT_EXPONENT.into(), side, stage });
    }
    for (side, e) in exponent_sides(i32::MIN.into()) {
        let stage = alone::face(&Block::new([x, F::int(3, m - 3), z], e));
        // -(i32::MIN + 1) is i32::MAX exactly, -i32::MIN saturates to it.
        if !matches!(stage, Stage::Face { sample, .. } if sample.inv_e.get() == i32::MAX) {
            return Err(miss(FACE_EXPONENT, side, "-e not saturated to i32::MAX"));
        }
        out.push(Point { rule: FACE_EXPONENT.into(), side, stage });
    }
    Ok(())
}

/// The three axis pairs a face tie can join and the corner, as (rule, the components equal
/// to the largest).
const TIES: [(&str, [bool; 3]); 4] = [
    ("face tie x=y", [true, true, false]),
    ("face tie y=z", [false, true, true]),
    ("face tie x=z", [true, false, true]),
    ("face corner x=y=z", [true, true, true]),
];

/// Whether a tie point's ray has a tie: on the tie, and below the corner (z one unit
/// smaller leaves x = y).
pub(super) fn tied(tied: [bool; 3], side: Side) -> bool {
    side == Side::On || (side == Side::Below && tied == [true; 3])
}

/// The mantissas of a ray on a tie: the tied components 3/4, the other 3/8, the last tied
/// one moved by the side's unit; signs from the bits of `signs`.
fn tie_ray(m: i32, tied: [bool; 3], side: Side, signs: u32) -> [i128; 3] {
    let (big, small) = (3i128 << (m - 2), 3i128 << (m - 3));
    let last = tied.iter().rposition(|t| *t).unwrap_or(2);
    let mut r = [0; 3];
    for (i, c) in r.iter_mut().enumerate() {
        let base = if tied[i] { big } else { small };
        let moved = if i == last { base + side.units() } else { base };
        *c = if signs & (1 << i) != 0 { -moved } else { moved };
    }
    r
}

/// Face ties: every tie and the corner, one unit either side, in all eight sign octants;
/// `face_tie` is raised where [`tied`] says.
fn face_points<F: RawWord>(out: &mut Vec<Point<F>>) -> Result<(), VectorsError> {
    let m = m_frac::<F>();
    for (rule, tied) in TIES {
        for side in Side::ALL {
            for signs in 0..8 {
                let r = tie_ray(m, tied, side, signs);
                let ray = Block::new([word(r[0])?, word(r[1])?, word(r[2])?], 0);
                let stage = alone::face(&ray);
                let tie = matches!(stage, Stage::Face { flags, .. } if flags.contains(Flags::FACE_TIE));
                if tie != self::tied(tied, side) {
                    return Err(miss(rule, side, "face_tie flag"));
                }
                out.push(Point { rule: rule.into(), side, stage });
            }
        }
    }
    out.push(Point { rule: RAY_ZERO.into(), side: Side::On, stage: alone::face(&Block::ZERO) });
    Ok(())
}

/// The face ties as whole fragments: n along z reflects v = (x, y, -z) to a ray along
/// (x, y, z), [`tie_ray`]'s (exactly on the tie); small dyadic derivatives.
pub(super) fn face_fragments(m: i32) -> Vec<FragmentPoint> {
    let mut out = Vec::new();
    let scale = 2f64.powi(-m);
    for (rule, tie) in TIES {
        for side in Side::ALL {
            for signs in 0..8 {
                let r = tie_ray(m, tie, side, signs).map(|c| c as f64 * scale);
                let mut fragment = FragmentF64::new(DVec3::new(r[0], r[1], -r[2]), DVec3::Z);
                fragment.dv_dx = DVec3::new(1.0, 0.5, 0.0) / 64.0;
                fragment.dv_dy = DVec3::new(-0.25, 1.0, 0.0) / 64.0;
                out.push(FragmentPoint { rule: rule.into(), side, fragment, raises: Flags::FACE_TIE });
            }
        }
    }
    out
}

/// The whole fragment of [`APERTURE_ZERO`]: v of 2^-30 along (3, 2, -8)/8, n along z,
/// dv = 0, dn of 2^-30: the groups' exponents 60 apart.
pub(super) fn aperture_fragments() -> Vec<FragmentPoint> {
    let tiny = 2f64.powi(-30);
    let mut fragment = FragmentF64::new(DVec3::new(3.0, 2.0, -8.0) / 8.0 * tiny, DVec3::Z);
    fragment.dv_dx = DVec3::ZERO;
    fragment.dv_dy = DVec3::ZERO;
    fragment.dn_dx = DVec3::X * tiny;
    fragment.dn_dy = DVec3::Y * tiny;
    vec![FragmentPoint { rule: APERTURE_ZERO.into(), side: Side::On, fragment, raises: Flags::NONE }]
}

/// A normalised real (mantissa in [2^(M-1), 2^M), `value = m 2^(e - M)`) one unit of its
/// mantissa from `(r, e)`: the next one down or up, crossing a power of two.
fn step(m: i32, (r, e): (i128, i32), side: Side) -> (i128, i32) {
    let (half, one) = (1i128 << (m - 1), 1i128 << m);
    match side {
        Side::On => (r, e),
        Side::Below if r == half => (one - 1, e - 1),
        Side::Below => (r - 1, e),
        Side::Above if r + 1 == one => (half, e + 1),
        Side::Above => (r + 1, e),
    }
}

/// The eigenvalue whose floor root ([`wide::sqrt`]) is exactly the normalised real (r, e):
/// of the two exponent parities and the mantissas near `r^2`, the one that gives it.
fn square_of<F: RawWord>(m: i32, (r, e): (i128, i32)) -> Result<Real<F>, VectorsError> {
    for odd in [0, 1] {
        // sqrt takes m 2^(M + odd) at point 2M; the odd parity halves a root in [1, sqrt 2).
        let root = if odd == 1 { 2 * r } else { r };
        let guess = (root * root) >> (m + odd);
        for mantissa in guess - 2..=guess + 3 {
            if mantissa < 1i128 << (m - 1) || mantissa >= 1i128 << m {
                continue;
            }
            let sq = Block::new([word::<F>(mantissa)?], 2 * e - odd);
            let got = wide::sqrt(&sq);
            if got.v().raw() == r && got.exponent() == e {
                return Ok(sq);
            }
        }
    }
    Err(VectorsError::Internal(format!("no eigenvalue has the root ({r}, {e}) in {}", F::NAME)))
}

/// Assembly's rules (step 10), each from eigenvalues whose roots are exact: the N rule at
/// every power of two `L1 / L2 = 2^k` (k = 0..=16, max anisotropy 16; the minor axis one
/// unit smaller puts the ratio above), the anisotropy clamp `k > max_aniso` at every
/// max_aniso, the lod's zero floor at one texel, the lod clamp at `2^fs`, the step's
/// saturation at 32.
fn assembly_points<F: RawWord>(out: &mut Vec<Point<F>>) -> Result<(), VectorsError> {
    let m = m_frac::<F>();
    let (fs, up) = (10u32, [F::ZERO, F::int(1, m)]);
    let (three_quarters, half) = (3i128 << (m - 2), 1i128 << (m - 1));
    let run = |l1: (i128, i32), l2: (i128, i32), major: [F; 2], aniso: u32| -> Result<Stage<F>, VectorsError> {
        Ok(alone::assembly(&square_of::<F>(m, l1)?, &square_of::<F>(m, l2)?, &major, fs, aniso))
    };
    let out_of = |stage: &Stage<F>| match stage {
        Stage::Assembly { out, flags, .. } => (out.probes_log2, out.lod, *flags),
        _ => (0, F::ZERO, Flags::NONE),
    };
    // L = axis 2^(fs - 1): an axis 3/4 2^-7 is 3 texels.
    let minor = (three_quarters, -7);
    let mut push = |rule: String, side: Side, stage: Stage<F>| out.push(Point { rule, side, stage });
    // N = 2^k exactly and one unit either side, two ways: the minor axis moved (3 texels,
    // the major 3 2^k; the ratio rises as the minor axis falls), and the major axis moved
    // (2^k texels, an axis 1/2 2^(k + 2 - fs)) with the minor one under one texel (3/4
    // texel: clamped to one).
    let minor_moved = |k: u32, side: Side| ((three_quarters, -7 + k as i32), step(m, minor, side.opposite()));
    let major_moved =
        |k: u32, side: Side| (step(m, (half, k as i32 + 2 - fs as i32), side), (three_quarters, 1 - fs as i32));
    type Axes<'a> = &'a dyn Fn(u32, Side) -> ((i128, i32), (i128, i32));
    for (suffix, axes) in [("", &minor_moved as Axes<'_>), (", minor under one texel", &major_moved)] {
        for k in 0..=16u32 {
            let rule = format!("assembly N 2^{k}{suffix}");
            // Below 2^0 the minor axis would exceed the major (eq. 20 keeps lambda2 <= lambda1).
            for side in Side::ALL.into_iter().filter(|s| k > 0 || *s != Side::Below) {
                let (l1, l2) = axes(k, side);
                let stage = run(l1, l2, up, 16)?;
                let want = if side == Side::Above { k + 1 } else { k };
                if out_of(&stage).0 != want.min(16) {
                    return Err(miss(&rule, side, &format!("log2 N {}, not {want}", out_of(&stage).0)));
                }
                push(rule.clone(), side, stage);
            }
        }
    }
    // Zero eigenvalues: lambda2^2 alone (F of rank one; at the texel scale of fs = 10 and of
    // fs = 0, where L1 is under one texel) and both (F = 0).
    let l1 = square_of::<F>(m, (three_quarters, -7))?;
    let half_real = Block::new([F::int(1, m - 1)], 0);
    for (l1sq, fs) in [(l1, fs), (half_real, 0)] {
        push(MINOR_ZERO.into(), Side::On, alone::assembly(&l1sq, &Real::ZERO, &up, fs, 5));
    }
    push(AXES_ZERO.into(), Side::On, alone::assembly(&Real::ZERO, &Real::ZERO, &up, 5, 5));
    // K's saturated exponents as eigen leaves them: lambda1^2 at i32::MAX over lambda2^2 at
    // 0 (det and lambda1^2 both saturated), and both at i32::MIN, r1 = (0, -1).
    let down = [F::ZERO, F::int(-1, m)];
    let at = |e: i32| Block::new([F::int(1, m - 1)], e);
    push(ASSEMBLY_EXPONENT_HIGH.into(), Side::On, alone::assembly(&at(i32::MAX), &at(0), &up, 0, 0));
    // With anisotropy allowed, the probe count's exponent difference (about 2^30) decides it.
    push(ASSEMBLY_EXPONENT_HIGH.into(), Side::On, alone::assembly(&at(i32::MAX), &at(0), &up, 10, 4));
    push(ASSEMBLY_EXPONENT_LOW.into(), Side::On, alone::assembly(&at(i32::MIN), &at(i32::MIN), &down, 0, 0));
    for &(_, mantissa, e) in LOD_ROUNDING_POINTS.iter().filter(|(format, ..)| *format == F::NAME) {
        let l1sq = Block::new([word(mantissa)?], e);
        push(LOD_ROUNDING.into(), Side::On, alone::assembly(&l1sq, &Real::ZERO, &up, 20, 0));
    }
    for aniso in 0..=15u32 {
        let rule = format!("assembly aniso clamp {aniso}");
        for side in Side::ALL {
            let l2 = step(m, minor, side.opposite());
            let stage = run((three_quarters, -7 + aniso as i32), l2, up, aniso)?;
            if out_of(&stage).2.contains(Flags::ANISO_CLAMPED) != (side == Side::Above) {
                return Err(miss(&rule, side, "aniso_clamped flag"));
            }
            push(rule.clone(), side, stage);
        }
    }
    // One texel: an axis 1/2 2^(2 - fs); lod 0 at and below it, above it log2 of it (which
    // may round to 0: then the rule is not visible there, and the side is still a vector).
    let texel = (half, 2 - fs as i32);
    for side in Side::ALL {
        let l = step(m, texel, side);
        let stage = run(l, l, up, 0)?;
        if side != Side::Above && out_of(&stage).1 != F::ZERO {
            return Err(miss("assembly lod zero", side, "lod not 0"));
        }
        push("assembly lod zero".into(), side, stage);
    }
    // The lod clamp at 2^fs texels: lod fs at and below (not clamped), clamped above once the
    // lod's log2 exceeds fs: the first axis above 2^fs whose lod does, found by bisection.
    let top = (half, 2);
    let clamped = |r: i128| -> Result<bool, VectorsError> {
        Ok(out_of(&run((r, 2), (r, 2), up, 0)?).2.contains(Flags::LOD_CLAMPED))
    };
    let (mut lo, mut hi) = (half, (1i128 << m) - 1);
    if clamped(lo)? || !clamped(hi)? {
        return Err(miss("assembly lod clamp", Side::On, "no clamp between 2^fs and 2^(fs+1)"));
    }
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if clamped(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    // At 2^fs the lod is fs (not clamped), as one unit below; one unit above its log2 may
    // still round to fs. The first clamped axis and the one below it straddle the test.
    for side in Side::ALL {
        let stage = run(step(m, top, side), step(m, top, side), up, 0)?;
        if side != Side::Above && out_of(&stage).2.contains(Flags::LOD_CLAMPED) {
            return Err(miss("assembly lod clamp at 2^fs", side, "lod_clamped flag"));
        }
        push("assembly lod clamp at 2^fs".into(), side, stage);
    }
    for (side, r) in [(Side::Below, lo), (Side::Above, hi)] {
        push("assembly lod clamp first".into(), side, run((r, 2), (r, 2), up, 0)?);
    }
    // The lod clamp's exponent test `le > fs + 1` at the largest face, fs = 30 (INTERFACE.md):
    // equal axes 1/2 2^e give L = 1/2 2^le texels, le = e + 29 (on: le = 31, lod 30; above:
    // le = 32, clamped without the log2, whose integer part 32 2^P no longer fits a word).
    for (side, e) in [(Side::Below, 1), (Side::On, 2), (Side::Above, 3)] {
        let l = square_of::<F>(m, (half, e))?;
        let stage = alone::assembly(&l, &l, &up, 30, 0);
        if out_of(&stage).2.contains(Flags::LOD_CLAMPED) != (side == Side::Above) {
            return Err(miss("assembly lod clamp exponent", side, "lod_clamped flag"));
        }
        push("assembly lod clamp exponent".into(), side, stage);
    }
    // The step (lambda1 / N) r1 saturates at 32 (N = 1: equal axes), in each axis direction.
    let one = F::int(1, m);
    let minus_one = F::narrow(F::neg(F::widen(one)));
    for major in [up, [F::ZERO, minus_one], [one, F::ZERO], [minus_one, F::ZERO]] {
        for side in Side::ALL {
            let l = step(m, (half, 6), side);
            let stage = run(l, l, major, 0)?;
            // At 32 and above the step saturates (the +32 of a positive step does not fit).
            let saturated = out_of(&stage).2.contains(Flags::SATURATED);
            if side == Side::Below && saturated {
                return Err(miss("assembly step saturation", side, "saturated below 32"));
            }
            push("assembly step saturation".into(), side, stage);
        }
    }
    Ok(())
}

/// The frame fallback's threshold `|h x n|^2 <= 2^-20 |h|^2 |n|^2` (method.md 2b): h = n
/// tilted by t units across it, for n along an axis and n oblique; the adjacent tilts where
/// the fallback stops, found by bisection (no input makes the two sides equal: for n along
/// an axis that would need 2^20 - 1 to be a sum of two squares times a square).
fn frame_points<F: RawWord>(out: &mut Vec<Point<F>>) -> Result<(), VectorsError> {
    let m = m_frac::<F>();
    let q = 1i128 << (m - 3);
    for (n, across) in [([6 * q, 0, 0], [0, 1, 0]), ([6 * q, 4 * q, 2 * q], [0, 1, -2])] {
        let at = |t: i128| -> Result<(Stage<F>, bool), VectorsError> {
            let nw = [word::<F>(n[0])?, word(n[1])?, word(n[2])?];
            let hw = [word::<F>(n[0] + t * across[0])?, word(n[1] + t * across[1])?, word(n[2] + t * across[2])?];
            let stage = alone::frame(&nw, &hw);
            let fallback = matches!(stage, Stage::Frame { flags, .. } if flags.contains(Flags::FRAME_FALLBACK));
            Ok((stage, fallback))
        };
        let (mut lo, mut hi) = (0i128, q);
        if !at(lo)?.1 || at(hi)?.1 {
            return Err(miss("frame fallback", Side::On, "no threshold between parallel and q"));
        }
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if at(mid)?.1 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        out.push(Point { rule: "frame fallback".into(), side: Side::Below, stage: at(lo)?.0 });
        out.push(Point { rule: "frame fallback".into(), side: Side::Above, stage: at(hi)?.0 });
    }
    for &(_, x, z) in FRAME_TIE_POINTS.iter().filter(|(format, ..)| *format == F::NAME) {
        let n = [F::ZERO, F::ZERO, F::int(1, m - 1)];
        let stage = alone::frame(&n, &[word(x)?, F::ZERO, word(z)?]);
        if !matches!(stage, Stage::Frame { flags, .. } if flags.contains(Flags::FRAME_FALLBACK)) {
            return Err(miss(FRAME_TIE, Side::On, "no fallback"));
        }
        out.push(Point { rule: FRAME_TIE.into(), side: Side::On, stage });
    }
    // h = 0: the cross product and the bound both zero (the compare's equal case).
    let n = [F::int(3, m - 2), F::ZERO, F::ZERO];
    out.push(Point { rule: H_ZERO.into(), side: Side::On, stage: alone::frame(&n, &[F::ZERO; 3]) });
    // The fallback's axis, n's smallest |component| with ties x over y over z: the tied
    // components 3/8, the others 3/4, the last tied one moved by the side's unit (below: it
    // alone is smallest; on and above: the first tied one wins), in all eight octants; h = 0.
    // The axis is the component of e1 = unit(axis x n) that is zero.
    for (tie, tied) in TIES {
        let rule = format!("frame fallback axis {}", tie.trim_start_matches("face "));
        let first = tied.iter().position(|t| *t).unwrap_or(0);
        let last = tied.iter().rposition(|t| *t).unwrap_or(2);
        for side in Side::ALL {
            for signs in 0..8 {
                let mut n = [0i128; 3];
                for (i, c) in n.iter_mut().enumerate() {
                    let base = if tied[i] { 3i128 << (m - 3) } else { 3i128 << (m - 2) };
                    let moved = if i == last { base + side.units() } else { base };
                    *c = if signs & (1 << i) != 0 { -moved } else { moved };
                }
                let stage = alone::frame(&[word(n[0])?, word(n[1])?, word(n[2])?], &[F::ZERO; 3]);
                let want = if side == Side::Below { last } else { first };
                let axis = match &stage {
                    Stage::Frame { frame, .. } => frame.e1.iter().position(|c| *c == F::ZERO),
                    _ => None,
                };
                if axis != Some(want) {
                    return Err(miss(&rule, side, &format!("fallback axis {axis:?}, not {want}")));
                }
                out.push(Point { rule: rule.clone(), side, stage });
            }
        }
    }
    Ok(())
}

fn isqrt(n: i128) -> i128 {
    let mut r = (n as f64).sqrt() as i128;
    while r * r > n {
        r -= 1;
    }
    while (r + 1) * (r + 1) <= n {
        r += 1;
    }
    r
}

fn gcd(a: i128, b: i128) -> i128 {
    let (mut a, mut b) = (a.abs(), b.abs());
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.max(1)
}
