//! The Lambertian BRDF `f_s = ρ/π` (Lambert 1760; Veach 1997, §3.7): reciprocal, with
//! directional albedo `ρ` for every `ωi`.

use super::{cosine_direction_on_side, same_side, Bsdf, BsdfSample, Transport};
use crate::scene::check;
use crate::scene::error::SceneResult;
use glam::{DVec2, DVec3};
use std::f64::consts::FRAC_1_PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lambertian {
    albedo: f64,
}

impl Lambertian {
    /// Albedo `ρ ∈ [0, 1]`.
    pub fn new(albedo: f64) -> SceneResult<Self> {
        Ok(Self {
            albedo: check::unit_interval("albedo ρ", albedo)?,
        })
    }

    pub fn rho(&self) -> f64 {
        self.albedo
    }
}

impl Bsdf for Lambertian {
    fn eval(&self, wi: DVec3, wo: DVec3) -> f64 {
        if same_side(wi, wo) {
            self.albedo * FRAC_1_PI
        } else {
            0.0
        }
    }
    /// Cosine-weighted on the side of `given`: `f_s = ρ/π`, `p⊥ = 1/π` (what the
    /// default's `eval` and `pdf` give, without calling them).
    #[inline]
    fn sample(&self, given: DVec3, u: DVec2, _mode: Transport) -> Option<BsdfSample> {
        let w = cosine_direction_on_side(given, u)?;
        same_side(given, w).then_some(BsdfSample {
            direction: w,
            value: self.albedo * FRAC_1_PI,
            pdf: FRAC_1_PI,
            delta: false,
        })
    }
    fn albedo(&self, wi: DVec3) -> f64 {
        if wi.z != 0.0 {
            self.albedo
        } else {
            0.0
        }
    }
    fn is_reciprocal(&self) -> bool {
        true
    }
    fn as_lambertian(&self, _: crate::sealed::Only) -> Option<&Lambertian> {
        Some(self)
    }
    fn is_black(&self) -> bool {
        self.albedo == 0.0
    }
    fn name(&self) -> &'static str {
        "lambertian"
    }
}
