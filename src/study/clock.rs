//! The clock batches are timed by: the CPU time of the calling thread
//! (`CLOCK_THREAD_CPUTIME_ID`, POSIX.1-2008 `clock_gettime`), so that time per sample and
//! efficiency do not count the time a shared machine gave to other processes.

use rustix::time::{clock_gettime, ClockId};

/// Seconds of CPU time the calling thread has used.
pub fn thread_cpu_seconds() -> f64 {
    let t = clock_gettime(ClockId::ThreadCPUTime);
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

/// The CPU seconds `f` took on the calling thread, with its result.
pub fn cpu_timed<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let start = thread_cpu_seconds();
    let out = f();
    (out, thread_cpu_seconds() - start)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Busy work shows as CPU time; sleeping does not.
    #[test]
    fn counts_work_not_sleep() {
        let ((), slept) = cpu_timed(|| std::thread::sleep(std::time::Duration::from_millis(50)));
        let (x, worked) =
            cpu_timed(|| (0..20_000_000u64).fold(0u64, |a, i| a ^ i.wrapping_mul(a | 1)));
        std::hint::black_box(x);
        assert!(slept < 0.02, "sleeping cost {slept} s of CPU");
        assert!(worked > 0.0 && worked > slept, "{worked} vs {slept}");
    }
}
