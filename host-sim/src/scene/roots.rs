//! Real roots of low-degree polynomials, for ray intersections: the quadratic (in the form
//! that does not cancel) and a bracketing root finder for degree 1 to 4 (the torus's quartic).

/// Real roots of `a t^2 + b t + c`, ascending (a = 0: the linear root).
pub(super) fn quadratic(a: f64, b: f64, c: f64) -> ([f64; 2], usize) {
    if a == 0.0 {
        return if b != 0.0 { ([-c / b, 0.0], 1) } else { ([0.0; 2], 0) };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return ([0.0; 2], 0);
    }
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    if q == 0.0 {
        return ([0.0; 2], 2);
    }
    let (r1, r2) = (q / a, c / q);
    ([r1.min(r2), r1.max(r2)], 2)
}

/// `(p(x), p'(x))` for ascending coefficients.
fn horner(c: &[f64], x: f64) -> (f64, f64) {
    c.iter().rev().fold((0.0, 0.0), |(f, df), &ci| (f * x + ci, df * x + f))
}

/// Real roots in (lo, hi] of the polynomial with ascending coefficients `c` (degree 1 to 4),
/// ascending: the roots of the derivative (found the same way) split [lo, hi] into monotonic
/// pieces, and each piece with a sign change holds one root, refined by Newton steps kept
/// inside the bracket.
pub(super) fn real_roots(c: &[f64], lo: f64, hi: f64) -> ([f64; 4], usize) {
    let mut out = ([0.0; 4], 0);
    let deg = c.len().saturating_sub(1).min(4);
    if deg == 0 {
        return out;
    }
    let mut dc = [0.0; 4];
    for (i, d) in dc.iter_mut().enumerate().take(deg) {
        *d = (i + 1) as f64 * c[i + 1];
    }
    let (crit, nc) = real_roots(&dc[..deg], lo, hi);
    let mut a = lo;
    for b in crit[..nc].iter().copied().chain(std::iter::once(hi)) {
        if let Some(r) = bracketed_root(&c[..=deg], a, b) {
            out.0[out.1] = r;
            out.1 += 1;
        }
        a = b;
    }
    out
}

/// The root in (a, b] of a polynomial monotonic there, if its sign changes.
fn bracketed_root(c: &[f64], mut a: f64, mut b: f64) -> Option<f64> {
    let fb = horner(c, b).0;
    if fb == 0.0 {
        return Some(b);
    }
    let fa = horner(c, a).0;
    if fa == 0.0 || (fa < 0.0) == (fb < 0.0) {
        return None;
    }
    let a_negative = fa < 0.0;
    let mut x = 0.5 * (a + b);
    for _ in 0..100 {
        let (f, df) = horner(c, x);
        if f == 0.0 {
            break;
        }
        if (f < 0.0) == a_negative {
            a = x;
        } else {
            b = x;
        }
        let newton = x - f / df;
        let next = if newton > a && newton < b { newton } else { 0.5 * (a + b) };
        if next == x {
            break;
        }
        x = next;
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_by_hand() {
        // (t - 1)(t - 3), its linear and empty cases.
        assert_eq!(quadratic(1.0, -4.0, 3.0), ([1.0, 3.0], 2));
        assert_eq!(quadratic(0.0, 2.0, -1.0).0[0], 0.5);
        assert_eq!(quadratic(1.0, 0.0, 1.0).1, 0);
        // (x - 1)(x - 2)(x - 3)(x - 4), ascending coefficients; (0, 2.5] holds two roots.
        let c = [24.0, -50.0, 35.0, -10.0, 1.0];
        let (r, n) = real_roots(&c, 0.0, 5.0);
        assert_eq!(n, 4);
        for (got, want) in r.iter().zip([1.0, 2.0, 3.0, 4.0]) {
            assert!((got - want).abs() < 1e-12, "{r:?}");
        }
        assert_eq!(real_roots(&c, 0.0, 2.5).1, 2);
    }
}
