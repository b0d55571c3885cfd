//! Uniform points on a disk.

use super::{sin_cos_octant, Measure, Sampled, Warp};
use crate::space::Frame;
use glam::{DVec2, DVec3};
use std::f64::consts::{FRAC_PI_4, PI};

/// Uniform on the unit disk by the concentric map of Shirley & Chiu, "A Low Distortion
/// Map Between Disk and Square", JGT 2(3), 1997 (area-preserving up to the factor π/4).
#[inline]
pub fn sample_uniform_disk_concentric(u: DVec2) -> DVec2 {
    let a = 2.0 * u - DVec2::ONE;
    if a.x == 0.0 && a.y == 0.0 {
        return DVec2::ZERO;
    }
    // θ = φ, or θ = π/2 − φ (cos and sin swapped), with |φ| ≤ π/4.
    if a.x.abs() > a.y.abs() {
        let (s, c) = sin_cos_octant(FRAC_PI_4 * (a.y / a.x));
        a.x * DVec2::new(c, s)
    } else {
        let (s, c) = sin_cos_octant(FRAC_PI_4 * (a.x / a.y));
        a.y * DVec2::new(s, c)
    }
}

/// A disk of `radius` about `center` in the plane with unit `normal`, sampled uniformly
/// by area: density `1/(π r²)`.
#[derive(Clone, Copy, Debug)]
pub struct UniformDisk {
    pub center: DVec3,
    pub normal: DVec3,
    pub radius: f64,
}

impl UniformDisk {
    /// Density in area: `1/(π r²)` on the disk.
    pub fn area_pdf(&self) -> f64 {
        1.0 / (PI * self.radius * self.radius)
    }
}

impl Warp for UniformDisk {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::Area
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        let d = self.radius * sample_uniform_disk_concentric(u);
        let frame = Frame::from_normal(self.normal);
        Some(Sampled {
            value: self.center + frame.to_world(d.extend(0.0)),
            pdf: self.area_pdf(),
        })
    }
    fn pdf(&self, p: &DVec3) -> f64 {
        let local = Frame::from_normal(self.normal).to_local(*p - self.center);
        let in_plane = local.z.abs() <= 1e-9 * self.radius;
        if in_plane && local.truncate().length() <= self.radius {
            self.area_pdf()
        } else {
            0.0
        }
    }
}
