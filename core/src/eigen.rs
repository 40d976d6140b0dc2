//! Step 9's eigenvector modes, as types: the paper's table ([`Table`]) or exact
//! ([`Exact`]). The mixed pipeline implements both
//! ([`Eigenvectors`](crate::mixed::pipeline::Eigenvectors)); [`TableMode`] names them at run
//! time and [`with_table!`](crate::with_table) dispatches to them.

use crate::names::{lookup, spelled, UnknownName};

/// The symmetric table of method.md step 9 with `T` entries over |alpha| in [0, 45]
/// degrees ([`crate::table`]); r1 is the entry the split angles select.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Table<const T: usize>;

/// Exact eigenvectors: r1 = normalise (2b, (c - a) + q) if c >= a, else (q - (c - a), 2b).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Exact;

/// Step 9's eigenvector mode at run time: a table of one of the sizes the crate
/// instantiates, or exact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TableMode {
    /// `Table<10>`.
    Table10,
    /// `Table<16>`.
    Table16,
    /// `Table<32>`.
    Table32,
    /// `Table<64>`.
    Table64,
    /// [`Exact`].
    Exact,
}

impl TableMode {
    /// Every mode, tables by size first.
    pub const ALL: [TableMode; 5] =
        [TableMode::Table10, TableMode::Table16, TableMode::Table32, TableMode::Table64, TableMode::Exact];

    /// The name: the table size (`10`, `16`, `32`, `64`) or `exact`.
    pub const fn name(self) -> &'static str {
        match self {
            TableMode::Table10 => "10",
            TableMode::Table16 => "16",
            TableMode::Table32 => "32",
            TableMode::Table64 => "64",
            TableMode::Exact => "exact",
        }
    }

    /// The table's size, none for exact eigenvectors.
    pub const fn entries(self) -> Option<usize> {
        match self {
            TableMode::Table10 => Some(10),
            TableMode::Table16 => Some(16),
            TableMode::Table32 => Some(32),
            TableMode::Table64 => Some(64),
            TableMode::Exact => None,
        }
    }
}

spelled!(TableMode);

/// Reads a mode's [`name`](TableMode::name).
impl core::str::FromStr for TableMode {
    type Err = UnknownName;

    fn from_str(s: &str) -> Result<TableMode, UnknownName> {
        lookup(s, &TableMode::ALL, TableMode::name)
            .ok_or(UnknownName { what: "table mode", expected: "10, 16, 32, 64 or exact" })
    }
}

/// Runs `$body` with `$V` bound to the eigenvector type of the run-time [`TableMode`]
/// `$mode` (the host's dispatch; the modes are closed, so every one has its type).
#[macro_export]
macro_rules! with_table {
    ($mode:expr, $V:ident => $body:expr) => {{
        let mode: $crate::eigen::TableMode = $mode;
        match mode {
            $crate::eigen::TableMode::Table10 => {
                type $V = $crate::eigen::Table<10>;
                $body
            }
            $crate::eigen::TableMode::Table16 => {
                type $V = $crate::eigen::Table<16>;
                $body
            }
            $crate::eigen::TableMode::Table32 => {
                type $V = $crate::eigen::Table<32>;
                $body
            }
            $crate::eigen::TableMode::Table64 => {
                type $V = $crate::eigen::Table<64>;
                $body
            }
            $crate::eigen::TableMode::Exact => {
                type $V = $crate::eigen::Exact;
                $body
            }
        }
    }};
}
