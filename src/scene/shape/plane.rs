//! The plane `n·p = c` shared by the planar primitives: intersection and projection.

use super::{max_abs, offset_bound, ShapePoint};
use crate::space::Ray;
use glam::DVec3;

/// A plane with unit normal `n` and offset `c = n·p₀`; `scale` is the magnitude of the
/// primitive's defining points, part of every error bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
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

    /// Whether [`Plane::project`] returns every point `(x, y, z)` with finite `x, y`
    /// unchanged, bit for bit: `n = (+0, +0, 1)` and `z = c ≠ 0`, or `z = +0` with `c = ±0`
    /// (then `n·p − c = +0` exactly, and `p − n·(+0) = p` even for `x = −0`).
    pub fn fixes_height(&self, z: f64) -> bool {
        let axis = self.n.x.to_bits() == 0 && self.n.y.to_bits() == 0 && self.n.z == 1.0;
        let on = if z != 0.0 {
            z.to_bits() == self.c.to_bits()
        } else {
            z.to_bits() == 0 && self.c == 0.0
        };
        axis && on
    }

    /// The shape point at `p` (on the plane): normal `n`, error bound
    /// `64 ε (|p|∞ + scale)` (the shapes' offset bound).
    #[inline]
    pub fn point(&self, p: DVec3) -> ShapePoint {
        ShapePoint {
            point: p,
            normal: self.n,
            error: offset_bound(max_abs(p) + self.scale),
        }
    }
}
