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
    // The output folder is claimed before the merge replays the rounds (a bias budget's
    // pilot samples): its name comes from the suite the shards carry.
    let name = shards.first().and_then(|(path, f)| {
        crate::suite::Suite::parse(&f.suite_text, Path::new(path))
            .ok()
            .map(|s| s.name)
    });
    let dir = match (out, name) {
        (Some(out), _) => out,
        (None, Some(name)) => PathBuf::from("reports").join(name),
        // An invalid suite: the merge names the error.
        (None, None) => PathBuf::new(),
    };
    let folder = if dir.as_os_str().is_empty() {
        None
    } else {
        match claim(&dir, true) {
            Ok(f) => Some(f),
            Err(code) => return code,
        }
    };
    let (suite, run) = match merge_named_shards(shards, family) {
        Ok(r) => r,
        Err(e) => return bad_input(e),
    };
    let Some(folder) = folder else {
        return bad_input("the shards carry no valid suite");
    };
    finish(&Report::new(&suite, &run), &folder, inconclusive)
}
