//! BSDFs `f_s(x, ωi → ωo)` with the note's conventions: `ωi` points towards where light
//! comes from, `ωo` towards where it goes; the adjoint is `f_s*(ωi → ωo) = f_s(ωo → ωi)`
//! (Veach 1997, ch. 3 and 5).
//!
//! Directions are in the local frame of the geometric normal (`z = n_g`, built by
//! [`crate::space::Frame::from_normal`]). Every BSDF here but the dielectric is two-sided
//! and reflects only: `f_s ≠ 0` needs `ωi` and `ωo` on the same side of the surface. The
//! [`SmoothDielectric`] also refracts, and is a delta BSDF ([`Bsdf::is_delta`]). A new
//! BSDF implements [`Bsdf`].

mod black;
mod dielectric;
mod lambertian;
mod outgoing_lobe;
mod shading_normal;

pub use black::Black;
pub use dielectric::{fresnel_dielectric, Interface, SmoothDielectric};
pub use lambertian::Lambertian;
pub use outgoing_lobe::OutgoingLobe;
pub use shading_normal::ShadingNormalLambertian;

use crate::space::sample::{cosine_hemisphere_projected_pdf, sample_cosine_hemisphere};
use glam::{DVec2, DVec3};
use std::fmt::Debug;

/// Which integral a sample is for: `Radiance` samples `ωi` given `ωo` (for `K`),
/// `Importance` samples `ωo` given `ωi` (for `K*`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transport {
    Radiance,
    Importance,
}

/// A sampled direction, the BSDF value `f_s(ωi → ωo)` for the pair it completes, and
/// its pdf with respect to projected solid angle `σ⊥`. For a delta lobe (`delta`) the
/// direction is an atom: `value` is the mass of `f_s`'s delta in the drawn direction and
/// `pdf` the probability of drawing that lobe, so the weight is still `value/pdf`, but
/// neither is a density and `f_s` cannot be re-evaluated there ([`Bsdf::eval`] is 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    pub direction: DVec3,
    pub value: f64,
    pub pdf: f64,
    pub delta: bool,
}

/// A bidirectional scattering distribution function.
pub trait Bsdf: Send + Sync + Debug {
    /// `f_s(ωi → ωo)` for unit local directions.
    fn eval(&self, wi: DVec3, wo: DVec3) -> f64;

    /// The adjoint `f_s*(ωi → ωo) = f_s(ωo → ωi)` (Veach 1997, §3.7 and ch. 5).
    fn eval_adjoint(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.eval(wo, wi)
    }

    /// Samples the free direction of the integral of `mode` given the fixed one:
    /// `ωi` given `ωo` for [`Transport::Radiance`], `ωo` given `ωi` for
    /// [`Transport::Importance`]. The default draws cosine-weighted directions on the
    /// side of `given` (pdf `1/π` in projected solid angle).
    fn sample(&self, given: DVec3, u: DVec2, mode: Transport) -> Option<BsdfSample> {
        let w = cosine_direction_on_side(given, u)?;
        complete_sample(self, given, w, self.pdf(given, w, mode), mode)
    }

    /// The projected-solid-angle density of [`Bsdf::sample`] at `sampled`.
    fn pdf(&self, given: DVec3, sampled: DVec3, _mode: Transport) -> f64 {
        if same_side(given, sampled) {
            cosine_hemisphere_projected_pdf(sampled.z.abs())
        } else {
            0.0
        }
    }

    /// `f_s` for the pair made of a fixed and a sampled direction under `mode`.
    fn eval_pair(&self, given: DVec3, sampled: DVec3, mode: Transport) -> f64 {
        match mode {
            Transport::Radiance => self.eval(sampled, given),
            Transport::Importance => self.eval(given, sampled),
        }
    }

    /// The directional albedo for light arriving along `ωi`:
    /// `ρ(ωi) = ∫ f_s(ωi → ωo) |cos θo| dσ(ωo)`, the fraction of its energy reflected.
    fn albedo(&self, wi: DVec3) -> f64;

    /// Whether `f_s(ωi → ωo) = f_s(ωo → ωi)` for all pairs (Helmholtz reciprocity),
    /// so that `K* = K`.
    fn is_reciprocal(&self) -> bool;

    /// Whether `ρ(ωi) ≤ 1` for every `ωi`.
    fn conserves_energy(&self) -> bool {
        true
    }

    /// Whether `f_s = 0` everywhere (lets callers skip scattering).
    fn is_black(&self) -> bool {
        false
    }

    /// Whether `f_s` is made of deltas only (specular reflection and refraction): its
    /// [`Bsdf::eval`] and [`Bsdf::pdf`] are 0 and only [`Bsdf::sample`] finds its
    /// directions. Next-event estimation and connections skip such vertices, and MIS
    /// gives what is found after one to BSDF sampling alone.
    fn is_delta(&self) -> bool {
        false
    }

    /// The BSDF as a [`SmoothDielectric`], where it is one (so that code checking a
    /// dielectric's factors, e.g. the planted-bug rules, can read its `η`).
    fn as_dielectric(&self) -> Option<&SmoothDielectric> {
        None
    }

    /// The BSDF as a [`Lambertian`] where it is the built-in one, so that a walk can call
    /// it without indirection. Sealed ([`crate::sealed`]): no other implementation, a
    /// wrapper least of all, can claim to be a Lambertian.
    #[doc(hidden)]
    fn as_lambertian(&self, _: crate::sealed::Only) -> Option<&Lambertian> {
        None
    }

    /// Short name for reports and [`crate::scene::SceneFeatures`].
    fn name(&self) -> &'static str;
}

/// A cosine-weighted direction about the local `z` (density `1/π` in projected solid
/// angle) on the side of the surface that `given` lies on; `None` for a grazing `given`.
#[inline]
pub fn cosine_direction_on_side(given: DVec3, u: DVec2) -> Option<DVec3> {
    if given.z == 0.0 {
        return None;
    }
    let mut w = sample_cosine_hemisphere(u);
    w.z = w.z.copysign(given.z);
    Some(w)
}

/// The sample of direction `sampled` drawn with density `pdf` (projected solid angle),
/// carrying `f_s` for the pair in `mode`; `None` where the density vanishes, so that no
/// caller ever forms the weight `f_s/p⊥` as `0/0`.
pub fn complete_sample<B: Bsdf + ?Sized>(
    bsdf: &B,
    given: DVec3,
    sampled: DVec3,
    pdf: f64,
    mode: Transport,
) -> Option<BsdfSample> {
    (pdf > 0.0).then(|| BsdfSample {
        direction: sampled,
        value: bsdf.eval_pair(given, sampled, mode),
        pdf,
        delta: false,
    })
}

/// Whether two local directions lie strictly on the same side of the surface.
#[inline]
pub(crate) fn same_side(a: DVec3, b: DVec3) -> bool {
    a.z * b.z > 0.0
}

#[cfg(test)]
mod dielectric_tests;
#[cfg(test)]
mod energy_tests;
#[cfg(test)]
mod sampling_tests;
