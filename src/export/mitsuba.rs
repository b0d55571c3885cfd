//! Mitsuba 3 scenes: one tree of plugins ([`Node`]) written both as an XML scene file
//! (`mi.load_file`) and as the equivalent `mi.load_dict` Python dictionary, so that the
//! two cannot disagree. Plugin and parameter names are those of the Mitsuba 3 plugin
//! reference (<https://mitsuba.readthedocs.io/en/stable/src/plugin_reference.html>):
//! shapes `sphere` (`center`, `radius`, `flip_normals`), `disk` and `rectangle`
//! (`to_world`), BSDFs `twosided` over `diffuse` (`reflectance`), emitters `area`
//! (`radiance`) and `point` (`position`, `intensity`), sensors `radiancemeter`
//! (`origin`, `direction`), `irradiancemeter` (a child of its shape) and `perspective`
//! (`fov`, `fov_axis`, `to_world`), film `hdrfilm` with a `box` filter, sampler
//! `independent` (`sample_count`).

use super::model::{frame, Lowered, Meter, MeterRegion, Unsupported};
use crate::suite::{LightSpec, MaterialSpec, PrimitiveSpec, ShapeSpec};
use glam::DVec3;
use std::fmt::Write;

/// The integrator the files name by default (the XML's, and the dictionary's when none
/// is given): unidirectional path tracing with no depth limit, Russian roulette from depth 5.
pub const DEFAULT_INTEGRATOR: &str = r#"{"type": "path", "max_depth": -1, "rr_depth": 5}"#;

/// Samples per pixel the files name by default (`$spp`; `furnace external` sets its own).
pub const DEFAULT_SPP: u32 = 1024;

/// A plugin parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Float(f64),
    Int(i64),
    Bool(bool),
    Str(String),
    Point(DVec3),
    Vector(DVec3),
    /// A grey colour (`rgb` with three equal components).
    Grey(f64),
    /// A 4×4 affine transform, rows.
    Matrix([[f64; 4]; 4]),
    LookAt {
        origin: DVec3,
        target: DVec3,
        up: DVec3,
    },
    /// The samples per pixel, a parameter of the file (`$spp`, or `spp=`).
    Spp,
}

/// A plugin: its element (`shape`, `bsdf`, …), type, key (the dictionary key and the XML
/// `id`), parameters and nested plugins.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    pub element: &'static str,
    pub kind: String,
    pub key: String,
    pub params: Vec<(&'static str, Value)>,
    pub children: Vec<Node>,
}

impl Node {
    fn new(element: &'static str, kind: &str, key: &str) -> Self {
        Self {
            element,
            kind: kind.into(),
            key: key.into(),
            params: Vec::new(),
            children: Vec::new(),
        }
    }
    fn param(mut self, name: &'static str, v: Value) -> Self {
        self.params.push((name, v));
        self
    }
    fn child(mut self, n: Node) -> Self {
        self.children.push(n);
        self
    }
}

fn bsdf(material: &MaterialSpec) -> Node {
    let albedo = match *material {
        MaterialSpec::Lambertian { albedo } => albedo,
        _ => 0.0,
    };
    // furnace's Lambertian reflects on both sides; Mitsuba's diffuse on its front only.
    Node::new("bsdf", "twosided", "bsdf")
        .child(Node::new("bsdf", "diffuse", "bsdf").param("reflectance", Value::Grey(albedo)))
}

fn film(width: usize, height: usize) -> Node {
    Node::new("film", "hdrfilm", "film")
        .param("width", Value::Int(width as i64))
        .param("height", Value::Int(height as i64))
        .param("pixel_format", Value::Str("rgb".into()))
        .child(Node::new("rfilter", "box", "rfilter"))
}

fn sensor_parts(n: Node, width: usize, height: usize) -> Node {
    n.child(film(width, height))
        .child(Node::new("sampler", "independent", "sampler").param("sample_count", Value::Spp))
}

/// The affine map with columns `x`, `y`, `z` and translation `o`.
fn matrix(x: DVec3, y: DVec3, z: DVec3, o: DVec3) -> Value {
    Value::Matrix([
        [x.x, y.x, z.x, o.x],
        [x.y, y.y, z.y, o.y],
        [x.z, y.z, z.z, o.z],
        [0.0, 0.0, 0.0, 1.0],
    ])
}

/// A shape as a Mitsuba shape plugin (its material and emission added by the caller).
fn shape(s: &ShapeSpec, key: &str) -> Result<Node, Unsupported> {
    Ok(match *s {
        ShapeSpec::Sphere { center, radius, inward } => Node::new("shape", "sphere", key)
            .param("center", Value::Point(center.into()))
            .param("radius", Value::Float(radius))
            .param("flip_normals", Value::Bool(inward)),
        ShapeSpec::Disk { center, normal, radius } => {
            // The unit disk in z = 0 with normal +z, scaled, turned and moved.
            let (t, b, n) = frame(DVec3::from(normal).normalize());
            Node::new("shape", "disk", key)
                .param("to_world", matrix(t * radius, b * radius, n, center.into()))
        }
        ShapeSpec::Parallelogram { corner, e1, e2 } => {
            let (c, e1, e2) = (DVec3::from(corner), DVec3::from(e1), DVec3::from(e2));
            if e1.dot(e2).abs() > 1e-9 * e1.length() * e2.length() {
                return Err(Unsupported(
                    "a parallelogram whose edges are not perpendicular: Mitsuba 3's `rectangle` is a rectangle, and a mesh file is not written yet".into(),
                ));
            }
            // The square [−1, 1]² in z = 0, normal +z, mapped onto the rectangle.
            let n = e1.cross(e2).normalize();
            Node::new("shape", "rectangle", key)
                .param("to_world", matrix(0.5 * e1, 0.5 * e2, n, c + 0.5 * (e1 + e2)))
        }
        ShapeSpec::Triangle { .. } => {
            return Err(Unsupported(
                "a triangle: Mitsuba 3 reads triangles from mesh files (PLY, OBJ), which the export does not write yet".into(),
            ))
        }
    })
}

fn primitive(p: &PrimitiveSpec, shape_node: Node) -> Node {
    let mut n = shape_node.child(bsdf(&p.material));
    if let Some(le) = p.emission.filter(|&le| le > 0.0) {
        n = n.child(Node::new("emitter", "area", "emitter").param("radiance", Value::Grey(le)));
    }
    n
}

/// The scene tree for `meter` in `scene` (already moved for the meter, see
/// [`super::model::scene_for`]).
pub fn scene_tree(scene: &Lowered, meter: &Meter) -> Result<Node, Unsupported> {
    let mut root = Node::new("scene", "scene", "scene");
    for (i, p) in scene.primitives.iter().enumerate() {
        let mut n = primitive(p, shape(&p.shape, &format!("primitive_{i}"))?);
        if let Meter::Irradiance {
            host,
            region: MeterRegion::Whole,
        } = meter
        {
            if *host == i {
                n = n.child(sensor_parts(
                    Node::new("sensor", "irradiancemeter", "sensor"),
                    1,
                    1,
                ));
            }
        }
        root = root.child(n);
    }
    for (i, l) in scene.lights.iter().enumerate() {
        match *l {
            LightSpec::Point {
                position,
                intensity,
            } => {
                root = root.child(
                    Node::new("emitter", "point", &format!("light_{i}"))
                        .param("position", Value::Point(position.into()))
                        .param("intensity", Value::Grey(intensity)),
                )
            }
            LightSpec::Beam { .. } => {
                return Err(Unsupported(
                    "a collimated beam (see the scene's reason)".into(),
                ))
            }
        }
    }
    match meter {
        Meter::Radiance { origin, direction } => {
            root = root.child(sensor_parts(
                Node::new("sensor", "radiancemeter", "sensor")
                    .param("origin", Value::Point(*origin))
                    .param("direction", Value::Vector(*direction)),
                1,
                1,
            ))
        }
        Meter::Irradiance {
            host,
            region: MeterRegion::Shape { shape: s, .. },
        } => {
            // The region as a shape of its own, with its host's material and emission.
            let host = &scene.primitives[*host];
            let n = primitive(host, shape(s, "meter")?);
            root = root.child(n.child(sensor_parts(
                Node::new("sensor", "irradiancemeter", "sensor"),
                1,
                1,
            )));
        }
        Meter::Irradiance { .. } => {}
        Meter::Pinhole {
            position,
            forward,
            up,
            fov_degrees,
            width,
            height,
        } => {
            root = root.child(sensor_parts(
                Node::new("sensor", "perspective", "sensor")
                    .param("fov", Value::Float(*fov_degrees))
                    .param("fov_axis", Value::Str("x".into()))
                    .param(
                        "to_world",
                        Value::LookAt {
                            origin: *position,
                            target: *position + *forward,
                            up: *up,
                        },
                    ),
                *width,
                *height,
            ))
        }
    }
    Ok(root)
}

fn num(v: f64) -> String {
    format!("{v:?}")
}

fn triple(v: DVec3, sep: &str) -> String {
    [v.x, v.y, v.z].map(num).join(sep)
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace("--", "- -")
}

fn xml_node(out: &mut String, n: &Node, depth: usize) {
    let pad = "    ".repeat(depth);
    // Ids are unique in a file: only the scene's own children carry theirs.
    let id = if depth == 1 {
        format!(" id=\"{}\"", n.key)
    } else {
        String::new()
    };
    let _ = writeln!(out, "{pad}<{} type=\"{}\"{id}>", n.element, n.kind);
    for (name, v) in &n.params {
        let p = format!("{pad}    ");
        let _ = match v {
            Value::Float(x) => writeln!(out, "{p}<float name=\"{name}\" value=\"{}\"/>", num(*x)),
            Value::Int(x) => writeln!(out, "{p}<integer name=\"{name}\" value=\"{x}\"/>"),
            Value::Bool(x) => writeln!(out, "{p}<boolean name=\"{name}\" value=\"{x}\"/>"),
            Value::Str(x) => writeln!(out, "{p}<string name=\"{name}\" value=\"{}\"/>", xml_escape(x)),
            Value::Point(x) => writeln!(out, "{p}<point name=\"{name}\" value=\"{}\"/>", triple(*x, ", ")),
            Value::Vector(x) => writeln!(out, "{p}<vector name=\"{name}\" value=\"{}\"/>", triple(*x, ", ")),
            Value::Grey(x) => writeln!(out, "{p}<rgb name=\"{name}\" value=\"{}\"/>", triple(DVec3::splat(*x), ", ")),
            Value::Matrix(m) => {
                let flat: Vec<String> = m.iter().flatten().map(|&x| num(x)).collect();
                writeln!(out, "{p}<transform name=\"{name}\">\n{p}    <matrix value=\"{}\"/>\n{p}</transform>", flat.join(" "))
            }
            Value::LookAt { origin, target, up } => writeln!(
                out,
                "{p}<transform name=\"{name}\">\n{p}    <lookat origin=\"{}\" target=\"{}\" up=\"{}\"/>\n{p}</transform>",
                triple(*origin, ", "),
                triple(*target, ", "),
                triple(*up, ", ")
            ),
            Value::Spp => writeln!(out, "{p}<integer name=\"{name}\" value=\"$spp\"/>"),
        };
    }
    for c in &n.children {
        xml_node(out, c, depth + 1);
    }
    let _ = writeln!(out, "{pad}</{}>", n.element);
}

/// The XML scene file; `header` lines become a comment at its top.
pub fn xml(tree: &Node, header: &[String]) -> String {
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<!--\n");
    for h in header {
        let _ = writeln!(out, "  {}", xml_escape(h));
    }
    out += "  Render: mitsuba -D spp=1024 this.xml (or mi.load_file(path, spp=1024)).\n-->\n";
    let _ = writeln!(out, "<scene version=\"3.0.0\">");
    let _ = writeln!(out, "    <default name=\"spp\" value=\"{DEFAULT_SPP}\"/>");
    out += "    <integrator type=\"path\">\n        <integer name=\"max_depth\" value=\"-1\"/>\n        <integer name=\"rr_depth\" value=\"5\"/>\n    </integrator>\n";
    for c in &tree.children {
        xml_node(&mut out, c, 1);
    }
    out += "</scene>\n";
    out
}

fn py_str(s: &str) -> String {
    serde_json::to_string(s).expect("a string serialises")
}

fn py_value(v: &Value) -> String {
    match v {
        Value::Float(x) => num(*x),
        Value::Int(x) => x.to_string(),
        Value::Bool(x) => if *x { "True" } else { "False" }.into(),
        Value::Str(x) => py_str(x),
        Value::Point(x) | Value::Vector(x) => format!("[{}]", triple(*x, ", ")),
        Value::Grey(x) => format!(
            "{{\"type\": \"rgb\", \"value\": [{}]}}",
            triple(DVec3::splat(*x), ", ")
        ),
        Value::Matrix(m) => {
            let rows: Vec<String> = m
                .iter()
                .map(|r| format!("[{}]", r.map(num).join(", ")))
                .collect();
            format!("T([{}])", rows.join(", "))
        }
        Value::LookAt { origin, target, up } => format!(
            "T().look_at(origin=[{}], target=[{}], up=[{}])",
            triple(*origin, ", "),
            triple(*target, ", "),
            triple(*up, ", ")
        ),
        Value::Spp => "spp".into(),
    }
}

fn py_node(out: &mut String, n: &Node, depth: usize) {
    let pad = "    ".repeat(depth);
    let _ = writeln!(out, "{{");
    let _ = writeln!(out, "{pad}    \"type\": {},", py_str(&n.kind));
    for (name, v) in &n.params {
        let _ = writeln!(out, "{pad}    {}: {},", py_str(name), py_value(v));
    }
    for c in &n.children {
        let _ = write!(out, "{pad}    {}: ", py_str(&c.key));
        py_node(out, c, depth + 1);
    }
    let _ = writeln!(out, "{pad}}},");
}

/// The Python module whose `scene(integrator=None, spp=1024)` returns the `mi.load_dict`
/// dictionary of the same scene as [`xml`] (call `mi.set_variant` first).
pub fn python(tree: &Node, header: &[String]) -> String {
    let mut out = String::from("\"\"\"Mitsuba 3 scene dictionary, written by furnace export.\n\n");
    for h in header {
        let _ = writeln!(out, "{}", h.replace("\"\"\"", "'''").replace('\\', "/"));
    }
    out += "\nUse: mi.set_variant(\"scalar_rgb\"); mi.render(mi.load_dict(scene(spp=1024)), seed=0)\n\"\"\"\n\nimport mitsuba as mi\n\n";
    let _ = writeln!(out, "DEFAULT_INTEGRATOR = {DEFAULT_INTEGRATOR}\n");
    let _ = writeln!(out, "\ndef scene(integrator=None, spp={DEFAULT_SPP}):");
    out += "    T = mi.ScalarTransform4f\n    return {\n        \"type\": \"scene\",\n        \"integrator\": dict(integrator or DEFAULT_INTEGRATOR),\n";
    for c in &tree.children {
        let _ = write!(out, "        {}: ", py_str(&c.key));
        py_node(&mut out, c, 2);
    }
    out += "    }\n";
    out
}
