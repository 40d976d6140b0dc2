//! Step 9's eigenvector modes, as types: the paper's table ([`Table`]) or exact
//! ([`Exact`]). The mixed pipeline implements both
//! ([`Eigenvectors`](crate::mixed::pipeline::Eigenvectors)).

/// The symmetric table of method.md step 9 with `T` entries over |alpha| in [0, 45]
/// degrees ([`crate::table`]); r1 is the entry the split angles select.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Table<const T: usize>;

/// Exact eigenvectors: r1 = normalise (2b, (c - a) + q) if c >= a, else (q - (c - a), 2b).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Exact;
