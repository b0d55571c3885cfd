//! The closed form of a depth-limited estimator: the Neumann series of `L = Le + T L`
//! truncated after `K` bounces, `L_K = Σₖ₌₀ᴷ Tᵏ Le`, from a scene's bounce terms.

use super::AnalyticScene;
use crate::scene::{Scene, SurfacePoint};
use glam::DVec3;

/// `scene` seen by an estimator that stops after `max_bounce` bounces: its radiance is
/// the sum of the bounce terms `0..=max_bounce`; it knows no irradiance (give values for
/// an irradiance meter), nor anything where one bounce term is unknown.
pub struct Truncated<'a> {
    pub scene: &'a dyn AnalyticScene,
    pub max_bounce: usize,
}

impl AnalyticScene for Truncated<'_> {
    fn name(&self) -> &'static str {
        self.scene.name()
    }
    fn scene(&self) -> &Scene {
        self.scene.scene()
    }
    fn radiance(&self, x: &SurfacePoint, direction: DVec3) -> Option<f64> {
        (0..=self.max_bounce).try_fold(0.0, |sum, k| {
            Some(sum + self.scene.bounce_radiance(k, x, direction)?)
        })
    }
    fn bounce_radiance(&self, k: usize, x: &SurfacePoint, direction: DVec3) -> Option<f64> {
        if k <= self.max_bounce {
            self.scene.bounce_radiance(k, x, direction)
        } else {
            Some(0.0)
        }
    }
}

/// One bounce term of `scene`, `Tᵏ Le`, as the radiance a sensor measures: what a
/// depth-resolved estimator's `k`-th value estimates.
pub struct BounceTerm<'a> {
    pub scene: &'a dyn AnalyticScene,
    pub bounce: usize,
}

impl AnalyticScene for BounceTerm<'_> {
    fn name(&self) -> &'static str {
        self.scene.name()
    }
    fn scene(&self) -> &Scene {
        self.scene.scene()
    }
    fn radiance(&self, x: &SurfacePoint, direction: DVec3) -> Option<f64> {
        self.scene.bounce_radiance(self.bounce, x, direction)
    }
    fn bounce_radiance(&self, k: usize, x: &SurfacePoint, direction: DVec3) -> Option<f64> {
        if k == 0 {
            self.radiance(x, direction)
        } else {
            Some(0.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::named::furnace_sphere;

    /// The furnace's `Σₖ₌₀³ ρᵏ Le` (ρ = 0.6, Le = 1: 2.176), against the untruncated 2.5.
    #[test]
    fn the_furnace_truncates_to_its_partial_sum() {
        let f = furnace_sphere(1.0, 1.0, 0.6).unwrap();
        let hit = f
            .scene()
            .intersect(
                &crate::space::Ray::new(DVec3::ZERO, DVec3::X),
                f64::INFINITY,
            )
            .unwrap();
        let t = Truncated {
            scene: &f,
            max_bounce: 3,
        };
        let l = t.radiance(&hit.surface, -DVec3::X).unwrap();
        assert!((l - 2.176).abs() < 1e-12, "{l}");
        let full = f.radiance(&hit.surface, -DVec3::X).unwrap();
        assert!((full - 2.5).abs() < 1e-12, "{full}");
    }
}
