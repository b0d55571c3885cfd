//! Typed errors for bad scene parameters: each names the parameter and its allowed range.

use thiserror::Error;

/// Why a scene, primitive, material or emitter could not be built.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SceneError {
    /// A number outside its allowed range (NaN and ±∞ are outside every range).
    #[error("{name} = {} is outside {range}", number(*value))]
    OutOfRange {
        /// The parameter, with its symbol, e.g. `albedo ρ`.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range, e.g. `[0, 1]`.
        range: &'static str,
    },
    /// A vector with a NaN or infinite component.
    #[error("{name} = [{x}, {y}, {z}] is not finite; every component must be in (−∞, ∞)")]
    NonFiniteVector {
        name: &'static str,
        x: f64,
        y: f64,
        z: f64,
    },
    /// A direction or normal of zero (or denormal) length.
    #[error("{name} is a zero vector; it must have a length in (0, ∞)")]
    ZeroVector { name: &'static str },
    /// A geometric configuration the closed form (or the primitive) does not allow.
    #[error("{name}: {reason}")]
    Configuration { name: &'static str, reason: String },
}

/// `Result` with a [`SceneError`].
pub type SceneResult<T> = Result<T, SceneError>;

/// A number as a person reads it: plain where that is short (`-1`, `0.25`), in scientific
/// notation far from 1 (`1e308`, not 309 digits).
fn number(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() <= 12 {
        plain
    } else {
        format!("{x:e}")
    }
}
