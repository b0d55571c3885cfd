//! A job's choice of the roulette threshold `t` of `q = min(1, β/t)`
//! ([`super::ChosenThreshold`]): efficiency-aware roulette (Rath, Yazici, Slusallek et
//! al., "EARS: Efficiency-Aware Russian Roulette and Splitting", SIGGRAPH 2022) with one
//! job's statistics instead of a learned field. The efficiency of a job is `1/(V C)`:
//! its relative variance per sample `V = maxⱼ s²ⱼ/μⱼ²` (the hardest value's, as the
//! study's relative standard error and the gate's per-value tests take it) times its
//! cost per sample `C`. EARS's optimum `q = β √(M₂ C / (V c))` (`M₂`, `c`: the second
//! moment and cost of what a vertex's future adds) depends on the sensor as much as on
//! the scene. A pinhole that a sixth of a particle's connections reach sees Bernoulli
//! contributions whose variance roulette hardly adds to (`t ≈ 1` is best), an
//! irradiance meter that every connection reaches sees nearly constant ones (`t ≈ 0.1`).
//! So the candidates of [`THRESHOLD_CANDIDATES`] are run by pilots of [`TUNING_SAMPLES`]
//! samples on the same stream (common random numbers: their differences are less noisy
//! than each), from the largest `t` (the cheapest pilot) down, until two in a row do
//! worse than the best so far (`V C` falls, then rises, as `t` falls: `V` falls and `C`
//! grows); the one of least `V C` is kept.
//!
//! The cost is counted, not timed: `C` is the paths a sample traces plus the vertices
//! they scatter from, the work that roulette removes. So the choice depends on the seed
//! alone, and is the same for every thread count and shard. The pilots together scatter
//! from at most [`TUNING_VERTICES`] vertices (a walk is cut there, and the search ends
//! with the candidates it finished, if at least two, and says so), and run only for
//! sensors of at most [`TUNING_CELLS`] values: 0.5–1 CPU-s at most in the analytic
//! scenes (vertices are counted, not rays: a scene of costlier rays costs more). The
//! pilots do not answer Ctrl-C; the job's sampling does.

use super::directions::Scatter;
use super::rules::Rules;
use super::walk::Walk;
use super::{RussianRoulette, Splats, ThresholdSurvival, TuningJob};
use crate::runner::{Plan, Sampler};
use crate::scene::bsdf::{BsdfSample, Transport};
use crate::sensors::Sensor;
use crate::Generator;
use glam::{DVec2, DVec3};
use std::cell::Cell;

/// The thresholds a pilot chooses among, in the order it tries them (about
/// logarithmically spaced, `1` down to `0.003`).
pub const THRESHOLD_CANDIDATES: [f64; 9] = [1.0, 0.55, 0.3, 0.18, 0.1, 0.06, 0.03, 0.01, 0.003];

/// The search stops after this many candidates in a row worse than the best so far.
const WORSE_IN_A_ROW: usize = 2;

/// Samples the pilot runs per candidate.
pub const TUNING_SAMPLES: u64 = 4096;

/// The vertices (paths started plus vertices scattered from) all of a job's pilots may
/// visit together: 2²², about 0.5–1 CPU-s.
pub const TUNING_VERTICES: u64 = 1 << 22;

/// The most values (measurements × bounce terms) a sensor may have for its job to be
/// tuned: each value's relative variance needs `TUNING_SAMPLES` samples of its own.
pub const TUNING_CELLS: usize = 16;

/// The estimator's own rules ([`super::rules::Exact`]), counting the vertices scattered
/// from (the pilot's cost), and ending every walk once `limit` is reached.
pub(crate) struct Counting {
    visited: Cell<u64>,
    limit: u64,
}

impl Counting {
    fn over(&self) -> bool {
        self.visited.get() >= self.limit
    }
}

impl Rules for Counting {
    #[inline(always)]
    fn scatter(
        &self,
        at: &Scatter<'_>,
        given: DVec3,
        u: DVec2,
        mode: Transport,
    ) -> Option<BsdfSample> {
        if self.over() {
            return None;
        }
        self.visited.set(self.visited.get() + 1);
        at.sample(given, u, mode)
    }
}

/// What the pilots chose: the threshold, and after how many candidates the vertex budget
/// stopped the search, if it did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Choice {
    pub threshold: f64,
    pub cut_after: Option<usize>,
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
    measurements: usize,
    terms: usize,
    paths: usize,
    job: TuningJob,
}

impl Pilot {
    /// The pilot of a tracer of `terms` values per measurement that traces `paths` paths
    /// a sample, through `sensor`.
    pub fn new(sensor: &dyn Sensor, terms: usize, paths: usize, job: TuningJob) -> Self {
        Pilot {
            measurements: sensor.measurements(),
            terms,
            paths,
            job,
        }
    }

    /// The threshold of least work (see the module), or why there is none.
    pub fn choose<E>(
        &self,
        walk: &Walk,
        build: impl Fn(Walk) -> E,
        sample: impl Fn(&E, &Counting, &mut Generator, &mut Splats),
    ) -> Result<Choice, String> {
        if self.job.sampler != Sampler::Pseudo {
            return Err(format!(
                "the pilot scores the variance of independent samples, which says nothing of the error under the {} sampler",
                self.job.sampler.name()
            ));
        }
        let cells = self.measurements * self.terms.max(1);
        if cells > TUNING_CELLS {
            return Err(format!(
                "the pilot tunes sensors of at most {TUNING_CELLS} values and this one has {cells}"
            ));
        }
        let (scores, cut) = self.scores(walk, build, sample);
        if cut && scores.len() < 2 {
            return Err(format!(
                "the pilots' walks went past their {TUNING_VERTICES} vertices after {} candidate(s), too few to compare",
                scores.len()
            ));
        }
        match best(&scores) {
            Some(b) => Ok(Choice {
                threshold: b.threshold,
                cut_after: cut.then_some(scores.len()),
            }),
            None => {
                Err("every candidate's pilot saw only zeros, or values that are not finite".into())
            }
        }
    }

    /// The scores of the candidates finished, in the order tried, and whether the
    /// vertex budget cut the search short.
    fn scores<E>(
        &self,
        walk: &Walk,
        build: impl Fn(Walk) -> E,
        sample: impl Fn(&E, &Counting, &mut Generator, &mut Splats),
    ) -> (Vec<Score>, bool) {
        let mut scores: Vec<Score> = Vec::new();
        let mut worse = 0;
        let mut spent = 0;
        for &threshold in &THRESHOLD_CANDIDATES {
            let Some((score, visited)) =
                self.score(walk, threshold, TUNING_VERTICES - spent, &build, &sample)
            else {
                return (scores, true);
            };
            spent += visited;
            let improves = best(&scores).is_none_or(|b| score.work() < b.work());
            scores.push(score);
            worse = if improves { 0 } else { worse + 1 };
            if worse == WORSE_IN_A_ROW {
                break;
            }
        }
        (scores, false)
    }

    /// One candidate's pilot: `walk` with `q = min(1, β/threshold)` from its start
    /// depth, and the vertices it visited; `None` if it would visit more than `budget`.
    fn score<E>(
        &self,
        walk: &Walk,
        threshold: f64,
        budget: u64,
        build: &impl Fn(Walk) -> E,
        sample: &impl Fn(&E, &Counting, &mut Generator, &mut Splats),
    ) -> Option<(Score, u64)> {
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
        let rules = Counting {
            visited: Cell::new(0),
            limit: budget,
        };
        let plan = Plan::new(self.job.seed, TUNING_SAMPLES);
        let mut splats = Splats::new(self.measurements, self.terms);
        for b in 0..plan.batch_count() {
            let mut rng = Generator::for_batch(Sampler::Pseudo, &plan, b);
            for _ in 0..plan.batch_len(b) {
                rules.visited.set(rules.visited.get() + self.paths as u64);
                if rules.over() {
                    return None;
                }
                splats.begin();
                rng.next_sample();
                sample(&tracer, &rules, &mut rng, &mut splats);
                splats.end();
            }
        }
        if rules.over() {
            // A walk was cut at the limit: its sample is not the estimator's.
            return None;
        }
        let cells = splats.finish();
        let broken = cells.iter().any(|a| a.non_finite() > 0);
        let relative_variance = cells
            .iter()
            .filter(|a| a.mean() != 0.0)
            .map(|a| a.variance() / (a.mean() * a.mean()))
            .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))));
        let visited = rules.visited.get();
        Some((
            Score {
                threshold,
                relative_variance: match relative_variance {
                    Some(v) if !broken => v,
                    _ => f64::NAN,
                },
                cost: visited as f64 / TUNING_SAMPLES as f64,
            },
            visited,
        ))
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
    use crate::estimators::{
        ChosenThreshold, Estimator, ParticleTracer, PathTracer, SurvivalRule, Tuned,
    };
    use crate::scene::named::{furnace_sphere, AnalyticScene};
    use crate::scene::PrimitiveId;
    use crate::sensors::{IrradianceMeter, PinholeCamera, Sensor};
    use glam::DVec3;

    fn efficient() -> Option<RussianRoulette> {
        Some(RussianRoulette::new(1, ChosenThreshold::UNCHOSEN))
    }

    const JOB: TuningJob = TuningJob {
        seed: 7,
        sampler: Sampler::Pseudo,
    };

    fn chosen(t: Tuned) -> f64 {
        let Tuned::Chosen(e) = t else {
            panic!("nothing chosen")
        };
        let name = e.name();
        let rest = name.split("β/").nth(1).expect("a threshold in the name");
        rest[..rest.find(')').unwrap()].parse().unwrap()
    }

    fn kept(t: Tuned) -> String {
        match t {
            Tuned::Kept(why) => why,
            Tuned::Chosen(e) => panic!("chose {}", e.name()),
            Tuned::Nothing => panic!("nothing to choose"),
        }
    }

    /// The choice follows the sensor (the module's example): light tracing through a
    /// pinhole that a sixth of the connections reach keeps roulette's variance cheap
    /// (`t ≥ 0.55`), an irradiance meter on the whole sphere does not (`t ≤ 0.1`); the
    /// path tracer in this furnace (NEE's estimate nearly constant per vertex) goes as
    /// deep as the candidates go. The same seed makes the same choice.
    #[test]
    fn the_pilot_chooses_by_the_sensor() {
        let f = furnace_sphere(1.0, 1.0, 0.5).unwrap();
        let scene = f.scene();
        let pinhole =
            PinholeCamera::new(DVec3::ZERO, DVec3::Z, DVec3::Y, 90f64.to_radians(), 1, 1).unwrap();
        let meter = IrradianceMeter::whole(scene, PrimitiveId(0)).unwrap();
        let lt = ParticleTracer::connect().with_roulette(efficient());
        let t = |e: &dyn Estimator, s: &dyn Sensor| chosen(e.tuned(scene, s, JOB));
        assert!(t(&lt, &pinhole) >= 0.55, "{}", t(&lt, &pinhole));
        assert!(t(&lt, &meter) <= 0.1, "{}", t(&lt, &meter));
        assert_eq!(t(&lt, &pinhole), t(&lt, &pinhole));
        let pt = PathTracer::nee().with_roulette(efficient());
        assert_eq!(t(&pt, &pinhole), 0.003);
    }

    /// A fixed rule has nothing to choose; an estimator outside a job runs at `t = 0.1`.
    #[test]
    fn only_a_rule_that_asks_is_tuned() {
        let f = furnace_sphere(1.0, 1.0, 0.5).unwrap();
        let meter = IrradianceMeter::whole(f.scene(), PrimitiveId(0)).unwrap();
        assert!(matches!(
            PathTracer::nee().tuned(f.scene(), &meter, JOB),
            Tuned::Nothing
        ));
        let r = ChosenThreshold::UNCHOSEN;
        assert!(r.chosen_per_job() && !r.is_chosen());
        assert_eq!(r.survival(0.05, 2), 0.5);
    }

    /// Where the pilot cannot judge, it says why and keeps the default: under the Sobol
    /// sampler, for a sensor of more than 16 values, and where the first candidate's
    /// walks would go past the pilot's vertices (ρ = 0.999 999: about 1 250 bounces a
    /// path at t = 1).
    #[test]
    fn the_pilot_keeps_the_default_where_it_cannot_judge() {
        let f = furnace_sphere(1.0, 1.0, 0.5).unwrap();
        let meter = IrradianceMeter::whole(f.scene(), PrimitiveId(0)).unwrap();
        let pt = PathTracer::nee().with_roulette(efficient());
        let sobol = TuningJob {
            sampler: Sampler::Sobol,
            ..JOB
        };
        assert!(kept(pt.tuned(f.scene(), &meter, sobol)).contains("sobol"));
        let camera = PinholeCamera::new(DVec3::ZERO, DVec3::Z, DVec3::Y, 1.0, 8, 8).unwrap();
        assert!(kept(pt.tuned(f.scene(), &camera, JOB)).contains("at most 16 values"));
        let deep = furnace_sphere(1.0, 1.0, 0.999_999).unwrap();
        let meter = IrradianceMeter::whole(deep.scene(), PrimitiveId(0)).unwrap();
        let why = kept(pt.tuned(deep.scene(), &meter, JOB));
        assert!(why.contains("vertices"), "{why}");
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
