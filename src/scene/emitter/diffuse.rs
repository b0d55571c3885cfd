//! Uniform diffuse emission: `Le(x, ω) = Le` on the front side (`n·ω > 0`), 0 behind.

use super::Emission;
use crate::scene::check;
use crate::scene::error::SceneResult;
use glam::DVec3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiffuseEmission {
    le: f64,
}

impl DiffuseEmission {
    /// Radiance `Le ∈ [0, ∞)`.
    pub fn new(le: f64) -> SceneResult<Self> {
        Ok(Self {
            le: check::non_negative("radiance Le", le)?,
        })
    }

    /// The radiance `Le` leaving the front side; a uniform emitter of area `A` has
    /// power `Φ = π Le A`.
    pub fn le(&self) -> f64 {
        self.le
    }
}

impl Emission for DiffuseEmission {
    #[inline]
    fn radiance(&self, normal: DVec3, direction: DVec3) -> f64 {
        if normal.dot(direction) > 0.0 {
            self.le
        } else {
            0.0
        }
    }
    fn name(&self) -> &'static str {
        "diffuse"
    }
    fn uniform_front(&self) -> Option<f64> {
        Some(self.le)
    }
}
