//! Output folders: links are never written through, a commit replaces the whole report or
//! nothing, a second claim is refused naming the first owner.

use super::folder::{write_atomically, OutputError, OutputFolder};
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("furnace-folder-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn files(list: &[(&str, &str)]) -> Vec<(String, Vec<u8>)> {
    list.iter()
        .map(|(n, t)| (n.to_string(), t.as_bytes().to_vec()))
        .collect()
}

#[test]
fn an_atomic_write_never_follows_a_link_planted_at_the_old_temporary_name() {
    let dir = scratch("link");
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    // The temporary name the writer used to predict: `.<file>.<pid>.tmp`.
    let planted = dir.join(format!(".report.json.{}.tmp", std::process::id()));
    std::os::unix::fs::symlink(&victim, &planted).unwrap();
    // And a link at the target itself.
    std::os::unix::fs::symlink(&victim, dir.join("report.json")).unwrap();
    write_atomically(&dir.join("report.json"), b"{}").unwrap();
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    let target = std::fs::symlink_metadata(dir.join("report.json")).unwrap();
    assert!(target.is_file(), "the link at the target is replaced");
    assert_eq!(
        std::fs::read_to_string(dir.join("report.json")).unwrap(),
        "{}"
    );
    // No temporary is left behind (only the planted link, the victim and the file).
    assert_eq!(names(&dir).len(), 3, "{:?}", names(&dir));
}

#[test]
fn a_commit_replaces_the_whole_report_and_carries_over_folders() {
    let root = scratch("commit");
    let out = root.join("out");
    std::fs::create_dir_all(out.join("shard-0-of-2")).unwrap();
    std::fs::write(out.join("shard-0-of-2/shard.json"), "{}").unwrap();
    std::fs::write(out.join("report.json"), "old").unwrap();
    std::fs::write(out.join("07-old-case-pinhole0.rmse.svg"), "<svg/>").unwrap();
    std::fs::write(out.join(".gitkeep"), "").unwrap();
    let folder = OutputFolder::claim(&out, true).unwrap();
    folder
        .commit(&files(&[("report.json", "new"), ("report.md", "# new")]))
        .unwrap();
    assert_eq!(
        names(&out),
        [".gitkeep", "report.json", "report.md", "shard-0-of-2"]
    );
    assert_eq!(
        std::fs::read_to_string(out.join("report.json")).unwrap(),
        "new"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("shard-0-of-2/shard.json")).unwrap(),
        "{}"
    );
    drop(folder);
    // Nothing but the folder is left beside it: no temporaries, and the lock is gone.
    assert_eq!(names(&root), ["out"]);
}

#[test]
fn a_failed_commit_leaves_the_old_report_and_no_temporaries() {
    let root = scratch("failed");
    let out = root.join("out");
    std::fs::create_dir_all(out.join("keep")).unwrap();
    std::fs::write(out.join("report.json"), "old").unwrap();
    std::fs::write(out.join("report.md"), "old md").unwrap();
    let folder = OutputFolder::claim(&out, true).unwrap();
    // The second file cannot be created: the commit fails half way through the writing.
    let err = folder
        .commit(&files(&[("report.json", "new"), ("no/such/dir.svg", "x")]))
        .unwrap_err();
    assert_eq!(err.kind(), std::io::ErrorKind::NotFound, "{err}");
    assert_eq!(names(&out), ["keep", "report.json", "report.md"]);
    assert_eq!(
        std::fs::read_to_string(out.join("report.json")).unwrap(),
        "old"
    );
    let beside: Vec<String> = names(&root)
        .into_iter()
        .filter(|n| !n.ends_with(".lock"))
        .collect();
    assert_eq!(beside, ["out"]);
}

#[test]
fn a_second_claim_is_refused_naming_the_first_owner_and_allowed_after() {
    let root = scratch("lock");
    let out = root.join("out");
    let first = OutputFolder::claim(&out, true).unwrap();
    let err = OutputFolder::claim(&out, true).unwrap_err();
    match &err {
        OutputError::Locked { pid, .. } => assert_eq!(*pid, Some(std::process::id())),
        e => panic!("{e}"),
    }
    assert!(
        err.to_string()
            .contains(&format!("pid {}", std::process::id())),
        "{err}"
    );
    drop(first);
    OutputFolder::claim(&out, true).unwrap();
}

#[test]
fn bad_output_folders_are_refused_with_the_reason() {
    let root = scratch("bad");
    let file = root.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let e = OutputFolder::claim(&file, true).unwrap_err();
    assert!(e.to_string().contains("is a file, not a folder"), "{e}");

    let long = root.join("x".repeat(300));
    let e = OutputFolder::claim(&long, true).unwrap_err();
    assert!(e.to_string().contains("cannot"), "{e}");

    let e = OutputFolder::claim(Path::new("/proc/self/furnace-out"), true).unwrap_err();
    assert!(e.to_string().contains("cannot"), "{e}");

    let mine = root.join("home");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("thesis.tex"), "x").unwrap();
    // Other files are no reason to refuse: a commit carries them over (see
    // `a_commit_replaces_the_whole_report_and_carries_over_folders`).
    drop(OutputFolder::claim(&mine, true).unwrap());
    assert!(mine.join("thesis.tex").is_file());

    let link = root.join("link");
    std::os::unix::fs::symlink(&mine, &link).unwrap();
    let e = OutputFolder::claim(&link, true).unwrap_err();
    assert!(e.to_string().contains("symbolic link"), "{e}");
}

#[test]
fn a_killed_run_s_lock_and_temporaries_are_taken_over_by_the_next_run() {
    let root = scratch("killed");
    let out = root.join("out");
    std::fs::create_dir_all(root.join(".out.new-AbC123/deep")).unwrap();
    std::fs::write(root.join(".out.new-AbC123/report.json"), "half").unwrap();
    std::fs::write(root.join(".out.lock"), "999999999").unwrap();
    // A sibling folder's temporaries are not ours.
    std::fs::create_dir_all(root.join(".other.new-XyZ")).unwrap();
    let folder = OutputFolder::claim(&out, true).unwrap();
    assert_eq!(
        std::fs::read_to_string(root.join(".out.lock")).unwrap(),
        std::process::id().to_string()
    );
    assert_eq!(names(&root), [".other.new-XyZ", ".out.lock", "out"]);
    drop(folder);
}

#[test]
fn a_reader_never_finds_the_report_missing_or_torn_while_commits_replace_it() {
    let root = scratch("reader");
    let out = root.join("out");
    let folder = OutputFolder::claim(&out, true).unwrap();
    let big = |c: char| c.to_string().repeat(64 * 1024);
    folder
        .commit(&files(&[("report.json", &big('a'))]))
        .unwrap();
    let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let reader = {
        let (done, path) = (done.clone(), out.join("report.json"));
        std::thread::spawn(move || {
            let mut reads = 0u64;
            while !done.load(std::sync::atomic::Ordering::Relaxed) {
                let text = std::fs::read_to_string(&path).expect("the report is always there");
                let first = text.chars().next().unwrap();
                assert!(text.len() == 64 * 1024 && text.chars().all(|c| c == first));
                reads += 1;
            }
            reads
        })
    };
    for i in 0..200 {
        let c = if i % 2 == 0 { 'b' } else { 'a' };
        folder
            .commit(&files(&[("report.json", &big(c)), ("report.md", "x")]))
            .unwrap();
    }
    done.store(true, std::sync::atomic::Ordering::Relaxed);
    assert!(reader.join().unwrap() > 0);
    drop(folder);
    assert_eq!(names(&root), ["out"]);
}
