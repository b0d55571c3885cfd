//! The worker pool behind `--threads` (rayon's global pool, started before anything
//! runs on it), refused with a message when the address space cannot hold its threads.
//!
//! A spawned thread maps its stack before `spawn` returns, but its signal stack and its
//! first allocations after; under an address-space limit (`ulimit -v`) a pool that
//! used the last of the space for stacks saw a thread die in that gap, and glibc or the
//! standard library abort the process from there (`--threads 256` at 500 MB). So the
//! pool is checked first: its stacks and a margin must fit in what the limit leaves.

/// Each worker's stack: the standard library's default, set so that the check below
/// knows it.
const STACK: u64 = 2 << 20;

/// Address space a worker takes besides its stack: guard pages, the signal stack and
/// thread-local storage (a few pages each), rounded up.
const PER_THREAD: u64 = 64 << 10;

/// Address space left for the run's own allocations once the workers exist.
const MARGIN: u64 = 32 << 20;

/// Starts rayon's global pool with `threads` workers (`None` or 0: rayon's default,
/// `RAYON_NUM_THREADS` or one per core), before anything runs on it (a suite's closed
/// forms are integrated on it as it loads), or says why not, naming what asked for
/// that many (`--threads`, `RAYON_NUM_THREADS`) and the most that fit.
pub(crate) fn start(threads: Option<usize>) -> Result<(), String> {
    let threads = threads.unwrap_or(0);
    let from_env = || {
        std::env::var("RAYON_NUM_THREADS")
            .ok()
            .and_then(|s| s.parse::<usize>().ok())
            .filter(|&n| n > 0)
    };
    // How many, where that number came from and what sets it (for the message).
    let (n, asked, knob) = match (threads, from_env()) {
        (0, Some(n)) => (n, format!("RAYON_NUM_THREADS={n}"), "RAYON_NUM_THREADS"),
        (0, None) => {
            let n = std::thread::available_parallelism().map_or(1, |n| n.get());
            (n, format!("{n} threads (one per core)"), "--threads")
        }
        (n, _) => (n, format!("--threads {n}"), "--threads"),
    };
    if let Some(free) = free_address_space() {
        let need = n as u64 * (STACK + PER_THREAD) + MARGIN;
        if need > free {
            let most = free.saturating_sub(MARGIN) / (STACK + PER_THREAD);
            return Err(format!(
                "{asked}: the workers' stacks need ≈ {} MiB of address space and the limit on it (ulimit -v) leaves {} MiB; allowed here: {knob} 1 to {most}",
                need >> 20,
                free >> 20
            ));
        }
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .stack_size(STACK as usize)
        .build_global()
        .map_err(|e| format!("{asked}: {e}"))
}

/// The address space this process may still map (`None`: no limit, or not known).
fn free_address_space() -> Option<u64> {
    #[cfg(target_os = "linux")]
    {
        let limit = rustix::process::getrlimit(rustix::process::Resource::As).current?;
        // The first field of statm: the mapped size, in pages.
        let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
        let pages: u64 = statm.split_whitespace().next()?.parse().ok()?;
        let used = pages * rustix::param::page_size() as u64;
        Some(limit.saturating_sub(used))
    }
    #[cfg(not(target_os = "linux"))]
    None
}
