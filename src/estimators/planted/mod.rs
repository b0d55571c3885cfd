//! Planted bugs: the real estimators with one deliberate defect each, for the gates to
//! show that they catch what they are meant to catch. Each is a type of its own that
//! wraps a [`PathTracer`] or [`ParticleTracer`] (`on(base)`; `new()` picks a base on
//! which the defect matters) and runs the base's walk with rules of its own, which get
//! one factor of the weight wrong; the production walk runs with the exact rules and
//! has no planted branch. Each says what it is as data ([`Estimator::planted`] gives its
//! [`PlantedBug`]) and names itself `planted::<Bug> — <base>`.

mod bug;
mod dielectric;
mod slowdown;

pub use bug::PlantedBug;
pub use slowdown::Slowdown;

use super::directions::Scatter;
use super::estimate::Diagnostic;
use super::estimator::{Applicability, Estimator, Tuned, TuningJob};
use super::mis::Heuristic;
use super::rules::Rules;
use super::splats::Splats;
use super::{ParticleTracer, PathTracer};
use crate::scene::bsdf::{BsdfSample, Transport};
use crate::scene::Scene;
use crate::sensors::Sensor;
use crate::Generator;
use glam::{DVec2, DVec3};

mod sealed {
    use super::*;

    /// A walk that can run with rules other than the exact ones.
    pub trait Walker {
        fn sample_by(
            &self,
            rules: &impl Rules,
            scene: &Scene,
            sensor: &dyn Sensor,
            rng: &mut Generator,
            out: &mut Splats,
        );
        /// The walk with its free choices made for a job ([`Estimator::tuned`]).
        fn tuned_for(
            &self,
            scene: &Scene,
            sensor: &dyn Sensor,
            job: TuningJob,
        ) -> Option<Result<Self, String>>
        where
            Self: Sized;
    }
}

/// An estimator whose walk a defect can be planted in: [`PathTracer`] and
/// [`ParticleTracer`] (sealed).
pub trait Traced: Estimator + Clone + sealed::Walker + 'static {}

impl sealed::Walker for PathTracer {
    fn sample_by(
        &self,
        rules: &impl Rules,
        scene: &Scene,
        sensor: &dyn Sensor,
        rng: &mut Generator,
        out: &mut Splats,
    ) {
        PathTracer::sample_by(self, rules, scene, sensor, rng, out)
    }
    fn tuned_for(
        &self,
        scene: &Scene,
        sensor: &dyn Sensor,
        job: TuningJob,
    ) -> Option<Result<Self, String>> {
        PathTracer::tuned_for(self, scene, sensor, job)
    }
}
impl Traced for PathTracer {}

impl sealed::Walker for ParticleTracer {
    fn sample_by(
        &self,
        rules: &impl Rules,
        scene: &Scene,
        sensor: &dyn Sensor,
        rng: &mut Generator,
        out: &mut Splats,
    ) {
        ParticleTracer::sample_by(self, rules, scene, sensor, rng, out)
    }
    fn tuned_for(
        &self,
        scene: &Scene,
        sensor: &dyn Sensor,
        job: TuningJob,
    ) -> Option<Result<Self, String>> {
        ParticleTracer::tuned_for(self, scene, sensor, job)
    }
}
impl Traced for ParticleTracer {}

/// A planted type: `$name<T>` wrapping a `T: Traced` (plus `$field`s), its default base,
/// the [`PlantedBug`] it reports, and the [`Rules`] methods it gets wrong.
macro_rules! planted {
    (
        $(#[$doc:meta])* $name:ident $({ $($field:ident: $fty:ty = $default:expr),* })?,
        $base_ty:ty, $base:expr,
        |$me:ident| $bug:expr,
        { $($rules:item)* }
    ) => {
        $(#[$doc])*
        #[derive(Clone, Debug)]
        pub struct $name<T = $base_ty> {
            inner: T,
            $($($field: $fty,)*)?
        }

        impl $name<$base_ty> {
            /// The defect on its default base.
            pub fn new() -> Self {
                Self::on($base)
            }
        }

        impl Default for $name<$base_ty> {
            fn default() -> Self {
                Self::new()
            }
        }

        impl<T: Traced> $name<T> {
            /// The defect planted in `base`.
            pub fn on(base: T) -> Self {
                Self {
                    inner: base,
                    $($($field: $default,)*)?
                }
            }
        }

        impl<T> Rules for $name<T> {
            $($rules)*
        }

        impl<T: Traced> Estimator for $name<T> {
            fn name(&self) -> String {
                format!("planted::{} — {}", stringify!($name), self.inner.name())
            }
            fn applies(&self, scene: &Scene, sensor: &dyn Sensor) -> Applicability {
                self.inner.applies(scene, sensor)
            }
            fn terms(&self) -> usize {
                self.inner.terms()
            }
            /// The depth it claims (a planted off-by-one claims its base's).
            fn max_depth(&self) -> Option<usize> {
                self.inner.max_depth()
            }
            fn sample(&self, scene: &Scene, sensor: &dyn Sensor, rng: &mut Generator, out: &mut Splats) {
                sealed::Walker::sample_by(&self.inner, self, scene, sensor, rng, out)
            }
            fn diagnostics(&self, scene: &Scene, sensor: &dyn Sensor) -> Vec<Diagnostic> {
                self.inner.diagnostics(scene, sensor)
            }
            /// The base tuned as it would be alone (its pilot runs the exact rules), the
            /// defect kept.
            fn tuned(&self, scene: &Scene, sensor: &dyn Sensor, job: TuningJob) -> Tuned {
                let tuned = sealed::Walker::tuned_for(&self.inner, scene, sensor, job);
                Tuned::from(tuned.map(|t| {
                    t.map(|inner| {
                        let mut me = self.clone();
                        me.inner = inner;
                        me
                    })
                }))
            }
            fn planted(&self) -> Option<PlantedBug> {
                let $me = self;
                Some($bug)
            }
        }
    };
}

planted!(
    /// The receiver's `|cos θ|` left out of every connection (light sample, or
    /// connection to the sensor). Default base: path tracing with next-event estimation.
    MissingCosine, PathTracer, PathTracer::nee(),
    |_me| PlantedBug::MissingCosine,
    {
        fn connection_cosine(&self, _cos: f64) -> f64 {
            1.0
        }
    }
);

planted!(
    /// Every direction's pdf taken twice as large as it is (weights halved per bounce).
    /// Default base: BSDF-sampling path tracing. See [`PdfOffByFactor::with_factor`].
    PdfOffByFactor { factor: f64 = 2.0 }, PathTracer, PathTracer::bsdf(),
    |me| PlantedBug::PdfOffByFactor { factor: me.factor },
    {
        fn divisor_pdf(&self, pdf: f64) -> f64 {
            pdf * self.factor
        }
    }
);

impl<T: Traced> PdfOffByFactor<T> {
    /// The pdf multiplied by `factor` instead of 2.
    pub fn with_factor(mut self, factor: f64) -> Self {
        self.factor = factor;
        self
    }
}

planted!(
    /// Russian roulette whose survivors are not divided by the survival probability.
    /// Default base: BSDF-sampling path tracing with the default roulette.
    RouletteNotDivided, PathTracer, PathTracer::bsdf(),
    |_me| PlantedBug::RouletteNotDivided,
    {
        fn survivor_factor(&self, _q: f64) -> f64 {
            1.0
        }
    }
);

planted!(
    /// MIS weights that do not sum to one: the power heuristic for the light (or sensor)
    /// sample, the balance heuristic for the BSDF sample. Default base: path tracing
    /// with MIS (balance).
    MisWeightsNotSummingToOne, PathTracer, PathTracer::mis_balance(),
    |_me| PlantedBug::MisWeightsNotSummingToOne,
    {
        fn next_event_weight(&self, _h: &Heuristic, p_this: f64, p_other: f64) -> f64 {
            Heuristic::POWER.weight(p_this, p_other)
        }
        fn found_weight(&self, _h: &Heuristic, p_this: f64, p_other: f64) -> f64 {
            Heuristic::Balance.weight(p_this, p_other)
        }
    }
);

planted!(
    /// Emission found by BSDF sampling added although next-event estimation counted it
    /// (for particles: landings counted besides connections). Default base: path
    /// tracing with next-event estimation.
    EmissionCountedTwice, PathTracer, PathTracer::nee(),
    |_me| PlantedBug::EmissionCountedTwice,
    {
        fn found_after_next_event(&self, _next_event_could_draw_it: bool) -> f64 {
            1.0
        }
    }
);

planted!(
    /// The forward BSDF `f_s(ω_n → ω_c)` used in the adjoint walk where `f_s*` is needed:
    /// wrong for a non-reciprocal BSDF (the outgoing lobe, shading normals), right for a
    /// reciprocal one. Default base: particle tracing with connections to the sensor.
    ForwardBsdfInAdjoint, ParticleTracer, ParticleTracer::connect(),
    |_me| PlantedBug::ForwardBsdfInAdjoint,
    {
        fn adjoint_bsdf(&self, at: &Scatter<'_>, wn: DVec3, wc: DVec3) -> f64 {
            at.eval(wn, wc)
        }
    }
);

planted!(
    /// One bounce more than the depth limit allows. Default base: BSDF-sampling path
    /// tracing limited to 3 bounces (compare with `Σ_{k ≤ 3} Tᵏ Le`).
    DepthOffByOne, PathTracer, PathTracer::bsdf().with_max_depth(Some(3)),
    |_me| PlantedBug::DepthOffByOne,
    {
        fn depth_limit(&self, max_depth: usize) -> usize {
            max_depth + 1
        }
    }
);

planted!(
    /// The adjoint walk refracts with the forward BSDF's mass `(η_g/η_d)² (1 − F)`: the
    /// factor `(η_d/η_g)²` by which `f_s*` differs from `f_s` at a refraction
    /// (`f_s* = (η_i/η_o)² f_s`, Veach 1997, eq. 5.13) is missing. A particle entering
    /// glass of index `n` from air loses `1/n²` of its power. Default base: particle
    /// tracing with connections.
    EtaSquaredMissingInAdjoint, ParticleTracer, ParticleTracer::connect(),
    |_me| PlantedBug::EtaSquaredMissingInAdjoint,
    {
        fn scatter(
            &self,
            at: &Scatter<'_>,
            given: DVec3,
            u: DVec2,
            mode: Transport,
        ) -> Option<BsdfSample> {
            dielectric::importance_refraction_times(at, given, u, mode, |e| 1.0 / (e * e))
        }
    }
);

planted!(
    /// The radiance factor `(η_t/η_i)²` of light crossing from index `η_i` into `η_t`
    /// applied in the importance walk too: a particle entering glass of index `n`
    /// gains `n²`. Default base: particle tracing with connections.
    EtaSquaredInBothModes, ParticleTracer, ParticleTracer::connect(),
    |_me| PlantedBug::EtaSquaredInBothModes,
    {
        fn scatter(
            &self,
            at: &Scatter<'_>,
            given: DVec3,
            u: DVec2,
            mode: Transport,
        ) -> Option<BsdfSample> {
            dielectric::importance_refraction_times(at, given, u, mode, |e| e * e)
        }
    }
);

planted!(
    /// The Fresnel reflectance evaluated with the cosine on the wrong side: light on the
    /// back (`−z`) side of a dielectric gets the reflectance of the front side at the same
    /// `|cos θ|` (the index ratio not flipped; where the front side would reflect totally,
    /// it reflects everything). Default base: particle tracing with connections.
    FresnelCosineWrongSide, ParticleTracer, ParticleTracer::connect(),
    |_me| PlantedBug::FresnelCosineWrongSide,
    {
        fn scatter(
            &self,
            at: &Scatter<'_>,
            given: DVec3,
            u: DVec2,
            mode: Transport,
        ) -> Option<BsdfSample> {
            dielectric::fresnel_front_side(at, given, u, mode)
        }
    }
);

planted!(
    /// Total internal reflection treated as absorption: where no refracted direction
    /// exists the walk ends. Default base: BSDF-sampling path tracing.
    TirAsAbsorption, PathTracer, PathTracer::bsdf(),
    |_me| PlantedBug::TirAsAbsorption,
    {
        fn scatter(
            &self,
            at: &Scatter<'_>,
            given: DVec3,
            u: DVec2,
            mode: Transport,
        ) -> Option<BsdfSample> {
            dielectric::tir_absorbs(at, given, u, mode)
        }
    }
);
