//! The mixed pipeline's formats on the host (decision 39): conversion from and to f64 and
//! the one dispatch from run-time choices to the monomorphised pipeline. Fixed point: each
//! input vector a block whose largest |mantissa| lies in [1/2, 1), rounded to nearest at
//! the mantissa point, its exponent exact (any finite f64 converts); floats: each
//! scale-free group scaled by one exact power of two (as [`crate::convert::group`]).

use crate::convert::log2_exact;
use crate::formats::{Format, TableMode};
use crate::fragment::{FootprintF64, FragmentF64};
use footprint_core::mixed::pipeline::p_frac;
use footprint_core::mixed::wide::m_frac;
use footprint_core::mixed::{self, Block, Num};
use footprint_core::{with_effects, EffectSet, Exponent, F32Fast, Flags};
use glam::DVec3;

/// A format of the mixed pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum MixedFormat {
    /// IEEE double.
    F64,
    /// IEEE single.
    F32,
    /// IEEE single with micromath's fast approximations.
    F32fast,
    /// 64-bit words, 62-bit mantissas, i128 sums.
    Fx64,
    /// 32-bit words, 30-bit mantissas, i64 sums: the default fixed format.
    Fx32,
    /// 16-bit words, 14-bit mantissas, i32 sums: the 16-bit format.
    Fx16,
}

impl MixedFormat {
    /// Every format, in the order of reports.
    pub const ALL: [MixedFormat; 6] = [
        MixedFormat::F64,
        MixedFormat::F32,
        MixedFormat::F32fast,
        MixedFormat::Fx64,
        MixedFormat::Fx32,
        MixedFormat::Fx16,
    ];

    /// Fraction bits of a block mantissa (floats: of the significand).
    pub fn mantissa_bits(self) -> u32 {
        match self {
            MixedFormat::F64 => 52,
            MixedFormat::F32 | MixedFormat::F32fast => 23,
            MixedFormat::Fx64 => 62,
            MixedFormat::Fx32 => 30,
            MixedFormat::Fx16 => 14,
        }
    }

    /// The unit in the last place of a block mantissa, `2^-mantissa_bits`.
    pub fn resolution(self) -> f64 {
        2f64.powi(-(self.mantissa_bits() as i32))
    }

    /// The largest lod and probe step the format holds (fixed: under 32; floats: f64::MAX).
    pub fn plain_max(self) -> f64 {
        match self {
            MixedFormat::F64 | MixedFormat::F32 | MixedFormat::F32fast => f64::MAX,
            MixedFormat::Fx64 | MixedFormat::Fx32 | MixedFormat::Fx16 => 32.0,
        }
    }

    /// Today's formats of the same word width this one succeeds (decision 39): it meets or
    /// beats each one's documented bounds.
    pub fn succeeds(self) -> &'static [Format] {
        match self {
            MixedFormat::F64 => &[Format::F64],
            MixedFormat::F32 => &[Format::F32],
            MixedFormat::F32fast => &[Format::F32fast],
            MixedFormat::Fx64 => &[Format::I32f32],
            MixedFormat::Fx32 => &[Format::I16f16, Format::I8f24],
            MixedFormat::Fx16 => &[Format::I4f12, Format::I1f15],
        }
    }

    /// The successor of one of today's formats (decision 39).
    pub fn successor(f: Format) -> MixedFormat {
        MixedFormat::ALL.into_iter().find(|m| m.succeeds().contains(&f)).unwrap_or(MixedFormat::Fx32)
    }

    /// A format by name: its own, or one of today's names for its successor (decision 39).
    pub fn parse(s: &str) -> Result<MixedFormat, String> {
        use clap::ValueEnum;
        MixedFormat::from_str(s, true).or_else(|_| Format::from_str(s, true).map(MixedFormat::successor)).map_err(
            |_| {
                let names: Vec<&str> = MixedFormat::ALL.iter().map(|f| f.name()).collect();
                format!("unknown format {s:?}: {} or one of today's names (i16f16, i4f12, ...)", names.join(", "))
            },
        )
    }

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            MixedFormat::F64 => "f64",
            MixedFormat::F32 => "f32",
            MixedFormat::F32fast => "f32fast",
            MixedFormat::Fx64 => "fx64",
            MixedFormat::Fx32 => "fx32",
            MixedFormat::Fx16 => "fx16",
        }
    }
}

/// A mixed format the host converts to and from f64.
pub trait HostNum: Num {
    /// `x` at binary point `frac`, rounded to nearest, saturating (`true` when it saturated).
    fn from_f64(x: f64, frac: i32) -> (Self, bool);
    /// The value of a word at binary point `frac`.
    fn to_f64(self, frac: i32) -> f64;
    /// Floats: see [`crate::convert::HostScalar::GROUP_RANGE_LOG2`].
    const GROUP_RANGE_LOG2: i32 = 0;
}

macro_rules! host_fixed {
    ($($t:ty),*) => {$(
        impl HostNum for $t {
            fn from_f64(x: f64, frac: i32) -> (Self, bool) {
                let scaled = libm::round(libm::scalbn(x, frac));
                if scaled.is_nan() {
                    return (0, true);
                }
                if scaled >= <$t>::MAX as f64 {
                    return (<$t>::MAX, scaled > <$t>::MAX as f64);
                }
                if scaled <= <$t>::MIN as f64 {
                    return (<$t>::MIN, scaled < <$t>::MIN as f64);
                }
                (scaled as $t, false)
            }
            fn to_f64(self, frac: i32) -> f64 {
                libm::scalbn(self as f64, -frac)
            }
        }
    )*};
}
host_fixed!(i16, i32, i64);

impl HostNum for f64 {
    const GROUP_RANGE_LOG2: i32 = -f64::MIN_EXP / 4;
    fn from_f64(x: f64, _: i32) -> (Self, bool) {
        (x, false)
    }
    fn to_f64(self, _: i32) -> f64 {
        self
    }
}

impl HostNum for f32 {
    const GROUP_RANGE_LOG2: i32 = -f32::MIN_EXP / 4;
    fn from_f64(x: f64, _: i32) -> (Self, bool) {
        let v = x as f32;
        if v.is_infinite() && x.is_finite() {
            (if x < 0.0 { f32::MIN } else { f32::MAX }, true)
        } else {
            (v, false)
        }
    }
    fn to_f64(self, _: i32) -> f64 {
        self as f64
    }
}

impl HostNum for F32Fast {
    const GROUP_RANGE_LOG2: i32 = -f32::MIN_EXP / 4;
    fn from_f64(x: f64, frac: i32) -> (Self, bool) {
        let (v, sat) = f32::from_f64(x, frac);
        (F32Fast(v), sat)
    }
    fn to_f64(self, _: i32) -> f64 {
        self.0 as f64
    }
}

/// The largest |value| (0 for none).
fn largest(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// An f64 vector as a normalised block (fixed point; any finite value converts exactly up
/// to the mantissa's rounding) or, for floats, as its values.
fn block<F: HostNum, const N: usize>(x: [f64; N], flags: &mut Flags) -> Block<F, N> {
    let top = largest(&x);
    let exp = if top == 0.0 || !top.is_finite() || !<F::Exp as Exponent>::CARRIED { 0 } else { libm::frexp(top).1 };
    let m = x.map(|v| {
        let (w, sat) = F::from_f64(libm::scalbn(v, -exp), m_frac::<F>());
        flags.raise_if(sat, Flags::SATURATED);
        w
    });
    Block::new(m, exp)
}

/// A scale-free input group, base vector first: fixed point, each vector its own block;
/// floats, the group scaled by one power of two (see [`crate::convert::group`]).
fn group<F: HostNum, const G: usize>(x: [[f64; 3]; G], flags: &mut Flags) -> [Block<F, 3>; G] {
    if <F::Exp as Exponent>::CARRIED {
        return x.map(|v| block(v, flags));
    }
    let top = largest(x.as_flattened());
    if top == 0.0 || !top.is_finite() {
        return x.map(|v| block(v, flags));
    }
    let exp = libm::frexp(top).1;
    let mut x = x;
    if let Some(base) = x.first_mut() {
        let base_top = largest(base);
        let floor = libm::scalbn(top, -F::GROUP_RANGE_LOG2);
        if base_top != 0.0 && base_top < floor {
            let raise = exp - F::GROUP_RANGE_LOG2 - libm::frexp(base_top).1;
            *base = base.map(|c| libm::scalbn(c, raise));
            flags.insert(Flags::SATURATED);
        }
    }
    x.map(|v| block(v.map(|c| libm::scalbn(c, -exp)), flags))
}

/// A block's values as f64 (beyond f64's range: +-f64::MAX).
pub fn values<F: HostNum, const N: usize>(b: &Block<F, N>) -> [f64; N] {
    b.m.map(|m| {
        let x = m.to_f64(m_frac::<F>());
        if x == 0.0 {
            return 0.0;
        }
        libm::scalbn(x, b.exponent()).clamp(f64::MIN, f64::MAX)
    })
}

fn vec3(v: DVec3) -> [f64; 3] {
    v.to_array()
}

/// A fragment in mixed format `F`, with the flags its conversion raised.
pub fn fragment<F: HostNum>(f: &FragmentF64) -> (mixed::Fragment<F>, Flags) {
    let mut flags = Flags::NONE;
    let bump = f.bump;
    let rotation = f.rotation.map_or([[0.0; 3]; 3], |a| a.transpose().to_cols_array_2d());
    let rotation = rotation.map(|row| {
        row.map(|x| {
            let (w, sat) = F::from_f64(x, m_frac::<F>());
            flags.raise_if(sat, Flags::SATURATED);
            w
        })
    });
    let [v, dv_dx, dv_dy] = group([vec3(f.v), vec3(f.dv_dx), vec3(f.dv_dy)], &mut flags);
    let [n, dn_dx, dn_dy] = group([vec3(f.n), vec3(f.dn_dx), vec3(f.dn_dy)], &mut flags);
    let [h] = group([bump.map_or([0.0; 3], |b| vec3(b.h))], &mut flags);
    let frag = mixed::Fragment {
        v,
        dv_dx,
        dv_dy,
        n,
        dn_dx,
        dn_dy,
        h,
        b: block(bump.map_or([0.0; 2], |b| b.b), &mut flags),
        rough: block(bump.map_or([0.0; 3], |b| b.rough), &mut flags),
        rotation,
        face_size_log2: log2_exact(f.face_size).unwrap_or(0),
        max_aniso_log2: log2_exact(f.max_aniso).unwrap_or(0),
        pixel_radius: block([f.pixel_radius], &mut flags),
    };
    (frag, flags)
}

/// The mixed pipeline's footprint in f64 face units, with the conversion's flags added.
pub fn footprint_f64<F: HostNum>(fp: &mixed::Footprint<F>, conversion: Flags) -> FootprintF64 {
    FootprintF64 {
        face: fp.face.code(),
        uv: fp.uv.map(|x| x.to_f64(m_frac::<F>())),
        k: values(&fp.k),
        axes: values(&fp.axes),
        major: fp.major.map(|x| x.to_f64(m_frac::<F>())),
        probes: fp.probes,
        lod: fp.lod.to_f64(p_frac::<F>()),
        flags: (fp.flags | conversion).0,
    }
}

/// Runs `$body` with `$F` bound to the word type of the run-time [`MixedFormat`] `$format`.
#[macro_export]
macro_rules! with_mixed {
    ($format:expr, $F:ident => $body:expr) => {{
        use $crate::mixed::MixedFormat;
        match $format {
            MixedFormat::F64 => {
                type $F = f64;
                $body
            }
            MixedFormat::F32 => {
                type $F = f32;
                $body
            }
            MixedFormat::F32fast => {
                type $F = $crate::footprint_core::F32Fast;
                $body
            }
            MixedFormat::Fx64 => {
                type $F = i64;
                $body
            }
            MixedFormat::Fx32 => {
                type $F = i32;
                $body
            }
            MixedFormat::Fx16 => {
                type $F = i16;
                $body
            }
        }
    }};
}

/// One fragment through the mixed pipeline of effect set `effects`.
pub fn run<F: HostNum, V: mixed::Eigenvectors>(f: &FragmentF64, effects: EffectSet) -> FootprintF64 {
    let (frag, flags) = fragment::<F>(f);
    with_effects!(effects, E => footprint_f64(&mixed::footprint::<F, E, V>(&frag), flags))
}

/// The mixed pipeline in `format` with eigenvector `mode` on one fragment.
pub fn evaluate(f: &FragmentF64, effects: EffectSet, format: MixedFormat, mode: TableMode) -> FootprintF64 {
    crate::with_mixed!(format, F => crate::with_table!(mode, V => run::<F, V>(f, effects)))
}
