//! The formats and eigenvector modes the binaries instantiate, and the one dispatch from
//! run-time choices to the monomorphised core pipeline.

use crate::convert::{self, HostScalar};
use crate::fragment::{FootprintF64, FragmentF64};
use footprint_core::eigen::Eigenvectors;
use footprint_core::{with_effects, EffectSet};

/// A number format of the core.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum Format {
    /// IEEE double (the generic core, not the reference).
    F64,
    /// IEEE single, correctly rounded sqrt (libm).
    F32,
    /// IEEE single with micromath's fast sqrt, reciprocal and log2.
    F32fast,
    /// Fixed point, 32 integer and 32 fraction bits.
    I32f32,
    /// Fixed point, 16 integer and 16 fraction bits (the default fixed format).
    I16f16,
    /// Fixed point, 8 integer and 24 fraction bits.
    I8f24,
    /// 16-bit fixed point, 4 integer and 12 fraction bits.
    I4f12,
    /// 16-bit fixed point, 1 integer (sign) and 15 fraction bits.
    I1f15,
}

impl Format {
    /// Every format, in the order of reports.
    pub const ALL: [Format; 8] = [
        Format::F64,
        Format::F32,
        Format::F32fast,
        Format::I32f32,
        Format::I16f16,
        Format::I8f24,
        Format::I4f12,
        Format::I1f15,
    ];

    /// Fraction bits of a block mantissa (floats: of the significand).
    pub fn mantissa_bits(self) -> u32 {
        match self {
            Format::F64 => 52,
            Format::F32 | Format::F32fast => 23,
            Format::I32f32 => 32,
            Format::I16f16 => 16,
            Format::I8f24 => 24,
            Format::I4f12 => 12,
            Format::I1f15 => 15,
        }
    }

    /// The unit in the last place of a block mantissa, `2^-mantissa_bits`.
    pub fn resolution(self) -> f64 {
        2f64.powi(-(self.mantissa_bits() as i32))
    }

    /// The largest plain value (uv, r1, lod) the format holds (floats: f64::MAX).
    pub fn plain_max(self) -> f64 {
        match self {
            Format::F64 | Format::F32 | Format::F32fast => f64::MAX,
            Format::I32f32 => 2f64.powi(31),
            Format::I16f16 => 2f64.powi(15),
            Format::I8f24 => 2f64.powi(7),
            Format::I4f12 => 2f64.powi(3),
            Format::I1f15 => 1.0,
        }
    }

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Format::F64 => "f64",
            Format::F32 => "f32",
            Format::F32fast => "f32fast",
            Format::I32f32 => "i32f32",
            Format::I16f16 => "i16f16",
            Format::I8f24 => "i8f24",
            Format::I4f12 => "i4f12",
            Format::I1f15 => "i1f15",
        }
    }
}

/// How r1 is found: a table of 10, 16, 32 or 64 entries, or exactly.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TableMode {
    /// Table of T entries.
    Table(usize),
    /// Exact eigenvectors.
    Exact,
}

impl TableMode {
    /// Every mode the binaries instantiate.
    pub const ALL: [TableMode; 5] =
        [TableMode::Table(10), TableMode::Table(16), TableMode::Table(32), TableMode::Table(64), TableMode::Exact];

    /// Parses `10`, `16`, `32`, `64` or `exact`.
    pub fn parse(s: &str) -> Result<TableMode, String> {
        match s {
            "exact" => Ok(TableMode::Exact),
            "10" | "16" | "32" | "64" => Ok(TableMode::Table(s.parse().map_err(|_| s.to_string())?)),
            _ => Err(format!("table must be 10, 16, 32, 64 or exact, not {s:?}")),
        }
    }

    /// The name on the command line.
    pub fn name(self) -> String {
        match self {
            TableMode::Table(t) => t.to_string(),
            TableMode::Exact => "exact".to_string(),
        }
    }
}

/// The effect set a fragment calls for: curvature when it has nonzero dn/dx or dn/dy, bump
/// and rotation when present.
pub fn effects_of(f: &FragmentF64) -> EffectSet {
    EffectSet {
        curvature: f.dn_dx != glam::DVec3::ZERO || f.dn_dy != glam::DVec3::ZERO,
        bump: f.bump.is_some(),
        rotation: f.rotation.is_some(),
    }
}

/// Runs `$body` with `$S` bound to the scalar type of the run-time [`Format`] `$format`.
#[macro_export]
macro_rules! with_format {
    ($format:expr, $S:ident => $body:expr) => {{
        use $crate::formats::Format;
        match $format {
            Format::F64 => {
                type $S = f64;
                $body
            }
            Format::F32 => {
                type $S = f32;
                $body
            }
            Format::F32fast => {
                type $S = $crate::footprint_core::F32Fast;
                $body
            }
            Format::I32f32 => {
                type $S = $crate::fixed::types::I32F32;
                $body
            }
            Format::I16f16 => {
                type $S = $crate::fixed::types::I16F16;
                $body
            }
            Format::I8f24 => {
                type $S = $crate::fixed::types::I8F24;
                $body
            }
            Format::I4f12 => {
                type $S = $crate::fixed::types::I4F12;
                $body
            }
            Format::I1f15 => {
                type $S = $crate::fixed::types::I1F15;
                $body
            }
        }
    }};
}

/// Runs `$body` with `$V` bound to the eigenvector mode of the run-time [`TableMode`] `$mode`
/// (a table size other than 16, 32, 64 means the default 10).
#[macro_export]
macro_rules! with_table {
    ($mode:expr, $V:ident => $body:expr) => {{
        use $crate::formats::TableMode;
        match $mode {
            TableMode::Table(16) => {
                type $V = $crate::footprint_core::Table<16>;
                $body
            }
            TableMode::Table(32) => {
                type $V = $crate::footprint_core::Table<32>;
                $body
            }
            TableMode::Table(64) => {
                type $V = $crate::footprint_core::Table<64>;
                $body
            }
            TableMode::Exact => {
                type $V = $crate::footprint_core::Exact;
                $body
            }
            TableMode::Table(_) => {
                type $V = $crate::footprint_core::Table<10>;
                $body
            }
        }
    }};
}

/// Runs the core in `format` with eigenvector `mode` and effect set `effects` on one
/// fragment, returning the footprint in f64 face units.
pub fn evaluate(f: &FragmentF64, effects: EffectSet, format: Format, mode: TableMode) -> FootprintF64 {
    crate::with_format!(format, S => crate::with_table!(mode, V => run::<S, V>(f, effects)))
}

/// One fragment through the pipeline of effect set `effects` (dispatched at compile time).
pub fn run<S: HostScalar, V: Eigenvectors>(f: &FragmentF64, effects: EffectSet) -> FootprintF64 {
    let (frag, flags) = convert::fragment::<S>(f);
    with_effects!(effects, E => convert::footprint_f64(&footprint_core::footprint::<S, E, V>(&frag), flags))
}
