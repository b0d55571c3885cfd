//! A run's false-alarm rate: each job is tested at its case's α (family-wise over its
//! sensor's measurements), so a run of `J` independent jobs fails a correct build with
//! probability `1 − Π(1 − αᵢ)`; a run-level correction (Holm 1979, or Holm–Šidák) over
//! every job's p-value holds that rate at one stated α instead.

use super::{CaseOutcome, Verdict};
use crate::stats::{correct, Correction, StatsError};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The run-level correction of a suite (`"family"` in a suite file).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RunFamily {
    /// The probability that a correct build fails any job of the run, in (0, 1).
    pub alpha: f64,
    #[serde(default)]
    pub correction: RunCorrection,
}

/// Which step-down procedure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RunCorrection {
    /// Holm's step-down Bonferroni: valid under any dependence between jobs.
    #[default]
    Holm,
    /// Holm–Šidák: a little more power, for independent jobs (furnace's are: every job
    /// has streams of its own).
    HolmSidak,
}

/// What a run's verdicts risk, as reports state it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FamilyStatement {
    /// `none` (each job at its own α), `Holm` or `Holm–Šidák`.
    pub correction: String,
    /// The jobs the rate is over (those whose verdict a test made).
    pub jobs: usize,
    /// The run's family-wise false-alarm rate: the stated α under a correction, else
    /// `1 − Π(1 − αᵢ)` over the jobs (independent streams).
    pub family_wise: f64,
}

/// Applies `family` (if any) to a run's outcomes and states the run's false-alarm rate.
/// Under a correction, a job whose test rejected at its own α but not at the run's level
/// passes (or is inconclusive for lack of power), and one rejected only at the run's
/// level fails; each says so in its reason.
pub fn apply_family(
    outcomes: &mut [CaseOutcome],
    family: Option<RunFamily>,
) -> Result<FamilyStatement, StatsError> {
    let tested: Vec<usize> = (0..outcomes.len())
        .filter(|&i| outcomes[i].tested.is_some())
        .collect();
    let Some(family) = family else {
        let survive: f64 = tested.iter().map(|&i| 1.0 - outcomes[i].alpha).product();
        return Ok(FamilyStatement {
            correction: "none".into(),
            jobs: tested.len(),
            family_wise: 1.0 - survive,
        });
    };
    let correction = match family.correction {
        RunCorrection::Holm => Correction::Holm,
        RunCorrection::HolmSidak => Correction::HolmSidak,
    };
    let p: Vec<f64> = tested.iter().map(|&i| outcomes[i].p_value).collect();
    if !p.is_empty() {
        let c = correct(&p, family.alpha, correction)?;
        for (k, &i) in tested.iter().enumerate() {
            let o = &mut outcomes[i];
            let own = o.tested == Some(true);
            let run = c.rejected[k];
            let level = format!(
                "{} over the run's {} tested jobs at family-wise α = {:e}: adjusted p = {:.3e}",
                correction.name(),
                tested.len(),
                family.alpha,
                c.adjusted[k]
            );
            match (own, run) {
                (true, false) => {
                    let enough = o.power.is_some_and(|p| p.sufficient());
                    o.verdict = if enough {
                        Verdict::Pass
                    } else {
                        Verdict::Inconclusive
                    };
                    o.reason = Some(format!(
                        "rejected at the case's α = {:e}, but not by {level}{}",
                        o.alpha,
                        if enough {
                            ""
                        } else {
                            "; and the test lacked the power asked for"
                        }
                    ));
                }
                (false, true) => {
                    o.verdict = Verdict::Fail;
                    o.reason = Some(format!("rejected by {level}"));
                }
                _ => {}
            }
        }
    }
    Ok(FamilyStatement {
        correction: correction.name().into(),
        jobs: tested.len(),
        family_wise: family.alpha,
    })
}
