//! Monte Carlo estimation of `⟨f, g⟩ = ∫_R f g dμ`: `x` uniform by area on `M`, `ω`
//! cosine-weighted (uniform in projected solid angle) on one or both sides of the
//! surface, so that each sample `|M| π f g` (one side) or `|M| 2π f g` (both) is unbiased
//! (the note, "Starting a measurement from the sensor").

use super::RayEstimator;
use crate::scene::{Scene, SurfacePoint};
use crate::space::sample::sample_cosine_hemisphere;
use crate::stats::Accumulator;
use glam::{DVec2, DVec3};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::PI;

/// Which directions the sampler covers: the front hemisphere (`n·ω > 0`) or all of `S²`.
/// With `Front`, the estimate is of the inner product restricted to front-side rays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sides {
    Front,
    Both,
}

/// Draws rays `(x, ω)` with density `1/(|M| π)` (or `1/(|M| 2π)`) in `μ`.
#[derive(Clone, Copy, Debug)]
pub struct RaySampler<'s> {
    pub scene: &'s Scene,
    pub sides: Sides,
}

impl<'s> RaySampler<'s> {
    pub fn new(scene: &'s Scene, sides: Sides) -> Self {
        Self { scene, sides }
    }

    /// A ray and `1/p` in the throughput measure.
    pub fn sample(&self, rng: &mut Pcg64) -> Option<(SurfacePoint, DVec3, f64)> {
        let (x, pdf_area) = self
            .scene
            .sample_surface(rng.random(), DVec2::new(rng.random(), rng.random()))?;
        let mut local = sample_cosine_hemisphere(DVec2::new(rng.random(), rng.random()));
        let mut inverse_pdf = PI / pdf_area;
        if self.sides == Sides::Both {
            inverse_pdf *= 2.0;
            if rng.random::<bool>() {
                local.z = -local.z;
            }
        }
        Some((x, self.scene.frame(&x).to_world(local), inverse_pdf))
    }
}

/// `samples` independent estimates of `⟨f, g⟩` from the stream `Pcg64(seed)`.
pub fn inner_product(
    sampler: RaySampler<'_>,
    f: &dyn RayEstimator,
    g: &dyn RayEstimator,
    samples: usize,
    seed: u64,
) -> Accumulator {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut acc = Accumulator::new();
    for _ in 0..samples {
        acc.push(match sampler.sample(&mut rng) {
            Some((x, w, inv)) => product(f, g, &x, w, inv, &mut rng),
            None => 0.0,
        });
    }
    acc
}

fn product(
    f: &dyn RayEstimator,
    g: &dyn RayEstimator,
    x: &SurfacePoint,
    w: DVec3,
    inverse_pdf: f64,
    rng: &mut Pcg64,
) -> f64 {
    let a = f.estimate(x, w, rng);
    if a == 0.0 {
        return 0.0;
    }
    inverse_pdf * a * g.estimate(x, w, rng)
}

/// Two inner products estimated from the same rays, and their per-ray difference.
#[derive(Clone, Debug)]
pub struct Comparison {
    pub left: Accumulator,
    pub right: Accumulator,
    /// Per-sample `left − right`: a one-sample test of its mean against 0 is valid
    /// (the pairs are i.i.d.) and, when the sides are correlated, far more powerful than
    /// a two-sample test, which would be invalid here (the sides are not independent).
    pub difference: Accumulator,
}

/// `⟨f₁, g₁⟩` and `⟨f₂, g₂⟩` on the same `samples` rays from `Pcg64(seed)`.
pub fn compare_inner_products(
    sampler: RaySampler<'_>,
    (f1, g1): (&dyn RayEstimator, &dyn RayEstimator),
    (f2, g2): (&dyn RayEstimator, &dyn RayEstimator),
    samples: usize,
    seed: u64,
) -> Comparison {
    let mut rng = Pcg64::seed_from_u64(seed);
    let (mut left, mut right, mut difference) =
        (Accumulator::new(), Accumulator::new(), Accumulator::new());
    for _ in 0..samples {
        let (a, b) = match sampler.sample(&mut rng) {
            Some((x, w, inv)) => (
                product(f1, g1, &x, w, inv, &mut rng),
                product(f2, g2, &x, w, inv, &mut rng),
            ),
            None => (0.0, 0.0),
        };
        left.push(a);
        right.push(b);
        difference.push(a - b);
    }
    Comparison {
        left,
        right,
        difference,
    }
}
