//! Light sampling as a renderer author writes it (uniform by area, converted to solid
//! angle) and its planted twin that leaves the pdf in area measure.

use super::*;

/// My light sampler: uniform by area on any shape, its density converted to solid angle
/// at the receiving point, `p_σ = |x − y|² / (|A| |cos θ_y|)` (or, planted, left as `1/|A|`).
#[derive(Debug)]
struct MyAreaSampling {
    converts: bool,
}

impl LightSampling for MyAreaSampling {
    fn sample(&self, shape: &dyn Shape, from: DVec3, u: DVec2) -> Option<(ShapePoint, f64)> {
        let p = shape.sample_area(u);
        let pdf = self.pdf(shape, from, p.point, p.normal);
        (pdf > 0.0 && pdf.is_finite()).then_some((p, pdf))
    }
    fn pdf(&self, shape: &dyn Shape, from: DVec3, point: DVec3, normal: DVec3) -> f64 {
        let d = point - from;
        let d2 = d.length_squared();
        let cos = normal.dot(d).abs() / d2.sqrt();
        if self.converts {
            d2 / (shape.area() * cos)
        } else {
            1.0 / shape.area()
        }
    }
    fn name(&self) -> String {
        if self.converts {
            "my area".into()
        } else {
            "my area, pdf left in area measure".into()
        }
    }
}

fn disk_light() -> Disk {
    Disk::new(DVec3::new(0.2, 0.1, 1.5), DVec3::new(0.1, 0.0, -1.0), 0.5).unwrap()
}

fn light_check(shape: &dyn Shape) -> LightCheck<'_> {
    LightCheck::new(shape, DVec3::new(0.3, -0.2, 0.0))
        .samples(200_000)
        .alpha(1e-4)
        .seed(5)
        .pictures(pictures())
}

#[test]
fn my_light_sampler_passes_and_its_area_pdf_twin_fails() {
    let disk = disk_light();
    let good = light_check(&disk)
        .check(&MyAreaSampling { converts: true })
        .unwrap();
    println!("{good}");
    assert!(good.passed(), "{good}");
    let bad = light_check(&disk)
        .check(&MyAreaSampling { converts: false })
        .unwrap();
    assert_failed_with_picture(&bad, CheckKind::ChiSquare);
    assert_eq!(bad.verdict_of(CheckKind::Normalisation), Verdict::Fail);
}

#[test]
fn sphere_sampling_in_its_cone_passes_and_by_area_is_inconclusive() {
    let sphere = Sphere::new(DVec3::new(0.5, 0.4, 2.0), 0.6, Orientation::Outward).unwrap();
    let cone = light_check(&sphere).check(&BySolidAngle).unwrap();
    println!("{cone}");
    assert!(cone.passed(), "{cone}");
    // By area, half the points are on the far side: directions cannot tell them apart.
    let area = light_check(&sphere)
        .check(&MyAreaSampling { converts: true })
        .unwrap();
    println!("{area}");
    assert_eq!(
        area.verdict_of(CheckKind::ChiSquare),
        Verdict::Inconclusive,
        "{area}"
    );
    assert!(
        area.to_string().contains("hidden by the shape itself"),
        "{area}"
    );
}

/// `BySolidAngle` with its pdf (returned and evaluated) scaled by `k`.
#[derive(Debug)]
struct ScaledSolidAngle(f64);

impl LightSampling for ScaledSolidAngle {
    fn sample(&self, shape: &dyn Shape, from: DVec3, u: DVec2) -> Option<(ShapePoint, f64)> {
        BySolidAngle
            .sample(shape, from, u)
            .map(|(p, pdf)| (p, self.0 * pdf))
    }
    fn pdf(&self, shape: &dyn Shape, from: DVec3, point: DVec3, normal: DVec3) -> f64 {
        self.0 * BySolidAngle.pdf(shape, from, point, normal)
    }
    fn name(&self) -> String {
        format!("solid angle × {}", self.0)
    }
}

#[test]
fn a_disk_by_its_bounding_cone_declines_draws_and_passes_and_its_scaled_twin_fails() {
    // The disk's bounding cone (`DirectionCone::of_disk`; from off its axis): directions
    // that miss the disk give no point, so the pdf is a sub-density; the chi-square counts
    // the declined draws.
    let disk = disk_light();
    let cone = light_check(&disk).check(&BySolidAngle).unwrap();
    println!("{cone}");
    assert!(cone.chi_square[0].declined > 0, "{cone}");
    assert_eq!(
        cone.verdict_of(CheckKind::ChiSquare),
        Verdict::Pass,
        "{cone}"
    );
    assert_eq!(
        cone.verdict_of(CheckKind::Normalisation),
        Verdict::NotApplicable,
        "{cone}"
    );
    assert_eq!(cone.verdict(), Verdict::Pass, "{cone}");
    let scaled = light_check(&disk).check(&ScaledSolidAngle(0.9)).unwrap();
    assert_failed_with_picture(&scaled, CheckKind::ChiSquare);
}

#[test]
fn a_disk_from_inside_its_bounding_sphere_is_sampled_in_its_cone() {
    // Near a disk of radius 0.5 (inside its bounding sphere, which has no cone there: the
    // rule before `DirectionCone::of_disk`, which fell back to area sampling), on its axis
    // and off it (and just outside it). On the axis the cone is exact (no draw declined) and `∫ p_σ dσ = 1` to
    // the quadrature's 1e-6 by the area parameterisation's four triangles (on the tensor
    // grid the concentric map's kinks left 4e-5 at 0.45, 1.9e-3 at 0.05); off it the
    // outline cuts the cap's cells, and slivers the cell quadrature misses are integrated
    // finer rather than counted as samples where the pdf is 0. Siblings at the same
    // settings: the density scaled by 0.9 fails the chi-square, by 1 + 1e-5 the
    // normalisation.
    let disk = disk_light();
    let (c, n) = (disk.center(), disk.normal());
    let t = n.cross(DVec3::Y).normalize();
    let check = |from: DVec3| {
        assert!(disk.bounding_cone(from).is_some());
        LightCheck::new(&disk, from)
            .samples(200_000)
            .alpha(1e-4)
            .seed(5)
            .pictures(pictures())
    };
    // Inside the bounding sphere but for the last two, where the cells' quadrature had
    // left samples in slivers of zero expected count.
    for (h, off) in [
        (0.05, 0.0),
        (0.45, 0.0),
        (0.2, 0.3),
        (0.1, 0.4),
        (0.3, 0.45),
        (0.3, 0.7),
    ] {
        let from = c + h * n + off * t;
        let cone = check(from).check(&BySolidAngle).unwrap();
        println!("{cone}");
        for kind in [CheckKind::ChiSquare, CheckKind::PdfConsistency] {
            assert_eq!(cone.verdict_of(kind), Verdict::Pass, "{cone}");
        }
        let normalisation = cone.verdict_of(CheckKind::Normalisation);
        if off == 0.0 {
            assert_eq!(cone.chi_square[0].declined, 0, "{cone}");
            assert_eq!(normalisation, Verdict::Pass, "{cone}");
        } else {
            assert!(cone.chi_square[0].declined > 0, "{cone}");
            assert_eq!(normalisation, Verdict::NotApplicable, "{cone}");
        }
    }
    let on_axis = c + 0.45 * n;
    let scaled = check(on_axis).check(&ScaledSolidAngle(0.9)).unwrap();
    assert_failed_with_picture(&scaled, CheckKind::ChiSquare);
    let slightly = check(on_axis).check(&ScaledSolidAngle(1.0 + 1e-5)).unwrap();
    assert_eq!(
        slightly.verdict_of(CheckKind::Normalisation),
        Verdict::Fail,
        "{slightly}"
    );
}

#[test]
fn planar_lights_seen_from_near_their_plane_pass_by_solid_angle() {
    // The spherical triangle and rectangle from 0.05 and 0.001 below their plane, over the
    // interior and near a corner or an edge: `cos θ/d²` peaks there (1/d² up to 10⁶),
    // which the normalisation's quadrature follows adaptively (on the fixed grid it had
    // been off by up to 13 %), and the directions span more than a hemisphere about the
    // mean direction, which the cap now allows (it stopped at a hemisphere, and 11–17 %
    // of the samples fell outside it). Siblings: the density × 0.9 fails the chi-square
    // from 0.05 below the parallelogram, × (1 + 1e-5) the normalisation from 0.001 below
    // the triangle's corner.
    let tri = Triangle::new(
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::new(1.0, 0.0, 1.0),
        DVec3::new(0.2, 0.9, 1.0),
    )
    .unwrap();
    let par = Parallelogram::new(
        DVec3::new(-0.5, -0.5, 1.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.3, 1.0, 0.0),
    )
    .unwrap();
    let cases: [(&dyn Shape, [f64; 2]); 4] = [
        (&tri, [0.4, 0.3]),
        (&tri, [0.01, 0.01]),
        (&par, [0.0, 0.0]),
        (&par, [0.49, 0.0]),
    ];
    for (shape, [x, y]) in cases {
        for gap in [0.05, 0.001] {
            let from = DVec3::new(x, y, 1.0 - gap);
            let report = LightCheck::new(shape, from)
                .samples(200_000)
                .seed(5)
                .pictures(pictures())
                .check(&BySolidAngle)
                .unwrap();
            for kind in [CheckKind::ChiSquare, CheckKind::PdfConsistency] {
                assert_eq!(report.verdict_of(kind), Verdict::Pass, "{report}");
            }
            // From 0.001 below the triangle's corner the adaptive rule runs out of panels
            // before its error estimate is below the tolerance (the triangle's √ map
            // squeezes the peak against an edge): inconclusive, saying so, not a pass.
            let expected = if gap == 0.001 && x == 0.01 {
                Verdict::Inconclusive
            } else {
                Verdict::Pass
            };
            assert_eq!(
                report.verdict_of(CheckKind::Normalisation),
                expected,
                "{report}"
            );
        }
    }
    let near = DVec3::new(0.0, 0.0, 0.95);
    let scaled = LightCheck::new(&par, near)
        .samples(200_000)
        .seed(5)
        .pictures(pictures())
        .check(&ScaledSolidAngle(0.9))
        .unwrap();
    assert_failed_with_picture(&scaled, CheckKind::ChiSquare);
    let slightly = LightCheck::new(&tri, DVec3::new(0.01, 0.01, 0.999))
        .samples(200_000)
        .seed(5)
        .check(&ScaledSolidAngle(1.0 + 1e-5))
        .unwrap();
    assert_eq!(
        slightly.verdict_of(CheckKind::Normalisation),
        Verdict::Fail,
        "{slightly}"
    );
}
