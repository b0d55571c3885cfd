//! The samplers of the solid angle a rectangle (Ureña, Fajardo & King 2013), a triangle
//! (Arvo 1995) and a parallelogram (two triangles) subtend, three ways, on the points
//! they draw ([`SubtendedPoints`], density `p_A = |cos θ_y|/(Ω d²)` over the shape's own
//! parameterisation, whose cells have the shape's edges on cell edges): chi-square,
//! `∫ p_A dA = 1`, and the returned pdf against `pdf()`. Then the shapes' `BySolidAngle`
//! through [`LightCheck`] (normalisation over the shape's area, pdf consistency). Each
//! check has a planted sibling with a plausible wrong pdf that the same check, at the same
//! settings, rejects.
//!
//! False-positive rates: α = 1e-4 per chi-square test, fixed seeds (reproducible bit for
//! bit); normalisation and consistency are deterministic with stated tolerances.

mod warp_check;

use furnace::components::planted::{AreaDensityInstead, PdfFactor};
use furnace::components::{
    CheckKind, ComponentReport, Domain, LightCheck, LightSampling, SamplerCheck, Verdict,
};
use furnace::estimators::BySolidAngle;
use furnace::scene::shape::{Parallelogram, Shape, ShapePoint, Triangle};
use furnace::space::sample::{
    Sampled, SphericalParallelogram, SphericalRectangle, SphericalTriangle, SubtendedPoints,
    UniformParallelogram, UniformTriangle, Warp,
};
use furnace::space::Measure;
use glam::{DVec2, DVec3};
use warp_check::{on_failure, verdict, CHI2_SAMPLES};

const FROM: DVec3 = DVec3::new(0.3, -0.2, 0.1);

fn rectangle() -> Parallelogram {
    let e1 = DVec3::new(2.0, 0.5, 0.0);
    let e2 = DVec3::new(-0.5, 2.0, 1.5);
    assert!(e1.dot(e2).abs() < 1e-15);
    Parallelogram::new(DVec3::new(-0.6, 0.4, 1.3), e1, 0.6 * e2).unwrap()
}

fn skewed() -> Parallelogram {
    Parallelogram::new(
        DVec3::new(-0.5, 0.2, 1.0),
        DVec3::new(2.0, 0.1, -0.3),
        DVec3::new(0.7, 1.2, 0.4),
    )
    .unwrap()
}

fn triangle() -> Triangle {
    Triangle::new(
        DVec3::new(0.2, 0.1, 1.3),
        DVec3::new(1.7, 0.4, 0.8),
        DVec3::new(0.5, 1.9, 1.6),
    )
    .unwrap()
}

/// A wall of the unit box seen from a point of the next wall 0.05 from their shared edge:
/// where sampling by area has infinite variance (the second moment grows as `1/s²`). (At
/// 1e-3 the density on the wall peaks more sharply than the cells' quadrature resolves;
/// the solid angle there is checked against its closed form instead.)
fn box_wall() -> (Parallelogram, DVec3) {
    let wall = Parallelogram::new(DVec3::ZERO, DVec3::Y, DVec3::Z).unwrap();
    (wall, DVec3::new(0.05, 0.4, 0.0))
}

/// The solid angle of an `a × b` rectangle seen from height `h` above a corner:
/// `atan(ab / (h √(h² + a² + b²)))` (the corner-rectangle form of Van Oosterom &
/// Strackee's formula).
fn corner_solid_angle(a: f64, b: f64, h: f64) -> f64 {
    (a * b / (h * (h * h + a * a + b * b).sqrt())).atan()
}

/// The wall seen from `s` off the shared edge, above `(y, z) = (0.4, 0)`: the two
/// corner rectangles `0.4 × 1` and `0.6 × 1`, down to `s = 1e-12`.
#[test]
fn the_solid_angle_of_a_wall_from_next_to_its_edge_has_its_closed_form() {
    let wall = Parallelogram::new(DVec3::ZERO, DVec3::Y, DVec3::Z).unwrap();
    for s in [0.5, 0.05, 1e-3, 1e-6, 1e-9, 1e-12] {
        let from = DVec3::new(s, 0.4, 0.0);
        let got = SphericalRectangle::new(from, wall.corner(), DVec3::Y, DVec3::Z)
            .expect("a point off the plane")
            .solid_angle();
        let want = corner_solid_angle(0.4, 1.0, s) + corner_solid_angle(0.6, 1.0, s);
        println!(
            "s = {s:e}: S = {got}, closed form {want}, relative difference {:.1e}",
            (got - want).abs() / want
        );
        assert!(
            (got - want).abs() <= 1e-12 * want,
            "s = {s}: {got} vs {want}"
        );
    }
}

fn points(shape: &dyn Shape, normal: DVec3, from: DVec3) -> SubtendedPoints {
    SubtendedPoints {
        sampler: shape
            .solid_angle_sampler(from)
            .expect("the shape offers solid-angle sampling from here"),
        origin: from,
        normal,
    }
}

fn domain_of(p: &Parallelogram) -> Domain {
    let (edge_u, edge_v) = p.edges();
    Domain::parallelogram(&UniformParallelogram {
        corner: p.corner(),
        edge_u,
        edge_v,
    })
}

fn domain_of_triangle(t: &Triangle) -> Domain {
    let [p0, p1, p2] = t.vertices();
    Domain::triangle(&UniformTriangle { p0, p1, p2 })
}

struct Case {
    name: &'static str,
    warp: Box<dyn Warp<Value = DVec3>>,
    domain: Domain,
}

fn cases() -> Vec<Case> {
    let (r, s, t) = (rectangle(), skewed(), triangle());
    let (wall, near_edge) = box_wall();
    vec![
        Case {
            name: "spherical rectangle",
            warp: Box::new(points(&r, r.normal(), FROM)),
            domain: domain_of(&r),
        },
        Case {
            name: "spherical rectangle from 1e-3 off the next wall's edge",
            warp: Box::new(points(&wall, wall.normal(), near_edge)),
            domain: domain_of(&wall),
        },
        Case {
            name: "spherical parallelogram (two triangles)",
            warp: Box::new(points(&s, s.normal(), FROM)),
            domain: domain_of(&s),
        },
        Case {
            name: "spherical triangle",
            warp: Box::new(points(&t, t.normal(), FROM)),
            domain: domain_of_triangle(&t),
        },
    ]
}

fn check(case: &Case, kinds: &[CheckKind], test: &str) -> ComponentReport {
    SamplerCheck::new(case.name, case.domain)
        .samples(CHI2_SAMPLES)
        .alpha(1e-4)
        .seed(0xC0FFEE)
        .consistency_draws(10_000)
        .only(kinds)
        .pictures(on_failure(test))
        .check(case.warp.as_ref())
        .unwrap_or_else(|e| panic!("{}: the check could not run: {e}", case.name))
}

#[test]
fn every_spherical_sampler_fits_integrates_to_one_and_returns_its_pdf() {
    for case in cases() {
        let report = check(
            &case,
            &[
                CheckKind::ChiSquare,
                CheckKind::Normalisation,
                CheckKind::PdfConsistency,
            ],
            "spherical-fit",
        );
        println!("{report}");
        assert!(report.passed(), "{report}");
        assert_eq!(report.chi_square[0].declined, 0, "{report}");
        let c = report.check(CheckKind::PdfConsistency).unwrap();
        assert!(c.figure.unwrap() < 1e-9, "{report}");
    }
}

/// The solid angle of a rectangle of area `A` taken as `A |cos θ| / d²` at its centre (the
/// small-rectangle approximation): off by a factor that grows with the rectangle.
fn planar_solid_angle(shape: &Parallelogram, from: DVec3) -> f64 {
    let v = shape.vertices();
    let centre = 0.25 * (v[0] + v[1] + v[2] + v[3]);
    let d = centre - from;
    shape.area() * shape.normal().dot(d).abs() / d.length().powi(3)
}

/// Two halves of a parallelogram chosen with probability ½ each (not in proportion to
/// their solid angles) while the pdf claims uniform over the whole.
struct EvenHalves(Parallelogram);

impl Warp for EvenHalves {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::Area
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        let v = self.0.vertices();
        let (a, b, w) = if u.x < 0.5 {
            (v[1], v[2], 2.0 * u.x)
        } else {
            (v[2], v[3], 2.0 * u.x - 1.0)
        };
        let half = SphericalTriangle::new(FROM, v[0], a, b)?;
        let p = half.sample_point(DVec2::new(w, u.y))?.value;
        Some(Sampled {
            value: p,
            pdf: self.pdf(&p),
        })
    }
    fn pdf(&self, y: &DVec3) -> f64 {
        points(&self.0, self.0.normal(), FROM).pdf(y)
    }
}

fn wrong_cases() -> Vec<Case> {
    let (r, t) = (rectangle(), triangle());
    let (wall, near_edge) = box_wall();
    let planar = |shape: &Parallelogram, from: DVec3| -> Box<dyn Warp<Value = DVec3>> {
        let p = points(shape, shape.normal(), from);
        Box::new(PdfFactor {
            warp: p,
            factor: p.sampler.solid_angle() / planar_solid_angle(shape, from),
        })
    };
    let area = t.area();
    vec![
        Case {
            name: "spherical rectangle with Ω ≈ A cos θ / d²",
            warp: planar(&r, FROM),
            domain: domain_of(&r),
        },
        Case {
            name: "spherical rectangle near the edge with Ω ≈ A cos θ / d²",
            warp: planar(&wall, near_edge),
            domain: domain_of(&wall),
        },
        Case {
            name: "spherical triangle with the area density 1/A",
            warp: Box::new(AreaDensityInstead {
                warp: points(&t, t.normal(), FROM),
                area,
            }),
            domain: domain_of_triangle(&t),
        },
        Case {
            name: "spherical parallelogram choosing its halves 50:50",
            warp: Box::new(EvenHalves(skewed())),
            domain: domain_of(&skewed()),
        },
    ]
}

#[test]
fn chi_square_rejects_every_wrong_spherical_pdf() {
    for case in wrong_cases() {
        let report = check(&case, &[CheckKind::ChiSquare], "spherical-wrong-pdf");
        println!("{report}");
        assert_eq!(
            verdict(&report, CheckKind::ChiSquare),
            Verdict::Fail,
            "{}: the wrong pdf was accepted: {report}",
            case.name
        );
        assert_eq!(report.pictures.len(), 1, "{}: no picture", case.name);
    }
}

#[test]
fn normalisation_rejects_the_planar_solid_angle() {
    for case in wrong_cases().into_iter().take(2) {
        let report = check(&case, &[CheckKind::Normalisation], "spherical-wrong-norm");
        println!("{report}");
        assert_eq!(
            verdict(&report, CheckKind::Normalisation),
            Verdict::Fail,
            "{report}"
        );
    }
}

/// A sampler returning its solid-angle density `1/Ω` for points whose `pdf()` is in area.
struct ReturnsSolidAngle(SubtendedPoints);

impl Warp for ReturnsSolidAngle {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::Area
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        self.0.sampler.sample_point(u)
    }
    fn pdf(&self, y: &DVec3) -> f64 {
        self.0.pdf(y)
    }
}

#[test]
fn pdf_consistency_rejects_the_solid_angle_density_returned_for_points() {
    let r = rectangle();
    let case = Case {
        name: "spherical rectangle returning 1/Ω for its points",
        warp: Box::new(ReturnsSolidAngle(points(&r, r.normal(), FROM))),
        domain: domain_of(&r),
    };
    let report = check(&case, &[CheckKind::PdfConsistency], "spherical-consistency");
    assert_eq!(
        verdict(&report, CheckKind::PdfConsistency),
        Verdict::Fail,
        "{report}"
    );
}

/// `BySolidAngle` on the shapes through [`LightCheck`]: `∫ p_σ dσ = 1` over the shape's
/// area parameterisation (to 1e-6) and the returned pdf against `pdf()`. (Its chi-square
/// bins directions on a cap, which a polygon's edges cut; the points' chi-square above is
/// the one that tests the distribution.)
#[test]
fn solid_angle_light_sampling_normalises_and_returns_its_pdf() {
    let (r, s, t) = (rectangle(), skewed(), triangle());
    let (wall, near_edge) = box_wall();
    let shapes: [(&dyn Shape, DVec3); 4] = [(&r, FROM), (&s, FROM), (&t, FROM), (&wall, near_edge)];
    for (shape, from) in shapes {
        let report = LightCheck::new(shape, from)
            .samples(CHI2_SAMPLES)
            .alpha(1e-4)
            .seed(5)
            .check(&BySolidAngle)
            .unwrap();
        println!("{report}");
        for kind in [CheckKind::Normalisation, CheckKind::PdfConsistency] {
            assert_eq!(report.verdict_of(kind), Verdict::Pass, "{report}");
        }
        let n = report.check(CheckKind::Normalisation).unwrap();
        assert!((n.figure.unwrap() - 1.0).abs() < 1e-6, "{report}");
        let wrong = LightCheck::new(shape, from)
            .samples(CHI2_SAMPLES)
            .alpha(1e-4)
            .seed(5)
            .check(&PlanarSolidAngle)
            .unwrap();
        assert_eq!(
            wrong.verdict_of(CheckKind::Normalisation),
            Verdict::Fail,
            "{wrong}"
        );
    }
}

/// `BySolidAngle` with its solid angle scaled by 0.9 (a planted constant error).
struct PlanarSolidAngle;

impl LightSampling for PlanarSolidAngle {
    fn sample(&self, shape: &dyn Shape, from: DVec3, u: DVec2) -> Option<(ShapePoint, f64)> {
        let (p, pdf) = BySolidAngle.sample(shape, from, u)?;
        Some((p, pdf / 0.9))
    }
    fn pdf(&self, shape: &dyn Shape, from: DVec3, point: DVec3, normal: DVec3) -> f64 {
        BySolidAngle.pdf(shape, from, point, normal) / 0.9
    }
    fn name(&self) -> String {
        "solid angle × 0.9".into()
    }
}

/// Where the samplers decline (and area sampling takes over): the plane itself, a
/// triangle too small for Arvo's map, a skewed parallelogram for Ureña's.
#[test]
fn no_solid_angle_sampler_from_the_plane_or_for_a_tiny_triangle() {
    let (wall, _) = box_wall();
    assert!(wall
        .solid_angle_sampler(DVec3::new(0.0, 0.3, 0.4))
        .is_none());
    let tiny = Triangle::new(DVec3::ZERO, 1e-3 * DVec3::X, 1e-3 * DVec3::Y).unwrap();
    assert!(tiny
        .solid_angle_sampler(DVec3::new(0.0, 0.0, 1.0))
        .is_none());
    let (c, e1, e2) = (DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0));
    assert!(SphericalRectangle::new(DVec3::Z, c, e1, e2).is_none());
    assert!(SphericalParallelogram::new(DVec3::Z, c, e1, e2).is_some());
    // A unit square 100 away (1e-4 sr) is sampled by its solid angle, 3000 away (1.1e-7
    // sr, where the inner angles lose ~1e-8 of it) by area.
    for (distance, offered) in [(100.0, true), (3000.0, false)] {
        let from = DVec3::new(0.2, 0.1, -distance);
        assert_eq!(
            SphericalRectangle::new(from, c, e1, DVec3::Y).is_some(),
            offered
        );
    }
}

/// The two triangles of a `0.4 × 1` rectangle split along its diagonal, seen from `h`
/// above the corner they share, sum to the corner-rectangle closed form, from `h = 0.5`
/// down to 1e-12 (the triple product of unit vectors would lose it near the plane).
#[test]
fn two_triangles_sum_to_the_rectangle_seen_from_above_their_corner() {
    let (a, b) = (0.4, 1.0);
    let (p0, p1, p2, p3) = (
        DVec3::ZERO,
        DVec3::new(a, 0.0, 0.0),
        DVec3::new(a, b, 0.0),
        DVec3::new(0.0, b, 0.0),
    );
    for h in [0.5, 1e-3, 1e-6, 1e-9, 1e-12] {
        let from = DVec3::new(0.0, 0.0, h);
        let got = SphericalTriangle::new(from, p0, p1, p2)
            .unwrap()
            .solid_angle()
            + SphericalTriangle::new(from, p0, p2, p3)
                .unwrap()
                .solid_angle();
        let want = corner_solid_angle(a, b, h);
        assert!(
            (got - want).abs() <= 1e-13 * want,
            "h = {h}: {got} vs {want}"
        );
    }
}
