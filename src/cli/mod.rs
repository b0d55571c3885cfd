//! The `furnace` command line: parses arguments, turns the library's typed errors into
//! messages, and sets the exit code (0: every applicable case passed; 1: a case failed;
//! 2: bad input; 3: none failed but some were inconclusive; 130: interrupted by Ctrl-C
//! with no failure so far, partial report written).

mod bench;
mod check;
mod compare;
mod components;
mod export;
mod external;
mod list;
mod merge;
mod progress;
mod run;
mod threads;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, Parser)]
#[command(
    name = "furnace",
    version,
    about = "Verifies Monte Carlo light-transport estimators against closed-form answers and reports their statistics",
    after_help = "Example:\n  furnace run suites/quick.json        # writes reports/quick/report.{json,md} and plots\n  furnace list                         # scenes, sensors, estimators, what applies where"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// `I/N`: shard `I` (from 0) of `N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShardArg {
    pub index: u64,
    pub count: u64,
}

impl std::str::FromStr for ShardArg {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("{s:?} is not I/N with 0 ≤ I < N (e.g. 0/4 … 3/4)");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (u64, u64) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

/// What an inconclusive verdict does to the exit status.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Inconclusive {
    /// Exit 3 when nothing failed but something was inconclusive.
    #[default]
    Status,
    /// Count it as a pass (exit 0).
    Pass,
    /// Count it as a failure (exit 1).
    Fail,
}

/// A run-level correction on the command line.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum CorrectionArg {
    /// Holm's step-down Bonferroni (any dependence).
    #[default]
    Holm,
    /// Holm–Šidák (independent jobs).
    HolmSidak,
}

/// `--family-alpha` and `--correction` as a run-level family, checked.
pub(crate) fn run_family(
    alpha: Option<f64>,
    correction: CorrectionArg,
) -> Result<Option<crate::gate::RunFamily>, String> {
    let Some(alpha) = alpha else { return Ok(None) };
    if !(alpha > 0.0 && alpha < 1.0) {
        return Err(format!("--family-alpha {alpha} is outside (0, 1)"));
    }
    Ok(Some(crate::gate::RunFamily {
        alpha,
        correction: match correction {
            CorrectionArg::Holm => crate::gate::RunCorrection::Holm,
            CorrectionArg::HolmSidak => crate::gate::RunCorrection::HolmSidak,
        },
    }))
}

/// The exit status of a run with failures and inconclusive verdicts.
pub(crate) fn exit_status(failed: bool, inconclusive: bool, rule: Inconclusive) -> ExitCode {
    match (failed, inconclusive, rule) {
        (true, _, _) | (false, true, Inconclusive::Fail) => ExitCode::from(1),
        (false, true, Inconclusive::Status) => ExitCode::from(3),
        _ => ExitCode::SUCCESS,
    }
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Runs a suite: samples every case, judges it, writes the report and its plots.
    #[command(
        after_help = "Examples:\n  furnace run suites/quick.json\n  furnace run suites/standard.json --out /tmp/std --seed 7 --threads 2\n  furnace run suites/standard.json --shard 0/4   # writes reports/standard/shard-0-of-4/shard.json\n\nExit status: 0 every applicable case passed, 1 a case failed, 2 bad input, 3 none failed but some were inconclusive (see --inconclusive), 130 interrupted with no failure (a partial report is written)."
    )]
    Run {
        /// The suite file (JSON; see suites/suite.schema.json).
        suite: PathBuf,
        /// Output folder [default: reports/<suite name>/, or reports/<suite name>/shard-I-of-N/ with --shard].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Seed of every random stream, overriding the suite's.
        #[arg(long)]
        seed: Option<u64>,
        /// Worker threads [default: one per core]; the numbers do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Run only shard I of N (0 ≤ I < N) and write its batches to shard.json, for `furnace merge`.
        #[arg(long, value_name = "I/N")]
        shard: Option<ShardArg>,
        /// What an inconclusive verdict does to the exit status: `status` exits 3 when nothing failed, `pass` counts it as a pass, `fail` as a failure.
        #[arg(long, value_enum, default_value_t = Inconclusive::Status)]
        inconclusive: Inconclusive,
        /// A run-level family-wise α over every job (overrides the suite's `family`): the probability that a correct build fails any job.
        #[arg(long)]
        family_alpha: Option<f64>,
        /// The run-level correction with --family-alpha.
        #[arg(long, value_enum, default_value_t = CorrectionArg::Holm)]
        correction: CorrectionArg,
    },
    /// Merges the shards of a run into the report one unsharded run with the same seed gives.
    #[command(
        after_help = "Example:\n  furnace merge reports/standard/shard-*-of-4 --out reports/standard\n\nEach PART is a shard's output folder or its shard.json. Exit status as for `run`."
    )]
    Merge {
        /// Shard outputs (folders holding shard.json, or the files).
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        /// Output folder [default: reports/<suite name>/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// As for `run`.
        #[arg(long, value_enum, default_value_t = Inconclusive::Status)]
        inconclusive: Inconclusive,
        /// As for `run`.
        #[arg(long)]
        family_alpha: Option<f64>,
        /// As for `run`.
        #[arg(long, value_enum, default_value_t = CorrectionArg::Holm)]
        correction: CorrectionArg,
    },
    /// Lists the named scenes and their parameters, the sensors, the estimators, and which estimators apply where.
    #[command(after_help = "Example:\n  furnace list")]
    List,
    /// Tests independent estimates made by another program against a closed form.
    #[command(
        after_help = "Example:\n  my-renderer --spp 64 --runs 200 > estimates.txt\n  furnace check --expected 3.14159265 estimates.txt --alpha 1e-3\n\nFILE holds one estimate per line (# comments allowed) or a JSON array. A pass states its power against --bias; with less power than --power asks for the verdict is inconclusive. Exit status: 0 pass, 1 fail, 2 bad input, 3 inconclusive (see --inconclusive)."
    )]
    Check {
        /// The value the estimates' mean should be (e.g. a closed form from `furnace list`).
        #[arg(long, allow_negative_numbers = true)]
        expected: f64,
        /// The file of estimates.
        file: PathBuf,
        /// The test's false-positive rate.
        #[arg(long, default_value_t = 1e-4)]
        alpha: f64,
        /// The relative bias a pass claims to catch.
        #[arg(long, default_value_t = 0.005)]
        bias: f64,
        /// The power a pass must have against --bias.
        #[arg(long, default_value_t = 0.9)]
        power: f64,
        /// As for `run`.
        #[arg(long, value_enum, default_value_t = Inconclusive::Status)]
        inconclusive: Inconclusive,
    },
    /// Checks a shipped sampler (or a planted sibling) against its pdf: chi-square, ∫pdf = 1, pdf consistency.
    #[command(
        after_help = "Examples:\n  furnace check-sampler                        # lists the samplers\n  furnace check-sampler planted-half-domain     # fails; writes reports/components/planted-half-domain.svg\n\nExit status: 0 pass, 1 fail or inconclusive, 2 bad input."
    )]
    CheckSampler(components::ComponentArgs),
    /// Checks a shipped BSDF (or a planted sibling): sampling, value, pdf, energy, reciprocity, adjointness.
    #[command(
        after_help = "Examples:\n  furnace check-bsdf                                           # lists the BSDFs\n  furnace check-bsdf planted-adjoint-without-shading-factor --pictures /tmp/p\n\nExit status: 0 pass, 1 fail or inconclusive, 2 bad input."
    )]
    CheckBsdf(components::ComponentArgs),
    /// Runs a suite K times and appends each job's efficiency, estimate and CPU time to the suite's history.
    #[command(
        after_help = "Example:\n  furnace bench suites/quick.json --repeat 5   # appends to reports/history/quick.jsonl, writes reports/bench/quick/\n\nRepeat 1 runs at the suite's seed (its report is written), the others at seeds of their own; each job's samples are pooled and its CPU time per sample is averaged over the repeats. Exit status: 0 recorded (the gates' verdicts are recorded, not gated: use furnace run), 2 bad input or the history could not be appended to, 130 interrupted (nothing recorded)."
    )]
    Bench(bench::BenchCli),
    /// Compares two benchmark runs job by job: efficiency ratio with its interval, Welch's test of the estimates.
    #[command(
        after_help = "Examples:\n  furnace compare reports/bench/base reports/bench/head\n  furnace compare 8a2519a HEAD_COMMIT --history reports/history/quick.jsonl\n\nEach of BASE and NEW is a folder written by furnace bench (or its bench.jsonl), or a commit (≥ 4 characters) in the history file. Writes compare.md, compare.json and efficiency.svg (every commit of the history). Exit status: 0 no job slower and no estimate changed, 1 a job slower than --slower with significance or an estimate changed, 2 bad input (runs from different machines without --across-machines)."
    )]
    Compare(compare::CompareCli),
    /// Writes every case × sensor of a suite in a renderer's scene format, with the expected values and a manifest.
    #[command(
        after_help = "Examples:\n  furnace export suites/mitsuba.json --to mitsuba3      # writes exports/mitsuba-mitsuba3/\n  furnace export suites/mitsuba.json --to pbrt-v4 --out /tmp/pbrt\n\nWhat a format cannot say (a collimated beam, a radiance meter in pbrt-v4, …) is listed per case with the reason, in the output and in manifest.json. Exit status: 0 written, 2 bad input or nothing exportable."
    )]
    Export {
        /// The suite file.
        suite: PathBuf,
        /// The renderer's format.
        #[arg(long, value_enum)]
        to: export::FormatArg,
        /// Output folder [default: exports/<suite name>-<format>/].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Runs another renderer on a suite's exported scenes in independent chunks and judges the chunk means like furnace's estimators.
    #[command(
        after_help = "Examples:\n  scripts/mitsuba_venv.sh                                  # Mitsuba 3.9.1 into target/mitsuba-venv\n  furnace external suites/mitsuba.json --renderer mitsuba3 --integrator path --integrator ptracer\n  furnace external suites/mitsuba.json --renderer mitsuba3 --variant llvm_ad_rgb   # needs libLLVM >= 16\n  furnace external suites/mitsuba.json --command 'my-renderer {scene} --seed {seed} --spp {spp}' --format pbrt-v4\n\nOne chunk is one render of --spp samples per pixel with a seed of its own; its mean is one sample of the test, and the case's budget counts samples per pixel (⌈N/spp⌉ chunks). Mitsuba adds a pixel's samples in float32, off by at most (spp − 1)·2⁻²⁴ of the sum, so --spp is at most 65536 (default 1024: below 6.1e-5). The report is furnace run's, with the renderer's version; the exported scenes are kept in DIR/scenes/. Exit status as for `run`."
    )]
    External {
        /// The suite file.
        suite: PathBuf,
        /// The renderer, driven through its API.
        #[arg(long, value_enum)]
        renderer: Option<external::RendererArg>,
        /// Instead of --renderer: a command run once per chunk, `{scene}`, `{seed}` and `{spp}` replaced, printing one number per measurement.
        #[arg(long)]
        command: Option<String>,
        /// The scene format `{scene}` is in, with --command.
        #[arg(long, value_enum, default_value_t = export::FormatArg::PbrtV4)]
        format: export::FormatArg,
        /// Mitsuba's variant (`scalar_rgb` needs nothing else; `llvm_ad_rgb` needs libLLVM >= 16).
        #[arg(long, default_value = "scalar_rgb")]
        variant: String,
        /// Mitsuba integrators, each a job per case and sensor [default: path].
        #[arg(long, value_enum)]
        integrator: Vec<external::IntegratorArg>,
        /// Samples per pixel of one chunk, in [1, 65536].
        #[arg(long, default_value_t = 1024)]
        spp: u32,
        /// The Python with Mitsuba [default: $FURNACE_PYTHON, else target/mitsuba-venv/bin/python, else python3].
        #[arg(long)]
        python: Option<PathBuf>,
        /// Output folder [default: reports/<suite name>-mitsuba3-<variant>/, or reports/<suite name>-external/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Seed of every chunk's seed, overriding the suite's.
        #[arg(long)]
        seed: Option<u64>,
        /// As for `run`.
        #[arg(long, value_enum, default_value_t = Inconclusive::Status)]
        inconclusive: Inconclusive,
        /// As for `run`.
        #[arg(long)]
        family_alpha: Option<f64>,
        /// As for `run`.
        #[arg(long, value_enum, default_value_t = CorrectionArg::Holm)]
        correction: CorrectionArg,
    },
    /// Prints the JSON Schema of suite files (as committed in suites/suite.schema.json).
    #[command(after_help = "Example:\n  furnace schema > suites/suite.schema.json")]
    Schema,
}

/// Runs the command line; the binary's `main` is this. It bounds glibc's malloc arenas
/// under an address-space limit and, for `run` and `bench`, starts rayon's global pool
/// with `--threads` (see `src/cli/threads.rs`): call it once, first thing, from a
/// process's `main`.
pub fn main() -> ExitCode {
    threads::bound_malloc_arenas();
    let cli = Cli::parse();
    let pool = match &cli.command {
        Command::Run { threads, .. } => Some(*threads),
        Command::Bench(b) => Some(b.threads),
        _ => None,
    };
    if let Some(Err(e)) = pool.map(threads::start) {
        return bad_input(e);
    }
    match cli.command {
        Command::Run {
            suite,
            out,
            seed,
            threads: _,
            shard,
            inconclusive,
            family_alpha,
            correction,
        } => match run_family(family_alpha, correction) {
            Ok(family) => run::run(run::RunArgs {
                suite,
                out,
                seed,
                shard,
                inconclusive,
                family,
            }),
            Err(e) => bad_input(e),
        },
        Command::Merge {
            parts,
            out,
            inconclusive,
            family_alpha,
            correction,
        } => match run_family(family_alpha, correction) {
            Ok(family) => merge::merge(parts, out, inconclusive, family),
            Err(e) => bad_input(e),
        },
        Command::List => {
            print_out(&list::list());
            ExitCode::SUCCESS
        }
        Command::Check {
            expected,
            file,
            alpha,
            bias,
            power,
            inconclusive,
        } => check::check(
            expected,
            &file,
            alpha,
            crate::gate::Sensitivity {
                relative_bias: bias,
                power,
            },
            inconclusive,
        ),
        Command::CheckSampler(c) => components::check_sampler(c),
        Command::CheckBsdf(c) => components::check_bsdf(c),
        Command::Bench(b) => bench::bench(b.into()),
        Command::Compare(c) => compare::compare(c.into()),
        Command::Export { suite, to, out } => export::export(suite, to, out),
        Command::External {
            suite,
            renderer,
            command,
            format,
            variant,
            integrator,
            spp,
            python,
            out,
            seed,
            inconclusive,
            family_alpha,
            correction,
        } => match run_family(family_alpha, correction) {
            Ok(family) => external::external(external::ExternalArgs {
                suite,
                renderer,
                command,
                format,
                variant,
                integrators: integrator,
                spp,
                python,
                out,
                seed,
                inconclusive,
                family,
            }),
            Err(e) => bad_input(e),
        },
        Command::Schema => {
            print_out(&crate::suite::schema_text());
            ExitCode::SUCCESS
        }
    }
}

/// Exit status 2 with a message.
pub(crate) fn bad_input(message: impl std::fmt::Display) -> ExitCode {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "furnace: {message}");
    ExitCode::from(2)
}

/// Prints `text` to stdout. A closed stdout (`| head`, `| true`) ends printing quietly;
/// another error (`> /dev/full`) is said once on stderr. Never panics, and the exit
/// status is the command's, not the printing's.
pub(crate) fn print_out(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            let _ = writeln!(std::io::stderr(), "furnace: cannot print to stdout: {e}");
        }
    }
}

/// Claims `dir` for a report (or with `report` false, for single files), or the message
/// and exit status 2: done before any sampling.
pub(crate) fn claim(
    dir: &std::path::Path,
    report: bool,
) -> Result<crate::report::OutputFolder, ExitCode> {
    crate::report::OutputFolder::claim(dir, report).map_err(bad_input)
}

/// Writes `report` into the claimed folder, then prints its summary (so that a closed
/// stdout loses no report), and returns the run's exit status.
pub(crate) fn finish(
    report: &crate::report::Report,
    folder: &crate::report::OutputFolder,
    inconclusive: Inconclusive,
) -> ExitCode {
    let dir = folder.path();
    let files = match report.write(folder) {
        Ok(files) => files,
        Err(e) => {
            print_out(&report.summary());
            return bad_input(format!(
                "cannot write the report into {}: {e} (nothing there was changed)",
                dir.display()
            ));
        }
    };
    let plots = files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "svg"))
        .count();
    print_out(&format!(
        "{}report: {} and report.md, {plots} plots\n",
        report.summary(),
        dir.join("report.json").display()
    ));
    if report.tally.fail == 0 && report.partial {
        return ExitCode::from(130);
    }
    exit_status(
        report.tally.fail > 0,
        report.tally.inconclusive > 0,
        inconclusive,
    )
}
