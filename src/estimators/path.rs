//! Path tracing from the sensor: `L(x, ω) ≈ Le(x, ω) + f_s(x, ωi → ω) L(y, −ωi) / p⊥(ωi)`
//! along one random walk (operator-formulation note, version 0.1; Kajiya 1986; Veach
//! 1997, §10.2), estimating `⟨We, Li⟩` with `r ~ p₀` drawn from the sensor. Options:
//! next-event estimation (light sampled at each vertex, by area or solid angle; delta
//! lights summed), MIS of light and BSDF sampling (Veach 1997, §9.2), Russian roulette,
//! a depth limit and depth-resolved output (`Tᵏ Le` per `k`).

use super::estimator::{Applicability, Estimator, Tuned, TuningJob};
use super::lights::{
    area_light_pdf, chooses_emitter, has_samplable_light, sample_area_light, EmitterSampling,
};
use super::mis::Heuristic;
use super::rules::{Exact, Rules};
use super::splats::Splats;
use super::tuning::Pilot;
use super::walk::{uniform_pair, NextEvent, Walk};
use super::Diagnostic;
use crate::scene::bsdf::Transport;
use crate::scene::{Scene, SurfacePoint, VertexInfo};
use crate::sensors::{Sensor, SensorRay};
use crate::Generator;
use glam::{DVec2, DVec3};
use rand::RngExt;

/// A path tracer; see the module docs. Build one with [`PathTracer::new`] and the
/// `with_*` methods, or take a preset ([`PathTracer::uniform`], …).
#[derive(Clone, Debug)]
pub struct PathTracer {
    pub walk: Walk,
    pub emitters: EmitterSampling,
}

/// The vertex a path left from: where its direction was drawn, with which density.
#[derive(Clone, Copy, Debug)]
struct Previous {
    point: DVec3,
    /// Density of the direction in solid angle (`p⊥ |cos θ|`; read by MIS alone, 0 at a
    /// start vertex without MIS).
    pdf: f64,
    /// Whether light was sampled there (the emission found next competes with it).
    next_event: bool,
}

super::walk::walk_builders!(PathTracer);

impl PathTracer {
    pub fn new(walk: Walk) -> Self {
        Self {
            walk,
            emitters: EmitterSampling::ByArea,
        }
    }
    /// Version 0.1: uniform projected-solid-angle sampling, no light sampling.
    pub fn uniform() -> Self {
        Self::new(Walk::uniform())
    }
    /// BSDF sampling, no light sampling.
    pub fn bsdf() -> Self {
        Self::new(Walk::bsdf())
    }
    /// BSDF sampling with next-event estimation.
    pub fn nee() -> Self {
        Self::bsdf().with_next_event(NextEvent::Always)
    }
    /// BSDF and light sampling combined by the balance heuristic.
    pub fn mis_balance() -> Self {
        Self::bsdf().with_next_event(NextEvent::Mis(Heuristic::Balance))
    }
    /// BSDF and light sampling combined by the power heuristic (β = 2).
    pub fn mis_power() -> Self {
        Self::bsdf().with_next_event(NextEvent::Mis(Heuristic::POWER))
    }

    pub fn with_emitter_sampling(mut self, sampling: EmitterSampling) -> Self {
        self.emitters = sampling;
        self
    }

    fn next_event_active(&self, scene: &Scene) -> bool {
        !matches!(self.walk.next_event, NextEvent::None)
            && (!self.walk.skips.unlit_nee || has_samplable_light(scene))
    }

    /// Direct light at `x`: one area-emitter sample plus every delta light, for a vertex
    /// whose scattering toward `ωi` is `at(ωi, mis)`: its value (per projected solid angle)
    /// and, where `mis` asks, its own direction sampler's density `pdf⊥(ωi)` (else 0), so
    /// that one query gives both.
    #[inline]
    fn direct(
        &self,
        rules: &impl Rules,
        scene: &Scene,
        x: &SurfacePoint,
        at: impl Fn(DVec3, bool) -> (f64, f64),
        rng: &mut Generator,
    ) -> f64 {
        let skips = &self.walk.skips;
        let test_visibility = !skips.visibility || scene.features().occlusion;
        let u_select: f64 = if chooses_emitter(scene) {
            rng.random()
        } else {
            0.0
        };
        let u = DVec2::new(rng.random(), rng.random());
        let mis = matches!(self.walk.next_event, NextEvent::Mis(_));
        let mut total = 0.0;
        if let Some(ls) = sample_area_light(scene, self.emitters, x.point, u_select, u) {
            let (f, pdf_projected) = at(ls.direction, mis);
            if f != 0.0 && ls.le != 0.0 && (!test_visibility || scene.visible(x, &ls.point)) {
                let cos = x.normal.dot(ls.direction).abs();
                let mut c = f * ls.le * rules.connection_cosine(cos) / ls.pdf;
                if let NextEvent::Mis(h) = &self.walk.next_event {
                    let p_dir = pdf_projected * cos;
                    if !(skips.single_strategy_mis && p_dir == 0.0) {
                        c *= rules.next_event_weight(h, ls.pdf, p_dir);
                    }
                }
                total += c;
            }
        }
        for light in scene.delta_lights() {
            let Some(inc) = light.incidence(x.point) else {
                continue;
            };
            let (f, _) = at(inc.direction, false);
            if f != 0.0 && (!test_visibility || scene.unoccluded(x, inc.direction, inc.distance)) {
                let cos = x.normal.dot(inc.direction).abs();
                total += f * inc.irradiance_normal * rules.connection_cosine(cos);
            }
        }
        total
    }

    /// The weight `w` and `Le(x, ωo)` of the emission found at `x` (with its primitive's
    /// [`VertexInfo`]) by a direction drawn at `prev`, passed to `add` where neither is 0.
    /// After a next event without MIS the weight is known first (0 on a samplable
    /// emitter: the next event counted it), and `Le` is not evaluated where it is 0;
    /// otherwise `Le` comes first, and the MIS weight only where something is emitted.
    #[inline]
    fn add_emission(
        &self,
        rules: &impl Rules,
        scene: &Scene,
        prev: &Option<Previous>,
        (x, info): (&SurfacePoint, &VertexInfo),
        wo: DVec3,
        add: impl FnOnce(f64, f64),
    ) {
        let after_next_event = prev.is_some_and(|p| p.next_event);
        if after_next_event && matches!(self.walk.next_event, NextEvent::Always) {
            let w = rules.found_after_next_event(info.selectable);
            if w != 0.0 {
                let le = scene.le_at(info, x, wo);
                if le != 0.0 {
                    add(w, le);
                }
            }
            return;
        }
        let le = scene.le_at(info, x, wo);
        if le != 0.0 {
            let w = self.emission_weight(rules, scene, prev, x);
            if w != 0.0 {
                add(w, le);
            }
        }
    }

    /// The MIS (or NEE) weight of emission found at `x` by a direction drawn at `prev`.
    #[inline]
    fn emission_weight(
        &self,
        rules: &impl Rules,
        scene: &Scene,
        prev: &Option<Previous>,
        x: &SurfacePoint,
    ) -> f64 {
        let Some(prev) = prev.filter(|p| p.next_event) else {
            return 1.0;
        };
        match &self.walk.next_event {
            NextEvent::None => 1.0,
            NextEvent::Always => {
                rules.found_after_next_event(scene.emitter_pmf(x.primitive) != 0.0)
            }
            NextEvent::Mis(h) => {
                let p_light = area_light_pdf(scene, self.emitters, prev.point, x);
                if self.walk.skips.single_strategy_mis && p_light == 0.0 {
                    1.0
                } else {
                    rules.found_weight(h, prev.pdf, p_light)
                }
            }
        }
    }

    /// Traces one path from the sensor ray `sr` into `out`.
    pub fn trace(
        &self,
        scene: &Scene,
        sensor: &dyn Sensor,
        sr: SensorRay,
        rng: &mut Generator,
        out: &mut Splats,
    ) {
        self.trace_by(&Exact, scene, sensor, sr, rng, out)
    }

    /// [`PathTracer::trace`] with the walk's factors taken from `rules`.
    #[inline]
    pub(crate) fn trace_by(
        &self,
        rules: &impl Rules,
        scene: &Scene,
        sensor: &dyn Sensor,
        sr: SensorRay,
        rng: &mut Generator,
        out: &mut Splats,
    ) {
        let walk = &self.walk;
        let j = sr.measurement;
        let beta0 = sr.weight;
        let mut beta = beta0;
        let next_event = self.next_event_active(scene);
        let mut prev: Option<Previous> = None;
        if let Some(x0) = sr.start.filter(|_| next_event) {
            let d = self.direct(
                rules,
                scene,
                &x0,
                |w, _| {
                    sensor
                        .start_importance(&x0, w)
                        .map_or((0.0, 0.0), |s| (s.importance, s.pdf_projected))
                },
                rng,
            );
            out.add_bounce(j, 0, d);
            // The direction's density is read by MIS alone.
            let pdf = if matches!(walk.next_event, NextEvent::Mis(_)) {
                let w = sr.ray.direction;
                let p = sensor
                    .start_importance(&x0, w)
                    .map_or(0.0, |s| s.pdf_projected);
                p * x0.normal.dot(w).abs()
            } else {
                0.0
            };
            prev = Some(Previous {
                point: x0.point,
                pdf,
                next_event: true,
            });
        }
        let limit = walk.depth_limit(rules);
        // Read once a path: the direction sampler and the roulette.
        let plan = walk.vertex_plan();
        let mut ray = sr.ray;
        let mut depth = 0;
        while let Some(hit) = scene.intersect(&ray, f64::INFINITY) {
            let x = hit.surface;
            let info = scene.vertex_info(x.primitive);
            let wo = -ray.direction;
            self.add_emission(rules, scene, &prev, (&x, info), wo, |w, le| {
                out.add_bounce(j, depth, beta * w * le)
            });
            if limit.is_some_and(|k| depth >= k) {
                break;
            }
            if walk.skips.dead_bounces && info.black {
                break;
            }
            let at = plan.at(scene.bsdf(&x), info.lambertian);
            let frame = scene.frame(&x);
            let wo_local = frame.to_local(wo);
            // A delta BSDF has no value at a light sample's direction: no next event there,
            // and what the drawn direction finds is BSDF sampling's alone.
            let next_event_here = next_event && !info.delta;
            if next_event_here {
                let d = self.direct(
                    rules,
                    scene,
                    &x,
                    |wi, mis| {
                        let wi = frame.to_local(wi);
                        let f = at.eval(wi, wo_local);
                        let pdf = if mis && f != 0.0 {
                            at.pdf(wo_local, wi, Transport::Radiance)
                        } else {
                            0.0
                        };
                        (f, pdf)
                    },
                    rng,
                );
                if d != 0.0 {
                    out.add_bounce(j, depth + 1, beta * d);
                }
            }
            let u = DVec2::new(rng.random(), rng.random());
            let Some(s) = rules.scatter(&at, wo_local, u, Transport::Radiance) else {
                break;
            };
            beta *= s.value / rules.divisor_pdf(s.pdf);
            depth += 1;
            if !beta.is_finite() {
                // The sample is undefined from here on: record it so that it is counted,
                // never let roulette or a depth limit drop it.
                out.add_bounce(j, depth, f64::NAN);
                break;
            }
            match plan.roulette.play(rules, beta / beta0, depth, rng.random()) {
                Some(factor) => beta *= factor,
                None => break,
            }
            let wi = frame.to_world(s.direction);
            // Without next events `prev` is read as `None` would be: it stays `None`.
            if next_event {
                prev = Some(Previous {
                    point: x.point,
                    pdf: s.pdf * s.direction.z.abs(),
                    next_event: next_event_here,
                });
            }
            ray = x.spawn_unit(wi);
        }
    }
}

impl Estimator for PathTracer {
    fn name(&self) -> String {
        let ne = match &self.walk.next_event {
            NextEvent::None => String::new(),
            NextEvent::Always => format!("; next-event estimation by {}", self.emitters.name()),
            NextEvent::Mis(h) => format!(
                "; MIS ({}) with light sampling by {}",
                h.name(),
                self.emitters.name()
            ),
        };
        format!("path tracing ({}{ne})", self.walk.describe())
    }

    fn applies(&self, scene: &Scene, _sensor: &dyn Sensor) -> Applicability {
        let f = scene.features();
        if f.delta_bsdfs && !self.walk.directions.samples_deltas() {
            return Applicability::not(format!(
                "the scene has a delta BSDF (a smooth dielectric), whose mirror and refraction directions {} never draws",
                self.walk.directions.name()
            ));
        }
        if matches!(self.walk.next_event, NextEvent::None) {
            if f.delta_position_lights {
                return Applicability::not(
                    "the scene has a point light (a delta in position), which a path without next-event estimation never hits",
                );
            }
            if f.delta_direction_lights {
                return Applicability::not(
                    "the scene has a collimated beam (a delta in direction), which a path without next-event estimation never hits",
                );
            }
        }
        match self.walk.endless(scene) {
            Some(reason) => Applicability::not(reason),
            None => Applicability::Applies,
        }
    }

    fn terms(&self) -> usize {
        self.walk.terms()
    }

    fn max_depth(&self) -> Option<usize> {
        self.walk.max_depth
    }

    fn sample(&self, scene: &Scene, sensor: &dyn Sensor, rng: &mut Generator, out: &mut Splats) {
        self.sample_by(&Exact, scene, sensor, rng, out)
    }

    fn tuned(&self, scene: &Scene, sensor: &dyn Sensor, job: TuningJob) -> Tuned {
        Tuned::from(self.tuned_for(scene, sensor, job))
    }

    fn diagnostics(&self, scene: &Scene, _sensor: &dyn Sensor) -> Vec<Diagnostic> {
        let mut out = self.walk.diagnostics(scene);
        // Pure NEE that samples a touching emitter by area (MIS weights bound the
        // contact's 1/r²; an exact solid-angle sampler or a cone has none).
        if matches!(self.walk.next_event, super::NextEvent::Always) {
            let contacts = crate::scene::contact::emitters_meeting_surfaces(scene);
            let pairs = contacts
                .iter()
                .filter(|c| {
                    let emitter = scene.primitive(c.emitter).shape.as_ref();
                    self.emitters.by_area_from(emitter, c.just_off())
                })
                .count();
            if pairs > 0 {
                out.push(Diagnostic::EdgeOfEmitter { pairs });
            }
        }
        out
    }
}

impl PathTracer {
    /// This tracer with its walk's free choices made for `scene` and `sensor` by a
    /// pilot on `job`'s stream ([`Estimator::tuned`]; `None`: nothing to choose; `Err`: why
    /// the pilot could not).
    pub(crate) fn tuned_for(
        &self,
        scene: &Scene,
        sensor: &dyn Sensor,
        job: TuningJob,
    ) -> Option<Result<Self, String>> {
        // One path per measurement a sample.
        let pilot = Pilot::new(sensor, self.terms(), sensor.measurements(), job);
        let walk = self.walk.tuned(
            &pilot,
            |walk| Self {
                walk,
                ..self.clone()
            },
            |tracer, rules, rng, out| tracer.sample_by(rules, scene, sensor, rng, out),
        )?;
        Some(walk.map(|walk| Self {
            walk,
            ..self.clone()
        }))
    }

    /// [`Estimator::sample`] with the walk's factors taken from `rules`.
    pub(crate) fn sample_by(
        &self,
        rules: &impl Rules,
        scene: &Scene,
        sensor: &dyn Sensor,
        rng: &mut Generator,
        out: &mut Splats,
    ) {
        // The pairs the sensor reads, and no others.
        let (position, direction) = sensor.ray_draws();
        for j in 0..sensor.measurements() {
            let mut r = rng.for_path();
            let u1 = uniform_pair(position, &mut r);
            let u2 = uniform_pair(direction, &mut r);
            if let Some(sr) = sensor.sample_ray(j, u1, u2) {
                self.trace_by(rules, scene, sensor, sr, &mut r, out);
            }
        }
    }
}
