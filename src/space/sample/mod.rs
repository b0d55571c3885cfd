//! Samplers of directions and points, each beside its pdf in the measure it is defined in.
//!
//! Every sampler maps two uniform numbers `u ∈ [0, 1)²` to a value; [`Warp`] pairs such a
//! map with its density so that one test driver can check any of them (chi-square fit,
//! normalisation, and that the pdf returned with a sample is the pdf evaluated there).
//! Directions are in the local frame of [`crate::space::Frame`] (`z` along the normal)
//! unless a sampler says otherwise.

mod angle;
mod cone;
mod disk;
mod hemisphere;
mod polygon;
mod sphere;
mod spherical_rectangle;
mod spherical_triangle;
mod subtended;

pub use angle::{sin_cos_octant, sin_cos_turns};
pub use cone::{sample_uniform_cone, uniform_cone_pdf, DirectionCone, UniformCone};
pub use disk::{sample_uniform_disk_concentric, UniformDisk};
pub use hemisphere::{
    cosine_hemisphere_pdf, cosine_hemisphere_projected_pdf, sample_cosine_hemisphere,
    sample_uniform_hemisphere, uniform_hemisphere_pdf, CosineHemisphere, UniformHemisphere,
};
pub use polygon::{sample_uniform_triangle, UniformParallelogram, UniformTriangle};
pub use sphere::{sample_uniform_sphere, uniform_sphere_pdf, UniformSphere};
pub use spherical_rectangle::{
    triangle_solid_angle, SphericalRectangle, MIN_RECTANGLE_SOLID_ANGLE,
};
pub use spherical_triangle::{SphericalParallelogram, SphericalTriangle, MIN_TRIANGLE_SOLID_ANGLE};
pub use subtended::{Subtended, SubtendedPoints};

use super::Measure;
use glam::DVec2;

/// A value drawn by a sampler with its density in the sampler's [`Measure`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampled<T> {
    pub value: T,
    pub pdf: f64,
}

/// A distribution that draws from two uniform numbers, beside its density.
///
/// Extend the crate's set of samplers by implementing this trait: the sampler tests in
/// `tests/samplers.rs` take any `Warp`.
pub trait Warp {
    /// What is drawn: a unit direction or a point, as a `DVec3`.
    type Value;
    /// The measure [`Warp::pdf`] is a density in.
    fn measure(&self) -> Measure;
    /// Maps `u ∈ [0, 1)²` to a value and its density; `None` where no value exists
    /// for this `u` (no sampler here returns `None` for a valid `u`).
    fn sample(&self, u: DVec2) -> Option<Sampled<Self::Value>>;
    /// The density at `value` in [`Warp::measure`]; zero outside the support.
    fn pdf(&self, value: &Self::Value) -> f64;
}
