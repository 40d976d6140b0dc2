//! Cube faces and their coordinate table (method.md section 1, OpenGL/Vulkan convention).

use crate::names::{lookup, spelled, UnknownName};

/// A cube face; the discriminant is the face code of method.md section 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Face {
    /// +x, code 0.
    PosX = 0,
    /// -x, code 1.
    NegX = 1,
    /// +y, code 2.
    PosY = 2,
    /// -y, code 3.
    NegY = 3,
    /// +z, code 4.
    PosZ = 4,
    /// -z, code 5.
    NegZ = 5,
}

/// How a face reads its coordinates: `sc = s_axis * r[s_axis]`, likewise t, `ma = r[major]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FaceAxes {
    /// Index of the major axis m.
    pub major: usize,
    /// Index i of the component giving sc.
    pub s_axis: usize,
    /// Sign s_i of sc.
    pub s_sign: i8,
    /// Index j of the component giving tc.
    pub t_axis: usize,
    /// Sign s_j of tc.
    pub t_sign: i8,
}

/// The rows of method.md section 1's face table, in code order.
const FACE_TABLE: [FaceAxes; 6] = {
    const fn row(major: usize, s_axis: usize, s_sign: i8, t_axis: usize, t_sign: i8) -> FaceAxes {
        FaceAxes { major, s_axis, s_sign, t_axis, t_sign }
    }
    [
        row(0, 2, -1, 1, -1),
        row(0, 2, 1, 1, -1),
        row(1, 0, 1, 2, 1),
        row(1, 0, 1, 2, -1),
        row(2, 0, 1, 1, -1),
        row(2, 0, -1, 1, -1),
    ]
};

impl Face {
    /// All faces in code order.
    pub const ALL: [Face; 6] = [Face::PosX, Face::NegX, Face::PosY, Face::NegY, Face::PosZ, Face::NegZ];

    /// The face code 0..6.
    pub const fn code(self) -> u8 {
        self as u8
    }

    /// The face with code `code`, if any.
    pub const fn from_code(code: u8) -> Option<Face> {
        match code {
            0 => Some(Face::PosX),
            1 => Some(Face::NegX),
            2 => Some(Face::PosY),
            3 => Some(Face::NegY),
            4 => Some(Face::PosZ),
            5 => Some(Face::NegZ),
            _ => None,
        }
    }

    /// The face of major axis `axis` (0 x, 1 y, 2 z) whose component is negative or not.
    pub const fn from_major(axis: usize, negative: bool) -> Face {
        match (axis, negative) {
            (0, false) => Face::PosX,
            (0, true) => Face::NegX,
            (1, false) => Face::PosY,
            (1, true) => Face::NegY,
            (2, false) => Face::PosZ,
            _ => Face::NegZ,
        }
    }

    /// The name used in files and on the command line ("+x" ...).
    pub const fn name(self) -> &'static str {
        match self {
            Face::PosX => "+x",
            Face::NegX => "-x",
            Face::PosY => "+y",
            Face::NegY => "-y",
            Face::PosZ => "+z",
            Face::NegZ => "-z",
        }
    }

    /// The face table row of method.md section 1 (one load from a table, in code order).
    #[inline(always)]
    pub const fn axes(self) -> FaceAxes {
        FACE_TABLE[self as usize]
    }

    /// Whether the major component is negative on this face.
    pub const fn is_negative(self) -> bool {
        matches!(self, Face::NegX | Face::NegY | Face::NegZ)
    }
}

spelled!(Face);

/// Reads a face's [`name`](Face::name).
impl core::str::FromStr for Face {
    type Err = UnknownName;

    fn from_str(s: &str) -> Result<Face, UnknownName> {
        lookup(s, &Face::ALL, Face::name).ok_or(UnknownName { what: "face", expected: "+x, -x, +y, -y, +z or -z" })
    }
}
