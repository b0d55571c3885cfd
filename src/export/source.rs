//! A renderer's chunks as the study engine's batches: chunk `index` of a job is one
//! render of `spp` samples per pixel, seeded `base + index × SEED_STEP` (mod 2³²), and
//! its pixel values are one sample of every measurement (a batch of one sample).

use super::renderer::{Renderer, RendererError};
use crate::estimators::{Applicability, BatchRecord, BatchTally, Estimator, Splats};
use crate::runner::Batch;
use crate::scene::Scene;
use crate::sensors::Sensor;
use crate::study::{JobPlan, Source, StudyError};
use crate::suite::Observer;

/// Seeds of consecutive chunks are this far apart: a render call seeds its passes and
/// blocks with `seed + i` (Mitsuba's scalar renderer), fewer than 4096 of them for a
/// chunk of at most 2¹⁶ samples per pixel.
const SEED_STEP: u32 = 4096;

/// The most chunks one job takes (its seeds then stay distinct in 32 bits).
pub(super) const MAX_CHUNKS: u64 = (1 << 32) / SEED_STEP as u64;

/// The renderer as the study engine names it: its samples come from [`RendererSource`],
/// never from [`Estimator::sample`], which records a non-finite value so that a live run
/// of it would fail instead of passing.
pub(super) struct RendererEstimator {
    pub(super) name: String,
    pub(super) applicability: Applicability,
}

impl Estimator for RendererEstimator {
    fn name(&self) -> String {
        self.name.clone()
    }
    fn applies(&self, _scene: &Scene, _sensor: &dyn Sensor) -> Applicability {
        self.applicability.clone()
    }
    fn sample(
        &self,
        _scene: &Scene,
        sensor: &dyn Sensor,
        _rng: &mut crate::Generator,
        out: &mut Splats,
    ) {
        for j in 0..sensor.measurements() {
            out.add(j, f64::NAN);
        }
    }
}

/// The renderer's chunks as batches of one sample: batch `b` of replica `r` is the chunk
/// of index `r × batches + b`, seeded `base + index × SEED_STEP` (mod 2³²).
pub(super) struct RendererSource<'r> {
    pub(super) renderer: &'r mut dyn Renderer,
    pub(super) spp: u32,
    pub(super) measurements: usize,
    pub(super) base: u32,
    pub(super) batches: u64,
    pub(super) stop: &'r dyn Fn() -> bool,
    pub(super) observer: &'r dyn Observer,
    pub(super) error: Option<RendererError>,
}

/// Chunks asked for at once (the stop flag is read between groups).
const GROUP: usize = 32;

impl Source for RendererSource<'_> {
    fn round(
        &mut self,
        plan: &JobPlan,
        from: u64,
        to: u64,
        fold: &mut dyn FnMut(u32, BatchRecord) -> Result<(), StudyError>,
    ) -> Result<bool, StudyError> {
        let items: Vec<(u32, u64)> = (from..to)
            .flat_map(|b| (0..plan.replicas).map(move |r| (r, b)))
            .collect();
        for group in items.chunks(GROUP) {
            if (self.stop)() {
                return Ok(false);
            }
            let seeds: Vec<u32> = group
                .iter()
                .map(|&(r, b)| {
                    let index = r as u64 * self.batches + b;
                    self.base
                        .wrapping_add((index as u32).wrapping_mul(SEED_STEP))
                })
                .collect();
            let chunks = match self.renderer.render(self.spp, &seeds) {
                Ok(c) => c,
                Err(e) => {
                    self.error = Some(e);
                    return Ok(false);
                }
            };
            let seconds = chunks.seconds / group.len().max(1) as f64;
            for (&(r, b), values) in group.iter().zip(&chunks.values) {
                let mut splats = Splats::new(self.measurements, 1);
                splats.begin();
                for (j, &v) in values.iter().enumerate() {
                    splats.add(j, v);
                }
                splats.end();
                let tally = BatchTally {
                    values: splats.finish(),
                    misplaced: 0,
                    seconds,
                    tails: splats.finish_tails(),
                };
                fold(
                    r,
                    Batch {
                        index: b,
                        samples: 1,
                        tally,
                    },
                )?;
                self.observer.sampled(1);
            }
        }
        Ok(true)
    }
}
