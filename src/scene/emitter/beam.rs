//! A collimated beam: irradiance `E0` on surfaces facing it, travelling along `d` from a
//! disk of radius `r` about `origin` perpendicular to `d`. A surface at angle `θ` to the
//! beam receives `E = E0 cos θ` (Lambert's cosine law).

use super::{DeltaEmission, DeltaIncidence, DeltaKind, DeltaLight};
use crate::scene::check;
use crate::scene::error::SceneResult;
use crate::space::sample::{UniformDisk, Warp};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollimatedBeam {
    origin: DVec3,
    direction: DVec3,
    radius: f64,
    irradiance: f64,
}

impl CollimatedBeam {
    /// Beam leaving the disk of `radius` about `origin` along `direction`, with
    /// irradiance `E0 ∈ [0, ∞)` on a surface perpendicular to it.
    pub fn new(origin: DVec3, direction: DVec3, radius: f64, irradiance: f64) -> SceneResult<Self> {
        Ok(Self {
            origin: check::finite_vector("beam origin", origin)?,
            direction: check::direction("beam direction d", direction)?,
            radius: check::length("beam radius r", radius)?,
            irradiance: check::non_negative("beam irradiance E0", irradiance)?,
        })
    }

    /// The unit direction `d` the beam travels along.
    pub fn direction(&self) -> DVec3 {
        self.direction
    }
    /// `E0`: the irradiance on a surface perpendicular to the beam.
    pub fn irradiance(&self) -> f64 {
        self.irradiance
    }
    /// The radius `r` of the beam's disk.
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// The centre of the disk the beam leaves from.
    pub fn origin(&self) -> DVec3 {
        self.origin
    }

    /// Whether `x` lies in the beam: downstream of its disk and within its radius.
    pub fn contains(&self, x: DVec3) -> bool {
        let v = x - self.origin;
        let along = v.dot(self.direction);
        along > 0.0 && (v - along * self.direction).length_squared() <= self.radius * self.radius
    }
}

impl DeltaLight for CollimatedBeam {
    fn incidence(&self, x: DVec3) -> Option<DeltaIncidence> {
        if !self.contains(x) {
            return None;
        }
        Some(DeltaIncidence {
            direction: -self.direction,
            distance: (x - self.origin).dot(self.direction),
            irradiance_normal: self.irradiance,
        })
    }
    /// `Φ = E0 π r²`.
    fn power(&self) -> f64 {
        self.irradiance * PI * self.radius * self.radius
    }
    /// Origin uniform on the beam's disk (`1/(π r²)`), direction `d`: weight `E0 π r² = Φ`.
    fn sample_emission(&self, u_position: DVec2, _u_direction: DVec2) -> Option<DeltaEmission> {
        let disk = UniformDisk {
            center: self.origin,
            normal: self.direction,
            radius: self.radius,
        };
        let s = disk.sample(u_position)?;
        Some(DeltaEmission {
            origin: s.value,
            direction: self.direction,
            weight: self.irradiance / s.pdf,
            direction_pdf: None,
        })
    }
    fn kind(&self) -> DeltaKind {
        DeltaKind::Direction
    }
    fn name(&self) -> &'static str {
        "collimated beam"
    }
}
