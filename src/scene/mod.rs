//! Scenes: analytic primitives with materials and emitters, ray casting `x_M(x, ω)`,
//! and named scenes whose answers are known in closed form.
//!
//! Depends only on [`crate::space`].

pub mod bsdf;
mod builder;
mod check;
pub mod contact;
pub mod emitter;
mod error;
mod features;
mod model;
pub mod named;
pub mod quadrature;
pub mod shape;
mod surface;

#[cfg(test)]
mod features_tests;
#[cfg(test)]
pub(crate) mod radiosity;
#[cfg(test)]
mod self_intersection_tests;
#[cfg(test)]
mod visibility_tests;

pub use builder::SceneBuilder;
pub use error::{SceneError, SceneResult};
pub use features::SceneFeatures;
pub(crate) use model::VertexInfo;
pub use model::{Primitive, Scene};
pub use surface::{Hit, PrimitiveId, SurfacePoint};
