//! Sensors: where a measurement `I = ⟨We, Li⟩` is taken, each with its emitted
//! importance `We` and the routines that sample it (operator-formulation note; Veach
//! 1997, §4.5 and ch. 8; pbrt-v4 §5.4 for the pinhole's importance).
//!
//! A sensor offers the three things an estimator needs from it:
//! - a ray `r ~ p₀` with weight `We(r)/p₀(r)`, for paths traced from the sensor;
//! - `We` where a particle arrives (sensors without a delta in position and direction);
//! - a connection from a scene point to the sensor ("direct importance"), for particle
//!   tracing with next-event estimation.
//!
//! Each shipped sensor also gives the closed form of its measurements in an
//! [`AnalyticScene`] ([`Sensor::closed_form`]: the scene's closed form averaged over each
//! pixel's patch or meter's region by quadrature), the expected values a gate tests
//! against.
//!
//! A new sensor implements [`Sensor`]. Depends on [`crate::scene`] and [`crate::space`].

pub mod closed_form;
mod error;
mod irradiance_meter;
mod pinhole;
mod radiance_meter;
mod region;

pub use error::{ClosedFormError, SensorError};
pub use irradiance_meter::IrradianceMeter;
pub use pinhole::PinholeCamera;
pub use radiance_meter::RadianceMeter;
pub use region::{DiskRegion, PrimitiveRegion, RectangleRegion, Region};

use crate::scene::named::AnalyticScene;
use crate::scene::{Scene, SurfacePoint};
use crate::space::Ray;
use glam::{DVec2, DVec3};
use serde::Serialize;
use std::fmt::Debug;

/// What a sensor's importance `We(x, ω)` is a delta in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct SensorDeltas {
    /// `We` is a delta in position (a pinhole, a radiance meter): no particle can land
    /// on the sensor; it is reached only by a connection.
    pub position: bool,
    /// `We` is a delta in direction (a radiance meter): no connection can reach it either.
    pub direction: bool,
}

/// A ray drawn from the sensor for measurement `measurement`: `r ~ p₀`, with
/// `weight = We(r)/p₀(r)` (the note: "starting a measurement from the sensor").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorRay {
    /// Origin already offset from the sensor's surface (if it lies on one).
    pub ray: Ray,
    pub weight: f64,
    pub measurement: usize,
    /// The start vertex when the sensor's directional importance can be evaluated there
    /// (see [`Sensor::start_importance`]), so that light can be sampled from it.
    pub start: Option<SurfacePoint>,
}

/// The directional importance at a sensor's start vertex `x₀` for one direction:
/// `importance = We(x₀, ω)/p_A(x₀)` per unit projected solid angle, and the density in
/// projected solid angle with which [`Sensor::sample_ray`] draws `ω` at `x₀`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartImportance {
    pub importance: f64,
    pub pdf_projected: f64,
}

/// Importance that reaches the scene point `from` directly from a point `y` of the
/// sensor ("direct importance", sampled on the sensor): the estimator multiplies it by
/// `f_s |cos θ_from|` and the visibility `V(from, y)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Connection {
    /// The sensor point `y`.
    pub point: DVec3,
    /// `y` as a surface point when the sensor lies on a surface of the scene (the
    /// visibility test then stops short of that surface).
    pub surface: Option<SurfacePoint>,
    /// Unit direction from `from` towards `y`.
    pub direction: DVec3,
    pub distance: f64,
    pub measurement: usize,
    /// `We(y, −ω) |cos θ_y| / (|from − y|² p_A(y))` (for a delta in position, `p_A` is the
    /// delta and cancels: `We |cos θ_y| / d²`).
    pub importance: f64,
    /// The density of `y` in solid angle at `from` (`p_A(y) d² / |cos θ_y|`); `None` for
    /// a delta in position.
    pub pdf: Option<f64>,
}

/// A sensor: emitted importance `We` and its sampling routines.
pub trait Sensor: Send + Sync + Debug {
    /// Short description for reports.
    fn name(&self) -> String;

    /// How many measurements it takes (pixels of a camera; 1 for a meter).
    fn measurements(&self) -> usize;

    /// What `We` is a delta in.
    fn deltas(&self) -> SensorDeltas;

    /// Draws `r ~ p₀` for measurement `measurement` from two pairs of uniform numbers
    /// (position, direction), with weight `We(r)/p₀(r)`; `None` when no ray exists for
    /// this `u` (the sample then contributes zero).
    fn sample_ray(
        &self,
        measurement: usize,
        u_position: DVec2,
        u_direction: DVec2,
    ) -> Option<SensorRay>;

    /// Which of [`Sensor::sample_ray`]'s pairs it reads, `(u_position, u_direction)`:
    /// fewer where `We` is a delta (a radiance meter reads neither). A tracer draws only
    /// these, so that a quasi-random stream's dimensions go to what the sample varies in.
    fn ray_draws(&self) -> (bool, bool) {
        (true, true)
    }

    /// `We(x₀, ω)/p_A(x₀)` and the direction density at a start vertex returned in
    /// [`SensorRay::start`]; `None` for sensors that return no start vertex.
    fn start_importance(
        &self,
        _start: &SurfacePoint,
        _direction: DVec3,
    ) -> Option<StartImportance> {
        None
    }

    /// `We(x, ω)` where a particle arrives at the scene point `x` from direction `ω`
    /// (pointing back towards where it came from), and the measurement it belongs to;
    /// `None` where `We = 0` and always for a sensor with a delta.
    fn importance(&self, _at: &SurfacePoint, _toward_source: DVec3) -> Option<(usize, f64)> {
        None
    }

    /// The density in solid angle at `from` with which [`Sensor::sample_connection`]
    /// would pick the point `at` of the sensor (for MIS with particles that land on
    /// it); 0 outside it.
    fn connection_pdf(&self, _from: DVec3, _at: &SurfacePoint) -> f64 {
        0.0
    }

    /// Samples a point of the sensor to connect the scene point `from` to; `None` when
    /// no such connection carries importance (behind the sensor, off the image, or the
    /// sensor has a delta in direction).
    fn sample_connection(&self, from: DVec3, u: DVec2) -> Option<Connection>;

    /// Whether [`Sensor::sample_connection`] reads its `u`: not where `from` alone fixes
    /// the connection (a pinhole, a delta in position). A tracer then draws no numbers
    /// for it, so that a quasi-random stream's dimensions go to what the sample varies in.
    fn connection_draws(&self) -> bool {
        true
    }

    /// Checks that the sensor fits the scene (e.g. that a meter lies on a primitive).
    fn validate(&self, _scene: &Scene) -> Result<(), SensorError> {
        Ok(())
    }

    /// The expected value of every measurement (one per measurement) in the closed form
    /// of `analytic`: `I_j = ⟨We_j, Li⟩` with `Li` (or the irradiance `E`) from the
    /// scene's closed form, averaged over the measurement's domain by Gauss–Legendre
    /// quadrature refined to 1e-10 ([`closed_form`]). Refused, naming the measurement,
    /// where the scene does not know the quantity or it is not smooth enough over the
    /// domain (a silhouette across a pixel). The default knows no closed form; a sensor
    /// of one's own can give one with [`closed_form::integrate_measurements`].
    fn closed_form(&self, _analytic: &dyn AnalyticScene) -> Result<Vec<f64>, ClosedFormError> {
        Err(ClosedFormError::Unsupported {
            sensor: self.name(),
        })
    }
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod closed_form_tests;
