//! Composite Gauss–Legendre quadrature (nodes from the `gauss-quad` crate) on rectangles
//! and on the sphere of directions.

use gauss_quad::legendre::GaussLegendre;
use glam::DVec3;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::PI;

/// A tensor rule: `panels` sub-intervals per axis of an `nodes`-point rule each.
#[derive(Clone, Debug)]
pub(crate) struct Rule {
    /// Nodes on `[−1, 1]` with weights.
    pairs: Vec<(f64, f64)>,
    panels: usize,
}

impl Rule {
    /// `nodes ≥ 1`, `panels ≥ 1`.
    pub(crate) fn new(nodes: usize, panels: usize) -> Self {
        let degree = nodes.max(1).try_into().expect("at least one node");
        Self {
            pairs: GaussLegendre::new(degree).as_node_weight_pairs().to_vec(),
            panels: panels.max(1),
        }
    }

    /// The nodes and weights of the composite rule on `[a, b]`.
    pub(crate) fn on(&self, a: f64, b: f64) -> Vec<(f64, f64)> {
        self.nodes(a, b, self.panels)
    }

    /// The nodes and weights of the rule on `panels` sub-intervals of `[a, b]`.
    fn nodes(&self, a: f64, b: f64, panels: usize) -> Vec<(f64, f64)> {
        let h = (b - a) / panels as f64;
        let mut out = Vec::with_capacity(panels * self.pairs.len());
        for k in 0..panels {
            let mid = a + (k as f64 + 0.5) * h;
            for &(x, w) in &self.pairs {
                out.push((mid + 0.5 * h * x, 0.5 * h * w));
            }
        }
        out
    }

    /// `∫∫ f` over `[x₀, x₁] × [y₀, y₁]`.
    pub(crate) fn integrate_2d(
        &self,
        x: [f64; 2],
        y: [f64; 2],
        f: impl Fn([f64; 2]) -> f64,
    ) -> f64 {
        tensor(&self.on(x[0], x[1]), &self.on(y[0], y[1]), &f)
    }

    /// `∫∫ f` over `[x₀, x₁] × [y₀, y₁]` adaptively, with its error estimate: starting from
    /// the rule's panels, the panel whose four quarters differ most from it is bisected per
    /// axis, until the differences sum to at most `tol` or `MAX_PANELS` panels are refined
    /// (a peaked integrand, `cos θ/d²` over a light seen from near, is followed to its
    /// peak); the estimate is that sum, which may then exceed `tol`.
    pub(crate) fn integrate_2d_adaptive(
        &self,
        x: [f64; 2],
        y: [f64; 2],
        f: impl Fn([f64; 2]) -> f64,
        tol: f64,
    ) -> (f64, f64) {
        const MAX_PANELS: usize = 4096;
        let (hx, hy) = (
            (x[1] - x[0]) / self.panels as f64,
            (y[1] - y[0]) / self.panels as f64,
        );
        let mut heap = BinaryHeap::new();
        let (mut sum, mut error) = (0.0, 0.0);
        for i in 0..self.panels {
            for j in 0..self.panels {
                let px = [x[0] + i as f64 * hx, x[0] + (i + 1) as f64 * hx];
                let py = [y[0] + j as f64 * hy, y[0] + (j + 1) as f64 * hy];
                let p = self.split(&f, px, py, self.panel(&f, px, py));
                sum += p.value;
                error += p.error;
                heap.push(p);
            }
        }
        for _ in 0..MAX_PANELS {
            if error <= tol {
                break;
            }
            let Some(worst) = heap.pop() else { break };
            sum -= worst.value;
            error -= worst.error;
            for (q, part) in worst.quarters() {
                let p = self.split(&f, q.0, q.1, part);
                sum += p.value;
                error += p.error;
                heap.push(p);
            }
        }
        (sum, error)
    }

    /// A panel with the rule on its quarters (`value`) and their difference from the rule
    /// on it (`error`), given the latter.
    fn split(&self, f: &impl Fn([f64; 2]) -> f64, x: [f64; 2], y: [f64; 2], whole: f64) -> Panel {
        let (mx, my) = (0.5 * (x[0] + x[1]), 0.5 * (y[0] + y[1]));
        let rects = [
            ([x[0], mx], [y[0], my]),
            ([mx, x[1]], [y[0], my]),
            ([x[0], mx], [my, y[1]]),
            ([mx, x[1]], [my, y[1]]),
        ];
        let parts = rects.map(|(qx, qy)| self.panel(f, qx, qy));
        let value: f64 = parts.iter().sum();
        Panel {
            error: (value - whole).abs(),
            value,
            rects,
            parts,
        }
    }

    /// The rule's nodes on one rectangle.
    fn panel(&self, f: &impl Fn([f64; 2]) -> f64, x: [f64; 2], y: [f64; 2]) -> f64 {
        tensor(&self.nodes(x[0], x[1], 1), &self.nodes(y[0], y[1], 1), f)
    }

    /// `∫∫ f` over the unit square as the four triangles its diagonals cut, each by Duffy's
    /// map from the centre (`du = s |det| ds dt`; Duffy, SIAM J. Numer. Anal. 19, 1982), on
    /// each of which the disk's concentric map (Shirley & Chiu 1997) is smooth.
    pub(crate) fn integrate_unit_square_by_triangles(
        &self,
        f: impl Fn([f64; 2]) -> f64,
        tol: f64,
    ) -> (f64, f64) {
        const CORNERS: [[f64; 2]; 5] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]];
        let c = [0.5, 0.5];
        CORNERS
            .windows(2)
            .map(|w| {
                let (b, b2) = (w[0], w[1]);
                let e = [b[0] - c[0], b[1] - c[1]];
                let g = [b2[0] - b[0], b2[1] - b[1]];
                let det = (e[0] * g[1] - e[1] * g[0]).abs();
                let g = |q: [f64; 2]| {
                    let (s, t) = (q[0], q[1]);
                    let u = [c[0] + s * (e[0] + t * g[0]), c[1] + s * (e[1] + t * g[1])];
                    s * det * f(u)
                };
                self.integrate_2d_adaptive([0.0, 1.0], [0.0, 1.0], g, 0.25 * tol)
            })
            .fold((0.0, 0.0), |(v, e), (dv, de)| (v + dv, e + de))
    }

    /// `∫_{S²} f dσ` as the sum of the two hemispheres, each in `(cos θ, φ)`.
    pub(crate) fn integrate_sphere(&self, f: impl Fn(DVec3) -> f64) -> f64 {
        let g = |z: f64, phi: f64| {
            let s = (1.0 - z * z).max(0.0).sqrt();
            DVec3::new(s * phi.cos(), s * phi.sin(), z)
        };
        self.integrate_2d([0.0, 1.0], [0.0, 2.0 * PI], |q| {
            let w = g(q[0], q[1]);
            f(w) + f(DVec3::new(w.x, w.y, -w.z))
        })
    }
}

/// `Σᵢ Σⱼ wᵢ wⱼ f(xᵢ, yⱼ)` over the tensor product of two lists of nodes and weights.
fn tensor(xs: &[(f64, f64)], ys: &[(f64, f64)], f: &impl Fn([f64; 2]) -> f64) -> f64 {
    let mut sum = 0.0;
    for &(qx, wx) in xs {
        let mut row = 0.0;
        for &(qy, wy) in ys {
            row += wy * f([qx, qy]);
        }
        sum += wx * row;
    }
    sum
}

type Rect = ([f64; 2], [f64; 2]);

/// A panel of [`Rule::integrate_2d_adaptive`]: its quarters and the rule on each.
struct Panel {
    error: f64,
    value: f64,
    rects: [Rect; 4],
    parts: [f64; 4],
}

impl Panel {
    fn quarters(&self) -> impl Iterator<Item = (Rect, f64)> + '_ {
        self.rects.iter().copied().zip(self.parts)
    }
}

/// Ordered by error, for the heap of panels to refine (the largest first).
impl Ord for Panel {
    fn cmp(&self, other: &Self) -> Ordering {
        self.error.total_cmp(&other.error)
    }
}
impl PartialOrd for Panel {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl PartialEq for Panel {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Panel {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_area_and_a_polynomial_are_exact() {
        let r = Rule::new(8, 2);
        assert!((r.integrate_sphere(|_| 1.0) - 4.0 * PI).abs() < 1e-12);
        // ∫ z² dσ = 4π/3.
        assert!((r.integrate_sphere(|w| w.z * w.z) - 4.0 * PI / 3.0).abs() < 1e-12);
        let sq = r.integrate_2d([0.0, 2.0], [1.0, 3.0], |q| q[0] * q[1]);
        assert!((sq - 8.0).abs() < 1e-12);
        // A wrong answer is told apart: ∫ z² dσ is not 4π.
        assert!((r.integrate_sphere(|w| w.z * w.z) - 4.0 * PI).abs() > 1.0);
    }

    /// The solid angle of a unit square from `h = 0.01` above its centre, `∫ h/ρ³ dA =
    /// 4 asin(¼/(¼ + h²))` (a peak of width `h`): to 1e-9 adaptively, not on the fixed grid.
    #[test]
    fn the_adaptive_rule_follows_a_peak() {
        let r = Rule::new(8, 8);
        let h: f64 = 0.01;
        let f = |q: [f64; 2]| h / (q[0] * q[0] + q[1] * q[1] + h * h).powf(1.5);
        let exact = 4.0 * (0.25 / (0.25 + h * h)).asin();
        let (adaptive, error) = r.integrate_2d_adaptive([-0.5, 0.5], [-0.5, 0.5], f, 1e-10);
        assert!(
            (adaptive - exact).abs() < 1e-9 && error <= 1e-10,
            "{adaptive} vs {exact}"
        );
        let fixed = r.integrate_2d([-0.5, 0.5], [-0.5, 0.5], f);
        assert!((fixed - exact).abs() > 1e-6, "{fixed} vs {exact}");
    }

    /// The triangles tile the square (`∫ 1 = 1`, `∫ u₀ u₁ = 1/4`), and a function with
    /// kinks on the diagonals (`max(|u₀ − ½|, |u₁ − ½|)`, the concentric map's radius,
    /// `∫ = 1/3`) is exact by triangles but not on the tensor grid.
    #[test]
    fn triangles_tile_the_square_and_follow_the_diagonal_kinks() {
        let r = Rule::new(16, 8);
        assert!((r.integrate_unit_square_by_triangles(|_| 1.0, 1e-12).0 - 1.0).abs() < 1e-14);
        let xy = r
            .integrate_unit_square_by_triangles(|u| u[0] * u[1], 1e-12)
            .0;
        assert!((xy - 0.25).abs() < 1e-14);
        let radius = |u: [f64; 2]| (u[0] - 0.5).abs().max((u[1] - 0.5).abs());
        let by_triangles = r.integrate_unit_square_by_triangles(radius, 1e-12).0;
        assert!((by_triangles - 1.0 / 3.0).abs() < 1e-14, "{by_triangles}");
        let on_grid = r.integrate_2d([0.0, 1.0], [0.0, 1.0], radius);
        assert!((on_grid - 1.0 / 3.0).abs() > 1e-8, "{on_grid}");
    }
}
