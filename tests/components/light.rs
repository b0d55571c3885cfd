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
    // 0.45 in front of the centre of a disk of radius 0.5, on its axis: no cone of the
    // bounding sphere there (the rule before `DirectionCone::of_disk`, which fell back to
    // area sampling), the disk's own cone now, exact on the axis (no draw declined); its
    // scaled twin fails at the same settings. (Off the axis the cone's cap is cut by the
    // disk's outline, whose slivers the cap histogram's quadrature can miss.)
    let disk = disk_light();
    let from = disk.center() + 0.45 * disk.normal();
    assert!(disk.bounding_cone(from).is_some());
    let check = || {
        LightCheck::new(&disk, from)
            .samples(200_000)
            .alpha(1e-4)
            .seed(5)
            .pictures(pictures())
    };
    let cone = check().check(&BySolidAngle).unwrap();
    println!("{cone}");
    for kind in [CheckKind::ChiSquare, CheckKind::PdfConsistency] {
        assert_eq!(cone.verdict_of(kind), Verdict::Pass, "{cone}");
    }
    assert_eq!(cone.chi_square[0].declined, 0, "{cone}");
    // The normalisation integrates over the disk's area parameterisation, where a
    // density by solid angle from this close (cos θ_y/d² across the disk) is resolved to
    // ~4e-5 only (∫ = 1.0000414 measured; 1.0000787 from 0.3): the cone is exact on the
    // axis, 1 − cos θ_max = r²/(S (S + d)), so ∫ = Ω_disk/Ω_cone = 1 (`space::sample::
    // cone`'s test checks the formula to 1e-9). By area the integrand is 1/|A|, exact.
    let n = cone.check(CheckKind::Normalisation).unwrap();
    assert!((n.figure.unwrap() - 1.0).abs() < 1e-4, "{cone}");
    let scaled = check().check(&ScaledSolidAngle(0.9)).unwrap();
    assert_failed_with_picture(&scaled, CheckKind::ChiSquare);
}
