//! `furnace run`: a whole suite, or one shard of it.

use super::progress::Bar;
use super::{bad_input, finish, Inconclusive, ShardArg};
use crate::report::{write_atomically, Report};
use crate::runner::Shard;
use crate::suite::{planned_samples, run_shard, run_suite, ResolvedSuite, RunOptions};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

pub struct RunArgs {
    pub suite: PathBuf,
    pub out: Option<PathBuf>,
    pub seed: Option<u64>,
    pub threads: Option<usize>,
    pub shard: Option<ShardArg>,
    pub inconclusive: Inconclusive,
    pub family: Option<crate::gate::RunFamily>,
}

/// The flag Ctrl-C sets: sampling stops between batches and what finished is reported.
/// A second Ctrl-C exits at once (every file is written atomically, so none is torn).
fn stop_flag() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        eprintln!("\nfurnace: interrupted; finishing the current batches and writing a partial report (Ctrl-C again to quit now)");
    });
    stop
}

pub fn run(args: RunArgs) -> ExitCode {
    let suite = match ResolvedSuite::load(&args.suite) {
        Ok(s) => s,
        Err(e) => return bad_input(e),
    };
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
    {
        Ok(p) => p,
        Err(e) => return bad_input(format!("--threads: {e}")),
    };
    let seed = args.seed.unwrap_or(suite.suite.seed);
    let stop = stop_flag();
    let options = RunOptions {
        seed,
        stop: &stop,
        family: args.family,
    };
    let base = PathBuf::from("reports").join(&suite.suite.name);
    match args.shard {
        None => {
            let bar = Bar::new(planned_samples(&suite, seed, None));
            let run = pool.install(|| run_suite(&suite, &options, &bar));
            bar.finish();
            let run = match run {
                Ok(r) => r,
                Err(e) => return bad_input(e),
            };
            finish(
                &Report::new(&suite, &run),
                &args.out.unwrap_or(base),
                args.inconclusive,
            )
        }
        Some(ShardArg { index, count }) => {
            let shard = Shard { index, count };
            let bar = Bar::new(planned_samples(&suite, seed, Some(shard)));
            let file = pool.install(|| run_shard(&suite, shard, &options, &bar));
            bar.finish();
            let file = match file {
                Ok(f) => f,
                Err(e) => return bad_input(e),
            };
            let dir = args
                .out
                .unwrap_or_else(|| base.join(format!("shard-{index}-of-{count}")));
            let path = dir.join("shard.json");
            let json = match serde_json::to_vec(&file) {
                Ok(j) => j,
                Err(e) => return bad_input(e),
            };
            if let Err(e) = write_atomically(&path, &json) {
                eprintln!("furnace: cannot write {}: {e}", path.display());
                return ExitCode::from(2);
            }
            let batches: usize = file
                .jobs
                .iter()
                .flat_map(|j| j.replicas.iter())
                .map(|r| r.len())
                .sum();
            println!(
                "shard {index} of {count}: {} jobs, {batches} batches in {:.1} s → {}",
                file.jobs.len(),
                file.seconds,
                path.display()
            );
            if file.partial {
                println!("interrupted: this shard is partial and cannot be merged; run it again");
                return ExitCode::from(130);
            }
            println!(
                "merge all {count} with: furnace merge {}/shard-*-of-{count}",
                base.display()
            );
            ExitCode::SUCCESS
        }
    }
}
