//! Shared by the sampler and BSDF tests: every check runs through the public
//! `furnace::components` driver; this only fixes where failing pictures go.

// Shared by several test crates, each of which uses part of it.
#![allow(dead_code)]

use furnace::components::{CheckKind, ComponentReport, Pictures, Verdict};
use std::path::PathBuf;

/// Samples drawn for one chi-square test.
pub const CHI2_SAMPLES: usize = 200_000;

/// `target/component-pictures/<test>/`: where a test's pictures of failures go.
pub fn pictures_dir(test: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("component-pictures")
        .join(test)
}

/// Pictures on failure, into [`pictures_dir`].
pub fn on_failure(test: &str) -> Pictures {
    Pictures::OnFailure(pictures_dir(test))
}

/// The verdict of `kind` in `report`, panicking with the report if it did not run.
pub fn verdict(report: &ComponentReport, kind: CheckKind) -> Verdict {
    report
        .check(kind)
        .unwrap_or_else(|| panic!("{kind:?} did not run: {report}"))
        .verdict
}
