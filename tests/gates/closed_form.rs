//! Issue 8: a renderer author gates their own integrator on a camera without computing
//! a single expected value by hand: `Gate::closed_form(&analytic)` takes each pixel's
//! closed form from the sensor (the plane's `L = ρE/π` averaged over the pixel's patch
//! by quadrature). Written against the public API only.
//!
//! The integrator: direct lighting with next-event estimation on the area lights,
//! `Le(x₁) + f_s L_e(y) cos θx cos θy / (|x − y|² p_k p_A(y))` at the first hit `x₁`
//! (Veach 1997, §9.2 for the estimator; exact in expectation here, where the plane is
//! lit once by a black disk and sees nothing else). Its sibling forgets the light's
//! cosine `cos θy = h/|x − y|`, a bias of a few per cent in every pixel. Statistics as in
//! [`super::budget`]: one gate of a correct estimator (counted in [`super::family`]),
//! its budget planned to reject a 1 % bias with power 0.9; the sibling runs at the
//! same budget and seed.

use super::budget::{self, alpha, seed};
use furnace::estimators::{MeasurementEstimator, PerMeasurement};
use furnace::gate::{Gate, Verdict};
use furnace::scene::named::{AnalyticScene, PlaneUnderDisk};
use furnace::scene::{Scene, SurfacePoint};
use furnace::sensors::{PinholeCamera, Sensor};
use glam::{DVec2, DVec3};
use rand::{Rng, RngExt};

/// The renderer author's direct-lighting integrator.
struct MyDirectLighting {
    light_cosine: bool,
}

impl MeasurementEstimator for MyDirectLighting {
    fn name(&self) -> String {
        format!("my direct lighting (light cosine: {})", self.light_cosine)
    }
    fn sample_measurement<R: Rng + ?Sized>(
        &self,
        scene: &Scene,
        sensor: &dyn Sensor,
        j: usize,
        rng: &mut R,
    ) -> f64 {
        let mut u = || DVec2::new(rng.random(), rng.random());
        let Some(start) = sensor.sample_ray(j, u(), u()) else {
            return 0.0;
        };
        let Some(hit) = scene.intersect(&start.ray, f64::INFINITY) else {
            return 0.0;
        };
        let (x, wo) = (hit.surface, -start.ray.direction);
        let mut sum = scene.le(&x, wo);
        // One light by power, one point on it uniform by area.
        let Some((k, pmf)) = scene.select_emitter(u().x) else {
            return start.weight * sum;
        };
        let shape = &scene.primitive(k).shape;
        let y = SurfacePoint::from_shape(shape.sample_area(u()), k);
        let v = y.point - x.point;
        let d2 = v.length_squared();
        let wi = v / d2.sqrt();
        let (cos_x, cos_y) = (x.normal.dot(wi), -y.normal.dot(wi));
        if cos_x > 0.0 && cos_y > 0.0 && scene.visible(&x, &y) {
            let g = cos_x * if self.light_cosine { cos_y } else { 1.0 } / d2;
            sum += scene.f_s(&x, wi, wo) * scene.le(&y, -wi) * g / (pmf * shape.pdf_area());
        }
        start.weight * sum
    }
}

/// Gates of correct estimators in this file (one camera gate; its 16 pixels share it
/// under Holm), counted by `family::the_family_fits_its_bound`.
pub const GATES: usize = 1;

#[test]
fn a_renderer_author_gates_a_camera_against_its_closed_form() {
    // A disk of radius 0.5 at height 1.5 with L0 = 2 over a plane of albedo 0.7; a 4×4
    // camera at height 1 looking straight down with a 60° field sees only the plane, so
    // no pixel crosses a silhouette.
    let analytic = PlaneUnderDisk::new(0.5, 1.5, 2.0, 0.7, 10.0).unwrap();
    let camera = PinholeCamera::new(
        DVec3::new(0.0, 0.0, 1.0),
        -DVec3::Z,
        DVec3::Y,
        60f64.to_radians(),
        4,
        4,
    )
    .unwrap();
    let gate = Gate::new(analytic.scene(), &camera)
        .closed_form(&analytic)
        .unwrap()
        .bias(budget::RELATIVE_BIAS)
        .alpha(alpha())
        .power(budget::POWER)
        .pilot_samples(budget::PILOT)
        .seed(seed(
            "closed form / 4×4 pinhole over the plane under a disk",
        ));
    let mine = PerMeasurement(MyDirectLighting { light_cosine: true });
    let plan = gate.plan(&mine).unwrap();
    assert!(plan.power() >= budget::POWER, "{plan:?}");
    let samples = plan.config.plan.samples.max(budget::MIN_SAMPLES);
    let good = gate.clone().samples(samples).check(&mine).unwrap();
    assert_eq!(good.verdict, Verdict::Pass, "{good}");
    let bad = PerMeasurement(MyDirectLighting {
        light_cosine: false,
    });
    let rejected = gate.samples(samples).check(&bad).unwrap();
    assert_eq!(rejected.verdict, Verdict::Fail, "{rejected}");
    println!(
        "GATE | 4×4 pinhole, plane under disk, Gate::closed_form | my direct lighting | PASS p = {:.3e} (N = {samples}) | sibling (no light cosine): FAIL p = {:.1e}",
        good.p_value, rejected.p_value
    );
}
