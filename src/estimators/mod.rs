//! Estimators of a sensor's measurements `⟨We, Li⟩ = ⟨Wi, Le⟩` behind one trait,
//! [`Estimator`]: path tracing (uniform, BSDF, next-event estimation, MIS) and adjoint
//! particle tracing (without and with connections to the sensor, and MIS), with Russian
//! roulette, a depth-resolved mode, skips of work a scene does not need, and planted
//! bugs as types of their own that say so ([`planted`]). [`estimate`] runs one over a
//! plan; [`emission`] samples particles from lights for a renderer's own light tracer.
//!
//! Depends on [`crate::scene`], [`crate::space`], [`crate::stats`], [`crate::runner`] and
//! [`crate::sensors`].

mod directions;
pub mod emission;
mod estimate;
mod estimator;
pub mod lights;
mod mis;
mod options;
mod particle;
mod path;
pub mod planted;
mod roulette;
mod rules;
mod splats;
mod tuning;
mod walk;

pub use directions::{BsdfSampling, DirectionSampler, UniformProjected};
pub use emission::{sample_particle, Particle, ParticleOrigin};
pub use estimate::{
    estimate, sample_batch, sample_batch_until, BatchRecord, BatchTally, Diagnostic, Estimate,
    EstimateError,
};
pub use estimator::{
    Applicability, Estimator, MeasurementEstimator, PerMeasurement, Tuned, TuningJob,
};
pub use lights::EmitterSampling::{self, ByArea, BySolidAngle};
pub use mis::Heuristic;
pub use options::{Roulette, Skips, Survival, WalkOptions};
pub use particle::ParticleTracer;
pub use path::PathTracer;
pub use planted::PlantedBug;
pub use roulette::{
    ChosenThreshold, ConstantSurvival, RussianRoulette, SurvivalRule, ThresholdSurvival,
    ThroughputSurvival,
};
pub use splats::Splats;
pub use tuning::{THRESHOLD_CANDIDATES, TUNING_CELLS, TUNING_SAMPLES, TUNING_VERTICES};
pub use walk::{NextEvent, Walk};

#[cfg(test)]
mod applicability_tests;
#[cfg(test)]
mod non_finite_tests;
#[cfg(test)]
mod planted_tests;
#[cfg(test)]
mod sanity_tests;
#[cfg(test)]
mod skip_tests;
#[cfg(test)]
mod stability_tests;
