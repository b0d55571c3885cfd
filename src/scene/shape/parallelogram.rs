//! A parallelogram `p₀ + a e₁ + b e₂`, `a, b ∈ [0, 1]`; normal `e₁ × e₂ / |e₁ × e₂|`.

use super::plane::Plane;
use super::{max_abs, Shape, ShapeHit, ShapePoint};
use crate::scene::check;
use crate::scene::error::SceneResult;
use crate::space::sample::{
    SphericalParallelogram, SphericalRectangle, Subtended, UniformParallelogram, Warp,
};
use crate::space::Ray;
use glam::{DVec2, DVec3};

/// A parallelogram (a rectangle when `e₁ ⟂ e₂`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parallelogram {
    corner: DVec3,
    e1: DVec3,
    e2: DVec3,
    /// Dual basis: `a = (p − p₀)·d₁`, `b = (p − p₀)·d₂` for `p` in the plane.
    d1: DVec3,
    d2: DVec3,
    area: f64,
    plane: Plane,
}

impl Parallelogram {
    pub fn new(corner: DVec3, e1: DVec3, e2: DVec3) -> SceneResult<Self> {
        let corner = check::finite_vector("corner p₀", corner)?;
        let e1 = check::finite_vector("edge e₁", e1)?;
        let e2 = check::finite_vector("edge e₂", e2)?;
        let cross = e1.cross(e2);
        let area = cross.length();
        let scale = max_abs(corner) + max_abs(e1) + max_abs(e2);
        // Degenerate when the edges are parallel to within rounding.
        check::positive(
            "parallelogram area |e₁ × e₂|",
            if area > 1e-12 * e1.length() * e2.length() {
                area
            } else {
                0.0
            },
        )?;
        let n = cross / area;
        let d1 = e2.cross(n) / e1.dot(e2.cross(n));
        let d2 = n.cross(e1) / e2.dot(n.cross(e1));
        Ok(Self {
            corner,
            e1,
            e2,
            d1,
            d2,
            area,
            plane: Plane::through(corner, n, scale),
        })
    }

    /// The same parallelogram with the opposite normal (edges swapped).
    pub fn flipped(&self) -> Self {
        Self::new(self.corner, self.e2, self.e1).expect("a valid parallelogram stays valid")
    }

    pub fn corner(&self) -> DVec3 {
        self.corner
    }
    pub fn edges(&self) -> (DVec3, DVec3) {
        (self.e1, self.e2)
    }
    pub fn normal(&self) -> DVec3 {
        self.plane.n
    }
    /// Corners in order `p₀, p₀+e₁, p₀+e₁+e₂, p₀+e₂` (counter-clockwise about the normal).
    pub fn vertices(&self) -> [DVec3; 4] {
        let p = self.corner;
        [p, p + self.e1, p + self.e1 + self.e2, p + self.e2]
    }

    /// Whether the edges are perpendicular (to 1e-12 relative): a rectangle.
    pub fn is_rectangle(&self) -> bool {
        self.e1.dot(self.e2).abs() <= 1e-12 * self.e1.length() * self.e2.length()
    }

    /// Parameters `(a, b)` of a point in the plane.
    pub fn coordinates(&self, p: DVec3) -> DVec2 {
        let d = p - self.corner;
        DVec2::new(d.dot(self.d1), d.dot(self.d2))
    }
}

impl Shape for Parallelogram {
    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<ShapeHit> {
        let (t, p) = self.plane.intersect(ray, t_max)?;
        let ab = self.coordinates(p);
        if (0.0..=1.0).contains(&ab.x) && (0.0..=1.0).contains(&ab.y) {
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
        let warp = UniformParallelogram {
            corner: self.corner,
            edge_u: self.e1,
            edge_v: self.e2,
        };
        let p = warp.sample(u).map_or(self.corner, |s| s.value);
        self.project(p)
    }

    /// A rectangle (edges perpendicular to 1e-12) by Ureña, Fajardo & King's spherical
    /// rectangle; any other parallelogram as two spherical triangles (Arvo). `None` from
    /// within rounding of the plane, or where the solid angle is too small for the map
    /// (a rectangle below [`crate::space::sample::MIN_RECTANGLE_SOLID_ANGLE`], a triangle below [`crate::space::sample::MIN_TRIANGLE_SOLID_ANGLE`]):
    /// there sampling by area serves.
    fn solid_angle_sampler(&self, from: DVec3) -> Option<Subtended> {
        if self.is_rectangle() {
            SphericalRectangle::new(from, self.corner, self.e1, self.e2).map(Subtended::Rectangle)
        } else {
            SphericalParallelogram::new(from, self.corner, self.e1, self.e2)
                .map(Subtended::Parallelogram)
        }
    }

    fn name(&self) -> &'static str {
        "parallelogram"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn skewed_parallelogram_bounds() {
        let p = Parallelogram::new(DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0)).unwrap();
        assert_eq!(p.normal(), DVec3::Z);
        assert!((p.area() - 1.0).abs() < 1e-15);
        let down = -DVec3::Z;
        assert!(p
            .intersect(&Ray::new(DVec3::new(1.9, 0.95, 1.0), down), 2.0)
            .is_some());
        assert!(p
            .intersect(&Ray::new(DVec3::new(0.1, 0.95, 1.0), down), 2.0)
            .is_none());
        assert_eq!(p.flipped().normal(), -DVec3::Z);
        let e = Parallelogram::new(DVec3::ZERO, DVec3::X, 2.0 * DVec3::X).unwrap_err();
        assert_eq!(
            e.to_string(),
            "parallelogram area |e₁ × e₂| = 0 is outside (0, ∞)"
        );
    }
}
