//! Typed errors: bad sensor parameters (each names the field and its allowed range), and
//! closed forms that cannot be computed over a sensor (each names the measurement).

use thiserror::Error;

/// Why a sensor could not be built or does not fit its scene.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SensorError {
    /// A number outside its allowed range (NaN and ±∞ are outside every range).
    #[error("{name} = {value} is outside {range}")]
    OutOfRange {
        name: &'static str,
        value: f64,
        range: &'static str,
    },
    /// A count (resolution) outside its allowed range.
    #[error("{name} = {value} is outside {range}")]
    CountOutOfRange {
        name: &'static str,
        value: u64,
        range: &'static str,
    },
    /// A vector with a NaN or infinite component, or of zero length.
    #[error("{name} = [{x}, {y}, {z}] must be finite and non-zero")]
    BadVector {
        name: &'static str,
        x: f64,
        y: f64,
        z: f64,
    },
    /// Two directions that must not be parallel are.
    #[error("{name}: {reason}")]
    Configuration { name: &'static str, reason: String },
}

/// Why the closed form of a sensor's measurements in an analytic scene is not known
/// ([`super::Sensor::closed_form`]): give the expected values instead.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ClosedFormError {
    /// The scene does not know the quantity the sensor integrates (e.g. its radiance at a
    /// point the measurement sees) somewhere over this measurement.
    #[error(
        "{scene} does not know this sensor's quantity in closed form (measurement {measurement})"
    )]
    Unknown {
        scene: &'static str,
        measurement: usize,
    },
    /// The closed form averaged over the measurement did not settle under quadrature
    /// (it is not smooth there, e.g. a silhouette across a pixel): the last two levels.
    #[error("measurement {measurement}: the closed form averaged over the sensor did not converge under quadrature ({coarse} against {fine}); give the expected value instead")]
    NotConverged {
        measurement: usize,
        coarse: f64,
        fine: f64,
    },
    /// An irradiance meter facing the back of its primitive, where the scene's
    /// irradiance (over the primitive's front side) is not what it measures.
    #[error("measurement {measurement}: the meter faces the back of primitive {primitive}, and the scene's irradiance is known on its front side only")]
    FacesBack {
        measurement: usize,
        primitive: usize,
    },
    /// The sensor offers no closed form (a sensor type that does not implement
    /// [`super::Sensor::closed_form`]).
    #[error("{sensor} has no closed form over its measurements: give the expected values")]
    Unsupported { sensor: String },
    /// The sensor does not fit the analytic scene (e.g. a meter built on another scene).
    #[error(transparent)]
    Sensor(#[from] SensorError),
}

pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, SensorError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SensorError::OutOfRange {
            name,
            value,
            range: "(0, ∞)",
        })
    }
}

pub(crate) fn unit_vector(name: &'static str, v: glam::DVec3) -> Result<glam::DVec3, SensorError> {
    let len = v.length();
    if v.is_finite() && len > f64::MIN_POSITIVE && len.is_finite() {
        Ok(v / len)
    } else {
        Err(SensorError::BadVector {
            name,
            x: v.x,
            y: v.y,
            z: v.z,
        })
    }
}

pub(crate) fn finite_point(name: &'static str, v: glam::DVec3) -> Result<glam::DVec3, SensorError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(SensorError::BadVector {
            name,
            x: v.x,
            y: v.y,
            z: v.z,
        })
    }
}
