//! Points of `M` and rays spawned from them without self-intersection.
//!
//! A spawned ray starts at `x + s ε n` where `s = sign(n·ω)` and `ε` is the shape's bound
//! on the error of `x` along `n` (a few hundred ulps of the point's magnitude; Wächter &
//! Binder, Ray Tracing Gems 2019, ch. 6). Because hit points are re-projected onto their
//! surface, `ε` does not depend on where the ray that found the point came from.

use super::shape::{max_abs, offset_bound, ShapeHit, ShapePoint};
use crate::space::Ray;
use glam::DVec3;

/// Index of a primitive in its [`crate::scene::Scene`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PrimitiveId(pub usize);

/// A point `x ∈ M` with its geometric normal `n(x)` (the primitive's orientation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    pub point: DVec3,
    pub normal: DVec3,
    /// Bound on the error of `point` along `normal`; spawned rays start this far off.
    pub error: f64,
    pub primitive: PrimitiveId,
}

/// The result of ray casting `x_M(x, ω)`: the first surface point and its distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub t: f64,
    pub surface: SurfacePoint,
}

impl SurfacePoint {
    #[inline]
    pub fn from_shape(p: ShapePoint, primitive: PrimitiveId) -> Self {
        Self {
            point: p.point,
            normal: p.normal,
            error: p.error,
            primitive,
        }
    }

    /// The origin offset to the side of the surface that `direction` leaves into.
    #[inline]
    fn offset_origin(&self, direction: DVec3) -> DVec3 {
        self.offset_by(direction, self.error)
    }

    /// The point moved by `offset` along `±normal`, to the side `direction` leaves into.
    #[inline]
    fn offset_by(&self, direction: DVec3, offset: f64) -> DVec3 {
        let side = if self.normal.dot(direction) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        self.point + (side * offset) * self.normal
    }

    /// A ray leaving the surface along `direction` (normalised here, before the side is
    /// chosen, so that the side agrees with the direction the ray carries).
    #[inline]
    pub fn spawn(&self, direction: DVec3) -> Ray {
        self.spawn_unit(direction.normalize())
    }

    /// [`SurfacePoint::spawn`] for a `direction` that is already unit (to rounding: a
    /// unit local vector rotated by an orthonormal frame), which is taken as it is.
    #[inline]
    pub fn spawn_unit(&self, direction: DVec3) -> Ray {
        debug_assert!(
            (direction.length_squared() - 1.0).abs() < 1e-9,
            "not unit: {direction}"
        );
        Ray {
            origin: self.offset_origin(direction),
            direction,
        }
    }

    /// A ray towards `target` and the `t_max` that stops short of the target's surface:
    /// for visibility tests `V(x, y)`.
    ///
    /// The ray runs from the offset origin straight to the offset end (not parallel to
    /// `target − self`): aimed from the un-offset point, a ray whose origin offset exceeds
    /// the target's would cross the target's surface before `t_max`.
    ///
    /// The end is offset by the larger of the target's own error bound and the rounding
    /// of the segment itself, [`offset_bound`] of `|o|∞ + |y − x|`: the target's surface is
    /// found along the ray at a `t` computed from the ray's origin, whose error grows with
    /// the origin's coordinates and the distance travelled, not with the target's
    /// coordinates. (A receiver of radius 1e-3 at the origin, seen from a wall 1 away,
    /// has an error bound of 1e-17 and hid itself from 9–23 % of connections; issue 11.)
    pub fn spawn_to(&self, target: &SurfacePoint) -> (Ray, f64) {
        let ray = self.spawn(target.point - self.point);
        let segment = offset_bound(max_abs(ray.origin) + (target.point - self.point).length());
        let end = target.offset_by(-ray.direction, target.error.max(segment));
        let d = end - ray.origin;
        let t_max = d.length();
        if t_max == 0.0 || t_max.is_nan() {
            return (ray, 0.0);
        }
        (
            Ray {
                origin: ray.origin,
                direction: d / t_max,
            },
            t_max,
        )
    }
}

impl Hit {
    #[inline]
    pub fn from_shape(h: ShapeHit, primitive: PrimitiveId) -> Self {
        Self {
            t: h.t,
            surface: SurfacePoint::from_shape(h.at, primitive),
        }
    }
}
