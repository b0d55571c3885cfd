//! `furnace export --to pbrt-v4`, read back (no pbrt binary is available here): every
//! directive, shape, light, camera, material, film, sampler, filter and integrator
//! written is one that pbrt-v4's scene format defines, with its parameter names and types
//! as the format's documentation gives them (<https://pbrt.org/fileformat-v4>: "Cameras",
//! "Samplers", "Film", "Filters", "Integrators", "Shapes", "Lights", "Area Lights",
//! "Materials"); and what the files say is the suite's scene: the shapes' vertices, radii
//! and orientations, the camera and its field of view.

use furnace::export::{export_suite, lower_scene, pbrt_fov, Format};
use furnace::suite::{ResolvedSuite, ShapeSpec};
use glam::DVec3;
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    Str(String),
    Num(f64),
    Open,
    Close,
}

fn tokens(text: &str) -> Vec<Tok> {
    let mut out = Vec::new();
    let mut cs = text.chars().peekable();
    while let Some(&c) = cs.peek() {
        match c {
            '#' => while cs.next().is_some_and(|c| c != '\n') {},
            c if c.is_whitespace() => {
                cs.next();
            }
            '[' | ']' => {
                cs.next();
                out.push(if c == '[' { Tok::Open } else { Tok::Close });
            }
            '"' => {
                cs.next();
                let s: String = cs.by_ref().take_while(|&c| c != '"').collect();
                out.push(Tok::Str(s));
            }
            _ => {
                let mut w = String::new();
                while let Some(&c) = cs.peek() {
                    if c.is_whitespace() || "[]\"#".contains(c) {
                        break;
                    }
                    w.push(c);
                    cs.next();
                }
                out.push(match w.parse::<f64>() {
                    Ok(v) => Tok::Num(v),
                    Err(_) => Tok::Ident(w),
                });
            }
        }
    }
    out
}

/// A directive with its positional numbers, its type (the first quoted string) and its
/// typed parameters (`"type name" [values]`).
#[derive(Debug, Default)]
struct Directive {
    name: String,
    args: Vec<f64>,
    kind: Option<String>,
    params: BTreeMap<String, (String, Vec<Tok>)>,
}

fn directives(text: &str) -> Vec<Directive> {
    let toks = tokens(text);
    let mut out: Vec<Directive> = Vec::new();
    let mut i = 0;
    while i < toks.len() {
        match &toks[i] {
            Tok::Ident(name) => out.push(Directive {
                name: name.clone(),
                ..Default::default()
            }),
            Tok::Num(v) => out
                .last_mut()
                .expect("a number after a directive")
                .args
                .push(*v),
            Tok::Str(s) => {
                let d = out.last_mut().expect("a string after a directive");
                let typed: Vec<&str> = s.split_whitespace().collect();
                if d.kind.is_none() && typed.len() == 1 {
                    d.kind = Some(s.clone());
                } else {
                    assert_eq!(
                        typed.len(),
                        2,
                        "parameter {s:?} of {} is not \"type name\"",
                        d.name
                    );
                    assert_eq!(
                        toks.get(i + 1),
                        Some(&Tok::Open),
                        "parameter {s:?} has no [ values ]"
                    );
                    let end = i
                        + 2
                        + toks[i + 2..]
                            .iter()
                            .position(|t| *t == Tok::Close)
                            .expect("a closing ]");
                    d.params.insert(
                        typed[1].into(),
                        (typed[0].into(), toks[i + 2..end].to_vec()),
                    );
                    i = end;
                }
            }
            t => panic!("unexpected {t:?}"),
        }
        i += 1;
    }
    out
}

/// pbrt-v4's directives with their positional argument counts (fileformat-v4,
/// "Transformations" and "Scene-wide rendering options").
const DIRECTIVES: &[(&str, usize)] = &[
    ("Scale", 3),
    ("LookAt", 9),
    ("Translate", 3),
    ("Rotate", 4),
    ("Camera", 0),
    ("Sampler", 0),
    ("Integrator", 0),
    ("Film", 0),
    ("PixelFilter", 0),
    ("WorldBegin", 0),
    ("AttributeBegin", 0),
    ("AttributeEnd", 0),
    ("ReverseOrientation", 0),
    ("Material", 0),
    ("AreaLightSource", 0),
    ("LightSource", 0),
    ("Shape", 0),
];

/// For each typed directive, the types pbrt-v4 defines that the export may write, with the
/// parameters (name, type) each takes (a subset of the documented ones).
fn definitions() -> BTreeMap<(&'static str, &'static str), Vec<(&'static str, &'static str)>> {
    BTreeMap::from([
        (
            ("Camera", "perspective"),
            vec![
                ("fov", "float"),
                ("lensradius", "float"),
                ("focaldistance", "float"),
                ("frameaspectratio", "float"),
                ("screenwindow", "float"),
            ],
        ),
        (
            ("Sampler", "independent"),
            vec![("pixelsamples", "integer"), ("seed", "integer")],
        ),
        (
            ("Integrator", "path"),
            vec![
                ("maxdepth", "integer"),
                ("regularize", "bool"),
                ("lightsampler", "string"),
            ],
        ),
        (
            ("Film", "rgb"),
            vec![
                ("xresolution", "integer"),
                ("yresolution", "integer"),
                ("filename", "string"),
                ("iso", "float"),
                ("exposuretime", "float"),
            ],
        ),
        (
            ("PixelFilter", "box"),
            vec![("xradius", "float"), ("yradius", "float")],
        ),
        (("Material", "diffuse"), vec![("reflectance", "rgb")]),
        (
            ("AreaLightSource", "diffuse"),
            vec![("L", "rgb"), ("scale", "float"), ("twosided", "bool")],
        ),
        (
            ("LightSource", "point"),
            vec![
                ("I", "rgb"),
                ("from", "point3"),
                ("scale", "float"),
                ("power", "float"),
            ],
        ),
        (
            ("Shape", "sphere"),
            vec![
                ("radius", "float"),
                ("zmin", "float"),
                ("zmax", "float"),
                ("phimax", "float"),
            ],
        ),
        (
            ("Shape", "disk"),
            vec![
                ("radius", "float"),
                ("height", "float"),
                ("innerradius", "float"),
                ("phimax", "float"),
            ],
        ),
        (
            ("Shape", "trianglemesh"),
            vec![
                ("P", "point3"),
                ("indices", "integer"),
                ("N", "normal"),
                ("uv", "point2"),
            ],
        ),
    ])
}

fn nums(t: &[Tok]) -> Vec<f64> {
    t.iter()
        .map(|t| match t {
            Tok::Num(v) => *v,
            t => panic!("{t:?} is not a number"),
        })
        .collect()
}

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).length() <= 1e-9 * (1.0 + a.length())
}

/// Rodrigues' rotation of `v` by `deg` degrees about unit `axis` (pbrt's `Rotate`).
fn rotate(v: DVec3, deg: f64, axis: DVec3) -> DVec3 {
    let (s, c) = deg.to_radians().sin_cos();
    v * c + axis.cross(v) * s + axis * axis.dot(v) * (1.0 - c)
}

fn check_suite(path: &Path) -> usize {
    let suite = ResolvedSuite::load(path).unwrap();
    let export = export_suite(&suite, Format::PbrtV4);
    let defs = definitions();
    let files: BTreeMap<_, _> = export.files.iter().cloned().collect();
    for entry in &export.manifest.exported {
        assert_eq!(entry.files.len(), 1);
        let text = String::from_utf8(files[&entry.files[0]].clone()).unwrap();
        let ds = directives(&text);
        let case = &suite.cases[entry.case_index];
        let lowered = lower_scene(&case.spec.scene).unwrap();
        let mut shapes = Vec::new();
        let mut attrs: Vec<Directive> = Vec::new();
        for d in ds {
            let &(_, nargs) = DIRECTIVES
                .iter()
                .find(|(n, _)| *n == d.name)
                .unwrap_or_else(|| {
                    panic!("{}: {} is not a pbrt-v4 directive", entry.files[0], d.name)
                });
            assert_eq!(d.args.len(), nargs, "{} takes {nargs} numbers", d.name);
            if let Some(kind) = &d.kind {
                let allowed = defs
                    .get(&(d.name.as_str(), kind.as_str()))
                    .unwrap_or_else(|| {
                        panic!("{} {kind:?} is not one the export may write", d.name)
                    });
                for (name, (ty, _)) in &d.params {
                    assert!(
                        allowed.iter().any(|(n, t)| n == name && t == ty),
                        "{} {kind:?}: \"{ty} {name}\" is not a parameter of pbrt-v4's",
                        d.name
                    );
                }
            }
            match d.name.as_str() {
                "AttributeBegin" => attrs.clear(),
                "Shape" => shapes.push((std::mem::take(&mut attrs), d)),
                "Camera" => {
                    let [w, h] = entry.image.unwrap();
                    let crate_fov = match &case.spec.sensors[entry.sensor_index] {
                        furnace::suite::SensorSpec::PinholeSpec(p) => p.fov_degrees,
                        _ => panic!("only cameras are exported to pbrt"),
                    };
                    assert_eq!(nums(&d.params["fov"].1), vec![pbrt_fov(crate_fov, w, h)]);
                }
                "Film" => {
                    let [w, h] = entry.image.unwrap();
                    assert_eq!(nums(&d.params["xresolution"].1), vec![w as f64]);
                    assert_eq!(nums(&d.params["yresolution"].1), vec![h as f64]);
                }
                _ => attrs.push(d),
            }
        }
        // The shapes, in order, are the scene's primitives.
        assert_eq!(shapes.len(), lowered.primitives.len(), "{}", entry.files[0]);
        for ((attrs, shape), p) in shapes.iter().zip(&lowered.primitives) {
            let translate = attrs
                .iter()
                .find(|a| a.name == "Translate")
                .map_or(DVec3::ZERO, |t| DVec3::new(t.args[0], t.args[1], t.args[2]));
            let reversed = attrs.iter().any(|a| a.name == "ReverseOrientation");
            let emits = attrs
                .iter()
                .find(|a| a.name == "AreaLightSource")
                .map(|a| nums(&a.params["L"].1));
            assert_eq!(emits, p.emission.filter(|&e| e > 0.0).map(|e| vec![e; 3]));
            match (&p.shape, shape.kind.as_deref().unwrap()) {
                (
                    &ShapeSpec::Sphere {
                        center,
                        radius,
                        inward,
                    },
                    "sphere",
                ) => {
                    assert!(close(translate, center.into()));
                    assert_eq!(nums(&shape.params["radius"].1), vec![radius]);
                    assert_eq!(
                        reversed, inward,
                        "ReverseOrientation turns a sphere inside out"
                    );
                }
                (
                    &ShapeSpec::Disk {
                        center,
                        normal,
                        radius,
                    },
                    "disk",
                ) => {
                    assert!(close(translate, center.into()));
                    assert_eq!(nums(&shape.params["radius"].1), vec![radius]);
                    let n = attrs
                        .iter()
                        .find(|a| a.name == "Rotate")
                        .map_or(DVec3::Z, |r| {
                            rotate(
                                DVec3::Z,
                                r.args[0],
                                DVec3::new(r.args[1], r.args[2], r.args[3]),
                            )
                        });
                    assert!(
                        close(n, DVec3::from(normal).normalize()),
                        "the disk faces {n}, not {normal:?}"
                    );
                }
                (&ShapeSpec::Parallelogram { corner, e1, e2 }, "trianglemesh") => {
                    let pts: Vec<DVec3> = nums(&shape.params["P"].1)
                        .chunks(3)
                        .map(|c| DVec3::new(c[0], c[1], c[2]))
                        .collect();
                    let idx = nums(&shape.params["indices"].1);
                    let (c, e1, e2) = (DVec3::from(corner), DVec3::from(e1), DVec3::from(e2));
                    assert!(
                        close(pts[0], c)
                            && close(pts[1], c + e1)
                            && close(pts[2], c + e1 + e2)
                            && close(pts[3], c + e2)
                    );
                    for t in idx.chunks(3) {
                        let [a, b, d] = [t[0], t[1], t[2]].map(|i| pts[i as usize]);
                        // pbrt's triangle normal (p1 − p0) × (p2 − p0) is the primitive's.
                        assert!(
                            (b - a)
                                .cross(d - a)
                                .normalize()
                                .dot(e1.cross(e2).normalize())
                                > 1.0 - 1e-12
                        );
                    }
                }
                (&ShapeSpec::Triangle { vertices }, "trianglemesh") => {
                    let pts = nums(&shape.params["P"].1);
                    assert_eq!(pts, vertices.concat());
                    assert_eq!(nums(&shape.params["indices"].1), vec![0.0, 1.0, 2.0]);
                }
                (s, k) => panic!("primitive {s:?} written as {k:?}"),
            }
        }
        let lights = tokens(&text)
            .iter()
            .filter(|t| **t == Tok::Ident("LightSource".into()))
            .count();
        assert_eq!(lights, lowered.lights.len());
    }
    export.manifest.exported.len()
}

#[test]
fn the_shipped_mitsuba_suites_read_back_as_pbrt_v4() {
    assert_eq!(
        check_suite(Path::new("suites/mitsuba.json")),
        2,
        "the two cameras"
    );
    assert_eq!(check_suite(Path::new("suites/mitsuba-camera.json")), 1);
}

#[test]
fn spheres_disks_boxes_points_and_triangles_read_back_as_pbrt_v4() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("shapes.json");
    std::fs::write(&path, r#"{"name": "shapes", "seed": 1, "cases": [
      {"name": "box", "scene": {"furnace_box": {}}, "sensors": [{"pinhole": {"position": [0.5, 1, 0.25], "forward": [0.1, 1, 0], "up": [0, 0, 1], "fov_degrees": 50, "width": 3, "height": 2}}],
       "estimators": ["path_nee"], "budget": {"samples": 1000}, "alpha": 1e-4},
      {"name": "point", "scene": {"plane_under_point_light": {}}, "sensors": [{"pinhole": {"position": [0, 0, 1], "forward": [0, 0, -1], "up": [0, 1, 0], "fov_degrees": 33.4, "width": 2, "height": 2}}],
       "estimators": ["path_nee"], "budget": {"samples": 1000}, "alpha": 1e-4},
      {"name": "own", "scene": {"primitives": {"primitives": [
          {"shape": {"sphere": {"center": [0.5, -0.2, 0.1], "radius": 3, "inward": true}}, "material": {"lambertian": {"albedo": 0.3}}, "emission": 1.5},
          {"shape": {"disk": {"center": [0.1, 0.2, 0.3], "normal": [0.3, -0.4, 0.5], "radius": 0.4}}, "material": "black", "emission": 2.0},
          {"shape": {"disk": {"center": [0.1, -0.2, 0.3], "normal": [0, 0, -1], "radius": 0.2}}, "material": "black", "emission": 2.0},
          {"shape": {"triangle": {"vertices": [[1, 0, 0.5], [0, 1, 0.5], [0, 0, 1.5]]}}, "material": {"lambertian": {"albedo": 0.2}}}]}},
       "sensors": [{"pinhole": {"position": [0, 0, 0], "forward": [0, 0, 1], "up": [0, 1, 0], "fov_degrees": 30, "width": 1, "height": 1}}],
       "estimators": ["path_nee"], "expected": {"given": [{"values": [1.0], "source": "a test"}]}, "budget": {"samples": 1000}, "alpha": 1e-4},
      {"name": "beam", "scene": {"plane_under_beam": {}}, "sensors": [{"pinhole": {"position": [0, 0, 1], "forward": [0, 0, -1], "up": [0, 1, 0], "fov_degrees": 33.4, "width": 2, "height": 2}}],
       "estimators": ["path_nee"], "budget": {"samples": 1000}, "alpha": 1e-4}
    ]}"#).unwrap();
    assert_eq!(check_suite(&path), 3);
    let suite = ResolvedSuite::load(&path).unwrap();
    let m = export_suite(&suite, Format::PbrtV4).manifest;
    assert_eq!(m.not_exported.len(), 1);
    assert!(
        m.not_exported[0].reason.contains("beam"),
        "{:?}",
        m.not_exported
    );
}
