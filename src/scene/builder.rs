//! Building a scene from a list of primitives and lights.

use super::bsdf::Bsdf;
use super::emitter::{DeltaKind, DeltaLight, DiffuseEmission};
use super::error::{SceneError, SceneResult};
use super::features::SceneFeatures;
use super::model::{Primitive, Radiance, Scene, VertexInfo};
use super::shape::AxisAlignedBox;
use super::surface::PrimitiveId;
use std::sync::Arc;

/// Collects primitives and lights; [`SceneBuilder::build`] derives the features it can
/// (lights, BSDFs) and takes the author's word for the geometric ones (closed,
/// occlusion), which default to the conservative `open` and `occluded`.
#[derive(Debug, Default)]
pub struct SceneBuilder {
    primitives: Vec<Primitive>,
    delta_lights: Vec<Arc<dyn DeltaLight>>,
    closed: bool,
    unoccluded: bool,
}

impl SceneBuilder {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a primitive and returns its id.
    pub fn add(&mut self, primitive: Primitive) -> PrimitiveId {
        self.primitives.push(primitive);
        PrimitiveId(self.primitives.len() - 1)
    }

    /// Adds the six faces of a box, all with the same BSDF and emission.
    pub fn add_box(
        &mut self,
        aabox: &AxisAlignedBox,
        bsdf: Arc<dyn Bsdf>,
        emission: Option<DiffuseEmission>,
    ) -> Vec<PrimitiveId> {
        aabox
            .faces()
            .into_iter()
            .map(|face| {
                self.add(Primitive {
                    shape: Arc::new(face),
                    bsdf: bsdf.clone(),
                    emission: emission.map(|e| Arc::new(e) as _),
                })
            })
            .collect()
    }

    pub fn add_light(&mut self, light: impl DeltaLight + 'static) -> &mut Self {
        self.delta_lights.push(Arc::new(light));
        self
    }

    /// Declares that every ray leaving a surface hits a surface.
    pub fn closed(&mut self, closed: bool) -> &mut Self {
        self.closed = closed;
        self
    }

    /// Declares that no surface blocks the segment between two others.
    pub fn unoccluded(&mut self, unoccluded: bool) -> &mut Self {
        self.unoccluded = unoccluded;
        self
    }

    pub fn build(self) -> SceneResult<Scene> {
        if self.primitives.is_empty() && self.delta_lights.is_empty() {
            return Err(SceneError::Configuration {
                name: "scene",
                reason: "it has no primitives and no lights; add at least one".into(),
            });
        }
        let mut bsdfs: Vec<&'static str> = Vec::new();
        for p in &self.primitives {
            if !bsdfs.contains(&p.bsdf.name()) {
                bsdfs.push(p.bsdf.name());
            }
        }
        let features = SceneFeatures {
            closed: self.closed,
            occlusion: !self.unoccluded,
            area_lights: self.primitives.iter().any(|p| p.emission.is_some()),
            delta_position_lights: self
                .delta_lights
                .iter()
                .any(|l| l.kind() == DeltaKind::Position),
            delta_direction_lights: self
                .delta_lights
                .iter()
                .any(|l| l.kind() == DeltaKind::Direction),
            bsdfs,
            reciprocal: self.primitives.iter().all(|p| p.bsdf.is_reciprocal()),
            energy_conserving: self.primitives.iter().all(|p| p.bsdf.conserves_energy()),
            scattering: self.primitives.iter().any(|p| !p.bsdf.is_black()),
            delta_bsdfs: self.primitives.iter().any(|p| p.bsdf.is_delta()),
        };
        let mut total = 0.0;
        let area_cdf = self
            .primitives
            .iter()
            .map(|p| {
                total += p.shape.area();
                total
            })
            .collect();
        let power: Vec<f64> = self.primitives.iter().map(Primitive::power).collect();
        let mut running = 0.0;
        let power_cdf = power
            .iter()
            .map(|p| {
                running += p;
                running
            })
            .collect();
        let delta_power = self.delta_lights.iter().map(|l| l.power()).sum();
        let total_power = running;
        let pmf: Vec<f64> = power
            .iter()
            .map(|&phi| if phi > 0.0 { phi / total_power } else { 0.0 })
            .collect();
        let last_emitter = power.iter().rposition(|&p| p > 0.0);
        // One emitter, every other power exactly 0 and `Σ Φ` finite: the running sums are
        // 0 before it and `Σ Φ` from it on, so the search finds it for every `u ≥ 0`.
        let emitters = power.iter().filter(|&&p| p > 0.0).count();
        let none_negative = power.iter().all(|&p| p >= 0.0);
        let single_emitter = match last_emitter {
            Some(k)
                if emitters == 1
                    && none_negative
                    && total_power > 0.0
                    && total_power.is_finite() =>
            {
                Some((PrimitiveId(k), pmf[k]))
            }
            _ => None,
        };
        let vertex_info = self
            .primitives
            .iter()
            .zip(&pmf)
            .map(|(p, &pmf)| VertexInfo {
                radiance: Radiance::of(p),
                selectable: pmf != 0.0,
                black: p.bsdf.is_black(),
                delta: p.bsdf.is_delta(),
                lambertian: p.bsdf.as_lambertian(crate::sealed::Only).copied(),
            })
            .collect();
        let pdf_area = self.primitives.iter().map(|p| p.shape.pdf_area()).collect();
        Ok(Scene {
            primitives: self.primitives,
            delta_lights: self.delta_lights,
            features,
            area_cdf,
            power,
            power_cdf,
            pmf,
            last_emitter,
            single_emitter,
            vertex_info,
            pdf_area,
            delta_power,
        })
    }
}
