//! `furnace merge`: the shards of one run into its report.

use super::{bad_input, finish, Inconclusive};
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

pub fn merge(
    parts: Vec<PathBuf>,
    out: Option<PathBuf>,
    inconclusive: Inconclusive,
    family: Option<crate::gate::RunFamily>,
) -> ExitCode {
    let shards = match parts.iter().map(|p| read(p)).collect::<Result<Vec<_>, _>>() {
        Ok(s) => s,
        Err(e) => return bad_input(e),
    };
    let (suite, run) = match merge_shards(shards, family) {
        Ok(r) => r,
        Err(e) => return bad_input(e),
    };
    let dir = out.unwrap_or_else(|| PathBuf::from("reports").join(&suite.suite.name));
    finish(&Report::new(&suite, &run), &dir, inconclusive)
}
