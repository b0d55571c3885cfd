//! A flat disk; its normal gives the front side.

use super::plane::Plane;
use super::{max_abs, Shape, ShapeHit, ShapePoint};
use crate::scene::check;
use crate::scene::error::SceneResult;
use crate::space::sample::{sample_uniform_disk_concentric, DirectionCone};
use crate::space::{Frame, Ray};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// The disk `{ p : n·(p − c) = 0, |p − c| ≤ r }`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    center: DVec3,
    radius: f64,
    plane: Plane,
    /// The frame of the normal, built once for [`Shape::sample_area`].
    frame: Frame,
    /// `r²`, read once for [`Shape::intersect`].
    radius_sq: f64,
}

impl Disk {
    pub fn new(center: DVec3, normal: DVec3, radius: f64) -> SceneResult<Self> {
        let center = check::finite_vector("centre c", center)?;
        let normal = check::direction("normal n", normal)?;
        let radius = check::length("radius r", radius)?;
        Ok(Self {
            center,
            radius,
            plane: Plane::through(center, normal, max_abs(center) + radius),
            frame: Frame::from_normal(normal),
            radius_sq: radius * radius,
        })
    }

    pub fn center(&self) -> DVec3 {
        self.center
    }
    pub fn normal(&self) -> DVec3 {
        self.plane.n
    }
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl Shape for Disk {
    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<ShapeHit> {
        let (t, p) = self.plane.intersect(ray, t_max)?;
        if (p - self.center).length_squared() <= self.radius_sq {
            Some(ShapeHit {
                t,
                at: self.plane.point(p),
            })
        } else {
            None
        }
    }

    fn area(&self) -> f64 {
        PI * self.radius * self.radius
    }

    fn project(&self, p: DVec3) -> ShapePoint {
        self.plane.point(self.plane.project(p))
    }

    fn plane(&self) -> Option<Plane> {
        Some(self.plane)
    }

    fn sample_area(&self, u: DVec2) -> ShapePoint {
        let d = sample_uniform_disk_concentric(u) * self.radius;
        let f = &self.frame;
        self.project(self.center + d.x * f.s + d.y * f.t)
    }

    /// The narrowest cone about the direction to the centre that holds the disk
    /// ([`DirectionCone::of_disk`]); exact from points on its axis.
    fn bounding_cone(&self, from: DVec3) -> Option<DirectionCone> {
        DirectionCone::of_disk(from, self.center, self.plane.n, self.radius)
    }

    fn name(&self) -> &'static str {
        "disk"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_inside_misses_outside() {
        let d = Disk::new(DVec3::new(0.0, 0.0, 1.0), -DVec3::Z, 0.5).unwrap();
        let h = d
            .intersect(&Ray::new(DVec3::new(0.3, 0.0, 0.0), DVec3::Z), 10.0)
            .unwrap();
        assert!((h.t - 1.0).abs() < 1e-15 && h.at.normal == -DVec3::Z);
        assert!(d
            .intersect(&Ray::new(DVec3::new(0.6, 0.0, 0.0), DVec3::Z), 10.0)
            .is_none());
        let e = Disk::new(DVec3::ZERO, DVec3::ZERO, 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "normal n is a zero vector; it must have a length in (0, ∞)"
        );
    }
}
