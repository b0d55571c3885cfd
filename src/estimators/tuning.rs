//! A job's choice of the roulette threshold `t` of `q = min(1, β/t)`
//! ([`super::ChosenThreshold`]): efficiency-aware roulette (Rath, Yazici, Slusallek et
//! al., "EARS: Efficiency-Aware Russian Roulette and Splitting", SIGGRAPH 2022) with one
//! job's statistics instead of a learned field. The efficiency of a job is `1/(V C)`,
//! its relative variance per sample `V = Σⱼ s²ⱼ / Σⱼ μⱼ²` (the relative error the study
//! reports) times its cost per sample `C`; EARS's optimum `q = β √(M₂ C / (V c))` (`M₂`,
//! `c`: the second moment and cost of what a vertex's future adds) depends on the sensor
//! as much as on the scene. A pinhole that a sixth of a particle's connections reach
//! sees Bernoulli contributions whose variance roulette hardly adds to (`t ≈ 1` is best),
//! an irradiance meter that every connection reaches sees nearly constant ones
//! (`t ≈ 0.1`). So the candidates of [`THRESHOLD_CANDIDATES`] are run by pilots of
//! [`TUNING_SAMPLES`] samples on the same stream (common random numbers: their
//! differences are less noisy than each), from the largest `t` (the cheapest pilot)
//! down, until two in a row do worse than the best so far (`V C` falls, then rises, as
//! `t` falls: `V` falls and `C` grows); the one of least `V C` is kept.
//!
//! The cost is counted, not timed: `C` is the paths a sample traces plus the vertices
//! they scatter from, the work that roulette removes. So the choice depends on the seed alone, and is the same
//! for every thread count and shard.

use super::rules::Rules;
use super::walk::Walk;
use super::{DirectionSampler, RussianRoulette, Splats, ThresholdSurvival};
use crate::runner::{Plan, Sampler};
use crate::scene::bsdf::{Bsdf, BsdfSample, Transport};
use crate::Generator;
use glam::{DVec2, DVec3};
use std::cell::Cell;

/// The thresholds a pilot chooses among, in the order it tries them (about
/// logarithmically spaced, `1` down to `0.003`).
pub const THRESHOLD_CANDIDATES: [f64; 9] = [1.0, 0.55, 0.3, 0.18, 0.1, 0.06, 0.03, 0.01, 0.003];

/// The search stops after this many candidates in a row worse than the best so far.
const WORSE_IN_A_ROW: usize = 2;

/// Samples the pilot runs per candidate (at most `9 × 4096` a job).
pub const TUNING_SAMPLES: u64 = 4096;

/// The estimator's own rules ([`super::rules::Exact`]), counting the vertices scattered
/// from: the pilot's cost.
#[derive(Default)]
pub(crate) struct Counting {
    scattered: Cell<u64>,
}

impl Rules for Counting {
    #[inline(always)]
    fn scatter(
        &self,
        directions: &dyn DirectionSampler,
        bsdf: &dyn Bsdf,
        given: DVec3,
        u: DVec2,
        mode: Transport,
    ) -> Option<BsdfSample> {
        self.scattered.set(self.scattered.get() + 1);
        directions.sample(bsdf, given, u, mode)
    }
}

/// One candidate's pilot: relative variance per sample, cost per sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Score {
    pub threshold: f64,
    pub relative_variance: f64,
    pub cost: f64,
}

impl Score {
    /// `V C`: the smaller, the sooner the job reaches a given relative error.
    pub fn work(&self) -> f64 {
        self.relative_variance * self.cost
    }
}

/// The pilots of the candidates for `walk`'s roulette (its start depth kept): each
/// candidate's walk made a tracer by `build`, sampled by `sample` from `seed` into
/// `measurements × terms` accumulators; a sample traces `paths` paths.
pub(crate) struct Pilot {
    pub measurements: usize,
    pub terms: usize,
    pub paths: usize,
    pub seed: u64,
}

impl Pilot {
    /// The scores of the candidates tried, in the order tried (see the module).
    pub fn scores<E>(
        &self,
        walk: &Walk,
        build: impl Fn(Walk) -> E,
        sample: impl Fn(&E, &Counting, &mut Generator, &mut Splats),
    ) -> Vec<Score> {
        let mut scores: Vec<Score> = Vec::new();
        let mut worse = 0;
        for &threshold in &THRESHOLD_CANDIDATES {
            let score = self.score(walk, threshold, &build, &sample);
            let improves = best(&scores).is_none_or(|b| score.work() < b.work());
            scores.push(score);
            worse = if improves { 0 } else { worse + 1 };
            if worse == WORSE_IN_A_ROW {
                break;
            }
        }
        scores
    }

    /// One candidate's pilot: `walk` with `q = min(1, β/threshold)` from its start depth.
    fn score<E>(
        &self,
        walk: &Walk,
        threshold: f64,
        build: &impl Fn(Walk) -> E,
        sample: &impl Fn(&E, &Counting, &mut Generator, &mut Splats),
    ) -> Score {
        let start_depth = walk
            .roulette
            .as_ref()
            .map_or(RussianRoulette::DEFAULT_START_DEPTH, |r| r.start_depth);
        let mut w = walk.clone();
        w.roulette = Some(RussianRoulette::new(
            start_depth,
            ThresholdSurvival { threshold },
        ));
        let tracer = build(w);
        let rules = Counting::default();
        let plan = Plan::new(self.seed, TUNING_SAMPLES);
        let mut splats = Splats::new(self.measurements, self.terms);
        for b in 0..plan.batch_count() {
            let mut rng = Generator::for_batch(Sampler::Pseudo, &plan, b);
            for _ in 0..plan.batch_len(b) {
                splats.begin();
                rng.next_sample();
                sample(&tracer, &rules, &mut rng, &mut splats);
                splats.end();
            }
        }
        let cells = splats.finish();
        let spread: f64 = cells.iter().map(|a| a.variance()).sum();
        let level: f64 = cells.iter().map(|a| a.mean() * a.mean()).sum();
        let broken = cells.iter().any(|a| a.non_finite() > 0);
        let vertices = self.paths as f64 * TUNING_SAMPLES as f64 + rules.scattered.get() as f64;
        Score {
            threshold,
            relative_variance: if broken { f64::NAN } else { spread / level },
            cost: vertices / TUNING_SAMPLES as f64,
        }
    }
}

/// The candidate of least work (of least cost among equals: an exact estimator's) among
/// those whose score is finite; `None` when there is none (every pilot saw only zeros,
/// or non-finite values).
pub(crate) fn best(scores: &[Score]) -> Option<Score> {
    scores
        .iter()
        .filter(|s| s.work().is_finite())
        .min_by(|a, b| {
            a.work()
                .total_cmp(&b.work())
                .then(a.cost.total_cmp(&b.cost))
        })
        .copied()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::estimators::{ChosenThreshold, Estimator, ParticleTracer, PathTracer, SurvivalRule};
    use crate::scene::named::{furnace_sphere, AnalyticScene};
    use crate::scene::PrimitiveId;
    use crate::sensors::{IrradianceMeter, PinholeCamera, Sensor};
    use glam::DVec3;

    fn efficient() -> Option<RussianRoulette> {
        Some(RussianRoulette::new(1, ChosenThreshold::UNCHOSEN))
    }

    fn chosen(name: &str) -> f64 {
        let rest = name.split("β/").nth(1).expect("a threshold in the name");
        rest[..rest.find(')').unwrap()].parse().unwrap()
    }

    /// The choice follows the sensor (the module's example): light tracing through a
    /// pinhole that a sixth of the connections reach keeps roulette's variance cheap
    /// (`t ≥ 0.55`), an irradiance meter on the whole sphere does not (`t ≤ 0.1`); the
    /// path tracer in this furnace (NEE's estimate nearly constant per vertex) goes
    /// deep. The same seed makes the same choice.
    #[test]
    fn the_pilot_chooses_by_the_sensor() {
        let f = furnace_sphere(1.0, 1.0, 0.5).unwrap();
        let scene = f.scene();
        let pinhole =
            PinholeCamera::new(DVec3::ZERO, DVec3::Z, DVec3::Y, 90f64.to_radians(), 1, 1).unwrap();
        let meter = IrradianceMeter::whole(scene, PrimitiveId(0)).unwrap();
        let lt = ParticleTracer::connect().with_roulette(efficient());
        let t = |e: &dyn Estimator, s: &dyn Sensor| chosen(&e.tuned(scene, s, 7).unwrap().name());
        assert!(t(&lt, &pinhole) >= 0.55, "{}", t(&lt, &pinhole));
        assert!(t(&lt, &meter) <= 0.1, "{}", t(&lt, &meter));
        assert_eq!(t(&lt, &pinhole), t(&lt, &pinhole));
        let pt = PathTracer::nee().with_roulette(efficient());
        assert!(t(&pt, &pinhole) <= 0.03, "{}", t(&pt, &pinhole));
    }

    /// A fixed rule has nothing to choose; an estimator outside a job runs at `t = 0.1`.
    #[test]
    fn only_a_rule_that_asks_is_tuned() {
        let f = furnace_sphere(1.0, 1.0, 0.5).unwrap();
        let meter = IrradianceMeter::whole(f.scene(), PrimitiveId(0)).unwrap();
        assert!(PathTracer::nee().tuned(f.scene(), &meter, 7).is_none());
        assert!(ParticleTracer::connect()
            .with_roulette(None)
            .with_max_depth(Some(3))
            .tuned(f.scene(), &meter, 7)
            .is_none());
        let r = ChosenThreshold::UNCHOSEN;
        assert!(r.chosen_per_job());
        assert_eq!(r.survival(0.05, 2), 0.5);
    }

    /// Scores: least work wins, ties go to the cheaper, non-finite scores never win.
    #[test]
    fn the_best_score_is_the_least_work() {
        let s = |threshold, relative_variance, cost| Score {
            threshold,
            relative_variance,
            cost,
        };
        let b = best(&[s(0.1, 2.0, 3.0), s(0.3, 1.0, 5.0), s(1.0, f64::NAN, 1.0)]).unwrap();
        assert_eq!(b.threshold, 0.3);
        let b = best(&[s(0.1, 0.0, 3.0), s(0.3, 0.0, 2.0)]).unwrap();
        assert_eq!(b.threshold, 0.3);
        assert!(best(&[s(0.1, f64::NAN, 1.0)]).is_none());
    }
}
