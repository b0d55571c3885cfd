//! The solid angle a planar polygon subtends at a point, sampled uniformly: which of the
//! spherical-polygon samplers applies (a closed set).

use super::{
    Measure, Sampled, SphericalParallelogram, SphericalRectangle, SphericalTriangle, Warp,
};
use glam::{DVec2, DVec3};

/// Uniform in the solid angle of a rectangle, a triangle or a parallelogram seen from a
/// point: every direction hits the shape, with density `1/Ω`.
#[derive(Clone, Copy, Debug)]
pub enum Subtended {
    /// Ureña, Fajardo & King 2013.
    Rectangle(SphericalRectangle),
    /// Arvo 1995.
    Triangle(SphericalTriangle),
    /// Two triangles by Arvo 1995, chosen in proportion to their solid angles.
    Parallelogram(SphericalParallelogram),
}

impl Subtended {
    /// The solid angle `Ω` of the shape.
    pub fn solid_angle(&self) -> f64 {
        match self {
            Subtended::Rectangle(s) => s.solid_angle(),
            Subtended::Triangle(s) => s.solid_angle(),
            Subtended::Parallelogram(s) => s.solid_angle(),
        }
    }

    /// The point of the shape drawn by `u`, with density `1/Ω` in solid angle.
    pub fn sample_point(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        match self {
            Subtended::Rectangle(s) => Some(s.sample_point(u)),
            Subtended::Triangle(s) => s.sample_point(u),
            Subtended::Parallelogram(s) => s.sample_point(u),
        }
    }
}

/// The points a [`Subtended`] sampler draws on its shape, with their density in area:
/// `p_A = |cos θ_y| / (Ω d²)` (Veach 1997, §4.2.3), smooth over the shape, so that the
/// shape's own parameterisation checks it (chi-square with the support's edges on cell
/// edges, and `∫ p_A dA = 1`), where over a cap of directions its indicator is cut by the
/// cells.
#[derive(Clone, Copy, Debug)]
pub struct SubtendedPoints {
    pub sampler: Subtended,
    /// The point the shape is seen from, and the unit normal of the shape's plane.
    pub origin: DVec3,
    pub normal: DVec3,
}

impl Warp for SubtendedPoints {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::Area
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        let s = self.sampler.sample_point(u)?;
        let v = s.value - self.origin;
        let d2 = v.length_squared();
        Some(Sampled {
            value: s.value,
            pdf: s.pdf * self.normal.dot(v).abs() / (d2 * d2.sqrt()),
        })
    }
    /// For `y` in the shape's plane: `p_σ(ω) |cos θ_y| / d²`, `ω = (y − o)/d`.
    fn pdf(&self, y: &DVec3) -> f64 {
        let v = *y - self.origin;
        let d2 = v.length_squared();
        let d = d2.sqrt();
        self.sampler.pdf(&(v / d)) * self.normal.dot(v).abs() / (d2 * d)
    }
}

impl Warp for Subtended {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::SolidAngle
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        match self {
            Subtended::Rectangle(s) => s.sample(u),
            Subtended::Triangle(s) => s.sample(u),
            Subtended::Parallelogram(s) => s.sample(u),
        }
    }
    fn pdf(&self, w: &DVec3) -> f64 {
        match self {
            Subtended::Rectangle(s) => s.pdf(w),
            Subtended::Triangle(s) => s.pdf(w),
            Subtended::Parallelogram(s) => s.pdf(w),
        }
    }
}
