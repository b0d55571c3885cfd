//! `furnace export`: a suite's scenes and sensors in Mitsuba 3's or pbrt-v4's format.

use super::{bad_input, print_out};
use crate::export::{export_suite, Format};
use crate::report::write_atomically;
use crate::suite::ResolvedSuite;
use std::fmt::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// A format on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FormatArg {
    /// Mitsuba 3: an XML scene file and the equivalent `mi.load_dict` Python module.
    Mitsuba3,
    /// pbrt-v4: a `.pbrt` scene file (pinhole cameras only).
    PbrtV4,
}

impl FormatArg {
    pub fn format(self) -> Format {
        match self {
            FormatArg::Mitsuba3 => Format::Mitsuba3,
            FormatArg::PbrtV4 => Format::PbrtV4,
        }
    }
}

pub fn export(suite: PathBuf, to: FormatArg, out: Option<PathBuf>) -> ExitCode {
    let suite = match ResolvedSuite::load(&suite) {
        Ok(s) => s,
        Err(e) => return bad_input(e),
    };
    let format = to.format();
    let dir = out.unwrap_or_else(|| {
        PathBuf::from("exports").join(format!("{}-{}", suite.suite.name, format.name()))
    });
    let export = export_suite(&suite, format);
    if let Err(e) = std::fs::create_dir_all(&dir) {
        return bad_input(format!("cannot create {}: {e}", dir.display()));
    }
    for (name, bytes) in &export.files {
        if let Err(e) = write_atomically(&dir.join(name), bytes) {
            return bad_input(format!("cannot write {}: {e}", dir.join(name).display()));
        }
    }
    let m = &export.manifest;
    let mut text = String::new();
    for e in &m.exported {
        let _ = writeln!(
            text,
            "{} · sensor {} ({}): {} — expected {:?}",
            e.case,
            e.sensor_index,
            e.sensor,
            e.files.join(", "),
            e.expected
        );
    }
    for s in &m.not_exported {
        let which = s
            .sensor_index
            .map_or("every sensor".to_string(), |k| format!("sensor {k}"));
        let _ = writeln!(text, "{} · {which}: not exported: {}", s.case, s.reason);
    }
    let _ = writeln!(
        text,
        "{} exported, {} not: {}",
        m.exported.len(),
        m.not_exported.len(),
        dir.join("manifest.json").display()
    );
    print_out(&text);
    if m.exported.is_empty() {
        return bad_input(format!(
            "nothing in {} can be exported to {}",
            suite.file.display(),
            format.name()
        ));
    }
    ExitCode::SUCCESS
}
