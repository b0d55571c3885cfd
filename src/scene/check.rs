//! Parameter validation shared by primitives, materials, emitters and named scenes.
//! Each check returns the value on success and a [`SceneError`] naming the parameter.

use super::error::{SceneError, SceneResult};
use glam::DVec3;

/// `value ∈ (0, ∞)`: sizes, radii, distances.
pub fn positive(name: &'static str, value: f64) -> SceneResult<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SceneError::OutOfRange {
            name,
            value,
            range: "(0, ∞)",
        })
    }
}

/// The range of lengths (radii, sizes, heights): `[10⁻¹⁰⁰, 10¹⁰⁰]`, so that their squares
/// (areas, squared distances, the quadratics of ray casting) stay well inside `f64`
/// (a sphere of radius 10¹⁵⁵ has `R² = ∞`: its rays hit nothing and its closed form read 0).
pub const LENGTH_RANGE: (f64, f64) = (1e-100, 1e100);

/// `value ∈ [10⁻¹⁰⁰, 10¹⁰⁰]`: a radius, size, height or distance (see [`LENGTH_RANGE`]).
pub fn length(name: &'static str, value: f64) -> SceneResult<f64> {
    if (LENGTH_RANGE.0..=LENGTH_RANGE.1).contains(&value) {
        Ok(value)
    } else {
        Err(SceneError::OutOfRange {
            name,
            value,
            range: "[1e-100, 1e100] (a length whose square stays inside f64)",
        })
    }
}

/// `value ∈ [0, ∞)`: radiance, irradiance, intensity.
pub fn non_negative(name: &'static str, value: f64) -> SceneResult<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(SceneError::OutOfRange {
            name,
            value,
            range: "[0, ∞)",
        })
    }
}

/// `value ∈ [0, 1]`: albedo.
pub fn unit_interval(name: &'static str, value: f64) -> SceneResult<f64> {
    if (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(SceneError::OutOfRange {
            name,
            value,
            range: "[0, 1]",
        })
    }
}

/// `value ∈ [0, 1)`: an albedo for which the Neumann series `Σ ρᵏ` converges.
pub fn below_one(name: &'static str, value: f64) -> SceneResult<f64> {
    if (0.0..1.0).contains(&value) {
        Ok(value)
    } else {
        Err(SceneError::OutOfRange {
            name,
            value,
            range: "[0, 1)",
        })
    }
}

/// `value ∈ [lo, hi]` with the range spelt out by the caller.
pub fn within(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    range: &'static str,
) -> SceneResult<f64> {
    if value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(SceneError::OutOfRange { name, value, range })
    }
}

/// Every component finite.
pub fn finite_vector(name: &'static str, v: DVec3) -> SceneResult<DVec3> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(SceneError::NonFiniteVector {
            name,
            x: v.x,
            y: v.y,
            z: v.z,
        })
    }
}

/// A finite, non-zero vector, returned normalised.
pub fn direction(name: &'static str, v: DVec3) -> SceneResult<DVec3> {
    let v = finite_vector(name, v)?;
    let len = v.length();
    if len > f64::MIN_POSITIVE && len.is_finite() {
        Ok(v / len)
    } else {
        Err(SceneError::ZeroVector { name })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_parameter_and_range() {
        let e = unit_interval("albedo ρ", 1.2).unwrap_err();
        assert_eq!(e.to_string(), "albedo ρ = 1.2 is outside [0, 1]");
        let e = positive("radius R", -3.0).unwrap_err();
        assert_eq!(e.to_string(), "radius R = -3 is outside (0, ∞)");
        let e = non_negative("radiance Le", f64::NAN).unwrap_err();
        assert_eq!(e.to_string(), "radiance Le = NaN is outside [0, ∞)");
        let e = below_one("albedo ρ", 1.0).unwrap_err();
        assert_eq!(e.to_string(), "albedo ρ = 1 is outside [0, 1)");
        let e = direction("normal n", DVec3::ZERO).unwrap_err();
        assert_eq!(
            e.to_string(),
            "normal n is a zero vector; it must have a length in (0, ∞)"
        );
        let e = direction("normal n", DVec3::new(f64::INFINITY, 0.0, 1.0)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "normal n = [inf, 0, 1] is not finite; every component must be in (−∞, ∞)"
        );
    }

    #[test]
    fn accepts_edges_of_ranges() {
        assert_eq!(unit_interval("albedo ρ", 0.0), Ok(0.0));
        assert_eq!(unit_interval("albedo ρ", 1.0), Ok(1.0));
        assert_eq!(non_negative("radiance Le", 0.0), Ok(0.0));
        assert!(positive("radius R", 0.0).is_err());
        assert!(positive("radius R", f64::INFINITY).is_err());
        assert_eq!(direction("n", DVec3::new(0.0, 0.0, 2.0)), Ok(DVec3::Z));
    }
}
