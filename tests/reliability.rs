//! Reliability of the `furnace` binary against careless and hostile use: output folders,
//! locks, closed streams, signals, oversized or malformed inputs, and numbers that would
//! give a wrong verdict.

mod common;

use common::*;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The tiny suite with a wall-time budget of `seconds` for its first case.
fn timed(seconds: u32) -> String {
    TINY.replace(
        "{\"samples\": 6000}",
        &format!("{{\"wall_time\": {{\"seconds\": {seconds}, \"max_samples\": 100000000000}}}}"),
    )
    .replace("\"batch_size\": 128", "\"batch_size\": 4096")
}

fn spawn(dir: &Path, args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_furnace"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn wait_for(path: &Path) {
    let t = Instant::now();
    while !path.exists() {
        assert!(
            t.elapsed() < Duration::from_secs(30),
            "{} never appeared",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn no_panic(o: &std::process::Output) {
    assert!(!stderr(o).contains("panicked"), "{}", stderr(o));
}

#[test]
fn a_closed_or_full_stdout_still_writes_the_report_and_keeps_the_exit_status() {
    let dir = scratch("stdout");
    file(&dir, "tiny.json", TINY);
    // `> /dev/full`: printing fails with ENOSPC after the report is written.
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_furnace"))
        .args(["run", "tiny.json", "--out", "full"])
        .current_dir(&dir)
        .stdout(full)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    no_panic(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(read_json(&dir.join("full/report.json"))["partial"], false);
    // `| true`: the reader is gone before anything is printed.
    let mut child = Command::new(env!("CARGO_BIN_EXE_furnace"))
        .args(["run", "tiny.json", "--out", "pipe"])
        .current_dir(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    no_panic(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).is_empty(),
        "a broken pipe is quiet: {}",
        stderr(&o)
    );
    assert_eq!(read_json(&dir.join("pipe/report.json"))["partial"], false);
}

#[test]
fn out_problems_are_found_before_any_sampling() {
    let dir = scratch("out-first");
    file(&dir, "slow.json", &timed(8));
    file(&dir, "a-file", "x");
    std::fs::create_dir_all(dir.join("mine")).unwrap();
    file(&dir.join("mine"), "notes.txt", "mine");
    let long = "x".repeat(300);
    for (out, says) in [
        ("a-file", "is a file, not a folder"),
        ("/proc/self/furnace-out", "cannot"),
        (long.as_str(), "cannot"),
        (
            "mine",
            "\"notes.txt\", which is not part of a furnace report",
        ),
    ] {
        let t = Instant::now();
        let o = furnace(&dir, &["run", "slow.json", "--out", out]);
        no_panic(&o);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{out}: {}{}",
            stdout(&o),
            stderr(&o)
        );
        assert!(stderr(&o).contains(says), "{out}: {}", stderr(&o));
        assert!(stdout(&o).is_empty(), "{out}: sampled: {}", stdout(&o));
        assert!(t.elapsed() < Duration::from_secs(6), "{out}: sampled first");
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("mine/notes.txt")).unwrap(),
        "mine"
    );
    assert_eq!(std::fs::read_to_string(dir.join("a-file")).unwrap(), "x");
}

#[test]
fn a_second_run_into_the_same_folder_is_refused_naming_the_first_and_sigterm_stops_it() {
    let dir = scratch("lock");
    file(&dir, "slow.json", &timed(60));
    let first = spawn(&dir, &["run", "slow.json", "--out", "out"]);
    wait_for(&dir.join(".out.lock"));
    let o = furnace(&dir, &["run", "slow.json", "--out", "out"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{}{}", stdout(&o), stderr(&o));
    assert!(
        stderr(&o).contains(&format!("another furnace process (pid {})", first.id())),
        "{}",
        stderr(&o)
    );
    // SIGTERM (Slurm's time limit) is the first Ctrl-C: a partial report, exit 130.
    std::thread::sleep(Duration::from_millis(500));
    let killed = Command::new("kill")
        .args(["-TERM", &first.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = first.wait_with_output().unwrap();
    no_panic(&o);
    assert_eq!(o.status.code(), Some(130), "{}{}", stdout(&o), stderr(&o));
    let report = read_json(&dir.join("out/report.json"));
    assert_eq!(report["partial"], true);
    // The lock is released and removed: a new run may start.
    assert!(!dir.join(".out.lock").exists());
}

#[test]
fn a_new_report_leaves_no_stale_plot_and_no_temporary_beside_it() {
    let dir = scratch("stale");
    file(&dir, "tiny.json", TINY);
    std::fs::create_dir_all(dir.join("out/shard-0-of-2")).unwrap();
    file(
        &dir.join("out"),
        "09-an-old-suite-pinhole0.rmse.svg",
        "<svg/>",
    );
    file(&dir.join("out"), "report.md", "# an old report");
    let o = furnace(&dir, &["run", "tiny.json", "--out", "out"]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let mut names: Vec<String> = std::fs::read_dir(dir.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert!(!names.iter().any(|n| n.starts_with("09-")), "{names:?}");
    assert!(names.contains(&"shard-0-of-2".to_string()), "{names:?}");
    assert_eq!(names.len(), 6 + 3, "{names:?}");
    let beside: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(beside.is_empty(), "{beside:?}");
}

// ---- Inputs and resources -------------------------------------------------------------

#[test]
fn deep_nesting_is_refused_before_parsing_naming_the_limit() {
    for n in [65, 10_000, 1_000_000] {
        let text = "[".repeat(n);
        let t = Instant::now();
        let e = furnace::suite::Suite::parse(&text, Path::new("deep.json")).unwrap_err();
        assert!(
            e.to_string()
                .contains("nested deeper than 64 levels (the limit)"),
            "{e}"
        );
        assert!(e.to_string().starts_with("deep.json:1:65:"), "{e}");
        assert!(
            t.elapsed() < Duration::from_secs(1),
            "{n}: {:?}",
            t.elapsed()
        );
    }
    // Brackets inside strings do not count; 64 levels are fine for the scan.
    let name = format!("{{\"name\": \"{}\", \"cases\": []}}", "[".repeat(100));
    let e = furnace::suite::Suite::parse(&name, Path::new("s.json")).unwrap_err();
    assert!(!e.to_string().contains("nested deeper"), "{e}");
}

#[test]
fn an_endless_or_huge_suite_file_is_refused_after_the_limit() {
    let e = furnace::suite::ResolvedSuite::load(Path::new("/dev/zero")).unwrap_err();
    assert!(
        e.to_string().contains("larger than the limit of 16 MiB"),
        "{e}"
    );
    let dir = scratch("huge-suite");
    let big = file(&dir, "big.json", &" ".repeat((16 << 20) + 1));
    let e = furnace::suite::Suite::load(&big).unwrap_err();
    assert!(e.to_string().contains("16 MiB"), "{e}");
    let o = furnace(&dir, &["run", "/dev/zero"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("larger than the limit of 16 MiB"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_suite_with_a_byte_order_mark_is_read() {
    let dir = scratch("bom");
    let p = file(&dir, "bom.json", &format!("\u{feff}{TINY}"));
    let suite = furnace::suite::Suite::load(&p).unwrap();
    assert_eq!(suite.name, "tiny");
}

#[test]
fn a_camera_of_too_many_pixels_is_refused_with_the_figure() {
    let text = TINY.replace(
        "\"width\": 2, \"height\": 2",
        "\"width\": 100000, \"height\": 100000",
    );
    let e = furnace::suite::Suite::parse(&text, Path::new("cam.json")).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("cases[1].sensors[0].pinhole.width")
            && msg.contains("100000 × 100000 = 10000000000 pixels is over the limit of 4096"),
        "{msg}"
    );
    // 64 × 64 is within the limit.
    let ok = TINY.replace(
        "\"width\": 2, \"height\": 2",
        "\"width\": 64, \"height\": 64",
    );
    furnace::suite::Suite::parse(&ok, Path::new("cam.json")).unwrap();
}

#[test]
fn a_shard_whose_batches_cannot_fit_in_memory_is_refused_before_sampling() {
    let dir = scratch("shard-memory");
    file(
        &dir,
        "huge.json",
        &TINY.replace("{\"samples\": 6000}", "{\"samples\": 1000000000000000}"),
    );
    let o = furnace(&dir, &["run", "huge.json", "--shard", "0/2"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{}{}", stdout(&o), stderr(&o));
    assert!(
        stderr(&o).contains("GiB of batch records in memory, over the limit of 2 GiB"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.join("reports").exists(), "nothing is written");
}
