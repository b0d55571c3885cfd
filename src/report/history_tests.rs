//! The history's pieces: dates, log-scale intervals, pooling, and the comparison's
//! verdicts on hand-made runs.

use super::compare::{compare, Change, CompareError, CompareOptions};
use super::history::*;
use crate::gate::Verdict;

#[test]
fn dates_are_civil_utc() {
    assert_eq!(iso_date(0), "1970-01-01T00:00:00Z");
    // Leap days and a century that is not a leap year (checked with Python's datetime).
    assert_eq!(iso_date(951_782_400), "2000-02-29T00:00:00Z");
    assert_eq!(iso_date(4_107_542_399), "2100-02-28T23:59:59Z");
    assert_eq!(iso_date(1_797_336_839), "2026-12-15T12:13:59Z");
}

/// One part with infinite degrees of freedom is the normal interval; one repeat (an
/// infinite variance) has none; few degrees of freedom widen it (t quantile).
#[test]
fn log_intervals_follow_satterthwaite() {
    let z = log_interval(&[(0.01, f64::INFINITY)], 0.05).unwrap();
    assert!((z - 1.959_963_985 * 0.1).abs() < 1e-8, "{z}");
    assert!(log_interval(&[(0.01, 4.0), (f64::INFINITY, 1.0)], 0.05).is_none());
    // Two equal parts of 4 degrees of freedom each: ν* = 8, t₀.₉₇₅(8) = 2.306004.
    let t = log_interval(&[(0.005, 4.0), (0.005, 4.0)], 0.05).unwrap();
    assert!((t - 2.306_004_135 * 0.1).abs() < 1e-7, "{t}");
}

fn job(estimator: &str, estimate: f64, std_error: f64, time: f64, spread: f64) -> JobStats {
    let variance = 0.5;
    let samples = 100_000;
    JobStats {
        case: "c".into(),
        sensor: "radiance_meter".into(),
        sensor_index: 0,
        estimator: estimator.into(),
        verdict: Verdict::Pass,
        samples,
        estimate,
        std_error,
        variance,
        variance_interval: None,
        log_variance_var: 4.0 / samples as f64,
        time_per_sample: time,
        time_spread: spread,
        times: vec![time - spread, time, time + spread],
        efficiency: Some(1.0 / (variance * time)),
        efficiency_interval: None,
    }
}

fn run(commit: &str, jobs: Vec<JobStats>) -> Run {
    Run {
        header: RunHeader {
            run: commit.into(),
            commit: commit.into(),
            dirty: false,
            date: iso_date(0),
            machine: Machine::this(2),
            suite: "s".into(),
            suite_digest: "d".into(),
            seed: 1,
            repeats: 3,
        },
        jobs,
    }
}

#[test]
fn verdicts_slower_faster_unchanged_and_estimate_changed() {
    let base = run(
        "base",
        vec![
            job("a", 1.0, 0.002, 1e-6, 1e-8),
            job("b", 1.0, 0.002, 1e-6, 1e-8),
            job("c", 1.0, 0.002, 1e-6, 1e-8),
            job("d", 1.0, 0.002, 1e-6, 1e-8),
        ],
    );
    let new = run(
        "new",
        vec![
            job("a", 1.0, 0.002, 1.5e-6, 1.5e-8),
            job("b", 1.0, 0.002, 0.5e-6, 0.5e-8),
            job("c", 1.0, 0.002, 1.05e-6, 1e-8),
            job("d", 1.02, 0.002, 1e-6, 1e-8),
        ],
    );
    let c = compare(&base, &new, &CompareOptions::default()).unwrap();
    let changes: Vec<Change> = c.jobs.iter().map(|j| j.change).collect();
    assert_eq!(
        changes,
        [
            Change::Slower,
            Change::Faster,
            Change::Unchanged,
            Change::EstimateChanged
        ],
        "{c:#?}"
    );
    assert!(c.regressed());
    assert!((c.jobs[0].ratio.unwrap() - 1.0 / 1.5).abs() < 1e-12);
    let md = c.markdown(None);
    assert!(
        md.contains("| estimate changed |") && md.contains("## Method"),
        "{md}"
    );
    // A 5 % change is under the threshold: never slower, however tight its interval.
    let tight = run("t", vec![job("c", 1.0, 0.002, 1.05e-6, 1e-12)]);
    let one = run("o", vec![job("c", 1.0, 0.002, 1e-6, 1e-12)]);
    assert_eq!(
        compare(&one, &tight, &CompareOptions::default())
            .unwrap()
            .jobs[0]
            .change,
        Change::Unchanged
    );
}

#[test]
fn bad_options_and_other_machines_are_refused() {
    let a = run("a", vec![job("a", 1.0, 0.002, 1e-6, 1e-8)]);
    let mut b = a.clone();
    let bad = |slower, alpha| CompareOptions {
        slower,
        alpha,
        ..CompareOptions::default()
    };
    assert_eq!(
        compare(&a, &b, &bad(1.0, 0.01)),
        Err(CompareError::Threshold(1.0))
    );
    assert_eq!(
        compare(&a, &b, &bad(1.1, 0.0)),
        Err(CompareError::Alpha(0.0))
    );
    b.header.machine.cpu = "another".into();
    assert!(matches!(
        compare(&a, &b, &CompareOptions::default()),
        Err(CompareError::Machines(m)) if m.contains("cpu")
    ));
    let across = CompareOptions {
        across_machines: true,
        ..CompareOptions::default()
    };
    let c = compare(&a, &b, &across).unwrap();
    assert!(c.warnings.iter().any(|w| w.contains("different machines")));
    let other = run("x", vec![job("z", 1.0, 0.002, 1e-6, 1e-8)]);
    assert_eq!(
        compare(&a, &other, &CompareOptions::default()),
        Err(CompareError::Disjoint)
    );
}

/// The lines of a run read back as the run; an unreadable line between runs is skipped.
#[test]
fn lines_round_trip_and_bad_lines_are_skipped() {
    let a = run(
        "aaaa",
        vec![
            job("a", 1.0, 0.002, 1e-6, 1e-8),
            job("b", 2.0, 0.1, 2e-6, 0.0),
        ],
    );
    let b = run("bbbb", vec![job("a", 1.5, 0.002, 1e-6, 1e-8)]);
    let mut text = String::from_utf8(a.lines().unwrap()).unwrap();
    text.push_str("{not json\n");
    text.push_str(&String::from_utf8(b.lines().unwrap()).unwrap());
    let h = History::parse(&text);
    assert_eq!(h.runs, vec![a, b.clone()]);
    assert_eq!(h.warnings.len(), 1, "{:?}", h.warnings);
    assert_eq!(h.at_commit("bbbb"), Some(&b));
    assert_eq!(h.at_commit("bb"), None, "a prefix needs 4 characters");
}
