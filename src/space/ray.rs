//! Rays `r = (x, ω)` of ray space `R = M × S²` (operator-formulation note, "Ray space").

use glam::DVec3;

/// A ray with origin `x` and unit direction `ω`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: DVec3,
    pub direction: DVec3,
}

impl Ray {
    /// A ray from `origin` along `direction`, which is normalised here.
    #[inline]
    pub fn new(origin: DVec3, direction: DVec3) -> Self {
        Self {
            origin,
            direction: direction.normalize(),
        }
    }

    /// The point `x + t ω`.
    #[inline]
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + t * self.direction
    }
}
