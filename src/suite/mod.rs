//! Suites: lists of cases read from JSON (scene, sensors, estimators, expected values,
//! budget, significance level), resolved into jobs, each driven by the study engine
//! ([`crate::study`]) and judged by the gate ([`crate::gate`]); shards of a run and their
//! merge. Measurement only: [`crate::report`] writes what a run concluded.
//!
//! The format and its resolution: `spec`, `locate`, `error`, `registry`, `scenes`,
//! `sensors`, `estimators`, `resolve`; running it: `run`, `shard`.
//!
//! A malformed suite is refused whole, before any sampling starts; the error names the
//! file, the line and the field.

mod error;
mod estimators;
mod external;
mod locate;
mod registry;
mod resolve;
mod run;
mod scenes;
mod sensors;
mod shard;
mod spec;
mod sweep;

pub use error::{FieldError, SuiteError};
pub use estimators::{EstimatorEntry, EstimatorName, ESTIMATORS};
pub use external::{check_external, read_values, ExternalError, ExternalValues};
pub use locate::{JsonPath, Locator};
pub use resolve::{ResolvedCase, ResolvedEstimator, ResolvedSensor, ResolvedSuite};
pub use run::{
    jobs, planned_samples, run_suite, JobKey, Observer, Quiet, RunOptions, SuiteJob, SuiteRun,
    SuiteRunError,
};
pub use scenes::{
    BuiltScene, CustomScene, FurnaceBoxSpec, FurnaceSphereSpec, LightSpec, MaterialSpec,
    PartlyEmittingSphereSpec, PlaneUnderBeamSpec, PlaneUnderDiskSpec, PlaneUnderPointLightSpec,
    PlaneUnderRectangleSpec, PrimitiveSpec, SceneRecipe, SceneSpec, ShapeSpec, SplitSphereSpec,
    ZoneSpec,
};
pub use sensors::{
    BuiltSensor, IrradianceMeterSpec, PinholeSpec, RadianceMeterSpec, RegionSpec, SensorRecipe,
    SensorSpec,
};
pub use shard::{
    fnv1a_hex, merge_named_shards, merge_shards, run_shard, MergeError, ShardFile, ShardJob,
    MAX_SHARD_BYTES, SHARD_FORMAT,
};
pub use spec::{Budget, Case, Expected, GivenValues, Precision, Suite, MAX_CASE_DEPTH};
pub use sweep::{Sweep, SweepHow, SweepPoint, SweepValues, Vary, MAX_SWEEP_VALUES};

/// The JSON Schema of a suite file, generated from [`Suite`].
pub fn schema() -> schemars::Schema {
    schemars::schema_for!(Suite)
}

/// [`schema`] as the pretty-printed text committed in `suites/suite.schema.json`.
pub fn schema_text() -> String {
    let mut s = serde_json::to_string_pretty(&schema()).expect("a schema serialises");
    s.push('\n');
    s
}
