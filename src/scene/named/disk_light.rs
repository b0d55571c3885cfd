//! A Lambertian plane under a parallel, coaxial disk light of radius `a` and radiance
//! `L0` at height `h`. At distance `r` from the axis the configuration factor is
//! `F = ½ (1 − (h² + r² − a²)/√((h² + r² + a²)² − 4a²r²))` (Howell's catalogue,
//! "differential planar element to a parallel disk, element off the axis"; in the
//! normalised `H = h/r`, `R = a/r` it reads `½(1 − (1 + H² − R²)/√((1 + H² + R²)² − 4R²))`),
//! and `E = π L0 F`. On the axis `F = a²/(a² + h²)`. The disk is black, so the plane's
//! light leaves after one bounce: `L = ρ E/π`.

use super::receiver::{Receiver, PLANE};
use super::AnalyticScene;
use crate::scene::bsdf::Black;
use crate::scene::check;
use crate::scene::emitter::DiffuseEmission;
use crate::scene::error::SceneResult;
use crate::scene::shape::Disk;
use crate::scene::{Primitive, PrimitiveId, Scene, SceneBuilder, SurfacePoint};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// The configuration factor from a point at distance `r` from the axis of a parallel
/// disk of radius `a` at height `h`. The root is the product
/// `√(h² + (r − a)²) √(h² + (r + a)²)` (no cancellation, no overflow), and where `X = h² + r² − a² ≥ 0`
/// the difference `1 − X/√·` as the quotient it equals, `F = 2a²h² / (√·(√· + X))` (from
/// `(√·)² − X² = 4a²h²`): far from the disk (`h ≫ a`) the difference of nearly equal terms
/// would otherwise lose every digit (`h = 10⁸`: `F = 0` for `a²/h²`).
pub fn disk_configuration_factor(a: f64, h: f64, r: f64) -> f64 {
    let root = h.hypot(r - a) * h.hypot(r + a);
    let x = h * h + r * r - a * a;
    if x >= 0.0 {
        let ah = a * h;
        2.0 * (ah / root) * (ah / (root + x))
    } else {
        0.5 * (1.0 - x / root)
    }
}

#[derive(Clone, Debug)]
pub struct PlaneUnderDisk {
    scene: Scene,
    receiver: Receiver,
    disk: Disk,
    radius: f64,
    height: f64,
    l0: f64,
}

impl PlaneUnderDisk {
    /// The receiving plane's id; the disk is `PrimitiveId(1)`.
    pub const PLANE: PrimitiveId = PLANE;

    /// Disk of `radius a > 0` at `height h > 0` above the origin, facing down, radiance
    /// `L0 ≥ 0`; plane of albedo `ρ ∈ [0, 1]` and half-size `s > 0`.
    pub fn new(
        radius: f64,
        height: f64,
        l0: f64,
        albedo: f64,
        half_size: f64,
    ) -> SceneResult<Self> {
        let receiver = Receiver::new(albedo, half_size)?;
        let height = check::length("disk height h", height)?;
        let disk = Disk::new(DVec3::new(0.0, 0.0, height), -DVec3::Z, radius)?;
        let mut b = SceneBuilder::new();
        b.add(receiver.primitive()?);
        b.add(Primitive::new(disk, Black).emitting(DiffuseEmission::new(l0)?));
        // Two surfaces facing each other cannot shadow one another.
        b.unoccluded(true);
        Ok(Self {
            scene: b.build()?,
            receiver,
            disk,
            radius,
            height,
            l0,
        })
    }

    pub fn light(&self) -> &Disk {
        &self.disk
    }

    pub fn l0(&self) -> f64 {
        self.l0
    }

    /// `E(p) = π L0 F(a, h, |p|)` at the point `p` of the plane.
    pub fn irradiance_at(&self, p: DVec2) -> f64 {
        PI * self.l0 * disk_configuration_factor(self.radius, self.height, p.length())
    }
}

impl AnalyticScene for PlaneUnderDisk {
    fn name(&self) -> &'static str {
        "plane under a disk light"
    }
    fn scene(&self) -> &Scene {
        &self.scene
    }
    fn radiance(&self, x: &SurfacePoint, direction: DVec3) -> Option<f64> {
        let e = || self.irradiance_at(x.point.truncate());
        Some(self.receiver.scene_radiance(&self.scene, x, direction, e))
    }
    fn bounce_radiance(&self, k: usize, x: &SurfacePoint, direction: DVec3) -> Option<f64> {
        let e = || self.irradiance_at(x.point.truncate());
        Some(
            self.receiver
                .bounce_radiance(k, &self.scene, x, direction, e),
        )
    }
    fn irradiance(&self, x: &SurfacePoint) -> Option<f64> {
        (x.primitive == PLANE).then(|| self.irradiance_at(x.point.truncate()))
    }
}
