//! What a scene contains, so that later code can skip what a scene does not need
//! (visibility tests in an unoccluded scene, estimators that cannot see a delta light).

use serde::Serialize;

/// A summary of a scene's contents.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct SceneFeatures {
    /// Every ray leaving a surface point into the scene hits a surface (an enclosure).
    pub closed: bool,
    /// Some segment between two surface points may be blocked by a third surface. `false`
    /// when the scene is the convex interior of an enclosure, or its surfaces cannot
    /// shadow one another; declared by the scene's author (the builder's default is the
    /// conservative `true`).
    pub occlusion: bool,
    /// Some primitive emits (`Le ≠ 0` somewhere).
    pub area_lights: bool,
    /// Some light is a delta in position (point light).
    pub delta_position_lights: bool,
    /// Some light is a delta in direction (collimated beam).
    pub delta_direction_lights: bool,
    /// Names of the BSDFs present, each once, in order of first use.
    pub bsdfs: Vec<&'static str>,
    /// Every BSDF is reciprocal (`K* = K`).
    pub reciprocal: bool,
    /// Every BSDF conserves energy (`ρ(ωi) ≤ 1`).
    pub energy_conserving: bool,
    /// Some BSDF is not black: light can bounce.
    pub scattering: bool,
    /// Some BSDF is a delta (a smooth dielectric): only BSDF sampling finds its
    /// directions, so uniform direction sampling cannot see through it.
    pub delta_bsdfs: bool,
}

impl SceneFeatures {
    /// Whether the scene has any delta light.
    pub fn has_delta_lights(&self) -> bool {
        self.delta_position_lights || self.delta_direction_lights
    }
}
