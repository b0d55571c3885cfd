//! Cost per path of each estimator on the furnace sphere and the plane under a disk
//! light, and of each skip on versus off. One iteration is `PATHS` samples of a
//! one-measurement sensor drawn on one thread (so one sample is one path); divide the
//! reported time by `PATHS`, or read the throughput in paths per second.
//!
//! `cargo bench --bench estimators` (about a minute on two cores); `-- sampler/` for the
//! pseudo-random and Sobol samplers side by side.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use furnace::estimators::{BySolidAngle, Estimator, ParticleTracer, PathTracer, Skips, Splats};
use furnace::scene::named::{furnace_sphere, AnalyticScene, PlaneUnderDisk};
use furnace::scene::{PrimitiveId, Scene};
use furnace::sensors::{DiskRegion, IrradianceMeter, Sensor};
use furnace::Generator;
use glam::DVec3;
use rand::SeedableRng;
use std::hint::black_box;
use std::time::Duration;

const PATHS: u64 = 2000;

type MakeEstimator = fn(Skips) -> Box<dyn Estimator>;

fn run(scene: &Scene, sensor: &dyn Sensor, e: &dyn Estimator, rng: &mut Generator) -> f64 {
    let mut splats = Splats::new(1, e.terms());
    for _ in 0..PATHS {
        splats.begin();
        e.sample(scene, sensor, rng, &mut splats);
        splats.end();
    }
    splats.finish()[0].mean()
}

struct Case {
    name: &'static str,
    scene: Scene,
    sensor: Box<dyn Sensor>,
}

fn cases() -> Vec<Case> {
    let f = furnace_sphere(1.0, 1.0, 0.5).unwrap();
    let d = PlaneUnderDisk::new(0.5, 1.5, 2.0, 0.7, 10.0).unwrap();
    let furnace_meter = IrradianceMeter::whole(f.scene(), PrimitiveId(0)).unwrap();
    let disk_meter = IrradianceMeter::new(
        d.scene(),
        PrimitiveId(0),
        DiskRegion::new(DVec3::ZERO, DVec3::Z, 0.4).unwrap(),
    )
    .unwrap();
    vec![
        Case {
            name: "furnace sphere",
            scene: f.scene().clone(),
            sensor: Box::new(furnace_meter),
        },
        Case {
            name: "plane under disk",
            scene: d.scene().clone(),
            sensor: Box::new(disk_meter),
        },
    ]
}

fn estimators() -> Vec<(&'static str, Box<dyn Estimator>)> {
    vec![
        ("PT uniform", Box::new(PathTracer::uniform())),
        ("PT bsdf", Box::new(PathTracer::bsdf())),
        ("PT nee area", Box::new(PathTracer::nee())),
        (
            "PT nee solid angle",
            Box::new(PathTracer::nee().with_emitter_sampling(BySolidAngle)),
        ),
        ("PT mis balance", Box::new(PathTracer::mis_balance())),
        ("PT mis power", Box::new(PathTracer::mis_power())),
        ("LT uniform", Box::new(ParticleTracer::uniform())),
        ("LT bsdf", Box::new(ParticleTracer::bsdf())),
        ("LT connect", Box::new(ParticleTracer::connect())),
        ("LT mis balance", Box::new(ParticleTracer::mis_balance())),
    ]
}

fn per_path(c: &mut Criterion) {
    for case in cases() {
        let mut g = c.benchmark_group(format!("per path/{}", case.name));
        g.throughput(Throughput::Elements(PATHS));
        for (name, e) in estimators() {
            let mut rng = Generator::seed_from_u64(1);
            g.bench_function(BenchmarkId::from_parameter(name), |b| {
                b.iter(|| black_box(run(&case.scene, case.sensor.as_ref(), e.as_ref(), &mut rng)))
            });
        }
        g.finish();
    }
}

/// The samplers side by side: `PATHS` samples, each begun by `next_sample` as the engine
/// does, from the pseudo-random batch stream and from a Sobol replica (the ratio is the
/// quasi-random generator's cost per path).
fn samplers(c: &mut Criterion) {
    use furnace::runner::{Plan, Sampler};
    let plan = Plan::new(1, 1 << 16);
    for case in cases() {
        let mut g = c.benchmark_group(format!("sampler/{}", case.name));
        g.throughput(Throughput::Elements(PATHS));
        for (name, e) in [
            (
                "PT bsdf",
                Box::new(PathTracer::bsdf()) as Box<dyn Estimator>,
            ),
            ("PT nee area", Box::new(PathTracer::nee())),
        ] {
            for sampler in [Sampler::Pseudo, Sampler::Sobol] {
                let id = format!("{name}/{}", sampler.name());
                g.bench_function(BenchmarkId::from_parameter(id), |b| {
                    b.iter(|| {
                        let mut rng = Generator::for_batch(sampler, &plan, 0);
                        let mut splats = Splats::new(1, e.terms());
                        for _ in 0..PATHS {
                            splats.begin();
                            rng.next_sample();
                            e.sample(&case.scene, case.sensor.as_ref(), &mut rng, &mut splats);
                            splats.end();
                        }
                        black_box(splats.finish()[0].mean())
                    })
                });
            }
        }
        g.finish();
    }
}

fn skips(c: &mut Criterion) {
    type Flip = fn(&mut Skips);
    let flips: [(&str, Flip); 4] = [
        ("visibility", |s| s.visibility = false),
        ("unlit_nee", |s| s.unlit_nee = false),
        ("dead_bounces", |s| s.dead_bounces = false),
        ("single_strategy_mis", |s| s.single_strategy_mis = false),
    ];
    let dark = furnace_sphere(1.0, 0.0, 0.5).unwrap();
    let dark_meter = IrradianceMeter::whole(dark.scene(), PrimitiveId(0)).unwrap();
    for case in cases() {
        let mut g = c.benchmark_group(format!("skips/{}", case.name));
        g.throughput(Throughput::Elements(PATHS));
        for (skip, flip) in flips {
            // The scene where the skip can act: a dark furnace for NEE without lights.
            let (scene, sensor): (&Scene, &dyn Sensor) = if skip == "unlit_nee" {
                if case.name != "furnace sphere" {
                    continue;
                }
                (dark.scene(), &dark_meter)
            } else {
                (&case.scene, case.sensor.as_ref())
            };
            let bases: [(&str, MakeEstimator); 2] = [
                ("PT mis", |s| {
                    Box::new(PathTracer::mis_power().with_skips(s))
                }),
                ("LT mis", |s| {
                    Box::new(ParticleTracer::mis_balance().with_skips(s))
                }),
            ];
            for (label, base) in bases {
                for on in [true, false] {
                    let mut s = Skips::ALL;
                    if !on {
                        flip(&mut s);
                    }
                    let e = base(s);
                    let mut rng = Generator::seed_from_u64(1);
                    let id = format!("{label} {skip} {}", if on { "on" } else { "off" });
                    g.bench_function(BenchmarkId::from_parameter(id), |b| {
                        b.iter(|| black_box(run(scene, sensor, e.as_ref(), &mut rng)))
                    });
                }
            }
        }
        g.finish();
    }
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
}

criterion_group! {
    name = benches;
    config = config();
    targets = per_path, samplers, skips
}
criterion_main!(benches);
