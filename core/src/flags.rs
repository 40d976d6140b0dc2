//! Status flags of method.md section 2b, as a bit set.

/// A set of status flags; each result of the pipeline carries one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Flags(pub u16);

macro_rules! flag_bits {
    ($($(#[$doc:meta])* $name:ident = $bit:expr, $text:expr;)*) => {
        impl Flags {
            $($(#[$doc])* pub const $name: Flags = Flags(1 << $bit);)*
            /// Every flag with its name (method.md 2b), in bit order.
            pub const ALL: &'static [(Flags, &'static str)] = &[$((Flags::$name, $text)),*];
        }
    };
}

flag_bits! {
    /// Bit 0: an operation saturated; the outputs hold the saturated values.
    SATURATED = 0, "saturated";
    /// Bit 1: n_I = 0 or v_r = 0; the defined degenerate output is returned.
    DEGENERATE = 1, "degenerate";
    /// Bit 2: v . n_mod >= 0 (the bump turned the normal away); computed as usual.
    BACKFACING = 2, "backfacing";
    /// Bit 3: |h x n|^2 <= 2^-20 |h|^2 |n|^2; h replaced by the axis of n's smallest component.
    FRAME_FALLBACK = 3, "frame_fallback";
    /// Bit 4: the two largest |components| of the (rotated) reflected ray are equal.
    FACE_TIE = 4, "face_tie";
    /// Bit 5: c - a = 0 and b = 0 exactly; r1 = (0, 1).
    ISOTROPIC = 5, "isotropic";
    /// Bit 6: no power of two p <= max_aniso covers the footprint; N = max_aniso.
    ANISO_CLAMPED = 6, "aniso_clamped";
    /// Bit 7: lod > log2(face_size); lod = log2(face_size).
    LOD_CLAMPED = 7, "lod_clamped";
    /// Bit 8: a divisor no other guard covers was zero (should be unreachable).
    DIV_GUARD = 8, "div_guard";
}

impl Flags {
    /// No flag raised.
    pub const NONE: Flags = Flags(0);

    /// Whether every flag of `other` is raised in `self`.
    pub const fn contains(self, other: Flags) -> bool {
        self.0 & other.0 == other.0
    }

    /// The flags raised since `before` (those of `self` not in `before`).
    #[inline(always)]
    pub const fn since(self, before: Flags) -> Flags {
        Flags(self.0 & !before.0)
    }

    /// Raises the flags of `other`.
    pub fn insert(&mut self, other: Flags) {
        self.0 |= other.0;
    }

    /// Raises `flag` when `condition` holds.
    pub fn raise_if(&mut self, condition: bool, flag: Flags) {
        if condition {
            self.insert(flag);
        }
    }

    /// The names of the raised flags, in bit order.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        Flags::ALL.iter().filter(move |(f, _)| self.contains(*f)).map(|(_, n)| *n)
    }

    /// The flag called `name` (method.md 2b), if there is one.
    pub fn from_name(name: &str) -> Option<Flags> {
        Flags::ALL.iter().find(|(_, n)| *n == name).map(|(f, _)| *f)
    }
}

impl core::ops::BitOr for Flags {
    type Output = Flags;
    fn bitor(self, rhs: Flags) -> Flags {
        Flags(self.0 | rhs.0)
    }
}
