//! Effect sets (method.md 2b): which stages a pipeline contains, fixed at compile time.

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

    /// The names of the effects on, `aperture` first (always on).
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        [(true, "aperture"), (self.curvature, "curvature"), (self.bump, "bump"), (self.rotation, "rotation")]
            .into_iter()
            .filter(|(on, _)| *on)
            .map(|(_, n)| n)
    }
}

/// Runs `$body` with `$E` bound to the compile-time effect set matching the run-time
/// [`EffectSet`] `$set` (the host's dispatch: the matching pipeline, no runtime skipping).
#[macro_export]
macro_rules! with_effects {
    ($set:expr, $E:ident => $body:expr) => {{
        let set: $crate::effects::EffectSet = $set;
        match (set.curvature, set.bump, set.rotation) {
            (false, false, false) => {
                type $E = $crate::effects::With<false, false, false>;
                $body
            }
            (true, false, false) => {
                type $E = $crate::effects::With<true, false, false>;
                $body
            }
            (false, true, false) => {
                type $E = $crate::effects::With<false, true, false>;
                $body
            }
            (true, true, false) => {
                type $E = $crate::effects::With<true, true, false>;
                $body
            }
            (false, false, true) => {
                type $E = $crate::effects::With<false, false, true>;
                $body
            }
            (true, false, true) => {
                type $E = $crate::effects::With<true, false, true>;
                $body
            }
            (false, true, true) => {
                type $E = $crate::effects::With<false, true, true>;
                $body
            }
            (true, true, true) => {
                type $E = $crate::effects::With<true, true, true>;
                $body
            }
        }
    }};
}
