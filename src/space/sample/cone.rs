//! Directions in a cone: the uniform spherical cap, and a sphere seen from outside.

use super::{sin_cos_turns, Measure, Sampled, Warp};
use crate::space::Frame;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Uniform in solid angle over the cap `cos θ ≥ cos θ_max` about `+z` (pbrt-v4, §A.5.4).
/// `one_minus_cos_max = 1 − cos θ_max` is passed directly, since forming it from
/// `cos θ_max` cancels catastrophically for small cones.
#[inline]
pub fn sample_uniform_cone(u: DVec2, one_minus_cos_max: f64) -> DVec3 {
    let one_minus_cos = u.x * one_minus_cos_max;
    let cos_theta = 1.0 - one_minus_cos;
    // sin²θ = (1 − cos θ)(1 + cos θ), accurate for small θ.
    let sin_theta = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
    let (s, c) = sin_cos_turns(u.y);
    DVec3::new(sin_theta * c, sin_theta * s, cos_theta)
}

/// Density of [`sample_uniform_cone`] in solid angle: `1/(2π (1 − cos θ_max))`.
pub fn uniform_cone_pdf(one_minus_cos_max: f64) -> f64 {
    1.0 / (2.0 * PI * one_minus_cos_max)
}

/// Whether the unit `w` lies in the cap `1 − cos θ ≤ one_minus_cos_max` about unit `axis`.
fn in_cone(w: DVec3, axis: DVec3, one_minus_cos_max: f64) -> bool {
    // 1 − cos θ = |w − axis|² / 2 for unit vectors, exact near the axis.
    0.5 * (w - axis).length_squared() <= one_minus_cos_max * (1.0 + 1e-12)
}

/// The cap `cos θ ≥ cos θ_max` about the local `+z` axis, as a [`Warp`].
#[derive(Clone, Copy, Debug)]
pub struct UniformCone {
    /// `1 − cos θ_max` in `(0, 2]`.
    pub one_minus_cos_max: f64,
}

impl Warp for UniformCone {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::SolidAngle
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        Some(Sampled {
            value: sample_uniform_cone(u, self.one_minus_cos_max),
            pdf: uniform_cone_pdf(self.one_minus_cos_max),
        })
    }
    fn pdf(&self, w: &DVec3) -> f64 {
        if in_cone(*w, DVec3::Z, self.one_minus_cos_max) {
            uniform_cone_pdf(self.one_minus_cos_max)
        } else {
            0.0
        }
    }
}

/// How far outside a sphere (relative to its radius) a point must be for
/// [`SphereSolidAngle`]: points computed on the sphere lie within ~1e-16 of it, so 1e-6
/// tells them apart from points outside with a wide margin.
const OUTSIDE_MARGIN: f64 = 1e-6;

/// Directions from `origin` towards a sphere seen from outside, uniform in the solid angle
/// the sphere subtends: a cone of `sin θ_max = r / d` about the direction to the centre
/// (pbrt-v4, §6.2.4; Shirley, Wang & Zimmerman, "Monte Carlo Techniques for Direct
/// Lighting Calculations", TOG 15(1), 1996). Values are world-space unit directions.
#[derive(Clone, Copy, Debug)]
pub struct SphereSolidAngle {
    frame: Frame,
    one_minus_cos_max: f64,
}

impl SphereSolidAngle {
    /// `None` when `origin` is inside the sphere, on it, or within a relative
    /// `OUTSIDE_MARGIN` (1e-6) of it: there the cone degenerates to a hemisphere whose
    /// directions, cast from a point on the surface itself, find that same point again,
    /// and area sampling is the right tool.
    pub fn new(origin: DVec3, center: DVec3, radius: f64) -> Option<Self> {
        let to_center = center - origin;
        let d2 = to_center.length_squared();
        let sin2_max = radius * radius / d2;
        // Also refuses a NaN from a degenerate origin or radius.
        let outside = sin2_max < 1.0 / ((1.0 + OUTSIDE_MARGIN) * (1.0 + OUTSIDE_MARGIN));
        if !outside {
            return None;
        }
        let cos_max = (1.0 - sin2_max).sqrt();
        Some(Self {
            frame: Frame::from_normal(to_center / d2.sqrt()),
            // 1 − cos θ = sin²θ / (1 + cos θ), without cancellation.
            one_minus_cos_max: sin2_max / (1.0 + cos_max),
        })
    }

    /// The solid angle subtended by the sphere, `2π (1 − cos θ_max)`.
    pub fn solid_angle(&self) -> f64 {
        2.0 * PI * self.one_minus_cos_max
    }

    /// The unit direction from the origin to the sphere's centre (the cone's axis).
    pub fn axis(&self) -> DVec3 {
        self.frame.n
    }

    /// `1 − cos θ_max` of the cone the sphere subtends.
    pub fn one_minus_cos_max(&self) -> f64 {
        self.one_minus_cos_max
    }
}

impl Warp for SphereSolidAngle {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::SolidAngle
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        let local = sample_uniform_cone(u, self.one_minus_cos_max);
        Some(Sampled {
            value: self.frame.to_world(local),
            pdf: uniform_cone_pdf(self.one_minus_cos_max),
        })
    }
    fn pdf(&self, w: &DVec3) -> f64 {
        if in_cone(*w, self.frame.n, self.one_minus_cos_max) {
            uniform_cone_pdf(self.one_minus_cos_max)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::sample::sample_uniform_sphere;

    #[test]
    fn no_cone_from_points_on_or_inside_the_sphere() {
        let (center, radius) = (DVec3::new(0.3, -1.0, 2.0), 1.7);
        for i in 0..1000 {
            let u = DVec2::new((i as f64 + 0.5) / 1000.0, (i as f64 * 0.618_034).fract());
            let on = center + radius * sample_uniform_sphere(u);
            assert!(SphereSolidAngle::new(on, center, radius).is_none(), "{on}");
            assert!(SphereSolidAngle::new(center + 0.5 * (on - center), center, radius).is_none());
        }
        let outside = center + DVec3::new(0.0, 0.0, radius * (1.0 + 1e-3));
        assert!(SphereSolidAngle::new(outside, center, radius).is_some());
    }
}
