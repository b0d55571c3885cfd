//! `furnace run`: a whole suite, or one shard of it.

use super::progress::Bar;
use super::{bad_input, claim, finish, print_out, Inconclusive, ShardArg};
use crate::report::Report;
use crate::runner::Shard;
use crate::study::JobPlan;
use crate::suite::{jobs, planned_samples, run_shard, run_suite, ResolvedSuite, RunOptions};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

pub struct RunArgs {
    pub suite: PathBuf,
    pub out: Option<PathBuf>,
    pub seed: Option<u64>,
    pub shard: Option<ShardArg>,
    pub inconclusive: Inconclusive,
    pub family: Option<crate::gate::RunFamily>,
}

/// The flag Ctrl-C (SIGINT), SIGTERM and SIGHUP set: sampling stops between batches and
/// what finished is reported. A second signal exits at once, unless the report is being
/// moved into place (then the move finishes first, so no temporary is left behind).
pub(crate) fn stop_flag() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let _ = ctrlc::set_handler(move || {
        use std::io::Write;
        if flag.swap(true, Ordering::SeqCst) {
            if crate::report::committing() {
                let _ = writeln!(
                    std::io::stderr(),
                    "\nfurnace: the report is being moved into place; quitting when it is"
                );
                while crate::report::committing() {
                    std::thread::sleep(std::time::Duration::from_millis(10));
                }
            }
            std::process::exit(130);
        }
        let _ = writeln!(std::io::stderr(), "\nfurnace: interrupted; abandoning the batches in flight and writing a partial report of the finished ones (Ctrl-C again to quit now)");
    });
    stop
}

pub fn run(args: RunArgs) -> ExitCode {
    let suite = match ResolvedSuite::load(&args.suite) {
        Ok(s) => s,
        Err(e) => return bad_input(e),
    };
    let seed = args.seed.unwrap_or(suite.suite.seed);
    let base = PathBuf::from("reports").join(&suite.suite.name);
    let dir = match (&args.out, args.shard) {
        (Some(out), _) => out.clone(),
        (None, None) => base.clone(),
        (None, Some(ShardArg { index, count })) => base.join(format!("shard-{index}-of-{count}")),
    };
    if let Some(ShardArg { index, count }) = args.shard {
        let bytes = shard_memory(&suite, seed, Shard { index, count });
        if bytes > MAX_SHARD_MEMORY {
            return bad_input(format!(
                "shard {index} of {count} of {} would keep ≈ {:.1} GiB of batch records in memory (with their JSON), over the limit of {} GiB: cut the run into more shards (≈ {} or more), or give the cases a larger batch_size",
                args.suite.display(),
                bytes as f64 / (1u64 << 30) as f64,
                MAX_SHARD_MEMORY >> 30,
                (bytes as u128 * count as u128).div_ceil(MAX_SHARD_MEMORY as u128)
            ));
        }
    }
    // Every problem with the output folder is found before any sampling.
    let folder = match claim(&dir, args.shard.is_none()) {
        Ok(f) => f,
        Err(code) => return code,
    };
    let stop = stop_flag();
    let options = RunOptions {
        seed,
        stop: &stop,
        family: args.family,
    };
    match args.shard {
        None => {
            let bar = Bar::new(planned_samples(&suite, seed, None));
            let run = run_suite(&suite, &options, &bar);
            bar.finish();
            let run = match run {
                Ok(r) => r,
                Err(e) => return bad_input(e),
            };
            finish(&Report::new(&suite, &run), &folder, args.inconclusive)
        }
        Some(ShardArg { index, count }) => {
            let shard = Shard { index, count };
            let bar = Bar::new(planned_samples(&suite, seed, Some(shard)));
            let file = run_shard(&suite, shard, &options, &bar);
            bar.finish();
            let mut file = match file {
                Ok(f) => f,
                Err(e) => return bad_input(e),
            };
            file.seal();
            let json = match serde_json::to_vec(&file) {
                Ok(j) => j,
                Err(e) => return bad_input(e),
            };
            let path = match folder.write_file("shard.json", &json) {
                Ok(p) => p,
                Err(e) => {
                    return bad_input(format!(
                        "cannot write {}: {e}",
                        dir.join("shard.json").display()
                    ))
                }
            };
            let batches: usize = file
                .jobs
                .iter()
                .flat_map(|j| j.replicas.iter())
                .map(|r| r.len())
                .sum();
            print_out(&format!(
                "shard {index} of {count}: {} jobs, {batches} batches in {:.1} s → {}\n",
                file.jobs.len(),
                file.seconds,
                path.display()
            ));
            if file.partial {
                print_out(
                    "interrupted: this shard is partial and cannot be merged; run it again\n",
                );
                return ExitCode::from(130);
            }
            print_out(&merge_hint(args.out.as_deref(), &base, count));
            ExitCode::SUCCESS
        }
    }
}

/// How to merge the shards once all have run: the default folders by their pattern; with
/// `--out`, this shard's folder beside the others'.
fn merge_hint(out: Option<&std::path::Path>, base: &std::path::Path, count: u64) -> String {
    match out {
        None => format!(
            "merge all {count} with: furnace merge {}/shard-*-of-{count} --out {}\n",
            base.display(),
            base.display()
        ),
        Some(out) => format!(
            "merge all {count} with: furnace merge {} <the other {} shard outputs> --out <report folder>\n",
            out.display(),
            count - 1
        ),
    }
}

/// The most memory a shard's batch records may take (a shard keeps every batch it ran).
const MAX_SHARD_MEMORY: u64 = 2 << 30;

/// The memory a shard's batch records take, predicted from the plans, with the JSON they
/// are written as: per batch ≈ 340 bytes plus 150 per measurement (and bounce term)
/// (measured: 6·10⁶ one-value batches peaked at 2.5 GB, and wrote 1.1 GB of JSON).
fn shard_memory(suite: &ResolvedSuite, seed: u64, shard: Shard) -> u64 {
    jobs(suite, seed)
        .iter()
        .filter(|sj| sj.applicability.applies())
        .map(|sj| {
            let job = sj.job();
            let plan = JobPlan::new(job.seed, job.replicas, job.budget.cap(), job.batch_size);
            let batches = plan
                .replica(0)
                .shard_batches(shard)
                .map(|b| b.end - b.start)
                .unwrap_or(0);
            let record = 340 + 150 * job.expected.len() as u64;
            batches
                .saturating_mul(plan.replicas as u64)
                .saturating_mul(record)
        })
        .fold(0u64, u64::saturating_add)
}
