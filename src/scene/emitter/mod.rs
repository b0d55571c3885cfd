//! Emitters: emission `Le` on a primitive's surface (trait [`Emission`]) and lights
//! that are deltas in position or direction (trait [`DeltaLight`]).

mod beam;
mod diffuse;
mod point;

pub use beam::CollimatedBeam;
pub use diffuse::DiffuseEmission;
pub use point::PointLight;

use glam::{DVec2, DVec3};
use std::fmt::Debug;

/// Emitted radiance `Le(x, ω)` of a surface.
pub trait Emission: Send + Sync + Debug {
    /// `Le` leaving a point with geometric normal `normal` along unit `direction`.
    fn radiance(&self, normal: DVec3, direction: DVec3) -> f64;
    fn name(&self) -> &'static str;
    /// `Some(Le)` when [`Emission::radiance`] is `Le` for `n·ω > 0` and 0 otherwise
    /// (uniform diffuse emission), so that the scene can evaluate it without a call;
    /// `None` (the default) for any other emission.
    fn uniform_front(&self) -> Option<f64> {
        None
    }
}

/// What a delta light is a delta in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeltaKind {
    /// A point light: no surface point can be hit by a ray from the sensor.
    Position,
    /// A collimated beam: no direction sampled from a surface point can hit it.
    Direction,
}

/// How a delta light illuminates a point `x`: the unit direction `ωi` from `x` towards
/// the light, the distance to it (`∞` for a beam), and the irradiance `E⊥` on a surface
/// facing `ωi`. A surface with normal `n` receives `E = E⊥ |n·ωi|` if unoccluded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeltaIncidence {
    pub direction: DVec3,
    pub distance: f64,
    pub irradiance_normal: f64,
}

/// A particle leaving a delta light (for light tracing): its origin and unit direction,
/// and its starting weight `Φ-density / p` (emitted flux over the sampling density).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeltaEmission {
    pub origin: DVec3,
    pub direction: DVec3,
    pub weight: f64,
    /// The solid-angle density of `direction`; `None` for a delta in direction.
    pub direction_pdf: Option<f64>,
}

/// A light with no surface: a point light or a collimated beam.
pub trait DeltaLight: Send + Sync + Debug {
    /// The light arriving at `x`, or `None` if `x` is outside its reach.
    fn incidence(&self, x: DVec3) -> Option<DeltaIncidence>;
    /// Emitted power `Φ`, for choosing among lights (0 when unknown: never chosen).
    fn power(&self) -> f64 {
        0.0
    }
    /// Draws a particle leaving the light; `None` when the light cannot be sampled.
    fn sample_emission(&self, _u_position: DVec2, _u_direction: DVec2) -> Option<DeltaEmission> {
        None
    }
    /// Radiant intensity `I(ω)` leaving a light that is a delta in position along `ω`
    /// (to connect its position to a sensor); `None` for a delta in direction.
    fn intensity(&self, _direction: DVec3) -> Option<f64> {
        None
    }
    fn kind(&self) -> DeltaKind;
    fn name(&self) -> &'static str;
}
