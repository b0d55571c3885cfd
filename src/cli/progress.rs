//! The progress bar (indicatif) drawn while a run samples; hidden when stderr is not a
//! terminal.

use crate::gate::CaseOutcome;
use crate::study::CostForecast;
use crate::suite::Observer;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};

pub struct Bar {
    bar: ProgressBar,
    /// The running job's cap and what it has sampled, to skip the rest of its share of
    /// the bar when it stops early.
    job_cap: AtomicU64,
    job_done: AtomicU64,
}

impl Bar {
    /// A bar over `total` samples (the caps of every job).
    pub fn new(total: u64) -> Self {
        let bar = ProgressBar::with_draw_target(
            Some(total),
            if std::io::stderr().is_terminal() {
                ProgressDrawTarget::stderr()
            } else {
                ProgressDrawTarget::hidden()
            },
        );
        bar.set_style(
            ProgressStyle::with_template("{elapsed_precise} [{wide_bar}] {percent:>3}% {msg}")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        Self {
            bar,
            job_cap: AtomicU64::new(0),
            job_done: AtomicU64::new(0),
        }
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Observer for Bar {
    fn job_started(&self, label: &str, cap: u64) {
        self.job_cap.store(cap, Ordering::Relaxed);
        self.job_done.store(0, Ordering::Relaxed);
        self.bar.set_message(label.to_owned());
    }
    fn sampled(&self, samples: u64) {
        self.job_done.fetch_add(samples, Ordering::Relaxed);
        self.bar.inc(samples);
    }
    fn job_forecast(&self, label: &str, forecast: &CostForecast) {
        if let Some(line) = long_job_warning(label, forecast, rayon::current_num_threads()) {
            self.bar.suspend(|| eprintln!("{line}"));
        }
    }
    fn job_finished(&self, _outcome: &CaseOutcome) {
        let (cap, done) = (
            self.job_cap.swap(0, Ordering::Relaxed),
            self.job_done.swap(0, Ordering::Relaxed),
        );
        self.bar.inc(cap.saturating_sub(done));
    }
}

/// A job forecast to run longer than this is announced before it samples.
pub const LONG_JOB_SECONDS: f64 = 60.0;

/// The warning for a job forecast to take more than [`LONG_JOB_SECONDS`] on `threads`.
pub fn long_job_warning(label: &str, f: &CostForecast, threads: usize) -> Option<String> {
    let seconds = f.seconds(threads);
    (seconds > LONG_JOB_SECONDS).then(|| {
        let per = if f.lower_bound() {
            format!("over {:.2} s a sample (none of {} probe samples finished in time)", f.seconds, crate::study::PROBE_SAMPLES)
        } else {
            format!("{:.3e} s a sample ({} probe samples)", f.seconds_per_sample(), f.probed)
        };
        format!(
            "furnace: warning: job {label} will take {}about {} on {threads} threads: {per} × {} samples (its cap); Ctrl-C stops it and writes what finished",
            if f.lower_bound() { "at least " } else { "" },
            human_seconds(seconds),
            f.cap
        )
    })
}

/// `95 s`, `12 min`, `3.1 h`.
fn human_seconds(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_job_is_announced_and_a_short_one_is_not() {
        let long = CostForecast {
            probed: 8,
            seconds: 0.2,
            cap: 16_000,
        };
        let w = long_job_warning("furnace / radiance_meter[0] / path_bsdf", &long, 2).unwrap();
        assert!(w.contains("about 3 min on 2 threads"), "{w}");
        assert!(w.contains("16000 samples"), "{w}");
        let stopped = CostForecast {
            probed: 0,
            seconds: 0.26,
            cap: 16_000,
        };
        let w = long_job_warning("j", &stopped, 2).unwrap();
        assert!(w.contains("at least about 35 min"), "{w}");
        let short = CostForecast {
            probed: 8,
            seconds: 1e-5,
            cap: 1_000_000,
        };
        assert_eq!(long_job_warning("j", &short, 2), None);
    }
}
