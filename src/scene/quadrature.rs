//! Deterministic quadrature, pure numerics: Gauss–Legendre rules and the refined
//! composite rule on the unit square that averages a closed form over a sensor
//! ([`crate::sensors::Sensor::closed_form`]), plus (for the tests that check closed
//! forms) composite rules in one and two dimensions and over the hemisphere.
//!
//! The unit-square rule is refined until two levels agree to 1e-10 (relative), so that
//! an expected value carries no error that samples could resolve; a function that is
//! not smooth enough there (a silhouette across a pixel) does not converge and is
//! refused rather than reported as an inexact number.

use glam::DVec2;
use std::cell::Cell;

/// Points per panel and axis of [`integrate_unit_square`].
pub const ORDER: usize = 8;
/// Agreement between two levels of [`integrate_unit_square`], relative to the value.
pub const TOLERANCE: f64 = 1e-10;
/// Panels per axis at the finest level of [`integrate_unit_square`]: 2^MAX_LEVEL.
pub const MAX_LEVEL: u32 = 5;

/// [`integrate_unit_square`] did not settle: the last two levels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NotConverged {
    pub coarse: f64,
    pub fine: f64,
}

/// Nodes and weights `(x, w)` of the `n`-point Gauss–Legendre rule on `[−1, 1]`, nodes
/// from `+1` down: Newton's iteration on `P_n` (three-term recurrence) from the
/// Chebyshev guesses `cos(π(i + 3/4)/(n + 1/2))`, `w = 2/((1 − x²) P_n′(x)²)` (Press et
/// al., *Numerical Recipes*, 3rd ed., §4.6). `n ≥ 1`.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

/// The rule of [`gauss_legendre`] moved to `[0, 1]`: `(x ↦ (1 − x)/2, w ↦ w/2)`.
fn unit_rule(n: usize) -> Vec<(f64, f64)> {
    gauss_legendre(n)
        .into_iter()
        .map(|(x, w)| (0.5 * (1.0 - x), 0.5 * w))
        .collect()
}

/// The tensor rule of `nodes` on each of `panels²` equal squares of `[0, 1]²`.
fn composite(f: &mut impl FnMut(DVec2) -> f64, nodes: &[(f64, f64)], panels: usize) -> f64 {
    let h = 1.0 / panels as f64;
    let mut sum = 0.0;
    for a in 0..panels {
        for b in 0..panels {
            for &(x, wx) in nodes {
                for &(y, wy) in nodes {
                    let u = DVec2::new((a as f64 + x) * h, (b as f64 + y) * h);
                    sum += wx * wy * f(u);
                }
            }
        }
    }
    sum * h * h
}

/// `∫_{[0,1]²} f(u) du` by the composite [`ORDER`]-point Gauss–Legendre rule on
/// `2^l × 2^l` panels, `l = 0, 1, …`, until two levels agree to [`TOLERANCE`]
/// (relative), at most [`MAX_LEVEL`]. A function that takes one value at every node of
/// the first two levels is that constant, exactly (so that a zero-variance estimator of
/// a uniform quantity is compared with the same number, not with it times a rounded
/// sum of weights).
pub fn integrate_unit_square(mut f: impl FnMut(DVec2) -> f64) -> Result<f64, NotConverged> {
    let nodes = unit_rule(ORDER);
    let seen: Cell<Option<f64>> = Cell::new(None);
    let constant = Cell::new(true);
    let mut f = |u: DVec2| {
        let v = f(u);
        match seen.get() {
            None => seen.set(Some(v)),
            Some(s) if s.to_bits() != v.to_bits() => constant.set(false),
            Some(_) => {}
        }
        v
    };
    let mut coarse = composite(&mut f, &nodes, 1);
    let first = composite(&mut f, &nodes, 2);
    if constant.get() {
        return Ok(seen.get().unwrap_or(0.0));
    }
    if (first - coarse).abs() <= TOLERANCE * first.abs() {
        return Ok(first);
    }
    coarse = first;
    for level in 2..=MAX_LEVEL {
        let fine = composite(&mut f, &nodes, 1 << level);
        if (fine - coarse).abs() <= TOLERANCE * fine.abs() {
            return Ok(fine);
        }
        if level == MAX_LEVEL {
            return Err(NotConverged { coarse, fine });
        }
        coarse = fine;
    }
    unreachable!("the loop returns at MAX_LEVEL")
}

/// `∫ₐᵇ f` by `pieces` sub-intervals of an `n`-point rule each.
#[cfg(test)]
pub(crate) fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize, pieces: usize) -> f64 {
    let rule = gauss_legendre(n);
    let h = (b - a) / pieces as f64;
    let mut sum = 0.0;
    for j in 0..pieces {
        let mid = a + (j as f64 + 0.5) * h;
        for &(x, w) in &rule {
            sum += w * f(mid + 0.5 * h * x);
        }
    }
    0.5 * h * sum
}

/// `∫∫ f(u, v)` over `[a₀, b₀] × [a₁, b₁]` by a tensor product of composite rules.
#[cfg(test)]
pub(crate) fn integrate_2d(
    f: impl Fn(f64, f64) -> f64,
    (a0, b0): (f64, f64),
    (a1, b1): (f64, f64),
    n: usize,
    pieces: usize,
) -> f64 {
    integrate(
        |u| integrate(|v| f(u, v), a1, b1, n, pieces),
        a0,
        b0,
        n,
        pieces,
    )
}

/// `∫_{H²} f(ω) dσ(ω)` over the upper hemisphere, in `(cos θ, φ)` (where `dσ = d cos θ dφ`).
#[cfg(test)]
pub(crate) fn integrate_hemisphere(f: impl Fn(glam::DVec3) -> f64, n: usize, pieces: usize) -> f64 {
    integrate_2d(
        |z, phi| {
            let s = (1.0 - z * z).max(0.0).sqrt();
            f(glam::DVec3::new(s * phi.cos(), s * phi.sin(), z))
        },
        (0.0, 1.0),
        (0.0, 2.0 * std::f64::consts::PI),
        n,
        pieces,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use gauss_quad::legendre::GaussLegendre;
    use std::f64::consts::PI;

    #[test]
    fn rule_is_exact_for_polynomials_of_degree_2n_minus_1() {
        for n in 1..=12 {
            let rule = gauss_legendre(n);
            for k in 0..2 * n {
                let q: f64 = rule.iter().map(|&(x, w)| w * x.powi(k as i32)).sum();
                let exact = if k % 2 == 1 {
                    0.0
                } else {
                    2.0 / (k as f64 + 1.0)
                };
                assert!(
                    (q - exact).abs() < 1e-13,
                    "n = {n}, k = {k}: {q} vs {exact}"
                );
            }
        }
    }

    /// The nodes and weights against an independent implementation (the `gauss-quad`
    /// crate, Golub–Welsch), for every order up to 64.
    #[test]
    fn rule_matches_an_independent_implementation() {
        for n in 1..=64 {
            let mut ours = gauss_legendre(n);
            let mut theirs = GaussLegendre::new(n.try_into().unwrap())
                .as_node_weight_pairs()
                .to_vec();
            ours.sort_by(|a, b| a.0.total_cmp(&b.0));
            theirs.sort_by(|a, b| a.0.total_cmp(&b.0));
            for (a, b) in ours.iter().zip(&theirs) {
                assert!(
                    (a.0 - b.0).abs() < 1e-14,
                    "n = {n}: node {} vs {}",
                    a.0,
                    b.0
                );
                assert!(
                    (a.1 - b.1).abs() < 1e-14,
                    "n = {n}: weight {} vs {}",
                    a.1,
                    b.1
                );
            }
        }
    }

    #[test]
    fn hemisphere_cosine_integrates_to_pi() {
        let q = integrate_hemisphere(|w| w.z, 8, 2);
        assert!((q - PI).abs() < 1e-13);
    }

    #[test]
    fn unit_square_integrates_smooth_functions_and_constants_exactly() {
        let total: f64 = unit_rule(ORDER).iter().map(|n| n.1).sum();
        assert!((total - 1.0).abs() < 1e-14);
        let v = integrate_unit_square(|u| (u.x * 3.0).exp() * (1.0 + u.y * u.y)).unwrap();
        let exact = (3f64.exp() - 1.0) / 3.0 * (4.0 / 3.0);
        assert!((v - exact).abs() < 1e-12 * exact, "{v} vs {exact}");
        assert_eq!(integrate_unit_square(|_| 0.0), Ok(0.0));
        assert_eq!(integrate_unit_square(|_| 0.1), Ok(0.1));
    }

    /// A step across the square (a silhouette across a pixel) is refused, with the two
    /// levels that disagreed.
    #[test]
    fn unit_square_refuses_a_step() {
        let step = integrate_unit_square(|u| if u.x + 0.3 * u.y > 0.61 { 1.0 } else { 0.0 });
        let Err(NotConverged { coarse, fine }) = step else {
            panic!("a step converged: {step:?}");
        };
        assert!((coarse - fine).abs() > TOLERANCE * fine.abs());
    }
}
