//! One spelling for each vocabulary of the crate ([`EffectSet`](crate::EffectSet),
//! [`Face`](crate::Face), [`TableMode`](crate::TableMode),
//! [`StageKind`](crate::mixed::pipeline::StageKind)): each type lists its values once
//! (`ALL`) and names each once (`name`); `Display` writes that name, `FromStr` reads it back
//! (and serde, with the `serde` feature, both), so files, command lines and drivers spell a
//! value the same way.

use core::fmt;

/// A name that is not one of a vocabulary's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownName {
    /// What was being named ("effect set", "face", ...).
    pub what: &'static str,
    /// The accepted names, for the message.
    pub expected: &'static str,
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown {} (expected {})", self.what, self.expected)
    }
}

impl core::error::Error for UnknownName {}

/// The value of `all` whose name is `s`.
pub(crate) fn lookup<T: Copy>(s: &str, all: &[T], name: impl Fn(T) -> &'static str) -> Option<T> {
    all.iter().copied().find(|&v| name(v) == s)
}

/// `Display` by `name` and, with the `serde` feature, serde as that name (through `FromStr`).
macro_rules! spelled {
    ($t:ty) => {
        impl core::fmt::Display for $t {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str(self.name())
            }
        }

        #[cfg(feature = "serde")]
        impl serde::Serialize for $t {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        #[cfg(feature = "serde")]
        impl<'de> serde::Deserialize<'de> for $t {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct Visitor;
                impl serde::de::Visitor<'_> for Visitor {
                    type Value = $t;
                    fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                        f.write_str(concat!("the name of a ", stringify!($t)))
                    }
                    fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<$t, E> {
                        s.parse().map_err(E::custom)
                    }
                }
                d.deserialize_str(Visitor)
            }
        }
    };
}
pub(crate) use spelled;
