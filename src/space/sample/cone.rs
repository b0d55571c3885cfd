//! Directions in a cone: the uniform spherical cap, a sphere seen from outside, a disk's
//! bounding cone.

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
/// [`DirectionCone::of_sphere`]: points computed on the sphere lie within ~1e-16 of it, so 1e-6
/// tells them apart from points outside with a wide margin.
const OUTSIDE_MARGIN: f64 = 1e-6;

/// Directions from `origin` uniform in a cone (a cap of the sphere of directions) about an
/// axis, in world space: the cone a sphere subtends from outside ([`DirectionCone::of_sphere`],
/// exact) or one that bounds a disk ([`DirectionCone::of_disk`], a direction may miss it).
/// Uniform sampling by solid angle of a shape's cone (Shirley, Wang & Zimmerman, "Monte
/// Carlo Techniques for Direct Lighting Calculations", TOG 15(1), 1996; pbrt-v4, §6.2.4).
#[derive(Clone, Copy, Debug)]
pub struct DirectionCone {
    frame: Frame,
    one_minus_cos_max: f64,
}

impl DirectionCone {
    /// The cone a sphere subtends from `origin`: `sin θ_max = r / d` about the direction to
    /// the centre. `None` when `origin` is inside the sphere, on it, or within a relative
    /// `OUTSIDE_MARGIN` (1e-6) of it: there the cone degenerates to a hemisphere whose
    /// directions, cast from a point on the surface itself, find that same point again,
    /// and area sampling is the right tool.
    pub fn of_sphere(origin: DVec3, center: DVec3, radius: f64) -> Option<Self> {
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

    /// The narrowest cone about the direction `a` to a disk's centre that holds the disk
    /// (derived here): the widest rim point is the one nearest `origin`'s foot on the
    /// disk's plane, or the bounding sphere's tangent point when that foot is off the disk.
    /// Exact from the disk's axis; `None` within `OUTSIDE_MARGIN · r` of its plane.
    pub fn of_disk(origin: DVec3, center: DVec3, normal: DVec3, radius: f64) -> Option<Self> {
        let to_center = center - origin;
        let d2 = to_center.length_squared();
        let d = d2.sqrt();
        // Height over the plane and the foot's distance from the centre, each direct.
        let h = to_center.dot(normal);
        let q = to_center.cross(normal).length();
        let near_plane = h.abs() <= OUTSIDE_MARGIN * radius;
        if near_plane || !(radius > 0.0 && d2.is_finite()) {
            return None;
        }
        let one_minus_cos_max = if q >= radius {
            // The rim point on the sphere's tangent cone: sin θ_max = r/d.
            let sin2 = radius * radius / d2;
            sin2 / (1.0 + (1.0 - sin2).sqrt())
        } else {
            // The rim point y nearest the foot: |y − o| = s, a·(y − o) = near, cos θ = near/s.
            let s = h.hypot(q - radius);
            let near = (h * h + q * (q - radius)) / d;
            if near > 0.0 {
                // s − near = (s² − near²)/(s + near) = r² h²/(d² (s + near)).
                radius * radius * h * h / (d2 * s * (s + near))
            } else {
                (s - near) / s
            }
        };
        // A relative 1e-12 so that rim directions, rounded, stay inside.
        let one_minus_cos_max = (one_minus_cos_max * (1.0 + 1e-12)).min(2.0);
        (one_minus_cos_max > 0.0).then(|| Self {
            frame: Frame::from_normal(to_center / d),
            one_minus_cos_max,
        })
    }

    /// The cone's solid angle, `2π (1 − cos θ_max)`.
    pub fn solid_angle(&self) -> f64 {
        2.0 * PI * self.one_minus_cos_max
    }

    /// The cone's unit axis (towards the sphere's or the disk's centre).
    pub fn axis(&self) -> DVec3 {
        self.frame.n
    }

    /// `1 − cos θ_max` of the cone.
    pub fn one_minus_cos_max(&self) -> f64 {
        self.one_minus_cos_max
    }
}

impl Warp for DirectionCone {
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
            assert!(
                DirectionCone::of_sphere(on, center, radius).is_none(),
                "{on}"
            );
            assert!(
                DirectionCone::of_sphere(center + 0.5 * (on - center), center, radius).is_none()
            );
        }
        let outside = center + DVec3::new(0.0, 0.0, radius * (1.0 + 1e-3));
        assert!(DirectionCone::of_sphere(outside, center, radius).is_some());
    }

    /// A disk's cone against brute force: every rim point (4096 of them) and a ring
    /// inside are in it, and the widest of those rim points is on its edge to the rim's
    /// sampling (the cone is the narrowest about its axis); exact, `1 − d/√(d² + r²)`, from
    /// the axis.
    #[test]
    fn a_disk_cone_holds_the_disk_and_no_more() {
        let mut worst_gap = 0.0f64;
        for i in 0..400 {
            let g = |k: f64| ((i as f64 + 0.5) * k).fract();
            let center = DVec3::new(g(0.618) - 0.5, g(0.414) - 0.5, 2.0 * g(0.732));
            let normal = sample_uniform_sphere(DVec2::new(g(0.236), g(0.171)));
            let radius = 0.05 + 2.0 * g(0.309);
            let origin = 3.0 * (DVec3::new(g(0.577), g(0.707), g(0.866)) - 0.5);
            let Some(cone) = DirectionCone::of_disk(origin, center, normal, radius) else {
                assert!((center - origin).dot(normal).abs() <= OUTSIDE_MARGIN * radius);
                continue;
            };
            let f = Frame::from_normal(normal);
            let mut widest = 0.0f64;
            for k in 0..4096 {
                let (s, c) = (2.0 * PI * k as f64 / 4096.0).sin_cos();
                for scale in [1.0, 0.5] {
                    let p = center + scale * radius * (c * f.s + s * f.t);
                    let w = (p - origin).normalize();
                    assert!(
                        cone.pdf(&w) > 0.0,
                        "{origin} {center} {normal} {radius} {p}"
                    );
                    if scale == 1.0 {
                        widest = widest.max(0.5 * (w - cone.axis()).length_squared());
                    }
                }
            }
            worst_gap = worst_gap.max(1.0 - widest / cone.one_minus_cos_max());
            // Sibling: the cone of a disk 10 % smaller misses some rim point.
            if let Some(narrow) = DirectionCone::of_disk(origin, center, normal, 0.9 * radius) {
                let missed = (0..4096).any(|k| {
                    let (s, c) = (2.0 * PI * k as f64 / 4096.0).sin_cos();
                    let p = center + radius * (c * f.s + s * f.t);
                    narrow.pdf(&(p - origin).normalize()) == 0.0
                });
                assert!(missed, "{origin} {center} {normal} {radius}");
            }
        }
        // The sampled rim misses the exact widest point by at most an angle 2π/4096.
        assert!(worst_gap < 1e-4, "{worst_gap}");
        let (d, r) = (1.3, 0.7);
        let on_axis = DirectionCone::of_disk(DVec3::ZERO, DVec3::new(0.0, 0.0, d), -DVec3::Z, r);
        let exact = 1.0 - d / (d * d + r * r).sqrt();
        assert!((on_axis.unwrap().one_minus_cos_max() / exact - 1.0).abs() < 1e-9);
        assert!(DirectionCone::of_disk(DVec3::X, DVec3::ZERO, DVec3::Z, 1.0).is_none());
    }

    /// Where the closed form could cancel: just above the disk's interior (down to
    /// `2 · OUTSIDE_MARGIN · r`; nearer, `None`) and just off its axis. Against the widest
    /// rim point (the one nearest the origin's foot on the plane), measured directly: the
    /// cone holds it and every one of 4096 rim points, and exceeds it by at most 1e-9.
    #[test]
    fn a_disk_cone_is_exact_near_the_plane_and_the_axis() {
        let (center, normal, radius) = (DVec3::new(0.3, -0.2, 0.5), DVec3::new(0.0, 0.6, 0.8), 0.7);
        let f = Frame::from_normal(normal);
        let mut origins = Vec::new();
        for h in [1e-3, 1e-5, 2.0 * OUTSIDE_MARGIN, -1e-4] {
            for q in [0.0, 0.3, 0.9, 0.99] {
                origins.push((h * radius, q * radius));
            }
        }
        for h in [0.1, 1.0, 3.0] {
            for q in [1e-10, 1e-8, 1e-6] {
                origins.push((h, q * radius));
            }
        }
        for (h, q) in origins {
            let foot = center + q * f.s;
            let origin = foot + h * normal;
            let cone = DirectionCone::of_disk(origin, center, normal, radius)
                .unwrap_or_else(|| panic!("h {h} q {q}"));
            let nearest = if q > 0.0 {
                center + radius * f.s
            } else {
                center + radius * f.t
            };
            let w = (nearest - origin).normalize();
            let widest = 0.5 * (w - cone.axis()).length_squared();
            let omc = cone.one_minus_cos_max();
            assert!(
                omc >= widest && omc <= widest * (1.0 + 1e-9),
                "h {h} q {q}: {omc} vs {widest}"
            );
            for k in 0..4096 {
                let (s, c) = (2.0 * PI * k as f64 / 4096.0).sin_cos();
                let p = center + radius * (c * f.s + s * f.t);
                assert!(
                    cone.pdf(&(p - origin).normalize()) > 0.0,
                    "h {h} q {q} k {k}"
                );
            }
        }
        // Nearer the plane than OUTSIDE_MARGIN · r: no cone (a point on the disk, rounded).
        let on = center + 0.4 * f.s + 0.5 * OUTSIDE_MARGIN * radius * normal;
        assert!(DirectionCone::of_disk(on, center, normal, radius).is_none());
    }
}
