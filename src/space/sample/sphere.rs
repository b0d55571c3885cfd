//! Uniform directions on the whole sphere.

use super::{sin_cos_turns, Measure, Sampled, Warp};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Uniform on `S²` in solid angle: `z = 1 − 2u₀`, `φ = 2π u₁` (Archimedes' hat-box
/// theorem; pbrt-v4, §A.5.2).
pub fn sample_uniform_sphere(u: DVec2) -> DVec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = sin_cos_turns(u.y);
    DVec3::new(r * c, r * s, z)
}

/// Density of [`sample_uniform_sphere`] in solid angle: `1/(4π)`.
pub fn uniform_sphere_pdf() -> f64 {
    0.25 / PI
}

/// [`sample_uniform_sphere`] as a [`Warp`].
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformSphere;

impl Warp for UniformSphere {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::SolidAngle
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        Some(Sampled {
            value: sample_uniform_sphere(u),
            pdf: uniform_sphere_pdf(),
        })
    }
    fn pdf(&self, _w: &DVec3) -> f64 {
        uniform_sphere_pdf()
    }
}
