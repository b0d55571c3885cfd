//! Flag rates of the heavy-tail diagnostic (`stats::TailSketch::diagnose`) on real
//! estimators: the furnace box's known infinite-variance pairs (next-event estimation by
//! area on a radiance meter and on a wall; light tracing with connections onto a wall)
//! against finite-variance ones (next-event estimation by solid angle, whose weight
//! `f cos θx Ω` is bounded, among them), with the plain t test's false-FAIL rate before and
//! after making flagged runs inconclusive.
//!
//! `cargo run --release --example tail_calibration -- [SEEDS] [N] [K]` (defaults 100,
//! 4096, 1024);
//! with `TAIL_TOP=1` it prints the largest values and the fit of seed 0, with `TAIL_DUMP=1`
//! each seed's `k̂(M)`, `k̂₆₄` and diagnosis (to stderr).

use furnace::estimators::{BySolidAngle, Estimator, ParticleTracer, PathTracer, Splats};
use furnace::scene::named::{furnace_box, AnalyticScene};
use furnace::scene::PrimitiveId;
use furnace::sensors::{IrradianceMeter, RadianceMeter, Sensor};
use furnace::stats::{clopper_pearson, one_sample_t_test, Accumulator, TailSketch};
use furnace::Generator;
use glam::DVec3;
use rand::SeedableRng;
use std::f64::consts::PI;

/// A case: name, estimator, sensor, expected value, whether its variance is infinite.
type Case<'a> = (&'a str, Box<dyn Estimator>, &'a dyn Sensor, f64, bool);

fn main() {
    let args: Vec<u64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let seeds = args.first().copied().unwrap_or(100);
    let n = args.get(1).copied().unwrap_or(4096);
    let capacity = args.get(2).copied().unwrap_or(1024) as usize;
    let f = furnace_box(DVec3::new(1.0, 1.5, 2.0), 1.0, 0.4).expect("furnace box");
    let scene = f.scene();
    let l = f.equilibrium_radiance();
    let wall = (0..scene.primitives().len())
        .map(PrimitiveId)
        .find(|&id| {
            let p = scene.surface_point(id, DVec3::new(0.0, 0.75, 1.0));
            p.point.x.abs() < 1e-12 && p.normal.x > 0.5
        })
        .expect("wall x = 0");
    let meter = RadianceMeter::new(DVec3::new(0.3, 0.5, 1.2), DVec3::new(1.0, -1.0, 0.5))
        .expect("radiance meter");
    let irradiance = IrradianceMeter::whole(scene, wall).expect("irradiance meter");
    let cases: Vec<Case> = vec![
        (
            "PT nee, radiance",
            Box::new(PathTracer::nee()),
            &meter,
            l,
            true,
        ),
        (
            "PT nee-sa, radiance",
            Box::new(PathTracer::nee().with_emitter_sampling(BySolidAngle)),
            &meter,
            l,
            false,
        ),
        (
            "PT nee, wall",
            Box::new(PathTracer::nee()),
            &irradiance,
            PI * l,
            true,
        ),
        (
            "PT nee-sa, wall",
            Box::new(PathTracer::nee().with_emitter_sampling(BySolidAngle)),
            &irradiance,
            PI * l,
            false,
        ),
        (
            "LT connect, wall",
            Box::new(ParticleTracer::connect()),
            &irradiance,
            PI * l,
            true,
        ),
        (
            "PT bsdf, radiance",
            Box::new(PathTracer::bsdf()),
            &meter,
            l,
            false,
        ),
        (
            "PT mis-power, radiance",
            Box::new(PathTracer::mis_power()),
            &meter,
            l,
            false,
        ),
        (
            "PT bsdf, wall",
            Box::new(PathTracer::bsdf()),
            &irradiance,
            PI * l,
            false,
        ),
    ];
    println!("{seeds} seeds × N = {n}, K = {capacity}, TailSketch::diagnose, t test at α = 1e-4");
    for (name, e, sensor, expected, heavy) in cases {
        if !e.applies(scene, sensor).applies() {
            println!("{name}: not applicable");
            continue;
        }
        let (mut flags, mut fails, mut fails_unflagged) = (0u64, 0u64, 0u64);
        let (mut at_m, mut deep, mut vetoed, mut no_fit) = (0u64, 0u64, 0u64, 0u64);
        let mut ks = Vec::new();
        for seed in 0..seeds {
            let mut rng = Generator::seed_from_u64(0x7a11_0000 + seed);
            let mut sketch = TailSketch::new(capacity).expect("capacity");
            let mut acc = Accumulator::new();
            for _ in 0..n {
                let mut s = Splats::new(sensor.measurements(), e.terms());
                s.begin();
                e.sample(scene, sensor, &mut rng, &mut s);
                s.end();
                let x = s.finish()[0].mean();
                sketch.push(x);
                acc.push(x);
            }
            if seed == 0 && std::env::var_os("TAIL_TOP").is_some() {
                let top = sketch.largest();
                println!(
                    "  {name}, seed 0: largest {:?}, M-th {:?}, fit {:?}",
                    &top[..8],
                    top.get(sketch.tail_len()),
                    sketch.tail_fit()
                );
            }
            let diagnosis = sketch.diagnose();
            let flagged = diagnosis.as_ref().is_ok_and(|d| d.heavy);
            at_m += u64::from(diagnosis.as_ref().is_ok_and(|d| d.fit.heavy()));
            deep += u64::from(diagnosis.as_ref().is_ok_and(|d| d.deep_heavy));
            vetoed += u64::from(diagnosis.as_ref().is_ok_and(|d| d.fit.heavy() && !d.heavy));
            no_fit += u64::from(diagnosis.is_err());
            if std::env::var_os("TAIL_DUMP").is_some() {
                if let Ok(d) = diagnosis.as_ref() {
                    let k64 = d.deep.as_ref().map_or(f64::NAN, |f| f.k);
                    eprintln!("DUMP {name}|{seed}|{}|{k64}|{}", d.fit.k, d.heavy);
                }
            }
            ks.push(sketch.tail_fit().map(|t| t.k).unwrap_or(f64::NAN));
            let fail = !one_sample_t_test(&acc, expected, 1e-4)
                .expect("t test")
                .passed;
            flags += u64::from(flagged);
            fails += u64::from(fail);
            fails_unflagged += u64::from(fail && !flagged);
        }
        ks.sort_by(f64::total_cmp);
        let (lo, hi) = clopper_pearson(flags, seeds, 0.95).expect("interval");
        println!(
            "{name:24} ({}) diagnosed heavy {flags}/{seeds} [{:.3}, {:.3}] (k̂(M) > 1/2: {at_m}, deep look: {deep}, vetoed by the deep look: {vetoed}, no fit: {no_fit}), k̂(M) median {:.3}; t FAIL {fails} before, {fails_unflagged} after",
            if heavy { "infinite variance" } else { "finite" },
            lo,
            hi,
            ks[ks.len() / 2]
        );
    }
}
