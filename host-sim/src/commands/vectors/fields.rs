//! The field table: what one vector of a stage holds, field by field (name, port, direction,
//! kind, width, binary point), built as [`record`](super::record) reads each stage's values.
//! Everything written about a stage's fields comes from it: the `.hex` lines, the manifest's
//! field lists, the Verilog headers and benches ([`bench`](super::bench)).

use crate::numeric::convert::HostNum;
use footprint_core::mixed::Block;
use footprint_core::{Face, Flags};
use serde_json::{json, Value};

/// Width of every exponent field (the core's `i32`).
pub(super) const EXP_BITS: u32 = 32;
/// Width of the flags field (core/src/flags.rs).
pub(super) const FLAG_BITS: u32 = 9;

/// A fixed format of the mixed pipeline as raw words.
pub trait RawWord: HostNum {
    /// The raw two's-complement word.
    fn raw(self) -> i128;
    /// The word of a raw value, if it fits.
    fn from_raw(raw: i128) -> Option<Self>;
}

macro_rules! raw_word {
    ($($t:ty),*) => {$(
        impl RawWord for $t {
            fn raw(self) -> i128 {
                self as i128
            }
            fn from_raw(raw: i128) -> Option<Self> {
                <$t>::try_from(raw).ok()
            }
        }
    )*};
}
raw_word!(i16, i32, i64);

/// What a field holds; signedness and rules follow from it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kind {
    /// A block mantissa @M (raw word).
    Mantissa,
    /// A block exponent (i32).
    Exponent,
    /// A word of a fixed binary point (raw word).
    Word,
    /// The 9 status flags.
    Flags,
    /// A face code.
    Face,
    /// A small unsigned integer.
    Count,
}

impl Kind {
    /// The kind's name in the Verilog headers.
    pub(super) fn name(self) -> &'static str {
        match self {
            Kind::Mantissa => "mantissa",
            Kind::Exponent => "exponent",
            Kind::Word => "word",
            Kind::Flags => "flags",
            Kind::Face => "face code",
            Kind::Count => "unsigned",
        }
    }
}

/// The binary point of a mantissa or word, named as hdl-tests/INTERFACE.md names it, the same
/// in every format: `M + k` (the mantissa point M = WB - 2) or `P + k` (the plain-output
/// point P = WB - 6).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Point {
    /// M + k.
    M(i32),
    /// P + k.
    P(i32),
}

/// The mantissa point.
pub(super) const M: Point = Point::M(0);
/// The plain-output point.
pub(super) const P: Point = Point::P(0);

impl core::ops::Sub<i32> for Point {
    type Output = Point;
    fn sub(self, k: i32) -> Point {
        match self {
            Point::M(j) => Point::M(j - k),
            Point::P(j) => Point::P(j - k),
        }
    }
}

impl Point {
    /// The point's fraction bits in a format of mantissa point `m` and plain point `p`.
    pub(super) fn frac(self, m: i32, p: i32) -> i32 {
        match self {
            Point::M(k) => m + k,
            Point::P(k) => p + k,
        }
    }

    /// `M`, `M-1`, `P`.
    pub(super) fn label(self) -> String {
        let (base, k) = match self {
            Point::M(k) => ("M", k),
            Point::P(k) => ("P", k),
        };
        if k == 0 {
            base.into()
        } else {
            format!("{base}{k:+}")
        }
    }
}

/// One field of a vector: its name in the manifest, the module port it is a component of
/// (hdl-tests/INTERFACE.md), and `point`, the binary point of a mantissa or word.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct Field {
    pub(super) name: String,
    pub(super) port: String,
    pub(super) input: bool,
    pub(super) kind: Kind,
    pub(super) width: u32,
    pub(super) point: Option<Point>,
}

impl Field {
    /// The field's manifest entry, points resolved in a format of mantissa point `m` and
    /// plain point `p`.
    pub(super) fn manifest(&self, m: i32, p: i32) -> Value {
        let (signed, rounding, overflow) = match self.kind {
            Kind::Mantissa | Kind::Word if self.input => (true, "as given", "none"),
            Kind::Mantissa => (
                true,
                "block-normalised (largest |m| in [1/2, 1)): exact products and sums, floor at each \
                 normalisation and alignment; quotients truncate, roots floor (decision 39)",
                "none",
            ),
            Kind::Word => (true, "floor at the site's point, exact where its range allows (decision 39)", "none"),
            Kind::Exponent => (true, "exact", "i32 saturating add"),
            Kind::Flags => (false, "bit set, core/src/flags.rs order", "none"),
            Kind::Face | Kind::Count => (false, "exact", "none"),
        };
        json!({
            "name": self.name,
            "direction": if self.input { "input" } else { "output" },
            "signed": signed,
            "width": self.width,
            "frac_bits": self.point.map(|x| x.frac(m, p)),
            "rounding": rounding,
            "overflow": overflow,
            "port": self.port,
        })
    }

    /// Whether the field is a raw word of the format (`WB` bits in every format).
    pub(super) fn is_word(&self) -> bool {
        matches!(self.kind, Kind::Mantissa | Kind::Word)
    }

    /// The field's width as a Verilog expression: `WB` for a word, else its bits.
    pub(super) fn width_expr(&self) -> String {
        if self.is_word() {
            "WB".into()
        } else {
            self.width.to_string()
        }
    }
}

/// One vector being built: its fields and values in order.
#[derive(Default)]
pub(super) struct Vector {
    pub(super) fields: Vec<Field>,
    pub(super) values: Vec<i128>,
    pub(super) flags: Option<Flags>,
    pub(super) face: Option<Face>,
}

impl Vector {
    /// A field of `shape` (kind, width, point) and its value.
    fn push(&mut self, name: String, port: &str, input: bool, shape: (Kind, u32, Option<Point>), value: i128) {
        let (kind, width, point) = shape;
        self.fields.push(Field { name, port: port.to_string(), input, kind, width, point });
        self.values.push(value);
    }
    /// A block: `name.m0 ..` (port `name_m`) and `name.e` (port `name_e`).
    pub(super) fn block<F: RawWord, const N: usize>(&mut self, name: &str, input: bool, b: &Block<F, N>) -> &mut Self {
        self.mantissas(name, input, &b.m);
        self.push(
            format!("{name}.e"),
            &format!("{name}_e"),
            input,
            (Kind::Exponent, EXP_BITS, None),
            b.exponent() as i128,
        );
        self
    }
    /// A block's mantissas (`name.m` for one, else `name.m0 ..`; port `name_m`), alone where
    /// a stage reads only them.
    pub(super) fn mantissas<F: RawWord>(&mut self, name: &str, input: bool, m: &[F]) -> &mut Self {
        let port = format!("{name}_m");
        for (i, x) in m.iter().enumerate() {
            let field = if m.len() == 1 { format!("{name}.m") } else { format!("{name}.m{i}") };
            self.push(field, &port, input, (Kind::Mantissa, F::BITS as u32, Some(M)), x.raw());
        }
        self
    }
    pub(super) fn word<F: RawWord>(&mut self, name: &str, input: bool, x: F, point: Point) -> &mut Self {
        self.push(name.to_string(), name, input, (Kind::Word, F::BITS as u32, Some(point)), x.raw());
        self
    }
    /// Plain words `name.0 ..` at one point (port `name`).
    pub(super) fn words<F: RawWord>(&mut self, name: &str, input: bool, xs: &[F], point: Point) -> &mut Self {
        for (i, x) in xs.iter().enumerate() {
            self.push(format!("{name}.{i}"), name, input, (Kind::Word, F::BITS as u32, Some(point)), x.raw());
        }
        self
    }
    pub(super) fn exponent(&mut self, name: &str, input: bool, e: i32) -> &mut Self {
        self.push(name.to_string(), name, input, (Kind::Exponent, EXP_BITS, None), e as i128);
        self
    }
    pub(super) fn count(&mut self, name: &str, input: bool, width: u32, x: u32) -> &mut Self {
        self.push(name.to_string(), name, input, (Kind::Count, width, None), x as i128);
        self
    }
    pub(super) fn face(&mut self, name: &str, input: bool, face: Face) -> &mut Self {
        if !input {
            self.face = Some(face);
        }
        self.push(name.to_string(), name, input, (Kind::Face, 3, None), face.code() as i128);
        self
    }
    pub(super) fn flags(&mut self, f: Flags) -> &mut Self {
        self.flags = Some(f);
        self.push("flags".to_string(), "flags", false, (Kind::Flags, FLAG_BITS, None), f.0 as i128);
        self
    }
    pub(super) fn line(&self) -> String {
        let words: Vec<String> = self
            .fields
            .iter()
            .zip(&self.values)
            .map(|(f, v)| format!("{:0w$x}", v & ((1i128 << f.width) - 1), w = f.width.div_ceil(4) as usize))
            .collect();
        words.join(" ")
    }
}
