//! The measures a density can be defined in, and the conversions between them.
//!
//! `dσ⊥ = |cos θ| dσ` (projected solid angle) and `dσ = |cos θ_y| / |x − y|² dA(y)`
//! (solid angle subtended at `x` by area at `y`); Veach 1997, §3.6.1 and §4.2.3.

use serde::{Deserialize, Serialize};

/// The measure a probability density is defined with respect to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// Surface area `dA`.
    Area,
    /// Solid angle `dσ`.
    SolidAngle,
    /// Projected solid angle `dσ⊥ = |cos θ| dσ`.
    ProjectedSolidAngle,
}

/// `p_σ = p_σ⊥ |cos θ|`: a density in projected solid angle expressed in solid angle.
pub fn projected_to_solid_angle(pdf_projected: f64, cos_theta: f64) -> f64 {
    pdf_projected * cos_theta.abs()
}

/// `p_σ⊥ = p_σ / |cos θ|`; zero where `cos θ = 0` (a grazing direction has no projected
/// measure, so no density there can be finite).
pub fn solid_angle_to_projected(pdf_solid_angle: f64, cos_theta: f64) -> f64 {
    if cos_theta == 0.0 {
        0.0
    } else {
        pdf_solid_angle / cos_theta.abs()
    }
}

/// `p_σ = p_A |x − y|² / |cos θ_y|`: a density over area at `y` seen from `x` as a density
/// in solid angle at `x`. Infinite where the surface is seen edge-on (`cos θ_y = 0`).
#[inline]
pub fn area_to_solid_angle(pdf_area: f64, distance_squared: f64, cos_theta_y: f64) -> f64 {
    if cos_theta_y == 0.0 {
        f64::INFINITY
    } else {
        pdf_area * distance_squared / cos_theta_y.abs()
    }
}

/// `p_A = p_σ |cos θ_y| / |x − y|²`: the inverse of [`area_to_solid_angle`].
pub fn solid_angle_to_area(pdf_solid_angle: f64, distance_squared: f64, cos_theta_y: f64) -> f64 {
    pdf_solid_angle * cos_theta_y.abs() / distance_squared
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_are_inverse() {
        let (p, d2, c) = (0.37, 2.5, -0.6);
        let back = solid_angle_to_area(area_to_solid_angle(p, d2, c), d2, c);
        assert!((back - p).abs() < 1e-15);
        let back = solid_angle_to_projected(projected_to_solid_angle(p, c), c);
        assert!((back - p).abs() < 1e-15);
    }

    #[test]
    fn grazing_directions() {
        assert_eq!(solid_angle_to_projected(1.0, 0.0), 0.0);
        assert_eq!(area_to_solid_angle(1.0, 1.0, 0.0), f64::INFINITY);
    }
}
