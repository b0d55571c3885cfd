//! Which bug a planted estimator carries: data, for reports and registries to read
//! (never a name to parse).

use serde::Serialize;
use std::fmt;

/// The deliberate defect of a planted-bug estimator (see [`super`]); the correct
/// estimators have none ([`crate::estimators::Estimator::planted`] is `None`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantedBug {
    /// The receiver's `|cos θ|` left out of the geometry term of every connection.
    MissingCosine,
    /// Every sampled direction's pdf taken `factor` times as large as it is.
    PdfOffByFactor { factor: f64 },
    /// Russian-roulette survivors not divided by the survival probability `q`.
    RouletteNotDivided,
    /// The power heuristic for the next-event sample, the balance heuristic for the other.
    MisWeightsNotSummingToOne,
    /// What the sampled direction found counted although the next event counted it.
    EmissionCountedTwice,
    /// The forward BSDF `f_s` where the adjoint walk needs `f_s*`.
    ForwardBsdfInAdjoint,
    /// One bounce more than the depth limit allows.
    DepthOffByOne,
    /// A dielectric's refraction in the adjoint walk without the `(η_d/η_g)²` that makes
    /// `f_s*` of `f_s`.
    EtaSquaredMissingInAdjoint,
    /// The radiance's `(η_t/η_i)²` applied to importance (particles) too.
    EtaSquaredInBothModes,
    /// A dielectric's Fresnel reflectance evaluated with the cosine on the wrong side.
    FresnelCosineWrongSide,
    /// Total internal reflection treated as absorption.
    TirAsAbsorption,
    /// Not a wrong estimate but a slow one: `factor` times the base's work per sample
    /// (in expectation), its estimate bit-identical to the base's.
    Slowdown { factor: f64 },
}

impl PlantedBug {
    /// The bug's name, as its type is named (`MissingCosine`, …).
    pub fn name(&self) -> &'static str {
        match self {
            PlantedBug::MissingCosine => "MissingCosine",
            PlantedBug::PdfOffByFactor { .. } => "PdfOffByFactor",
            PlantedBug::RouletteNotDivided => "RouletteNotDivided",
            PlantedBug::MisWeightsNotSummingToOne => "MisWeightsNotSummingToOne",
            PlantedBug::EmissionCountedTwice => "EmissionCountedTwice",
            PlantedBug::ForwardBsdfInAdjoint => "ForwardBsdfInAdjoint",
            PlantedBug::DepthOffByOne => "DepthOffByOne",
            PlantedBug::EtaSquaredMissingInAdjoint => "EtaSquaredMissingInAdjoint",
            PlantedBug::EtaSquaredInBothModes => "EtaSquaredInBothModes",
            PlantedBug::FresnelCosineWrongSide => "FresnelCosineWrongSide",
            PlantedBug::TirAsAbsorption => "TirAsAbsorption",
            PlantedBug::Slowdown { .. } => "Slowdown",
        }
    }
}

impl fmt::Display for PlantedBug {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlantedBug::PdfOffByFactor { factor } => write!(f, "PdfOffByFactor (×{factor})"),
            PlantedBug::Slowdown { factor } => write!(f, "Slowdown (×{factor} work)"),
            b => f.write_str(b.name()),
        }
    }
}
