//! A job: one estimator on one sensor of one scene, with the values it is judged against
//! and its budget. It travels as this value, from the caller that built it (the gate, a
//! suite) through the engine to the verdict.

use super::{plan_job_bias, Budget, JobPlan, StudyError, Tuning};
use crate::estimators::{Applicability, Estimator};
use crate::runner::Sampler;
use crate::scene::Scene;
use crate::sensors::Sensor;

#[derive(Clone, Copy)]
pub struct Job<'a> {
    /// How reports and progress name it.
    pub name: &'a str,
    pub scene: &'a Scene,
    pub sensor: &'a dyn Sensor,
    pub estimator: &'a dyn Estimator,
    /// One expected value per measurement (and bounce term).
    pub expected: &'a [f64],
    pub budget: Budget,
    /// The probability that a correct estimator fails its test.
    pub alpha: f64,
    pub replicas: u32,
    /// Samples per batch; by default chosen from the budget ([`JobPlan::new`]).
    pub batch_size: Option<u64>,
    /// The job's own seed ([`crate::runner::seed::job`]).
    pub seed: u64,
    /// Where the estimator's uniforms come from.
    pub sampler: Sampler,
    /// What the job's tuning pilot did, if the estimator has free choices
    /// ([`super::tune`]: `estimator` is then the tuned one).
    pub tuning: Option<&'a Tuning>,
}

impl Job<'_> {
    /// Whether the estimator can see the scene through the sensor.
    pub fn applicability(&self) -> Applicability {
        self.estimator.applies(self.scene, self.sensor)
    }

    /// The sampling plan: the budget's cap split into replicas, after the pilot for a
    /// bias budget (deterministic: the pilot has a stream of its own).
    pub fn plan(&self) -> Result<JobPlan, StudyError> {
        let bias = plan_job_bias(
            self.scene,
            self.sensor,
            self.estimator,
            self.expected,
            &self.budget,
            self.alpha,
            self.seed,
        )?;
        let cap = bias.map_or(self.budget.cap(), |b| b.samples);
        let mut plan = JobPlan::new(self.seed, self.replicas, cap, self.batch_size);
        plan.bias = bias;
        plan.sampler = self.sampler;
        Ok(plan)
    }
}

impl std::fmt::Debug for Job<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Job")
            .field("name", &self.name)
            .field("estimator", &self.estimator.name())
            .field("sensor", &self.sensor.name())
            .field("budget", &self.budget)
            .field("replicas", &self.replicas)
            .field("seed", &self.seed)
            .field("sampler", &self.sampler)
            .finish()
    }
}
