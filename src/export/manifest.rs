//! `furnace export`: every case × sensor of a suite written in a renderer's format, with
//! the values it should measure and their source, and a manifest (`manifest.json`) that
//! names the files and says what each measurement is. What does not map is listed with
//! the reason, never written wrongly.

use super::mitsuba;
use super::model::{lower_scene, lower_sensor, scene_for, Meter, Unsupported};
use super::pbrt;
use crate::suite::ResolvedSuite;
use serde::Serialize;

/// A renderer's scene format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Format {
    /// Mitsuba 3: an XML scene file and the equivalent `mi.load_dict` Python module.
    Mitsuba3,
    /// pbrt-v4: a `.pbrt` scene file.
    PbrtV4,
}

impl Format {
    pub fn name(self) -> &'static str {
        match self {
            Format::Mitsuba3 => "mitsuba3",
            Format::PbrtV4 => "pbrt-v4",
        }
    }
}

/// One exported case × sensor.
#[derive(Clone, Debug, Serialize)]
pub struct Entry {
    pub case: String,
    pub case_index: usize,
    pub scene: String,
    pub sensor: String,
    pub sensor_index: usize,
    /// The files, in the manifest's folder: for Mitsuba 3 the XML file, then the Python
    /// module; for pbrt-v4 the `.pbrt` file.
    pub files: Vec<String>,
    pub measurements: usize,
    /// What each measurement is.
    pub measurement: String,
    /// Image size for a camera (`[width, height]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub image: Option<[usize; 2]>,
    pub expected: Vec<f64>,
    pub expected_source: String,
    /// How the export differs from furnace's scene, and why it does not change the answer.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    #[serde(skip)]
    pub meter: Option<Meter>,
}

/// A case × sensor not exported, and why.
#[derive(Clone, Debug, Serialize)]
pub struct Skipped {
    pub case: String,
    pub sensor_index: Option<usize>,
    pub reason: String,
}

/// `manifest.json`.
#[derive(Clone, Debug, Serialize)]
pub struct Manifest {
    pub furnace_version: String,
    pub suite: String,
    pub suite_file: String,
    pub format: Format,
    pub exported: Vec<Entry>,
    pub not_exported: Vec<Skipped>,
}

/// An export: the manifest and every file (name, content), the manifest last.
pub struct Export {
    pub manifest: Manifest,
    pub files: Vec<(String, Vec<u8>)>,
}

fn slug(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    let mut out = String::new();
    for part in s.split('-').filter(|p| !p.is_empty()) {
        if !out.is_empty() {
            out.push('-');
        }
        out += part;
    }
    out.chars().take(48).collect()
}

/// Exports every case × sensor of `suite` to `format`; `spp` is the files' default
/// samples per pixel.
pub fn export_suite(suite: &ResolvedSuite, format: Format) -> Export {
    let mut manifest = Manifest {
        furnace_version: env!("CARGO_PKG_VERSION").into(),
        suite: suite.suite.name.clone(),
        suite_file: suite.file.display().to_string(),
        format,
        exported: Vec::new(),
        not_exported: Vec::new(),
    };
    let mut files = Vec::new();
    for case in &suite.cases {
        let lowered = match lower_scene(&case.spec.scene) {
            Ok(l) => l,
            Err(Unsupported(reason)) => {
                manifest.not_exported.push(Skipped {
                    case: case.spec.name.clone(),
                    sensor_index: None,
                    reason,
                });
                continue;
            }
        };
        for (k, sensor) in case.sensors.iter().enumerate() {
            let skip = |reason: String| Skipped {
                case: case.spec.name.clone(),
                sensor_index: Some(k),
                reason,
            };
            let meter = match lower_sensor(case, k, &lowered) {
                Ok(m) => m,
                Err(Unsupported(r)) => {
                    manifest.not_exported.push(skip(r));
                    continue;
                }
            };
            let scene = scene_for(&lowered, &meter);
            let stem = format!(
                "{:02}-{}-{}{k}",
                case.index + 1,
                slug(&case.spec.name),
                sensor.kind
            );
            let header = vec![
                format!(
                    "furnace {} export of suite \"{}\", case \"{}\" (scene {}), sensor {k} ({}).",
                    env!("CARGO_PKG_VERSION"),
                    suite.suite.name,
                    case.spec.name,
                    case.scene_name(),
                    sensor.kind
                ),
                format!("Measurements ({}): {}.", meter.measurements(), meter.what()),
                format!("Expected: {:?} ({}).", sensor.expected, sensor.source),
            ];
            let written: Result<Vec<(String, String)>, Unsupported> = match format {
                Format::Mitsuba3 => mitsuba::scene_tree(&scene, &meter).map(|tree| {
                    vec![
                        (format!("{stem}.xml"), mitsuba::xml(&tree, &header)),
                        (format!("{stem}.py"), mitsuba::python(&tree, &header)),
                    ]
                }),
                Format::PbrtV4 => pbrt::scene_file(&scene, &meter, &header, mitsuba::DEFAULT_SPP)
                    .map(|text| vec![(format!("{stem}.pbrt"), text)]),
            };
            let written = match written {
                Ok(w) => w,
                Err(Unsupported(r)) => {
                    manifest.not_exported.push(skip(r));
                    continue;
                }
            };
            let mut notes = Vec::new();
            if let Meter::Irradiance {
                host,
                region: super::model::MeterRegion::Shape { offset, .. },
            } = &meter
            {
                notes.push(format!("the meter's region is a shape of its own with primitive {host}'s material; primitive {host} is moved back by {offset:e} along its front normal so that the two do not coincide (behind the meter, it is outside the hemisphere the meter sees)"));
            }
            if let (Meter::Radiance { .. }, crate::suite::SensorSpec::RadianceMeterSpec(m)) =
                (&meter, &case.spec.sensors[k])
            {
                if m.on_primitive.is_some() {
                    notes.push(format!("the meter lies on primitive {:?}: its origin is moved along its direction by {:e} of the primitive's size (radiance is constant along a ray in vacuum)", m.on_primitive, super::model::HOST_OFFSET));
                }
            }
            let image = match meter {
                Meter::Pinhole { width, height, .. } => Some([width, height]),
                _ => None,
            };
            manifest.exported.push(Entry {
                case: case.spec.name.clone(),
                case_index: case.index,
                scene: case.scene_name().into(),
                sensor: sensor.kind.into(),
                sensor_index: k,
                files: written.iter().map(|(n, _)| n.clone()).collect(),
                measurements: meter.measurements(),
                measurement: meter.what(),
                image,
                expected: sensor.expected.clone(),
                expected_source: sensor.source.clone(),
                notes,
                meter: Some(meter),
            });
            files.extend(written.into_iter().map(|(n, t)| (n, t.into_bytes())));
        }
    }
    let json = serde_json::to_vec_pretty(&manifest).expect("a manifest serialises");
    files.push(("manifest.json".into(), json));
    Export { manifest, files }
}
