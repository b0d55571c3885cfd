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
        "{\"samples\": 24000}",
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
fn a_flat_file_of_millions_of_values_is_refused_before_the_locator_runs() {
    // Before: 1.1 GB peak to place the error of a 16 MiB `[0,0,0,…` (the locator keeps a
    // span with its path for every value).
    let text = format!(
        "{{\"name\": \"x\", \"cases\": [{}x]}}",
        "0,".repeat(4 << 20)
    );
    let t = Instant::now();
    let e = furnace::suite::Suite::parse(&text, Path::new("flat.json")).unwrap_err();
    assert!(
        e.to_string()
            .contains("holds more than 1048576 values (the limit)"),
        "{e}"
    );
    assert!(t.elapsed() < Duration::from_secs(1), "{:?}", t.elapsed());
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
            && msg.contains("100000 × 100000 = 10000000000 pixels is over the limit of 16384"),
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
        &TINY.replace("{\"samples\": 24000}", "{\"samples\": 1000000000000000}"),
    );
    let o = furnace(&dir, &["run", "huge.json", "--shard", "0/2"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{}{}", stdout(&o), stderr(&o));
    assert!(
        stderr(&o)
            .contains("GiB of batch records in memory (with their JSON), over the limit of 2 GiB"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.join("reports").exists(), "nothing is written");
    // Six million one-sample batches (measured before: a 2.5 GB peak and a 1.1 GB shard).
    file(
        &dir,
        "bs1.json",
        &TINY
            .replace("{\"samples\": 24000}", "{\"samples\": 2000000}")
            .replace("\"batch_size\": 128", "\"batch_size\": 1"),
    );
    let o = furnace(&dir, &["run", "bs1.json", "--shard", "0/1"]);
    assert_eq!(o.status.code(), Some(2), "{}{}", stdout(&o), stderr(&o));
    assert!(stderr(&o).contains("≈ 2.7 GiB"), "{}", stderr(&o));
}

// ---- Numbers that would give a wrong verdict in `furnace check` ----------------------

fn values_file(dir: &Path, name: &str, text: &str) -> furnace::suite::ExternalValues {
    furnace::suite::read_values(&file(dir, name, text)).unwrap()
}

fn sensitivity() -> furnace::gate::Sensitivity {
    furnace::gate::Sensitivity {
        relative_bias: 0.005,
        power: 0.9,
    }
}

#[test]
fn values_near_the_largest_double_do_not_pass_a_wrong_expected_value() {
    let dir = scratch("overflow");
    // 300 values: enough for the normality rule at this skewness (it asks for 103).
    let text = "1e308\n1.7e308\n1.5e308\n".repeat(100);
    let v = values_file(&dir, "big.txt", &text);
    let r = furnace::suite::check_external(&v, -5.0, 1e-4, &sensitivity()).unwrap();
    let t = &r.tests[0];
    // Before: the variance overflowed, the standard error was inf and p = 1.
    assert!(t.std_error.is_finite() && t.std_error > 0.0, "{t:?}");
    assert_eq!(r.verdict, furnace::gate::Verdict::Fail, "{r}");
    assert!(r.p_value < 1e-10, "{r}");
    assert!((t.estimate - 1.4e308).abs() < 1e294, "{t:?}");
    // The same numbers scaled to 1 give the same test.
    let small = values_file(&dir, "small.txt", &"1\n1.7\n1.5\n".repeat(100));
    let s = furnace::suite::check_external(&small, -5e-308, 1e-4, &sensitivity()).unwrap();
    assert_eq!(s.verdict, r.verdict);
    assert!((s.tests[0].statistic / t.statistic - 1.0).abs() < 1e-12);
    // Tiny values: the variance does not underflow to 0.
    let tiny = values_file(&dir, "tiny.txt", &"1e-310\n1.7e-310\n1.5e-310\n".repeat(10));
    let u = furnace::suite::check_external(&tiny, 1.4e-310, 1e-4, &sensitivity()).unwrap();
    assert!(u.tests[0].std_error > 0.0, "{u}");
    assert_ne!(u.verdict, furnace::gate::Verdict::Fail, "{u}");
}

#[test]
fn a_mean_equal_to_the_expected_value_still_has_its_interval() {
    let dir = scratch("equal");
    // Mean exactly 2, standard error 0.5/√3·… > 0.
    let v = values_file(&dir, "eq.txt", "1.5\n2.5\n2\n1.5\n2.5\n2\n");
    let r = furnace::suite::check_external(&v, 2.0, 1e-4, &sensitivity()).unwrap();
    let t = &r.tests[0];
    assert!(t.std_error > 0.1, "{t:?}");
    // Before: [2, 2], zero width.
    assert!(t.ci_low < 1.0 && t.ci_high > 3.0, "{t:?}");
    assert!(((t.ci_low + t.ci_high) / 2.0 - 2.0).abs() < 1e-12);
}

#[test]
fn byte_order_marks_trailing_comments_and_out_of_range_json_numbers_are_read() {
    let dir = scratch("formats");
    let v = values_file(&dir, "bom.txt", "\u{feff}1.0\n2.0 # run 2\n# a note\n3 #\n");
    assert_eq!(v.values, [1.0, 2.0, 3.0]);
    let j = values_file(&dir, "a.json", "[1e400, 1,\n \"NaN\", -2.5e-3]");
    assert_eq!(j.values.len(), 4);
    assert!(j.values[0] == f64::INFINITY && j.values[2].is_nan());
    assert_eq!(j.values[3], -2.5e-3);
    let e = furnace::suite::read_values(&file(&dir, "b.json", "[1,\n2,\n[3]]")).unwrap_err();
    assert!(
        e.to_string().contains("b.json:3: element 2 is \"[3]\""),
        "{e}"
    );
    let e = furnace::suite::read_values(&file(&dir, "c.txt", "1\nx\n")).unwrap_err();
    assert!(
        e.to_string().contains("c.txt:2: \"x\" is not a number"),
        "{e}"
    );
}

#[test]
fn check_prints_no_p_value_of_1_for_a_non_finite_failure_and_no_300_digit_numbers() {
    let dir = scratch("check-print");
    file(&dir, "nf.txt", "1\n2\nnan\n3\n");
    let o = furnace(&dir, &["check", "--expected", "2", "nf.txt"]);
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    let out = stdout(&o);
    assert!(out.contains("verdict: FAIL"), "{out}");
    assert!(!out.contains("p-value: 1"), "{out}");
    assert!(
        out.contains("p-value: none (the 1 non-finite values fail"),
        "{out}"
    );

    file(&dir, "big.txt", &"1e308\n1.7e308\n1.5e308\n".repeat(100));
    let o = furnace(&dir, &["check", "--expected", "-5", "big.txt"]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(
        out.contains("estimate: 1.3999999999999999e308 ± 1.7"),
        "{out}"
    );
    assert!(out.contains("the values × 2^-1023"), "{out}");
    file(&dir, "sub.txt", "1e-310\n2e-310\n3e-310\n");
    let o = furnace(&dir, &["check", "--expected", "2e-310", "sub.txt"]);
    let out = stdout(&o);
    assert!(out.contains("estimate: 2e-310 ± 5.7"), "{out}");
    assert!(!out.contains("0000000000"), "{out}");
}

// ---- Report text ----------------------------------------------------------------------

#[test]
fn a_case_name_with_a_newline_or_a_tag_does_not_go_raw_into_the_report_or_the_console() {
    let dir = scratch("evil-name");
    let evil = "evil\\n# <script>alert(1)</script> | x";
    file(
        &dir,
        "evil.json",
        &TINY.replacen("\"name\": \"furnace\"", &format!("\"name\": \"{evil}\""), 1),
    );
    let o = furnace(&dir, &["run", "evil.json", "--out", "out"]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let md = std::fs::read_to_string(dir.join("out/report.md")).unwrap();
    assert!(!md.contains("<script>"), "{md}");
    assert!(
        md.contains(
            "## evil↵\\# &lt;script&gt;alert\\(1\\)&lt;/script&gt; \\| x · radiance_meter[0]"
        ),
        "{md}"
    );
    assert!(!md.lines().any(|l| l.starts_with("# <script")), "{md}");
    // The JSON keeps the name as written.
    let report = read_json(&dir.join("out/report.json"));
    assert_eq!(
        report["cases"][0]["case"],
        "evil\n# <script>alert(1)</script> | x"
    );
    // The console table keeps one line per row.
    let out = stdout(&o);
    assert!(
        out.lines().filter(|l| l.starts_with("evil↵# ")).count() == 4,
        "{out}"
    );
}

#[test]
fn the_console_and_report_md_show_each_row_s_resolution_and_label_the_interval() {
    let dir = scratch("resolution");
    file(&dir, "tiny.json", TINY);
    let o = furnace(&dir, &["run", "tiny.json", "--out", "out"]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let out = stdout(&o);
    let header = out.lines().next().unwrap();
    assert!(
        header.contains("estimate ± CI half-width") && header.contains("resolution"),
        "{out}"
    );
    assert!(
        out.contains("± is the half-width of the 1 − α confidence interval"),
        "{out}"
    );
    let report = read_json(&dir.join("out/report.json"));
    let md = std::fs::read_to_string(dir.join("out/report.md")).unwrap();
    assert!(md.contains("| p-value | resolution | samples |"), "{md}");
    for c in report["cases"].as_array().unwrap() {
        if c["verdict"] == "not_applicable" {
            continue;
        }
        let r = c["power"]["resolution"].as_f64().unwrap();
        let shown = format!("{r:.2e}");
        assert!(md.contains(&format!("| {shown} |")), "{shown} not in {md}");
        assert!(out.contains(&format!(" {shown}  ")), "{shown} not in {out}");
    }
}

// ---- Shards ---------------------------------------------------------------------------

fn tiny_shard(index: u64, count: u64) -> furnace::suite::ShardFile {
    let s = furnace::suite::ResolvedSuite::from_text(TINY.into(), Path::new("tiny.json")).unwrap();
    let stop = std::sync::atomic::AtomicBool::new(false);
    let options = furnace::suite::RunOptions {
        seed: 5,
        stop: &stop,
        family: None,
    };
    furnace::suite::run_shard(
        &s,
        furnace::runner::Shard { index, count },
        &options,
        &furnace::suite::Quiet,
    )
    .unwrap()
}

fn merge_error(shards: Vec<furnace::suite::ShardFile>) -> String {
    furnace::suite::merge_shards(shards, None)
        .unwrap_err()
        .to_string()
}

#[test]
fn shard_files_are_validated_field_by_field_without_allocating_or_panicking() {
    let (a, b) = (tiny_shard(0, 2), tiny_shard(1, 2));
    furnace::suite::merge_shards(vec![a.clone(), b.clone()], None).unwrap();

    // A count of 2^62 (before: an abort allocating 2^62 flags).
    let mut huge = a.clone();
    huge.shard.count = 1 << 62;
    let mut huge_b = b.clone();
    huge_b.shard.count = 1 << 62;
    assert_eq!(
        merge_error(vec![huge, huge_b]),
        "shard 2 of 4611686018427387904 is missing"
    );
    // An index beyond the count (before: "shard 5 of 3 appears twice").
    let mut out = a.clone();
    out.shard = furnace::runner::Shard { index: 5, count: 3 };
    assert_eq!(
        merge_error(vec![out]),
        "shard 5 of 3: the index must be below the count"
    );
    // A duplicated batch (before: "batch 17 is missing").
    let mut dup = b.clone();
    let batch = dup.jobs[0].replicas[0][3].clone();
    dup.jobs[0].replicas[0].insert(3, batch.clone());
    let msg = merge_error(vec![a.clone(), dup]);
    assert!(
        msg.contains(&format!("batch {} appears twice", batch.index)),
        "{msg}"
    );
    // A tally array of the wrong length (before: a panic on an index).
    let mut short = b.clone();
    short.jobs[0].replicas[1][0].tally.values.clear();
    let msg = merge_error(vec![a.clone(), short]);
    assert!(
        msg.contains("has 0 tallies where the job has 1 values"),
        "{msg}"
    );
    // A batch whose sample count is not the plan's (before: merged silently).
    let mut one = b.clone();
    one.jobs[0].replicas[2][1].samples = 1;
    let msg = merge_error(vec![a.clone(), one]);
    assert!(
        msg.contains("has 1 samples where the plan has 128"),
        "{msg}"
    );
    // A batch of another shard's range.
    let mut moved = b.clone();
    moved.jobs[0].replicas[0][0].index = 0;
    let msg = merge_error(vec![a.clone(), moved]);
    assert!(
        msg.contains("is not one of shard 1 of 2's batches"),
        "{msg}"
    );
    // Replicas of the wrong count.
    let mut fewer = b.clone();
    fewer.jobs[0].replicas.pop();
    let msg = merge_error(vec![a.clone(), fewer]);
    assert!(msg.contains("2 replicas where the plan has 3"), "{msg}");
    // A job the suite does not have.
    let mut alien = b.clone();
    alien.jobs[0].case = 99;
    let msg = merge_error(vec![a.clone(), alien]);
    assert!(
        msg.contains("is not an applicable job of the suite"),
        "{msg}"
    );
}

#[test]
fn an_edited_or_foreign_shard_file_is_refused_naming_its_path() {
    let dir = scratch("shard-files");
    file(&dir, "tiny.json", TINY);
    for i in 0..2 {
        let shard = format!("{i}/2");
        let o = furnace(&dir, &["run", "tiny.json", "--shard", &shard]);
        assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
        // The hint names the default folders and the report folder.
        assert!(
            stdout(&o).contains("furnace merge reports/tiny/shard-*-of-2 --out reports/tiny"),
            "{}",
            stdout(&o)
        );
    }
    let p0 = "reports/tiny/shard-0-of-2";
    let p1 = "reports/tiny/shard-1-of-2";
    let good = std::fs::read_to_string(dir.join(p1).join("shard.json")).unwrap();
    let o = furnace(&dir, &["merge", p0, p1, "--out", "merged"]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    // An --out that is a file is refused before the merge, and the file is kept.
    file(&dir, "a-file", "x");
    let o = furnace(&dir, &["merge", p0, p1, "--out", "a-file"]);
    assert_eq!(o.status.code(), Some(2), "{}{}", stdout(&o), stderr(&o));
    assert!(
        stderr(&o).contains("a-file: is a file, not a folder"),
        "{}",
        stderr(&o)
    );
    assert!(stdout(&o).is_empty(), "{}", stdout(&o));
    assert_eq!(std::fs::read_to_string(dir.join("a-file")).unwrap(), "x");
    // Merged into the folder that holds the shards: they are carried over.
    let o = furnace(&dir, &["merge", p0, p1]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(dir.join("reports/tiny/report.json").exists());
    assert!(dir.join(p0).join("shard.json").exists() && dir.join(p1).join("shard.json").exists());

    // A hand-edited mean (before: merged, exit 0).
    let at = good.find("\"mean\":").unwrap() + "\"mean\":".len();
    let digit = good[at..].find(|c: char| c.is_ascii_digit()).unwrap() + at;
    let mut edited = good.clone();
    let d = edited.as_bytes()[digit];
    edited.replace_range(digit..digit + 1, if d == b'9' { "8" } else { "9" });
    std::fs::write(dir.join(p1).join("shard.json"), &edited).unwrap();
    let o = furnace(&dir, &["merge", p0, p1, "--out", "merged2"]);
    assert_eq!(o.status.code(), Some(2), "{}{}", stdout(&o), stderr(&o));
    assert!(
        stderr(&o).contains(&format!(
            "{p1}/shard.json: its content does not match its digest"
        )),
        "{}",
        stderr(&o)
    );
    assert!(!dir.join("merged2/report.json").exists());

    // A bad format names the shard's path, not the suite's (before: "tiny.json is not
    // a furnace shard file").
    std::fs::write(
        dir.join(p1).join("shard.json"),
        good.replace("\"furnace-shard-3\"", "\"furnace-shard-0\""),
    )
    .unwrap();
    let o = furnace(&dir, &["merge", p0, p1]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(&format!(
            "{p1}/shard.json: not a furnace shard file of this version (format \"furnace-shard-0\""
        )),
        "{}",
        stderr(&o)
    );
    // With --out, the hint names that folder.
    let o = furnace(
        &dir,
        &["run", "tiny.json", "--shard", "1/2", "--out", "mine/s1"],
    );
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(
        stdout(&o).contains("furnace merge mine/s1 <the other 1 shard outputs>"),
        "{}",
        stdout(&o)
    );
}

// ---- Fuzzing --------------------------------------------------------------------------
//
// Mutated suites and shard files go through the resolve and merge paths: any outcome but
// a panic (or an abort) is fine. `cargo test` runs a bounded count; a longer run:
//
//     FURNACE_FUZZ_CASES=100000 FURNACE_FUZZ_SEED=1 cargo test --release --test reliability fuzz

use proptest::prelude::*;

fn fuzz_cases(default: u32) -> u32 {
    std::env::var("FURNACE_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// A fixed seed, so that `cargo test` is reproducible; `FURNACE_FUZZ_SEED` picks another.
fn fuzz_seed() -> proptest::test_runner::RngSeed {
    proptest::test_runner::RngSeed::Fixed(
        std::env::var("FURNACE_FUZZ_SEED")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(10),
    )
}

/// Numbers at the edges of what JSON and f64 and u64 hold.
const EXTREMES: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1e308",
    "-1e308",
    "1e400",
    "1e-320",
    "4.9e-324",
    "18446744073709551615",
    "18446744073709551616",
    "9223372036854775808",
    "-9223372036854775809",
    "4611686018427387904",
    "0.9999999999999999",
    "1.0000000000000002",
    "64",
    "65",
    "4097",
    "NaN",
    "null",
    "true",
    "\"\"",
    "[]",
    "{}",
];

#[derive(Clone, Debug)]
enum Mutation {
    /// Flip the bits `mask` of the byte at (a fraction of) the length.
    Flip(f64, u8),
    /// Cut the text at a fraction of its length.
    Truncate(f64),
    /// Put `n` nested `[` (or `{"a":`) at a fraction of the length.
    Nest(f64, usize, bool),
    /// Replace the `k`-th number of the text by an extreme.
    Extreme(usize, usize),
    /// Duplicate a slice of the text.
    Repeat(f64, f64),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (0.0..1.0f64, 1u8..=255).prop_map(|(p, m)| Mutation::Flip(p, m)),
        (0.0..1.0f64).prop_map(Mutation::Truncate),
        (0.0..1.0f64, 1usize..2000, any::<bool>()).prop_map(|(p, n, o)| Mutation::Nest(p, n, o)),
        (0usize..400, 0..EXTREMES.len()).prop_map(|(k, e)| Mutation::Extreme(k, e)),
        (0.0..1.0f64, 0.0..0.2f64).prop_map(|(p, l)| Mutation::Repeat(p, l)),
    ]
}

fn at(bytes: &[u8], p: f64) -> usize {
    ((bytes.len() as f64 * p) as usize).min(bytes.len())
}

/// The byte ranges of the JSON numbers of `text` (outside strings).
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let (mut out, mut i, mut in_string) = (Vec::new(), 0, false);
    while i < text.len() {
        let c = text[i];
        if in_string {
            if c == b'\\' {
                i += 1;
            } else if c == b'"' {
                in_string = false;
            }
        } else if c == b'"' {
            in_string = true;
        } else if c == b'-' || c.is_ascii_digit() {
            let start = i;
            while i < text.len() && (text[i].is_ascii_digit() || b"+-.eE".contains(&text[i])) {
                i += 1;
            }
            out.push((start, i));
            continue;
        }
        i += 1;
    }
    out
}

fn mutate(text: &[u8], ms: &[Mutation]) -> Vec<u8> {
    let mut t = text.to_vec();
    for m in ms {
        match *m {
            Mutation::Flip(p, mask) => {
                let i = at(&t, p);
                if i < t.len() {
                    t[i] ^= mask;
                }
            }
            Mutation::Truncate(p) => {
                let i = at(&t, p);
                t.truncate(i);
            }
            Mutation::Nest(p, n, object) => {
                let i = at(&t, p);
                let unit: &[u8] = if object { b"{\"a\":" } else { b"[" };
                let nest: Vec<u8> = unit.iter().copied().cycle().take(unit.len() * n).collect();
                t.splice(i..i, nest);
            }
            Mutation::Extreme(k, e) => {
                let nums = numbers(&t);
                if !nums.is_empty() {
                    let (a, b) = nums[k % nums.len()];
                    t.splice(a..b, EXTREMES[e].bytes());
                }
            }
            Mutation::Repeat(p, l) => {
                let a = at(&t, p);
                let b = (a + at(&t, l)).min(t.len());
                let piece = t[a..b].to_vec();
                t.splice(b..b, piece);
            }
        }
    }
    t
}

fn shipped_suites() -> Vec<(String, Vec<u8>)> {
    ["quick", "standard", "planted"]
        .iter()
        .map(|n| {
            let p = format!("suites/{n}.json");
            (p.clone(), std::fs::read(&p).unwrap())
        })
        .chain(std::iter::once((
            "tiny.json".into(),
            TINY.as_bytes().to_vec(),
        )))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: fuzz_cases(48),
        failure_persistence: None,
        rng_seed: fuzz_seed(),
        ..ProptestConfig::default()
    })]

    #[test]
    fn fuzz_mutated_suites_resolve_or_are_refused_without_a_panic(
        which in 0usize..4,
        ms in proptest::collection::vec(mutation(), 1..4),
    ) {
        let suites = shipped_suites();
        let (name, text) = &suites[which];
        let bytes = mutate(text, &ms);
        // Through the file reader (limits, UTF-8, BOM) and the resolver.
        let dir = std::env::temp_dir().join(format!("furnace-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("{}.json", which));
        std::fs::write(&path, &bytes).unwrap();
        if let Ok(s) = furnace::suite::ResolvedSuite::load(&path) {
            // What resolves has a plan for every job.
            let _ = furnace::suite::planned_samples(&s, 1, None);
        }
        if let Ok(text) = String::from_utf8(bytes) {
            let _ = furnace::suite::Suite::parse(&text, Path::new(name));
        }
    }
}

/// A sealed shard file of the tiny suite (one shard of one), as JSON.
fn sealed_shard() -> &'static str {
    static TEXT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    TEXT.get_or_init(|| {
        let mut f = tiny_shard(0, 1);
        f.seal();
        serde_json::to_string(&f).unwrap()
    })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: fuzz_cases(48),
        failure_persistence: None,
        rng_seed: fuzz_seed(),
        ..ProptestConfig::default()
    })]

    #[test]
    fn fuzz_mutated_shard_files_merge_or_are_refused_without_a_panic(
        ms in proptest::collection::vec(mutation(), 1..4),
        reseal in any::<bool>(),
    ) {
        let bytes = mutate(sealed_shard().as_bytes(), &ms);
        let dir = std::env::temp_dir().join(format!("furnace-fuzz-shard-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("shard.json");
        // Resealed: the digest matches, so the validation behind it is what is fuzzed.
        let resealed = reseal
            .then(|| serde_json::from_slice::<furnace::suite::ShardFile>(&bytes).ok())
            .flatten()
            .map(|mut f| {
                f.seal();
                serde_json::to_vec(&f).unwrap()
            });
        std::fs::write(&path, resealed.as_deref().unwrap_or(&bytes)).unwrap();
        if let Ok(f) = furnace::suite::ShardFile::read(&path) {
            let _ = furnace::suite::merge_named_shards(vec![("shard.json".into(), f)], None);
        }
    }
}

/// A log redirected into the output folder (`furnace run … --out DIR > DIR/log`) is not a
/// report file: it is carried over, never removed, and the report is written beside it.
#[test]
fn other_files_in_the_output_folder_are_carried_over() {
    let dir = scratch("carry");
    file(&dir, "tiny.json", TINY);
    std::fs::create_dir_all(dir.join("out")).unwrap();
    file(&dir.join("out"), "log", "my log");
    let o = furnace(&dir, &["run", "tiny.json", "--out", "out"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert_eq!(
        std::fs::read_to_string(dir.join("out/log")).unwrap(),
        "my log"
    );
    assert!(dir.join("out/report.json").is_file());
    // The home folder is not a report's, whatever it holds.
    let home = std::fs::canonicalize(&dir).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_furnace"))
        .args(["run", "tiny.json", "--out"])
        .arg(&home)
        .env("HOME", &home)
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("the root or the home folder"),
        "{}",
        stderr(&o)
    );
}

/// `furnace {args}` run in `dir` under an address-space limit of `kilobytes`
/// (`ulimit -v`), with the environment assignments `env` (`""`: none).
#[cfg(target_os = "linux")]
fn limited(dir: &Path, kilobytes: u32, env: &str, args: &str) -> std::process::Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v {kilobytes} && {env} exec {} {args}",
            env!("CARGO_BIN_EXE_furnace")
        ))
        .current_dir(dir)
        .output()
        .unwrap()
}

/// The tiny suite run in `dir` on `threads` workers under an address-space limit of
/// `kilobytes`, into `out`.
#[cfg(target_os = "linux")]
fn run_limited(dir: &Path, kilobytes: u32, threads: u32, out: &str) -> std::process::Output {
    let args = format!("run tiny.json --threads {threads} --out {out}");
    limited(dir, kilobytes, "", &args)
}

/// Asserts that the tiny suite runs (exit 0, no panic, no abort) `times` times in a row
/// on `threads` workers under a limit of `kilobytes`.
#[cfg(target_os = "linux")]
fn runs_every_time(dir: &Path, kilobytes: u32, threads: u32, times: usize) {
    for i in 0..times {
        let o = run_limited(dir, kilobytes, threads, &format!("out{i}"));
        no_panic(&o);
        assert_eq!(
            o.status.code(),
            Some(0),
            "--threads {threads} at {kilobytes} kB, run {i} ({:?}): {}",
            o.status,
            stderr(&o)
        );
    }
}

/// `--threads 16` under a 500 MB address-space limit panicked allocating a thread's
/// stack (issue 10), and later aborted once in CI after its threads had started (glibc's
/// malloc arenas, 64 MiB each, had used up the space): with the arenas bounded
/// (`src/cli/threads.rs`) it runs.
#[cfg(target_os = "linux")]
#[test]
fn many_threads_under_an_address_space_limit_do_not_panic() {
    let dir = scratch("threads");
    file(&dir, "tiny.json", TINY);
    runs_every_time(&dir, 500_000, 16, 1);
}

/// 32 threads at 500 MB, without the arenas bounded: of 50 runs 3 ran, 36 were refused
/// (a thread's stack could not be mapped) and 11 aborted after the pool had started
/// (glibc: "failed to register TLS destructor", or a failed allocation). So 40 runs in a
/// row all running is a chance far below 1e-6 without the bound; with it every run runs.
#[cfg(target_os = "linux")]
#[test]
fn a_wide_pool_under_an_address_space_limit_runs_every_time() {
    let dir = scratch("threads-wide");
    file(&dir, "tiny.json", TINY);
    runs_every_time(&dir, 500_000, 32, 40);
}

/// More threads than the address space holds stacks for are refused before any starts,
/// with the most that fit (256 threads at 500 MB: the last one's signal stack failed
/// and the standard library aborted, 8 runs in 20).
#[cfg(target_os = "linux")]
#[test]
fn threads_past_the_address_space_are_refused_with_the_range() {
    let dir = scratch("threads-past");
    file(&dir, "tiny.json", TINY);
    let o = run_limited(&dir, 500_000, 1000, "out");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("--threads 1000") && err.contains("allowed here: --threads 1 to "),
        "{err}"
    );
    assert!(!dir.join("out").join("report.json").exists());
}

/// The most threads the refusal offers do run, where the limit allows a second malloc
/// arena (600 MB: an arena may hold 128 MiB while it is aligned; before that was counted
/// the message offered 264 there, and 254 aborted in 10 runs of 10).
#[cfg(target_os = "linux")]
#[test]
fn the_most_threads_a_refusal_offers_run() {
    let dir = scratch("threads-most");
    file(&dir, "tiny.json", TINY);
    let refused = run_limited(&dir, 600_000, 100_000, "refused");
    assert_eq!(refused.status.code(), Some(2), "{}", stderr(&refused));
    let err = stderr(&refused);
    let most: u32 = err
        .trim_end()
        .rsplit(' ')
        .next()
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no range in: {err}"));
    assert!(most > 16, "{err}");
    runs_every_time(&dir, 600_000, most, 5);
}

/// A suite's closed forms are integrated on rayon's pool as it loads, and that pool was
/// rayon's default one, started before `--threads` was read (so `--threads 1` ran three
/// workers here) and unchecked: with `RAYON_NUM_THREADS=500` under a 300 MB limit it
/// panicked. The one pool is now started first, and checked like `--threads`.
#[cfg(target_os = "linux")]
#[test]
fn the_default_pool_is_checked_before_the_suite_loads() {
    let dir = scratch("threads-env");
    file(&dir, "tiny.json", TINY);
    let o = limited(
        &dir,
        300_000,
        "RAYON_NUM_THREADS=500",
        "run tiny.json --out out",
    );
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("RAYON_NUM_THREADS=500"),
        "{}",
        stderr(&o)
    );
}

/// A pool wider than the batches the engine keeps in flight (64) panicked choosing how
/// many to sample at once (`clamp` with its bounds crossed); it runs, with the same
/// numbers as one thread.
#[test]
fn more_threads_than_batches_in_flight_give_the_same_report() {
    let dir = scratch("threads-many");
    file(&dir, "tiny.json", TINY);
    let wide = furnace(
        &dir,
        &["run", "tiny.json", "--threads", "100", "--out", "wide"],
    );
    assert_eq!(wide.status.code(), Some(0), "{}", stderr(&wide));
    let one = furnace(
        &dir,
        &["run", "tiny.json", "--threads", "1", "--out", "one"],
    );
    assert_eq!(one.status.code(), Some(0), "{}", stderr(&one));
    let report = |d: &str| without_timing(read_json(&dir.join(d).join("report.json")));
    assert_eq!(report("wide"), report("one"));
}

/// A job that will take long is announced before it samples, from a probe of a few
/// samples (issue 10: albedo 0.999999 was accepted silently and 16 000 samples had not
/// finished after 2 minutes), and Ctrl-C stops it inside its batch, at once.
#[test]
fn a_long_job_is_announced_and_sigterm_stops_it_inside_its_batch() {
    let dir = scratch("long-job");
    file(
        &dir,
        "slow.json",
        r#"{"name": "slow", "seed": 1, "cases": [{"name": "furnace",
        "scene": {"furnace_sphere": {"radius": 1.0, "le": 1.0, "albedo": 0.999999}},
        "sensors": [{"radiance_meter": {"position": [0.2, -0.1, 0.3], "direction": [1, 2, -0.5]}}],
        "estimators": ["path_bsdf"], "budget": {"samples": 16000}, "alpha": 1e-4}]}"#,
    );
    let child = spawn(&dir, &["run", "slow.json", "--out", "out"]);
    std::thread::sleep(Duration::from_secs(2));
    let stopped = Instant::now();
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    // One path of ~10⁶ bounces is the longest a stop waits for (about a second here).
    assert!(
        stopped.elapsed() < Duration::from_secs(20),
        "SIGTERM took {:?}",
        stopped.elapsed()
    );
    no_panic(&o);
    assert!(
        stderr(&o)
            .contains("furnace: warning: job furnace / radiance_meter[0] / path_bsdf will take"),
        "{}",
        stderr(&o)
    );
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(dir.join("out/report.json").exists());
}
