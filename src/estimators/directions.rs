//! How a path picks its next direction at a surface: a [`DirectionSampler`] returns the
//! direction, `f_s` for the pair it completes and its density in projected solid angle,
//! so the throughput is multiplied by `f_s / p⊥` (the "weight = f·cos/pdf" of a sample
//! in solid angle). Directions are local to the geometric normal's frame.

use crate::scene::bsdf::{
    complete_sample, cosine_direction_on_side, Bsdf, BsdfSample, Lambertian, Transport,
};
use crate::sealed::Only;
use crate::space::sample::cosine_hemisphere_projected_pdf;
use glam::{DVec2, DVec3};
use std::fmt::Debug;

pub trait DirectionSampler: Send + Sync + Debug {
    /// Draws the free direction given the fixed one (`ωi` given `ωo` for radiance, `ωo`
    /// given `ωi` for importance), with `f_s(ωi → ωo)` and `p⊥`.
    fn sample(
        &self,
        bsdf: &dyn Bsdf,
        given: DVec3,
        u: DVec2,
        mode: Transport,
    ) -> Option<BsdfSample>;
    /// `p⊥` of [`DirectionSampler::sample`] at `sampled`.
    fn pdf(&self, bsdf: &dyn Bsdf, given: DVec3, sampled: DVec3, mode: Transport) -> f64;
    fn name(&self) -> String;
    /// Whether it draws the directions of delta BSDFs ([`Bsdf::is_delta`]); one that
    /// does not returns nothing but zero-valued directions there.
    fn samples_deltas(&self) -> bool {
        false
    }
    /// Whether this is [`BsdfSampling`], whose directions and densities are the BSDF's
    /// own (so that a walk may call a built-in BSDF's directly, see [`Scatter`]). Sealed
    /// ([`crate::sealed`]): no other sampler can claim it.
    #[doc(hidden)]
    fn draws_from_the_bsdf(&self, _: Only) -> bool {
        false
    }
}

/// Uniform in projected solid angle on the side of the fixed direction (`p⊥ = 1/π`):
/// the lecture's version 0.1, weight `π f_s`. One hemisphere is the whole support of
/// every non-delta BSDF here (they reflect only); it never draws a delta BSDF's
/// directions ([`DirectionSampler::samples_deltas`] is false), so the tracers using it
/// do not apply to scenes with one.
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformProjected;

impl DirectionSampler for UniformProjected {
    fn sample(
        &self,
        bsdf: &dyn Bsdf,
        given: DVec3,
        u: DVec2,
        mode: Transport,
    ) -> Option<BsdfSample> {
        let w = cosine_direction_on_side(given, u)?;
        complete_sample(bsdf, given, w, self.pdf(bsdf, given, w, mode), mode)
    }
    fn pdf(&self, _bsdf: &dyn Bsdf, given: DVec3, sampled: DVec3, _mode: Transport) -> f64 {
        if given.z * sampled.z > 0.0 {
            cosine_hemisphere_projected_pdf(sampled.z.abs())
        } else {
            0.0
        }
    }
    fn name(&self) -> String {
        "uniform projected solid angle".into()
    }
}

/// The BSDF's own sampling routine ([`Bsdf::sample`] beside [`Bsdf::pdf`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct BsdfSampling;

impl DirectionSampler for BsdfSampling {
    fn sample(
        &self,
        bsdf: &dyn Bsdf,
        given: DVec3,
        u: DVec2,
        mode: Transport,
    ) -> Option<BsdfSample> {
        bsdf.sample(given, u, mode)
    }
    fn pdf(&self, bsdf: &dyn Bsdf, given: DVec3, sampled: DVec3, mode: Transport) -> f64 {
        bsdf.pdf(given, sampled, mode)
    }
    fn name(&self) -> String {
        "BSDF sampling".into()
    }
    fn samples_deltas(&self) -> bool {
        true
    }
    fn draws_from_the_bsdf(&self, _: Only) -> bool {
        true
    }
}

/// A walk's direction sampler at one vertex's BSDF, read once a vertex: with
/// [`BsdfSampling`] at the built-in [`Lambertian`] its sample, value and density are
/// called directly (they inline: pbrt-v4 dispatches its closed set of BSDFs by tag the
/// same way), anything else through the traits. The numbers are the same either way.
/// Public only in name, as [`super::rules::Rules`] is (its module is private).
#[derive(Clone, Copy, Debug)]
pub struct Scatter<'a> {
    directions: &'a dyn DirectionSampler,
    bsdf: &'a dyn Bsdf,
    lambertian: Option<Lambertian>,
    by_bsdf: bool,
}

impl<'a> Scatter<'a> {
    /// At a vertex whose BSDF is `bsdf`, by value in `lambertian` where it is the
    /// built-in one (`VertexInfo::lambertian`); `by_bsdf`: whether `directions` is
    /// [`BsdfSampling`] ([`DirectionSampler::draws_from_the_bsdf`], read once a path).
    #[inline(always)]
    pub(crate) fn new(
        directions: &'a dyn DirectionSampler,
        by_bsdf: bool,
        bsdf: &'a dyn Bsdf,
        lambertian: Option<Lambertian>,
    ) -> Self {
        Self {
            directions,
            bsdf,
            lambertian,
            by_bsdf,
        }
    }

    /// The vertex's BSDF.
    #[inline(always)]
    pub(crate) fn bsdf(&self) -> &'a dyn Bsdf {
        self.bsdf
    }

    /// [`DirectionSampler::sample`].
    #[inline(always)]
    pub(crate) fn sample(&self, given: DVec3, u: DVec2, mode: Transport) -> Option<BsdfSample> {
        match self.lambertian.filter(|_| self.by_bsdf) {
            Some(l) => l.sample(given, u, mode),
            None => self.directions.sample(self.bsdf, given, u, mode),
        }
    }

    /// [`DirectionSampler::pdf`].
    #[inline(always)]
    pub(crate) fn pdf(&self, given: DVec3, sampled: DVec3, mode: Transport) -> f64 {
        match self.lambertian.filter(|_| self.by_bsdf) {
            Some(l) => l.pdf(given, sampled, mode),
            None => self.directions.pdf(self.bsdf, given, sampled, mode),
        }
    }

    /// [`Bsdf::eval`].
    #[inline(always)]
    pub(crate) fn eval(&self, wi: DVec3, wo: DVec3) -> f64 {
        match &self.lambertian {
            Some(l) => l.eval(wi, wo),
            None => self.bsdf.eval(wi, wo),
        }
    }

    /// [`Bsdf::eval_adjoint`].
    #[inline(always)]
    pub(crate) fn eval_adjoint(&self, wi: DVec3, wo: DVec3) -> f64 {
        match &self.lambertian {
            Some(l) => l.eval_adjoint(wi, wo),
            None => self.bsdf.eval_adjoint(wi, wo),
        }
    }
}

#[cfg(test)]
mod tests {
    //! The three legs of a direction sampler, for every BSDF and both transports: the
    //! pdf it returns is its `pdf` there, the value it returns is `f_s` for the pair, and
    //! the mean weight `f_s/p⊥` (= `f_s cos/p_σ`) matches the quadrature of
    //! `∫ f_s |cos θ| dσ` over the sampled direction (the albedo `ρ(ωi)` for importance,
    //! `K 1` for radiance). Leg 3 at |z| < 4.5 with 20 000 samples, fixed seed.
    use super::*;
    use crate::scene::bsdf::{Lambertian, OutgoingLobe, ShadingNormalLambertian};
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64;
    use std::f64::consts::PI;

    fn dir(mu: f64, phi: f64) -> DVec3 {
        let s = (1.0 - mu * mu).max(0.0).sqrt();
        DVec3::new(s * phi.cos(), s * phi.sin(), mu)
    }

    /// `∫_{hemisphere of given} f |cos θ| dσ` by the midpoint rule in `(cos θ, φ)`.
    fn quadrature(bsdf: &dyn Bsdf, given: DVec3, mode: Transport) -> f64 {
        let n = 600;
        let mut sum = 0.0;
        for i in 0..n {
            let mu = (i as f64 + 0.5) / n as f64;
            for k in 0..n {
                let w = dir(mu.copysign(given.z), 2.0 * PI * (k as f64 + 0.5) / n as f64);
                sum += bsdf.eval_pair(given, w, mode) * mu;
            }
        }
        sum * 2.0 * PI / (n * n) as f64
    }

    #[test]
    fn three_legs() {
        let bsdfs: Vec<Box<dyn Bsdf>> = vec![
            Box::new(Lambertian::new(0.8).unwrap()),
            Box::new(OutgoingLobe::new(0.9, 3.0).unwrap()),
            Box::new(ShadingNormalLambertian::new(0.7, 0.4).unwrap()),
        ];
        let samplers: [&dyn DirectionSampler; 2] = [&UniformProjected, &BsdfSampling];
        let mut rng = Pcg64::seed_from_u64(3);
        for b in &bsdfs {
            for sampler in samplers {
                for mode in [Transport::Radiance, Transport::Importance] {
                    for given in [dir(0.9, 0.3), dir(0.35, 2.0), dir(-0.6, 4.0)] {
                        let exact = quadrature(b.as_ref(), given, mode);
                        let mut acc = crate::stats::Accumulator::new();
                        for _ in 0..20_000 {
                            let u = DVec2::new(rng.random(), rng.random());
                            let Some(s) = sampler.sample(b.as_ref(), given, u, mode) else {
                                acc.push(0.0);
                                continue;
                            };
                            let pdf = sampler.pdf(b.as_ref(), given, s.direction, mode);
                            assert!(
                                (s.pdf - pdf).abs() <= 1e-12 * pdf,
                                "leg 1: {} vs {pdf}",
                                s.pdf
                            );
                            let f = b.eval_pair(given, s.direction, mode);
                            assert!((s.value - f).abs() <= 1e-12 * f.abs(), "leg 2");
                            acc.push(s.value / s.pdf);
                        }
                        // Zero-variance cases (the lobe sampled by itself) are held to the
                        // quadrature's own accuracy, 1e-5.
                        let z = (acc.mean() - exact) / acc.std_error().max(1e-5 * exact);
                        assert!(
                            z.abs() < 4.5,
                            "{} / {} / {mode:?} / {given}: {} vs {exact} (z = {z})",
                            b.name(),
                            sampler.name(),
                            acc.mean()
                        );
                    }
                }
            }
        }
    }
}
