//! Conversions between plain f64 values and the core's formats (decision 39): in fixed point
//! each input vector becomes a block whose largest |mantissa| lies in [1/2, 1), its
//! mantissas rounded to nearest at the mantissa point, its exponent exact. Floats carry no
//! block exponent: each scale-free input group, (v, dv/dx, dv/dy), (n_I, dn_I/dx, dn_I/dy)
//! and h, is scaled by one exact power of two that puts its largest |component| in
//! [1/2, 1), then rounded into the format; the method is homogeneous in each group, so this
//! changes nothing but what the format can hold. So any magnitude an f64 holds is accepted;
//! what a format cannot hold saturates and raises `saturated`.

use crate::numeric::fragment::{FootprintF64, FragmentF64};
use footprint_core::mixed::pipeline::p_frac;
use footprint_core::mixed::wide::m_frac;
use footprint_core::mixed::{self, Block, Num};
use footprint_core::{Exponent, F32Fast, Flags};
use glam::DVec3;

/// A format the host converts to and from f64.
pub trait HostNum: Num {
    /// `x` at binary point `frac`, rounded to nearest, saturating (`true` when it saturated).
    fn from_f64(x: f64, frac: i32) -> (Self, bool);
    /// The value of a word at binary point `frac`.
    fn to_f64(self, frac: i32) -> f64;
    /// Floats: log2 of the widest ratio a group's base vector (v or n_I) may lie below the
    /// group's largest component; a smaller base is held there (see [`group`]). A quarter of
    /// the format's exponent range below 1, so that the fourth powers the pipeline forms (the
    /// squares of D, whose entries grow as 1/ratio, and det K) stay inside it. Fixed point:
    /// unused (every vector has its own exponent).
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
pub fn block<F: HostNum, const N: usize>(x: [f64; N], flags: &mut Flags) -> Block<F, N> {
    let top = largest(&x);
    let exp = if top == 0.0 || !top.is_finite() || !<F::Exp as Exponent>::CARRIED { 0 } else { libm::frexp(top).1 };
    let m = x.map(|v| {
        let (w, sat) = F::from_f64(libm::scalbn(v, -exp), m_frac::<F>());
        flags.raise_if(sat, Flags::SATURATED);
        w
    });
    Block::new(m, exp)
}

/// A scale-free input group, base vector first: fixed point, each vector its own block.
/// Floats: every vector scaled by the one power of two that puts the group's largest
/// |component| in [1/2, 1) (exact), then rounded into the format. A base vector more than
/// 2^[`HostNum::GROUP_RANGE_LOG2`] below the group's largest component (v at 1e-300 beside
/// dv/dx at 1e300: a range beyond the float's) is held at that ratio, direction kept, and
/// flagged `saturated`, the float analogue of a value too large to hold (decision 37);
/// derivatives that small may round away, as any rounding of a term too small to count.
pub fn group<F: HostNum, const G: usize>(x: [[f64; 3]; G], flags: &mut Flags) -> [Block<F, 3>; G] {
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

/// log2 of a power of two, or `None`.
pub fn log2_exact(x: u32) -> Option<u32> {
    x.is_power_of_two().then(|| x.trailing_zeros())
}

/// A fragment in format `F`, with the flags its conversion raised (`saturated`). Fields of
/// absent effects are zero (they reach no stage of a pipeline without that effect).
/// `face_size` and `max_aniso` must be powers of two (checked by the callers).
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

/// The footprint in f64 face units, with the conversion's flags added.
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
