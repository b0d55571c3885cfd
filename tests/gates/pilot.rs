//! Measuring tools for designing the matrix, run by hand (`--ignored`); they assert
//! nothing and gate nothing. `pilot` projects each gate's budget and time from a pilot;
//! `sibling_table` measures the relative bias of every planted defect on every case
//! (the numbers quoted in `matrix::mis_defect_bites` and the report).

use super::cases::*;
use furnace::estimators::{estimate, Applicability};
use furnace::runner::Plan;
use furnace::stats::samples_to_detect;

/// Projected budget and time of every gate (power 0.9 against `budget::RELATIVE_BIAS`, α as in `budget`).
#[test]
#[ignore]
fn pilot() {
    let alpha = super::budget::alpha();
    let mut total = 0.0;
    for c in all_cases() {
        for e in estimators() {
            let a = e.estimator.applies(&c.scene, c.sensor.as_ref());
            if let Applicability::NotApplicable { reason } = a {
                println!(
                    "{:<60} {:<15} NA: {reason}",
                    c.label().chars().take(60).collect::<String>(),
                    e.short
                );
                continue;
            }
            let n = 100_000;
            let r = estimate(
                &c.scene,
                c.sensor.as_ref(),
                e.estimator.as_ref(),
                &Plan::new(1, n),
            )
            .unwrap();
            let mut sd: f64 = 0.0;
            let mut zmax: f64 = 0.0;
            for (acc, &x) in r.values.iter().zip(&c.expected) {
                sd = sd.max(acc.std_dev() / x);
                zmax = zmax.max(((acc.mean() - x) / acc.std_error()).abs());
            }
            let need = samples_to_detect(super::budget::RELATIVE_BIAS, sd, alpha, 0.9).unwrap();
            let secs = need as f64 * r.seconds_per_sample();
            total += secs;
            println!(
                "{:<60} {:<15} sd {:>6.3} |z| {:>5.2} {:>7.3} µs N {:>9} → {:>6.2} s",
                c.label().chars().take(60).collect::<String>(),
                e.short,
                sd,
                zmax,
                1e6 * r.seconds_per_sample(),
                need,
                secs
            );
        }
    }
    println!("total wall {total:.1} s");
}

/// Relative bias (and z at 200 000 samples) of each planted defect on each case.
#[test]
#[ignore]
fn sibling_table() {
    use furnace::estimators::planted::*;
    use furnace::estimators::{BySolidAngle, Estimator, ParticleTracer, PathTracer};
    type Bases<T> = Vec<(&'static str, Box<dyn Fn() -> T>)>;
    fn bases() -> Bases<PathTracer> {
        vec![
            ("PT uniform", Box::new(PathTracer::uniform)),
            ("PT nee", Box::new(PathTracer::nee)),
            (
                "PT nee-sa",
                Box::new(|| PathTracer::nee().with_emitter_sampling(BySolidAngle)),
            ),
            ("PT mis-balance", Box::new(PathTracer::mis_balance)),
            ("PT mis-power", Box::new(PathTracer::mis_power)),
        ]
    }
    fn lbases() -> Bases<ParticleTracer> {
        vec![
            ("LT bsdf", Box::new(ParticleTracer::bsdf)),
            ("LT connect", Box::new(ParticleTracer::connect)),
            ("LT mis-balance", Box::new(ParticleTracer::mis_balance)),
            ("LT mis-power", Box::new(ParticleTracer::mis_power)),
        ]
    }
    let rel = |c: &Case, e: &dyn Estimator| -> Option<(f64, f64)> {
        if !e.applies(&c.scene, c.sensor.as_ref()).applies() {
            return None;
        }
        let r = estimate(&c.scene, c.sensor.as_ref(), e, &Plan::new(5, 200_000)).unwrap();
        let mut worst = (0.0f64, 0.0f64);
        for (a, &x) in r.values.iter().zip(&c.expected) {
            let z = (a.mean() - x) / a.std_error();
            if z.abs() >= worst.1.abs() || !z.is_finite() {
                worst = (a.mean() / x - 1.0, z);
            }
        }
        Some(worst)
    };
    for c in all_cases() {
        let kind = c.sensor.name().chars().take(10).collect::<String>();
        for (short, b) in bases() {
            let cands: Vec<(&str, Box<dyn Estimator>)> = vec![
                ("pdf", Box::new(PdfOffByFactor::on(b()))),
                ("cos", Box::new(MissingCosine::on(b()))),
                ("twice", Box::new(EmissionCountedTwice::on(b()))),
                ("mis", Box::new(MisWeightsNotSummingToOne::on(b()))),
            ];
            let mut line = format!("{:.22} {kind} {short:<14}", c.scene_name);
            for (n, e) in cands {
                if let Some((r, z)) = rel(&c, e.as_ref()) {
                    line += &format!(" {n} {r:+.4} ({z:.0})");
                }
            }
            println!("TABLE {line}");
        }
        for (short, b) in lbases() {
            let cands: Vec<(&str, Box<dyn Estimator>)> = vec![
                ("pdf", Box::new(PdfOffByFactor::on(b()))),
                ("cos", Box::new(MissingCosine::on(b()))),
                ("twice", Box::new(EmissionCountedTwice::on(b()))),
                ("mis", Box::new(MisWeightsNotSummingToOne::on(b()))),
                ("fwd", Box::new(ForwardBsdfInAdjoint::on(b()))),
            ];
            let mut line = format!("{:.22} {kind} {short:<14}", c.scene_name);
            for (n, e) in cands {
                if let Some((r, z)) = rel(&c, e.as_ref()) {
                    line += &format!(" {n} {r:+.4} ({z:.0})");
                }
            }
            println!("TABLE {line}");
        }
    }
}
