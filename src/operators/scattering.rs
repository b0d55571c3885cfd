//! Local scattering `(K h)(x, ωo) = ∫ f_s(x, ωi → ωo) h(x, ωi) dσ⊥(ωi)` and its adjoint
//! `(K* h)(x, ωi) = ∫ f_s(x, ωi → ωo) h(x, ωo) dσ⊥(ωo)` (the note; Veach 1997, §4.3 and
//! ch. 5), each estimated by one BSDF sample: `f_s h / p⊥`.

use super::RayEstimator;
use crate::scene::bsdf::Transport;
use crate::scene::{Scene, SurfacePoint};
use glam::{DVec2, DVec3};
use rand::RngExt;
use rand_pcg::Pcg64;

/// `K h` (`mode = Radiance`) or `K* h` (`mode = Importance`).
pub struct Scattering<'s, H> {
    pub scene: &'s Scene,
    pub h: H,
    pub mode: Transport,
}

/// `K h`.
pub fn k<H: RayEstimator>(scene: &Scene, h: H) -> Scattering<'_, H> {
    Scattering {
        scene,
        h,
        mode: Transport::Radiance,
    }
}

/// `K* h`.
pub fn k_adjoint<H: RayEstimator>(scene: &Scene, h: H) -> Scattering<'_, H> {
    Scattering {
        scene,
        h,
        mode: Transport::Importance,
    }
}

/// One BSDF sample at `x` for the fixed world direction `w`: the sampled world direction
/// and the weight `f_s / p⊥`, or `None` where nothing scatters.
pub(crate) fn scatter(
    scene: &Scene,
    x: &SurfacePoint,
    w: DVec3,
    mode: Transport,
    rng: &mut Pcg64,
) -> Option<(DVec3, f64)> {
    let bsdf = scene.bsdf(x);
    if bsdf.is_black() {
        return None;
    }
    let frame = scene.frame(x);
    let u = DVec2::new(rng.random(), rng.random());
    let s = bsdf.sample(frame.to_local(w), u, mode)?;
    (s.pdf > 0.0).then(|| (frame.to_world(s.direction), s.value / s.pdf))
}

impl<H: RayEstimator> RayEstimator for Scattering<'_, H> {
    fn estimate(&self, x: &SurfacePoint, direction: DVec3, rng: &mut Pcg64) -> f64 {
        match scatter(self.scene, x, direction, self.mode, rng) {
            Some((w, weight)) if weight != 0.0 => weight * self.h.estimate(x, w, rng),
            _ => 0.0,
        }
    }
}
