//! A smooth dielectric interface: specular reflection and refraction with the exact
//! unpolarised Fresnel reflectance, and total internal reflection (Born & Wolf §1.5;
//! Walter et al. 2007, eq. 22; pbrt-v4 §9.5 for the formulas, written here anew).
//!
//! Geometry: the local `z` is the geometric normal; the medium on the `+z` side has index
//! `η₊`, the one on the `−z` side `η₋`, and the BSDF's parameter is the relative index
//! `η = η₋/η₊` (an outward-facing glass sphere in air: `η = n`; the same sphere built
//! inward-facing: `η = 1/n`).
//!
//! # The η² convention: radiance carries it, importance does not
//!
//! Write `η_a` for the index on the side of `ωa`. Radiance divided by the square of the
//! index is invariant along a ray and across a lossless interface (the étendue
//! `η² dA dσ⊥` is conserved; Veach 1997, §5.2): light arriving along `ωi` and refracted
//! into `ωo` leaves with `Lo = (η_o/η_i)² (1 − F) Li`. Hence, as a distribution in `ωi`
//! with respect to `σ⊥(ωi)`,
//! `f_s(ωi → ωo) = F δ⊥(ωi − M ωo) + (η_o/η_i)² (1 − F) δ⊥(ωi − R ωo)`
//! (`M`: mirror, `R`: refraction). Generalised reciprocity (Veach 1997, eq. 5.13) is
//! `f_s(ωi → ωo)/η_o² = f_s(ωo → ωi)/η_i²`, so the adjoint
//! `f_s*(ωi → ωo) = f_s(ωo → ωi) = (η_i/η_o)² f_s(ωi → ωo)`. Moving the delta from `ωi` to
//! `ωo` multiplies its mass by `dσ⊥(ωi)/dσ⊥(ωo) = η_o²/η_i²`. What [`Bsdf::sample`] returns
//! are these masses:
//! - [`Transport::Radiance`] (given `ωo`, drawn `ωi`): reflection `F`, refraction
//!   `(η_o/η_i)² (1 − F) = (η_given/η_drawn)² (1 − F)` — radiance carries the factor;
//! - [`Transport::Importance`] (given `ωi`, drawn `ωo`): reflection `F`, refraction
//!   `(η_o/η_i)² (1 − F) · η_i²/η_o² = 1 − F` — importance (and a particle's power) does
//!   not (Veach 1997, §5.2: "the adjoint BSDF has no η² factor").
//!
//! It is a delta BSDF: [`Bsdf::eval`] and [`Bsdf::pdf`] are 0 for every pair (the deltas
//! have no density), and a sample is an atom ([`BsdfSample::delta`]): the reflection
//! lobe drawn with probability `F`, the refraction lobe with `1 − F`, so its weight
//! `value/pdf` is 1 for reflection, `(η_given/η_drawn)²` or 1 for refraction.

use super::{Bsdf, BsdfSample, Transport};
use crate::scene::check;
use crate::scene::error::SceneResult;
use glam::{DVec2, DVec3};

/// A smooth dielectric interface of relative index `η = η₋/η₊`; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmoothDielectric {
    eta: f64,
}

/// What the interface does to light on one side, seen from a direction `given` (local).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interface {
    /// `|cos θ|` of `given`.
    pub cos_given: f64,
    /// `|cos θ|` of the refracted direction (0 under total internal reflection).
    pub cos_other: f64,
    /// Index of the other side relative to the side of `given`: `η_other/η_given`.
    pub relative_eta: f64,
    /// The unpolarised Fresnel reflectance `F` (1 under total internal reflection).
    pub reflectance: f64,
    /// The mirror direction of `given`.
    pub reflected: DVec3,
    /// The refracted direction, on the other side; `None` under total internal reflection.
    pub refracted: Option<DVec3>,
}

impl SmoothDielectric {
    /// Relative index `η = η₋/η₊ ∈ (0, 100]` (the index behind the normal over the
    /// index in front of it).
    pub fn new(eta: f64) -> SceneResult<Self> {
        let eta = check::within("relative index η", eta, 1e-2, 100.0, "[0.01, 100]")?;
        Ok(Self { eta })
    }

    /// `η = η₋/η₊`.
    pub fn eta(&self) -> f64 {
        self.eta
    }

    /// Snell's law and the Fresnel reflectance for light meeting the interface along
    /// `given` (a unit local direction off the surface; `None` when it is grazing).
    pub fn interface(&self, given: DVec3) -> Option<Interface> {
        if given.z == 0.0 || !given.is_finite() {
            return None;
        }
        let cos_given = given.z.abs();
        let relative_eta = if given.z > 0.0 {
            self.eta
        } else {
            1.0 / self.eta
        };
        let reflected = DVec3::new(-given.x, -given.y, given.z);
        // Snell: η_given sin θ_given = η_other sin θ_other.
        let sin2_other = (1.0 - cos_given * cos_given).max(0.0) / (relative_eta * relative_eta);
        if sin2_other >= 1.0 {
            return Some(Interface {
                cos_given,
                cos_other: 0.0,
                relative_eta,
                reflectance: 1.0,
                reflected,
                refracted: None,
            });
        }
        let cos_other = (1.0 - sin2_other).sqrt();
        let refracted = DVec3::new(
            -given.x / relative_eta,
            -given.y / relative_eta,
            -cos_other.copysign(given.z),
        );
        Some(Interface {
            cos_given,
            cos_other,
            relative_eta,
            reflectance: fresnel_dielectric(cos_given, cos_other, relative_eta),
            reflected,
            refracted: Some(refracted),
        })
    }
}

/// The unpolarised Fresnel reflectance `F = (r_s² + r_p²)/2` between media of relative
/// index `η = η_t/η_i`, with `r_s = (cos θi − η cos θt)/(cos θi + η cos θt)` and
/// `r_p = (η cos θi − cos θt)/(η cos θi + cos θt)` (Born & Wolf §1.5.2; Walter et al.
/// 2007, eq. 22). Symmetric: swapping the sides (`θi ↔ θt`, `η ↔ 1/η`) gives the same `F`.
pub fn fresnel_dielectric(cos_i: f64, cos_t: f64, eta: f64) -> f64 {
    let rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    0.5 * (rs * rs + rp * rp)
}

impl Bsdf for SmoothDielectric {
    /// 0: the BSDF is a sum of deltas, which have no value at a pair of directions.
    fn eval(&self, _wi: DVec3, _wo: DVec3) -> f64 {
        0.0
    }

    /// Reflection with probability `F`, refraction with `1 − F`; the masses are in the
    /// module docs (radiance: refraction `(η_given/η_drawn)² (1 − F)`; importance:
    /// `1 − F`).
    fn sample(&self, given: DVec3, u: DVec2, mode: Transport) -> Option<BsdfSample> {
        let i = self.interface(given)?;
        let f = i.reflectance;
        match i.refracted {
            Some(t) if u.x >= f => {
                let lobe = 1.0 - f;
                let mass = match mode {
                    Transport::Radiance => lobe / (i.relative_eta * i.relative_eta),
                    Transport::Importance => lobe,
                };
                Some(BsdfSample {
                    direction: t,
                    value: mass,
                    pdf: lobe,
                    delta: true,
                })
            }
            _ => Some(BsdfSample {
                direction: i.reflected,
                value: f,
                pdf: f,
                delta: true,
            }),
        }
    }

    /// 0: no direction has a density (a sampler that draws by density never meets the
    /// deltas, and multiple importance sampling gives them to BSDF sampling alone).
    fn pdf(&self, _given: DVec3, _sampled: DVec3, _mode: Transport) -> f64 {
        0.0
    }

    /// 1: the interface absorbs nothing (`F + (1 − F) = 1` in importance masses).
    fn albedo(&self, wi: DVec3) -> f64 {
        if wi.z != 0.0 {
            1.0
        } else {
            0.0
        }
    }

    /// Only `η = 1` (a transparent nothing) is reciprocal: otherwise `K* ≠ K` by `η²`.
    fn is_reciprocal(&self) -> bool {
        self.eta == 1.0
    }

    fn is_delta(&self) -> bool {
        true
    }

    fn as_dielectric(&self) -> Option<&SmoothDielectric> {
        Some(self)
    }

    fn name(&self) -> &'static str {
        "smooth dielectric"
    }
}
