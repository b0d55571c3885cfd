//! What is exported: a case's scene lowered to primitives (the suite's own
//! [`PrimitiveSpec`] and [`LightSpec`], whatever scene the case names) and a sensor
//! lowered to what a renderer measures. A part that a renderer's format cannot say is
//! refused with the reason ([`Unsupported`]), never approximated.

use crate::scene::named::{PlaneUnderDisk, PlaneUnderRectangle};
use crate::scene::shape::{AxisAlignedBox, Orientation};
use crate::scene::PrimitiveId;
use crate::suite::{
    LightSpec, MaterialSpec, PrimitiveSpec, RegionSpec, ResolvedCase, SceneSpec, SensorSpec,
    ShapeSpec,
};
use glam::DVec3;
use std::fmt;

/// Why a case or a sensor is not exported.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unsupported(pub String);

impl fmt::Display for Unsupported {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

fn unsupported<T>(reason: impl Into<String>) -> Result<T, Unsupported> {
    Err(Unsupported(reason.into()))
}

/// A scene as primitives (in the order of the built scene's primitive ids) and delta
/// lights.
#[derive(Clone, Debug, PartialEq)]
pub struct Lowered {
    pub primitives: Vec<PrimitiveSpec>,
    pub lights: Vec<LightSpec>,
}

fn a(v: DVec3) -> [f64; 3] {
    v.to_array()
}

/// The receiving plane `[−s, s]² × {0}`, normal `+z`, of the "plane under a light" scenes.
fn receiver(albedo: f64, s: f64) -> PrimitiveSpec {
    PrimitiveSpec {
        shape: ShapeSpec::Parallelogram {
            corner: [-s, -s, 0.0],
            e1: [2.0 * s, 0.0, 0.0],
            e2: [0.0, 2.0 * s, 0.0],
        },
        material: MaterialSpec::Lambertian { albedo },
        emission: None,
    }
}

const BEAM: &str = "a collimated beam of finite radius: Mitsuba 3's `directional` and pbrt-v4's `distant` lights are unbounded (they would light the whole plane), so the beam is not one of their lights";

/// Lowers a case's scene to primitives, built from the named scene's own constructors
/// where the geometry is derived (a tilted rectangle, a box's faces).
pub fn lower_scene(spec: &SceneSpec) -> Result<Lowered, Unsupported> {
    let scene_err = |e: crate::scene::SceneError| Unsupported(e.to_string());
    let (primitives, lights) = match spec {
        SceneSpec::FurnaceSphere(s) => (
            vec![PrimitiveSpec {
                shape: ShapeSpec::Sphere {
                    center: [0.0; 3],
                    radius: s.radius,
                    inward: true,
                },
                material: MaterialSpec::Lambertian { albedo: s.albedo },
                emission: Some(s.le),
            }],
            vec![],
        ),
        SceneSpec::FurnaceBox(s) => {
            let b = AxisAlignedBox::new(DVec3::ZERO, DVec3::from_array(s.size), Orientation::Inward)
                .map_err(scene_err)?;
            let faces = b
                .faces()
                .iter()
                .map(|f| PrimitiveSpec {
                    shape: ShapeSpec::Parallelogram {
                        corner: a(f.corner()),
                        e1: a(f.edges().0),
                        e2: a(f.edges().1),
                    },
                    material: MaterialSpec::Lambertian { albedo: s.albedo },
                    emission: Some(s.le),
                })
                .collect();
            (faces, vec![])
        }
        SceneSpec::PlaneUnderDisk(s) => {
            let named = PlaneUnderDisk::new(s.radius, s.height, s.le, s.albedo, s.half_size)
                .map_err(scene_err)?;
            let d = named.light();
            (
                vec![
                    receiver(s.albedo, s.half_size),
                    PrimitiveSpec {
                        shape: ShapeSpec::Disk {
                            center: a(d.center()),
                            normal: a(d.normal()),
                            radius: d.radius(),
                        },
                        material: MaterialSpec::Black,
                        emission: Some(s.le),
                    },
                ],
                vec![],
            )
        }
        SceneSpec::PlaneUnderRectangle(s) => {
            let named = PlaneUnderRectangle::tilted(
                s.width,
                s.depth,
                s.height,
                s.tilt_degrees.to_radians(),
                s.le,
                s.albedo,
                s.half_size,
            )
            .map_err(scene_err)?;
            let l = named.light();
            (
                vec![
                    receiver(s.albedo, s.half_size),
                    PrimitiveSpec {
                        shape: ShapeSpec::Parallelogram {
                            corner: a(l.corner()),
                            e1: a(l.edges().0),
                            e2: a(l.edges().1),
                        },
                        material: MaterialSpec::Black,
                        emission: Some(s.le),
                    },
                ],
                vec![],
            )
        }
        SceneSpec::PlaneUnderPointLight(s) => (
            vec![receiver(s.albedo, s.half_size)],
            vec![LightSpec::Point {
                position: s.position,
                intensity: s.intensity,
            }],
        ),
        SceneSpec::PlaneUnderBeam(_) => return unsupported(BEAM),
        SceneSpec::Primitives(c) => (c.primitives.clone(), c.lights.clone()),
        other => {
            return unsupported(format!(
                "scene `{}`: {}",
                other.name(),
                match other {
                    SceneSpec::SplitSphere(_) | SceneSpec::PartlyEmittingSphere(_) =>
                        "its emission and albedo change across one sphere (zones), which neither format can put on one shape",
                    _ => "its smooth dielectric is not exported (furnace's is one index for all wavelengths; exporting it is not done yet)",
                }
            ))
        }
    };
    for p in &primitives {
        match p.material {
            MaterialSpec::Black | MaterialSpec::Lambertian { .. } => {}
            _ => {
                return unsupported(format!(
                "material {:?}: only `black` and `lambertian` map to the renderers' diffuse BSDF",
                p.material
            ))
            }
        }
    }
    if lights.iter().any(|l| matches!(l, LightSpec::Beam { .. })) {
        return unsupported(BEAM);
    }
    Ok(Lowered { primitives, lights })
}

/// The part of an irradiance meter's host primitive it averages over.
#[derive(Clone, Debug, PartialEq)]
pub enum MeterRegion {
    /// The whole primitive: the renderer's meter is attached to it.
    Whole,
    /// A disk or rectangle lying on a planar primitive: a shape of its own, with the host's
    /// material, while the host moves back by `offset` along its front normal so that the
    /// two do not coincide (the meter sees only its front hemisphere, which the host,
    /// behind it, is not in).
    Shape { shape: ShapeSpec, offset: f64 },
}

/// A sensor as a renderer measures it.
#[derive(Clone, Debug, PartialEq)]
pub enum Meter {
    /// `Li(origin, direction)`: the radiance arriving at `origin` from `direction`, which
    /// is also where the renderer's meter looks (its ray's direction).
    Radiance { origin: DVec3, direction: DVec3 },
    /// The mean irradiance over `region` of primitive `host`.
    Irradiance { host: usize, region: MeterRegion },
    /// A pinhole camera with the horizontal field of view `fov_degrees` across `width`.
    Pinhole {
        position: DVec3,
        forward: DVec3,
        up: DVec3,
        fov_degrees: f64,
        width: usize,
        height: usize,
    },
}

impl Meter {
    /// How many measurements it takes.
    pub fn measurements(&self) -> usize {
        match self {
            Meter::Pinhole { width, height, .. } => width * height,
            _ => 1,
        }
    }

    /// What each measurement is, in words.
    pub fn what(&self) -> String {
        match self {
            Meter::Radiance { .. } => "the radiance arriving at the meter's point from its direction, Li(p, ω) = L(x_M(p, ω), −ω)".into(),
            Meter::Irradiance { region: MeterRegion::Whole, host } => format!("the irradiance averaged over the whole of primitive {host} (front side)"),
            Meter::Irradiance { host, .. } => format!("the irradiance averaged over the meter's region on primitive {host} (front side)"),
            Meter::Pinhole { width, height, .. } => format!("pixel j = row·{width} + col of a {width}×{height} image (rows top to bottom): the mean radiance over the pixel's patch of the image plane (box filter)"),
        }
    }
}

fn unit(v: [f64; 3]) -> DVec3 {
    DVec3::from_array(v).normalize()
}

/// A planar primitive's front normal, or why the meter cannot lie on it as a shape.
fn plane_normal(p: &PrimitiveSpec) -> Option<DVec3> {
    match p.shape {
        ShapeSpec::Disk { normal, .. } => Some(unit(normal)),
        ShapeSpec::Parallelogram { e1, e2, .. } => Some(
            DVec3::from_array(e1)
                .cross(DVec3::from_array(e2))
                .normalize(),
        ),
        ShapeSpec::Triangle {
            vertices: [v0, v1, v2],
        } => {
            let (v0, v1, v2) = (DVec3::from(v0), DVec3::from(v1), DVec3::from(v2));
            Some((v1 - v0).cross(v2 - v0).normalize())
        }
        ShapeSpec::Sphere { .. } => None,
    }
}

/// The size of a shape, for the offset of a host behind a meter.
fn extent(s: &ShapeSpec) -> f64 {
    match *s {
        ShapeSpec::Sphere { radius, .. } | ShapeSpec::Disk { radius, .. } => radius,
        ShapeSpec::Parallelogram { e1, e2, .. } => {
            DVec3::from(e1).length().max(DVec3::from(e2).length())
        }
        ShapeSpec::Triangle {
            vertices: [v0, v1, v2],
        } => {
            let (v0, v1, v2) = (DVec3::from(v0), DVec3::from(v1), DVec3::from(v2));
            (v1 - v0).length().max((v2 - v0).length())
        }
    }
}

/// Relative offset of a host primitive behind its meter: far above float32 rounding
/// (6e-8 relative) at the host's size, small beside every distance in the scene.
pub const HOST_OFFSET: f64 = 1e-5;

/// Lowers sensor `index` of `case` (whose scene lowered to `scene`).
pub fn lower_sensor(
    case: &ResolvedCase,
    index: usize,
    scene: &Lowered,
) -> Result<Meter, Unsupported> {
    match &case.spec.sensors[index] {
        SensorSpec::RadianceMeterSpec(m) => {
            let direction = unit(m.direction);
            let mut origin = DVec3::from_array(m.position);
            if let Some(i) = m.on_primitive {
                // On a surface: the meter's ray starts a hair along its direction (Li is
                // constant along a ray in vacuum), so that the renderer's float32 ray
                // does not start inside the surface.
                origin = case.scene.surface_point(PrimitiveId(i), origin).point;
                let host = scene.primitives.get(i).map_or(1.0, |p| extent(&p.shape));
                origin += direction * HOST_OFFSET * host.max(1e-3);
            }
            Ok(Meter::Radiance { origin, direction })
        }
        SensorSpec::IrradianceMeterSpec(m) => {
            let host = scene
                .primitives
                .get(m.primitive)
                .ok_or_else(|| Unsupported(format!("primitive {} does not exist", m.primitive)))?;
            let region = match &m.region {
                RegionSpec::Whole => MeterRegion::Whole,
                region => {
                    let Some(n) = plane_normal(host) else {
                        return unsupported(
                            "an irradiance meter on part of a sphere: the renderers' meters average over a whole shape, and a spherical cap is not one of their shapes",
                        );
                    };
                    let shape = match *region {
                        RegionSpec::Disk { center, radius, .. } => ShapeSpec::Disk {
                            center,
                            normal: n.to_array(),
                            radius,
                        },
                        RegionSpec::Rectangle { corner, e1, e2 } => {
                            let (c, e1, e2) =
                                (DVec3::from(corner), DVec3::from(e1), DVec3::from(e2));
                            // The same front side as the host's.
                            let (c, e1, e2) = if e1.cross(e2).dot(n) >= 0.0 {
                                (c, e1, e2)
                            } else {
                                (c, e2, e1)
                            };
                            ShapeSpec::Parallelogram {
                                corner: a(c),
                                e1: a(e1),
                                e2: a(e2),
                            }
                        }
                        RegionSpec::Whole => unreachable!("matched above"),
                    };
                    MeterRegion::Shape {
                        shape,
                        offset: HOST_OFFSET * extent(&host.shape),
                    }
                }
            };
            Ok(Meter::Irradiance {
                host: m.primitive,
                region,
            })
        }
        SensorSpec::PinholeSpec(p) => Ok(Meter::Pinhole {
            position: DVec3::from_array(p.position),
            forward: unit(p.forward),
            up: unit(p.up),
            fov_degrees: p.fov_degrees,
            width: p.width,
            height: p.height,
        }),
    }
}

/// `shape` moved by `by` (a translation).
pub fn translated(shape: &ShapeSpec, by: DVec3) -> ShapeSpec {
    let t = |p: [f64; 3]| (DVec3::from(p) + by).to_array();
    match *shape {
        ShapeSpec::Sphere {
            center,
            radius,
            inward,
        } => ShapeSpec::Sphere {
            center: t(center),
            radius,
            inward,
        },
        ShapeSpec::Disk {
            center,
            normal,
            radius,
        } => ShapeSpec::Disk {
            center: t(center),
            normal,
            radius,
        },
        ShapeSpec::Parallelogram { corner, e1, e2 } => ShapeSpec::Parallelogram {
            corner: t(corner),
            e1,
            e2,
        },
        ShapeSpec::Triangle {
            vertices: [v0, v1, v2],
        } => ShapeSpec::Triangle {
            vertices: [t(v0), t(v1), t(v2)],
        },
    }
}

/// The scene a meter is exported in: an irradiance meter on part of a primitive moves the
/// host back by the offset, along the host's front normal.
pub fn scene_for(scene: &Lowered, meter: &Meter) -> Lowered {
    let mut out = scene.clone();
    if let Meter::Irradiance {
        host,
        region: MeterRegion::Shape { offset, .. },
    } = meter
    {
        let p = &mut out.primitives[*host];
        let n = plane_normal(p).unwrap_or(DVec3::ZERO);
        p.shape = translated(&p.shape, -n * *offset);
    }
    out
}

/// An orthonormal right-handed frame `(t, b, n)` about unit `n` (Duff et al., "Building
/// an Orthonormal Basis, Revisited", JCGT 6(1), 2017).
pub fn frame(n: DVec3) -> (DVec3, DVec3, DVec3) {
    let sign = 1f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    let t = DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    let bt = DVec3::new(b, sign + n.y * n.y * a, -n.y);
    (t, bt, n)
}
