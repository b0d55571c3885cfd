//! Suites: lists of cases read from JSON (scene, sensors, estimators, expected values,
//! budget, significance level), resolved into runnable jobs and run in rounds of batches,
//! each judged by the gate ([`crate::gate`]). Measurement only: [`crate::report`] writes
//! what a run concluded.
//!
//! A malformed suite is refused whole, before any sampling starts; the error names the
//! file, the line and the field.

mod batches;
mod error;
mod estimators;
mod external;
mod locate;
mod outcome;
mod registry;
mod resolve;
mod run;
mod scenes;
mod schedule;
mod sensors;
mod shard;
mod spec;

pub use batches::{BatchRecord, BatchTally, JobPlan};
pub use error::{FieldError, SuiteError};
pub use estimators::{EstimatorEntry, EstimatorName, ESTIMATORS};
pub use external::{check_external, read_values, ExternalError, ExternalValues};
pub use locate::{JsonPath, Locator};
pub use outcome::{CaseOutcome, CurvePoint, MeasurementOutcome, ROUNDING, SLOPE_LEVEL};
pub use resolve::{ResolvedCase, ResolvedEstimator, ResolvedSensor, ResolvedSuite};
pub use run::{
    planned_samples, run_shard, run_suite, Observer, Quiet, RunOptions, SuiteRun, SuiteRunError,
};
pub use scenes::{
    BuiltScene, CustomScene, FurnaceBoxSpec, FurnaceSphereSpec, LightSpec, MaterialSpec,
    PartlyEmittingSphereSpec, PlaneUnderBeamSpec, PlaneUnderDiskSpec, PlaneUnderPointLightSpec,
    PlaneUnderRectangleSpec, PrimitiveSpec, SceneRecipe, SceneSpec, ShapeSpec, SplitSphereSpec,
    ZoneSpec,
};
pub use schedule::Stopped;
pub use sensors::{
    BuiltSensor, IrradianceMeterSpec, PinholeSpec, RadianceMeterSpec, RegionSpec, SensorRecipe,
    SensorSpec,
};
pub use shard::{merge_shards, MergeError, ShardFile, ShardJob, SHARD_FORMAT};
pub use spec::{Budget, Case, Expected, GivenValues, Suite};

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
