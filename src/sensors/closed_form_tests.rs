//! [`Sensor::closed_form`] of every shipped sensor against an independent route: the
//! scene's pointwise closed form integrated over the measurement's domain by a tensor
//! Gauss–Legendre rule in coordinates of the test's own (polar about the meter's
//! centre, the image plane laid out from the documented conventions), not through the
//! sensor's quadrature map. And each refusal, naming its measurement.

use super::*;
use crate::scene::bsdf::Black;
use crate::scene::emitter::DiffuseEmission;
use crate::scene::named::{furnace_sphere, AnalyticScene, PlaneUnderDisk};
use crate::scene::quadrature::integrate_2d;
use crate::scene::shape::{Orientation, Sphere};
use crate::scene::{Primitive, PrimitiveId, SceneBuilder};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

fn plane_scene() -> PlaneUnderDisk {
    PlaneUnderDisk::new(0.5, 1.5, 2.0, 0.7, 10.0).unwrap()
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn radiance_meter_reads_the_closed_form_along_its_ray() {
    let f = furnace_sphere(1.0, 1.0, 0.5).unwrap();
    let m = RadianceMeter::new(DVec3::new(0.2, -0.1, 0.3), DVec3::new(1.0, 2.0, -0.5)).unwrap();
    assert_eq!(m.closed_form(&f).unwrap(), vec![f.equilibrium_radiance()]);
    // On the plane under a disk, looking straight up at the light: L0.
    let s = plane_scene();
    let up = RadianceMeter::on_surface(s.scene(), PlaneUnderDisk::PLANE, DVec3::ZERO, DVec3::Z);
    assert_eq!(up.unwrap().closed_form(&s).unwrap(), vec![s.l0()]);
}

#[test]
fn irradiance_meters_average_the_irradiance_over_their_regions() {
    let s = plane_scene();
    let plane = PlaneUnderDisk::PLANE;
    let e = |x: f64, y: f64| s.irradiance_at(DVec2::new(x, y));
    // A disk off the axis, against polar coordinates about its centre.
    let (c, r) = (DVec2::new(0.2, -0.1), 0.3);
    let disk = DiskRegion::new(c.extend(0.0), DVec3::Z, r).unwrap();
    let got = IrradianceMeter::new(s.scene(), plane, disk).unwrap();
    let got = got.closed_form(&s).unwrap()[0];
    let want = integrate_2d(
        |t, phi| t * e(c.x + t * phi.cos(), c.y + t * phi.sin()),
        (0.0, r),
        (0.0, 2.0 * PI),
        16,
        4,
    ) / (PI * r * r);
    assert!(relative(got, want) < 1e-12, "disk: {got} vs {want}");
    // A rectangle, against the rule on its own extent.
    let rect = RectangleRegion::new(
        DVec3::new(-0.4, 0.1, 0.0),
        DVec3::new(0.9, 0.0, 0.0),
        DVec3::new(0.0, 0.5, 0.0),
    )
    .unwrap();
    let got = IrradianceMeter::new(s.scene(), plane, rect).unwrap();
    let got = got.closed_form(&s).unwrap()[0];
    let want = integrate_2d(e, (-0.4, 0.5), (0.1, 0.6), 16, 4) / 0.45;
    assert!(relative(got, want) < 1e-12, "rectangle: {got} vs {want}");
    // The whole inside of the furnace sphere: E = π Le/(1 − ρ), exactly.
    let f = furnace_sphere(1.0, 1.0, 0.5).unwrap();
    let whole = IrradianceMeter::whole(f.scene(), PrimitiveId(0)).unwrap();
    assert_eq!(
        whole.closed_form(&f).unwrap(),
        vec![PI * f.equilibrium_radiance()]
    );
}

/// A camera 1 above the plane looking down, 4×3 pixels, every pixel inside the plane:
/// each pixel against the mean over its patch, laid out from the documented
/// conventions, of `L = ρ E(p)/π` at the point `p` the direction hits.
#[test]
fn pinhole_pixels_average_the_radiance_over_their_patches() {
    let s = plane_scene();
    let (o, fov, w, h) = (DVec3::new(0.1, 0.0, 1.0), 40f64.to_radians(), 4, 3);
    let cam = PinholeCamera::new(o, -DVec3::Z, DVec3::Y, fov, w, h).unwrap();
    let got = cam.closed_form(&s).unwrap();
    // The pixels differ, so a layout in the wrong order or orientation would not pass.
    assert!(relative(got[0], got[5]) > 1e-2 && relative(got[0], got[3]) > 1e-3);
    let (forward, right, up) = (-DVec3::Z, DVec3::X, DVec3::Y);
    let hw = (0.5 * fov).tan();
    let hh = hw * h as f64 / w as f64;
    let (px, py) = (2.0 * hw / w as f64, 2.0 * hh / h as f64);
    let radiance = |x: f64, y: f64| {
        let d = forward + x * right + y * up;
        let p = o + d * (o.z / -d.z);
        0.7 * s.irradiance_at(p.truncate()) / PI
    };
    for row in 0..h {
        for col in 0..w {
            let j = row * w + col;
            let (x0, y1) = (-hw + col as f64 * px, hh - row as f64 * py);
            let want = integrate_2d(radiance, (x0, x0 + px), (y1 - py, y1), 12, 2) / (px * py);
            assert!(
                relative(got[j], want) < 1e-12,
                "pixel {j}: {} vs {want}",
                got[j]
            );
            let (lo, hi) = cam.pixel_patch(j).unwrap();
            let corners = [lo.x - x0, hi.x - (x0 + px), lo.y - (y1 - py), hi.y - y1];
            assert!(
                corners.iter().all(|e| e.abs() < 1e-15),
                "pixel {j}: {lo} {hi}"
            );
        }
    }
}

#[test]
fn pinhole_getters_follow_the_documented_conventions() {
    let fov = 1.1;
    let cam = PinholeCamera::new(
        DVec3::new(1.0, 2.0, 3.0),
        DVec3::new(0.0, 2.0, 0.0),
        DVec3::new(0.3, 0.0, 1.0),
        fov,
        5,
        3,
    )
    .unwrap();
    assert_eq!(cam.forward(), DVec3::Y);
    assert!((cam.right() - DVec3::Y.cross(DVec3::new(0.3, 0.0, 1.0)).normalize()).length() < 1e-15);
    assert!((cam.up() - cam.right().cross(DVec3::Y)).length() < 1e-15);
    assert_eq!((cam.fov(), cam.width(), cam.height()), (fov, 5, 3));
    assert_eq!(cam.resolution(), (5, 3));
    let half = cam.half_extent();
    assert!((half.x - (0.5 * fov).tan()).abs() < 1e-15 && (half.y - half.x * 0.6).abs() < 1e-15);
    assert!((cam.pixel_area() - 4.0 * half.x * half.y / 15.0).abs() < 1e-15);
    // Pixel 0 is the top left: its patch touches x = −tan(fov/2) and y = +height.
    let (lo, hi) = cam.pixel_patch(0).unwrap();
    assert!((lo.x + half.x).abs() < 1e-15 && (hi.y - half.y).abs() < 1e-15);
    assert_eq!(cam.pixel_patch(15), None);
    assert_eq!(cam.pixel_direction(15, DVec2::ZERO), None);
    for j in 0..15 {
        let u = DVec2::new(0.3, 0.8);
        let d = cam.pixel_direction(j, u).unwrap();
        let ray = cam.sample_ray(j, u, DVec2::splat(0.5)).unwrap().ray;
        assert!((d - ray.direction).length() < 1e-15 && ray.origin == cam.position());
        assert_eq!(cam.we(d).map(|(k, _)| k), Some(j), "pixel {j}");
    }
}

#[test]
fn meter_getters_give_their_parameters() {
    let s = plane_scene();
    let m = RadianceMeter::new(DVec3::new(0.0, 0.0, 0.5), DVec3::new(0.0, 0.0, 2.0)).unwrap();
    assert_eq!(
        (m.position(), m.direction(), m.surface()),
        (DVec3::new(0.0, 0.0, 0.5), DVec3::Z, None)
    );
    let on = RadianceMeter::on_surface(
        s.scene(),
        PlaneUnderDisk::PLANE,
        DVec3::new(0.1, 0.0, 0.2),
        DVec3::Z,
    )
    .unwrap();
    assert_eq!(on.position(), DVec3::new(0.1, 0.0, 0.0));
    assert_eq!(
        on.surface().map(|x| x.primitive),
        Some(PlaneUnderDisk::PLANE)
    );
    let disk = DiskRegion::new(DVec3::new(0.2, 0.0, 0.0), DVec3::new(0.0, 0.0, 3.0), 0.25).unwrap();
    assert_eq!(
        (disk.center(), disk.normal(), disk.radius()),
        (DVec3::new(0.2, 0.0, 0.0), DVec3::Z, 0.25)
    );
    let meter = IrradianceMeter::new(s.scene(), PlaneUnderDisk::PLANE, disk).unwrap();
    assert!((meter.area() - PI * 0.0625).abs() < 1e-15);
    assert_eq!(meter.region().normal_at(DVec3::ZERO), DVec3::Z);
    assert_eq!(meter.primitive(), PlaneUnderDisk::PLANE);
    let rect = RectangleRegion::new(DVec3::ZERO, DVec3::X, 2.0 * DVec3::Y).unwrap();
    assert_eq!(
        (rect.corner(), rect.e1(), rect.e2(), rect.normal()),
        (DVec3::ZERO, DVec3::X, 2.0 * DVec3::Y, DVec3::Z)
    );
}

/// Looking up at the disk light from 0.2 above the plane through 3×3 pixels of a 90°
/// field: the rim (at `tan θ = 0.5/1.3`) crosses pixel 1 (top middle, `y ∈ [1/3, 1]`),
/// which is refused by name; pixel 4 sees only the light and pixel 0 only the sky.
#[test]
fn a_silhouette_across_a_pixel_is_refused_naming_the_pixel() {
    let s = plane_scene();
    let cam = PinholeCamera::new(
        DVec3::new(0.0, 0.0, 0.2),
        DVec3::Z,
        DVec3::Y,
        PI / 2.0,
        3,
        3,
    );
    let err = cam.unwrap().closed_form(&s).unwrap_err();
    assert!(
        matches!(err, ClosedFormError::NotConverged { measurement: 1, .. }),
        "{err:?}"
    );
    assert!(err.to_string().starts_with("measurement 1: "), "{err}");
    // The same camera narrowed to the light's inside (pixel patches within tan θ < 0.385).
    let inside = PinholeCamera::new(DVec3::new(0.0, 0.0, 0.2), DVec3::Z, DVec3::Y, 0.5, 3, 3);
    assert_eq!(inside.unwrap().closed_form(&s).unwrap(), vec![s.l0(); 9]);
}

/// A renderer author's own analytic scene: a black sphere of radius 2 whose inside
/// emits `Le = 3`, so `L = 3` and `E = 3π` everywhere inside (and no irradiance is
/// known on its outside, nor radiance anywhere if the author leaves it out).
struct GlowingSphere {
    scene: Scene,
    knows_radiance: bool,
}

impl GlowingSphere {
    fn new(knows_radiance: bool) -> Self {
        let mut b = SceneBuilder::new();
        let sphere = Sphere::new(DVec3::ZERO, 2.0, Orientation::Inward).unwrap();
        b.add(Primitive::new(sphere, Black).emitting(DiffuseEmission::new(3.0).unwrap()));
        Self {
            scene: b.build().unwrap(),
            knows_radiance,
        }
    }
}

impl AnalyticScene for GlowingSphere {
    fn name(&self) -> &'static str {
        "glowing sphere"
    }
    fn scene(&self) -> &Scene {
        &self.scene
    }
    fn radiance(&self, _x: &SurfacePoint, _direction: DVec3) -> Option<f64> {
        self.knows_radiance.then_some(3.0)
    }
    fn irradiance(&self, _x: &SurfacePoint) -> Option<f64> {
        Some(3.0 * PI)
    }
}

#[test]
fn a_renderer_authors_own_analytic_scene_gets_the_same_closed_forms() {
    let a = GlowingSphere::new(true);
    let cam = PinholeCamera::new(DVec3::new(0.3, 0.0, 0.0), DVec3::X, DVec3::Z, 2.0, 3, 2);
    assert_eq!(cam.unwrap().closed_form(&a).unwrap(), vec![3.0; 6]);
    let meter = RadianceMeter::new(DVec3::new(0.0, 1.0, 0.0), DVec3::new(1.0, 1.0, 1.0));
    assert_eq!(meter.unwrap().closed_form(&a).unwrap(), vec![3.0]);
    let whole = IrradianceMeter::whole(a.scene(), PrimitiveId(0)).unwrap();
    assert_eq!(whole.closed_form(&a).unwrap(), vec![3.0 * PI]);
}

#[test]
fn unknown_quantities_other_scenes_and_other_sensors_are_refused() {
    // The scene does not know its radiance: the pinhole names its first pixel.
    let a = GlowingSphere::new(false);
    let cam = PinholeCamera::new(DVec3::ZERO, DVec3::X, DVec3::Z, 1.0, 2, 2).unwrap();
    let err = cam.closed_form(&a).unwrap_err();
    assert_eq!(
        err,
        ClosedFormError::Unknown {
            scene: "glowing sphere",
            measurement: 0
        }
    );
    // A meter built on another scene.
    let s = plane_scene();
    let whole = IrradianceMeter::whole(a.scene(), PrimitiveId(0)).unwrap();
    assert!(matches!(
        whole.closed_form(&s),
        Err(ClosedFormError::Sensor(_))
    ));
    // A meter facing the plane's underside.
    let down = DiskRegion::new(DVec3::ZERO, -DVec3::Z, 0.2).unwrap();
    let down = IrradianceMeter::new(s.scene(), PlaneUnderDisk::PLANE, down).unwrap();
    assert_eq!(
        down.closed_form(&s),
        Err(ClosedFormError::FacesBack {
            measurement: 0,
            primitive: 0
        })
    );
    // A sensor that does not implement a closed form.
    #[derive(Debug)]
    struct Mine(RadianceMeter);
    impl Sensor for Mine {
        fn name(&self) -> String {
            "my sensor".into()
        }
        fn measurements(&self) -> usize {
            1
        }
        fn deltas(&self) -> SensorDeltas {
            self.0.deltas()
        }
        fn sample_ray(&self, j: usize, u: DVec2, v: DVec2) -> Option<SensorRay> {
            self.0.sample_ray(j, u, v)
        }
        fn sample_connection(&self, from: DVec3, u: DVec2) -> Option<Connection> {
            self.0.sample_connection(from, u)
        }
    }
    let mine = Mine(RadianceMeter::new(DVec3::ZERO, DVec3::Z).unwrap());
    assert_eq!(
        mine.closed_form(&s),
        Err(ClosedFormError::Unsupported {
            sensor: "my sensor".into()
        })
    );
}
