//! `furnace bench`: a suite run `K` times (the suite's seed, then seeds of their own),
//! each job's estimate, variance and CPU time per sample pooled into one history run,
//! appended to `reports/history/<suite>.jsonl` and written beside the report of the
//! first repeat.

use super::progress::Bar;
use super::run::stop_flag;
use super::{bad_input, claim, print_out};
use crate::report::fmt_seconds;
use crate::report::history::{append, git_commit, iso_date, Machine, Run, RunHeader};
use crate::report::{fmt_number, plain_text, Report};
use crate::runner::seed;
use crate::suite::{fnv1a_hex, planned_samples, run_suite, ResolvedSuite, RunOptions};
use std::path::PathBuf;
use std::process::ExitCode;

pub struct BenchArgs {
    pub suite: PathBuf,
    pub repeat: u32,
    pub out: Option<PathBuf>,
    pub history: Option<PathBuf>,
    pub no_history: bool,
    pub commit: Option<String>,
    pub seed: Option<u64>,
}

/// The most timing repeats.
pub const MAX_REPEATS: u32 = 1000;

pub fn bench(args: BenchArgs) -> ExitCode {
    if !(2..=MAX_REPEATS).contains(&args.repeat) {
        return bad_input(format!(
            "--repeat {} is outside [2, {MAX_REPEATS}]: the time's spread needs two repeats",
            args.repeat
        ));
    }
    let suite = match ResolvedSuite::load(&args.suite) {
        Ok(s) => s,
        Err(e) => return bad_input(e),
    };
    let (commit, dirty) = match (&args.commit, git_commit()) {
        (Some(c), _) if !c.trim().is_empty() => (c.trim().to_owned(), false),
        (Some(_), _) => return bad_input("--commit is empty"),
        (None, Some(c)) => c,
        (None, None) => {
            return bad_input(
                "not in a git repository (or git is missing): name the commit with --commit",
            )
        }
    };
    let name = suite.suite.name.clone();
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("reports").join("bench").join(&name));
    let history = (!args.no_history).then(|| {
        args.history
            .clone()
            .unwrap_or_else(|| PathBuf::from("reports/history").join(format!("{name}.jsonl")))
    });
    let folder = match claim(&dir, true) {
        Ok(f) => f,
        Err(code) => return code,
    };
    let seed0 = args.seed.unwrap_or(suite.suite.seed);
    let stop = stop_flag();
    let seeds: Vec<u64> = (0..args.repeat).map(|k| seed::repeat(seed0, k)).collect();
    let total: u64 = seeds
        .iter()
        .map(|&s| planned_samples(&suite, s, None))
        .fold(0, u64::saturating_add);
    let bar = Bar::new(total);
    let mut runs = Vec::new();
    for &s in &seeds {
        let options = RunOptions {
            seed: s,
            stop: &stop,
            family: None,
        };
        match run_suite(&suite, &options, &bar) {
            Ok(r) if r.interrupted => {
                bar.finish();
                print_out("interrupted: nothing was recorded (the history is as it was)\n");
                return ExitCode::from(130);
            }
            Ok(r) => runs.push(r),
            Err(e) => {
                bar.finish();
                return bad_input(e);
            }
        }
    }
    bar.finish();
    let unix = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let header = RunHeader {
        run: format!(
            "{unix}-{}-{:08x}",
            std::process::id(),
            seed::mix(unix ^ seed0) as u32
        ),
        commit,
        dirty,
        date: iso_date(unix),
        machine: Machine::this(rayon::current_num_threads()),
        suite: name,
        suite_digest: fnv1a_hex(suite.text.as_bytes()),
        seed: seed0,
        repeats: args.repeat,
    };
    let run = Run::from_repeats(header, &runs);
    let lines = match run.lines() {
        Ok(l) => l,
        Err(e) => return bad_input(e),
    };
    let report = Report::new(&suite, &runs[0]);
    let mut files = match report.files() {
        Ok(f) => f,
        Err(e) => return bad_input(format!("cannot make the report: {e}")),
    };
    files.push(("bench.jsonl".into(), lines));
    if let Err(e) = folder.commit(&files) {
        return bad_input(format!(
            "cannot write the report into {}: {e} (nothing there was changed, nothing was recorded)",
            dir.display()
        ));
    }
    let mut text = table(&run);
    text.push_str(&format!(
        "report (seed {seed0}): {}; this run's records: {}\n",
        dir.join("report.md").display(),
        dir.join("bench.jsonl").display()
    ));
    if let Some(path) = &history {
        if let Err(e) = append(path, &run) {
            print_out(&text);
            return bad_input(format!("the history was not appended to: {e}"));
        }
        text.push_str(&format!(
            "appended {} jobs of commit {} to {}\n",
            run.jobs.len(),
            run.label(),
            path.display()
        ));
    }
    print_out(&text);
    ExitCode::SUCCESS
}

/// The summary printed after a benchmark: per job, the efficiency and its interval, the
/// CPU time per sample and its spread over the repeats.
fn table(run: &Run) -> String {
    let mut out = format!(
        "benchmark of {} at {} ({} repeats, {} threads):\n",
        run.header.suite,
        run.label(),
        run.header.repeats,
        run.header.machine.threads
    );
    for j in &run.jobs {
        let interval = j.efficiency_interval.map_or("—".into(), |[lo, hi]| {
            format!("[{}, {}]", fmt_number(Some(lo), 3), fmt_number(Some(hi), 3))
        });
        out.push_str(&format!(
            "  {:<60} efficiency {:>9} {:<22} t {} ± {}  ({})\n",
            plain_text(&j.key()),
            fmt_number(j.efficiency, 3),
            interval,
            fmt_seconds(Some(j.time_per_sample)),
            fmt_seconds(Some(j.time_spread)),
            j.verdict
        ));
    }
    out
}

/// `furnace bench`'s arguments.
#[derive(Debug, clap::Args)]
pub struct BenchCli {
    /// The suite file.
    suite: PathBuf,
    /// Timing repeats K (≥ 2): the time per sample's spread comes from them.
    #[arg(long, default_value_t = 5)]
    repeat: u32,
    /// Output folder for the first repeat's report and this run's bench.jsonl [default: reports/bench/<suite name>/].
    #[arg(long)]
    out: Option<PathBuf>,
    /// The history file appended to [default: reports/history/<suite name>.jsonl].
    #[arg(long)]
    history: Option<PathBuf>,
    /// Append to no history (the output folder's bench.jsonl only).
    #[arg(long, conflicts_with = "history")]
    no_history: bool,
    /// The commit benchmarked [default: git's HEAD, `+` marks a dirty work tree].
    #[arg(long)]
    commit: Option<String>,
    /// Seed of the first repeat, overriding the suite's.
    #[arg(long)]
    seed: Option<u64>,
    /// Worker threads [default: one per core]; part of the machine fingerprint.
    #[arg(long)]
    pub(super) threads: Option<usize>,
}

impl From<BenchCli> for BenchArgs {
    fn from(c: BenchCli) -> Self {
        Self {
            suite: c.suite,
            repeat: c.repeat,
            out: c.out,
            history: c.history,
            no_history: c.no_history,
            commit: c.commit,
            seed: c.seed,
        }
    }
}
