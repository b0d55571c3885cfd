//! `furnace merge`: the shards of one run into its report.

use super::{bad_input, claim, finish, Inconclusive};
use crate::report::Report;
use crate::suite::{merge_shards, ShardFile};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn read(part: &Path) -> Result<ShardFile, String> {
    let file = if part.is_dir() {
        part.join("shard.json")
    } else {
        part.to_owned()
    };
    let text = std::fs::read_to_string(&file)
        .map_err(|e| format!("{}: cannot read: {e}", file.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: not a shard file: {e}", file.display()))
}

pub fn merge(parts: Vec<PathBuf>, out: Option<PathBuf>, inconclusive: Inconclusive) -> ExitCode {
    let shards = match parts.iter().map(|p| read(p)).collect::<Result<Vec<_>, _>>() {
        Ok(s) => s,
        Err(e) => return bad_input(e),
    };
    let (suite, run) = match merge_shards(shards) {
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
