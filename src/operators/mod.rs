//! The operators of light transport on ray space with the throughput measure
//! `dμ = |n·ω| dA dσ` (Veach 1997, ch. 4; Arvo 1995): propagation `G`, local scattering
//! `K` and its adjoint `K*`, transport `T = K G`, and a Monte Carlo estimator of the inner
//! product `⟨f, g⟩ = ∫ f g dμ`.
//!
//! Functions on ray space are [`RayFunction`]s (known exactly) or [`RayEstimator`]s
//! (estimated without bias by one sample, so that `K h` can sit inside an inner product
//! as a nested estimator). Depends on [`crate::scene`], [`crate::space`], [`crate::stats`].

mod inner_product;
mod propagation;
mod ray_function;
mod scattering;
mod transport;

pub use inner_product::{compare_inner_products, inner_product, Comparison, RaySampler, Sides};
pub use propagation::{g, Propagation};
pub use ray_function::{Emitted, FnRay, RayEstimator, RayFunction};
pub use scattering::{k, k_adjoint, Scattering};
pub use transport::{t, t_adjoint, NeumannSum, TransportPower};

#[cfg(test)]
mod adjointness_tests;
#[cfg(test)]
mod dielectric_tests;
#[cfg(test)]
mod furnace_tests;
#[cfg(test)]
mod test_support;
