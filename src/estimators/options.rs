//! What an estimator may skip because the scene does not need it, each switchable off
//! (to show that the estimate does not change and to measure the speed-up).

use super::roulette::{
    ChosenThreshold, ConstantSurvival, RussianRoulette, ThresholdSurvival, ThroughputSurvival,
};
use super::walk::Walk;
use serde::Serialize;

/// Work an estimator skips where the scene makes it pointless. All on by default.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Skips {
    /// No visibility ray where [`crate::scene::SceneFeatures::occlusion`] is false.
    pub visibility: bool,
    /// No next-event estimation towards a scene with no samplable light.
    pub unlit_nee: bool,
    /// No bounce from a black surface (`ρ = 0`): nothing it scatters carries energy.
    pub dead_bounces: bool,
    /// No MIS weight where the other strategy's density is 0 (the weight is 1).
    pub single_strategy_mis: bool,
}

impl Default for Skips {
    fn default() -> Self {
        Self::ALL
    }
}

impl Skips {
    pub const ALL: Skips = Skips {
        visibility: true,
        unlit_nee: true,
        dead_bounces: true,
        single_strategy_mis: true,
    };
    pub const NONE: Skips = Skips {
        visibility: false,
        unlit_nee: false,
        dead_bounces: false,
        single_strategy_mis: false,
    };
}

/// Russian roulette as a suite sets it: off, or from a bounce on with a survival rule
/// (see [`super::roulette`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Roulette {
    /// No roulette: paths end at a depth limit, by absorption, or by escaping (a closed
    /// scene then needs `max_depth`).
    Off,
    /// Roulette after bounces `start_depth, start_depth + 1, …` with `survival`.
    On {
        #[serde(default = "default_start_depth")]
        start_depth: usize,
        #[serde(default)]
        survival: Survival,
    },
}

fn default_start_depth() -> usize {
    RussianRoulette::DEFAULT_START_DEPTH
}

/// A survival rule: `q = min(1, β)` or `q = min(1, β/t)` (the default, `t = 0.1`, or `t`
/// chosen per job: all finite variance), or a constant `q ∈ (0, 1]` (whose variance is infinite in a furnace
/// of albedo `ρ` when `q ≤ ρ²`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Survival {
    /// `q = min(1, β)`.
    Throughput,
    Constant(f64),
    /// `q = min(1, β/t)` with `t ∈ (0, 1]` (see [`ThresholdSurvival`]).
    Threshold(f64),
    /// `q = min(1, β/t)` with `t` chosen for each job by a pilot, for the least variance
    /// × cost (see [`ChosenThreshold`]).
    Efficient,
}

impl Default for Survival {
    /// The default rule's, `q = min(1, β/0.1)`.
    fn default() -> Self {
        Survival::Threshold(RussianRoulette::DEFAULT_THRESHOLD)
    }
}

impl Roulette {
    /// The tracer's roulette (`None`: off).
    pub fn build(&self) -> Option<RussianRoulette> {
        match *self {
            Roulette::Off => None,
            Roulette::On {
                start_depth,
                survival: Survival::Throughput,
            } => Some(RussianRoulette::new(start_depth, ThroughputSurvival)),
            Roulette::On {
                start_depth,
                survival: Survival::Constant(q),
            } => Some(RussianRoulette::new(start_depth, ConstantSurvival { q })),
            Roulette::On {
                start_depth,
                survival: Survival::Threshold(threshold),
            } => Some(RussianRoulette::new(
                start_depth,
                ThresholdSurvival { threshold },
            )),
            Roulette::On {
                start_depth,
                survival: Survival::Efficient,
            } => Some(RussianRoulette::new(start_depth, ChosenThreshold::UNCHOSEN)),
        }
    }

    /// The field out of range and why: a constant `q` outside (0, 1].
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        match *self {
            Roulette::On {
                survival: Survival::Constant(q),
                ..
            } if !(q > 0.0 && q <= 1.0) => {
                Err(("on", format!("survival constant {q} is outside (0, 1]")))
            }
            Roulette::On {
                survival: Survival::Threshold(t),
                ..
            } if !(t > 0.0 && t <= 1.0) => {
                Err(("on", format!("survival threshold {t} is outside (0, 1]")))
            }
            _ => Ok(()),
        }
    }
}

/// How a suite configures a tracer's walk: roulette, a depth limit, depth-resolved
/// bounce terms. `None`/`false`: the tracer's own.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WalkOptions {
    pub roulette: Option<Roulette>,
    pub max_depth: Option<usize>,
    pub depth_resolved: bool,
}

impl WalkOptions {
    /// Whether the options change nothing.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// Applies the options to `walk`.
    pub fn apply(&self, walk: &mut Walk) {
        if let Some(r) = &self.roulette {
            walk.roulette = r.build();
        }
        if let Some(k) = self.max_depth {
            walk.max_depth = Some(k);
            walk.depth_resolved = self.depth_resolved;
        }
    }
}
