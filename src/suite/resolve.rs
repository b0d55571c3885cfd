//! From a parsed suite to runnable cases: scenes and sensors built, closed forms computed,
//! estimators constructed, budgets turned into plans. Everything that can refuse a suite
//! does so here, before any sampling.

use super::error::{FieldError, SuiteError};
use super::locate::{JsonPath, Locator};
use super::spec::{located, Budget, Case, Expected, Precision, Suite};
use crate::estimators::{Estimator, WalkOptions};
use crate::scene::named::{AnalyticScene, BounceTerm, Truncated};
use crate::scene::shape::SinglePrecision;
use crate::scene::Scene;
use crate::sensors::Sensor;
use std::path::{Path, PathBuf};

/// A suite ready to run.
pub struct ResolvedSuite {
    pub file: PathBuf,
    /// The file's text, kept so that shards can carry it and a merge can check it.
    pub text: String,
    pub suite: Suite,
    pub cases: Vec<ResolvedCase>,
}

pub struct ResolvedCase {
    pub index: usize,
    pub spec: Case,
    pub scene: Scene,
    pub sensors: Vec<ResolvedSensor>,
    pub estimators: Vec<ResolvedEstimator>,
}

pub struct ResolvedSensor {
    pub kind: &'static str,
    pub sensor: Box<dyn Sensor>,
    /// One per measurement.
    pub expected: Vec<f64>,
    pub source: String,
}

pub struct ResolvedEstimator {
    pub name: &'static str,
    pub planted: bool,
    pub estimator: Box<dyn Estimator>,
    /// Per sensor, the expected values of an estimator that does not estimate what the
    /// sensor's own values are (a depth-limited one, whose closed form is the truncated
    /// Neumann sum), with their source; `None`: the sensor's.
    pub expected: Vec<Option<(Vec<f64>, String)>>,
}

impl ResolvedEstimator {
    /// The values `sensor` is judged against with this estimator, and their source.
    pub fn expected<'a>(
        &'a self,
        index: usize,
        sensor: &'a ResolvedSensor,
    ) -> (&'a [f64], &'a str) {
        match self.expected.get(index) {
            Some(Some((values, source))) => (values, source),
            _ => (&sensor.expected, &sensor.source),
        }
    }
}

impl ResolvedSuite {
    /// Reads, checks and resolves a suite file.
    pub fn load(path: &Path) -> Result<Self, SuiteError> {
        let text = super::spec::read_suite_text(path)?;
        Self::from_text(text, path)
    }

    /// Resolves suite text; `path` names it in errors.
    pub fn from_text(text: String, path: &Path) -> Result<Self, SuiteError> {
        let suite = Suite::parse(&text, path)?;
        let cases = suite
            .every_case()
            .into_iter()
            .enumerate()
            .map(|(i, (c, at))| {
                resolve_case(i, c, at)
                    .map_err(|e| suite.at_sweep_value(i, e))
                    .map_err(|e| located(path, &Locator::new(&text), e))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            file: path.to_owned(),
            text,
            suite,
            cases,
        })
    }
}

impl ResolvedCase {
    pub fn scene_name(&self) -> &'static str {
        self.spec.scene.name()
    }

    pub fn budget(&self) -> Budget {
        self.spec.budget
    }
}

fn resolve_case(index: usize, case: &Case, at: JsonPath) -> Result<ResolvedCase, FieldError> {
    let scene_at = at.key("scene").key(case.scene.name());
    let mut built = case
        .scene
        .recipe()
        .build()
        .map_err(|e| FieldError::new(scene_at.clone(), e.to_string()))?;
    if matches!(case.expected, Expected::ClosedForm) && built.analytic.is_none() {
        return Err(FieldError::new(
            at.key("expected"),
            format!(
                "scene `{}` has no closed form: give the expected values with their source ({{\"given\": [{{\"values\": [...], \"source\": \"...\"}}]}})",
                case.scene.name()
            ),
        ));
    }
    let mut sensors = Vec::new();
    for (i, spec) in case.sensors.iter().enumerate() {
        let sensor_at = at.key("sensors").index(i).key(spec.name());
        let fail = |m: String| FieldError::new(sensor_at.clone(), m);
        let b = spec
            .recipe()
            .build(&built.scene)
            .map_err(|e| fail(e.to_string()))?;
        b.sensor
            .validate(&built.scene)
            .map_err(|e| fail(e.to_string()))?;
        let m = b.sensor.measurements();
        let (expected, source) = match (&case.expected, &built.analytic) {
            (Expected::Given(given), _) => {
                let g = &given[i];
                if g.values.len() != m {
                    return Err(FieldError::new(
                        at.key("expected").key("given").index(i).key("values"),
                        format!(
                            "{} values for a sensor of {m} measurements: give one per measurement",
                            g.values.len()
                        ),
                    ));
                }
                (g.values.clone(), g.source.clone())
            }
            (Expected::ClosedForm, Some(a)) => (
                b.closed_form(a.as_ref()).map_err(fail)?,
                format!("closed form: {}", case.scene.recipe().closed_form()),
            ),
            (Expected::ClosedForm, None) => unreachable!("refused above"),
        };
        if let Some((k, v)) = expected.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(FieldError::new(
                scene_at.clone(),
                format!(
                    "the expected value of sensor {i}, measurement {k}, is {v}: it leaves the range of f64 (|x| < 1.8e308), so no estimate can be judged against it; scale the emission down"
                ),
            ));
        }
        sensors.push(ResolvedSensor {
            kind: spec.name(),
            sensor: b.sensor,
            expected,
            source,
        });
    }
    // An f32 twin runs on shapes of its own: the sensors' closed forms were taken on the
    // f64 scene above, and the sensors are built again on the twin, where they run.
    if case.precision == Precision::F32 {
        built.scene = built.scene.map_shapes(SinglePrecision::wrap);
        for (i, (spec, s)) in case.sensors.iter().zip(&mut sensors).enumerate() {
            let fail = |m: String| FieldError::new(at.key("sensors").index(i).key(spec.name()), m);
            let b = spec
                .recipe()
                .build(&built.scene)
                .map_err(|e| fail(e.to_string()))?;
            b.sensor
                .validate(&built.scene)
                .map_err(|e| fail(e.to_string()))?;
            s.sensor = b.sensor;
        }
    }
    let options = WalkOptions {
        roulette: case.roulette,
        max_depth: case.max_depth,
        depth_resolved: case.depth_resolved,
    };
    let mut estimators = Vec::new();
    for (j, n) in case.estimators.iter().enumerate() {
        let estimator = n.entry().build_with(&options).ok_or_else(|| {
            FieldError::new(
                at.key("estimators").index(j),
                format!(
                    "`{}` takes no roulette or depth options (it is a planted bug as it stands): run it in a case without them",
                    n.as_str()
                ),
            )
        })?;
        let expected = match (estimator.max_depth(), &case.expected, &built.analytic) {
            (Some(k), Expected::ClosedForm, Some(a)) if estimator.terms() == k + 1 => sensors
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    bounce_terms(a.as_ref(), s, k).map(Some).map_err(|e| {
                        FieldError::new(
                            at.key("depth_resolved"),
                            format!(
                                "the bounce terms Tᵏ Le, k = 0..={k}, of scene `{}` are not known for sensor {i} ({e}): give the expected values",
                                case.scene.name()
                            ),
                        )
                    })
                })
                .collect::<Result<Vec<_>, FieldError>>()?,
            (Some(k), Expected::ClosedForm, Some(a)) if estimator.terms() == 1 => {
                let truncated = Truncated {
                    scene: a.as_ref(),
                    max_bounce: k,
                };
                sensors
                    .iter()
                    .enumerate()
                    .map(|(i, s)| {
                        let values = s.sensor.closed_form(&truncated).map_err(|e| {
                            FieldError::new(
                                at.key("estimators").index(j),
                                format!(
                                    "`{}` stops after {k} bounces, so its expected value is the truncated sum Σₖ₌₀^{k} Tᵏ Le, which scene `{}` cannot give for sensor {i} ({e}): give the expected values",
                                    n.as_str(),
                                    case.scene.name()
                                ),
                            )
                        })?;
                        Ok(Some((
                            values,
                            format!(
                                "closed form truncated after {k} bounces (Σₖ₌₀^{k} Tᵏ Le): {}",
                                case.scene.recipe().closed_form()
                            ),
                        )))
                    })
                    .collect::<Result<Vec<_>, FieldError>>()?
            }
            _ => Vec::new(),
        };
        estimators.push(ResolvedEstimator {
            name: n.as_str(),
            planted: n.entry().planted(),
            estimator,
            expected,
        });
    }
    Ok(ResolvedCase {
        index,
        spec: case.clone(),
        scene: built.scene,
        sensors,
        estimators,
    })
}

/// The closed forms of a depth-resolved estimator on `sensor`: each measurement's bounce
/// terms `k = 0..=max_bounce`, measurement-major (as in `Estimate::values`).
fn bounce_terms(
    analytic: &dyn AnalyticScene,
    sensor: &ResolvedSensor,
    max_bounce: usize,
) -> Result<(Vec<f64>, String), String> {
    let per_term = (0..=max_bounce)
        .map(|bounce| {
            sensor
                .sensor
                .closed_form(&BounceTerm {
                    scene: analytic,
                    bounce,
                })
                .map_err(|e| e.to_string())
        })
        .collect::<Result<Vec<_>, _>>()?;
    let m = sensor.sensor.measurements();
    let values = (0..m)
        .flat_map(|j| per_term.iter().map(move |t| t[j]))
        .collect();
    Ok((
        values,
        format!("closed form of each bounce term Tᵏ Le, k = 0..={max_bounce}"),
    ))
}

impl std::fmt::Debug for ResolvedSuite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ResolvedSuite")
            .field("file", &self.file)
            .field("name", &self.suite.name)
            .field("cases", &self.cases.len())
            .finish()
    }
}
