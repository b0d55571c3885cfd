//! Russian roulette (Arvo & Kirk, "Particle Transport and Image Synthesis", SIGGRAPH
//! 1990; Veach 1997, §2.5.3): from bounce `start_depth` on, a path survives with
//! probability `q` and its weight is divided by `q`, which keeps it unbiased.
//!
//! Variance: in a furnace of albedo `ρ` each survived step multiplies the second moment
//! by `ρ²/q`; a rule with `q ≤ ρ²` makes it infinite. Both throughput rules keep it
//! finite: `q = min(1, β)` (pbrt-v4, §13.1.6; `β` the path throughput relative to its
//! start weight) and the default, `q = min(1, β/t)` with `t = 0.1` from the first bounce
//! ([`ThresholdSurvival`]). Once the throughput is below `t` a survivor leaves with
//! `β/q = t`, so each step multiplies the second moment by `ρ²/ρ = ρ < 1`; before that
//! `q = 1` and each bounce's factor is at most the albedo (≤ 1): in every scene furnace
//! has (diffuse albedo < 1, or a closed all-albedo-1 scene refused as endless) the
//! second moment is finite. Why the default (measured with
//! `scripts/side_by_side/roulette_scan.py`): in the furnace sphere at ρ = 0.5 and 0.9 it
//! is 18–27× and 26–38× as efficient (`1/(σ² t)`) as `q = min(1, β)` from bounce 3, for
//! 1.7× and 2.9× the CPU time a path (the survivors keep weight `t`, not 1: far smaller
//! and less skewed values for a few more bounces); under a disk light over a plane (paths
//! rarely get below `t`) it is the same. Light tracing with connections keeps the same
//! default, since the best threshold there depends on the sensor (`roulette_scan.py …
//! particle`, 300k samples, 3 reps, connect and both MIS heuristics alike): through a
//! 1×1 camera of fov 90 in the furnace sphere, which a sixth of the connections reach,
//! `t = 0.3` is 1.29–1.38× (ρ = 0.5) and 1.02–1.20× (ρ = 0.9) as efficient as `t = 0.1`,
//! and `q = min(1, β)` from bounce 3 is 1.25–1.48× and 0.66–0.81×; but to an irradiance
//! meter on the whole sphere, which every connection reaches, `t = 0.3` is 0.14–0.17×
//! and `q = min(1, β)` from bounce 3 is 0.05× (ρ = 0.5) and 0.03× (ρ = 0.9). Under the
//! disk light all three are alike.
//!
//! Since the best `t` depends on the sensor, [`ChosenThreshold`] leaves it to each job:
//! a pilot ([`super::tuning`]) keeps the candidate of least variance × cost. It picks
//! `t = 1` through that camera, `t ≤ 0.1` for the whole-sphere meter, and `t = 0.003` for
//! path tracing in the furnace sphere, whose NEE and BSDF estimates are nearly the
//! same at every vertex, so that a deep path costs little variance.

use super::estimate::Diagnostic;
use crate::scene::Scene;
use crate::sealed::Only;
use glam::DVec3;
use std::fmt::Debug;
use std::sync::Arc;

/// A survival rule: `q ∈ [0, 1]`.
pub trait SurvivalRule: Send + Sync + Debug {
    /// Survival probability of a path of relative throughput `throughput` that has
    /// scattered `depth` times.
    fn survival(&self, throughput: f64, depth: usize) -> f64;
    /// The survival probability the rule settles at in a furnace whose every bounce
    /// multiplies the throughput by `factor`, for the variance check (`q > factor²`).
    fn steady_survival(&self, factor: f64) -> f64;
    fn name(&self) -> String;
    /// Whether a job's pilot should choose the rule's threshold ([`ChosenThreshold`]
    /// before the choice); `false` for a rule that is fixed.
    fn chosen_per_job(&self) -> bool {
        false
    }
    /// The threshold `t` where the rule is one of the crate's weight windows
    /// `q = min(1, β/t)` ([`window_survival`]): the walk then applies that formula and
    /// never calls [`SurvivalRule::survival`]. Sealed ([`crate::sealed`]): no other rule
    /// can claim it.
    #[doc(hidden)]
    fn window(&self, _: Only) -> Option<f64> {
        None
    }
}

/// The weight window's survival `q = min(1, β/t)` (clamped to `[0, 1]`): the rule of
/// [`ThroughputSurvival`] (`t = 1`), [`ThresholdSurvival`] and [`ChosenThreshold`].
#[inline(always)]
pub(crate) fn window_survival(throughput: f64, threshold: f64) -> f64 {
    (throughput / threshold).clamp(0.0, 1.0)
}

/// `q = min(1, β)`: finite variance whenever every per-bounce factor is < 1.
#[derive(Clone, Copy, Debug, Default)]
pub struct ThroughputSurvival;

impl SurvivalRule for ThroughputSurvival {
    fn survival(&self, throughput: f64, _depth: usize) -> f64 {
        window_survival(throughput, 1.0)
    }
    fn steady_survival(&self, factor: f64) -> f64 {
        factor.min(1.0)
    }
    fn name(&self) -> String {
        "q = min(1, β)".into()
    }
    fn window(&self, _: Only) -> Option<f64> {
        Some(1.0)
    }
}

/// `q = min(1, β/t)`: a weight window with a constant expected contribution (Vorba &
/// Křivánek, "Adjoint-Driven Russian Roulette and Splitting", SIGGRAPH 2016, with the
/// adjoint taken constant): a path is played only once its throughput falls below `t`,
/// and a survivor keeps weight `t`, not 1, so the estimator's largest values (and its
/// skewness) stay small. In a furnace of factor `f` it settles at `q = f` with the
/// survivors at weight `t`: each step multiplies the second moment by `f²/f = f < 1`.
#[derive(Clone, Copy, Debug)]
pub struct ThresholdSurvival {
    /// The throughput `t ∈ (0, 1]` below which roulette is played (`t = 1`: `q = min(1, β)`).
    pub threshold: f64,
}

impl SurvivalRule for ThresholdSurvival {
    fn survival(&self, throughput: f64, _depth: usize) -> f64 {
        window_survival(throughput, self.threshold)
    }
    fn steady_survival(&self, factor: f64) -> f64 {
        factor.min(1.0)
    }
    fn name(&self) -> String {
        format!("q = min(1, β/{})", self.threshold)
    }
    fn window(&self, _: Only) -> Option<f64> {
        Some(self.threshold)
    }
}

/// `q = min(1, β/t)` with `t` chosen for each job (scene and sensor) by a pilot among
/// [`super::THRESHOLD_CANDIDATES`] (`src/estimators/tuning.rs`): the threshold of
/// [`ThresholdSurvival`] that makes the job most efficient. Until it is chosen (an estimator sampled outside a job) `t` is the
/// default, 0.1; the variance is finite for every `t ∈ (0, 1]`, as for
/// [`ThresholdSurvival`].
#[derive(Clone, Copy, Debug)]
pub struct ChosenThreshold {
    /// The threshold in use, in `(0, 1]`.
    threshold: f64,
    /// Whether a pilot chose it (`false`: the default, waiting for a job's pilot).
    chosen: bool,
    /// After how many candidates the pilots' vertex budget stopped the search, if it did.
    cut_after: Option<usize>,
}

impl ChosenThreshold {
    /// Before a job's pilot: `t = 0.1`.
    pub const UNCHOSEN: ChosenThreshold = ChosenThreshold {
        threshold: RussianRoulette::DEFAULT_THRESHOLD,
        chosen: false,
        cut_after: None,
    };

    /// The rule a pilot chose, `t` one of [`super::THRESHOLD_CANDIDATES`], the search
    /// cut short by the pilots' vertex budget after `cut_after` candidates, if it was.
    pub(crate) fn chosen(threshold: f64, cut_after: Option<usize>) -> Self {
        debug_assert!(threshold > 0.0 && threshold <= 1.0);
        ChosenThreshold {
            threshold,
            chosen: true,
            cut_after,
        }
    }

    /// The threshold in use.
    pub fn threshold(&self) -> f64 {
        self.threshold
    }

    /// Whether a job's pilot chose it.
    pub fn is_chosen(&self) -> bool {
        self.chosen
    }

    /// The fixed rule of the same threshold.
    #[inline]
    fn as_fixed(&self) -> ThresholdSurvival {
        ThresholdSurvival {
            threshold: self.threshold,
        }
    }
}

impl SurvivalRule for ChosenThreshold {
    fn survival(&self, throughput: f64, depth: usize) -> f64 {
        self.as_fixed().survival(throughput, depth)
    }
    fn steady_survival(&self, factor: f64) -> f64 {
        self.as_fixed().steady_survival(factor)
    }
    fn name(&self) -> String {
        if self.chosen {
            let cut = self.cut_after.map_or(String::new(), |k| {
                format!(" (of the first {k} candidates: the pilots' vertex budget ran out)")
            });
            format!(
                "q = min(1, β/{}), the threshold chosen for this job by a pilot{cut}",
                self.threshold
            )
        } else {
            format!(
                "q = min(1, β/t), t chosen for each job by a pilot (t = {} outside a job)",
                self.threshold
            )
        }
    }
    fn chosen_per_job(&self) -> bool {
        !self.chosen
    }
    fn window(&self, _: Only) -> Option<f64> {
        Some(self.threshold)
    }
}

/// A constant survival probability `q`.
#[derive(Clone, Copy, Debug)]
pub struct ConstantSurvival {
    pub q: f64,
}

impl SurvivalRule for ConstantSurvival {
    fn survival(&self, _throughput: f64, _depth: usize) -> f64 {
        self.q
    }
    fn steady_survival(&self, _factor: f64) -> f64 {
        self.q
    }
    fn name(&self) -> String {
        format!("q = {}", self.q)
    }
}

/// When roulette starts and how paths survive it.
#[derive(Clone, Debug)]
pub struct RussianRoulette {
    /// Roulette is played after bounces `start_depth, start_depth + 1, …` (0: at once).
    pub start_depth: usize,
    pub rule: Arc<dyn SurvivalRule>,
}

impl Default for RussianRoulette {
    /// `q = min(1, β/0.1)` from the first bounce (see the module docs).
    fn default() -> Self {
        Self::new(
            Self::DEFAULT_START_DEPTH,
            ThresholdSurvival {
                threshold: Self::DEFAULT_THRESHOLD,
            },
        )
    }
}

impl RussianRoulette {
    /// The default rule's first bounce.
    pub const DEFAULT_START_DEPTH: usize = 1;
    /// The default rule's throughput threshold `t` of `q = min(1, β/t)`.
    pub const DEFAULT_THRESHOLD: f64 = 0.1;

    pub fn new(start_depth: usize, rule: impl SurvivalRule + 'static) -> Self {
        Self {
            start_depth,
            rule: Arc::new(rule),
        }
    }

    pub fn name(&self) -> String {
        format!(
            "roulette from bounce {} with {}",
            self.start_depth,
            self.rule.name()
        )
    }

    /// The largest per-bounce throughput factor of the scene's BSDFs under
    /// cosine-weighted or BSDF sampling: the directional albedo at normal incidence.
    pub fn per_bounce_factor(scene: &Scene) -> f64 {
        scene
            .primitives()
            .iter()
            .map(|p| p.bsdf.albedo(DVec3::Z))
            .fold(0.0, f64::max)
    }

    /// An [`Diagnostic::InfiniteVariance`] when the rule's steady survival is at or below
    /// the square of the scene's per-bounce factor.
    pub fn diagnose(&self, scene: &Scene) -> Option<Diagnostic> {
        let factor = Self::per_bounce_factor(scene);
        let q = self.rule.steady_survival(factor);
        (factor > 0.0 && q <= factor * factor && q < 1.0).then(|| Diagnostic::InfiniteVariance {
            rule: self.rule.name(),
            survival: q,
            factor,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::named::{furnace_sphere, AnalyticScene};

    #[test]
    fn default_rule_is_finite_and_low_constant_is_flagged() {
        let f = furnace_sphere(1.0, 1.0, 0.8).unwrap();
        let s = f.scene();
        assert_eq!(RussianRoulette::default().diagnose(s), None);
        assert_eq!(
            RussianRoulette::new(0, ConstantSurvival { q: 0.7 }).diagnose(s),
            None
        );
        let d = RussianRoulette::new(0, ConstantSurvival { q: 0.64 })
            .diagnose(s)
            .unwrap();
        assert!(d.to_string().contains("variance is infinite"), "{d}");
        assert!(RussianRoulette::new(0, ConstantSurvival { q: 0.5 })
            .diagnose(s)
            .is_some());
    }

    #[test]
    fn threshold_rule_plays_only_below_the_threshold_and_is_finite_up_to_albedo_one() {
        let r = ThresholdSurvival { threshold: 0.1 };
        assert_eq!(r.survival(0.5, 7), 1.0);
        assert_eq!(r.survival(0.1, 7), 1.0);
        assert!((r.survival(0.05, 7) - 0.5).abs() < 1e-15);
        assert_eq!(r.survival(0.0, 7), 0.0);
        // Finite variance for every albedo below 1 (steady q = ρ > ρ²) …
        for rho in [0.1, 0.5, 0.9, 0.99, 0.999] {
            let f = furnace_sphere(1.0, 1.0, rho).unwrap();
            assert_eq!(
                RussianRoulette::default().diagnose(f.scene()),
                None,
                "ρ = {rho}"
            );
        }
        // … and a lossless furnace never lets a path go (q = 1 at β = 1): endless.
        assert_eq!(r.steady_survival(1.0), 1.0);
    }
}
