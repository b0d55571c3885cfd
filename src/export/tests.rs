//! The export against furnace's own scenes: every lowered primitive lies where the built
//! scene's does, faces the same way and emits the same power; frames are right-handed;
//! pbrt's field of view spans the shorter axis.

use super::model::{frame, lower_scene};
use super::pbrt::pbrt_fov;
use crate::suite::{
    FurnaceBoxSpec, FurnaceSphereSpec, MaterialSpec, PlaneUnderDiskSpec, PlaneUnderPointLightSpec,
    PlaneUnderRectangleSpec, PrimitiveSpec, SceneSpec, ShapeSpec,
};
use glam::DVec3;
use std::f64::consts::PI;

/// Points of a lowered shape with its front normal there, on a grid of its parameters.
fn points(s: &ShapeSpec) -> Vec<(DVec3, DVec3)> {
    let grid = [0.1, 0.37, 0.5, 0.81];
    let mut out = Vec::new();
    for &u in &grid {
        for &v in &grid {
            out.push(match *s {
                ShapeSpec::Sphere {
                    center,
                    radius,
                    inward,
                } => {
                    let (z, phi) = (2.0 * u - 1.0, 2.0 * PI * v);
                    let r = (1.0 - z * z).sqrt();
                    let d = DVec3::new(r * phi.cos(), r * phi.sin(), z);
                    (
                        DVec3::from(center) + radius * d,
                        if inward { -d } else { d },
                    )
                }
                ShapeSpec::Disk {
                    center,
                    normal,
                    radius,
                } => {
                    let (t, b, n) = frame(DVec3::from(normal).normalize());
                    let (r, phi) = (radius * u.sqrt(), 2.0 * PI * v);
                    (DVec3::from(center) + r * (phi.cos() * t + phi.sin() * b), n)
                }
                ShapeSpec::Parallelogram { corner, e1, e2 } => {
                    let (e1, e2) = (DVec3::from(e1), DVec3::from(e2));
                    (
                        DVec3::from(corner) + u * e1 + v * e2,
                        e1.cross(e2).normalize(),
                    )
                }
                ShapeSpec::Triangle {
                    vertices: [a, b, c],
                } => {
                    let (a, b, c) = (DVec3::from(a), DVec3::from(b), DVec3::from(c));
                    let (u, v) = if u + v > 1.0 {
                        (1.0 - u, 1.0 - v)
                    } else {
                        (u, v)
                    };
                    (
                        a + u * (b - a) + v * (c - a),
                        (b - a).cross(c - a).normalize(),
                    )
                }
            });
        }
    }
    out
}

fn area(s: &ShapeSpec) -> f64 {
    match *s {
        ShapeSpec::Sphere { radius, .. } => 4.0 * PI * radius * radius,
        ShapeSpec::Disk { radius, .. } => PI * radius * radius,
        ShapeSpec::Parallelogram { e1, e2, .. } => DVec3::from(e1).cross(e2.into()).length(),
        ShapeSpec::Triangle {
            vertices: [a, b, c],
        } => {
            0.5 * (DVec3::from(b) - DVec3::from(a))
                .cross(DVec3::from(c) - DVec3::from(a))
                .length()
        }
    }
}

fn exportable() -> Vec<SceneSpec> {
    vec![
        SceneSpec::FurnaceSphere(FurnaceSphereSpec {
            radius: 1.7,
            le: 1.0,
            albedo: 0.5,
        }),
        SceneSpec::FurnaceBox(FurnaceBoxSpec::default()),
        SceneSpec::PlaneUnderDisk(PlaneUnderDiskSpec::default()),
        SceneSpec::PlaneUnderRectangle(PlaneUnderRectangleSpec::default()),
        SceneSpec::PlaneUnderPointLight(PlaneUnderPointLightSpec::default()),
    ]
}

#[test]
fn lowered_scenes_are_the_built_scenes() {
    for spec in exportable() {
        let built = spec.recipe().build().unwrap();
        let lowered = lower_scene(&spec).unwrap();
        let prims = built.scene.primitives();
        assert_eq!(lowered.primitives.len(), prims.len(), "{}", spec.name());
        assert_eq!(
            lowered.lights.len(),
            built.scene.delta_lights().len(),
            "{}",
            spec.name()
        );
        for (i, (low, p)) in lowered.primitives.iter().zip(prims).enumerate() {
            let at = format!("{} primitive {i}", spec.name());
            assert!(
                (area(&low.shape) - p.shape.area()).abs() <= 1e-12 * p.shape.area(),
                "{at}: area"
            );
            let le = low.emission.unwrap_or(0.0);
            assert!(
                (PI * le * area(&low.shape) - p.power()).abs() <= 1e-12 * p.power().max(1.0),
                "{at}: power"
            );
            for (x, n) in points(&low.shape) {
                let q = p.shape.project(x);
                let scale = 1.0 + x.length();
                assert!(
                    (q.point - x).length() <= 1e-9 * scale,
                    "{at}: {x} is not on the built shape (nearest {})",
                    q.point
                );
                assert!(
                    (q.normal - n).length() <= 1e-9,
                    "{at}: normal {n} at {x}, built {}",
                    q.normal
                );
            }
        }
    }
}

#[test]
fn what_does_not_map_is_refused_with_its_reason() {
    let beam = lower_scene(&SceneSpec::PlaneUnderBeam(Default::default())).unwrap_err();
    assert!(beam.0.contains("unbounded"), "{beam}");
    let zones = lower_scene(&SceneSpec::SplitSphere(Default::default())).unwrap_err();
    assert!(zones.0.contains("zones"), "{zones}");
    let lobe = SceneSpec::Primitives(crate::suite::CustomScene {
        primitives: vec![PrimitiveSpec {
            shape: ShapeSpec::Sphere {
                center: [0.0; 3],
                radius: 1.0,
                inward: true,
            },
            material: MaterialSpec::OutgoingLobe {
                albedo: 0.5,
                exponent: 2.0,
            },
            emission: Some(1.0),
        }],
        ..Default::default()
    });
    assert!(lower_scene(&lobe).unwrap_err().0.contains("lambertian"));
}

#[test]
fn frames_are_orthonormal_and_right_handed() {
    for n in [
        DVec3::Z,
        -DVec3::Z,
        DVec3::X,
        DVec3::new(0.3, -0.8, 0.52).normalize(),
        DVec3::new(1e-9, 0.0, -1.0).normalize(),
    ] {
        let (t, b, m) = frame(n);
        assert!((t.length() - 1.0).abs() < 1e-12 && (b.length() - 1.0).abs() < 1e-12);
        assert!(t.dot(b).abs() < 1e-12 && t.dot(n).abs() < 1e-12 && b.dot(n).abs() < 1e-12);
        assert!((t.cross(b) - m).length() < 1e-12, "left-handed about {n}");
    }
}

#[test]
fn pbrt_fov_spans_the_shorter_axis() {
    assert_eq!(pbrt_fov(40.0, 2, 2), 40.0);
    assert_eq!(pbrt_fov(40.0, 2, 3), 40.0);
    let f = pbrt_fov(90.0, 4, 2); // tan(45°) · 2/4 = 0.5 across the height
    assert!((f - 2.0 * 0.5f64.atan().to_degrees()).abs() < 1e-12);
}

#[test]
fn a_radiance_meter_on_a_surface_starts_off_it() {
    use super::model::{lower_sensor, Meter, HOST_OFFSET};
    use crate::suite::ResolvedSuite;
    let text = r#"{"name": "m", "seed": 1, "cases": [
      {"name": "plane", "scene": {"plane_under_disk": {}},
       "sensors": [{"radiance_meter": {"position": [0.1, 0.2, 0.3], "direction": [0, 0, 2], "on_primitive": 0}}],
       "estimators": ["path_nee"], "budget": {"samples": 1000}, "alpha": 1e-4}]}"#;
    let suite = ResolvedSuite::from_text(text.into(), std::path::Path::new("m.json")).unwrap();
    let plane = &suite.cases[0];
    let lowered = lower_scene(&plane.spec.scene).unwrap();
    match lower_sensor(plane, 0, &lowered).unwrap() {
        Meter::Radiance { origin, direction } => {
            assert_eq!(direction, DVec3::Z);
            // On the plane at (0.1, 0.2, 0), moved up by 1e-5 of the plane's size 20.
            assert!(
                (origin - DVec3::new(0.1, 0.2, HOST_OFFSET * 20.0)).length() < 1e-12,
                "{origin}"
            );
        }
        m => panic!("{m:?}"),
    }
}
