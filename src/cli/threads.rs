//! The process's threads under an address-space limit (`ulimit -v`): glibc's malloc
//! arenas bounded, and the worker pool behind `--threads` (rayon's global pool, started
//! before anything runs on it) refused with a message when the space cannot hold it.
//!
//! A spawned thread maps its stack before `spawn` returns, but its signal stack and its
//! first allocations after. glibc gives each thread that allocates an arena of its own
//! (up to 8 per core), and each reserves 64 MiB of address space, twice that while it is
//! aligned. At 500 MB the arenas of a 32-thread pool used up what its stacks had left and
//! the process aborted after the pool had started, in 11 runs of 50 ("failed to register
//! TLS destructor", a failed allocation, or a failed signal stack). So the arenas are
//! bounded, and a pool must fit, stacks and arenas, in what the limit leaves.

/// Each worker's stack: the standard library's default, set so that the check knows it.
const STACK: u64 = 2 << 20;

/// Address space a worker takes besides its stack: guard pages, the signal stack and
/// thread-local storage (a few pages each), rounded up.
const PER_THREAD: u64 = 64 << 10;

/// Address space left for the run's own allocations once the workers exist.
const MARGIN: u64 = 32 << 20;

/// Address space one malloc arena besides the main one may hold: its 64 MiB heap, mapped
/// twice over while it is aligned.
const PER_ARENA: u64 = 128 << 20;

/// One malloc arena per this much of the limit.
const LIMIT_PER_ARENA: u64 = 256 << 20;

/// The address-space limit (`None`: none, or not known).
fn limit() -> Option<u64> {
    #[cfg(target_os = "linux")]
    {
        rustix::process::getrlimit(rustix::process::Resource::As).current
    }
    #[cfg(not(target_os = "linux"))]
    None
}

fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The malloc arenas allowed under `limit`: one per [`LIMIT_PER_ARENA`] of it, at least
/// one (the main arena) and at most one per core.
fn arenas_under(limit: u64) -> u64 {
    (limit / LIMIT_PER_ARENA).clamp(1, cores() as u64)
}

/// Under an address-space limit, bounds glibc's malloc arenas ([`arenas_under`]) unless
/// the user set their own (`MALLOC_ARENA_MAX`, or `arena_max` in `GLIBC_TUNABLES`);
/// without a limit, glibc's default stays. Called first thing: glibc reads the bound
/// once, when a second arena is first wanted.
pub(crate) fn bound_malloc_arenas() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        let user_set = std::env::var_os("MALLOC_ARENA_MAX").is_some()
            || std::env::var("GLIBC_TUNABLES").is_ok_and(|t| t.contains("arena_max"));
        if let (Some(limit), false) = (limit(), user_set) {
            // At most the core count, so it fits a `c_int`.
            let arenas = arenas_under(limit) as libc::c_int;
            // SAFETY: mallopt has no memory-safety requirement (it sets a parameter of
            // glibc's allocator under the allocator's own lock).
            unsafe {
                libc::mallopt(libc::M_ARENA_MAX, arenas);
            }
        }
    }
}

/// Starts rayon's global pool with `threads` workers (`None` or 0: rayon's default,
/// `RAYON_NUM_THREADS` or one per core) before anything runs on it (a suite's closed
/// forms are integrated on it as it loads), or says why not: what asked for that many
/// (`--threads`, the environment), what they need and the most that fit.
pub(crate) fn start(threads: Option<usize>) -> Result<(), String> {
    let threads = threads.unwrap_or(0);
    // rayon's own rule for its default: these variables, in this order, else the cores.
    let from_env = ["RAYON_NUM_THREADS", "RAYON_RS_NUM_CPUS"]
        .into_iter()
        .find_map(|v| {
            let n = std::env::var(v).ok()?.parse::<usize>().ok()?;
            (n > 0).then_some((v, n))
        });
    // How many, where that number came from and what sets it (for the message).
    let (n, asked, knob) = match (threads, from_env) {
        (0, Some((v, n))) => (n, format!("{v}={n}"), v),
        (0, None) => (
            cores(),
            format!("{} threads (one per core)", cores()),
            "--threads",
        ),
        (n, _) => (n, format!("--threads {n}"), "--threads"),
    };
    if let (Some(limit), Some(used)) = (limit(), mapped()) {
        // What the other arenas may take comes off what the limit leaves.
        let arenas = (arenas_under(limit) - 1) * PER_ARENA;
        let free = limit.saturating_sub(used).saturating_sub(arenas);
        let need = (n as u64)
            .saturating_mul(STACK + PER_THREAD)
            .saturating_add(MARGIN);
        if need > free {
            let most = free.saturating_sub(MARGIN) / (STACK + PER_THREAD);
            let allowed = if most == 0 {
                "no pool fits under this limit".to_string()
            } else {
                format!("allowed here: {knob} 1 to {most}")
            };
            return Err(format!(
                "{asked}: the workers need ≈ {} MiB of address space (their stacks and a {} MiB margin) and the limit on it (ulimit -v) leaves {} MiB; {allowed}",
                need >> 20,
                MARGIN >> 20,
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

/// The address space this process has mapped (`None`: not known).
fn mapped() -> Option<u64> {
    #[cfg(target_os = "linux")]
    {
        // The first field of statm: the mapped size, in pages.
        let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
        let pages: u64 = statm.split_whitespace().next()?.parse().ok()?;
        Some(pages * rustix::param::page_size() as u64)
    }
    #[cfg(not(target_os = "linux"))]
    None
}
