//! Sharded runs merge to the unsharded run's report, every number to the last bit, and
//! a run's numbers do not depend on the thread count; bad merges are refused by name.

mod common;

use common::*;
use furnace::report::Report;
use furnace::runner::Shard;
use furnace::suite::{
    merge_shards, run_shard, run_suite, Quiet, ResolvedSuite, RunOptions, ShardFile,
};
use std::path::Path;
use std::sync::atomic::AtomicBool;

fn suite() -> ResolvedSuite {
    ResolvedSuite::from_text(TINY.into(), Path::new("tiny.json")).unwrap()
}

fn report_json(suite: &ResolvedSuite, threads: usize) -> serde_json::Value {
    let stop = AtomicBool::new(false);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let run = pool
        .install(|| {
            run_suite(
                suite,
                &RunOptions {
                    seed: 5,
                    stop: &stop,
                    family: None,
                },
                &Quiet,
            )
        })
        .unwrap();
    without_timing(serde_json::to_value(Report::new(suite, &run)).unwrap())
}

/// The report merged from `count` shards of `suite` (seed 5), each through its JSON.
fn merged_report(suite: &ResolvedSuite, count: u64) -> serde_json::Value {
    let stop = AtomicBool::new(false);
    let options = RunOptions {
        seed: 5,
        stop: &stop,
        family: None,
    };
    let shards: Vec<ShardFile> = (0..count)
        .map(|index| {
            let f = run_shard(suite, Shard { index, count }, &options, &Quiet).unwrap();
            serde_json::from_str(&serde_json::to_string(&f).unwrap()).unwrap()
        })
        .collect();
    let (suite, run) = merge_shards(shards, None).unwrap();
    without_timing(serde_json::to_value(Report::new(&suite, &run)).unwrap())
}

#[test]
fn merged_shards_equal_the_unsharded_run_and_threads_do_not_matter() {
    let s = suite();
    let whole = report_json(&s, 2);
    assert_eq!(
        whole,
        report_json(&s, 1),
        "the thread count changed a number"
    );
    // The target-RSE case stops before its cap, so the merge must replay the rounds.
    let disk = whole["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["case"] == "disk" && c["estimator"] == "path_nee")
        .unwrap();
    assert_eq!(disk["stopped"], "budget");
    assert!(disk["samples"].as_u64().unwrap() < 100_000);
    let stop = AtomicBool::new(false);
    let options = RunOptions {
        seed: 5,
        stop: &stop,
        family: None,
    };
    for count in [3u64, 50] {
        let shards: Vec<ShardFile> = (0..count)
            .rev()
            .map(|index| {
                let f = run_shard(&s, Shard { index, count }, &options, &Quiet).unwrap();
                // Through JSON, as between machines.
                serde_json::from_str(&serde_json::to_string(&f).unwrap()).unwrap()
            })
            .collect();
        let (suite, run) = merge_shards(shards, None).unwrap();
        let merged = without_timing(serde_json::to_value(Report::new(&suite, &run)).unwrap());
        assert!(
            merged == whole,
            "{count} shards merged to a different report"
        );
    }
}

#[test]
fn incomplete_or_mixed_shards_are_refused() {
    let s = suite();
    let stop = AtomicBool::new(false);
    let options = RunOptions {
        seed: 5,
        stop: &stop,
        family: None,
    };
    let shard = |index, count| run_shard(&s, Shard { index, count }, &options, &Quiet).unwrap();
    let a = shard(0, 2);
    let msg = merge_shards(vec![a.clone()], None).unwrap_err().to_string();
    assert_eq!(msg, "shard 1 of 2 is missing");
    let msg = merge_shards(vec![a.clone(), a.clone()], None)
        .unwrap_err()
        .to_string();
    assert_eq!(msg, "shard 0 of 2 appears twice");
    let mut other = shard(1, 2);
    other.seed = 6;
    let msg = merge_shards(vec![a.clone(), other], None)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("seeds differ"), "{msg}");
    let mut cut = shard(1, 2);
    cut.jobs[0].replicas[1].pop();
    let msg = merge_shards(vec![a.clone(), cut], None)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("replica 1") && msg.contains("is missing"),
        "{msg}"
    );
    let mut partial = shard(1, 2);
    partial.partial = true;
    let msg = merge_shards(vec![a, partial], None)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("partial"), "{msg}");
}

#[test]
fn the_binary_merges_shards_to_the_unsharded_report() {
    let dir = scratch("shards");
    file(&dir, "tiny.json", TINY);
    let o = furnace(
        &dir,
        &["run", "tiny.json", "--out", "whole", "--threads", "2"],
    );
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    for i in 0..3 {
        let shard = format!("{i}/3");
        let o = furnace(
            &dir,
            &["run", "tiny.json", "--shard", &shard, "--threads", "1"],
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(dir
            .join(format!("reports/tiny/shard-{i}-of-3/shard.json"))
            .exists());
    }
    let o = furnace(
        &dir,
        &[
            "merge",
            "reports/tiny/shard-2-of-3",
            "reports/tiny/shard-0-of-3",
            "reports/tiny/shard-1-of-3/shard.json",
            "--out",
            "merged",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let whole = without_timing(read_json(&dir.join("whole/report.json")));
    let merged = without_timing(read_json(&dir.join("merged/report.json")));
    assert!(
        whole == merged,
        "the merged report differs from the unsharded one"
    );
    assert!(dir.join("merged/report.md").exists());
    // A missing shard is bad input, named.
    let o = furnace(&dir, &["merge", "reports/tiny/shard-0-of-3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("shard 1 of 3 is missing"),
        "{}",
        stderr(&o)
    );
}

/// A roulette whose threshold each job's pilot chooses: the pilot runs on the job's own
/// stream, so the choice (named in the report's notes) and every number are the same on
/// 1 and 2 threads and merged from 2 shards.
#[test]
fn a_tuned_roulette_is_the_same_for_any_threads_and_shards() {
    let text = TINY.replace(
        r#""replicas": 3,"#,
        r#""replicas": 3, "roulette": {"on": {"survival": "efficient"}},"#,
    );
    let s = ResolvedSuite::from_text(text, Path::new("tiny.json")).unwrap();
    let whole = report_json(&s, 2);
    assert_eq!(
        whole,
        report_json(&s, 1),
        "the thread count changed a number"
    );
    let notes = whole.to_string();
    assert!(
        notes.contains("the threshold chosen for this job by a pilot"),
        "{notes}"
    );
    assert!(
        merged_report(&s, 2) == whole,
        "2 shards merged to a different report"
    );
    // A shard whose pilot chose otherwise (another build's) is refused by name.
    let stop = AtomicBool::new(false);
    let options = RunOptions {
        seed: 5,
        stop: &stop,
        family: None,
    };
    let mut shards: Vec<ShardFile> = (0..2)
        .map(|index| run_shard(&s, Shard { index, count: 2 }, &options, &Quiet).unwrap())
        .collect();
    let job = shards[1]
        .jobs
        .iter_mut()
        .find(|j| j.tuning.is_some())
        .unwrap();
    job.tuning.as_mut().unwrap().note = "chose something else".into();
    let err = merge_shards(shards, None).unwrap_err().to_string();
    assert!(err.contains("tuned differently"), "{err}");
}

/// A tuned job's bias budget is planned for the estimator it samples: path_nee in the
/// furnace at the chosen `t = 0.003` has a relative σ per sample 33× smaller than at
/// the default 0.1, so its plan falls from 45 209 samples to the floor of 4 096 (at the
/// default σ it would be 11× short), and its pass has the power the plan claims.
#[test]
fn a_tuned_job_is_planned_for_the_estimator_it_samples() {
    let suite = |roulette: &str| {
        let text = format!(
            r#"{{"name": "t", "seed": 3, "cases": [{{"name": "furnace",
            "scene": {{"furnace_sphere": {{"radius": 1.0, "le": 1.0, "albedo": 0.5}}}},
            "sensors": [{{"radiance_meter": {{"position": [0, 0, 0], "direction": [0, 0, 1]}}}}],
            "estimators": ["path_nee"], {roulette}
            "budget": {{"bias": {{"relative": 0.001, "power": 0.9, "max_samples": 4000000, "pilot_samples": 4096}}}},
            "alpha": 1e-4, "replicas": 4}}]}}"#
        );
        let s = ResolvedSuite::from_text(text, Path::new("t.json")).unwrap();
        report_json(&s, 2)["cases"][0].clone()
    };
    let tuned = suite(r#""roulette": {"on": {"survival": "efficient"}},"#);
    let fixed = suite("");
    let planned = |c: &serde_json::Value| c["bias_plan"]["samples"].as_u64().unwrap();
    assert!(
        planned(&tuned) * 10 < planned(&fixed),
        "{} vs {}",
        planned(&tuned),
        planned(&fixed)
    );
    assert_eq!(tuned["verdict"], "pass", "{tuned}");
    assert!(
        tuned["power"]["achieved"].as_f64().unwrap() >= 0.9,
        "{tuned}"
    );
}

/// Under the Sobol sampler too (each batch starts its replica's sequence at its first
/// sample, whichever thread or shard samples it): `suites/rqmc.json` at 1/16 of its
/// budget, merged from 3 shards, equals the unsharded run on 1 and 2 threads.
#[test]
fn quasi_random_shards_and_threads_change_nothing() {
    let text = std::fs::read_to_string("suites/rqmc.json")
        .unwrap()
        .replace("1048576", "65536");
    let s = ResolvedSuite::from_text(text, Path::new("rqmc.json")).unwrap();
    let whole = report_json(&s, 2);
    assert_eq!(
        whole,
        report_json(&s, 1),
        "the thread count changed a number"
    );
    assert!(whole["cases"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c["sampler"] == "sobol"));
    assert!(
        merged_report(&s, 3) == whole,
        "3 shards merged to a different report"
    );
}
