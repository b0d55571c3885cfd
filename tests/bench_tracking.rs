//! Benchmark tracking: `furnace bench` records and `furnace compare` verdicts.
//!
//! - Two benchmarks of the same build compare as unchanged (false-alarm rate measured
//!   over seeds); a planted 1.5× slowdown is flagged slower; a planted 1 % bias is
//!   flagged as an estimate change though its own gate passes at the suite's budget.
//! - The history file keeps every earlier line through a torn write, Ctrl-C, a kill and
//!   a full disk.
//!
//! The timing tests measure CPU time (`CLOCK_THREAD_CPUTIME_ID`), which other processes
//! on the machine do not add to; the thresholds are the defaults of `furnace compare`.

mod common;

use common::*;
use furnace::report::compare::{compare, Change, CompareOptions};
use furnace::report::history::{append, History, Machine, Run, RunHeader};
use furnace::runner::seed;
use furnace::suite::{fnv1a_hex, run_suite, Quiet, ResolvedSuite, RunOptions};
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// Three path tracers in a furnace sphere, 100 000 samples a job.
const SPHERE: &str = include_str!("bench/sphere.json");
const DISK: &str = include_str!("bench/disk.json");

/// Repeats per benchmark (the CLI's default).
const REPEATS: u32 = 5;

/// Repeats of the slowdown test's two benchmarks. This machine (a VM on a shared host)
/// has load changes that slow a stretch of 3 of 5 consecutive repeats by 15–20 % (seen
/// in fresh-clone CI runs: base 476 477 555 567 574 ns, the interleaved twin's 728 727
/// 764 729 869), which moves a median of five and widens the interval past the
/// slowdown threshold; a median of nine survives four such repeats.
const SLOWDOWN_REPEATS: u32 = 9;

/// Held by every test here that times or loads the cores, so that one test's sampling
/// (or its subprocess) does not slow another's timed batches: they run one at a time.
static CORES: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn cores() -> std::sync::MutexGuard<'static, ()> {
    CORES.lock().unwrap_or_else(|e| e.into_inner())
}

/// `SPHERE` with `path_bsdf` replaced by `estimator` (at the same place, so the same
/// seeds: the runs share their random streams).
fn with(estimator: &str) -> String {
    SPHERE.replace("\"path_bsdf\",", &format!("\"{estimator}\","))
}

/// A benchmark of `text` at first seed `seed`, as `furnace bench` makes it.
fn bench(text: &str, seed0: u64, commit: &str) -> Run {
    benches(&[(text, seed0, commit)]).remove(0)
}

/// Benchmarks of several builds (suite texts here) whose repeats take turns (repeat 1
/// of each, then repeat 2 of each, …), as two builds benchmarked in turns on one
/// runner: a change of the machine's load mid-way then slows both alike.
fn benches(which: &[(&str, u64, &str)]) -> Vec<Run> {
    benches_repeated(which, REPEATS)
}

/// [`benches`] with `repeats` repeats each.
fn benches_repeated(which: &[(&str, u64, &str)], repeats: u32) -> Vec<Run> {
    let suites: Vec<ResolvedSuite> = which
        .iter()
        .map(|(text, ..)| {
            ResolvedSuite::from_text((*text).to_owned(), Path::new("sphere.json")).unwrap()
        })
        .collect();
    let stop = AtomicBool::new(false);
    let mut runs: Vec<Vec<_>> = vec![Vec::new(); which.len()];
    for k in 0..repeats {
        for (i, (suite, (_, seed0, _))) in suites.iter().zip(which).enumerate() {
            let options = RunOptions {
                seed: seed::repeat(*seed0, k),
                stop: &stop,
                family: None,
            };
            runs[i].push(run_suite(suite, &options, &Quiet).unwrap());
        }
    }
    suites
        .iter()
        .zip(which)
        .zip(&runs)
        .map(|((suite, (_, seed0, commit)), outcomes)| {
            let header = RunHeader {
                run: format!("{commit}-{seed0}"),
                commit: (*commit).into(),
                dirty: false,
                date: "2026-12-15T00:00:00Z".into(),
                machine: Machine::this(rayon::current_num_threads()),
                suite: suite.suite.name.clone(),
                suite_digest: fnv1a_hex(suite.text.as_bytes()),
                seed: *seed0,
                repeats,
            };
            Run::from_repeats(header, outcomes)
        })
        .collect()
}

fn pairing(base: &str, new: &str) -> CompareOptions {
    CompareOptions {
        pairs: vec![(base.into(), new.into())],
        ..CompareOptions::default()
    }
}

/// Two benchmarks of the same build, at independent seeds (so that Welch's test is
/// exercised too) and at the same seed (what a CI job does), compare as unchanged at
/// the default threshold; the false-alarm rate is printed. Allowed: one flagged pair of
/// eight (the tests' own rate is ≤ 2 % per pair for the estimates; timing alarms need a
/// significant 10 % change).
#[test]
fn the_same_build_compares_unchanged_over_seeds() {
    let _cores = cores();
    let pairs = 8;
    let mut flagged = Vec::new();
    let mut jobs = 0;
    for i in 0..pairs {
        let a = bench(SPHERE, 100 + i, "same");
        let b = bench(SPHERE, if i % 2 == 0 { 200 + i } else { 100 + i }, "same");
        let c = compare(&a, &b, &CompareOptions::default()).unwrap();
        assert_eq!(c.jobs.len(), 3, "{c:?}");
        jobs += c.jobs.len();
        if i % 2 == 1 {
            for j in &c.jobs {
                assert_eq!(j.base_estimate, j.new_estimate, "same seed, same bits");
                assert_eq!(j.t, 0.0);
            }
        }
        for j in &c.jobs {
            if j.change != Change::Unchanged {
                flagged.push(format!(
                    "pair {i}: {} {} ratio {:?} {:?}",
                    j.job, j.change, j.ratio, j.interval
                ));
            }
        }
    }
    eprintln!(
        "same build: {} of {jobs} job comparisons ({pairs} pairs) flagged: {flagged:?}",
        flagged.len()
    );
    assert!(flagged.len() <= 1, "{flagged:#?}");
}

/// The planted slowdown (1.5 × the work per sample, estimates bit-identical) is flagged
/// slower, with a ratio near 1/1.5; the other jobs stay unchanged.
#[test]
fn a_planted_slowdown_is_flagged_slower() {
    let _cores = cores();
    let slow = with("planted_slowdown");
    let mut runs = benches_repeated(&[(SPHERE, 7, "base"), (&slow, 7, "slow")], SLOWDOWN_REPEATS);
    let (base, new) = (runs.remove(0), runs.remove(0));
    let c = compare(&base, &new, &pairing("path_bsdf", "planted_slowdown")).unwrap();
    eprintln!("{}", c.table());
    for (what, run) in [("base", &base), ("slow", &new)] {
        let times: Vec<String> = run.jobs[0]
            .times
            .iter()
            .map(|t| format!("{:.0}", t * 1e9))
            .collect();
        eprintln!(
            "{what} {} CPU ns per sample, repeats: {}",
            run.jobs[0].estimator,
            times.join(" ")
        );
    }
    let slow = c
        .jobs
        .iter()
        .find(|j| j.job.ends_with("path_bsdf"))
        .unwrap();
    assert_eq!(slow.paired_with.as_deref(), Some("planted_slowdown"));
    assert_eq!(
        slow.base_estimate, slow.new_estimate,
        "only the time changes"
    );
    assert_eq!(slow.change, Change::Slower, "{slow:?}");
    let r = slow.ratio.unwrap();
    assert!(
        (0.5..0.8).contains(&r),
        "efficiency ratio {r}, expected ≈ 0.67"
    );
    assert!(c.regressed());
    for j in c.jobs.iter().filter(|j| !j.job.ends_with("path_bsdf")) {
        assert_ne!(j.change, Change::EstimateChanged, "{j:?}");
        assert_ne!(j.change, Change::Slower, "{j:?}");
    }
}

/// A bias of −0.98 % (`planted_pdf_off_by_1_percent`) passes its own gate at the suite's
/// seed and budget (the case claims 5 %), and `furnace compare` flags it as an estimate
/// change at every seed tried. The gate's pass rate over the seeds is printed.
#[test]
fn a_planted_one_percent_bias_changes_the_estimate_though_its_gate_passes() {
    let _cores = cores();
    // Under a disk light, not in the furnace sphere: see bench/disk.json.
    let biased = DISK.replace("\"path_bsdf\",", "\"planted_pdf_off_by_1_percent\",");
    assert_ne!(biased, DISK);
    let mut gate_passed = Vec::new();
    for s in 1..=4 {
        let base = bench(DISK, s, "base");
        let new = bench(&biased, s, "biased");
        let own = new
            .jobs
            .iter()
            .find(|j| j.estimator.starts_with("planted"))
            .unwrap();
        gate_passed.push(own.verdict == furnace::gate::Verdict::Pass);
        let c = compare(
            &base,
            &new,
            &pairing("path_bsdf", "planted_pdf_off_by_1_percent"),
        )
        .unwrap();
        let j = c
            .jobs
            .iter()
            .find(|j| j.job.ends_with("path_bsdf"))
            .unwrap();
        let shift = j.new_estimate / j.base_estimate - 1.0;
        assert!((-0.013..-0.007).contains(&shift), "shift {shift}");
        assert_eq!(j.change, Change::EstimateChanged, "seed {s}: {j:?}");
        assert!(c.regressed());
        for o in c.jobs.iter().filter(|o| !o.job.ends_with("path_bsdf")) {
            assert_ne!(o.change, Change::EstimateChanged, "{o:?}");
        }
    }
    eprintln!("the biased estimator's own gate passed at seeds 1..=4: {gate_passed:?}");
    assert!(gate_passed[0], "at the suite's seed (1) its gate passes");
}

/// A torn last line and a run with a line missing are skipped, the lines before kept;
/// an append after a torn line starts on a line of its own.
#[test]
fn the_reader_skips_torn_and_partial_runs_and_keeps_earlier_lines() {
    let _cores = cores();
    let dir = scratch("history-torn");
    let path = dir.join("h.jsonl");
    let one = bench(SPHERE, 3, "aaaa0001");
    append(&path, &one).unwrap();
    let good = std::fs::read(&path).unwrap();
    // A crash in the middle of the next append: half of its first line.
    let two = Run {
        header: RunHeader {
            run: "second".into(),
            commit: "aaaa0002".into(),
            ..one.header.clone()
        },
        ..one.clone()
    };
    let lines = two.lines().unwrap();
    let mut torn = good.clone();
    torn.extend_from_slice(&lines[..lines.len() / 5]);
    std::fs::write(&path, &torn).unwrap();
    let h = History::read(&path).unwrap();
    assert_eq!(h.runs, vec![one.clone()]);
    assert!(
        h.warnings.iter().any(|w| w.contains("torn")),
        "{:?}",
        h.warnings
    );
    // The next append starts on a new line: the fragment is one unreadable line.
    append(&path, &two).unwrap();
    let h = History::read(&path).unwrap();
    assert_eq!(h.runs.len(), 2, "{:?}", h.warnings);
    assert_eq!(h.runs[0], one);
    assert_eq!(h.runs[1].header.commit, "aaaa0002");
    assert!(std::fs::read(&path).unwrap().starts_with(&good));
    // A run with a line missing (lines of a run written by hand out of order).
    let text = String::from_utf8(lines).unwrap();
    let mut kept: Vec<&str> = text.lines().collect();
    kept.remove(1);
    let h = History::parse(&format!(
        "{}\n{}\n",
        String::from_utf8(good).unwrap().trim_end(),
        kept.join("\n")
    ));
    assert_eq!(h.runs, vec![one]);
    assert!(
        h.warnings.iter().any(|w| w.contains("ignored")),
        "{:?}",
        h.warnings
    );
}

/// The bench suite with a larger budget, so that a signal arrives mid-run.
fn long_suite() -> String {
    SPHERE.replace("\"samples\": 100000", "\"samples\": 4000000")
}

/// Ctrl-C (SIGINT) in the middle of `furnace bench` records nothing (exit 130), and a kill
/// (SIGKILL) at any moment leaves the earlier lines as they were.
#[test]
fn ctrl_c_or_a_kill_mid_run_leaves_the_history_intact() {
    let _cores = cores();
    let dir = scratch("history-signal");
    file(&dir, "sphere.json", SPHERE);
    file(&dir, "long.json", &long_suite());
    let history = "reports/history/bench-sphere.jsonl";
    let o = furnace(
        &dir,
        &[
            "bench",
            "sphere.json",
            "--commit",
            "cafe0001",
            "--repeat",
            "2",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let before = std::fs::read(dir.join(history)).unwrap();
    assert_eq!(
        History::parse(&String::from_utf8_lossy(&before)).runs.len(),
        1
    );
    for (signal, after_ms) in [("-INT", 700), ("-KILL", 300), ("-KILL", 900)] {
        let child = std::process::Command::new(env!("CARGO_BIN_EXE_furnace"))
            .args([
                "bench",
                "long.json",
                "--commit",
                "cafe0002",
                "--repeat",
                "2",
            ])
            .current_dir(&dir)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(after_ms));
        let killed = std::process::Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let o = child.wait_with_output().unwrap();
        if signal == "-INT" {
            assert_eq!(o.status.code(), Some(130), "{}{}", stdout(&o), stderr(&o));
            assert!(
                stdout(&o).contains("nothing was recorded"),
                "{}",
                stdout(&o)
            );
        }
        let now = std::fs::read(dir.join(history)).unwrap();
        assert_eq!(now, before, "after {signal} at {after_ms} ms");
    }
}

/// A full disk (here a file-size limit, `ulimit -f`, that the append crosses): the short
/// write is cut back off, the command exits 2 and says so, and the file is byte for byte
/// what it was.
#[test]
fn a_full_disk_loses_no_line_and_leaves_no_fragment() {
    let _cores = cores();
    let dir = scratch("history-full");
    file(&dir, "sphere.json", SPHERE);
    let history = dir.join("h.jsonl");
    // Fill the history to just under 64 KiB with whole runs.
    let run = bench(SPHERE, 5, "beef0001");
    let line = run.lines().unwrap();
    let mut text = Vec::new();
    while text.len() + line.len() < 64 * 1024 - 200 {
        text.extend_from_slice(&line);
    }
    std::fs::write(&history, &text).unwrap();
    // The limit just above the file: less than 1 KiB is left, less than any run's lines
    // (≈ 0.9 KiB a job), so the append crosses it whatever the lines' lengths (whole runs
    // of the fill alone can leave a run's length free, which a 2-repeat run's shorter
    // lines may fit into).
    let blocks = text.len() / 1024 + 1;
    let command = format!(
        "ulimit -f {blocks} && exec '{}' bench sphere.json --commit beef0002 --repeat 2 --history h.jsonl",
        env!("CARGO_BIN_EXE_furnace")
    );
    let o = std::process::Command::new("bash")
        .args(["-c", &command])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}{}", stdout(&o), stderr(&o));
    assert!(
        stderr(&o).contains("the history was not appended to"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read(&history).unwrap(),
        text,
        "the file is as it was"
    );
    let h = History::read(&history).unwrap();
    assert!(
        h.warnings.is_empty() && !h.runs.is_empty(),
        "{:?}",
        h.warnings
    );
}

/// `furnace compare` of two `furnace bench` folders and of two commits of the history:
/// the table, `compare.md` with its method, the plot over the history's three commits,
/// exit 0 for the same build and 1 for a moved estimate (the planted 1 % bias: what the
/// timing does there varies with the machine's load, the estimate does not); runs from
/// different machines are refused unless `--across-machines`.
#[test]
fn compare_writes_its_table_markdown_and_plot_and_exits_1_on_a_change() {
    let _cores = cores();
    let dir = scratch("compare-cli");
    file(&dir, "sphere.json", SPHERE);
    file(&dir, "biased.json", &with("planted_pdf_off_by_1_percent"));
    for (suite, commit, out) in [
        ("sphere.json", "abcd0001", "base"),
        ("sphere.json", "abcd0002", "same"),
        ("biased.json", "abcd0003", "biased"),
    ] {
        let o = furnace(&dir, &["bench", suite, "--commit", commit, "--out", out]);
        assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    }
    let o = furnace(&dir, &["compare", "base", "same", "--out", "c1"]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("3 unchanged"), "{}", stdout(&o));
    let o = furnace(
        &dir,
        &[
            "compare",
            "abcd0001",
            "abcd0003",
            "--pair",
            "path_bsdf=planted_pdf_off_by_1_percent",
            "--out",
            "c2",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("estimate changed"), "{}", stdout(&o));
    let md = std::fs::read_to_string(dir.join("c2/compare.md")).unwrap();
    assert!(md.contains("delta method") && md.contains("Welch"), "{md}");
    let svg = std::fs::read_to_string(dir.join("c2/efficiency.svg")).unwrap();
    for c in ["abcd0001", "abcd0002", "abcd0003"] {
        assert!(svg.contains(c), "{c} missing from the plot");
    }
    // Another machine: refused, then compared with a warning.
    let moved = std::fs::read_to_string(dir.join("same/bench.jsonl"))
        .unwrap()
        .replace("\"threads\":", "\"threads\":1000");
    file(&dir, "moved.jsonl", &moved);
    let o = furnace(&dir, &["compare", "base", "moved.jsonl", "--out", "c3"]);
    assert_eq!(o.status.code(), Some(2), "{}{}", stdout(&o), stderr(&o));
    assert!(stderr(&o).contains("different machines"), "{}", stderr(&o));
    let o = furnace(
        &dir,
        &[
            "compare",
            "base",
            "moved.jsonl",
            "--across-machines",
            "--out",
            "c3",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(
        stdout(&o).contains("warning: timed on different machines"),
        "{}",
        stdout(&o)
    );
}

/// `bench` and `compare` document themselves with an example, and bad input exits 2.
#[test]
fn bench_and_compare_have_help_and_refuse_bad_input() {
    let _cores = cores();
    let dir = scratch("bench-help");
    for cmd in ["bench", "compare"] {
        let o = furnace(&dir, &[cmd, "--help"]);
        assert_eq!(o.status.code(), Some(0), "{cmd}");
        assert!(stdout(&o).contains("Example"), "`furnace {cmd} --help`");
    }
    file(&dir, "sphere.json", SPHERE);
    let o = furnace(
        &dir,
        &["bench", "sphere.json", "--repeat", "1", "--commit", "x"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--repeat 1 is outside [2, 1000]"),
        "{}",
        stderr(&o)
    );
    let o = furnace(
        &dir,
        &["compare", "nowhere", "else", "--history", "none.jsonl"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("none.jsonl"), "{}", stderr(&o));
    let o = furnace(&dir, &["compare", "a", "b", "--pair", "path_bsdf"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("BASE_ESTIMATOR=NEW_ESTIMATOR"),
        "{}",
        stderr(&o)
    );
}
