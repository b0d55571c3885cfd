//! Analytic primitives: the pieces of the surface `M` that rays are cast against.
//!
//! A new primitive implements [`Shape`]; nothing else needs editing. Every point a shape
//! returns (a hit or an area sample) carries a conservative bound on its distance from
//! the surface along the normal, from which spawned rays are offset (see
//! `scene::surface`).

mod aabox;
mod disk;
mod parallelogram;
mod plane;
mod single;
mod sphere;
mod triangle;

pub use aabox::AxisAlignedBox;
pub use disk::Disk;
pub use parallelogram::Parallelogram;
pub use plane::Plane;
pub use single::SinglePrecision;
pub use sphere::Sphere;
pub use triangle::Triangle;

use crate::space::sample::{DirectionCone, Subtended};
use crate::space::Ray;
use glam::{DVec2, DVec3};
use std::fmt::Debug;

/// Which side of a closed surface its normal points to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Orientation {
    /// Normals point away from the enclosed volume: the surface is seen from outside.
    Outward,
    /// Normals point into the enclosed volume: the surface is seen from inside.
    Inward,
}

impl Orientation {
    /// `+1` outward, `−1` inward.
    pub fn sign(self) -> f64 {
        match self {
            Orientation::Outward => 1.0,
            Orientation::Inward => -1.0,
        }
    }
}

/// A point on a shape: position, unit geometric normal (the shape's orientation) and a
/// bound on the position's error along the normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapePoint {
    pub point: DVec3,
    pub normal: DVec3,
    /// Offset along `±normal` that is certain to leave the surface's side.
    pub error: f64,
}

/// The first intersection of a ray with a shape, at parameter `t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeHit {
    pub t: f64,
    pub at: ShapePoint,
}

/// An analytic surface.
pub trait Shape: Send + Sync + Debug {
    /// The first intersection with `t ∈ (0, t_max)`, if any.
    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<ShapeHit>;
    /// Surface area `|A|`.
    fn area(&self) -> f64;
    /// The point of the surface nearest to `p` (for `p` on or next to it), with its
    /// normal and error bound.
    fn project(&self, p: DVec3) -> ShapePoint;
    /// A point distributed uniformly by area, from `u ∈ [0, 1)²`; its density with
    /// respect to area is [`Shape::pdf_area`].
    fn sample_area(&self, u: DVec2) -> ShapePoint;
    /// `1/|A|`, the area density of [`Shape::sample_area`].
    fn pdf_area(&self) -> f64 {
        1.0 / self.area()
    }
    /// A cone of directions from `from` that contains every direction towards the shape,
    /// for sampling it by solid angle (uniform in the cone; a direction that misses the
    /// shape carries nothing: Shirley, Wang & Zimmerman, TOG 15(1), 1996). `None` where
    /// the shape offers none (the default; a sphere from inside it, a disk from its
    /// plane).
    fn bounding_cone(&self, _from: DVec3) -> Option<DirectionCone> {
        None
    }
    /// Uniform sampling of the solid angle the shape subtends at `from`, where it offers
    /// it exactly (every direction hits the shape; density `1/Ω`): rectangles,
    /// parallelograms and triangles. `None` where the shape offers none (the default), or
    /// from points where the sampler does not hold (see each shape).
    fn solid_angle_sampler(&self, _from: DVec3) -> Option<Subtended> {
        None
    }
    /// The plane of a flat shape whose [`Shape::project`] is exactly
    /// `plane.point(plane.project(p))`, so that a caller may do it inline; `None` (the
    /// default) for any other shape.
    fn plane(&self) -> Option<Plane> {
        None
    }
    /// Whether `p` lies strictly inside this closed convex shape, so that no segment from
    /// a point of the shape to `p` meets the shape again (a chord meets a convex surface
    /// at its two ends only); `false` where that is not known (the default).
    fn encloses(&self, _p: DVec3) -> bool {
        false
    }
    /// Short name for reports.
    fn name(&self) -> &'static str;
}

/// Safety factor, in units of machine epsilon times magnitude, of the offset along the
/// normal that spawned rays start from. The computed hit point, once re-projected onto
/// the surface, lies within a few ulps of `max(|p|∞, shape size)` of it; 64 leaves a wide
/// margin (Wächter & Binder, "A Fast and Robust Method for Avoiding Self-Intersection",
/// Ray Tracing Gems 2019, ch. 6; pbrt-v4 §6.8.6 bounds the error the same way).
const OFFSET_ULPS: f64 = 64.0;

/// The offset bound for a point of magnitude `magnitude` (max-abs coordinate plus the
/// shape's own size and position).
#[inline]
pub(crate) fn offset_bound(magnitude: f64) -> f64 {
    OFFSET_ULPS * f64::EPSILON * magnitude
}

/// Largest absolute coordinate.
#[inline]
pub(crate) fn max_abs(v: DVec3) -> f64 {
    v.abs().max_element()
}
