//! The suite file: its types (which also generate its JSON Schema), and reading one.

use super::error::{check, FieldError, SuiteError};
use super::estimators::EstimatorName;
use super::locate::{bytes_text, read_limited, too_deep, too_many_values, JsonPath, Locator};
use super::scenes::SceneSpec;
use super::sensors::SensorSpec;
use super::sweep::{Sweep, SweepPoint};
use crate::estimators::Roulette;
use crate::gate::{RunFamily, Sensitivity};
pub use crate::runner::Sampler;
pub use crate::study::Budget;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A suite: a list of cases, each checked against its expected values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Suite {
    /// Where an editor finds this file's schema (ignored by furnace).
    #[serde(rename = "$schema", default, skip_serializing_if = "Option::is_none")]
    pub schema: Option<String>,
    /// Names the report folder `reports/<name>/`: letters, digits, `-`, `_`, `.`.
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The seed of every random stream in the run (`--seed` overrides it).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// A run-level correction over every job's p-value (e.g. `{"alpha": 1e-3}`, Holm):
    /// the probability that a correct build fails any job of the run. Without it each
    /// job is tested at its case's α and the report states the run's rate `1 − Π(1 − αᵢ)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub family: Option<RunFamily>,
    /// Cases run as given. A suite may have none if it has sweeps.
    #[serde(default)]
    pub cases: Vec<Case>,
    /// Cases run at each of a list of values of a parameter (a stress study), expanded
    /// into cases after `cases` when the file is read.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sweeps: Vec<Sweep>,
    /// The sweeps' cases, in order: filled when the file is read.
    #[serde(skip)]
    #[schemars(skip)]
    pub points: Vec<SweepPoint>,
}

fn default_seed() -> u64 {
    1
}

fn default_replicas() -> u32 {
    8
}

/// One scene, measured by one or more sensors, with each of the estimators.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Unique within the suite.
    pub name: String,
    pub scene: SceneSpec,
    pub sensors: Vec<SensorSpec>,
    pub estimators: Vec<EstimatorName>,
    /// What the measurements should be: the scene's closed form (the default), or values
    /// the suite gives with their source.
    #[serde(default)]
    pub expected: Expected,
    /// How many samples each estimator takes, per sensor.
    pub budget: Budget,
    /// The false-positive rate of each estimator's test (family-wise over the sensor's
    /// measurements), in (0, 1).
    pub alpha: f64,
    /// Independent runs the samples are split into; their spread gives the RMSE curve.
    /// In [2, 1024].
    #[serde(default = "default_replicas")]
    pub replicas: u32,
    /// Samples per batch (the unit of parallel work and of sharding); by default chosen
    /// from the budget so each replica has at least 32 batches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub batch_size: Option<u64>,
    /// What a pass claims to catch: a relative bias rejected with a power (by default
    /// 0.005 with power 0.9, or a bias budget's own). A pass with less power is
    /// inconclusive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensitivity: Option<Sensitivity>,
    /// Russian roulette for every estimator of the case (by default each estimator's own:
    /// from bounce 1 with `q = min(1, β/0.1)`); `"off"`, or when and how paths survive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roulette: Option<Roulette>,
    /// Every estimator of the case stops after this many bounces, in [0, 64]; it then
    /// estimates the truncated sum `Σₖ₌₀ᴷ Tᵏ Le`, whose closed form is the scene's bounce
    /// terms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_depth: Option<usize>,
    /// With `max_depth` K: report each bounce term `Tᵏ Le`, `k = 0..=K`, on its own,
    /// each judged against its closed form (the furnace's `ρᵏ Le`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub depth_resolved: bool,
    /// The arithmetic of the scene's ray intersections: `"f64"` (the default) or `"f32"`,
    /// a twin of every shape whose rays, hits and offsets are rounded to single precision
    /// (as in a renderer that stores geometry in `f32`).
    #[serde(default, skip_serializing_if = "Precision::is_default")]
    pub precision: Precision,
    /// Where the estimators' uniforms come from: `"pseudo"` (PCG64, the default) or
    /// `"sobol"` (randomized quasi-Monte Carlo: Owen-scrambled Sobol points, one
    /// scrambling per replica; judged by Student's t over the replicas' means, so at
    /// least 4 replicas, and 16 or more for a useful power at a small α).
    #[serde(default, skip_serializing_if = "is_pseudo")]
    pub sampler: Sampler,
}

fn is_pseudo(s: &Sampler) -> bool {
    *s == Sampler::Pseudo
}

/// The fewest replicas a case under the Sobol sampler may have: its test has `R − 1`
/// degrees of freedom, and with 3 the t quantile at α = 10⁻⁵ is already 60.
pub const MIN_SOBOL_REPLICAS: u32 = 4;

/// The floating-point type of a scene's geometry.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Precision {
    #[default]
    F64,
    F32,
}

impl Precision {
    fn is_default(&self) -> bool {
        *self == Precision::F64
    }
}

/// The deepest depth limit a case may set.
pub const MAX_CASE_DEPTH: usize = 64;

impl Case {
    /// The bias a pass claims to catch: the case's, a bias budget's, or the default.
    pub fn sensitivity(&self) -> Sensitivity {
        match (self.sensitivity, self.budget) {
            (Some(s), _) => s,
            (
                None,
                Budget::Bias {
                    relative, power, ..
                },
            ) => Sensitivity {
                relative_bias: relative,
                power,
            },
            _ => Sensitivity::default(),
        }
    }
}

/// The expected values of a case's measurements.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Expected {
    /// The named scene's closed form, averaged over each sensor.
    #[default]
    ClosedForm,
    /// One entry per sensor, in order.
    Given(Vec<GivenValues>),
}

/// A sensor's expected values (one per measurement: per pixel of a camera) and where
/// they come from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GivenValues {
    pub values: Vec<f64>,
    /// A citation or derivation, shown in the report.
    pub source: String,
}

/// Checks a budget's fields: positive rates and times, a bias and a power in (0, 1), and
/// a cap of at least 2 samples per replica.
fn check_budget(budget: &Budget, at: &JsonPath, replicas: u32) -> Result<(), FieldError> {
    {
        let (field, at) = match budget {
            Budget::Samples(_) => ("samples", at.clone()),
            Budget::WallTime { seconds, .. } => {
                let at = at.key("wall_time");
                check::positive(&at, "seconds", *seconds)?;
                ("max_samples", at)
            }
            Budget::TargetRse {
                relative_std_error, ..
            } => {
                let at = at.key("target_rse");
                check::positive(&at, "relative_std_error", *relative_std_error)?;
                ("max_samples", at)
            }
            Budget::Bias {
                relative,
                power,
                pilot_samples,
                ..
            } => {
                let at = at.key("bias");
                check::within(&at, "relative", *relative, |v| v > 0.0 && v < 1.0, "(0, 1)")?;
                check::within(&at, "power", *power, |v| v > 0.0 && v < 1.0, "(0, 1)")?;
                if let Some(n) = pilot_samples {
                    if *n < 2 {
                        return Err(FieldError::new(
                            at.key("pilot_samples"),
                            format!("{n} is outside [2, 2⁶⁴): the pilot needs a variance"),
                        ));
                    }
                }
                ("max_samples", at)
            }
        };
        let least = 2 * replicas as u64;
        if budget.cap() < least {
            return Err(FieldError::new(
                at.key(field),
                format!(
                    "{} is outside [{least}, 2⁶⁴): at least 2 samples for each of the {replicas} replicas",
                    budget.cap()
                ),
            ));
        }
        Ok(())
    }
}

/// The largest suite file furnace reads (16 MiB; the shipped suites are a few KiB).
pub const MAX_SUITE_BYTES: u64 = 16 << 20;

/// The most values (numbers, strings, arrays, objects) in a suite file: a camera's given
/// values are one per pixel, and the locator that places an error keeps a span
/// per value.
pub const MAX_SUITE_VALUES: usize = 1 << 20;

/// The most pixels of a pinhole camera (1024 × 1024): a tally per pixel in every replica
/// and batch in flight (≈ 72 B each).
pub const MAX_PIXELS: u64 = 1 << 20;

/// The most pixels of a camera whose expected values are the closed form (128 × 128):
/// each is a quadrature over its patch, about 9 ms (a minute on two cores at the limit);
/// give the values for a larger camera.
pub const MAX_CLOSED_FORM_PIXELS: u64 = 1 << 14;

/// The deepest nesting of arrays and objects in a suite file (the deepest valid suite
/// nests about 10 levels).
pub const MAX_SUITE_DEPTH: usize = 64;

/// Reads a suite file's text: at most [`MAX_SUITE_BYTES`] (an endless file such as
/// `/dev/zero` is refused after that many bytes), UTF-8, a byte order mark dropped.
pub fn read_suite_text(path: &Path) -> Result<String, SuiteError> {
    read_limited(path, MAX_SUITE_BYTES).map_err(|source| SuiteError::Read {
        file: path.to_owned(),
        source,
    })
}

impl Suite {
    /// Reads and checks a suite file (see [`Suite::parse`]).
    pub fn load(path: &Path) -> Result<Self, SuiteError> {
        Self::parse(&read_suite_text(path)?, path)
    }

    /// Parses suite text and checks every field's range; `path` names it in errors.
    /// Checks that need the scene built (sensors on primitives, closed forms) are made
    /// by `suite::resolve`.
    ///
    /// The text is scanned for the places of its values only when there is an error to
    /// place (the scan's memory grows with the number of values).
    ///
    /// Text over [`MAX_SUITE_BYTES`] or nested deeper than [`MAX_SUITE_DEPTH`] is refused
    /// before it is parsed, naming the limit.
    pub fn parse(text: &str, path: &Path) -> Result<Self, SuiteError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        if text.len() as u64 > MAX_SUITE_BYTES {
            return Err(SuiteError::Read {
                file: path.to_owned(),
                source: std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!("larger than the limit of {}", bytes_text(MAX_SUITE_BYTES)),
                ),
            });
        }
        let limit = too_deep(text, MAX_SUITE_DEPTH)
            .map(|o| {
                (
                    o,
                    format!("arrays and objects are nested deeper than {MAX_SUITE_DEPTH} levels (the limit)"),
                )
            })
            .or_else(|| {
                too_many_values(text, MAX_SUITE_VALUES).map(|o| {
                    (
                        o,
                        format!("the file holds more than {MAX_SUITE_VALUES} values (the limit)"),
                    )
                })
            });
        if let Some((offset, message)) = limit {
            let before = &text[..offset];
            let line = before.matches('\n').count() + 1;
            let column = offset - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            return Err(SuiteError::Invalid {
                file: path.to_owned(),
                line,
                column,
                field: JsonPath::root().to_string(),
                message,
            });
        }
        let mut suite: Suite = serde_json::from_str(text).map_err(|e| {
            let locator = Locator::new(text);
            let (line, column) = (e.line(), e.column());
            let field = locator
                .path_at(locator.offset(line, column))
                .unwrap_or_default();
            SuiteError::Invalid {
                file: path.to_owned(),
                line,
                column,
                field: field.to_string(),
                message: strip_position(&e.to_string()),
            }
        })?;
        suite
            .expand()
            .and_then(|()| suite.check())
            .and_then(|()| suite.check_limits())
            .map_err(|e| located(path, &Locator::new(text), e))?;
        Ok(suite)
    }

    /// Limits on the work set up before any sampling: a camera's pixels (each one a
    /// measurement with its closed form by quadrature, and a tally in every batch).
    fn check_limits(&self) -> Result<(), FieldError> {
        for (case, at) in self.every_case() {
            for (j, sensor) in case.sensors.iter().enumerate() {
                if let SensorSpec::PinholeSpec(p) = sensor {
                    let pixels = (p.width as u128) * (p.height as u128);
                    let (limit, why) = if matches!(case.expected, Expected::ClosedForm) {
                        (MAX_CLOSED_FORM_PIXELS, "each pixel's closed form is a quadrature over its patch, ≈ 9 ms; give the expected values for a larger camera")
                    } else {
                        (
                            MAX_PIXELS,
                            "each pixel is a measurement with a tally in every replica and batch",
                        )
                    };
                    if pixels > limit as u128 {
                        return Err(FieldError::new(
                            at.key("sensors")
                                .index(j)
                                .key(sensor.name())
                                .key("width"),
                            format!(
                                "width × height = {} × {} = {pixels} pixels is over the limit of {limit} ({why})",
                                p.width, p.height
                            ),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// Every case to run, with the path that names it in errors: `cases` first, then
    /// each sweep's cases in order (named by their sweep's `case`).
    pub fn every_case(&self) -> Vec<(&Case, JsonPath)> {
        let root = JsonPath::root();
        let given = self
            .cases
            .iter()
            .enumerate()
            .map(|(i, c)| (c, root.key("cases").index(i)));
        let swept = self
            .points
            .iter()
            .map(|p| (&p.case, root.key("sweeps").index(p.sweep).key("case")));
        given.chain(swept).collect()
    }

    /// The cases of sweep `sweep`, in order, with their index among [`Suite::every_case`].
    pub fn sweep_points(&self, sweep: usize) -> Vec<(usize, &SweepPoint)> {
        self.points
            .iter()
            .enumerate()
            .filter(|(_, p)| p.sweep == sweep)
            .map(|(i, p)| (self.cases.len() + i, p))
            .collect()
    }

    /// `e`, found in case `index` of [`Suite::every_case`], with the swept value it was
    /// found at when the case is a sweep's.
    pub(crate) fn at_sweep_value(&self, index: usize, e: FieldError) -> FieldError {
        match index
            .checked_sub(self.cases.len())
            .and_then(|k| self.points.get(k))
        {
            Some(p) => FieldError::new(
                e.field,
                format!(
                    "at {} = {:e}: {}",
                    self.sweeps[p.sweep].parameter, p.value, e.message
                ),
            ),
            None => e,
        }
    }

    fn expand(&mut self) -> Result<(), FieldError> {
        let root = JsonPath::root();
        self.points.clear();
        for (i, sweep) in self.sweeps.iter().enumerate() {
            let points = sweep.expand(i, &root.key("sweeps").index(i))?;
            self.points.extend(points);
        }
        Ok(())
    }

    fn check(&self) -> Result<(), FieldError> {
        let root = JsonPath::root();
        if let Some(f) = &self.family {
            check::within(
                &root.key("family"),
                "alpha",
                f.alpha,
                |a| a > 0.0 && a < 1.0,
                "(0, 1)",
            )?;
        }
        if self.name.is_empty()
            || !self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
            || self.name.starts_with('.')
        {
            return Err(FieldError::new(
                root.key("name"),
                format!(
                    "{:?} must be letters, digits, `-`, `_` or `.` (it names the report folder)",
                    self.name
                ),
            ));
        }
        let every = self.every_case();
        if every.is_empty() {
            return Err(FieldError::new(
                root.key("cases"),
                "the suite has no cases and no sweeps",
            ));
        }
        for (i, (case, at)) in every.iter().enumerate() {
            if let Some(j) = every[..i].iter().position(|(c, _)| c.name == case.name) {
                return Err(FieldError::new(
                    at.key("name"),
                    format!(
                        "{:?} is also the name of case {j}; names must be unique",
                        case.name
                    ),
                ));
            }
            case.check(at).map_err(|e| self.at_sweep_value(i, e))?;
        }
        Ok(())
    }
}

impl Case {
    fn check(&self, at: &JsonPath) -> Result<(), FieldError> {
        check::within(at, "alpha", self.alpha, |a| a > 0.0 && a < 1.0, "(0, 1)")?;
        if !(2..=1024).contains(&self.replicas) {
            return Err(FieldError::new(
                at.key("replicas"),
                format!("{} is outside [2, 1024]", self.replicas),
            ));
        }
        if self.sampler == Sampler::Sobol && self.replicas < MIN_SOBOL_REPLICAS {
            return Err(FieldError::new(
                at.key("replicas"),
                format!(
                    "{} replicas under the Sobol sampler: its test is Student's t over the replicas' means, which needs at least {MIN_SOBOL_REPLICAS}",
                    self.replicas
                ),
            ));
        }
        if let Some(b) = self.batch_size {
            if !(1..=1 << 24).contains(&b) {
                return Err(FieldError::new(
                    at.key("batch_size"),
                    format!("{b} is outside [1, 16777216]"),
                ));
            }
        }
        check_budget(&self.budget, &at.key("budget"), self.replicas)?;
        if let Some(r) = &self.roulette {
            r.check()
                .map_err(|(field, m)| FieldError::new(at.key("roulette").key(field), m))?;
        }
        if let Some(k) = self.max_depth {
            if k > MAX_CASE_DEPTH {
                return Err(FieldError::new(
                    at.key("max_depth"),
                    format!("{k} is outside [0, {MAX_CASE_DEPTH}]"),
                ));
            }
        }
        if self.depth_resolved && self.max_depth.is_none() {
            return Err(FieldError::new(
                at.key("depth_resolved"),
                "the bounce terms are those up to a depth limit: set `max_depth` too",
            ));
        }
        if let Some(s) = &self.sensitivity {
            let at = at.key("sensitivity");
            check::within(
                &at,
                "relative_bias",
                s.relative_bias,
                |v| v > 0.0 && v < 1.0,
                "(0, 1)",
            )?;
            check::within(&at, "power", s.power, |v| v > 0.0 && v < 1.0, "(0, 1)")?;
        }
        self.scene
            .recipe()
            .check(&at.key("scene").key(self.scene.name()))?;
        if self.sensors.is_empty() {
            return Err(FieldError::new(
                at.key("sensors"),
                "the case has no sensors",
            ));
        }
        for (i, s) in self.sensors.iter().enumerate() {
            s.recipe()
                .check(&at.key("sensors").index(i).key(s.name()))?;
        }
        if self.estimators.is_empty() {
            return Err(FieldError::new(
                at.key("estimators"),
                "the case has no estimators",
            ));
        }
        for (j, e) in self.estimators.iter().enumerate() {
            if self.estimators[..j].contains(e) {
                return Err(FieldError::new(
                    at.key("estimators").index(j),
                    format!("`{}` is listed twice", e.as_str()),
                ));
            }
        }
        if let Expected::Given(given) = &self.expected {
            let at = at.key("expected").key("given");
            if given.len() != self.sensors.len() {
                return Err(FieldError::new(
                    at,
                    format!(
                        "{} entries for {} sensors: give one per sensor",
                        given.len(),
                        self.sensors.len()
                    ),
                ));
            }
            for (i, g) in given.iter().enumerate() {
                for (j, v) in g.values.iter().enumerate() {
                    if !v.is_finite() {
                        return Err(FieldError::new(
                            at.index(i).key("values").index(j),
                            format!("{v} is not finite"),
                        ));
                    }
                }
                if g.source.trim().is_empty() {
                    return Err(FieldError::new(
                        at.index(i).key("source"),
                        "say where the values come from",
                    ));
                }
            }
        }
        Ok(())
    }
}

/// `serde_json` appends " at line L column C"; the error says it first.
fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) => message[..i].to_owned(),
        None => message.to_owned(),
    }
}

/// A field error placed at its line.
pub(crate) fn located(path: &Path, locator: &Locator, e: FieldError) -> SuiteError {
    let (line, column) = locator.nearest(&e.field);
    SuiteError::Invalid {
        file: path.to_owned(),
        line,
        column,
        field: e.field.to_string(),
        message: e.message,
    }
}
