//! Shards: what one shard of a run writes (its per-batch accumulators of every job, with
//! the suite's text and the seed), and the merge that replays the unsharded run's rounds
//! over them, so that the merged report has the unsharded report's numbers to the last bit.

use super::error::SuiteError;
use super::resolve::ResolvedSuite;
use super::run::{jobs, SuiteRun};
use crate::estimators::{Applicability, BatchRecord};
use crate::runner::{RunError, Shard};
use crate::study::{Recorded, StudyError};
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// The format tag of a shard file.
pub const SHARD_FORMAT: &str = "furnace-shard-1";

/// One shard's output (`shard.json`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ShardFile {
    pub format: String,
    pub furnace_version: String,
    pub suite_file: String,
    pub suite_text: String,
    pub seed: u64,
    pub shard: Shard,
    /// Interrupted: it cannot be merged.
    pub partial: bool,
    pub seconds: f64,
    pub jobs: Vec<ShardJob>,
}

/// One job's batches in this shard, per replica, in batch order.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ShardJob {
    pub case: usize,
    pub sensor: usize,
    pub estimator: usize,
    pub name: String,
    pub seconds: f64,
    pub replicas: Vec<Vec<BatchRecord>>,
}

impl ShardFile {
    pub fn new(suite: &ResolvedSuite, seed: u64, shard: Shard) -> Self {
        Self {
            format: SHARD_FORMAT.into(),
            furnace_version: env!("CARGO_PKG_VERSION").into(),
            suite_file: suite.file.display().to_string(),
            suite_text: suite.text.clone(),
            seed,
            shard,
            partial: false,
            seconds: 0.0,
            jobs: Vec::new(),
        }
    }
}

#[derive(Debug, Error)]
pub enum MergeError {
    #[error("nothing to merge: give the shard outputs")]
    NoShards,
    #[error("{0} is not a furnace shard file (format {1:?})")]
    Format(String, String),
    #[error("shard {index} of {count} was interrupted and is partial; run it again")]
    Partial { index: u64, count: u64 },
    #[error("the shards do not belong to one run: {0}")]
    Mismatch(String),
    #[error("shard {index} of {count} is missing")]
    MissingShard { index: u64, count: u64 },
    #[error("shard {index} of {count} appears twice")]
    DuplicateShard { index: u64, count: u64 },
    #[error("the suite the shards carry is no longer valid: {0}")]
    Suite(#[from] SuiteError),
    #[error("job {job}, replica {replica}: {source}")]
    Batches {
        job: String,
        replica: usize,
        source: RunError,
    },
    #[error("job {job}: {source}")]
    Study { job: String, source: StudyError },
}

fn check_shards(shards: &[ShardFile]) -> Result<(), MergeError> {
    let first = shards.first().ok_or(MergeError::NoShards)?;
    let count = first.shard.count;
    let mut seen = vec![false; count as usize];
    for s in shards {
        if s.format != SHARD_FORMAT {
            return Err(MergeError::Format(s.suite_file.clone(), s.format.clone()));
        }
        if s.partial {
            return Err(MergeError::Partial {
                index: s.shard.index,
                count: s.shard.count,
            });
        }
        let differs = [
            (
                s.furnace_version != first.furnace_version,
                "furnace versions differ",
            ),
            (s.suite_text != first.suite_text, "suite files differ"),
            (s.seed != first.seed, "seeds differ"),
            (s.shard.count != count, "shard counts differ"),
        ];
        if let Some((_, what)) = differs.iter().find(|(d, _)| *d) {
            return Err(MergeError::Mismatch((*what).into()));
        }
        let i = s.shard.index as usize;
        if i >= seen.len() || seen[i] {
            return Err(MergeError::DuplicateShard {
                index: s.shard.index,
                count,
            });
        }
        seen[i] = true;
    }
    if let Some(i) = seen.iter().position(|s| !s) {
        return Err(MergeError::MissingShard {
            index: i as u64,
            count,
        });
    }
    Ok(())
}

/// Merges the outputs of every shard of one run into what the unsharded run gives.
/// `family` overrides the suite's run-level correction.
pub fn merge_shards(
    shards: Vec<ShardFile>,
    family: Option<crate::gate::RunFamily>,
) -> Result<(ResolvedSuite, SuiteRun), MergeError> {
    check_shards(&shards)?;
    let first = &shards[0];
    let suite = ResolvedSuite::from_text(first.suite_text.clone(), Path::new(&first.suite_file))?;
    let seed = first.seed;
    let mut run = SuiteRun::new(seed, first.shard.count);
    run.seconds = shards.iter().map(|s| s.seconds).sum();
    for sj in jobs(&suite, seed) {
        if let Applicability::NotApplicable { reason } = &sj.applicability {
            run.outcomes.push(sj.not_applicable(reason.clone()));
            continue;
        }
        let study_error = |source| MergeError::Study {
            job: sj.name.clone(),
            source,
        };
        let plan = sj.job().plan().map_err(study_error)?;
        let parts: Vec<&ShardJob> = shards
            .iter()
            .flat_map(|f| f.jobs.iter())
            .filter(|j| {
                (j.case, j.sensor, j.estimator) == (sj.key.case, sj.key.sensor, sj.key.estimator)
            })
            .collect();
        let mut replicas: Vec<Vec<BatchRecord>> = vec![Vec::new(); plan.replicas as usize];
        for part in &parts {
            for (r, batches) in part.replicas.iter().enumerate().take(replicas.len()) {
                replicas[r].extend(batches.iter().cloned());
            }
        }
        for (r, batches) in replicas.iter_mut().enumerate() {
            batches.sort_by_key(|b| b.index);
            if let Some(b) =
                (0..plan.batches()).find(|&b| batches.get(b as usize).map(|x| x.index) != Some(b))
            {
                let source = if batches.iter().filter(|x| x.index == b).count() > 1 {
                    RunError::DuplicateBatch(b)
                } else {
                    RunError::MissingBatch(b)
                };
                return Err(MergeError::Batches {
                    job: sj.name.clone(),
                    replica: r,
                    source,
                });
            }
        }
        let no_clock = || 0.0;
        let mut source = Recorded { replicas };
        let mut outcome = sj
            .conclude(&plan, &mut source, &no_clock)
            .map_err(study_error)?
            .expect("recorded batches are never interrupted");
        outcome.seconds = parts.iter().map(|p| p.seconds).sum();
        run.outcomes.push(outcome);
    }
    run.conclude(family.or(suite.suite.family))
        .map_err(|source| MergeError::Study {
            job: "the run's family-wise correction".into(),
            source,
        })?;
    Ok((suite, run))
}
