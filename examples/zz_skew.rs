use furnace::estimators::{estimate, Estimator, PathTracer};
use furnace::runner::Plan;
use furnace::scene::named::{split_sphere, AnalyticScene, Zone};
use furnace::scene::PrimitiveId;
use furnace::sensors::IrradianceMeter;
fn main() {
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
    let m = IrradianceMeter::whole(s, PrimitiveId(0)).unwrap();
    let e = PathTracer::nee().with_roulette(None).depth_resolved(4);
    let est = estimate(s, &m, &e, &Plan::new(7, 20000)).unwrap();
    for (k, a) in est.values.iter().enumerate() {
        println!(
            "term {k}: mean {:.5} sd {:.4} skew {:.2} nonzero {}",
            a.mean(),
            a.std_dev(),
            a.skewness(),
            a.nonzero()
        );
    }
}
