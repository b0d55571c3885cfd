//! What an estimator may skip because the scene does not need it, each switchable off
//! (to show that the estimate does not change and to measure the speed-up).

use serde::Serialize;

/// Work an estimator skips where the scene makes it pointless. All on by default.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Skips {
    /// No visibility ray where [`crate::scene::SceneFeatures::occlusion`] is false.
    pub visibility: bool,
    /// No next-event estimation towards a scene with no samplable light.
    pub unlit_nee: bool,
    /// No bounce from a black surface (`ρ = 0`): nothing it scatters carries energy.
    pub dead_bounces: bool,
    /// No MIS weight where the other strategy's density is 0 (the weight is 1).
    pub single_strategy_mis: bool,
}

impl Default for Skips {
    fn default() -> Self {
        Self::ALL
    }
}

impl Skips {
    pub const ALL: Skips = Skips {
        visibility: true,
        unlit_nee: true,
        dead_bounces: true,
        single_strategy_mis: true,
    };
    pub const NONE: Skips = Skips {
        visibility: false,
        unlit_nee: false,
        dead_bounces: false,
        single_strategy_mis: false,
    };
}
