//! From a parsed suite to runnable cases: scenes and sensors built, closed forms computed,
//! estimators constructed, budgets turned into plans. Everything that can refuse a suite
//! does so here, before any sampling.

use super::error::{FieldError, SuiteError};
use super::locate::{JsonPath, Locator};
use super::spec::{located, Budget, Case, Expected, Suite};
use crate::estimators::Estimator;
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
            .cases
            .iter()
            .enumerate()
            .map(|(i, c)| resolve_case(i, c).map_err(|e| located(path, &Locator::new(&text), e)))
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

fn resolve_case(index: usize, case: &Case) -> Result<ResolvedCase, FieldError> {
    let at = JsonPath::root().key("cases").index(index);
    let scene_at = at.key("scene").key(case.scene.name());
    let built = case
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
        sensors.push(ResolvedSensor {
            kind: spec.name(),
            sensor: b.sensor,
            expected,
            source,
        });
    }
    let estimators = case
        .estimators
        .iter()
        .map(|n| ResolvedEstimator {
            name: n.as_str(),
            planted: n.entry().planted(),
            estimator: n.entry().build(),
        })
        .collect();
    Ok(ResolvedCase {
        index,
        spec: case.clone(),
        scene: built.scene,
        sensors,
        estimators,
    })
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
