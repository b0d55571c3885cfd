//! A BSDF made of closures, for [`super::BsdfCheck`]: `eval(ωi, ωo) = f_s(ωi → ωo)`,
//! `sample(given, u, mode) → (direction, p⊥)` and `pdf(given, ω, mode) = p⊥`, with the
//! claims (reciprocity, energy conservation) stated by the caller. Its albedo is
//! `∫ f_s |cos θo| dσ(ωo)` by quadrature, so that only `≤ 1` is checked for it.

use super::quadrature::Rule;
use crate::scene::bsdf::{Bsdf, BsdfSample, Transport};
use glam::{DVec2, DVec3};
use std::fmt;

/// See the module docs; build with [`bsdf_from_fns`].
pub struct FnBsdf<E, S, P> {
    eval: E,
    sample: S,
    pdf: P,
    reciprocal: bool,
    conserves_energy: bool,
}

/// Wraps closures as a [`Bsdf`] that claims neither reciprocity nor energy conservation
/// (see [`FnBsdf::reciprocal`] and [`FnBsdf::conserving_energy`]).
pub fn bsdf_from_fns<E, S, P>(eval: E, sample: S, pdf: P) -> FnBsdf<E, S, P>
where
    E: Fn(DVec3, DVec3) -> f64 + Send + Sync,
    S: Fn(DVec3, DVec2, Transport) -> Option<(DVec3, f64)> + Send + Sync,
    P: Fn(DVec3, DVec3, Transport) -> f64 + Send + Sync,
{
    FnBsdf {
        eval,
        sample,
        pdf,
        reciprocal: false,
        conserves_energy: false,
    }
}

impl<E, S, P> FnBsdf<E, S, P> {
    /// Claims `f_s(ωi → ωo) = f_s(ωo → ωi)`.
    pub fn reciprocal(mut self) -> Self {
        self.reciprocal = true;
        self
    }
    /// Claims `ρ(ωi) ≤ 1` for every `ωi`.
    pub fn conserving_energy(mut self) -> Self {
        self.conserves_energy = true;
        self
    }
}

impl<E, S, P> fmt::Debug for FnBsdf<E, S, P> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FnBsdf")
            .field("reciprocal", &self.reciprocal)
            .field("conserves_energy", &self.conserves_energy)
            .finish_non_exhaustive()
    }
}

impl<E, S, P> Bsdf for FnBsdf<E, S, P>
where
    E: Fn(DVec3, DVec3) -> f64 + Send + Sync,
    S: Fn(DVec3, DVec2, Transport) -> Option<(DVec3, f64)> + Send + Sync,
    P: Fn(DVec3, DVec3, Transport) -> f64 + Send + Sync,
{
    fn eval(&self, wi: DVec3, wo: DVec3) -> f64 {
        (self.eval)(wi, wo)
    }
    fn sample(&self, given: DVec3, u: DVec2, mode: Transport) -> Option<BsdfSample> {
        let (direction, pdf) = (self.sample)(given, u, mode)?;
        (pdf > 0.0).then(|| BsdfSample {
            direction,
            value: self.eval_pair(given, direction, mode),
            pdf,
            delta: false,
        })
    }
    fn pdf(&self, given: DVec3, sampled: DVec3, mode: Transport) -> f64 {
        (self.pdf)(given, sampled, mode)
    }
    fn albedo(&self, wi: DVec3) -> f64 {
        Rule::new(24, 4).integrate_sphere(|wo| (self.eval)(wi, wo) * wo.z.abs())
    }
    fn is_reciprocal(&self) -> bool {
        self.reciprocal
    }
    fn conserves_energy(&self) -> bool {
        self.conserves_energy
    }
    fn name(&self) -> &'static str {
        "BSDF from closures"
    }
}
