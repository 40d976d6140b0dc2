//! The formats and eigenvector modes the binaries instantiate, and the one dispatch from
//! run-time choices to the monomorphised core pipeline.

use crate::numeric::convert::{self, HostNum};
use crate::numeric::fragment::{FootprintF64, FragmentF64};
use footprint_core::mixed::{self, Eigenvectors};
pub use footprint_core::TableMode;
use footprint_core::{with_effects, EffectSet};

/// A number format of the core (decision 39). The names of the formats it replaced
/// (decision 42) are aliases of their successors: `i32f32` of `fx64`, `i16f16` and `i8f24`
/// of `fx32`, `i4f12` and `i1f15` of `fx16`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum Format {
    /// IEEE double.
    F64,
    /// IEEE single, correctly rounded sqrt (libm).
    F32,
    /// IEEE single with micromath's fast sqrt, reciprocal and log2.
    F32fast,
    /// 64-bit words, 62-bit mantissas, i128 sums.
    #[value(alias = "i32f32")]
    Fx64,
    /// 32-bit words, 30-bit mantissas, i64 sums: the default fixed format.
    #[value(alias = "i16f16", alias = "i8f24")]
    Fx32,
    /// 16-bit words, 14-bit mantissas, i32 sums: the 16-bit format.
    #[value(alias = "i4f12", alias = "i1f15")]
    Fx16,
}

impl Format {
    /// Every format, in the order of reports.
    pub const ALL: [Format; 6] = [Format::F64, Format::F32, Format::F32fast, Format::Fx64, Format::Fx32, Format::Fx16];

    /// Fraction bits of a block mantissa (floats: of the significand).
    pub fn mantissa_bits(self) -> u32 {
        match self {
            Format::F64 => 52,
            Format::F32 | Format::F32fast => 23,
            Format::Fx64 => 62,
            Format::Fx32 => 30,
            Format::Fx16 => 14,
        }
    }

    /// The unit in the last place of a block mantissa, `2^-mantissa_bits`.
    pub fn resolution(self) -> f64 {
        2f64.powi(-(self.mantissa_bits() as i32))
    }

    /// The largest lod and probe step the format holds (fixed: under 32; floats: f64::MAX).
    pub fn plain_max(self) -> f64 {
        match self {
            Format::F64 | Format::F32 | Format::F32fast => f64::MAX,
            Format::Fx64 | Format::Fx32 | Format::Fx16 => 32.0,
        }
    }

    /// Whether the format is fixed point (bit-exact with the RTL and the firmware).
    pub fn is_fixed(self) -> bool {
        matches!(self, Format::Fx64 | Format::Fx32 | Format::Fx16)
    }

    /// A format by name, its own or a replaced format's (any case).
    pub fn parse(s: &str) -> Result<Format, String> {
        <Format as clap::ValueEnum>::from_str(s, true).map_err(|_| {
            let names: Vec<&str> = Format::ALL.iter().map(|f| f.name()).collect();
            format!(
                "unknown format {s:?}: {} (or a replaced name: i32f32, i16f16, i8f24, i4f12, i1f15)",
                names.join(", ")
            )
        })
    }

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Format::F64 => "f64",
            Format::F32 => "f32",
            Format::F32fast => "f32fast",
            Format::Fx64 => "fx64",
            Format::Fx32 => "fx32",
            Format::Fx16 => "fx16",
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

/// Runs `$body` with `$F` bound to the word type of the run-time [`Format`] `$format`.
#[macro_export]
macro_rules! with_format {
    ($format:expr, $F:ident => $body:expr) => {
        $crate::with_format!(@words $format, $F, $body,
            F64: f64, F32: f32, F32fast: $crate::footprint_core::F32Fast, Fx64: i64, Fx32: i32, Fx16: i16)
    };
    (@words $format:expr, $F:ident, $body:expr, $($variant:ident: $word:ty),+) => {{
        use $crate::numeric::formats::Format;
        match $format {
            $(Format::$variant => {
                type $F = $word;
                $body
            })+
        }
    }};
}

/// One fragment through the pipeline of effect set `effects` (dispatched at compile time).
pub fn run<F: HostNum, V: Eigenvectors>(f: &FragmentF64, effects: EffectSet) -> FootprintF64 {
    let (frag, flags) = convert::fragment::<F>(f);
    with_effects!(effects, E => convert::footprint_f64(&mixed::footprint::<F, E, V>(&frag), flags))
}

/// Runs the core in `format` with eigenvector `mode` and effect set `effects` on one
/// fragment, returning the footprint in f64 face units.
pub fn evaluate(f: &FragmentF64, effects: EffectSet, format: Format, mode: TableMode) -> FootprintF64 {
    crate::with_format!(format, F => footprint_core::with_table!(mode, V => run::<F, V>(f, effects)))
}
