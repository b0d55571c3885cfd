//! Component checks for renderer authors: a sampler against its pdf, a BSDF against
//! itself, light sampling from a point, each with a verdict in words and, on failure,
//! pictures of where it is wrong.
//!
//! The checks are those Mitsuba 0.6's `testcase_chisquare` and Mitsuba 3's `chi2.py`
//! (Jakob et al.) run, plus the BSDF identities of Veach (1997, ch. 3 and 5):
//! * a sampler ([`SamplerCheck`]): Pearson's chi-square of its samples against its pdf on
//!   a parameterisation of its domain ([`Domain`]), `∫ pdf = 1` by Gauss–Legendre
//!   quadrature, and the pdf returned with each sample against `pdf()` evaluated there;
//! * a BSDF ([`BsdfCheck`]), over a grid of given directions and both transport modes:
//!   chi-square of its sampling, `∫ p⊥ dσ⊥ = 1`, the sample's value and pdf against
//!   `eval_pair` and `pdf` (so that the weight `f_s |cos θ| / p_σ = value / p⊥`), energy
//!   (`ρ(ωi) = ∫ f_s |cos θo| dσ ≤ 1` where it claims to conserve it), reciprocity
//!   (`f_s(ωi → ωo) = f_s(ωo → ωi)` where it claims it), and `⟨K f, g⟩ = ⟨f, K* g⟩`
//!   between its two sampling modes;
//! * light sampling from a point ([`LightCheck`]): the sampler's three checks in solid
//!   angle against the shape it claims to sample.
//!
//! Every statistical test runs on a fixed seed at a stated family-wise α (Holm 1979 over
//! the grid); deterministic checks have a stated tolerance. Each check ends in a
//! [`Verdict`]: `Pass`, `Fail` (naming the worst cell or direction), `Inconclusive` (with
//! what would settle it) or `NotApplicable` (the component claims nothing to test). On
//! failure, or always on request, the chi-square histograms are drawn as SVG heatmaps:
//! observed, expected and standardised residuals `(O − E)/√E` side by side, one row per
//! failing given direction ([`Pictures`]).
//!
//! A BSDF of one's own, checked in a few lines (its twin with the pdf `1/(2π)` for `1/π`
//! fails the chi-square and normalisation checks and draws its picture):
//!
//! ```
//! use furnace::components::{BsdfCheck, Pictures};
//! use furnace::scene::bsdf::{Bsdf, BsdfSample, Transport};
//! use glam::{DVec2, DVec3};
//! use std::f64::consts::PI;
//!
//! /// Lambertian, `f_s = ρ/π`, sampled cosine-weighted (`p⊥ = 1/π`) on the side of `given`.
//! #[derive(Debug)]
//! struct MyDiffuse { rho: f64, pdf: f64 }
//!
//! impl Bsdf for MyDiffuse {
//!     fn eval(&self, wi: DVec3, wo: DVec3) -> f64 {
//!         if wi.z * wo.z > 0.0 { self.rho / PI } else { 0.0 }
//!     }
//!     fn sample(&self, given: DVec3, u: DVec2, mode: Transport) -> Option<BsdfSample> {
//!         let (r, phi) = (u.x.sqrt(), 2.0 * PI * u.y);
//!         let z = (1.0 - u.x).max(0.0).sqrt().copysign(given.z);
//!         let w = DVec3::new(r * phi.cos(), r * phi.sin(), z);
//!         let pdf = self.pdf(given, w, mode);
//!         (pdf > 0.0).then(|| BsdfSample { direction: w, value: self.eval_pair(given, w, mode), pdf, delta: false })
//!     }
//!     fn pdf(&self, given: DVec3, w: DVec3, _mode: Transport) -> f64 {
//!         if given.z * w.z > 0.0 { self.pdf } else { 0.0 }
//!     }
//!     fn albedo(&self, wi: DVec3) -> f64 { if wi.z != 0.0 { self.rho } else { 0.0 } }
//!     fn is_reciprocal(&self) -> bool { true }
//!     fn name(&self) -> &'static str { "my diffuse" }
//! }
//!
//! let dir = std::env::temp_dir().join("furnace-doc-pictures");
//! let check = BsdfCheck::new().pictures(Pictures::OnFailure(dir));
//! let report = check.assert(&MyDiffuse { rho: 0.8, pdf: 1.0 / PI });
//! println!("{report}");
//! let twin = check.check(&MyDiffuse { rho: 0.8, pdf: 0.5 / PI }).unwrap();
//! assert!(!twin.passed() && twin.pictures.len() == 1, "{twin}");
//! ```
//!
//! Depends on [`crate::space`], [`crate::scene`], [`crate::stats`],
//! [`crate::estimators::lights`] and [`crate::gate::Verdict`].

mod adjoint;
mod bsdf;
mod bsdf_checks;
mod closures;
mod domain;
mod driver;
mod histogram;
mod light;
mod picture;
pub mod planted;
mod quadrature;
mod report;
mod sampler;

pub use bsdf::BsdfCheck;
pub use closures::{bsdf_from_fns, FnBsdf};
pub use domain::Domain;
pub use histogram::Histogram;
pub use light::{LightCheck, LightSampling};
pub use report::{Check, CheckKind, ChiSquareCase, ComponentReport};
pub use sampler::{sampler_from_fns, FnSampler, SamplerCheck};

pub use crate::gate::Verdict;

use crate::space::Measure;
use std::path::PathBuf;
use thiserror::Error;

/// When pictures are written (a closed set).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Pictures {
    /// Never.
    Never,
    /// When any check fails, into this folder (the failing chi-square cases, or every
    /// case when another check failed).
    OnFailure(PathBuf),
    /// After every check, into this folder.
    Always(PathBuf),
}

impl Pictures {
    pub(crate) fn folder(&self, failed: bool) -> Option<&PathBuf> {
        match self {
            Pictures::Never => None,
            Pictures::OnFailure(dir) => failed.then_some(dir),
            Pictures::Always(dir) => Some(dir),
        }
    }
}

/// A check that cannot be set up or whose picture cannot be written.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ComponentError {
    /// A setting out of its range.
    #[error("{field} = {value} is outside {allowed}")]
    OutOfRange {
        field: &'static str,
        value: String,
        allowed: &'static str,
    },
    /// A sampler whose measure its domain cannot express.
    #[error("a density on a {domain} domain must be in {allowed}, not {measure:?}")]
    Measure {
        domain: &'static str,
        measure: Measure,
        allowed: &'static str,
    },
    /// A given direction of a BSDF grid that is not a unit vector off the horizon.
    #[error("given direction {index} = {direction}: must be a finite unit vector with z ≠ 0")]
    GivenDirection { index: usize, direction: String },
    /// The picture could not be drawn or written.
    #[error("cannot write the picture {path}: {message}")]
    Picture { path: PathBuf, message: String },
}

pub(crate) fn check_alpha(alpha: f64) -> Result<(), ComponentError> {
    if alpha > 0.0 && alpha < 1.0 {
        Ok(())
    } else {
        Err(ComponentError::OutOfRange {
            field: "alpha",
            value: alpha.to_string(),
            allowed: "(0, 1)",
        })
    }
}

pub(crate) fn check_count(
    field: &'static str,
    n: usize,
    min: usize,
    allowed: &'static str,
) -> Result<(), ComponentError> {
    if n >= min && n <= 1 << 32 {
        Ok(())
    } else {
        Err(ComponentError::OutOfRange {
            field,
            value: n.to_string(),
            allowed,
        })
    }
}

pub(crate) fn check_tolerance(field: &'static str, t: f64) -> Result<(), ComponentError> {
    if t > 0.0 && t < 1.0 {
        Ok(())
    } else {
        Err(ComponentError::OutOfRange {
            field,
            value: t.to_string(),
            allowed: "(0, 1)",
        })
    }
}

/// `|a − b| / max(|a|, |b|)`, 0 when equal.
pub(crate) fn relative_difference(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// The `i`-th stream's seed from a base seed (SplitMix64's increment and finaliser,
/// Steele, Lea & Flood 2014).
pub(crate) fn stream_seed(seed: u64, i: u64) -> u64 {
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15u64.wrapping_mul(i.wrapping_add(1)));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests;
