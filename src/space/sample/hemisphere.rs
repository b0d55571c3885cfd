//! Hemisphere directions about the local `+z` axis.

use super::{disk::sample_uniform_disk_concentric, sin_cos_turns, Measure, Sampled, Warp};
use glam::{DVec2, DVec3};
use std::f64::consts::FRAC_1_PI;

/// Cosine-weighted hemisphere by Malley's method: lift a uniform point of the unit disk
/// (pbrt-v4, §A.5.3). Uniform in projected solid angle.
#[inline]
pub fn sample_cosine_hemisphere(u: DVec2) -> DVec3 {
    let d = sample_uniform_disk_concentric(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    DVec3::new(d.x, d.y, z)
}

/// Density of [`sample_cosine_hemisphere`] in projected solid angle: `1/π` on the upper
/// hemisphere.
#[inline]
pub fn cosine_hemisphere_projected_pdf(cos_theta: f64) -> f64 {
    if cos_theta > 0.0 {
        FRAC_1_PI
    } else {
        0.0
    }
}

/// Density of [`sample_cosine_hemisphere`] in solid angle: `cos θ / π`.
pub fn cosine_hemisphere_pdf(cos_theta: f64) -> f64 {
    if cos_theta > 0.0 {
        cos_theta * FRAC_1_PI
    } else {
        0.0
    }
}

/// Uniform over the upper hemisphere in solid angle: `cos θ = u₀`, `φ = 2π u₁`
/// (pbrt-v4, §A.5.2).
pub fn sample_uniform_hemisphere(u: DVec2) -> DVec3 {
    let z = u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = sin_cos_turns(u.y);
    DVec3::new(r * c, r * s, z)
}

/// Density of [`sample_uniform_hemisphere`] in solid angle: `1/(2π)` where `cos θ ≥ 0`.
pub fn uniform_hemisphere_pdf(cos_theta: f64) -> f64 {
    if cos_theta >= 0.0 {
        0.5 * FRAC_1_PI
    } else {
        0.0
    }
}

/// [`sample_cosine_hemisphere`] as a [`Warp`], with its density in projected solid angle.
#[derive(Clone, Copy, Debug, Default)]
pub struct CosineHemisphere;

impl Warp for CosineHemisphere {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::ProjectedSolidAngle
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        let value = sample_cosine_hemisphere(u);
        Some(Sampled {
            value,
            pdf: cosine_hemisphere_projected_pdf(value.z),
        })
    }
    fn pdf(&self, w: &DVec3) -> f64 {
        cosine_hemisphere_projected_pdf(w.z)
    }
}

/// [`sample_uniform_hemisphere`] as a [`Warp`], with its density in solid angle.
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformHemisphere;

impl Warp for UniformHemisphere {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::SolidAngle
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        let value = sample_uniform_hemisphere(u);
        Some(Sampled {
            value,
            pdf: uniform_hemisphere_pdf(value.z),
        })
    }
    fn pdf(&self, w: &DVec3) -> f64 {
        uniform_hemisphere_pdf(w.z)
    }
}
