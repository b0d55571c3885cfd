//! The local factors of a walk's weight, as one seam: the path and particle tracers are
//! generic over a [`Rules`] and always run with [`Exact`], whose methods are the
//! estimator's equations and compile to them (monomorphized, inlined: no branch, no
//! indirection). A planted-bug estimator ([`super::planted`]) runs the same walk with
//! rules of its own that get one factor wrong; nothing in the production walk knows of
//! it.
//!
//! `Rules` is public only in name (its module is private): no user can implement it.

use super::directions::Scatter;
use super::mis::Heuristic;
use crate::scene::bsdf::{BsdfSample, Transport};
use glam::{DVec2, DVec3};

/// The factors of the weights of a walk (Veach 1997, ch. 4, 9 and 10). Each default
/// method is the correct factor.
pub trait Rules {
    /// The receiver's `|cos θ|` in the geometry term `G = V cos θₓ cos θ_y / d²` of a
    /// connection (a light sample at a surface vertex, or a vertex joined to the sensor).
    #[inline(always)]
    fn connection_cosine(&self, cos: f64) -> f64 {
        cos
    }

    /// The density a sampled direction's contribution `f_s |cos θ| / p⊥` is divided by.
    #[inline(always)]
    fn divisor_pdf(&self, pdf: f64) -> f64 {
        pdf
    }

    /// What a path surviving Russian roulette with probability `q` is multiplied by: `1/q`
    /// (Arvo & Kirk 1990).
    #[inline(always)]
    fn survivor_factor(&self, q: f64) -> f64 {
        1.0 / q
    }

    /// The MIS weight `w(p_this, p_other)` of the next-event sample (a light sample, or
    /// a connection to the sensor), by `h` (Veach 1997, eqs. 9.4 and 9.6).
    #[inline(always)]
    fn next_event_weight(&self, h: &Heuristic, p_this: f64, p_other: f64) -> f64 {
        h.weight(p_this, p_other)
    }

    /// The MIS weight of what the sampled direction found (emission for paths, the
    /// sensor for particles), by the same `h` as the next event's, so the two sum to 1.
    #[inline(always)]
    fn found_weight(&self, h: &Heuristic, p_this: f64, p_other: f64) -> f64 {
        h.weight(p_this, p_other)
    }

    /// With next-event estimation but no MIS, the weight of what the sampled direction
    /// found: 0 where the next event could have drawn it (it counted it), 1 elsewhere.
    #[inline(always)]
    fn found_after_next_event(&self, next_event_could_draw_it: bool) -> f64 {
        if next_event_could_draw_it {
            0.0
        } else {
            1.0
        }
    }

    /// The adjoint BSDF `f_s*(ω_n → ω_c) = f_s(ω_c → ω_n)` that scatters importance
    /// (operator-formulation note, "adjoints"; Veach 1997, ch. 5).
    #[inline(always)]
    fn adjoint_bsdf(&self, at: &Scatter<'_>, wn: DVec3, wc: DVec3) -> f64 {
        at.eval_adjoint(wn, wc)
    }

    /// The direction a walk scatters into at a vertex, drawn by the walk's direction
    /// sampler from the vertex's BSDF (`at`) given the fixed direction (`mode` as in
    /// [`crate::scene::bsdf::Bsdf::sample`]), with `f_s` (or, for a delta lobe, its mass)
    /// and `p⊥` (or the lobe's probability).
    #[inline(always)]
    fn scatter(
        &self,
        at: &Scatter<'_>,
        given: DVec3,
        u: DVec2,
        mode: Transport,
    ) -> Option<BsdfSample> {
        at.sample(given, u, mode)
    }

    /// The depth at which a walk limited to `max_depth` bounces stops scattering.
    #[inline(always)]
    fn depth_limit(&self, max_depth: usize) -> usize {
        max_depth
    }
}

/// The estimators' own rules: every factor as its equation says.
#[derive(Clone, Copy, Debug, Default)]
pub struct Exact;

impl Rules for Exact {}
