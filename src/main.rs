fn main() -> std::process::ExitCode {
    bound_malloc_arenas();
    furnace::cli::main()
}

/// Under an address-space limit (`ulimit -v`), at most one glibc malloc arena per
/// 256 MiB of it (at least one, at most one per core). glibc gives each thread that
/// allocates an arena of its own, up to 8 per core, and each reserves 64 MiB of address
/// space (twice that while it is being aligned). At 500 MB the arenas of a 32-thread
/// pool used up what its stacks had left after the threads had started, and the process
/// aborted in 11 runs of 50 (glibc: "failed to register TLS destructor"; or a failed
/// allocation). The workers allocate little outside their batches, so sharing arenas
/// costs nothing that shows; without a limit glibc's default stays.
fn bound_malloc_arenas() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        const PER_ARENA: u64 = 256 << 20;
        let Some(limit) = rustix::process::getrlimit(rustix::process::Resource::As).current else {
            return;
        };
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get()) as u64;
        let arenas = (limit / PER_ARENA).clamp(1, cores.max(1));
        let arenas = libc::c_int::try_from(arenas).unwrap_or(libc::c_int::MAX);
        // SAFETY: mallopt only sets a parameter of glibc's allocator, and it is called
        // before any thread but this one exists.
        unsafe {
            libc::mallopt(libc::M_ARENA_MAX, arenas);
        }
    }
}
