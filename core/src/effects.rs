//! Effect sets (method.md 2b): which stages a pipeline contains, fixed at compile time.

use crate::names::{spelled, UnknownName};

/// The effects a pipeline contains (method.md 2b), fixed at compile time: a pipeline whose
/// `BUMP` is false contains no bump code. Aperture is always on.
pub trait Effects: Copy + Default + Send + Sync + 'static {
    /// dn/dx, dn/dy contribute (contribution 2).
    const CURVATURE: bool;
    /// The bump map: perturbed normal and K3.
    const BUMP: bool;
    /// The cube is rotated against the frame (v_r' = A v_r).
    const ROTATION: bool;
    /// The same set at run time.
    const SET: EffectSet = EffectSet { curvature: Self::CURVATURE, bump: Self::BUMP, rotation: Self::ROTATION };
}

/// A compile-time effect set.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct With<const CURVATURE: bool, const BUMP: bool, const ROTATION: bool>;

impl<const C: bool, const B: bool, const R: bool> Effects for With<C, B, R> {
    const CURVATURE: bool = C;
    const BUMP: bool = B;
    const ROTATION: bool = R;
}

/// Aperture only.
pub type Aperture = With<false, false, false>;
/// Aperture and curvature.
pub type Curved = With<true, false, false>;
/// Every effect.
pub type Full = With<true, true, true>;

/// A run-time description of an effect set, to dispatch on (names of method.md 2b).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct EffectSet {
    /// `curvature`.
    pub curvature: bool,
    /// `bump`.
    pub bump: bool,
    /// `rotation`.
    pub rotation: bool,
}

impl EffectSet {
    /// Every effect.
    pub const FULL: EffectSet = EffectSet { curvature: true, bump: true, rotation: true };

    /// Every effect set, in the order of their names below.
    pub const ALL: [EffectSet; 8] = {
        const fn set(curvature: bool, bump: bool, rotation: bool) -> EffectSet {
            EffectSet { curvature, bump, rotation }
        }
        [
            set(false, false, false),
            set(true, false, false),
            set(false, true, false),
            set(true, true, false),
            set(false, false, true),
            set(true, false, true),
            set(false, true, true),
            set(true, true, true),
        ]
    };

    /// The set's name: its effects joined by `+`, `aperture` first (always on).
    pub const fn name(self) -> &'static str {
        match (self.curvature, self.bump, self.rotation) {
            (false, false, false) => "aperture",
            (true, false, false) => "aperture+curvature",
            (false, true, false) => "aperture+bump",
            (true, true, false) => "aperture+curvature+bump",
            (false, false, true) => "aperture+rotation",
            (true, false, true) => "aperture+curvature+rotation",
            (false, true, true) => "aperture+bump+rotation",
            (true, true, true) => "aperture+curvature+bump+rotation",
        }
    }

    /// The names of the effects on, `aperture` first (always on): the parts of
    /// [`name`](EffectSet::name).
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        self.name().split('+')
    }
}

spelled!(EffectSet);

/// Reads an effect set's [`name`](EffectSet::name); `aperture` may be left out, the effects
/// may come in any order and be separated by `,` as well, and `full` is every effect.
impl core::str::FromStr for EffectSet {
    type Err = UnknownName;

    fn from_str(s: &str) -> Result<EffectSet, UnknownName> {
        const UNKNOWN: UnknownName =
            UnknownName { what: "effect set", expected: "aperture, full, or curvature, bump and rotation joined by +" };
        if s == "full" {
            return Ok(EffectSet::FULL);
        }
        let mut set = EffectSet::default();
        for effect in s.split(['+', ',']).map(str::trim) {
            let on = match effect {
                "aperture" => continue,
                "curvature" => &mut set.curvature,
                "bump" => &mut set.bump,
                "rotation" => &mut set.rotation,
                _ => return Err(UNKNOWN),
            };
            if *on {
                return Err(UNKNOWN);
            }
            *on = true;
        }
        Ok(set)
    }
}

/// Runs `$body` with `$E` bound to the compile-time effect set matching the run-time
/// [`EffectSet`] `$set` (the host's dispatch: the matching pipeline, no runtime skipping).
#[macro_export]
macro_rules! with_effects {
    // One arm per (curvature, bump, rotation): the run-time triple and `With`'s parameters
    // written once.
    (@each $set:expr, $E:ident => $body:expr; $($c:literal $b:literal $r:literal),+) => {{
        let set: $crate::effects::EffectSet = $set;
        match (set.curvature, set.bump, set.rotation) {
            $(($c, $b, $r) => {
                type $E = $crate::effects::With<$c, $b, $r>;
                $body
            })+
        }
    }};
    ($set:expr, $E:ident => $body:expr) => {
        $crate::with_effects!(@each $set, $E => $body; false false false, true false false,
            false true false, true true false, false false true, true false true,
            false true true, true true true)
    };
}

#[cfg(test)]
mod tests {
    use super::{EffectSet, Effects};

    /// Every run-time set dispatches to the compile-time set of the same effects.
    #[test]
    fn with_effects_picks_the_matching_set() {
        for set in EffectSet::ALL {
            assert_eq!(crate::with_effects!(set, E => E::SET), set, "{set}");
        }
    }
}
