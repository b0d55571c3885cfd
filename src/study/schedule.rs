//! Rounds: how many batches every replica has after the next round, or that the budget is
//! met. The decision depends only on what the finished rounds merged to (and, for a
//! wall-time budget, on the clock), so a target-RSE run stops at the same batch every
//! time, and a merge of shards replays the same rounds.

use super::Budget;
use crate::stats::Accumulator;
use serde::Serialize;

/// Why sampling stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stopped {
    /// The budget was met (the sample count, the time or the target error).
    Budget,
    /// The sample cap was reached before the target error or the time.
    Cap,
    /// Ctrl-C: the rounds finished before it are reported.
    Interrupted,
    /// The estimator does not apply; nothing was sampled.
    NotRun,
}

impl Stopped {
    /// In words, for reports.
    pub fn describe(self) -> &'static str {
        match self {
            Stopped::Budget => "the budget was met",
            Stopped::Cap => "the sample cap was reached first",
            Stopped::Interrupted => "interrupted",
            Stopped::NotRun => "not run",
        }
    }
}

/// Fewest batches per replica before a target-RSE budget may stop (its standard errors
/// are estimated too, and need a few batches to be trusted).
const MIN_BATCHES: u64 = 4;

/// The relative standard error of the pooled estimate: the largest over measurements of
/// `SE/|mean|` (`SE/|expected|` where the mean is 0; measurements with both 0 are met).
pub fn relative_std_error(pooled: &[Accumulator], expected: &[f64]) -> f64 {
    pooled
        .iter()
        .zip(expected)
        .map(|(a, &e)| {
            let (m, se) = (a.mean(), a.std_error());
            let scale = if m != 0.0 { m.abs() } else { e.abs() };
            if se == 0.0 {
                0.0
            } else if scale > 0.0 && se.is_finite() {
                se / scale
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max)
}

/// The next round's end (batches per replica), or why to stop. `done` batches per
/// replica are finished and merge to `pooled`; `elapsed` seconds have passed. A bias
/// budget has been resolved into `cap_batches` already: it runs like a sample count
/// (`capped` tells whether the cap cut it short of its power).
pub fn next_round(
    budget: &Budget,
    cap_batches: u64,
    done: u64,
    pooled: &[Accumulator],
    expected: &[f64],
    elapsed: f64,
    capped: bool,
) -> Result<u64, Stopped> {
    if done >= cap_batches {
        return Err(match budget {
            Budget::Samples(_) => Stopped::Budget,
            Budget::Bias { .. } if !capped => Stopped::Budget,
            _ => Stopped::Cap,
        });
    }
    let doubled = (2 * done).max(1).min(cap_batches);
    match *budget {
        Budget::Samples(_) | Budget::Bias { .. } => Ok(doubled),
        Budget::TargetRse {
            relative_std_error: target,
            ..
        } => {
            if done < MIN_BATCHES {
                return Ok(MIN_BATCHES.min(cap_batches));
            }
            let rse = relative_std_error(pooled, expected);
            if rse <= target {
                return Err(Stopped::Budget);
            }
            // SE ∝ 1/√N: aim just past the batch count that the current error predicts,
            // at most doubling, so that one noisy estimate cannot overshoot far.
            let predicted = (done as f64 * (rse / target).powi(2) * 1.05).ceil();
            let next = if predicted.is_finite() {
                (predicted as u64).clamp(done + 1, 2 * done)
            } else {
                2 * done
            };
            Ok(next.min(cap_batches))
        }
        Budget::WallTime { seconds, .. } => {
            let remaining = seconds - elapsed;
            if done > 0 && remaining <= 0.0 {
                return Err(Stopped::Budget);
            }
            if done == 0 {
                return Ok(1);
            }
            let per_batch = elapsed / done as f64;
            let affordable = if per_batch > 0.0 {
                (remaining / per_batch).floor().max(1.0) as u64
            } else {
                done
            };
            Ok((done + affordable.min(done)).min(cap_batches))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_budgets_double_to_the_cap() {
        let b = Budget::Samples(1000);
        let mut done = 0;
        let mut rounds = Vec::new();
        while let Ok(next) = next_round(&b, 10, done, &[], &[], 0.0, false) {
            rounds.push(next);
            done = next;
        }
        assert_eq!(rounds, [1, 2, 4, 8, 10]);
        assert_eq!(
            next_round(&b, 10, 10, &[], &[], 0.0, false),
            Err(Stopped::Budget)
        );
    }

    #[test]
    fn target_rse_stops_when_met_and_at_the_cap() {
        let b = Budget::TargetRse {
            relative_std_error: 0.01,
            max_samples: 1,
        };
        let met = Accumulator::from_slice(&[1.0, 1.01, 0.99, 1.0]);
        assert_eq!(
            next_round(&b, 100, 8, &[met], &[1.0], 0.0, false),
            Err(Stopped::Budget)
        );
        let wide = Accumulator::from_slice(&[0.0, 2.0, 1.0, 1.0]);
        let next = next_round(&b, 100, 8, &[wide], &[1.0], 0.0, false).unwrap();
        assert_eq!(next, 16);
        assert_eq!(
            next_round(&b, 8, 8, &[wide], &[1.0], 0.0, false),
            Err(Stopped::Cap)
        );
    }
}
