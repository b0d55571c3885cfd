//! What path and particle tracers share: how directions are drawn, whether and how the
//! next event (a light for paths, the sensor for particles) is sampled, Russian
//! roulette, the depth limit, depth-resolved output and skips.
//!
//! Delta BSDFs ([`crate::scene::bsdf::Bsdf::is_delta`], the smooth dielectric): both
//! tracers skip the next event at a delta vertex (its `f_s` has no value at a light's or
//! the sensor's direction), and what the drawn direction finds after one is weighted 1
//! (MIS gives it to BSDF sampling alone: the other strategy has density 0 there); the
//! sample's weight is its `value/pdf`, the masses of the drawn lobe (Veach 1997, §5.2 and
//! §9.2). A direction sampler that cannot draw deltas makes its tracer not applicable.

use super::directions::{BsdfSampling, DirectionSampler, Scatter, UniformProjected};
use super::estimate::Diagnostic;
use super::mis::Heuristic;
use super::options::Skips;
use super::roulette::{window_survival, ChosenThreshold, RussianRoulette, SurvivalRule};
use super::rules::Rules;
use super::tuning::{Counting, Pilot};
use super::Splats;
use crate::scene::bsdf::{Bsdf, Lambertian};
use crate::scene::Scene;
use crate::Generator;
use glam::DVec2;
use rand::RngExt;
use std::sync::Arc;

/// Next-event estimation: none, always (the other strategy then skips what it counted),
/// or combined with the other strategy by multiple importance sampling.
#[derive(Clone, Debug)]
pub enum NextEvent {
    None,
    Always,
    Mis(Heuristic),
}

/// Configuration shared by [`super::PathTracer`] and [`super::ParticleTracer`].
#[derive(Clone, Debug)]
pub struct Walk {
    pub directions: Arc<dyn DirectionSampler>,
    pub next_event: NextEvent,
    pub roulette: Option<RussianRoulette>,
    /// Paths with at most this many scattering events (`None`: no limit).
    pub max_depth: Option<usize>,
    /// Report each bounce term `Tᵏ Le`, `k = 0..=max_depth`, separately.
    pub depth_resolved: bool,
    pub skips: Skips,
}

impl Walk {
    pub fn new(directions: impl DirectionSampler + 'static) -> Self {
        Self {
            directions: Arc::new(directions),
            next_event: NextEvent::None,
            roulette: Some(RussianRoulette::default()),
            max_depth: None,
            depth_resolved: false,
            skips: Skips::ALL,
        }
    }
    pub fn uniform() -> Self {
        Self::new(UniformProjected)
    }
    pub fn bsdf() -> Self {
        Self::new(BsdfSampling)
    }

    /// The depth at which a walk stops scattering.
    #[inline]
    pub(crate) fn depth_limit(&self, rules: &impl Rules) -> Option<usize> {
        self.max_depth.map(|k| rules.depth_limit(k))
    }

    pub(crate) fn terms(&self) -> usize {
        match (self.depth_resolved, self.max_depth) {
            (true, Some(k)) => k + 1,
            _ => 1,
        }
    }

    /// What a path reads of this walk at its scattering vertices, read once a path.
    #[inline]
    pub(crate) fn vertex_plan(&self) -> VertexPlan<'_> {
        let directions = self.directions.as_ref();
        VertexPlan {
            directions,
            by_bsdf: directions.draws_from_the_bsdf(crate::sealed::Only),
            roulette: RoulettePlan(self.roulette.as_ref().map(|rr| {
                let rule = rr.rule.as_ref();
                let survival = rule
                    .window(crate::sealed::Only)
                    .map_or(Survival::Rule(rule), Survival::Window);
                (rr.start_depth, survival)
            })),
        }
    }

    /// This walk with its roulette threshold chosen for a job by `pilot` (see
    /// [`tuning`]), the candidates' walks made tracers by `build` and sampled by
    /// `sample`: `None` when its rule has nothing to choose, `Err` with why the pilot
    /// could not (the default threshold then stays).
    pub(crate) fn tuned<E>(
        &self,
        pilot: &Pilot,
        build: impl Fn(Walk) -> E,
        sample: impl Fn(&E, &Counting, &mut Generator, &mut Splats),
    ) -> Option<Result<Walk, String>> {
        let rr = self.roulette.as_ref().filter(|r| r.rule.chosen_per_job())?;
        Some(pilot.choose(self, build, sample).map(|c| {
            let mut walk = self.clone();
            walk.roulette = Some(RussianRoulette::new(
                rr.start_depth,
                ChosenThreshold::chosen(c.threshold, c.cut_after),
            ));
            walk
        }))
    }

    pub(crate) fn describe(&self) -> String {
        let mut parts = vec![self.directions.name()];
        if let Some(rr) = &self.roulette {
            parts.push(rr.name());
        }
        if let Some(k) = self.max_depth {
            parts.push(format!("at most {k} bounces"));
        }
        if self.depth_resolved {
            parts.push("depth-resolved".into());
        }
        if self.skips != Skips::ALL {
            parts.push(format!("skips {:?}", self.skips));
        }
        parts.join("; ")
    }

    pub(crate) fn diagnostics(&self, scene: &Scene) -> Vec<Diagnostic> {
        self.roulette
            .as_ref()
            .and_then(|rr| rr.diagnose(scene))
            .into_iter()
            .collect()
    }

    /// Why a walk might never end in a closed scene: neither roulette nor a depth limit,
    /// or every surface keeps all the light (albedo 1 at normal incidence) and the roulette
    /// rule lets a path of unchanged throughput survive for sure (`q = min(1, β)` at β = 1).
    pub(crate) fn endless(&self, scene: &Scene) -> Option<String> {
        if self.max_depth.is_some() || !scene.features().closed {
            return None;
        }
        let Some(rr) = &self.roulette else {
            return Some("it has neither Russian roulette nor a depth limit, and the scene is closed: its paths would never end".to_string());
        };
        let lossless = scene
            .primitives()
            .iter()
            .all(|p| p.bsdf.albedo(glam::DVec3::Z) >= 1.0);
        (lossless && rr.rule.steady_survival(1.0) >= 1.0).then(|| {
            format!(
                "the scene is closed and every surface has albedo 1, so no light leaves (the answer is infinite) and with roulette {} a path never ends: give some surface an albedo below 1, or a depth limit",
                rr.rule.name()
            )
        })
    }
}

/// A walk's options at a scattering vertex, as read once a path ([`Walk::vertex_plan`]):
/// the direction sampler, whether it is [`BsdfSampling`], and the roulette.
#[derive(Clone, Copy)]
pub(crate) struct VertexPlan<'a> {
    directions: &'a dyn DirectionSampler,
    by_bsdf: bool,
    pub(crate) roulette: RoulettePlan<'a>,
}

impl VertexPlan<'_> {
    /// The walk's direction sampler at a vertex of BSDF `bsdf` (`lambertian`: the same,
    /// by value, where it is the built-in one).
    #[inline(always)]
    pub(crate) fn at<'b>(
        &'b self,
        bsdf: &'b dyn Bsdf,
        lambertian: Option<Lambertian>,
    ) -> Scatter<'b> {
        Scatter::new(self.directions, self.by_bsdf, bsdf, lambertian)
    }
}

/// A walk's Russian roulette as read once: its start depth and survival rule (`None`:
/// no roulette).
#[derive(Clone, Copy)]
pub(crate) struct RoulettePlan<'a>(Option<(usize, Survival<'a>)>);

/// A survival rule as a walk applies it: a weight window by its threshold, without a
/// call ([`SurvivalRule::window`]), or any other rule through its trait object.
#[derive(Clone, Copy)]
enum Survival<'a> {
    Window(f64),
    Rule(&'a dyn SurvivalRule),
}

impl RoulettePlan<'_> {
    /// Plays Russian roulette after `depth` bounces at relative throughput `relative`:
    /// the survivor's factor `1/q` (Arvo & Kirk 1990) with `q` the rule's survival, to
    /// multiply the weight by, or `None` when `u ≥ q` and the path ends.
    #[inline]
    pub(crate) fn play(
        self,
        rules: &impl Rules,
        relative: f64,
        depth: usize,
        u: f64,
    ) -> Option<f64> {
        let Some((start_depth, rule)) = self.0 else {
            return Some(1.0);
        };
        if depth < start_depth {
            return Some(1.0);
        }
        let q = match rule {
            Survival::Window(t) => window_survival(relative, t),
            Survival::Rule(rule) => rule.survival(relative, depth),
        };
        if u >= q || q.is_nan() {
            return None;
        }
        Some(rules.survivor_factor(q))
    }
}

/// The builder methods that configure a tracer's [`Walk`], for every tracer that has one
/// in a field `walk` (path and particle tracers alike).
macro_rules! walk_builders {
    ($tracer:ty) => {
        impl $tracer {
            pub fn with_next_event(mut self, next_event: $crate::estimators::NextEvent) -> Self {
                self.walk.next_event = next_event;
                self
            }
            pub fn with_roulette(
                mut self,
                roulette: Option<$crate::estimators::RussianRoulette>,
            ) -> Self {
                self.walk.roulette = roulette;
                self
            }
            pub fn with_max_depth(mut self, max_depth: Option<usize>) -> Self {
                self.walk.max_depth = max_depth;
                self
            }
            /// Each bounce term `k = 0..=max_depth` separately (the depth limit is `max_depth`).
            pub fn depth_resolved(mut self, max_depth: usize) -> Self {
                self.walk.max_depth = Some(max_depth);
                self.walk.depth_resolved = true;
                self
            }
            pub fn with_skips(mut self, skips: $crate::estimators::Skips) -> Self {
                self.walk.skips = skips;
                self
            }
            /// The suite's options for the walk (see [`$crate::estimators::WalkOptions`]).
            pub fn with_options(mut self, options: &$crate::estimators::WalkOptions) -> Self {
                options.apply(&mut self.walk);
                self
            }
        }
    };
}
pub(crate) use walk_builders;

/// Two uniform numbers where the sampler they feed reads them (`read`), none where it does
/// not (any value then: `0`), so that a stream's numbers go to what the sample varies in.
#[inline]
pub(crate) fn uniform_pair(read: bool, r: &mut Generator) -> DVec2 {
    if read {
        DVec2::new(r.random(), r.random())
    } else {
        DVec2::ZERO
    }
}
