//! Adjoint particle tracing (light tracing): `I = ⟨Wi, Le⟩` with `W = We + K* G W`
//! estimated along a walk started at a light (operator-formulation note, "importance
//! transport" and version 0.1 of the adjoint estimator; Veach 1997, §4.A and ch. 5;
//! Arvo 1995). At a vertex reached from `ω_c` (pointing back to the light) the walk
//! scatters to `ω_n` with the adjoint BSDF, weight `f_s*(ω_n → ω_c)/p⊥(ω_n)`
//! (`Bsdf::eval_adjoint`, which for a non-reciprocal BSDF differs from `f_s`).
//!
//! Options: a connection to the sensor at every vertex ("direct importance", sensor
//! sampling: `f_s* |cos θ| G We / p`), and MIS of that connection with particles that
//! land on the sensor by BSDF sampling (Veach 1997, ch. 9).

use super::emission::{chooses_light, sample_particle, ParticleOrigin};
use super::estimator::{Applicability, Estimator, Tuned, TuningJob};
use super::mis::Heuristic;
use super::rules::{Exact, Rules};
use super::splats::Splats;
use super::tuning::Pilot;
use super::walk::{uniform_pair, NextEvent, Walk};
use super::Diagnostic;
use crate::scene::bsdf::Transport;
use crate::scene::emitter::DeltaKind;
use crate::scene::{Scene, SurfacePoint};
use crate::sensors::{Connection, Sensor};
use crate::space::Ray;
use crate::Generator;
use glam::{DVec2, DVec3};
use rand::RngExt;

/// A particle tracer; see the module docs.
#[derive(Clone, Debug)]
pub struct ParticleTracer {
    pub walk: Walk,
}

super::walk::walk_builders!(ParticleTracer);

impl ParticleTracer {
    pub fn new(walk: Walk) -> Self {
        Self { walk }
    }
    /// Version 0.1: uniform projected-solid-angle scattering, no connection to the
    /// sensor (only particles that land on it count).
    pub fn uniform() -> Self {
        Self::new(Walk::uniform())
    }
    /// BSDF sampling (of `K*`), no connection.
    pub fn bsdf() -> Self {
        Self::new(Walk::bsdf())
    }
    /// BSDF sampling with a connection to the sensor at every vertex.
    pub fn connect() -> Self {
        Self::bsdf().with_next_event(NextEvent::Always)
    }
    /// Connections and landings combined by the balance heuristic.
    pub fn mis_balance() -> Self {
        Self::bsdf().with_next_event(NextEvent::Mis(Heuristic::Balance))
    }
    /// Connections and landings combined by the power heuristic (β = 2).
    pub fn mis_power() -> Self {
        Self::bsdf().with_next_event(NextEvent::Mis(Heuristic::POWER))
    }

    /// `V` between a surface point and the connection's sensor point. A sensor on a
    /// surface in a scene without occluders needs no test; a point in free space (a
    /// pinhole) always does, since the scene's flag speaks of surfaces only.
    fn visible(&self, scene: &Scene, x: &SurfacePoint, c: &Connection) -> bool {
        match &c.surface {
            Some(y) => {
                (self.walk.skips.visibility && !scene.features().occlusion) || scene.visible(x, y)
            }
            None => scene.unoccluded(x, c.direction, c.distance),
        }
    }

    /// The MIS weight of a connection of density `p_connect` against drawing its
    /// direction with density `p_direction` (both in solid angle); `p_direction` is asked
    /// only when the weight needs it (MIS against a connection of finite density).
    #[inline]
    fn connection_weight(
        &self,
        rules: &impl Rules,
        p_connect: Option<f64>,
        p_direction: impl FnOnce() -> f64,
    ) -> f64 {
        let (NextEvent::Mis(h), Some(p)) = (&self.walk.next_event, p_connect) else {
            return 1.0;
        };
        let p_direction = p_direction();
        if self.walk.skips.single_strategy_mis && p_direction == 0.0 {
            return 1.0;
        }
        rules.next_event_weight(h, p, p_direction)
    }

    /// The weight of importance found by landing on the sensor after a direction drawn
    /// with solid-angle density `p_direction` from `from`, where a connection was made.
    #[inline]
    fn landing_weight(
        &self,
        rules: &impl Rules,
        sensor: &dyn Sensor,
        from: DVec3,
        at: &SurfacePoint,
        p_direction: f64,
    ) -> f64 {
        match &self.walk.next_event {
            NextEvent::None => 1.0,
            NextEvent::Always => {
                rules.found_after_next_event(sensor.connection_pdf(from, at) != 0.0)
            }
            NextEvent::Mis(h) => {
                let p_connect = sensor.connection_pdf(from, at);
                if self.walk.skips.single_strategy_mis && p_connect == 0.0 {
                    1.0
                } else {
                    rules.found_weight(h, p_direction, p_connect)
                }
            }
        }
    }

    /// Connects the light vertex of a particle to the sensor (bounce 0) with the
    /// connection's numbers `u`.
    fn connect_origin(
        &self,
        rules: &impl Rules,
        scene: &Scene,
        sensor: &dyn Sensor,
        origin: &ParticleOrigin,
        u: DVec2,
        out: &mut Splats,
    ) -> bool {
        match origin {
            ParticleOrigin::Surface { x, scale } => {
                let connection = sensor.sample_connection(x.point, u);
                let Some(c) = &connection else {
                    return true;
                };
                let le = scene.le(x, c.direction);
                if le == 0.0 || !self.visible(scene, x, c) {
                    return true;
                }
                let cos = x.normal.dot(c.direction).abs();
                let p_dir = || cos * std::f64::consts::FRAC_1_PI;
                let w = self.connection_weight(rules, c.pdf, p_dir);
                let g = rules.connection_cosine(cos);
                out.add_bounce(c.measurement, 0, *scale * le * g * c.importance * w);
                true
            }
            &ParticleOrigin::Point {
                position,
                light,
                scale,
            } => {
                let Some(c) = sensor.sample_connection(position, u) else {
                    return true;
                };
                let t_max = match c.surface {
                    Some(_) => c.distance * (1.0 - 1e-9),
                    None => c.distance,
                };
                let ray = Ray {
                    origin: position,
                    direction: c.direction,
                };
                if scene.intersect(&ray, t_max).is_some() {
                    return true;
                }
                let i = scene.delta_lights()[light]
                    .intensity(c.direction)
                    .unwrap_or(0.0);
                let p_dir = crate::space::sample::uniform_sphere_pdf;
                let w = self.connection_weight(rules, c.pdf, p_dir);
                out.add_bounce(c.measurement, 0, scale * i * c.importance * w);
                true
            }
            ParticleOrigin::Beam => false,
        }
    }
}

impl Estimator for ParticleTracer {
    fn name(&self) -> String {
        let ne = match &self.walk.next_event {
            NextEvent::None => String::new(),
            NextEvent::Always => "; connections to the sensor".to_string(),
            NextEvent::Mis(h) => format!("; MIS ({}) of connections and landings", h.name()),
        };
        format!("particle tracing ({}{ne})", self.walk.describe())
    }

    fn applies(&self, scene: &Scene, sensor: &dyn Sensor) -> Applicability {
        if scene.features().delta_bsdfs && !self.walk.directions.samples_deltas() {
            return Applicability::not(format!(
                "the scene has a delta BSDF (a smooth dielectric), whose mirror and refraction directions {} never draws",
                self.walk.directions.name()
            ));
        }
        let d = sensor.deltas();
        if d.direction {
            return Applicability::not(format!(
                "the {} is a delta in position and direction: no particle lands on it and no connection reaches it",
                sensor.name()
            ));
        }
        if d.position && matches!(self.walk.next_event, NextEvent::None) {
            return Applicability::not(format!(
                "the {} is a delta in position: a particle never hits it, and this tracer makes no connection to the sensor",
                sensor.name()
            ));
        }
        for l in scene.delta_lights() {
            let samplable = l
                .sample_emission(DVec2::splat(0.5), DVec2::splat(0.5))
                .is_some();
            let has_power = l.power() > 0.0;
            if !samplable || !has_power {
                return Applicability::not(format!(
                    "the scene's {} offers no emission sampling or no power to choose it by, so no particle can start from it",
                    l.name()
                ));
            }
            if l.kind() == DeltaKind::Position && l.intensity(DVec3::Z).is_none() {
                return Applicability::not(format!(
                    "the scene's {} gives no intensity, so its own light cannot be connected to the sensor",
                    l.name()
                ));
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
        self.walk.diagnostics(scene)
    }
}

impl ParticleTracer {
    /// This tracer with its walk's free choices made for `scene` and `sensor` by a
    /// pilot on `job`'s stream ([`Estimator::tuned`]; `None`: nothing to choose; `Err`: why
    /// the pilot could not).
    pub(crate) fn tuned_for(
        &self,
        scene: &Scene,
        sensor: &dyn Sensor,
        job: TuningJob,
    ) -> Option<Result<Self, String>> {
        let pilot = Pilot::new(sensor, self.terms(), 1, job);
        let walk = self
            .walk
            .tuned(&pilot, Self::new, |tracer, rules, rng, out| {
                tracer.sample_by(rules, scene, sensor, rng, out)
            })?;
        Some(walk.map(Self::new))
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
        let walk = &self.walk;
        let mut r = rng.for_path();
        // `sample_particle` returns `None` when `Σ Φ ≤ 0`; it reads `u_select` only
        // where there are lights to choose between.
        let u_select: f64 = if chooses_light(scene) {
            r.random()
        } else {
            0.0
        };
        let u_position = DVec2::new(r.random(), r.random());
        let u_direction = DVec2::new(r.random(), r.random());
        let Some(p) = sample_particle(scene, u_select, u_position, u_direction) else {
            return;
        };
        // One `deltas` call per path: a connection needs no delta in direction; a sensor
        // with a delta in position is never landed on (`Sensor::importance` is `None`).
        let deltas = sensor.deltas();
        let connects = !matches!(walk.next_event, NextEvent::None) && !deltas.direction;
        let lands = !deltas.position && !deltas.direction;
        let draws = connects && sensor.connection_draws();
        let mut connected = connects && {
            let u = uniform_pair(draws, &mut r);
            self.connect_origin(rules, scene, sensor, &p.origin, u, out)
        };
        let beta0 = p.weight;
        let mut beta = beta0;
        let mut ray = p.ray;
        let mut from = ray.origin;
        let mut p_direction = p.direction_pdf;
        let limit = walk.depth_limit(rules);
        let mut depth = 0;
        // Read once a path: the direction sampler and the roulette.
        let plan = walk.vertex_plan();
        while let Some(hit) = scene.intersect(&ray, f64::INFINITY) {
            let x = hit.surface;
            let w_came = -ray.direction;
            if let Some((j, we)) = lands.then(|| sensor.importance(&x, w_came)).flatten() {
                let w = if connected {
                    self.landing_weight(rules, sensor, from, &x, p_direction)
                } else {
                    1.0
                };
                if w != 0.0 {
                    out.add_bounce(j, depth, beta * we * w);
                }
            }
            if limit.is_some_and(|k| depth >= k) {
                break;
            }
            // Whether the BSDF is black or a delta, read from the scene's per-primitive
            // facts (no call).
            let info = scene.vertex_info(x.primitive);
            if walk.skips.dead_bounces && info.black {
                break;
            }
            let at = plan.at(scene.bsdf(&x), info.lambertian);
            let frame = scene.frame(&x);
            let wc = frame.to_local(w_came);
            // f_s*(ω_n → ω_c) = f_s(ω_c → ω_n).
            let adjoint = |wn: DVec3| rules.adjoint_bsdf(&at, wn, wc);
            // No connection from a delta vertex (f_s* has no value at the sensor's
            // direction); a landing after one is BSDF sampling's alone.
            let connects_here = connects && !info.delta;
            if connects_here {
                let u = uniform_pair(draws, &mut r);
                let connection = sensor.sample_connection(x.point, u);
                if let Some(c) = &connection {
                    let wn = frame.to_local(c.direction);
                    let f = adjoint(wn);
                    if f != 0.0 && self.visible(scene, &x, c) {
                        let cos = wn.z.abs();
                        let p_dir = || at.pdf(wc, wn, Transport::Importance) * cos;
                        let g = rules.connection_cosine(cos);
                        let w = self.connection_weight(rules, c.pdf, p_dir);
                        out.add_bounce(c.measurement, depth + 1, beta * f * g * c.importance * w);
                    }
                }
            }
            connected = connects_here;
            let u = DVec2::new(r.random(), r.random());
            let Some(s) = rules.scatter(&at, wc, u, Transport::Importance) else {
                break;
            };
            // A delta lobe's adjoint mass comes with the sample (importance mode).
            let f = if s.delta {
                s.value
            } else {
                adjoint(s.direction)
            };
            beta *= f / rules.divisor_pdf(s.pdf);
            depth += 1;
            if !beta.is_finite() {
                // The particle is undefined from here on and its splats cannot be placed:
                // record it against measurement 0 so that it is counted, never dropped.
                out.add(0, f64::NAN);
                break;
            }
            match plan.roulette.play(rules, beta / beta0, depth, r.random()) {
                Some(factor) => beta *= factor,
                None => break,
            }
            // What a landing's weight reads (no landing on a sensor with a delta).
            if lands {
                p_direction = s.pdf * s.direction.z.abs();
                from = x.point;
            }
            ray = x.spawn_unit(frame.to_world(s.direction));
        }
    }
}
