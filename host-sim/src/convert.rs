//! Conversions between plain f64 values and the core's formats, by the documented
//! normalisation (method.md 2b): in fixed point each input vector becomes a block whose
//! largest |mantissa| lies in [1/2, 1), its mantissas rounded to nearest into the format, its
//! exponent exact. Floats carry no block exponent (decision 37): each scale-free input group,
//! (v, dv/dx, dv/dy), (n_I, dn_I/dx, dn_I/dy) and h, is scaled by one exact power of two
//! that puts its largest |component| in [1/2, 1), then rounded into the format; the method is
//! homogeneous in each group, so this changes nothing but what the format can hold. So any
//! magnitude an f64 holds is accepted; what a format cannot hold saturates and raises
//! `saturated`.

use crate::fragment::{FootprintF64, FragmentF64};
use fixed::traits::Fixed;
use footprint_core::math::Block;
use footprint_core::{Exponent, F32Fast, Flags, Footprint, Fragment, Scalar};
use glam::DVec3;

/// A format the host can convert to and from f64.
pub trait HostScalar: Scalar {
    /// `x` rounded to nearest in the format, saturating (`true` when it saturated).
    fn from_f64(x: f64) -> (Self, bool);
    /// The value as f64 (exact for every format here but `F32Fast`'s and f32's rounding).
    fn to_f64(self) -> f64;
    /// Floats: log2 of the widest ratio a group's base vector (v or n_I) may lie below the
    /// group's largest component; a smaller base is held there (see [`group`]). A quarter of
    /// the format's exponent range below 1, so that the fourth powers the pipeline forms (the
    /// squares of D, whose entries grow as 1/ratio, and det K) stay inside it. Fixed point:
    /// unused (every vector has its own exponent).
    const GROUP_RANGE_LOG2: i32 = 0;
}

impl HostScalar for f64 {
    const GROUP_RANGE_LOG2: i32 = -f64::MIN_EXP / 4;
    fn from_f64(x: f64) -> (Self, bool) {
        (x, false)
    }
    fn to_f64(self) -> f64 {
        self
    }
}

impl HostScalar for f32 {
    const GROUP_RANGE_LOG2: i32 = -f32::MIN_EXP / 4;
    fn from_f64(x: f64) -> (Self, bool) {
        to_f32(x)
    }
    fn to_f64(self) -> f64 {
        self as f64
    }
}

/// `x` rounded to f32; a finite value beyond f32's range saturates to +-f32::MAX (`true`).
fn to_f32(x: f64) -> (f32, bool) {
    let v = x as f32;
    if v.is_infinite() && x.is_finite() {
        (if x < 0.0 { f32::MIN } else { f32::MAX }, true)
    } else {
        (v, false)
    }
}

impl HostScalar for F32Fast {
    const GROUP_RANGE_LOG2: i32 = -f32::MIN_EXP / 4;
    fn from_f64(x: f64) -> (Self, bool) {
        let (v, sat) = to_f32(x);
        (F32Fast(v), sat)
    }
    fn to_f64(self) -> f64 {
        self.0 as f64
    }
}

macro_rules! host_fixed {
    ($($fixed:ident: $leq:ident),*) => {$(
        impl<Frac: fixed::types::extra::$leq + Send + Sync + 'static> HostScalar for fixed::$fixed<Frac>
        where
            fixed::$fixed<Frac>: Fixed + Scalar,
        {
            fn from_f64(x: f64) -> (Self, bool) {
                if x.is_nan() {
                    return (Self::ZERO, true);
                }
                match Self::checked_from_num(x) {
                    Some(v) => (v, false),
                    None => (Self::saturating_from_num(x), true),
                }
            }
            fn to_f64(self) -> f64 {
                self.to_num::<f64>()
            }
        }
    )*};
}
host_fixed!(FixedI16: LeEqU16, FixedI32: LeEqU32, FixedI64: LeEqU64);

/// The largest |value| (0 for none).
fn largest(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// An f64 vector as a normalised block (all zero: exponent 0). Any finite input converts:
/// the exponent comes from the bits (`frexp`, subnormals included) and the rescale by
/// `scalbn` is exact, so a subnormal, a value near f64::MAX and mixed magnitudes in one
/// vector all give the block the value has; what the format cannot hold saturates.
pub fn block<S: HostScalar, const N: usize>(x: [f64; N], flags: &mut Flags) -> Block<S, N> {
    let top = largest(&x);
    if top == 0.0 || !top.is_finite() {
        return Block::from_parts(x.map(|v| S::from_f64(v).0), 0);
    }
    let exp = libm::frexp(top).1;
    let mantissa = x.map(|v| {
        let (m, sat) = S::from_f64(libm::scalbn(v, -exp));
        flags.raise_if(sat, Flags::SATURATED);
        m
    });
    Block::from_parts(mantissa, exp)
}

/// A scale-free input group (method.md section 1: scaling the whole group changes nothing),
/// its base vector (v or n_I) first: in fixed point each vector its own block ([`block`]);
/// in floats, which carry no block exponent, every vector scaled by the one power of two
/// that puts the group's largest |component| in [1/2, 1) (exact), then rounded into the
/// format. A base vector more than 2^[`HostScalar::GROUP_RANGE_LOG2`] below the group's
/// largest component (v at 1e-300 beside dv/dx at 1e300: a range beyond the float's) is
/// held at that ratio, direction kept, and flagged `saturated`, the float analogue of a
/// value too large to hold (decision 37); derivatives that small may round away, as any
/// rounding of a term too small to count.
pub fn group<S: HostScalar, const N: usize, const G: usize>(x: [[f64; N]; G], flags: &mut Flags) -> [Block<S, N>; G] {
    if <S::Exp as Exponent>::CARRIED {
        return x.map(|v| block(v, flags));
    }
    let top = largest(x.as_flattened());
    if top == 0.0 || !top.is_finite() {
        return x.map(|v| Block::plain(v.map(|c| S::from_f64(c).0)));
    }
    let exp = libm::frexp(top).1;
    let mut x = x;
    if let Some(base) = x.first_mut() {
        let base_top = largest(base);
        let floor = libm::scalbn(top, -S::GROUP_RANGE_LOG2);
        if base_top != 0.0 && base_top < floor {
            let raise = exp - S::GROUP_RANGE_LOG2 - libm::frexp(base_top).1;
            *base = base.map(|c| libm::scalbn(c, raise));
            flags.insert(Flags::SATURATED);
        }
    }
    x.map(|v| {
        Block::plain(v.map(|c| {
            let (m, sat) = S::from_f64(libm::scalbn(c, -exp));
            flags.raise_if(sat, Flags::SATURATED);
            m
        }))
    })
}

/// A block's values as f64; a value beyond f64's range becomes +-f64::MAX (the core has
/// flagged `saturated` wherever that can happen in its plain outputs).
pub fn values<S: HostScalar, const N: usize>(b: &Block<S, N>) -> [f64; N] {
    b.mantissa.map(|m| {
        let x = m.to_f64();
        if x == 0.0 {
            return 0.0;
        }
        libm::scalbn(x, b.exponent()).clamp(f64::MIN, f64::MAX)
    })
}

fn vec3(v: DVec3) -> [f64; 3] {
    v.to_array()
}

/// log2 of a power of two, or `None`.
pub fn log2_exact(x: u32) -> Option<u32> {
    x.is_power_of_two().then(|| x.trailing_zeros())
}

/// A fragment in format `S`, with the flags its conversion raised (`saturated`). Fields of
/// absent effects are zero (they reach no stage of a pipeline without that effect).
/// `face_size` and `max_aniso` must be powers of two (checked by the callers).
pub fn fragment<S: HostScalar>(f: &FragmentF64) -> (Fragment<S>, Flags) {
    let mut flags = Flags::NONE;
    let bump = f.bump;
    // Absent, the rotation is never read: zeros keep the conversion from flagging 1.0 in
    // formats without an integer bit.
    let rotation = f.rotation.map_or([[0.0; 3]; 3], |a| a.transpose().to_cols_array_2d());
    let plain = |x: f64, flags: &mut Flags| {
        let (m, sat) = S::from_f64(x);
        flags.raise_if(sat, Flags::SATURATED);
        m
    };
    let rotation = rotation.map(|row| row.map(|x| plain(x, &mut flags)));
    let [v, dv_dx, dv_dy] = group([vec3(f.v), vec3(f.dv_dx), vec3(f.dv_dy)], &mut flags);
    let [n, dn_dx, dn_dy] = group([vec3(f.n), vec3(f.dn_dx), vec3(f.dn_dy)], &mut flags);
    let [h] = group([bump.map_or([0.0; 3], |b| vec3(b.h))], &mut flags);
    let frag = Fragment {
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

/// The core's footprint in f64 face units, with the conversion's flags added.
pub fn footprint_f64<S: HostScalar>(fp: &Footprint<S>, conversion: Flags) -> FootprintF64 {
    FootprintF64 {
        face: fp.face.code(),
        uv: fp.uv.map(|x| x.to_f64()),
        k: values(&fp.k),
        axes: values(&fp.axes),
        major: fp.major.map(|x| x.to_f64()),
        probes: fp.assembly.probes,
        lod: fp.assembly.lod.to_f64(),
        flags: (fp.flags | conversion).0,
    }
}
