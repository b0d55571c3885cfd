//! The estimator trait: what is drawn (one independent sample of every measurement of a
//! sensor) and what draws it (an [`Estimator`] with a generator), as in
//! `rand::distr::Distribution`.

use super::planted::PlantedBug;
use super::splats::Splats;
use crate::runner::Sampler;
use crate::scene::Scene;
use crate::sensors::Sensor;
use crate::Generator;
use rand::Rng;
use serde::Serialize;

/// Whether an estimator can see a scene through a sensor at all.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub enum Applicability {
    Applies,
    /// It cannot (e.g. a path without next-event estimation never reaches a point light);
    /// `reason` is a sentence for the report.
    NotApplicable {
        reason: String,
    },
}

impl Applicability {
    pub fn not(reason: impl Into<String>) -> Self {
        Applicability::NotApplicable {
            reason: reason.into(),
        }
    }
    pub fn applies(&self) -> bool {
        matches!(self, Applicability::Applies)
    }
    /// The first `NotApplicable` of `self` and `other`.
    pub fn and(self, other: impl FnOnce() -> Applicability) -> Applicability {
        match self {
            Applicability::Applies => other(),
            na => na,
        }
    }
}

/// A Monte Carlo estimator of a sensor's measurements `I_j = ⟨We_j, Li⟩`.
///
/// One call of [`Estimator::sample`] is one independent sample of *every* measurement:
/// a path tracer traces one path per pixel; a particle tracer traces one particle, whose
/// few splats land on few pixels (the other pixels get a zero for this sample, which
/// [`Splats`] records without touching them). The mean of measurement `j` over `N`
/// calls estimates `I_j`.
pub trait Estimator: Send + Sync {
    fn name(&self) -> String;

    /// Whether this estimator can see `scene` through `sensor`; `NotApplicable` pairs are
    /// skipped by [`super::estimate`] instead of returning a wrong number.
    fn applies(&self, scene: &Scene, sensor: &dyn Sensor) -> Applicability;

    /// How many values each measurement has: 1, or `K + 1` bounce terms `Tᵏ Le`,
    /// `k = 0..=K`, for a depth-resolved estimator (see [`Splats::add_bounce`]).
    fn terms(&self) -> usize {
        1
    }

    /// The bounce after which the estimator stops scattering, `K`: what it estimates is
    /// the truncated Neumann sum `Σₖ₌₀ᴷ Tᵏ Le`, not `L`. `None` (the default): no limit.
    fn max_depth(&self) -> Option<usize> {
        None
    }

    /// Draws one sample of every measurement of `sensor` into `out`.
    fn sample(&self, scene: &Scene, sensor: &dyn Sensor, rng: &mut Generator, out: &mut Splats);

    /// Warnings about the configuration for this scene (e.g. a Russian roulette rule
    /// whose variance is infinite there).
    fn diagnostics(&self, _scene: &Scene, _sensor: &dyn Sensor) -> Vec<super::Diagnostic> {
        Vec::new()
    }

    /// This estimator with its free choices made for `scene` and `sensor` by a pilot on
    /// `job`'s stream (e.g. a roulette threshold, [`super::ChosenThreshold`]). Suites and
    /// `Gate::check` ask once a job, before they plan or sample it; the gate's free
    /// functions (`check_estimator`, `plan_for_bias`, …) sample an estimator as given.
    /// [`Tuned::Nothing`] (the default): nothing to choose.
    fn tuned(&self, _scene: &Scene, _sensor: &dyn Sensor, _job: TuningJob) -> Tuned {
        Tuned::Nothing
    }

    /// The bug planted in this estimator on purpose, for the gates to show their power
    /// ([`super::planted`]); `None` (the default) for an estimator meant to be right.
    fn planted(&self) -> Option<PlantedBug> {
        None
    }
}

/// An estimator behind a pointer (`&E`, `Box<E>`) is that estimator.
macro_rules! forward_estimator {
    ($($pointer:ty),*) => {$(
        impl<E: Estimator + ?Sized> Estimator for $pointer {
            fn name(&self) -> String {
                (**self).name()
            }
            fn applies(&self, scene: &Scene, sensor: &dyn Sensor) -> Applicability {
                (**self).applies(scene, sensor)
            }
            fn terms(&self) -> usize {
                (**self).terms()
            }
            fn max_depth(&self) -> Option<usize> {
                (**self).max_depth()
            }
            fn sample(
                &self,
                scene: &Scene,
                sensor: &dyn Sensor,
                rng: &mut Generator,
                out: &mut Splats,
            ) {
                (**self).sample(scene, sensor, rng, out)
            }
            fn diagnostics(&self, scene: &Scene, sensor: &dyn Sensor) -> Vec<super::Diagnostic> {
                (**self).diagnostics(scene, sensor)
            }
            fn tuned(&self, scene: &Scene, sensor: &dyn Sensor, job: TuningJob) -> Tuned {
                (**self).tuned(scene, sensor, job)
            }
            fn planted(&self) -> Option<PlantedBug> {
                (**self).planted()
            }
        }
    )*};
}

forward_estimator!(&E, Box<E>);

/// What a job's tuning pilot knows of the job: the seed of the pilot's own stream
/// ([`crate::runner::seed::tuning`] of the job's seed) and where the job's uniforms come
/// from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TuningJob {
    pub seed: u64,
    pub sampler: Sampler,
}

/// What [`Estimator::tuned`] made of an estimator for a job.
pub enum Tuned {
    /// Nothing to choose: the estimator runs as it is.
    Nothing,
    /// The estimator with its free choices made.
    Chosen(Box<dyn Estimator>),
    /// The pilot could not choose, for the reason given: the estimator runs with its
    /// defaults.
    Kept(String),
}

impl<E: Estimator + 'static> From<Option<Result<E, String>>> for Tuned {
    fn from(t: Option<Result<E, String>>) -> Self {
        match t {
            None => Tuned::Nothing,
            Some(Ok(e)) => Tuned::Chosen(Box::new(e)),
            Some(Err(why)) => Tuned::Kept(why),
        }
    }
}

impl Tuned {
    /// `Chosen` of `f` applied to the tuned estimator (a wrapper re-wrapping it).
    pub fn map(self, f: impl FnOnce(Box<dyn Estimator>) -> Box<dyn Estimator>) -> Tuned {
        match self {
            Tuned::Chosen(e) => Tuned::Chosen(f(e)),
            other => other,
        }
    }
}

/// The convenience for an estimator of one measurement at a time (a renderer's own
/// integrator, typically): wrap it in [`PerMeasurement`] to get an [`Estimator`].
///
/// Like `rand::distr::Distribution`, it takes any generator (`R: Rng + ?Sized`), so it
/// is not dyn-compatible itself; [`PerMeasurement`] of it is an [`Estimator`], which is.
pub trait MeasurementEstimator: Send + Sync {
    fn name(&self) -> String;
    fn applies(&self, _scene: &Scene, _sensor: &dyn Sensor) -> Applicability {
        Applicability::Applies
    }
    /// One independent sample of measurement `measurement` (its mean is `I_j`).
    fn sample_measurement<R: Rng + ?Sized>(
        &self,
        scene: &Scene,
        sensor: &dyn Sensor,
        measurement: usize,
        rng: &mut R,
    ) -> f64;
}

/// An [`Estimator`] that calls a [`MeasurementEstimator`] once per measurement.
#[derive(Clone, Debug)]
pub struct PerMeasurement<E>(pub E);

impl<E: MeasurementEstimator> Estimator for PerMeasurement<E> {
    fn name(&self) -> String {
        self.0.name()
    }
    fn applies(&self, scene: &Scene, sensor: &dyn Sensor) -> Applicability {
        self.0.applies(scene, sensor)
    }
    fn sample(&self, scene: &Scene, sensor: &dyn Sensor, rng: &mut Generator, out: &mut Splats) {
        for j in 0..sensor.measurements() {
            let v = self
                .0
                .sample_measurement(scene, sensor, j, &mut rng.for_path());
            out.add(j, v);
        }
    }
}
