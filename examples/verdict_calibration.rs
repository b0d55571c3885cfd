//! How often the gate's verdict is FAIL, INCONCLUSIVE or PASS for correct estimators
//! over many seeds: the cases issue 9 names (a skewed camera at 256 samples per pixel, a
//! tiny-budget furnace, known infinite-variance estimators) and well-behaved ones, with
//! the plain t test's FAIL count (Holm over the values, no validity rule) beside it and
//! how many runs the tail diagnosis flagged.
//!
//! `cargo run --release --example verdict_calibration -- [SEEDS] [NAME]` (default 100;
//! the tiny furnace runs 100 × SEEDS; NAME keeps the cases whose name contains it). Every run is a `gate::check_estimator` at α = 1e-4 with a
//! sensitivity of 50 % (so that power does not enter: the counts are about validity).

use furnace::estimators::{
    BySolidAngle, ConstantSurvival, Estimator, ParticleTracer, PathTracer, RussianRoulette,
};
use furnace::gate::{check_estimator, GateConfig, GateReport, Sensitivity, Verdict};
use furnace::runner::Plan;
use furnace::scene::named::{furnace_box, furnace_sphere, AnalyticScene};
use furnace::scene::{PrimitiveId, Scene};
use furnace::sensors::{IrradianceMeter, PinholeCamera, RadianceMeter, Sensor};
use furnace::stats::{clopper_pearson, holm_bonferroni};
use glam::DVec3;
use std::f64::consts::PI;
use std::sync::Arc;

const ALPHA: f64 = 1e-4;

struct Case<'a> {
    name: &'a str,
    scene: &'a Scene,
    sensor: &'a dyn Sensor,
    estimator: Box<dyn Estimator>,
    expected: Vec<f64>,
    samples: u64,
    seeds: u64,
    /// The variance is infinite.
    heavy: bool,
}

#[derive(Default)]
struct Counts {
    pass: u64,
    fail: u64,
    inconclusive: u64,
    plain_fail: u64,
    tail_flagged: u64,
    shape_unjudged: u64,
}

fn plain_t_fails(r: &GateReport) -> bool {
    let p: Vec<f64> = r.tests.iter().map(|t| t.p_value).collect();
    !p.is_empty()
        && holm_bonferroni(&p, ALPHA)
            .map(|h| !h.rejected_indices().is_empty())
            .unwrap_or(false)
}

fn run(case: &Case) -> Counts {
    let mut c = Counts::default();
    for seed in 0..case.seeds {
        let config = GateConfig {
            plan: Plan {
                seed: 0xCA1B_0000 + seed,
                samples: case.samples,
                batch_size: 256.min(case.samples),
            },
            alpha: ALPHA,
            sensitivity: Sensitivity {
                relative_bias: 0.5,
                power: 0.9,
            },
        };
        let r = check_estimator(
            case.scene,
            case.sensor,
            case.estimator.as_ref(),
            &case.expected,
            &config,
        )
        .expect("the gate runs");
        if std::env::var("CALIB_SHOW").is_ok() && r.verdict == Verdict::Fail && c.fail < 3 {
            eprintln!("{}: seed {seed}: {r}", case.name);
        }
        match r.verdict {
            Verdict::Pass => c.pass += 1,
            Verdict::Fail => c.fail += 1,
            Verdict::Inconclusive => c.inconclusive += 1,
            Verdict::NotApplicable => panic!("{}: not applicable", case.name),
        }
        c.plain_fail += u64::from(plain_t_fails(&r));
        c.tail_flagged += u64::from(r.unjudged.iter().any(|u| u.reason.contains("tail index")));
        c.shape_unjudged += u64::from(r.unjudged.iter().any(|u| !u.reason.contains("tail index")));
    }
    c
}

fn interval(k: u64, n: u64) -> String {
    let (lo, hi) = clopper_pearson(k, n, 0.95).expect("an interval");
    format!("{k}/{n} [{:.2} %, {:.2} %]", 100.0 * lo, 100.0 * hi)
}

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100);
    let only: Option<String> = std::env::args().nth(2);
    let sphere = furnace_sphere(1.0, 1.0, 0.5).expect("furnace");
    let l = sphere.equilibrium_radiance();
    let camera = PinholeCamera::new(
        DVec3::new(0.1, 0.2, -0.3),
        DVec3::Y,
        DVec3::Z,
        60f64.to_radians(),
        32,
        32,
    )
    .expect("camera");
    let meter =
        RadianceMeter::new(DVec3::new(0.1, 0.2, -0.3), DVec3::new(0.0, 1.0, 1.0)).expect("meter");
    let boxed = furnace_box(DVec3::new(1.0, 1.5, 2.0), 1.0, 0.4).expect("box");
    let lb = boxed.equilibrium_radiance();
    let box_meter =
        RadianceMeter::new(DVec3::new(0.3, 0.5, 1.2), DVec3::new(1.0, -1.0, 0.5)).expect("meter");
    let wall = (0..boxed.scene().primitives().len())
        .map(PrimitiveId)
        .find(|&id| {
            let p = boxed.scene().surface_point(id, DVec3::new(0.0, 0.75, 1.0));
            p.point.x.abs() < 1e-12 && p.normal.x > 0.5
        })
        .expect("wall x = 0");
    let box_wall = IrradianceMeter::whole(boxed.scene(), wall).expect("wall meter");
    let low_q = PathTracer::bsdf().with_roulette(Some(RussianRoulette {
        start_depth: 0,
        rule: Arc::new(ConstantSurvival { q: 0.2 }),
    }));
    let cases = vec![
        Case {
            name: "skewed camera: PT bsdf, furnace, 32×32 px × 256",
            scene: sphere.scene(),
            sensor: &camera,
            estimator: Box::new(PathTracer::bsdf()),
            expected: vec![l; 32 * 32],
            samples: 256,
            seeds,
            heavy: false,
        },
        Case {
            name: "tiny furnace: PT nee, 32 samples",
            scene: sphere.scene(),
            sensor: &meter,
            estimator: Box::new(PathTracer::nee()),
            expected: vec![l],
            samples: 32,
            seeds: 100 * seeds,
            heavy: false,
        },
        Case {
            name: "box: PT nee (area), radiance, 65 536",
            scene: boxed.scene(),
            sensor: &box_meter,
            estimator: Box::new(PathTracer::nee()),
            expected: vec![lb],
            samples: 65_536,
            seeds,
            heavy: true,
        },
        Case {
            name: "box: PT nee (area), wall, 65 536",
            scene: boxed.scene(),
            sensor: &box_wall,
            estimator: Box::new(PathTracer::nee()),
            expected: vec![PI * lb],
            samples: 65_536,
            seeds,
            heavy: true,
        },
        Case {
            name: "box: PT nee-sa (solid angle), radiance, 65 536",
            scene: boxed.scene(),
            sensor: &box_meter,
            estimator: Box::new(PathTracer::nee().with_emitter_sampling(BySolidAngle)),
            expected: vec![lb],
            samples: 65_536,
            seeds,
            heavy: false,
        },
        Case {
            name: "box: PT nee-sa (solid angle), wall, 65 536",
            scene: boxed.scene(),
            sensor: &box_wall,
            estimator: Box::new(PathTracer::nee().with_emitter_sampling(BySolidAngle)),
            expected: vec![PI * lb],
            samples: 65_536,
            seeds,
            heavy: false,
        },
        Case {
            name: "box: LT connect, wall, 65 536",
            scene: boxed.scene(),
            sensor: &box_wall,
            estimator: Box::new(ParticleTracer::connect()),
            expected: vec![PI * lb],
            samples: 65_536,
            seeds,
            heavy: true,
        },
        Case {
            name: "furnace: roulette q = 0.2 ≤ ρ², 65 536",
            scene: sphere.scene(),
            sensor: &meter,
            estimator: Box::new(low_q),
            expected: vec![l],
            samples: 65_536,
            seeds,
            heavy: true,
        },
        Case {
            name: "furnace: PT bsdf, radiance, 65 536",
            scene: sphere.scene(),
            sensor: &meter,
            estimator: Box::new(PathTracer::bsdf()),
            expected: vec![l],
            samples: 65_536,
            seeds,
            heavy: false,
        },
        Case {
            name: "furnace: PT mis-power, radiance, 65 536",
            scene: sphere.scene(),
            sensor: &meter,
            estimator: Box::new(PathTracer::mis_power()),
            expected: vec![l],
            samples: 65_536,
            seeds,
            heavy: false,
        },
        Case {
            name: "box: PT bsdf, radiance, 65 536",
            scene: boxed.scene(),
            sensor: &box_meter,
            estimator: Box::new(PathTracer::bsdf()),
            expected: vec![lb],
            samples: 65_536,
            seeds,
            heavy: false,
        },
        Case {
            name: "box: PT mis-power, radiance, 65 536",
            scene: boxed.scene(),
            sensor: &box_meter,
            estimator: Box::new(PathTracer::mis_power()),
            expected: vec![lb],
            samples: 65_536,
            seeds,
            heavy: false,
        },
    ];
    println!("| case | variance | FAIL | INCONCLUSIVE | PASS | plain-t FAIL | tail flagged | shape unjudged |");
    println!("|---|---|---|---|---|---|---|---|");
    for case in cases
        .iter()
        .filter(|c| only.as_ref().is_none_or(|o| c.name.contains(o.as_str())))
    {
        let c = run(case);
        let n = case.seeds;
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            case.name,
            if case.heavy { "infinite" } else { "finite" },
            interval(c.fail, n),
            interval(c.inconclusive, n),
            interval(c.pass, n),
            interval(c.plain_fail, n),
            interval(c.tail_flagged, n),
            interval(c.shape_unjudged, n),
        );
    }
}
