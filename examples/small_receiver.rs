//! A small receiving sphere (radius r, outward) inside a furnace sphere of radius 1, both
//! emitting `Le = 1` with albedo 0.5: a closed furnace, so `L = Le/(1 − ρ) = 2` everywhere
//! and the irradiance on the receiver is `E = π L`. Connections from the outer wall to
//! the receiver test visibility across a segment ~1 long to a target whose coordinates
//! are ~r: at the origin, and shifted by (5, 5, 5). Issue 11: particle connections read
//! 9–23 % low at r = 1e-4 … 1e-2 near the origin when the shadow ray's end tolerance
//! scaled with the target's coordinates.
//!
//! `cargo run --release --example small_receiver -- [SAMPLES]` (default 200 000).

use furnace::estimators::{estimate, Estimator, ParticleTracer, PathTracer};
use furnace::runner::Plan;
use furnace::scene::bsdf::Lambertian;
use furnace::scene::emitter::DiffuseEmission;
use furnace::scene::shape::{Orientation, Sphere};
use furnace::scene::{Primitive, PrimitiveId, SceneBuilder};
use furnace::sensors::IrradianceMeter;
use glam::DVec3;
use std::f64::consts::PI;

fn main() {
    let samples: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200_000);
    let expected = PI * 2.0;
    println!("| r | centre | estimator | estimate ± s.e. | relative bias | z |");
    println!("|---|---|---|---|---|---|");
    for r in [1e-4, 1e-3, 1e-2, 1e-1] {
        for shift in [DVec3::ZERO, DVec3::splat(5.0)] {
            let mut b = SceneBuilder::new();
            let bsdf = Lambertian::new(0.5).expect("albedo");
            let le = DiffuseEmission::new(1.0).expect("Le");
            b.add(
                Primitive::new(
                    Sphere::new(shift, 1.0, Orientation::Inward).expect("wall"),
                    bsdf,
                )
                .emitting(le),
            );
            b.add(
                Primitive::new(
                    Sphere::new(shift, r, Orientation::Outward).expect("ball"),
                    bsdf,
                )
                .emitting(le),
            );
            let scene = b.build().expect("scene");
            let meter = IrradianceMeter::whole(&scene, PrimitiveId(1)).expect("meter");
            let estimators: [(&str, Box<dyn Estimator>); 2] = [
                ("LT connect", Box::new(ParticleTracer::connect())),
                ("PT nee", Box::new(PathTracer::nee())),
            ];
            for (name, e) in estimators {
                let est = estimate(&scene, &meter, e.as_ref(), &Plan::new(0x5ca1e, samples))
                    .expect("estimate");
                let a = &est.values[0];
                let bias = a.mean() / expected - 1.0;
                println!(
                    "| {r:e} | {shift} | {name} | {:.5} ± {:.5} | {:+.2} % | {:+.1} |",
                    a.mean(),
                    a.std_error(),
                    100.0 * bias,
                    (a.mean() - expected) / a.std_error()
                );
            }
        }
    }
}
