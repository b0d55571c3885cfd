//! furnace verifies Monte Carlo light-transport estimators against closed-form answers
//! and reports their statistics. Light transport is posed in operator form, in the
//! notation of Veach (1997, ch. 4) and Arvo (1995): scattering `K`, propagation `G`,
//! `T = KG`, `L = Le + TL`, measurements `I = ⟨We, GL⟩ = ⟨GW, Le⟩` with importance
//! `W = We + K*GW`.
//!
//! A renderer author checks an integrator of their own from `cargo test`: implement
//! [`estimators::MeasurementEstimator`] (one sample of one measurement), pick a scene
//! whose answer is known ([`scene::named`]) and a sensor ([`sensors`]), and run a
//! [`gate::Gate`]. It plans the budget from a pilot so that a relative bias of
//! [`gate::Gate::bias`] (0.5% by default) is rejected with probability 0.9, runs a
//! fixed-seed plan (bit-identical for any thread count) and tests the estimate against
//! the closed form at the stated α:
//!
//! ```
//! use furnace::estimators::{MeasurementEstimator, PerMeasurement};
//! use furnace::gate::Gate;
//! use furnace::scene::{bsdf::Transport, named::{furnace_sphere, AnalyticScene}, Scene};
//! use furnace::sensors::{RadianceMeter, Sensor};
//! use glam::{DVec2, DVec3};
//! use rand::{Rng, RngExt};
//!
//! /// My path tracer: BSDF sampling, roulette with survival 0.8 from the second bounce.
//! struct Mine;
//!
//! impl MeasurementEstimator for Mine {
//!     fn name(&self) -> String {
//!         "my path tracer".into()
//!     }
//!     fn sample_measurement<R: Rng + ?Sized>(&self, scene: &Scene, sensor: &dyn Sensor,
//!                                            j: usize, rng: &mut R) -> f64 {
//!         let mut u = || DVec2::new(rng.random(), rng.random());
//!         let Some(start) = sensor.sample_ray(j, u(), u()) else { return 0.0 };
//!         let (mut ray, mut beta, mut sum) = (start.ray, start.weight, 0.0);
//!         for depth in 0.. {
//!             let Some(hit) = scene.intersect(&ray, f64::INFINITY) else { break };
//!             let (x, frame) = (hit.surface, scene.frame(&hit.surface));
//!             sum += beta * scene.le(&x, -ray.direction);
//!             let wo = frame.to_local(-ray.direction);
//!             let Some(s) = scene.bsdf(&x).sample(wo, u(), Transport::Radiance) else { break };
//!             beta *= s.value / s.pdf;
//!             if depth >= 1 {
//!                 if u().x >= 0.8 { break }
//!                 beta /= 0.8;
//!             }
//!             ray = x.spawn(frame.to_world(s.direction));
//!         }
//!         sum
//!     }
//! }
//!
//! // Inside a sphere whose walls emit Le = 1 with albedo 0.5, L = Le/(1 − ρ) = 2.
//! let furnace = furnace_sphere(1.0, 1.0, 0.5).unwrap();
//! let meter = RadianceMeter::new(DVec3::new(0.1, 0.2, -0.3), DVec3::Y).unwrap();
//! let report = Gate::new(furnace.scene(), &meter)
//!     .expect([furnace.equilibrium_radiance()])
//!     .bias(0.01)
//!     .alpha(1e-4)
//!     .assert(&PerMeasurement(Mine));
//! println!("{report}");
//! ```
//!
//! The same gate rejects the integrator with `beta /= 0.8` left out (see
//! `tests/gates/external.rs`, which runs both on the gate matrix's budgets).

/// The vector types of the public API (`DVec3`, `DVec2`), re-exported so that a user's
/// own glam version does not have to match furnace's.
pub use glam;
/// The random-number traits of the public API.
pub use rand;
/// The generator the estimators draw from (`Estimator::sample` takes it).
pub use runner::Generator;

pub mod cli;
pub mod components;
pub mod estimators;
pub mod export;
pub mod gate;
pub mod operators;
pub mod report;
pub mod runner;
pub mod scene;
pub mod sensors;
pub mod space;
pub mod stats;
pub mod study;
pub mod suite;

/// The argument of the trait methods only the crate's own types implement (the walk's
/// shortcuts: [`scene::bsdf::Bsdf::as_lambertian`], `SurvivalRule::window`,
/// `DirectionSampler::draws_from_the_bsdf`): it cannot be named outside the crate, so no
/// other implementation can override them, nor a wrapper forward them.
pub(crate) mod sealed {
    #[derive(Clone, Copy, Debug)]
    pub struct Only;
}
