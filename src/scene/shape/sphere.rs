//! Spheres and spherical caps, seen from outside or inside.
//!
//! Intersection follows Haines, Günther & Akenine-Möller, "Precision Improvements for
//! Ray/Sphere Intersection" (Ray Tracing Gems 2019, ch. 7): the discriminant is
//! `R² − |f − (f·ω)ω|²` with `f = o − c`, and the two roots come from the stable
//! quadratic formula `q = −b − sign(b)√Δ`, `t = q` and `t = c/q`.
//!
//! From an origin near the sphere (`|f| ≤ 5R/4`: a point on it, as every spawned ray
//! of a walk inside or on a sphere has) the hit `o + tω` is kept as computed, with the
//! normal `±(p − c)/R` (no square root): the stable roots put it within a few ulps of
//! `|c|∞ + R` of the sphere, inside the offset bound. From farther away the sum
//! `o + tω` cancels digits of `|f|`, and the hit is re-projected onto the sphere.

use super::{max_abs, offset_bound, Orientation, Shape, ShapeHit, ShapePoint};
use crate::scene::check;
use crate::scene::error::SceneResult;
use crate::space::sample::{sample_uniform_cone, DirectionCone};
use crate::space::{Frame, Ray};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// The cap `{ c + R ω : ω·axis ≥ cos θ_max }` of a sphere (`cos θ_max = −1`: the whole
/// sphere), with normals outward or inward.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    center: DVec3,
    radius: f64,
    axis: DVec3,
    cos_theta_max: f64,
    orientation: Orientation,
    /// `±1/R` (the orientation's sign over the radius): `n = (p − c) · this`.
    normal_scale: f64,
    /// `1/|A|`.
    inv_area: f64,
    /// The offset bound of every point: [`offset_bound`] of `|c|∞ + R`.
    error: f64,
    /// Read once for [`Shape::sample_area`]: `1 − cos θ_max`, the orientation's sign, and
    /// whether the axis is `+z` (no rotation).
    one_minus_cos_max: f64,
    sign: f64,
    axis_is_z: bool,
    /// Read once for [`Shape::intersect`]: `R²` and the bound `(5/4)² R²` of a near origin.
    radius_sq: f64,
    near_sq: f64,
    /// `cos θ_max ≤ −1`: the whole sphere, every point in the cap.
    whole: bool,
    /// `(R (1 − 10⁻⁹))²` for the whole sphere (−1 for a cap): within it a point is
    /// [`Shape::encloses`]d, with a margin far above the rounding of a chord's ends.
    inner_sq: f64,
}

impl Sphere {
    /// The whole sphere of `radius` about `center`.
    pub fn new(center: DVec3, radius: f64, orientation: Orientation) -> SceneResult<Self> {
        Self::cap(center, radius, DVec3::Z, -1.0, orientation)
    }

    /// The cap of polar angle `θ_max` about `axis`, given by `cos θ_max ∈ [−1, 1)`.
    pub fn cap(
        center: DVec3,
        radius: f64,
        axis: DVec3,
        cos_theta_max: f64,
        orientation: Orientation,
    ) -> SceneResult<Self> {
        let center = check::finite_vector("centre c", center)?;
        let radius = check::length("radius R", radius)?;
        let cos_theta_max =
            check::within("cap cos θ_max", cos_theta_max, -1.0, 1.0 - 1e-12, "[−1, 1)")?;
        let axis = check::direction("cap axis", axis)?;
        Ok(Self {
            center,
            radius,
            axis,
            cos_theta_max,
            orientation,
            normal_scale: orientation.sign() / radius,
            inv_area: 1.0 / (2.0 * PI * radius * radius * (1.0 - cos_theta_max)),
            error: offset_bound(max_abs(center) + radius),
            one_minus_cos_max: 1.0 - cos_theta_max,
            sign: orientation.sign(),
            axis_is_z: axis == DVec3::Z,
            radius_sq: radius * radius,
            near_sq: 0.5625 * radius * radius,
            whole: cos_theta_max <= -1.0,
            inner_sq: if cos_theta_max <= -1.0 {
                let r = radius * (1.0 - 1e-9);
                r * r
            } else {
                -1.0
            },
        })
    }

    /// The point `c + R w` for the unit `w`, as a [`ShapePoint`] (its normal `±w`).
    #[inline]
    fn point_at(&self, w: DVec3) -> ShapePoint {
        ShapePoint {
            point: self.center + w * self.radius,
            normal: w * self.sign,
            error: self.error,
        }
    }

    pub fn center(&self) -> DVec3 {
        self.center
    }
    pub fn radius(&self) -> f64 {
        self.radius
    }
    pub fn axis(&self) -> DVec3 {
        self.axis
    }
    pub fn cos_theta_max(&self) -> f64 {
        self.cos_theta_max
    }
    pub fn orientation(&self) -> Orientation {
        self.orientation
    }

    /// Whether the point `p` on the sphere lies in the cap.
    fn in_cap(&self, p: DVec3) -> bool {
        self.whole || (p - self.center).dot(self.axis) >= self.radius * self.cos_theta_max
    }
}

impl Shape for Sphere {
    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<ShapeHit> {
        let f = ray.origin - self.center;
        let a = ray.direction.length_squared();
        // One division by `a` (1 to rounding for a unit direction), off the critical path.
        let inv_a = 1.0 / a;
        let b = f.dot(ray.direction);
        let perp = f - (b * inv_a) * ray.direction;
        let discriminant = a * (self.radius_sq - perp.length_squared());
        if discriminant < 0.0 {
            return None;
        }
        let c = f.length_squared() - self.radius_sq;
        let q = -b - discriminant.sqrt().copysign(b);
        let (mut t0, mut t1) = (q * inv_a, if q != 0.0 { c / q } else { q * inv_a });
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        // |f|² ≤ (5/4)² R²: the origin is on or next to the sphere.
        let near = c <= self.near_sq;
        let at = |t: f64| {
            let p = ray.at(t);
            if near {
                ShapePoint {
                    point: p,
                    normal: (p - self.center) * self.normal_scale,
                    error: self.error,
                }
            } else {
                self.project(p)
            }
        };
        if self.whole {
            // Every point is in the cap: the first root in range is the hit.
            let t = if t0 > 0.0 && t0 < t_max {
                t0
            } else if t1 > 0.0 && t1 < t_max {
                t1
            } else {
                return None;
            };
            return Some(ShapeHit { t, at: at(t) });
        }
        for t in [t0, t1] {
            if t > 0.0 && t < t_max {
                let at = at(t);
                if self.in_cap(at.point) {
                    return Some(ShapeHit { t, at });
                }
            }
        }
        None
    }

    fn pdf_area(&self) -> f64 {
        self.inv_area
    }

    fn area(&self) -> f64 {
        2.0 * PI * self.radius * self.radius * (1.0 - self.cos_theta_max)
    }

    fn project(&self, p: DVec3) -> ShapePoint {
        let d = p - self.center;
        let len = d.length();
        let outward = if len > 0.0 { d / len } else { self.axis };
        self.point_at(outward)
    }

    /// Uniform on the cap: a direction uniform in the cone `cos θ ≥ cos θ_max` about the
    /// axis (Archimedes: area on a sphere is uniform in `cos θ`).
    fn sample_area(&self, u: DVec2) -> ShapePoint {
        let w = sample_uniform_cone(u, self.one_minus_cos_max);
        // The frame of +z is the identity (Duff et al. 2017 at n = z): no rotation.
        let w = if self.axis_is_z {
            w
        } else {
            Frame::from_normal(self.axis).to_world(w)
        };
        self.point_at(w)
    }

    /// `|p − c|² < (R (1 − 10⁻⁹))²` on the whole sphere (a cap is not closed).
    #[inline]
    fn encloses(&self, p: DVec3) -> bool {
        (p - self.center).length_squared() < self.inner_sq
    }

    /// The cone of the sphere itself (exact: every direction in it hits the sphere).
    fn bounding_cone(&self, from: DVec3) -> Option<DirectionCone> {
        DirectionCone::of_sphere(from, self.center, self.radius)
    }

    fn name(&self) -> &'static str {
        if self.cos_theta_max <= -1.0 {
            "sphere"
        } else {
            "spherical cap"
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_from_outside_and_inside() {
        let s = Sphere::new(DVec3::new(0.0, 0.0, 5.0), 2.0, Orientation::Outward).unwrap();
        let h = s
            .intersect(&Ray::new(DVec3::ZERO, DVec3::Z), f64::INFINITY)
            .unwrap();
        assert!((h.t - 3.0).abs() < 1e-14);
        assert!((h.at.normal - -DVec3::Z).length() < 1e-14);
        let inside = Sphere::new(DVec3::ZERO, 2.0, Orientation::Inward).unwrap();
        let h = inside
            .intersect(&Ray::new(DVec3::ZERO, DVec3::X), f64::INFINITY)
            .unwrap();
        assert!((h.t - 2.0).abs() < 1e-14);
        assert!((h.at.normal - -DVec3::X).length() < 1e-14);
        assert!(s.intersect(&Ray::new(DVec3::ZERO, DVec3::X), 1e9).is_none());
        assert!(s.intersect(&Ray::new(DVec3::ZERO, DVec3::Z), 2.5).is_none());
    }

    #[test]
    fn cap_clips_and_far_root_is_found() {
        // Upper cap z ≥ 0 of the unit sphere; a ray from below the equator going up
        // through the missing lower half hits the cap from inside.
        let cap = Sphere::cap(DVec3::ZERO, 1.0, DVec3::Z, 0.0, Orientation::Outward).unwrap();
        let h = cap
            .intersect(
                &Ray::new(DVec3::new(0.0, 0.0, -3.0), DVec3::Z),
                f64::INFINITY,
            )
            .unwrap();
        assert!((h.t - 4.0).abs() < 1e-14);
        assert!((cap.area() - 2.0 * PI).abs() < 1e-14);
    }

    /// A whole sphere encloses points strictly inside it (with its margin), a cap none.
    #[test]
    fn whole_sphere_encloses_its_interior() {
        let s = Sphere::new(DVec3::new(1.0, 0.0, 0.0), 2.0, Orientation::Inward).unwrap();
        assert!(s.encloses(DVec3::new(1.0, 0.0, 0.0)));
        assert!(s.encloses(DVec3::new(2.9, 0.0, 0.0)));
        assert!(!s.encloses(DVec3::new(3.0, 0.0, 0.0)));
        assert!(!s.encloses(DVec3::new(1.0, 5.0, 0.0)));
        let cap = Sphere::cap(DVec3::ZERO, 1.0, DVec3::Z, 0.0, Orientation::Inward).unwrap();
        assert!(!cap.encloses(DVec3::ZERO));
    }

    #[test]
    fn bad_parameters_are_named() {
        let e = Sphere::new(DVec3::ZERO, 0.0, Orientation::Inward).unwrap_err();
        assert_eq!(
            e.to_string(),
            "radius R = 0 is outside [1e-100, 1e100] (a length whose square stays inside f64)"
        );
        let e = Sphere::cap(DVec3::ZERO, 1.0, DVec3::Z, 1.5, Orientation::Inward).unwrap_err();
        assert_eq!(e.to_string(), "cap cos θ_max = 1.5 is outside [−1, 1)");
        let e = Sphere::new(DVec3::new(f64::NAN, 0.0, 0.0), 1.0, Orientation::Inward).unwrap_err();
        assert!(e
            .to_string()
            .starts_with("centre c = [NaN, 0, 0] is not finite"));
    }
}
