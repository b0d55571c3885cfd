//! The progress bar (indicatif) drawn while a run samples; hidden when stderr is not a
//! terminal.

use crate::gate::CaseOutcome;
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
    fn job_finished(&self, _outcome: &CaseOutcome) {
        let (cap, done) = (
            self.job_cap.swap(0, Ordering::Relaxed),
            self.job_done.swap(0, Ordering::Relaxed),
        );
        self.bar.inc(cap.saturating_sub(done));
    }
}
