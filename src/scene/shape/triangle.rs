//! A triangle `(v₀, v₁, v₂)`; normal `(v₁ − v₀) × (v₂ − v₀)` normalised.

use super::plane::Plane;
use super::{max_abs, Shape, ShapeHit, ShapePoint};
use crate::scene::check;
use crate::scene::error::SceneResult;
use crate::space::sample::{sample_uniform_triangle, SphericalTriangle, Subtended};
use crate::space::Ray;
use glam::{DVec2, DVec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    v: [DVec3; 3],
    d1: DVec3,
    d2: DVec3,
    area: f64,
    plane: Plane,
}

impl Triangle {
    pub fn new(v0: DVec3, v1: DVec3, v2: DVec3) -> SceneResult<Self> {
        let v0 = check::finite_vector("vertex v₀", v0)?;
        let v1 = check::finite_vector("vertex v₁", v1)?;
        let v2 = check::finite_vector("vertex v₂", v2)?;
        let (e1, e2) = (v1 - v0, v2 - v0);
        let cross = e1.cross(e2);
        let len = cross.length();
        check::positive(
            "triangle area |e₁ × e₂|/2",
            if len > 1e-12 * e1.length() * e2.length() {
                0.5 * len
            } else {
                0.0
            },
        )?;
        let n = cross / len;
        let d1 = e2.cross(n) / e1.dot(e2.cross(n));
        let d2 = n.cross(e1) / e2.dot(n.cross(e1));
        let scale = max_abs(v0).max(max_abs(v1)).max(max_abs(v2));
        Ok(Self {
            v: [v0, v1, v2],
            d1,
            d2,
            area: 0.5 * len,
            plane: Plane::through(v0, n, scale),
        })
    }

    pub fn vertices(&self) -> [DVec3; 3] {
        self.v
    }
    pub fn normal(&self) -> DVec3 {
        self.plane.n
    }
}

impl Shape for Triangle {
    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<ShapeHit> {
        let (t, p) = self.plane.intersect(ray, t_max)?;
        let d = p - self.v[0];
        let (b1, b2) = (d.dot(self.d1), d.dot(self.d2));
        if b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0 {
            Some(ShapeHit {
                t,
                at: self.plane.point(p),
            })
        } else {
            None
        }
    }

    fn area(&self) -> f64 {
        self.area
    }

    fn project(&self, p: DVec3) -> ShapePoint {
        self.plane.point(self.plane.project(p))
    }

    fn plane(&self) -> Option<Plane> {
        Some(self.plane)
    }

    fn sample_area(&self, u: DVec2) -> ShapePoint {
        let b = sample_uniform_triangle(u);
        self.project(b.x * self.v[0] + b.y * self.v[1] + b.z * self.v[2])
    }

    /// Arvo's spherical triangle; `None` from within rounding of the plane or below
    /// [`crate::space::sample::MIN_TRIANGLE_SOLID_ANGLE`] (sample by area there).
    fn solid_angle_sampler(&self, from: DVec3) -> Option<Subtended> {
        SphericalTriangle::new(from, self.v[0], self.v[1], self.v[2]).map(Subtended::Triangle)
    }

    fn name(&self) -> &'static str {
        "triangle"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_inside_only() {
        let tri = Triangle::new(DVec3::ZERO, DVec3::X, DVec3::Y).unwrap();
        assert_eq!(tri.normal(), DVec3::Z);
        assert!((tri.area() - 0.5).abs() < 1e-15);
        let down = -DVec3::Z;
        assert!(tri
            .intersect(&Ray::new(DVec3::new(0.2, 0.2, 1.0), down), 9.0)
            .is_some());
        assert!(tri
            .intersect(&Ray::new(DVec3::new(0.6, 0.6, 1.0), down), 9.0)
            .is_none());
        let e = Triangle::new(DVec3::ZERO, DVec3::X, DVec3::X).unwrap_err();
        assert_eq!(
            e.to_string(),
            "triangle area |e₁ × e₂|/2 = 0 is outside (0, ∞)"
        );
    }
}
