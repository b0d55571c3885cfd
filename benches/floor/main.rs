//! The per-path floor: each estimator (path_bsdf, path_nee) on each scene (the furnace
//! sphere, the plane under a disk light) as a bare hand-written loop (`loops.rs`) beside
//! the library's `PathTracer` drawn through `Estimator::sample` into `Splats` (as
//! `benches/estimators.rs` does), so that the ratio library/floor is the figure.
//!
//! `cargo bench --bench floor` (about a minute). Before timing, it checks on 200 000
//! paths each that floor and library agree (their means within 4 standard errors of each
//! other and of the closed form; fixed seeds, so the check is deterministic; a correct
//! pair fails one of its 3 z-tests with probability < 2e-4) and prints both σ's. Then
//! criterion times each pair in one group (`floor/<scene>/<estimator>`, `floor` and
//! `furnace`), and at the end the ratio is measured again as CPU time of the calling
//! thread (`CLOCK_THREAD_CPUTIME_ID`) over interleaved rounds of both, so that a busy
//! machine slows both alike: it prints `ns/path` of each and `ratio = library/floor`,
//! and beside them the floor's values pushed through the library's per-sample
//! statistics (`Splats`), whose extra time over the floor (`stats`) is the part of the
//! gap that is not tracing.
//! `cargo bench --bench floor -- --ratios` prints only the check and the ratios;
//! `-- --check` only the check (what `scripts/floor_instructions.sh` counts under
//! callgrind, which the thread-CPU clock would stop); `FLOOR_CASE=sphere/path_nee` keeps
//! the cases whose name contains it.

mod loops;

use criterion::{BenchmarkId, Criterion, Throughput};
use furnace::estimators::{Estimator, PathTracer, Splats};
use furnace::scene::named::{furnace_sphere, AnalyticScene, PlaneUnderDisk};
use furnace::scene::{PrimitiveId, Scene};
use furnace::sensors::{DiskRegion, IrradianceMeter, Sensor};
use furnace::Generator;
use glam::DVec3;
use loops::Tally;
use rand::SeedableRng;
use std::hint::black_box;
use std::time::Duration;

/// Paths per timed iteration.
const PATHS: u64 = 2000;

enum Floor {
    Furnace(loops::Furnace),
    Plane(loops::Plane),
}

impl Floor {
    #[inline(always)]
    fn path(&self, rng: &mut Generator) -> f64 {
        match self {
            Floor::Furnace(f) => f.path(rng),
            Floor::Plane(p) => p.path(rng),
        }
    }
}

struct Case {
    name: String,
    scene: Scene,
    sensor: Box<dyn Sensor>,
    estimator: PathTracer,
    floor: Floor,
    expected: f64,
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
    let furnace_expected = furnace_meter.closed_form(&f).unwrap()[0];
    let plane_expected = disk_meter.closed_form(&d).unwrap()[0];
    let mut out = Vec::new();
    for (label, nee) in [("path_bsdf", false), ("path_nee", true)] {
        let estimator = if nee {
            PathTracer::nee()
        } else {
            PathTracer::bsdf()
        };
        out.push(Case {
            name: format!("furnace sphere/{label}"),
            scene: f.scene().clone(),
            sensor: Box::new(furnace_meter.clone()),
            estimator: estimator.clone(),
            floor: Floor::Furnace(loops::Furnace {
                radius: 1.0,
                le: 1.0,
                rho: 0.5,
                nee,
            }),
            expected: furnace_expected,
        });
        out.push(Case {
            name: format!("plane under disk/{label}"),
            scene: d.scene().clone(),
            sensor: Box::new(disk_meter.clone()),
            estimator,
            floor: Floor::Plane(loops::Plane {
                a: 0.5,
                h: 1.5,
                l0: 2.0,
                meter: 0.4,
                scale: 50.0,
                nee,
            }),
            expected: plane_expected,
        });
    }
    out
}

fn run_library(case: &Case, paths: u64, rng: &mut Generator) -> f64 {
    let mut splats = Splats::new(1, case.estimator.terms());
    for _ in 0..paths {
        splats.begin();
        case.estimator
            .sample(&case.scene, case.sensor.as_ref(), rng, &mut splats);
        splats.end();
    }
    splats.finish()[0].mean()
}

fn run_floor(case: &Case, paths: u64, rng: &mut Generator) -> Tally {
    let mut t = Tally::default();
    for _ in 0..paths {
        t.push(case.floor.path(rng));
    }
    t
}

/// The floor's values through the library's per-sample statistics (`Splats`: the sum
/// of each sample into its accumulator, moments to the fourth, and the tail sketch), the
/// part of the library's cost that is not tracing.
fn run_floor_statistics(case: &Case, paths: u64, rng: &mut Generator) -> f64 {
    let mut splats = Splats::new(1, 1);
    for _ in 0..paths {
        splats.begin();
        splats.add(0, case.floor.path(rng));
        splats.end();
    }
    splats.finish()[0].mean()
}

/// Floor and library agree: the same estimator.
fn check(cases: &[Case]) {
    const N: u64 = 200_000;
    println!("check ({N} paths each; z = difference / standard error):");
    for case in cases {
        let floor = run_floor(case, N, &mut Generator::seed_from_u64(11));
        let mut splats = Splats::new(1, case.estimator.terms());
        let mut rng = Generator::seed_from_u64(12);
        for _ in 0..N {
            splats.begin();
            case.estimator
                .sample(&case.scene, case.sensor.as_ref(), &mut rng, &mut splats);
            splats.end();
        }
        let lib = splats.finish()[0];
        let z_pair = (lib.mean() - floor.mean()) / lib.std_error().hypot(floor.std_error());
        let z_floor = (floor.mean() - case.expected) / floor.std_error();
        let z_lib = (lib.mean() - case.expected) / lib.std_error();
        println!(
            "  {:32} exact {:.6}  floor {:.6} σ {:.4}  library {:.6} σ {:.4}  z(lib−floor) {:+.2} z(floor) {:+.2} z(lib) {:+.2}",
            case.name,
            case.expected,
            floor.mean(),
            floor.sigma(),
            lib.mean(),
            lib.std_dev(),
            z_pair,
            z_floor,
            z_lib
        );
        for z in [z_pair, z_floor, z_lib] {
            assert!(z.abs() < 4.0, "{}: floor and library disagree", case.name);
        }
        let rel = (lib.std_dev() - floor.sigma()).abs() / floor.sigma();
        assert!(rel < 0.05, "{}: σ differs by {rel}", case.name);
    }
}

fn thread_cpu_seconds() -> f64 {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

/// CPU time per path of floor and library over interleaved rounds, and their ratio;
/// beside them the floor's values through the library's statistics, so that the gap
/// splits into statistics (`stats`: that loop over the floor) and the rest (tracing).
fn ratios(cases: &[Case]) {
    const ROUNDS: usize = 30;
    const PER_ROUND: u64 = 20_000;
    println!("CPU time per path (thread CPU time, {ROUNDS} interleaved rounds of {PER_ROUND} paths each):");
    for case in cases {
        let (mut t_floor, mut t_stats, mut t_lib) = (0.0, 0.0, 0.0);
        let mut rf = Generator::seed_from_u64(5);
        let mut rs = Generator::seed_from_u64(5);
        let mut rl = Generator::seed_from_u64(5);
        // Warm-up.
        black_box(run_floor(case, PER_ROUND, &mut rf));
        black_box(run_floor_statistics(case, PER_ROUND, &mut rs));
        black_box(run_library(case, PER_ROUND, &mut rl));
        for _ in 0..ROUNDS {
            let s = thread_cpu_seconds();
            black_box(run_floor(case, PER_ROUND, &mut rf));
            let m = thread_cpu_seconds();
            black_box(run_floor_statistics(case, PER_ROUND, &mut rs));
            let n = thread_cpu_seconds();
            black_box(run_library(case, PER_ROUND, &mut rl));
            let e = thread_cpu_seconds();
            t_floor += m - s;
            t_stats += n - m;
            t_lib += e - n;
        }
        let n = (ROUNDS as u64 * PER_ROUND) as f64;
        println!(
            "  {:32} floor {:6.1} ns/path  library {:6.1} ns/path  ratio = {:.2}   (floor with the library's statistics {:6.1} ns/path: stats {:.2} of the floor)",
            case.name,
            1e9 * t_floor / n,
            1e9 * t_lib / n,
            t_lib / t_floor,
            1e9 * t_stats / n,
            (t_stats - t_floor) / t_floor
        );
    }
}

fn criterion_groups(c: &mut Criterion, cases: &[Case]) {
    for case in cases {
        let mut g = c.benchmark_group(format!("floor/{}", case.name));
        g.throughput(Throughput::Elements(PATHS));
        let mut rng = Generator::seed_from_u64(1);
        g.bench_function(BenchmarkId::from_parameter("floor"), |b| {
            b.iter(|| black_box(run_floor(case, PATHS, &mut rng)))
        });
        let mut rng = Generator::seed_from_u64(1);
        g.bench_function(BenchmarkId::from_parameter("furnace"), |b| {
            b.iter(|| black_box(run_library(case, PATHS, &mut rng)))
        });
        g.finish();
    }
}

fn main() {
    // `FLOOR_CASE=nee` (say) keeps the cases whose name contains it (for profiling).
    let only = std::env::var("FLOOR_CASE").unwrap_or_default();
    let cases: Vec<Case> = cases()
        .into_iter()
        .filter(|c| c.name.contains(&only))
        .collect();
    check(&cases);
    if std::env::args().any(|a| a == "--check") {
        return;
    }
    let only_ratios = std::env::args().any(|a| a == "--ratios");
    if !only_ratios {
        let mut c = Criterion::default()
            .sample_size(10)
            .warm_up_time(Duration::from_millis(300))
            .measurement_time(Duration::from_secs(1))
            .configure_from_args();
        criterion_groups(&mut c, &cases);
        c.final_summary();
    }
    ratios(&cases);
}
