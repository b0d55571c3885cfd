//! Planted defects of refraction ([`crate::scene::bsdf::SmoothDielectric`]), each a
//! wrong sample built from the production sample and the interface's own public
//! geometry ([`SmoothDielectric::interface`]); a non-dielectric vertex is untouched.
//! With `η_g`, `η_d` the indices on the sides of the given and the drawn direction,
//! the correct refraction weights are `(η_g/η_d)²` for radiance and 1 for importance
//! (Veach 1997, §5.2).

use super::super::directions::Scatter;
use crate::scene::bsdf::{BsdfSample, SmoothDielectric, Transport};
use glam::{DVec2, DVec3};

/// The correct sample and, where it is a refraction by a dielectric, `η_d/η_g`.
fn refraction(
    at: &Scatter<'_>,
    given: DVec3,
    u: DVec2,
    mode: Transport,
) -> (Option<BsdfSample>, Option<f64>) {
    let s = at.sample(given, u, mode);
    let refracted = s.is_some_and(|s| s.delta && s.direction.z * given.z < 0.0);
    let eta = at.bsdf().as_dielectric().and_then(|d| d.interface(given));
    (s, eta.filter(|_| refracted).map(|i| i.relative_eta))
}

/// The importance walk's refraction weight multiplied by `factor(η_d/η_g)`.
pub(super) fn importance_refraction_times(
    at: &Scatter<'_>,
    given: DVec3,
    u: DVec2,
    mode: Transport,
    factor: impl Fn(f64) -> f64,
) -> Option<BsdfSample> {
    let (s, refr) = refraction(at, given, u, mode);
    match (s, refr) {
        (Some(s), Some(eta_rel)) if mode == Transport::Importance => Some(BsdfSample {
            value: s.value * factor(eta_rel),
            ..s
        }),
        (s, _) => s,
    }
}

/// A dielectric sample whose reflectance is evaluated with the cosine taken on the
/// front (`+z`) side whatever the side of `given`: the index ratio is not flipped for
/// light on the back. The weights stay those of the lobes; the lobes' probabilities
/// (that is, the reflectance the walk scatters by) are wrong on the back side.
pub(super) fn fresnel_front_side(
    at: &Scatter<'_>,
    given: DVec3,
    u: DVec2,
    mode: Transport,
) -> Option<BsdfSample> {
    let Some(d) = at.bsdf().as_dielectric() else {
        return at.sample(given, u, mode);
    };
    let i = d.interface(given)?;
    let wrong = d
        .interface(DVec3::new(given.x, given.y, given.z.abs()))?
        .reflectance;
    let f = if given.z > 0.0 { i.reflectance } else { wrong };
    lobes(d, given, u, mode, f)
}

/// A dielectric sample in which total internal reflection ends the walk (as if the
/// missing refracted direction were absorption).
pub(super) fn tir_absorbs(
    at: &Scatter<'_>,
    given: DVec3,
    u: DVec2,
    mode: Transport,
) -> Option<BsdfSample> {
    if let Some(d) = at.bsdf().as_dielectric() {
        d.interface(given)?.refracted?;
    }
    at.sample(given, u, mode)
}

/// The two lobes drawn with reflectance `f` (weights 1 and the mode's refraction weight).
fn lobes(
    d: &SmoothDielectric,
    given: DVec3,
    u: DVec2,
    mode: Transport,
    f: f64,
) -> Option<BsdfSample> {
    let i = d.interface(given)?;
    match i.refracted {
        Some(t) if u.x >= f => {
            let weight = match mode {
                Transport::Radiance => 1.0 / (i.relative_eta * i.relative_eta),
                Transport::Importance => 1.0,
            };
            Some(BsdfSample {
                direction: t,
                value: (1.0 - f) * weight,
                pdf: 1.0 - f,
                delta: true,
            })
        }
        Some(_) => Some(BsdfSample {
            direction: i.reflected,
            value: f,
            pdf: f,
            delta: true,
        }),
        None => Some(BsdfSample {
            direction: i.reflected,
            value: 1.0,
            pdf: 1.0,
            delta: true,
        }),
    }
}
