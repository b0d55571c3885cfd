//! [`Gate`]: a gate in a few lines, for a renderer author's own integrator.
//!
//! ```text
//! Gate::new(scene, &sensor).expect([closed_form]).bias(0.005).check(&estimator)?
//! Gate::new(analytic.scene(), &camera).closed_form(&analytic)?.check(&estimator)?
//! ```
//! plans the budget from a pilot ([`plan_for_bias`]) so that a relative bias of `bias`
//! is rejected with probability `power`, then runs [`check_estimator`] on it.

use super::{
    check_estimator, check_quasi_random, compare_estimators, compare_with_plans, plan_comparison,
    plan_for_bias, Comparison, GateConfig, GateError, GatePlan, GateReport, Sensitivity,
    DEFAULT_SOBOL_REPLICAS,
};
use crate::estimators::{Diagnostic, Estimator};
use crate::runner::{Plan, Sampler};
use crate::scene::named::AnalyticScene;
use crate::scene::Scene;
use crate::sensors::{ClosedFormError, Sensor};
use crate::study::tune;

/// A gate under construction; see the module docs. Defaults: relative bias 0.005,
/// family-wise α = 1e-4, power 0.9, seed 1, pilot of 20 000 samples, at most 10⁷ samples.
#[derive(Clone, Debug)]
pub struct Gate<'a> {
    scene: &'a Scene,
    sensor: &'a dyn Sensor,
    expected: Vec<f64>,
    relative_bias: f64,
    alpha: f64,
    power: f64,
    seed: u64,
    pilot_samples: u64,
    max_samples: u64,
    samples: Option<u64>,
    sampler: Sampler,
    replicas: u32,
}

impl<'a> Gate<'a> {
    pub fn new(scene: &'a Scene, sensor: &'a dyn Sensor) -> Self {
        Self {
            scene,
            sensor,
            expected: Vec::new(),
            relative_bias: 0.005,
            alpha: 1e-4,
            power: 0.9,
            seed: 1,
            pilot_samples: 20_000,
            max_samples: 10_000_000,
            samples: None,
            sampler: Sampler::Pseudo,
            replicas: DEFAULT_SOBOL_REPLICAS,
        }
    }
    /// The closed forms, one per value of the estimate (see [`check_estimator`]).
    pub fn expect(mut self, values: impl Into<Vec<f64>>) -> Self {
        self.expected = values.into();
        self
    }
    /// The expected values from `analytic`'s closed form over the sensor, one per
    /// measurement ([`Sensor::closed_form`]: each pixel's or meter's average by
    /// quadrature); `analytic` is the scene the gate samples. An error names the
    /// measurement whose closed form is not known (give it with [`Gate::expect`]).
    pub fn closed_form(self, analytic: &dyn AnalyticScene) -> Result<Self, ClosedFormError> {
        let values = self.sensor.closed_form(analytic)?;
        Ok(self.expect(values))
    }
    /// The relative bias the budget must catch.
    pub fn bias(mut self, relative: f64) -> Self {
        self.relative_bias = relative;
        self
    }
    /// The probability that a correct estimator fails (family-wise over its values).
    pub fn alpha(mut self, alpha: f64) -> Self {
        self.alpha = alpha;
        self
    }
    /// The probability that a bias of [`Gate::bias`] is rejected.
    pub fn power(mut self, power: f64) -> Self {
        self.power = power;
        self
    }
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    pub fn pilot_samples(mut self, n: u64) -> Self {
        self.pilot_samples = n;
        self
    }
    /// The cap on the planned budget (the plan then reports the lower power it reaches).
    pub fn max_samples(mut self, n: u64) -> Self {
        self.max_samples = n;
        self
    }
    /// A fixed budget instead of a planned one.
    pub fn samples(mut self, n: u64) -> Self {
        self.samples = Some(n);
        self
    }

    /// Where the estimator's uniforms come from. Under [`Sampler::Sobol`] the budget is
    /// split into [`Gate::replicas`] independently scrambled replicas and judged by
    /// Student's t over their means ([`check_quasi_random`]); a planned budget is the one
    /// the pseudo-random pilot plans (enough whenever the quasi-random error is not
    /// larger, and the verdict states the power it reached).
    pub fn sampler(mut self, sampler: Sampler) -> Self {
        self.sampler = sampler;
        self
    }
    /// Replicas under the Sobol sampler (16 by default, [`DEFAULT_SOBOL_REPLICAS`]).
    pub fn replicas(mut self, replicas: u32) -> Self {
        self.replicas = replicas;
        self
    }

    /// What a pass claims: [`Gate::bias`] rejected with [`Gate::power`].
    pub fn sensitivity(&self) -> Sensitivity {
        Sensitivity {
            relative_bias: self.relative_bias,
            power: self.power,
        }
    }

    /// The budget for `estimator`: fixed, or planned from a pilot.
    pub fn plan(&self, estimator: &dyn Estimator) -> Result<GatePlan, GateError> {
        match self.samples {
            None => plan_for_bias(
                self.scene,
                self.sensor,
                estimator,
                &self.expected,
                self.relative_bias,
                self.alpha,
                self.power,
                self.seed,
                self.pilot_samples,
                self.max_samples,
            ),
            Some(n) => Ok(GatePlan {
                config: GateConfig {
                    plan: Plan::new(self.seed, n),
                    alpha: self.alpha,
                    sensitivity: self.sensitivity(),
                },
                bias: None,
            }),
        }
    }

    /// Tunes the estimator (its free choices, e.g. a roulette threshold chosen per job:
    /// [`crate::study::tune`], on a stream of its own), plans the budget and runs the
    /// gate (a not-applicable estimator gets its verdict without a pilot).
    pub fn check(&self, estimator: &dyn Estimator) -> Result<GateReport, GateError> {
        let tuned = tune(self.scene, self.sensor, estimator, self.seed, self.sampler);
        let estimator = tuned.estimator(estimator);
        let config = if estimator.applies(self.scene, self.sensor).applies() {
            self.plan(estimator)?.config
        } else {
            GateConfig {
                plan: Plan::new(self.seed, 2),
                alpha: self.alpha,
                sensitivity: self.sensitivity(),
            }
        };
        let mut report = match self.sampler {
            Sampler::Pseudo => {
                check_estimator(self.scene, self.sensor, estimator, &self.expected, &config)
            }
            Sampler::Sobol => check_quasi_random(
                self.scene,
                self.sensor,
                estimator,
                &self.expected,
                &config,
                self.replicas,
            ),
        }?;
        if let (Some(t), Some(est)) = (&tuned.tuning, report.estimate.as_mut()) {
            est.diagnostics.push(Diagnostic::Tuning {
                note: t.note.clone(),
            });
        }
        Ok(report)
    }

    /// [`Gate::check`] for `cargo test`: panics with the gate's explanation unless it
    /// passes.
    pub fn assert(&self, estimator: &dyn Estimator) -> GateReport {
        let report = self
            .check(estimator)
            .unwrap_or_else(|e| panic!("the gate could not run: {e}"));
        assert!(report.passed(), "{report}");
        report
    }

    /// `a` against `b` by Welch's test (the closed forms are not used), with the budget
    /// planned for the difference ([`plan_comparison`]) unless fixed.
    pub fn compare(&self, a: &dyn Estimator, b: &dyn Estimator) -> Result<Comparison, GateError> {
        // A comparison samples pseudo-random numbers, b on a stream of its own.
        let tuned_a = tune(self.scene, self.sensor, a, self.seed, Sampler::Pseudo);
        let second = crate::runner::seed::second(self.seed);
        let tuned_b = tune(self.scene, self.sensor, b, second, Sampler::Pseudo);
        let (a, b) = (tuned_a.estimator(a), tuned_b.estimator(b));
        let both = a.applies(self.scene, self.sensor).applies()
            && b.applies(self.scene, self.sensor).applies();
        match (self.samples, both) {
            (None, true) => {
                let plan = plan_comparison(
                    self.scene,
                    self.sensor,
                    a,
                    b,
                    self.relative_bias,
                    self.alpha,
                    self.power,
                    self.seed,
                    self.pilot_samples,
                    self.max_samples,
                )?;
                compare_with_plans(self.scene, self.sensor, a, b, &plan.a, &plan.b, self.alpha)
            }
            (n, _) => compare_estimators(
                self.scene,
                self.sensor,
                a,
                b,
                &GateConfig {
                    plan: Plan::new(self.seed, n.unwrap_or(2)),
                    alpha: self.alpha,
                    sensitivity: self.sensitivity(),
                },
            ),
        }
    }
}
