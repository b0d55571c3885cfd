//! The gate matrix: every named scene (and a furnace with a non-reciprocal BRDF) with
//! three sensors (an irradiance meter, a radiance meter, a pinhole camera), each with its
//! closed form, and the estimators run on them.
//!
//! Geometry is chosen so that every applicable estimator reaches the planned power at a
//! few million samples at most (e.g. meter regions large enough for particles to land on
//! them): the closed forms are then the exact means over the region or pixel, by
//! quadrature where the point closed form varies over it ([`super::closed`]).

use super::closed::{radial_mean, rectangle_mean};
use super::planted_sensor::CosineTwice;
use furnace::estimators::{
    BySolidAngle, ChosenThreshold, ConstantSurvival, Estimator, ParticleTracer, PathTracer,
    RussianRoulette,
};
use furnace::scene::bsdf::OutgoingLobe;
use furnace::scene::emitter::{CollimatedBeam, DiffuseEmission, PointLight};
use furnace::scene::named::{
    disk_configuration_factor, furnace_box, furnace_sphere, partly_emitting_sphere,
    polygon_irradiance, split_sphere, AnalyticScene, PlaneUnderBeam, PlaneUnderDisk,
    PlaneUnderPointLight, PlaneUnderRectangle, Zone,
};
use furnace::scene::shape::{Orientation, Sphere};
use furnace::scene::{Primitive, PrimitiveId, Scene, SceneBuilder};
use furnace::sensors::{
    DiskRegion, IrradianceMeter, PinholeCamera, RadianceMeter, RectangleRegion, Sensor,
};
use glam::{DVec2, DVec3};
use std::f64::consts::{FRAC_1_PI, PI};
use std::sync::Arc;

/// One scene × sensor with its closed form (one value per measurement).
#[derive(Clone)]
pub struct Case {
    pub scene_name: &'static str,
    pub scene: Scene,
    pub sensor: Arc<dyn Sensor>,
    pub expected: Vec<f64>,
    /// `Tᵏ Le` per bounce `k = 0..=K` for each measurement (measurement-major), for the
    /// depth-resolved gates; empty where the scene has no bounce closed form here.
    pub bounces: Vec<Vec<f64>>,
    /// The same sensor with a planted defect, for the gates no planted estimator
    /// changes (see [`super::planted_sensor`]).
    pub planted_sensor: Option<Arc<dyn Sensor>>,
}

impl Case {
    /// The label used in test output and seeds.
    pub fn label(&self) -> String {
        format!("{} / {}", self.scene_name, self.sensor.name())
    }
    /// The expected values for a depth-resolved estimator with `terms` bounce terms.
    pub fn bounce_expected(&self, terms: usize) -> Vec<f64> {
        self.bounces
            .iter()
            .flat_map(|b| b[..terms].iter().copied())
            .collect()
    }
}

fn case(
    scene_name: &'static str,
    scene: &Scene,
    sensor: impl Sensor + 'static,
    expected: Vec<f64>,
) -> Case {
    Case {
        scene_name,
        scene: scene.clone(),
        sensor: Arc::new(sensor),
        expected,
        bounces: Vec::new(),
        planted_sensor: None,
    }
}

/// A case for an irradiance meter on the receiving plane of a "plane under a light"
/// scene, with its planted sibling sensor.
fn plane_meter(
    scene_name: &'static str,
    scene: &Scene,
    meter: IrradianceMeter,
    expected: f64,
) -> Case {
    let mut c = case(scene_name, scene, meter.clone(), vec![expected]);
    c.planted_sensor = Some(Arc::new(CosineTwice(meter)));
    c
}

/// A pinhole camera, and the closed form of each pixel by quadrature: pixel `j` measures
/// the mean of `Li(o, ω(p))` over its patch of the image plane at unit distance
/// (`sensors::PinholeCamera`), with `ω(p) ∝ forward + x right + y up` as the camera
/// builds it (`right = forward × up`, image rows from the top).
#[derive(Clone, Copy, Debug)]
struct CameraSpec {
    position: DVec3,
    forward: DVec3,
    up: DVec3,
    fov: f64,
    width: usize,
    height: usize,
}

impl CameraSpec {
    fn camera(&self) -> PinholeCamera {
        PinholeCamera::new(
            self.position,
            self.forward,
            self.up,
            self.fov,
            self.width,
            self.height,
        )
        .unwrap()
    }
    /// The mean over each pixel's image patch of `radiance(direction)`.
    fn pixels(&self, radiance: impl Fn(DVec3) -> f64) -> Vec<f64> {
        let forward = self.forward.normalize();
        let right = forward.cross(self.up).normalize();
        let up = right.cross(forward);
        let hw = (0.5 * self.fov).tan();
        let hh = hw * self.height as f64 / self.width as f64;
        let (px, py) = (2.0 * hw / self.width as f64, 2.0 * hh / self.height as f64);
        let mut out = Vec::new();
        for row in 0..self.height {
            for col in 0..self.width {
                let x0 = -hw + col as f64 * px;
                let y1 = hh - row as f64 * py;
                let lo = DVec2::new(x0, y1 - py);
                let hi = DVec2::new(x0 + px, y1);
                out.push(rectangle_mean(
                    |q| radiance((forward + q.x * right + q.y * up).normalize()),
                    lo,
                    hi,
                ));
            }
        }
        out
    }
}

/// A camera at `position` looking straight down (`−z`, image up `+y`).
fn camera_down(position: DVec3, fov: f64) -> CameraSpec {
    CameraSpec {
        position,
        forward: -DVec3::Z,
        up: DVec3::Y,
        fov,
        width: 2,
        height: 1,
    }
}

/// Where the ray from `p` along `d` meets the plane `z = 0`.
fn on_plane(p: DVec3, d: DVec3) -> DVec3 {
    let d = d.normalize();
    let t = -p.z / d.z;
    assert!(t > 0.0);
    let q = p + t * d;
    DVec3::new(q.x, q.y, 0.0)
}

pub const FURNACE_BOUNCES: usize = 4;

/// The furnace sphere: `L = Le/(1 − ρ)` everywhere, `Tᵏ Le = ρᵏ Le`. The camera sits
/// near the wall looking across (most of the sphere in view, so that particles connect
/// to its pixels often).
pub fn furnace_sphere_cases() -> Vec<Case> {
    let name = "furnace sphere (R 1, Le 1, ρ 0.5)";
    let f = furnace_sphere(1.0, 1.0, 0.5).unwrap();
    let s = f.scene();
    let l = f.equilibrium_radiance();
    let bounce: Vec<f64> = (0..=FURNACE_BOUNCES).map(|k| f.bounce(k)).collect();
    let mut meter = case(
        name,
        s,
        IrradianceMeter::whole(s, PrimitiveId(0)).unwrap(),
        vec![PI * l],
    );
    meter.bounces = vec![bounce.iter().map(|b| PI * b).collect()];
    let mut radiance = case(
        name,
        s,
        RadianceMeter::new(DVec3::new(0.1, 0.2, -0.3), DVec3::new(0.0, 1.0, 1.0)).unwrap(),
        vec![l],
    );
    radiance.bounces = vec![bounce.clone()];
    let spec = CameraSpec {
        position: DVec3::new(0.05, 0.0, -0.9),
        forward: DVec3::new(0.1, 0.0, 1.0),
        up: DVec3::Y,
        fov: 2.0,
        width: 2,
        height: 1,
    };
    let mut camera = case(name, s, spec.camera(), spec.pixels(|_| l));
    camera.bounces = vec![bounce.clone(), bounce];
    vec![meter, radiance, camera]
}

/// The furnace box `[0, 1] × [0, 1.5] × [0, 2]`: the same closed form as the sphere
/// (irradiance `π L` at every point of every wall); the meter is the whole wall `x = 0`.
pub fn furnace_box_cases() -> Vec<Case> {
    let name = "furnace box (1 × 1.5 × 2, Le 1, ρ 0.4)";
    let f = furnace_box(DVec3::new(1.0, 1.5, 2.0), 1.0, 0.4).unwrap();
    let s = f.scene();
    let l = f.equilibrium_radiance();
    let wall = (0..s.primitives().len())
        .map(PrimitiveId)
        .find(|&id| {
            let p = s.surface_point(id, DVec3::new(0.0, 0.75, 1.0));
            p.point.x.abs() < 1e-12 && p.normal.x > 0.5
        })
        .unwrap();
    let spec = CameraSpec {
        position: DVec3::new(0.05, 0.75, 1.0),
        forward: DVec3::X,
        up: DVec3::Z,
        fov: 2.2,
        width: 1,
        height: 1,
    };
    vec![
        case(
            name,
            s,
            IrradianceMeter::whole(s, wall).unwrap(),
            vec![PI * l],
        ),
        case(
            name,
            s,
            RadianceMeter::new(DVec3::new(0.3, 0.5, 1.2), DVec3::new(1.0, -1.0, 0.5)).unwrap(),
            vec![l],
        ),
        case(name, s, spec.camera(), spec.pixels(|_| l)),
    ]
}

/// A sphere whose cap of 60° emits `Le = 2`, all of albedo 0.6: `⟨Le⟩ = 0.5`, `⟨ρ⟩ = 0.6`,
/// `L_cap = 2.75`, `L_rest = 0.75`, `E = 1.25 π` everywhere.
pub fn partly_emitting_cases() -> Vec<Case> {
    let name = "partly emitting sphere (cap 60°, Le 2, ρ 0.6)";
    let z = partly_emitting_sphere(1.0, PI / 3.0, 2.0, 0.6).unwrap();
    let s = z.scene();
    let e = PI * z.mean_emission() / (1.0 - z.mean_albedo());
    let cap = z.zone_radiance(0);
    // From the bottom of the sphere the cap's rim is 31.7° off the axis, the image's
    // corners 30.9° (every quadrature node is checked to see the cap).
    let spec = CameraSpec {
        position: DVec3::new(0.0, 0.0, -0.9),
        forward: DVec3::Z,
        up: DVec3::Y,
        fov: 0.8,
        width: 1,
        height: 1,
    };
    let pixels = spec.pixels(|w| {
        assert!(
            unit_sphere_hit(spec.position, w).z > 0.5,
            "a pixel sees beyond the cap"
        );
        cap
    });
    vec![
        // The meter over the whole non-emitting zone.
        case(
            name,
            s,
            IrradianceMeter::whole(s, PrimitiveId(1)).unwrap(),
            vec![e],
        ),
        // Looking into the cap from near the centre (polar angle ≈ 11° < 60°).
        case(
            name,
            s,
            RadianceMeter::new(DVec3::new(0.1, 0.0, 0.0), DVec3::new(0.0, 0.2, 1.0)).unwrap(),
            vec![cap],
        ),
        case(name, s, spec.camera(), pixels),
    ]
}

/// A sphere split at the equator: upper `Le 1, ρ 0.3`, lower `Le 0.5, ρ 0.7`:
/// `L_upper = 1.45`, `L_lower = 1.55`, `E = 1.5 π`.
pub fn split_sphere_cases() -> Vec<Case> {
    let name = "split sphere (upper Le 1 ρ 0.3, lower Le 0.5 ρ 0.7)";
    let z = split_sphere(
        1.0,
        Zone {
            le: 1.0,
            albedo: 0.3,
        },
        Zone {
            le: 0.5,
            albedo: 0.7,
        },
    )
    .unwrap();
    let s = z.scene();
    let e = PI * z.mean_emission() / (1.0 - z.mean_albedo());
    // From (0, 0, −0.9) the equator is 48° off the axis, the image's corners 44°.
    let spec = CameraSpec {
        position: DVec3::new(0.0, 0.0, -0.9),
        forward: DVec3::Z,
        up: DVec3::Y,
        fov: 1.2,
        width: 1,
        height: 1,
    };
    let pixels = spec.pixels(|w| {
        assert!(
            unit_sphere_hit(spec.position, w).z > 0.0,
            "a pixel sees the lower zone"
        );
        z.zone_radiance(0)
    });
    // Bounce terms: zone `i` leaves `zone_bounce(k, i)`; the irradiance's term `k` is
    // `π ⟨L_k⟩ = π Σⱼ fⱼ zone_bounce(k, j)` everywhere (the form factor is uniform).
    let f = z.fractions();
    let bounce = |zone: usize| -> Vec<f64> {
        (0..=FURNACE_BOUNCES)
            .map(|k| z.zone_bounce(k, zone))
            .collect()
    };
    let mean_bounce: Vec<f64> = (0..=FURNACE_BOUNCES)
        .map(|k| PI * (f[0] * z.zone_bounce(k, 0) + f[1] * z.zone_bounce(k, 1)))
        .collect();
    let mut meter = case(
        name,
        s,
        IrradianceMeter::whole(s, PrimitiveId(0)).unwrap(),
        vec![e],
    );
    meter.bounces = vec![mean_bounce];
    let mut radiance = case(
        name,
        s,
        RadianceMeter::new(DVec3::new(0.2, 0.1, 0.3), DVec3::new(0.1, 0.0, -1.0)).unwrap(),
        vec![z.zone_radiance(1)],
    );
    radiance.bounces = vec![bounce(1)];
    let mut camera = case(name, s, spec.camera(), pixels);
    camera.bounces = vec![bounce(0)];
    vec![meter, radiance, camera]
}

/// The radiance `ρ E(q)/π` leaving the receiving plane at the point `q` that the ray
/// from `p` along `d` meets.
fn plane_radiance(rho: f64, e: impl Fn(DVec2) -> f64, p: DVec3, d: DVec3) -> f64 {
    rho * FRAC_1_PI * e(on_plane(p, d).truncate())
}

/// The three sensors of a "plane under a light" scene: `meter` (whose mean irradiance is
/// `meter_mean`), a radiance meter at `p` looking along `dir`, and the camera `spec`;
/// each ray reads `ρ E/π` of the point of the plane it meets.
#[allow(clippy::too_many_arguments)]
fn plane_cases(
    name: &'static str,
    s: &Scene,
    meter: IrradianceMeter,
    meter_mean: f64,
    rho: f64,
    e: impl Fn(DVec2) -> f64 + Copy,
    (p, dir): (DVec3, DVec3),
    spec: CameraSpec,
) -> Vec<Case> {
    vec![
        plane_meter(name, s, meter, meter_mean),
        case(
            name,
            s,
            RadianceMeter::new(p, dir).unwrap(),
            vec![plane_radiance(rho, e, p, dir)],
        ),
        case(
            name,
            s,
            spec.camera(),
            spec.pixels(|w| plane_radiance(rho, e, spec.position, w)),
        ),
    ]
}

/// A disk light of radius 1 at height 0.5 above a plane of albedo 0.7: a meter of
/// radius 1 under it (mean of `E = π L0 F(s)` by quadrature), a radiance meter looking
/// down obliquely (`ρ E/π` at the point it sees) and a camera looking down.
pub fn disk_light_cases() -> Vec<Case> {
    let name = "plane under a disk light (a 1, h 0.5, L0 2, ρ 0.7)";
    let (a, h, l0, rho) = (1.0, 0.5, 2.0, 0.7);
    let d = PlaneUnderDisk::new(a, h, l0, rho, 10.0).unwrap();
    let s = d.scene();
    let e = |p: DVec2| PI * l0 * disk_configuration_factor(a, h, p.length());
    let r = 1.0;
    let meter_mean = radial_mean(|t| PI * l0 * disk_configuration_factor(a, h, t), r);
    let (p, dir) = (DVec3::new(0.3, -0.2, 0.3), DVec3::new(0.2, 0.1, -1.0));
    let spec = CameraSpec {
        width: 1,
        ..camera_down(DVec3::new(0.1, 0.0, 0.45), 2.0 * 3.0f64.atan())
    };
    let meter = IrradianceMeter::new(
        s,
        PlaneUnderDisk::PLANE,
        DiskRegion::new(DVec3::ZERO, DVec3::Z, r).unwrap(),
    )
    .unwrap();
    plane_cases(name, s, meter, meter_mean, rho, e, (p, dir), spec)
}

/// A 1.2 × 0.8 rectangle light at height 0.6 tilted by 0.4 rad, over a plane of albedo
/// 0.7 (Lambert's polygon formula; the light's plane meets `z = 0` at `y ≈ −1.42`,
/// outside every region used, which the closed form asserts).
pub fn rectangle_light_cases() -> Vec<Case> {
    let name = "plane under a tilted rectangle light (1.2 × 0.8, h 0.6, tilt 0.4, L0 2, ρ 0.7)";
    let (l0, rho) = (2.0, 0.7);
    let r = PlaneUnderRectangle::tilted(1.2, 0.8, 0.6, 0.4, l0, rho, 10.0).unwrap();
    let s = r.scene();
    let vertices = r.light().vertices();
    let e = |p: DVec2| {
        let x = DVec3::new(p.x, p.y, 0.0);
        assert!(r.light().normal().dot(x - r.light().corner()) > 0.0);
        polygon_irradiance(x, DVec3::Z, &vertices, l0)
    };
    let half = 0.8;
    let meter_mean = rectangle_mean(e, DVec2::splat(-half), DVec2::splat(half));
    let (p, dir) = (DVec3::new(-0.2, 0.3, 0.4), DVec3::new(0.1, -0.2, -1.0));
    // Two pixels split along y, across which the tilted light is not symmetric.
    let spec = CameraSpec {
        width: 1,
        height: 2,
        ..camera_down(DVec3::new(0.0, 0.1, 0.3), 2.0 * 1.5f64.atan())
    };
    let meter = IrradianceMeter::new(
        s,
        PlaneUnderRectangle::PLANE,
        RectangleRegion::square_xy(DVec3::ZERO, half).unwrap(),
    )
    .unwrap();
    plane_cases(name, s, meter, meter_mean, rho, e, (p, dir), spec)
}

/// An isotropic point light of intensity 3 at height 1 over a plane of albedo 0.7:
/// `E = I h/d³`; over the disk of radius `r` below it the mean is exactly
/// `2 I (1 − h/√(h² + r²))/r²`.
pub fn point_light_cases() -> Vec<Case> {
    let name = "plane under a point light (I 3, h 1, ρ 0.7)";
    let (i, h, rho) = (3.0, 1.0, 0.7);
    let pl = PlaneUnderPointLight::new(
        PointLight::new(DVec3::new(0.0, 0.0, h), i).unwrap(),
        rho,
        10.0,
    )
    .unwrap();
    let s = pl.scene();
    let e = |p: DVec2| pl.irradiance_at(DVec3::new(p.x, p.y, 0.0));
    let r: f64 = 2.0;
    let meter_mean = 2.0 * i * (1.0 - h / (h * h + r * r).sqrt()) / (r * r);
    let quadrature = radial_mean(|t| e(DVec2::new(t, 0.0)), r);
    assert!((quadrature - meter_mean).abs() < 1e-13 * meter_mean);
    let (p, dir) = (DVec3::new(0.3, 0.2, 0.5), DVec3::new(0.1, 0.3, -1.0));
    let spec = CameraSpec {
        width: 1,
        ..camera_down(DVec3::new(0.0, 0.1, 0.9), 2.0 * 1.5f64.atan())
    };
    let meter = IrradianceMeter::new(
        s,
        PlaneUnderPointLight::PLANE,
        DiskRegion::new(DVec3::ZERO, DVec3::Z, r).unwrap(),
    )
    .unwrap();
    plane_cases(name, s, meter, meter_mean, rho, e, (p, dir), spec)
}

/// A collimated beam of radius 1 and `E0 = 2` along `(0.3, 0, −1)` from `(0, 0, 2)` over
/// a plane of albedo 0.7: `E = E0 cos θ` uniform on its footprint (the ellipse about
/// `(0.6, 0, 0)` with semi-axes 1.04 and 1), so every region inside it reads exactly that.
pub fn beam_cases() -> Vec<Case> {
    let name = "plane under a collimated beam (r 1, E0 2, along (0.3, 0, −1), ρ 0.7)";
    let rho = 0.7;
    let b = PlaneUnderBeam::new(
        CollimatedBeam::new(
            DVec3::new(0.0, 0.0, 2.0),
            DVec3::new(0.3, 0.0, -1.0),
            1.0,
            2.0,
        )
        .unwrap(),
        rho,
        10.0,
    )
    .unwrap();
    let s = b.scene();
    let centre = on_plane(b.beam().origin(), b.beam().direction());
    let e = b.irradiance_at(centre);
    let radius = 0.9;
    for k in 0..64 {
        let phi = 2.0 * PI * k as f64 / 64.0;
        let rim = centre + radius * DVec3::new(phi.cos(), phi.sin(), 0.0);
        assert!(
            b.beam().contains(rim),
            "meter rim {rim} outside the footprint"
        );
    }
    let spec = CameraSpec {
        width: 1,
        ..camera_down(centre + 0.5 * DVec3::Z, 2.0 * 1.2f64.atan())
    };
    // The image's corners see points inside the footprint (so every pixel reads ρ E/π).
    let pixels = spec.pixels(|w| {
        let q = on_plane(spec.position, w);
        assert!(
            b.beam().contains(q),
            "pixel sees {q}, outside the footprint"
        );
        rho * FRAC_1_PI * e
    });
    let (p, dir) = (
        centre + DVec3::new(0.0, 0.1, 0.5),
        DVec3::new(0.0, 0.1, -1.0),
    );
    assert!(b.beam().contains(on_plane(p, dir)));
    vec![
        plane_meter(
            name,
            s,
            IrradianceMeter::new(
                s,
                PlaneUnderBeam::PLANE,
                DiskRegion::new(centre, DVec3::Z, radius).unwrap(),
            )
            .unwrap(),
            e,
        ),
        case(
            name,
            s,
            RadianceMeter::new(p, dir).unwrap(),
            vec![rho * FRAC_1_PI * e],
        ),
        case(name, s, spec.camera(), pixels),
    ]
}

/// The inside of a sphere whose walls emit `Le = 1` and scatter with the non-reciprocal
/// outgoing lobe `f_s(ωi → ωo) = ρ (m+2)/(2π) |cos θo|ᵐ` (ρ 0.5, m 1).
///
/// Closed form (derived here; it is not in `scene::named`): inside a sphere the chord
/// from `x` to `y` makes the same angle with both normals, so with irradiance `E_k`
/// uniform, `L_{k+1}(y, ωo) = ρ lobe(ωo) E_k` and `E_{k+1}(x) = ρ E_k ∫ lobe(θ) cos θ dσ =
/// ρ E_k`. From `E_0 = π Le`: `E = π Le/(1 − ρ)` everywhere, and the radiance leaving a
/// wall at angle `θo` to its normal is `Le + ρ (m+2)/2 cos^m θo · Le/(1 − ρ)`.
/// `K* 1 = ρ` but `K 1 = ρ (m+2)/2 cos^m θo`: a particle tracer that uses `f_s` for
/// `f_s*` is biased here.
pub fn lobe_furnace() -> Scene {
    let mut b = SceneBuilder::new();
    b.add(
        Primitive::new(
            Sphere::new(DVec3::ZERO, 1.0, Orientation::Inward).unwrap(),
            OutgoingLobe::new(LOBE_ALBEDO, LOBE_EXPONENT).unwrap(),
        )
        .emitting(DiffuseEmission::new(1.0).unwrap()),
    );
    b.closed(true).unoccluded(true);
    b.build().unwrap()
}

pub const LOBE_ALBEDO: f64 = 0.5;
pub const LOBE_EXPONENT: f64 = 1.0;

/// Where the ray from `p` (inside the unit sphere about 0) along `d` meets the sphere.
fn unit_sphere_hit(p: DVec3, d: DVec3) -> DVec3 {
    let d = d.normalize();
    // |p + t d| = 1, t > 0.
    let b = p.dot(d);
    let t = -b + (b * b - p.length_squared() + 1.0).sqrt();
    p + t * d
}

/// `L(y, ωo)` in the lobe furnace for the ray from `p` along `d` (unit sphere about 0).
fn lobe_radiance(p: DVec3, d: DVec3) -> f64 {
    let (rho, m) = (LOBE_ALBEDO, LOBE_EXPONENT);
    let y = unit_sphere_hit(p, d);
    let cos_o = y.normalize().dot(d.normalize()).abs();
    1.0 + rho * (m + 2.0) / 2.0 * cos_o.powf(m) / (1.0 - rho)
}

pub fn lobe_furnace_cases() -> Vec<Case> {
    let name = "furnace sphere with the non-reciprocal outgoing lobe (ρ 0.5, m 1)";
    let s = lobe_furnace();
    let e = PI / (1.0 - LOBE_ALBEDO);
    let (p, dir) = (DVec3::new(0.2, -0.3, 0.1), DVec3::new(0.3, -0.5, 0.8));
    let spec = CameraSpec {
        position: DVec3::new(0.05, 0.0, -0.9),
        forward: DVec3::new(0.1, 0.0, 1.0),
        up: DVec3::Y,
        fov: 2.0,
        width: 2,
        height: 1,
    };
    vec![
        case(
            name,
            &s,
            IrradianceMeter::whole(&s, PrimitiveId(0)).unwrap(),
            vec![e],
        ),
        case(
            name,
            &s,
            RadianceMeter::new(p, dir).unwrap(),
            vec![lobe_radiance(p, dir)],
        ),
        case(
            name,
            &s,
            spec.camera(),
            spec.pixels(|w| lobe_radiance(spec.position, w)),
        ),
    ]
}

/// Every case of the matrix.
pub fn all_cases() -> Vec<Case> {
    [
        furnace_sphere_cases(),
        furnace_box_cases(),
        partly_emitting_cases(),
        split_sphere_cases(),
        disk_light_cases(),
        rectangle_light_cases(),
        point_light_cases(),
        beam_cases(),
        lobe_furnace_cases(),
    ]
    .concat()
}

/// An estimator of the matrix under a short name.
pub struct Named {
    pub short: &'static str,
    pub estimator: Box<dyn Estimator>,
}

fn named(short: &'static str, e: impl Estimator + 'static) -> Named {
    Named {
        short,
        estimator: Box::new(e),
    }
}

/// The estimators run on every case: path tracing (uniform, BSDF, next-event estimation
/// by area and by solid angle, MIS balance and power) and particle tracing (uniform,
/// BSDF, connections, MIS balance and power), all with the default roulette.
pub fn estimators() -> Vec<Named> {
    vec![
        named("PT uniform", PathTracer::uniform()),
        named("PT bsdf", PathTracer::bsdf()),
        named("PT nee", PathTracer::nee()),
        named(
            "PT nee-sa",
            PathTracer::nee().with_emitter_sampling(BySolidAngle),
        ),
        named("PT mis-balance", PathTracer::mis_balance()),
        named("PT mis-power", PathTracer::mis_power()),
        named("LT uniform", ParticleTracer::uniform()),
        named("LT bsdf", ParticleTracer::bsdf()),
        named("LT connect", ParticleTracer::connect()),
        named("LT mis-balance", ParticleTracer::mis_balance()),
        named("LT mis-power", ParticleTracer::mis_power()),
    ]
}

/// Roulette with a constant survival `q = 0.6` from the first bounce (finite variance in
/// the furnace of ρ = 0.5: `q > ρ²`).
pub fn constant_roulette() -> RussianRoulette {
    RussianRoulette::new(1, ConstantSurvival { q: 0.6 })
}

/// Roulette `q = min(1, β/t)` from the first bounce, `t` chosen for each job by a pilot.
pub fn efficient_roulette() -> Option<RussianRoulette> {
    Some(RussianRoulette::new(1, ChosenThreshold::UNCHOSEN))
}
