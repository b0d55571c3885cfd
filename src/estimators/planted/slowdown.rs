//! A planted slowdown: a correct estimator made slower, for `furnace compare` to show that
//! it flags a performance regression. Each sample runs the base's walk once into the
//! output, then `factor − 1` more walks in expectation (whole walks, then one more with
//! the fractional part's probability) into a scratch tally that is thrown away. The
//! extra walks draw from a copy of the sample's generator, so the batch stream, and so
//! every estimate, stays bit-identical to the base's: only the time per sample grows,
//! by `factor` (and the efficiency `1/(σ² t)` falls by it).

use super::super::estimate::Diagnostic;
use super::super::estimator::{Applicability, Estimator, Tuned, TuningJob};
use super::super::splats::Splats;
use super::super::PathTracer;
use super::PlantedBug;
use crate::scene::Scene;
use crate::sensors::Sensor;
use crate::Generator;
use rand::RngExt;
use std::cell::RefCell;

/// `base` doing `factor` times its work per sample (see the module).
#[derive(Clone, Debug)]
pub struct Slowdown<T = PathTracer> {
    inner: T,
    factor: f64,
}

impl Slowdown<PathTracer> {
    /// 1.5 × the work of BSDF-sampling path tracing.
    pub fn new() -> Self {
        Self::on(PathTracer::bsdf(), 1.5)
    }
}

impl Default for Slowdown<PathTracer> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Estimator> Slowdown<T> {
    /// `base` doing `factor` (≥ 1; less is taken as 1) times its work per sample.
    pub fn on(base: T, factor: f64) -> Self {
        Self {
            inner: base,
            factor: if factor >= 1.0 { factor } else { 1.0 },
        }
    }
}

thread_local! {
    /// Where the extra walks go: one tally per thread, reused while the sensor's shape
    /// stays the same.
    static SCRATCH: RefCell<Option<Splats>> = const { RefCell::new(None) };
}

impl<T: Estimator> Estimator for Slowdown<T> {
    fn name(&self) -> String {
        format!(
            "planted::Slowdown (×{}) — {}",
            self.factor,
            self.inner.name()
        )
    }
    fn applies(&self, scene: &Scene, sensor: &dyn Sensor) -> Applicability {
        self.inner.applies(scene, sensor)
    }
    fn terms(&self) -> usize {
        self.inner.terms()
    }
    fn max_depth(&self) -> Option<usize> {
        self.inner.max_depth()
    }
    fn sample(&self, scene: &Scene, sensor: &dyn Sensor, rng: &mut Generator, out: &mut Splats) {
        self.inner.sample(scene, sensor, rng, out);
        let mut spare = rng.clone();
        let mut extra = self.factor - 1.0;
        SCRATCH.with(|cell| {
            let mut cell = cell.borrow_mut();
            let (n, terms) = (sensor.measurements(), self.inner.terms().max(1));
            let scratch = match &mut *cell {
                Some(s) if s.measurements() == n && s.terms() == terms => s,
                other => other.insert(Splats::new(n, terms)),
            };
            while extra > 0.0 {
                if extra >= 1.0 || spare.random::<f64>() < extra {
                    scratch.begin();
                    self.inner.sample(scene, sensor, &mut spare, scratch);
                    scratch.end();
                }
                extra -= 1.0;
            }
        });
    }
    fn diagnostics(&self, scene: &Scene, sensor: &dyn Sensor) -> Vec<Diagnostic> {
        self.inner.diagnostics(scene, sensor)
    }
    /// The base tuned as it would be alone, slowed as before.
    fn tuned(&self, scene: &Scene, sensor: &dyn Sensor, job: TuningJob) -> Tuned {
        let factor = self.factor;
        self.inner
            .tuned(scene, sensor, job)
            .map(|inner| Box::new(Slowdown { inner, factor }))
    }
    fn planted(&self) -> Option<PlantedBug> {
        Some(PlantedBug::Slowdown {
            factor: self.factor,
        })
    }
}
