//! An isotropic point light of intensity `I`: `E⊥ = I / d²` at distance `d`
//! (inverse-square law; Veach 1997, §3.5 for intensity).

use super::{DeltaEmission, DeltaIncidence, DeltaKind, DeltaLight};
use crate::scene::check;
use crate::scene::error::SceneResult;
use crate::space::sample::{sample_uniform_sphere, uniform_sphere_pdf};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    position: DVec3,
    intensity: f64,
}

impl PointLight {
    /// Position and intensity `I ∈ [0, ∞)` (W/sr).
    pub fn new(position: DVec3, intensity: f64) -> SceneResult<Self> {
        Ok(Self {
            position: check::finite_vector("light position", position)?,
            intensity: check::non_negative("intensity I", intensity)?,
        })
    }

    /// The light's position.
    pub fn position(&self) -> DVec3 {
        self.position
    }
    /// Its radiant intensity `I` (W/sr), the same in every direction; power `Φ = 4π I`.
    pub fn intensity(&self) -> f64 {
        self.intensity
    }
}

impl DeltaLight for PointLight {
    fn incidence(&self, x: DVec3) -> Option<DeltaIncidence> {
        let d = self.position - x;
        let d2 = d.length_squared();
        if d2 == 0.0 {
            return None;
        }
        let distance = d2.sqrt();
        Some(DeltaIncidence {
            direction: d / distance,
            distance,
            irradiance_normal: self.intensity / d2,
        })
    }
    /// `Φ = 4π I`.
    fn power(&self) -> f64 {
        4.0 * PI * self.intensity
    }
    /// Direction uniform on the sphere (`1/(4π)`): weight `I / (1/(4π)) = Φ`.
    fn sample_emission(&self, _u_position: DVec2, u_direction: DVec2) -> Option<DeltaEmission> {
        let pdf = uniform_sphere_pdf();
        Some(DeltaEmission {
            origin: self.position,
            direction: sample_uniform_sphere(u_direction),
            weight: self.intensity / pdf,
            direction_pdf: Some(pdf),
        })
    }
    fn intensity(&self, _direction: DVec3) -> Option<f64> {
        Some(self.intensity)
    }
    fn kind(&self) -> DeltaKind {
        DeltaKind::Position
    }
    fn name(&self) -> &'static str {
        "point light"
    }
}
