//! A job's sampling plan: its replicas, their streams, the batch size and the cap.

use super::BiasPlan;
use crate::runner::{seed, Plan, Sampler};
use serde::{Deserialize, Serialize};

/// Where each replica's samples come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Streams {
    /// Replica `r` draws from [`seed::replica`]`(seed, r)`.
    PerReplica,
    /// One replica drawing from `seed` itself: a plain [`Plan`] (a gate's budget).
    Single,
}

/// The batches of every replica of one job.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JobPlan {
    /// The job's seed ([`seed::job`]).
    pub seed: u64,
    pub replicas: u32,
    pub batch_size: u64,
    /// The cap: samples each replica takes at most.
    pub samples_per_replica: u64,
    pub streams: Streams,
    /// What a bias budget was resolved to (its pilot and planned power).
    pub bias: Option<BiasPlan>,
    /// Where the uniforms come from (replica `r`'s Sobol sequence is scrambled by its
    /// seed).
    #[serde(default)]
    pub sampler: Sampler,
}

impl JobPlan {
    /// `cap` samples of the job seeded with `seed` split into `replicas` equal parts;
    /// batches of `batch_size`, or by default a power of two in [64, 4096] that gives each
    /// replica at least 32 batches.
    pub fn new(seed: u64, replicas: u32, cap: u64, batch_size: Option<u64>) -> Self {
        let replicas = replicas.max(1);
        let samples_per_replica = cap.div_ceil(replicas as u64);
        let batch_size = batch_size.unwrap_or_else(|| {
            let per = (samples_per_replica / 32).max(1);
            (1u64 << (63 - per.leading_zeros())).clamp(64, 4096)
        });
        Self {
            seed,
            replicas,
            batch_size,
            samples_per_replica,
            streams: Streams::PerReplica,
            bias: None,
            sampler: Sampler::Pseudo,
        }
    }

    /// One replica that is exactly `plan`.
    pub fn single(plan: Plan) -> Self {
        Self {
            seed: plan.seed,
            replicas: 1,
            batch_size: plan.batch_size,
            samples_per_replica: plan.samples,
            streams: Streams::Single,
            bias: None,
            sampler: Sampler::Pseudo,
        }
    }

    /// Replica `r`'s plan: its own seed, the batches of the cap.
    pub fn replica(&self, r: u32) -> Plan {
        Plan {
            seed: match self.streams {
                Streams::PerReplica => seed::replica(self.seed, r),
                Streams::Single => self.seed,
            },
            samples: self.samples_per_replica,
            batch_size: self.batch_size,
        }
    }

    /// Batches per replica at the cap.
    pub fn batches(&self) -> u64 {
        self.replica(0).batch_count()
    }

    /// Samples of one replica's first `batches` batches.
    pub fn samples_in(&self, batches: u64) -> u64 {
        (batches * self.batch_size).min(self.samples_per_replica)
    }

    /// The most samples the job takes, over all replicas.
    pub fn cap(&self) -> u64 {
        self.samples_per_replica * self.replicas as u64
    }
}
