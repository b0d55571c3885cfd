//! The plane `n·p = c` shared by the planar primitives: intersection and projection.

use super::{max_abs, offset_bound, ShapePoint};
use crate::space::Ray;
use glam::DVec3;

/// A plane with unit normal `n` and offset `c = n·p₀`; `scale` is the magnitude of the
/// primitive's defining points, part of every error bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Plane {
    pub n: DVec3,
    pub c: f64,
    pub scale: f64,
}

impl Plane {
    pub fn through(p0: DVec3, n: DVec3, scale: f64) -> Self {
        Self {
            n,
            c: n.dot(p0),
            scale,
        }
    }

    /// `t` and the projected point where the ray crosses the plane, `t ∈ (0, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f64) -> Option<(f64, DVec3)> {
        let denom = self.n.dot(ray.direction);
        if denom == 0.0 {
            return None;
        }
        let t = (self.c - self.n.dot(ray.origin)) / denom;
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        Some((t, self.project(ray.at(t))))
    }

    /// Orthogonal projection onto the plane (removes the error of `o + t ω` along `n`).
    #[inline]
    pub fn project(&self, p: DVec3) -> DVec3 {
        p - self.n * (self.n.dot(p) - self.c)
    }

    #[inline]
    pub fn point(&self, p: DVec3) -> ShapePoint {
        ShapePoint {
            point: p,
            normal: self.n,
            error: offset_bound(max_abs(p) + self.scale),
        }
    }
}
