//! The eigenvector table of method.md step 9, computed at compile time in integers.
//!
//! By symmetry the table holds only |alpha| in [0, 45] degrees: entry j is
//! `theta_j = j * 45 / (T - 1)` degrees, j = 0..T. The index is found without atan: j is
//! the number of k in 0..T-1 with `|2b| cos(2 g_k) > |c - a| sin(2 g_k)`, where
//! `g_k = (k + 1/2) * 45 / (T - 1)` degrees. All constants are Q62 integers (sine and
//! cosine by Taylor series in `i128`, error below 2^-60) and are rounded to nearest into
//! each format at compile time ([`crate::mixed::Num::table`], each constant as
//! [`crate::mixed::Num::constant`] gives it).

/// round(pi * 2^62).
const PI_Q62: i128 = 14_488_038_916_154_245_685;
/// 1.0 in Q62.
const ONE_Q62: i128 = 1 << 62;

/// (sin x, cos x) in Q62 for `x` in [0, pi/2] given in Q62.
const fn sin_cos_q62(x: i128) -> (i64, i64) {
    let x2 = (x * x) >> 62;
    // sin: x - x^3/3! + ...; cos: 1 - x^2/2! + ...
    let mut sin = 0i128;
    let mut cos = 0i128;
    let mut sin_term = x;
    let mut cos_term = ONE_Q62;
    let mut n = 0i128;
    while n < 24 {
        sin += sin_term;
        cos += cos_term;
        sin_term = -((sin_term * x2) >> 62) / ((2 * n + 2) * (2 * n + 3));
        cos_term = -((cos_term * x2) >> 62) / ((2 * n + 1) * (2 * n + 2));
        n += 1;
    }
    (clamp_q62(sin), clamp_q62(cos))
}

const fn clamp_q62(v: i128) -> i64 {
    if v > ONE_Q62 {
        ONE_Q62 as i64
    } else if v < -ONE_Q62 {
        -ONE_Q62 as i64
    } else {
        v as i64
    }
}

/// The angle `num * 45 / (T - 1)` degrees, in radians as Q62 (num counts half-steps when
/// `halves` is set).
const fn angle_q62(num: usize, denom: usize) -> i128 {
    PI_Q62 * num as i128 / (4 * denom as i128)
}

/// The table constants for `T` entries (T >= 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TableConstants<const T: usize> {
    /// sin(theta_j), Q62.
    pub sin: [i64; T],
    /// cos(theta_j), Q62.
    pub cos: [i64; T],
    /// sin(2 g_k), Q62, k = 0..T-1 (the last entry is unused).
    pub split_sin: [i64; T],
    /// cos(2 g_k), Q62, k = 0..T-1 (the last entry is unused).
    pub split_cos: [i64; T],
}

impl<const T: usize> TableConstants<T> {
    /// The constants, computed at compile time; a table of fewer than 2 entries does not
    /// compile.
    pub const VALUES: Self = {
        assert!(T >= 2, "the eigenvector table needs at least 2 entries");
        let mut t = TableConstants { sin: [0; T], cos: [0; T], split_sin: [0; T], split_cos: [0; T] };
        let mut j = 0;
        while j < T {
            let (s, c) = sin_cos_q62(angle_q62(j, T - 1));
            t.sin[j] = s;
            t.cos[j] = c;
            if j + 1 < T {
                // 2 g_k = (2k + 1) * 45 / (T - 1) degrees.
                let (s2, c2) = sin_cos_q62(angle_q62(2 * j + 1, T - 1));
                t.split_sin[j] = s2;
                t.split_cos[j] = c2;
            }
            j += 1;
        }
        t
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(x: i64) -> f64 {
        x as f64 / ONE_Q62 as f64
    }

    fn check<const T: usize>() {
        let t = TableConstants::<T>::VALUES;
        for j in 0..T {
            let theta = (j as f64 * 45.0 / (T - 1) as f64).to_radians();
            assert!((q(t.sin[j]) - theta.sin()).abs() < 1e-15, "sin T={T} j={j}");
            assert!((q(t.cos[j]) - theta.cos()).abs() < 1e-15, "cos T={T} j={j}");
        }
        for k in 0..T - 1 {
            let g2 = ((2 * k + 1) as f64 * 45.0 / (T - 1) as f64).to_radians();
            assert!((q(t.split_sin[k]) - g2.sin()).abs() < 1e-15);
            assert!((q(t.split_cos[k]) - g2.cos()).abs() < 1e-15);
        }
    }

    #[test]
    fn constants_match_std_trigonometry() {
        check::<2>();
        check::<10>();
        check::<16>();
        check::<32>();
        check::<64>();
    }

    #[test]
    fn endpoints_are_exact() {
        let t = TableConstants::<10>::VALUES;
        assert_eq!(t.sin[0], 0);
        assert_eq!(t.cos[0], 1 << 62);
        // sin 45 = cos 45 = round(2^62 / sqrt 2) within the series' error.
        assert!((t.sin[9] - t.cos[9]).abs() <= 4);
    }
}
