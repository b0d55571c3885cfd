//! Value stability: the estimators' output on fixed streams, pinned bit for bit (as
//! rand's `value_stability` tests pin its distributions). A change that alters any
//! estimator's arithmetic or its use of random numbers fails here; if the change is
//! meant, print the new table with `cargo test --release --lib stability -- --nocapture`
//! and say in the commit why the numbers moved.

use super::planted::*;
use super::*;
use crate::scene::named::{furnace_sphere, AnalyticScene, PlaneUnderDisk};
use crate::scene::Scene;
use crate::sensors::{DiskRegion, IrradianceMeter, PinholeCamera, Sensor};
use crate::Generator;
use glam::DVec3;
use rand::SeedableRng;

/// The means and second central moments of every measurement after `n` samples from the
/// stream seeded with `seed`, as bits, folded into one word (FNV-1a over the bits).
fn fingerprint(scene: &Scene, sensor: &dyn Sensor, e: &dyn Estimator, n: u64) -> u64 {
    let mut rng = Generator::seed_from_u64(0x5eed);
    let mut out = Splats::new(sensor.measurements(), e.terms());
    for _ in 0..n {
        out.begin();
        e.sample(scene, sensor, &mut rng, &mut out);
        out.end();
    }
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for a in out.finish() {
        for x in [a.mean(), a.m2()] {
            h ^= x.to_bits();
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

fn camera(position: DVec3, forward: DVec3) -> PinholeCamera {
    PinholeCamera::new(position, forward, DVec3::Z, 0.8, 2, 2).unwrap()
}

fn estimators() -> Vec<(&'static str, Box<dyn Estimator>)> {
    vec![
        ("path_uniform", Box::new(PathTracer::uniform())),
        ("path_bsdf", Box::new(PathTracer::bsdf())),
        ("path_nee", Box::new(PathTracer::nee())),
        (
            "path_nee_solid_angle",
            Box::new(PathTracer::nee().with_emitter_sampling(BySolidAngle)),
        ),
        ("path_mis_balance", Box::new(PathTracer::mis_balance())),
        ("path_mis_power", Box::new(PathTracer::mis_power())),
        ("particle_bsdf", Box::new(ParticleTracer::bsdf())),
        ("particle_connect", Box::new(ParticleTracer::connect())),
        ("particle_mis_power", Box::new(ParticleTracer::mis_power())),
        ("missing_cosine", Box::new(MissingCosine::new())),
        (
            "missing_cosine_particle",
            Box::new(MissingCosine::on(ParticleTracer::connect())),
        ),
        ("pdf_off_by_factor", Box::new(PdfOffByFactor::new())),
        (
            "pdf_off_by_factor_particle",
            Box::new(PdfOffByFactor::on(ParticleTracer::bsdf()).with_factor(1.5)),
        ),
        ("roulette_not_divided", Box::new(RouletteNotDivided::new())),
        ("mis_not_one", Box::new(MisWeightsNotSummingToOne::new())),
        (
            "mis_not_one_particle",
            Box::new(MisWeightsNotSummingToOne::on(ParticleTracer::mis_balance())),
        ),
        ("emission_twice", Box::new(EmissionCountedTwice::new())),
        (
            "emission_twice_particle",
            Box::new(EmissionCountedTwice::on(ParticleTracer::connect())),
        ),
        ("forward_bsdf", Box::new(ForwardBsdfInAdjoint::new())),
        ("depth_off_by_one", Box::new(DepthOffByOne::new())),
    ]
}

#[test]
fn estimates_are_pinned_bit_for_bit() {
    let furnace = furnace_sphere(1.0, 1.0, 0.6).unwrap();
    let disk = PlaneUnderDisk::new(0.5, 1.5, 2.0, 0.7, 10.0).unwrap();
    let meter = IrradianceMeter::new(
        disk.scene(),
        PlaneUnderDisk::PLANE,
        DiskRegion::new(DVec3::new(0.2, 0.0, 0.0), DVec3::Z, 0.5).unwrap(),
    )
    .unwrap();
    let scenes: [(&str, &Scene, &dyn Sensor); 3] = [
        (
            "furnace",
            furnace.scene(),
            &camera(DVec3::new(0.1, 0.2, -0.3), DVec3::new(0.3, -1.0, 0.2)),
        ),
        (
            "disk",
            disk.scene(),
            &camera(DVec3::new(0.3, 0.0, 1.0), DVec3::new(-0.2, 0.1, -1.0)),
        ),
        ("disk meter", disk.scene(), &meter),
    ];
    let mut table = Vec::new();
    for (scene_name, scene, cam) in &scenes {
        for (name, e) in estimators() {
            table.push((
                *scene_name,
                name,
                fingerprint(scene, *cam, e.as_ref(), 3_000),
            ));
        }
    }
    for (s, e, h) in &table {
        println!("        (\"{s}\", \"{e}\", {h:#018x}),");
    }
    let mismatched: Vec<String> = table
        .iter()
        .zip(PINNED)
        .filter(|(got, want)| **got != **want)
        .map(|(got, want)| {
            format!(
                "{} / {}: {:#018x}, pinned {:#018x}",
                got.0, got.1, got.2, want.2
            )
        })
        .collect();
    assert_eq!(table.len(), PINNED.len(), "the table changed shape");
    assert!(
        mismatched.is_empty(),
        "estimates moved:\n{}",
        mismatched.join("\n")
    );
}

/// Printed by the test above. Moved last (in the furnace's next-event and connection
/// rows and one MIS row of the disk meter) by the floor levers: spawned rays keep their
/// unit direction un-renormalised, sphere hits and area samples are not re-projected,
/// and a light sample's density by area uses the distance computed once; each moves
/// only the last bits of a geometric factor (the floor bench's means over 200 000 paths
/// on the furnace and plane meters are unchanged in the 7 digits it prints); and the
/// furnace rows again when the default roulette became `q = min(1, β/0.1)` from bounce 1
/// (roulette plays there); and every row when the samplers' sines and cosines came from
/// libm's kernels (`space::sample::angle`), which moves directions by an ulp (the quick
/// suite's 216 estimates moved by at most 3·10⁻¹⁶ relative, no verdict changed); and
/// the next-event and particle rows when tracers stopped drawing the numbers nothing
/// reads (a one-emitter scene's choice of light, a pinhole's connection and its rays'
/// direction pair), which moves every later draw of their streams; and the disk rows of
/// next-event estimation by solid angle when a disk's bounding cone became its own
/// (`DirectionCone::of_disk`), not its bounding sphere's, a different sampler, and the
/// off-axis one again when its cone was computed without cancellation (an ulp); and the
/// furnace's particle rows when a particle's rays (from the light and after a bounce)
/// kept their unit directions un-renormalised, as paths' do (an ulp).
const PINNED: &[(&str, &str, u64)] = &[
    ("furnace", "path_uniform", 0x9e531fb4a6e59b11),
    ("furnace", "path_bsdf", 0x9e531fb4a6e59b11),
    ("furnace", "path_nee", 0x533ea4681c713c7a),
    ("furnace", "path_nee_solid_angle", 0x171070ab6a0fd202),
    ("furnace", "path_mis_balance", 0xd092bb136df7b06e),
    ("furnace", "path_mis_power", 0xc1a08f07239ef9d4),
    ("furnace", "particle_bsdf", 0xa8c7f832281a39c5),
    ("furnace", "particle_connect", 0xf7e962b28980372d),
    ("furnace", "particle_mis_power", 0xf7e962b28980372d),
    ("furnace", "missing_cosine", 0x0f0dee5a9ea55aa0),
    ("furnace", "missing_cosine_particle", 0x17f38d98a5f6e49e),
    ("furnace", "pdf_off_by_factor", 0x0314144919e6f168),
    ("furnace", "pdf_off_by_factor_particle", 0xa8c7f832281a39c5),
    ("furnace", "roulette_not_divided", 0xaec09f9dc0c61dae),
    ("furnace", "mis_not_one", 0x86713977afa2dd7c),
    ("furnace", "mis_not_one_particle", 0xf7e962b28980372d),
    ("furnace", "emission_twice", 0x87d5e04df7e03383),
    ("furnace", "emission_twice_particle", 0xf7e962b28980372d),
    ("furnace", "forward_bsdf", 0xf7e962b28980372d),
    ("furnace", "depth_off_by_one", 0x108c73d3f75d7505),
    ("disk", "path_uniform", 0x572aa5164dc83b91),
    ("disk", "path_bsdf", 0x572aa5164dc83b91),
    ("disk", "path_nee", 0xe62fb002980feb46),
    ("disk", "path_nee_solid_angle", 0xca9ea5bd5d2c6dd1),
    ("disk", "path_mis_balance", 0x0b7ab9ab870f7b6d),
    ("disk", "path_mis_power", 0x97fb3ee7fd2dddc6),
    ("disk", "particle_bsdf", 0xa8c7f832281a39c5),
    ("disk", "particle_connect", 0x3b2457a4b5b73a74),
    ("disk", "particle_mis_power", 0x3b2457a4b5b73a74),
    ("disk", "missing_cosine", 0x1df123f5eec7132c),
    ("disk", "missing_cosine_particle", 0x07fc025c774439df),
    ("disk", "pdf_off_by_factor", 0xa0caa5164dc83b91),
    ("disk", "pdf_off_by_factor_particle", 0xa8c7f832281a39c5),
    ("disk", "roulette_not_divided", 0x572aa5164dc83b91),
    ("disk", "mis_not_one", 0x1a51fd6b927307b1),
    ("disk", "mis_not_one_particle", 0x3b2457a4b5b73a74),
    ("disk", "emission_twice", 0x8440e947a33ec5fd),
    ("disk", "emission_twice_particle", 0x3b2457a4b5b73a74),
    ("disk", "forward_bsdf", 0x3b2457a4b5b73a74),
    ("disk", "depth_off_by_one", 0x572aa5164dc83b91),
    ("disk meter", "path_uniform", 0x9a4e379f1388127b),
    ("disk meter", "path_bsdf", 0x9a4e379f1388127b),
    ("disk meter", "path_nee", 0xc339826a10538416),
    ("disk meter", "path_nee_solid_angle", 0x43b8513ede57534e),
    ("disk meter", "path_mis_balance", 0x9baa612023017fed),
    ("disk meter", "path_mis_power", 0x700d15457ec3439d),
    ("disk meter", "particle_bsdf", 0x85bdeef87dcaddac),
    ("disk meter", "particle_connect", 0x279c4df6f492c4c9),
    ("disk meter", "particle_mis_power", 0x0ca532aea977548e),
    ("disk meter", "missing_cosine", 0xc1bb1c1eaee216fb),
    ("disk meter", "missing_cosine_particle", 0x4edfa2de318f7f90),
    ("disk meter", "pdf_off_by_factor", 0x9a4e379f1388127b),
    (
        "disk meter",
        "pdf_off_by_factor_particle",
        0x85bdeef87dcaddac,
    ),
    ("disk meter", "roulette_not_divided", 0x9a4e379f1388127b),
    ("disk meter", "mis_not_one", 0x71f31c33e0c3c17a),
    ("disk meter", "mis_not_one_particle", 0xb3903c6eed3bbdfc),
    ("disk meter", "emission_twice", 0xa9c29735091a2893),
    ("disk meter", "emission_twice_particle", 0x55fec80468688720),
    ("disk meter", "forward_bsdf", 0x279c4df6f492c4c9),
    ("disk meter", "depth_off_by_one", 0x9a4e379f1388127b),
];

/// A BSDF that forwards every method to another but hides what it is: the walk reaches
/// it through its trait object, never inline (`Bsdf::as_lambertian` is `None`).
#[derive(Debug)]
struct Hidden(std::sync::Arc<dyn crate::scene::bsdf::Bsdf>);

impl crate::scene::bsdf::Bsdf for Hidden {
    fn eval(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.0.eval(wi, wo)
    }
    fn eval_adjoint(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.0.eval_adjoint(wi, wo)
    }
    fn eval_pair(&self, given: DVec3, sampled: DVec3, mode: crate::scene::bsdf::Transport) -> f64 {
        self.0.eval_pair(given, sampled, mode)
    }
    fn conserves_energy(&self) -> bool {
        self.0.conserves_energy()
    }
    fn is_delta(&self) -> bool {
        self.0.is_delta()
    }
    fn as_dielectric(&self) -> Option<&crate::scene::bsdf::SmoothDielectric> {
        self.0.as_dielectric()
    }
    fn sample(
        &self,
        given: DVec3,
        u: glam::DVec2,
        mode: crate::scene::bsdf::Transport,
    ) -> Option<crate::scene::bsdf::BsdfSample> {
        self.0.sample(given, u, mode)
    }
    fn pdf(&self, given: DVec3, sampled: DVec3, mode: crate::scene::bsdf::Transport) -> f64 {
        self.0.pdf(given, sampled, mode)
    }
    fn albedo(&self, wi: DVec3) -> f64 {
        self.0.albedo(wi)
    }
    fn is_reciprocal(&self) -> bool {
        self.0.is_reciprocal()
    }
    fn is_black(&self) -> bool {
        self.0.is_black()
    }
    fn name(&self) -> &'static str {
        self.0.name()
    }
}

/// A survival rule that forwards to another and hides that it is a weight window
/// ([`SurvivalRule::window`] is `None`): the walk calls it.
#[derive(Debug)]
struct HiddenRule(std::sync::Arc<dyn SurvivalRule>);

impl SurvivalRule for HiddenRule {
    fn survival(&self, throughput: f64, depth: usize) -> f64 {
        self.0.survival(throughput, depth)
    }
    fn steady_survival(&self, factor: f64) -> f64 {
        self.0.steady_survival(factor)
    }
    fn name(&self) -> String {
        self.0.name()
    }
    fn chosen_per_job(&self) -> bool {
        self.0.chosen_per_job()
    }
}

/// The walk's shortcuts (the built-in Lambertian called inline, a weight-window roulette
/// applied without a call) give the numbers of the trait objects they stand for, bit for
/// bit, for every tracer and next-event mode, on both scenes of the pins.
#[test]
fn the_inline_lambertian_and_window_give_the_trait_objects_numbers() {
    use crate::scene::{PrimitiveId, SceneBuilder};
    let furnace = furnace_sphere(1.0, 1.0, 0.6).unwrap();
    let disk = PlaneUnderDisk::new(0.5, 1.5, 2.0, 0.7, 10.0).unwrap();
    let hide = |scene: &Scene| {
        let mut b = SceneBuilder::new();
        for p in scene.primitives() {
            let mut p = p.clone();
            p.bsdf = std::sync::Arc::new(Hidden(p.bsdf.clone()));
            b.add(p);
        }
        b.build().unwrap()
    };
    let cam = camera(DVec3::new(0.1, 0.2, -0.3), DVec3::new(0.3, -1.0, 0.2));
    let meter = IrradianceMeter::new(
        disk.scene(),
        PlaneUnderDisk::PLANE,
        DiskRegion::new(DVec3::new(0.2, 0.0, 0.0), DVec3::Z, 0.5).unwrap(),
    )
    .unwrap();
    let scenes: [(&Scene, &dyn Sensor); 2] = [(furnace.scene(), &cam), (disk.scene(), &meter)];
    // Each tracer beside itself with its roulette's rule behind a `HiddenRule`.
    let hide_rule = |rr: &Option<RussianRoulette>| {
        rr.clone()
            .map(|r| RussianRoulette::new(r.start_depth, HiddenRule(r.rule)))
    };
    let paths = [
        // Uniform directions: never the inline Lambertian (on both sides).
        PathTracer::uniform(),
        PathTracer::bsdf(),
        // q = min(1, β) (a window of t = 1) from bounce 2.
        PathTracer::bsdf().with_roulette(Some(RussianRoulette::new(2, ThroughputSurvival))),
        PathTracer::nee(),
        PathTracer::mis_balance(),
        PathTracer::mis_power(),
    ];
    let mut tracers: Vec<(Box<dyn Estimator>, Box<dyn Estimator>)> = Vec::new();
    for t in paths {
        let called = t.clone().with_roulette(hide_rule(&t.walk.roulette));
        tracers.push((Box::new(t), Box::new(called)));
    }
    for t in [ParticleTracer::connect(), ParticleTracer::mis_power()] {
        let called = t.clone().with_roulette(hide_rule(&t.walk.roulette));
        tracers.push((Box::new(t), Box::new(called)));
    }
    for (scene, sensor) in scenes {
        // The shortcut is taken in the scene as built, not in the hidden one.
        let hidden = hide(scene);
        let lambertian = PrimitiveId(0);
        assert!(scene.vertex_info(lambertian).lambertian.is_some());
        assert!(hidden.vertex_info(lambertian).lambertian.is_none());
        for (inline, called) in &tracers {
            assert_eq!(
                fingerprint(scene, sensor, inline.as_ref(), 3_000),
                fingerprint(&hidden, sensor, called.as_ref(), 3_000),
                "{}",
                inline.name()
            );
        }
    }
    // The shortcuts' conditions: BSDF sampling is told from the rest, the built-in rules
    // are windows and a forwarding one is not, and a wrapper of a Lambertian (a planted
    // defect) is not taken for one.
    use crate::sealed::Only;
    assert!(BsdfSampling.draws_from_the_bsdf(Only) && !UniformProjected.draws_from_the_bsdf(Only));
    assert_eq!(RussianRoulette::default().rule.window(Only), Some(0.1));
    assert_eq!(ThroughputSurvival.window(Only), Some(1.0));
    assert_eq!(
        HiddenRule(std::sync::Arc::new(ThroughputSurvival)).window(Only),
        None
    );
    let planted = crate::components::planted::PlantedBsdf {
        bsdf: crate::scene::bsdf::Lambertian::new(0.5).unwrap(),
        defect: crate::components::planted::BsdfDefect::ForwardAdjoint,
    };
    use crate::scene::bsdf::Bsdf;
    assert!(planted.as_lambertian(Only).is_none());
}
