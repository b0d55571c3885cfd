//! The receiving plane shared by the "plane under a light" scenes: the square
//! `[−s, s]² × {0}` with normal `+z` and Lambertian albedo `ρ`. It sees no other part
//! of itself, so its radiance is one bounce of the light: `L = ρ E / π`.

use crate::scene::bsdf::Lambertian;
use crate::scene::check;
use crate::scene::error::SceneResult;
use crate::scene::shape::Parallelogram;
use crate::scene::{Primitive, PrimitiveId, Scene, SurfacePoint};
use glam::DVec3;
use std::f64::consts::FRAC_1_PI;

/// The receiving plane's id in every "plane under a light" scene (it is added first).
pub(crate) const PLANE: PrimitiveId = PrimitiveId(0);

/// The plane's albedo and size, validated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Receiver {
    pub albedo: f64,
    pub half_size: f64,
}

impl Receiver {
    pub fn new(albedo: f64, half_size: f64) -> SceneResult<Self> {
        Ok(Self {
            albedo: check::unit_interval("plane albedo ρ", albedo)?,
            half_size: check::length("plane half-size s", half_size)?,
        })
    }

    pub fn primitive(&self) -> SceneResult<Primitive> {
        let s = self.half_size;
        Ok(Primitive::new(
            Parallelogram::new(
                DVec3::new(-s, -s, 0.0),
                DVec3::new(2.0 * s, 0.0, 0.0),
                DVec3::new(0.0, 2.0 * s, 0.0),
            )?,
            Lambertian::new(self.albedo)?,
        ))
    }

    /// `ρ E / π` upwards, 0 downwards (nothing lights the underside).
    pub fn radiance(&self, irradiance: f64, direction: DVec3) -> f64 {
        if direction.z > 0.0 {
            self.albedo * irradiance * FRAC_1_PI
        } else {
            0.0
        }
    }

    /// `L(x, ω)` in a scene of this plane and lights it cannot see itself in: the plane's
    /// one bounce `ρ E/π`, and `Le` on the lights. `irradiance` is `E` at `x` on the plane.
    pub fn scene_radiance(
        &self,
        scene: &Scene,
        x: &SurfacePoint,
        direction: DVec3,
        irradiance: impl FnOnce() -> f64,
    ) -> f64 {
        if x.primitive == PLANE {
            self.radiance(irradiance(), direction)
        } else {
            scene.le(x, direction)
        }
    }

    /// The `k`-bounce term `(Tᵏ Le)(x, ω)` of the same scene: `Le` at `k = 0`, the plane's
    /// one bounce at `k = 1`, nothing after.
    pub fn bounce_radiance(
        &self,
        k: usize,
        scene: &Scene,
        x: &SurfacePoint,
        direction: DVec3,
        irradiance: impl FnOnce() -> f64,
    ) -> f64 {
        match (k, x.primitive == PLANE) {
            (0, _) => scene.le(x, direction),
            (1, true) => self.radiance(irradiance(), direction),
            _ => 0.0,
        }
    }
}
