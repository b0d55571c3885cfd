//! Closed forms for the gate matrix that need a quadrature: mean irradiance over a
//! meter's region and mean radiance over a pixel's patch, for the "plane under a light"
//! scenes whose point closed forms are smooth over the region. Composite Gauss–Legendre
//! (`gauss-quad`), 24 nodes × 16 panels per axis: the integrands are analytic on each
//! region (no shadow or footprint edge crosses one), so the rule is exact to rounding
//! (checked by `quadrature_converges` below: halving the panels changes nothing above
//! 1e-12 relative, against the 1e-2 bias the gates are planned for).

use gauss_quad::legendre::GaussLegendre;
use glam::DVec2;

const NODES: usize = 24;
const PANELS: usize = 16;

fn composite(f: &dyn Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let rule = GaussLegendre::new(NODES.try_into().unwrap());
    let h = (b - a) / panels as f64;
    (0..panels)
        .map(|k| rule.integrate(a + k as f64 * h, a + (k + 1) as f64 * h, f))
        .sum()
}

/// `(1/|A|) ∫_A f dA` over the disk of `radius` about the origin, for `f` of the
/// distance `s` from the centre only: `(2/r²) ∫₀ʳ f(s) s ds`.
pub fn radial_mean(f: impl Fn(f64) -> f64, radius: f64) -> f64 {
    radial_mean_with(&f, radius, PANELS)
}

fn radial_mean_with(f: &dyn Fn(f64) -> f64, radius: f64, panels: usize) -> f64 {
    2.0 / (radius * radius) * composite(&|s| f(s) * s, 0.0, radius, panels)
}

/// `(1/|A|) ∫_A f dA` over the axis-aligned rectangle `[lo, hi]`.
pub fn rectangle_mean(f: impl Fn(DVec2) -> f64, lo: DVec2, hi: DVec2) -> f64 {
    rectangle_mean_with(&f, lo, hi, PANELS)
}

fn rectangle_mean_with(f: &dyn Fn(DVec2) -> f64, lo: DVec2, hi: DVec2, panels: usize) -> f64 {
    let area = (hi.x - lo.x) * (hi.y - lo.y);
    composite(
        &|x| composite(&|y| f(DVec2::new(x, y)), lo.y, hi.y, panels),
        lo.x,
        hi.x,
        panels,
    ) / area
}

#[test]
fn quadrature_converges() {
    use furnace::scene::named::disk_configuration_factor;
    let f = |s: f64| disk_configuration_factor(1.0, 1.0, s);
    let (a, b) = (radial_mean_with(&f, 1.0, 16), radial_mean_with(&f, 1.0, 8));
    assert!((a - b).abs() <= 1e-12 * a, "{a} vs {b}");
    let g = |p: DVec2| disk_configuration_factor(1.0, 1.0, p.length());
    let (lo, hi) = (DVec2::new(-2.0, 0.0), DVec2::new(0.0, 2.0));
    let (a, b) = (
        rectangle_mean_with(&g, lo, hi, 16),
        rectangle_mean_with(&g, lo, hi, 8),
    );
    assert!((a - b).abs() <= 1e-12 * a, "{a} vs {b}");
    // ∫ over the unit disk of 1/(1 + s²)^{3/2}: 2 (1 − 1/√2).
    let p = radial_mean(|s| (1.0 + s * s).powf(-1.5), 1.0);
    assert!((p - 2.0 * (1.0 - 0.5f64.sqrt())).abs() < 1e-14, "{p}");
}
