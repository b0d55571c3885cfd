//! A deliberately non-reciprocal BRDF that depends only on the outgoing direction:
//! `f_s(ωi → ωo) = ρ (m + 2)/(2π) |cos θo|ᵐ`.
//!
//! Energy-conserving for every `ωi`: `∫ f_s |cos θo| dσ(ωo) = ρ (m+2)/(2π) · 2π/(m+2) = ρ`.
//! Its adjoint `f_s*(ωi → ωo) = ρ (m+2)/(2π) |cos θi|ᵐ` differs unless `m = 0`
//! (then it is Lambertian), so `K* ≠ K`: `K 1 = ρ (m+2)/2 |cos θo|ᵐ` while `K* 1 = ρ`.

use super::{complete_sample, same_side, Bsdf, BsdfSample, Transport};
use crate::scene::check;
use crate::scene::error::SceneResult;
use crate::space::sample::{sample_cosine_hemisphere, sin_cos_turns};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutgoingLobe {
    albedo: f64,
    exponent: f64,
}

impl OutgoingLobe {
    /// Albedo `ρ ∈ [0, 1]`, exponent `m ∈ [0, 1000]`.
    pub fn new(albedo: f64, exponent: f64) -> SceneResult<Self> {
        Ok(Self {
            albedo: check::unit_interval("albedo ρ", albedo)?,
            exponent: check::within("lobe exponent m", exponent, 0.0, 1000.0, "[0, 1000]")?,
        })
    }

    pub fn rho(&self) -> f64 {
        self.albedo
    }
    pub fn exponent(&self) -> f64 {
        self.exponent
    }

    /// `(m+2)/(2π) |cos θ|ᵐ`: the lobe's shape, normalised in projected solid angle.
    fn lobe(&self, cos_theta: f64) -> f64 {
        (self.exponent + 2.0) / (2.0 * PI) * cos_theta.abs().powf(self.exponent)
    }
}

impl Bsdf for OutgoingLobe {
    fn eval(&self, wi: DVec3, wo: DVec3) -> f64 {
        if same_side(wi, wo) {
            self.albedo * self.lobe(wo.z)
        } else {
            0.0
        }
    }
    /// For `K*` (given `ωi`) draws `ωo` from the lobe itself, projected-solid-angle
    /// density `(m+2)/(2π) |cos θo|ᵐ` by `cos θo = u₀^(1/(m+2))`, `φ = 2π u₁` (the
    /// inversion of the Phong lobe, Lafortune & Willems 1994): weight `ρ`. For `K`
    /// (given `ωo`) `f_s` is constant in `ωi`: cosine-weighted.
    fn sample(&self, given: DVec3, u: DVec2, mode: Transport) -> Option<BsdfSample> {
        if given.z == 0.0 {
            return None;
        }
        let mut w = match mode {
            Transport::Radiance => sample_cosine_hemisphere(u),
            Transport::Importance => {
                let cos = u.x.powf(1.0 / (self.exponent + 2.0));
                let sin = (1.0 - cos * cos).max(0.0).sqrt();
                let (s, c) = sin_cos_turns(u.y);
                DVec3::new(sin * c, sin * s, cos)
            }
        };
        w.z = w.z.copysign(given.z);
        complete_sample(self, given, w, self.pdf(given, w, mode), mode)
    }

    fn pdf(&self, given: DVec3, sampled: DVec3, mode: Transport) -> f64 {
        if !same_side(given, sampled) {
            return 0.0;
        }
        match mode {
            Transport::Radiance => 1.0 / PI,
            Transport::Importance => self.lobe(sampled.z),
        }
    }

    fn albedo(&self, wi: DVec3) -> f64 {
        if wi.z != 0.0 {
            self.albedo
        } else {
            0.0
        }
    }
    fn is_reciprocal(&self) -> bool {
        self.exponent == 0.0 || self.albedo == 0.0
    }
    fn is_black(&self) -> bool {
        self.albedo == 0.0
    }
    fn name(&self) -> &'static str {
        "outgoing cosine-power lobe (non-reciprocal)"
    }
}
