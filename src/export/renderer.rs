//! Renderer processes: Mitsuba 3 through its Python API (one driver process,
//! `scripts/mitsuba_driver.py`, serving the whole run), or any program run once per chunk
//! from a command template that prints one number per measurement.

use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::Instant;
use thiserror::Error;

/// The most samples per pixel of one chunk: Mitsuba accumulates a pixel in float32, whose
/// sum of `k` values is off by at most `(k − 1) 2⁻²⁴` of their total (Higham, *Accuracy
/// and Stability of Numerical Algorithms*, 2002, §4.2): 3.9e-3 at 2¹⁶, the limit; the
/// default chunk of 2¹⁰ stays below 6.1e-5, far under any bias a suite resolves.
pub const MAX_SPP_PER_PIXEL: u32 = 1 << 16;

/// The driver script, shipped inside the binary so that `furnace external` runs from anywhere.
pub const MITSUBA_DRIVER: &str = include_str!("../../scripts/mitsuba_driver.py");

#[derive(Debug, Error)]
pub enum RendererError {
    #[error("cannot start {program}: {source}")]
    Spawn {
        program: String,
        source: std::io::Error,
    },
    #[error("{renderer}: {message}")]
    Failed { renderer: String, message: String },
    #[error("{renderer} answered {got} values for a sensor of {want} measurements: {detail}")]
    Count {
        renderer: String,
        got: usize,
        want: usize,
        detail: String,
    },
}

/// One render call's chunk values (one vector of per-measurement values per seed) and its
/// wall time.
#[derive(Clone, Debug, PartialEq)]
pub struct ChunkValues {
    pub values: Vec<Vec<f64>>,
    pub seconds: f64,
}

/// A renderer that renders one exported scene at a time in independent chunks.
pub trait Renderer {
    /// Its name and version, for the report.
    fn version(&self) -> String;
    /// Makes `scene` (an exported file) the scene of the next renders, with `integrator`
    /// (the renderer's own description of it) and `measurements` values per chunk.
    fn load(
        &mut self,
        scene: &Path,
        integrator: &serde_json::Value,
        measurements: usize,
    ) -> Result<(), RendererError>;
    /// One chunk of `spp` samples per pixel for each seed.
    fn render(&mut self, spp: u32, seeds: &[u32]) -> Result<ChunkValues, RendererError>;
}

/// A value as the driver writes it: a number, or `"nan"`, `"inf"`, `"-inf"`.
fn value(v: &serde_json::Value) -> Option<f64> {
    match v {
        serde_json::Value::Number(n) => n.as_f64(),
        serde_json::Value::String(s) => parse_number(s),
        _ => None,
    }
}

/// A number as a program prints it (`nan`, `inf` and `-inf` in any case included).
pub fn parse_number(s: &str) -> Option<f64> {
    let t = s.trim();
    match t.to_ascii_lowercase().as_str() {
        "nan" | "-nan" => Some(f64::NAN),
        "inf" | "+inf" | "infinity" => Some(f64::INFINITY),
        "-inf" | "-infinity" => Some(f64::NEG_INFINITY),
        _ => t.parse().ok(),
    }
}

/// The last lines a process wrote on stderr, kept by a thread that drains it.
#[derive(Clone, Default)]
struct Tail(Arc<Mutex<Vec<String>>>);

impl Tail {
    fn drain(&self, r: impl Read + Send + 'static) {
        let lines = self.0.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(r).lines().map_while(Result::ok) {
                let mut l = lines.lock().unwrap_or_else(|e| e.into_inner());
                l.push(line);
                let excess = l.len().saturating_sub(20);
                l.drain(..excess);
            }
        });
    }
    fn text(&self) -> String {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).join("\n")
    }
}

/// Mitsuba 3 through the Python driver.
pub struct MitsubaRenderer {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
    stderr: Tail,
    variant: String,
    version: String,
    measurements: usize,
}

impl MitsubaRenderer {
    /// Starts `python` on the driver (written to `work_dir`) and checks that `variant`
    /// is one Mitsuba offers.
    pub fn start(python: &Path, work_dir: &Path, variant: &str) -> Result<Self, RendererError> {
        let driver = work_dir.join("mitsuba_driver.py");
        let program = python.display().to_string();
        std::fs::write(&driver, MITSUBA_DRIVER).map_err(|source| RendererError::Spawn {
            program: driver.display().to_string(),
            source,
        })?;
        let mut child = Command::new(python)
            .arg("-u")
            .arg(&driver)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|source| RendererError::Spawn {
                program: program.clone(),
                source,
            })?;
        let stderr = Tail::default();
        if let Some(e) = child.stderr.take() {
            stderr.drain(e);
        }
        let stdin = child.stdin.take().expect("stdin is piped");
        let stdout = BufReader::new(child.stdout.take().expect("stdout is piped"));
        let mut r = Self {
            child,
            stdin,
            stdout,
            stderr,
            variant: variant.into(),
            version: String::new(),
            measurements: 1,
        };
        let hello = r.ask(&serde_json::json!({"op": "hello"}))?;
        let variants: Vec<String> = hello["variants"]
            .as_array()
            .map(|v| {
                v.iter()
                    .filter_map(|s| s.as_str().map(String::from))
                    .collect()
            })
            .unwrap_or_default();
        if !variants.iter().any(|v| v == variant) {
            return Err(r.failed(format!(
                "variant {variant:?} is not one of this Mitsuba's: {}",
                variants.join(", ")
            )));
        }
        r.version = format!(
            "Mitsuba {} (Dr.Jit {}, Python {}), variant {variant}{}",
            hello["mitsuba"].as_str().unwrap_or("?"),
            hello["drjit"].as_str().unwrap_or("?"),
            hello["python"].as_str().unwrap_or("?"),
            match (variant.starts_with("llvm"), hello["libllvm"].as_str()) {
                (true, Some(l)) => format!(", {l}"),
                _ => String::new(),
            }
        );
        Ok(r)
    }

    fn failed(&self, message: String) -> RendererError {
        RendererError::Failed {
            renderer: format!("Mitsuba ({})", self.variant),
            message,
        }
    }

    fn ask(&mut self, req: &serde_json::Value) -> Result<serde_json::Value, RendererError> {
        let sent = writeln!(self.stdin, "{req}").and_then(|()| self.stdin.flush());
        let mut line = String::new();
        let read = sent.and_then(|()| self.stdout.read_line(&mut line));
        if !matches!(read, Ok(n) if n > 0) {
            // The process died (an import error, an abort inside LLVM): say what it said.
            std::thread::sleep(std::time::Duration::from_millis(200));
            let status = self
                .child
                .try_wait()
                .ok()
                .flatten()
                .map_or("running".into(), |s| s.to_string());
            return Err(self.failed(format!(
                "the driver stopped answering ({status}); its stderr ends:\n{}",
                self.stderr.text()
            )));
        }
        let answer: serde_json::Value = serde_json::from_str(&line)
            .map_err(|e| self.failed(format!("unreadable answer {line:?}: {e}")))?;
        if let Some(e) = answer.get("error").and_then(|e| e.as_str()) {
            return Err(self.failed(e.to_string()));
        }
        Ok(answer)
    }

    /// Renders the XML file `scene` (its own integrator) once: for checking that it is the
    /// same scene as its Python module.
    pub fn render_xml(
        &mut self,
        scene: &Path,
        spp: u32,
        seed: u32,
    ) -> Result<Vec<f64>, RendererError> {
        let a = self.ask(&serde_json::json!({"op": "load_xml", "scene": scene, "variant": self.variant, "spp": spp, "seed": seed}))?;
        Ok(a["values"]
            .as_array()
            .map(|v| v.iter().map(|x| value(x).unwrap_or(f64::NAN)).collect())
            .unwrap_or_default())
    }
}

impl Drop for MitsubaRenderer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Renderer for MitsubaRenderer {
    fn version(&self) -> String {
        self.version.clone()
    }

    fn load(
        &mut self,
        scene: &Path,
        integrator: &serde_json::Value,
        measurements: usize,
    ) -> Result<(), RendererError> {
        let a = self.ask(&serde_json::json!({"op": "load", "scene": scene, "variant": self.variant, "integrator": integrator}))?;
        let px = a["pixels"]
            .as_array()
            .map(|p| p.iter().filter_map(|v| v.as_u64()).product::<u64>())
            .unwrap_or(0) as usize;
        if px != measurements {
            return Err(RendererError::Count {
                renderer: self.version.clone(),
                got: px,
                want: measurements,
                detail: format!("{} loads with a film of {px} pixels", scene.display()),
            });
        }
        self.measurements = measurements;
        Ok(())
    }

    fn render(&mut self, spp: u32, seeds: &[u32]) -> Result<ChunkValues, RendererError> {
        let a = self.ask(&serde_json::json!({"op": "render", "spp": spp, "seeds": seeds}))?;
        let rows = a["values"].as_array().cloned().unwrap_or_default();
        let mut values = Vec::with_capacity(rows.len());
        for row in &rows {
            let v: Vec<f64> = row
                .as_array()
                .map(|r| r.iter().map(|x| value(x).unwrap_or(f64::NAN)).collect())
                .unwrap_or_default();
            if v.len() != self.measurements {
                return Err(RendererError::Count {
                    renderer: self.version.clone(),
                    got: v.len(),
                    want: self.measurements,
                    detail: "one chunk's film".into(),
                });
            }
            values.push(v);
        }
        if values.len() != seeds.len() {
            return Err(self.failed(format!(
                "{} chunks answered for {} seeds",
                values.len(),
                seeds.len()
            )));
        }
        Ok(ChunkValues {
            values,
            seconds: a["seconds"].as_f64().unwrap_or(0.0),
        })
    }
}

/// Any renderer, run once per chunk: `template` with `{scene}`, `{seed}` and `{spp}`
/// replaced, through `sh -c`; it prints one number per measurement (whitespace apart).
pub struct CommandRenderer {
    pub template: String,
    scene: PathBuf,
    measurements: usize,
}

impl CommandRenderer {
    pub fn new(template: &str) -> Self {
        Self {
            template: template.into(),
            scene: PathBuf::new(),
            measurements: 1,
        }
    }

    fn command(&self, seed: u32, spp: u32) -> String {
        let quoted = format!(
            "'{}'",
            self.scene.display().to_string().replace('\'', r"'\''")
        );
        self.template
            .replace("{scene}", &quoted)
            .replace("{seed}", &seed.to_string())
            .replace("{spp}", &spp.to_string())
    }
}

impl Renderer for CommandRenderer {
    fn version(&self) -> String {
        format!("command `{}`", self.template)
    }

    fn load(
        &mut self,
        scene: &Path,
        _integrator: &serde_json::Value,
        measurements: usize,
    ) -> Result<(), RendererError> {
        self.scene = scene.to_owned();
        self.measurements = measurements;
        Ok(())
    }

    fn render(&mut self, spp: u32, seeds: &[u32]) -> Result<ChunkValues, RendererError> {
        let start = Instant::now();
        let mut values = Vec::with_capacity(seeds.len());
        for &seed in seeds {
            let cmd = self.command(seed, spp);
            let fail = |message: String| RendererError::Failed {
                renderer: format!("`{cmd}`"),
                message,
            };
            let out = Command::new("sh")
                .arg("-c")
                .arg(&cmd)
                .stdin(Stdio::null())
                .output()
                .map_err(|source| RendererError::Spawn {
                    program: cmd.clone(),
                    source,
                })?;
            if !out.status.success() {
                return Err(fail(format!(
                    "exited with {}: {}",
                    out.status,
                    String::from_utf8_lossy(&out.stderr).trim()
                )));
            }
            let text = String::from_utf8_lossy(&out.stdout);
            let v = text
                .split_whitespace()
                .map(|w| {
                    parse_number(w).ok_or_else(|| fail(format!("printed {w:?}, not a number")))
                })
                .collect::<Result<Vec<f64>, _>>()?;
            if v.len() != self.measurements {
                return Err(RendererError::Count {
                    renderer: format!("`{cmd}`"),
                    got: v.len(),
                    want: self.measurements,
                    detail: format!("it printed {:?}", text.trim()),
                });
            }
            values.push(v);
        }
        Ok(ChunkValues {
            values,
            seconds: start.elapsed().as_secs_f64(),
        })
    }
}
