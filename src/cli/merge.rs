//! `furnace merge`: the shards of one run into its report.

use super::{bad_input, claim, finish, Inconclusive};
use crate::report::Report;
use crate::suite::{merge_named_shards, MergeError, ShardFile};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// A shard output (its folder, or its `shard.json`) with the path that names it.
fn read(part: &Path) -> Result<(String, ShardFile), MergeError> {
    let file = if part.is_dir() {
        part.join("shard.json")
    } else {
        part.to_owned()
    };
    Ok((file.display().to_string(), ShardFile::read(&file)?))
}

pub fn merge(parts: Vec<PathBuf>, out: Option<PathBuf>, inconclusive: Inconclusive) -> ExitCode {
    let shards = match parts.iter().map(|p| read(p)).collect::<Result<Vec<_>, _>>() {
        Ok(s) => s,
        Err(e) => return bad_input(e),
    };
    let (suite, run) = match merge_named_shards(shards) {
        Ok(r) => r,
        Err(e) => return bad_input(e),
    };
    let dir = out.unwrap_or_else(|| PathBuf::from("reports").join(&suite.suite.name));
    let folder = match claim(&dir, true) {
        Ok(f) => f,
        Err(code) => return code,
    };
    finish(&Report::new(&suite, &run), &folder, inconclusive)
}
