//! The estimators a suite can name: a table of constructors. Adding one is adding a row.
//! Whether a row is a planted bug (deliberately wrong, to show that the gates catch it)
//! is what its estimator says ([`Estimator::planted`]), not its name; the planted rows
//! are named `planted_…` for the reader.

use crate::estimators::{
    planted, BySolidAngle, Estimator, ParticleTracer, PathTracer, PlantedBug, WalkOptions,
};
use schemars::{JsonSchema, Schema, SchemaGenerator};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::borrow::Cow;
use std::fmt;

/// One row of the table.
pub struct EstimatorEntry {
    pub name: &'static str,
    pub summary: &'static str,
    build: fn() -> Box<dyn Estimator>,
    /// The estimator with a suite's walk options; `None` for a row that takes none (a
    /// planted bug is the bug it is).
    tuned: Option<Tuned>,
}

/// A row's constructor with a suite's walk options.
type Tuned = fn(&WalkOptions) -> Box<dyn Estimator>;

impl EstimatorEntry {
    pub fn build(&self) -> Box<dyn Estimator> {
        (self.build)()
    }
    /// The estimator with `options` (roulette, depth limit, bounce terms); `None` when
    /// the options change something and this row takes none.
    pub fn build_with(&self, options: &WalkOptions) -> Option<Box<dyn Estimator>> {
        match (options.is_default(), self.tuned) {
            (true, _) => Some(self.build()),
            (false, Some(tuned)) => Some(tuned(options)),
            (false, None) => None,
        }
    }
    /// The bug planted in this row's estimator, if it is deliberately wrong.
    pub fn planted_bug(&self) -> Option<PlantedBug> {
        self.build().planted()
    }
    /// Whether this row's estimator is deliberately wrong.
    pub fn planted(&self) -> bool {
        self.planted_bug().is_some()
    }
}

macro_rules! row {
    ($name:literal, $summary:literal, $build:expr) => {
        EstimatorEntry {
            name: $name,
            summary: $summary,
            build: || Box::new($build),
            tuned: Some(|o| Box::new(($build).with_options(o))),
        }
    };
}

/// A row whose estimator takes no walk options (a planted bug).
macro_rules! fixed {
    ($name:literal, $summary:literal, $build:expr) => {
        EstimatorEntry {
            name: $name,
            summary: $summary,
            build: || Box::new($build),
            tuned: None,
        }
    };
}

/// Every estimator a suite can name.
pub static ESTIMATORS: &[EstimatorEntry] = &[
    row!(
        "path_uniform",
        "path tracing, uniform projected-solid-angle directions (version 0.1)",
        PathTracer::uniform()
    ),
    row!(
        "path_bsdf",
        "path tracing, BSDF sampling",
        PathTracer::bsdf()
    ),
    row!(
        "path_nee",
        "path tracing, BSDF sampling and next-event estimation (lights by area)",
        PathTracer::nee()
    ),
    row!(
        "path_nee_solid_angle",
        "path tracing with next-event estimation, lights sampled by solid angle",
        PathTracer::nee().with_emitter_sampling(BySolidAngle)
    ),
    row!(
        "path_mis_balance",
        "path tracing, light and BSDF sampling by MIS, balance heuristic",
        PathTracer::mis_balance()
    ),
    row!(
        "path_mis_power",
        "path tracing, light and BSDF sampling by MIS, power heuristic",
        PathTracer::mis_power()
    ),
    row!(
        "particle_uniform",
        "adjoint particle tracing, uniform directions, no connections (version 0.1)",
        ParticleTracer::uniform()
    ),
    row!(
        "particle_bsdf",
        "adjoint particle tracing, sampling K*, no connections",
        ParticleTracer::bsdf()
    ),
    row!(
        "particle_connect",
        "adjoint particle tracing with a connection to the sensor at every vertex",
        ParticleTracer::connect()
    ),
    row!(
        "particle_mis_balance",
        "adjoint particle tracing, connections and landings by MIS, balance heuristic",
        ParticleTracer::mis_balance()
    ),
    row!(
        "particle_mis_power",
        "adjoint particle tracing, connections and landings by MIS, power heuristic",
        ParticleTracer::mis_power()
    ),
    row!(
        "path_bsdf_max_depth_3",
        "path tracing, BSDF sampling, at most 3 bounces: estimates Σ_{k≤3} Tᵏ Le",
        PathTracer::bsdf().with_max_depth(Some(3))
    ),
    fixed!(
        "planted_missing_cosine",
        "PLANTED BUG: path_nee without the receiver's |cos θ| in light connections",
        planted::MissingCosine::new()
    ),
    fixed!(
        "planted_pdf_off_by_factor",
        "PLANTED BUG: path_bsdf dividing by twice each direction's pdf",
        planted::PdfOffByFactor::new()
    ),
    fixed!(
        "planted_roulette_not_divided",
        "PLANTED BUG: path_bsdf whose Russian-roulette survivors are not divided by q",
        planted::RouletteNotDivided::new()
    ),
    fixed!(
        "planted_mis_weights_not_summing_to_one",
        "PLANTED BUG: path_mis_balance with power weights for light samples, balance for BSDF samples",
        planted::MisWeightsNotSummingToOne::new()
    ),
    fixed!(
        "planted_emission_counted_twice",
        "PLANTED BUG: path_nee also adding the emission its BSDF samples hit",
        planted::EmissionCountedTwice::new()
    ),
    fixed!(
        "planted_forward_bsdf_in_adjoint",
        "PLANTED BUG: particle_connect using f_s where K* needs f_s* (wrong only for non-reciprocal BSDFs)",
        planted::ForwardBsdfInAdjoint::new()
    ),
    fixed!(
        "planted_depth_off_by_one",
        "PLANTED BUG: path_bsdf limited to 3 bounces that allows a 4th (the base itself is biased against the full closed form)",
        planted::DepthOffByOne::new()
    ),
    fixed!(
        "planted_eta_squared_missing_in_adjoint",
        "PLANTED BUG: particle_connect refracting with the forward BSDF's mass (η_g/η_d)²(1 − F), without the factor that makes f_s* of f_s (shows inside a dielectric)",
        planted::EtaSquaredMissingInAdjoint::new()
    ),
    fixed!(
        "planted_eta_squared_in_both_modes",
        "PLANTED BUG: particle_connect carrying the radiance factor (η_t/η_i)² across a dielectric (shows inside a dielectric)",
        planted::EtaSquaredInBothModes::new()
    ),
    fixed!(
        "planted_fresnel_cosine_wrong_side",
        "PLANTED BUG: particle_connect with a dielectric's Fresnel reflectance evaluated with the cosine on the wrong side (index ratio not flipped on the back side)",
        planted::FresnelCosineWrongSide::new()
    ),
    fixed!(
        "planted_tir_as_absorption",
        "PLANTED BUG: path_bsdf ending the path where a dielectric reflects totally (invisible in a sphere: TIR there only on trapped chords)",
        planted::TirAsAbsorption::new()
    ),
    fixed!(
        "planted_pdf_off_by_1_percent",
        "PLANTED BUG: path_bsdf dividing by 1.01 × each direction's pdf (a bias of −0.98 % in a furnace sphere of albedo 0.5: for `furnace compare` to catch where a gate that claims 5 % passes)",
        planted::PdfOffByFactor::new().with_factor(1.01)
    ),
    fixed!(
        "planted_slowdown",
        "PLANTED SLOWDOWN: path_bsdf doing 1.5 × its work per sample, its estimates bit-identical (for `furnace compare` to flag slower)",
        planted::Slowdown::new()
    ),
];

/// An estimator's name in a suite file, checked against [`ESTIMATORS`] when read.
#[derive(Clone, Copy)]
pub struct EstimatorName(&'static EstimatorEntry);

impl EstimatorName {
    pub fn lookup(name: &str) -> Option<Self> {
        ESTIMATORS.iter().find(|e| e.name == name).map(Self)
    }
    pub fn entry(&self) -> &'static EstimatorEntry {
        self.0
    }
    pub fn as_str(&self) -> &'static str {
        self.0.name
    }
}

impl PartialEq for EstimatorName {
    fn eq(&self, other: &Self) -> bool {
        self.0.name == other.0.name
    }
}

impl fmt::Debug for EstimatorName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0.name)
    }
}

impl Serialize for EstimatorName {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.0.name)
    }
}

impl<'de> Deserialize<'de> for EstimatorName {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        Self::lookup(&name).ok_or_else(|| {
            let known: Vec<&str> = ESTIMATORS.iter().map(|e| e.name).collect();
            serde::de::Error::custom(format!(
                "unknown estimator `{name}`; the estimators are {}",
                known.join(", ")
            ))
        })
    }
}

impl JsonSchema for EstimatorName {
    fn schema_name() -> Cow<'static, str> {
        "EstimatorName".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        let one_of: Vec<serde_json::Value> = ESTIMATORS
            .iter()
            .map(|e| serde_json::json!({ "const": e.name, "description": e.summary }))
            .collect();
        schemars::json_schema!({
            "description": "An estimator, by name (`furnace list` shows them).",
            "type": "string",
            "oneOf": one_of,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The planted status comes from the estimator: exactly the thirteen planted rows say
    /// they are planted, each with its own bug, and no correct row does. (It fails if a
    /// planted type forgets to report its bug, or a correct estimator reports one.)
    #[test]
    fn planted_status_is_data() {
        let planted: Vec<(&str, PlantedBug)> = ESTIMATORS
            .iter()
            .filter_map(|e| e.planted_bug().map(|b| (e.name, b)))
            .collect();
        let names: Vec<&str> = planted.iter().map(|(_, b)| b.name()).collect();
        assert_eq!(
            names,
            [
                "MissingCosine",
                "PdfOffByFactor",
                "RouletteNotDivided",
                "MisWeightsNotSummingToOne",
                "EmissionCountedTwice",
                "ForwardBsdfInAdjoint",
                "DepthOffByOne",
                "EtaSquaredMissingInAdjoint",
                "EtaSquaredInBothModes",
                "FresnelCosineWrongSide",
                "TirAsAbsorption",
                "PdfOffByFactor",
                "Slowdown"
            ],
            "{planted:?}"
        );
        assert_eq!(
            planted[1].1,
            PlantedBug::PdfOffByFactor { factor: 2.0 },
            "the factor is data too"
        );
        assert!(!EstimatorName::lookup("path_nee").unwrap().entry().planted());
        assert!(EstimatorName::lookup("planted_missing_cosine")
            .unwrap()
            .entry()
            .planted());
    }
}
