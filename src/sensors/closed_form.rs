//! Closed forms over a sensor: measurement `j` of an [`AnalyticScene`] is
//! `I_j = ⟨We_j, Li⟩ = ∫_{[0,1)²} f_j(u) du`, where `u ↦ f_j(u)` maps the unit square
//! smoothly onto the measurement's domain (a pixel's patch, a meter's region) and `f_j`
//! is the scene's closed form there times the Jacobian of the map (operator-formulation
//! note, "a sensor's measurement"). The integral is taken by the refined Gauss–Legendre
//! rule of [`crate::scene::quadrature::integrate_unit_square`].
//!
//! The shipped sensors implement [`super::Sensor::closed_form`] with these helpers; a
//! sensor of one's own can do the same.

use super::error::ClosedFormError;
use crate::scene::named::AnalyticScene;
use crate::scene::quadrature::{integrate_unit_square, NotConverged};
use crate::space::Ray;
use glam::DVec2;
use rayon::prelude::*;

/// `Li(p, ω) = L(x_M(p, ω), −ω)` from the scene's closed form, 0 where the ray leaves the
/// scene; `None` where the scene does not know `L` at the point hit.
pub fn incident_radiance(analytic: &dyn AnalyticScene, ray: &Ray) -> Option<f64> {
    match analytic.scene().intersect(ray, f64::INFINITY) {
        Some(hit) => analytic.radiance(&hit.surface, -ray.direction),
        None => Some(0.0),
    }
}

/// Why one node of a closed-form integrand has no value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Missing {
    /// The scene does not know the quantity there.
    Unknown,
    /// The meter faces the back of primitive `.0` there.
    FacesBack(usize),
}

/// `I_j = ∫_{[0,1)²} f(j, u) du` for each of `measurements` measurements, by
/// [`integrate_unit_square`], the measurements in parallel (each value does not depend
/// on the thread count). An error names the first measurement refused: where `f` has no
/// value at some node ([`Missing`]), or where the quadrature does not converge.
pub fn integrate_measurements(
    analytic: &dyn AnalyticScene,
    measurements: usize,
    f: impl Fn(usize, DVec2) -> Result<f64, Missing> + Sync,
) -> Result<Vec<f64>, ClosedFormError> {
    let each: Vec<Result<f64, ClosedFormError>> =
        (0..measurements)
            .into_par_iter()
            .map(|j| {
                let mut missing = None;
                let value = integrate_unit_square(|u| {
                    f(j, u).unwrap_or_else(|m| {
                        missing.get_or_insert(m);
                        0.0
                    })
                });
                match missing {
                    Some(Missing::Unknown) => Err(ClosedFormError::Unknown {
                        scene: analytic.name(),
                        measurement: j,
                    }),
                    Some(Missing::FacesBack(primitive)) => Err(ClosedFormError::FacesBack {
                        measurement: j,
                        primitive,
                    }),
                    None => value.map_err(|NotConverged { coarse, fine }| {
                        ClosedFormError::NotConverged {
                            measurement: j,
                            coarse,
                            fine,
                        }
                    }),
                }
            })
            .collect();
    each.into_iter().collect()
}
