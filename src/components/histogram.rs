//! The chi-square test's histogram cell by cell, for pictures: observed counts, expected
//! counts `E = N ∫_cell pdf` and standardised residuals `(O − E)/√E` (Pearson residuals;
//! Agresti, Categorical Data Analysis, 2002, §3.3), which are about N(0, 1) per cell
//! under the null and show where the pdf is wrong.

use super::quadrature::Rule;
use super::Domain;
use crate::stats::Chi2Domain;

/// Observed and expected counts over the cells of a [`Domain`]'s histogram, row-major in
/// `q₁` (cell `(ix, iy)` at `iy · resolution[0] + ix`), as the chi-square test bins them.
#[derive(Clone, Debug, PartialEq)]
pub struct Histogram {
    pub rect: Chi2Domain,
    pub resolution: [usize; 2],
    pub axis_names: [&'static str; 2],
    pub observed: Vec<f64>,
    pub expected: Vec<f64>,
    /// Draws that gave no value: observed, and expected `draws (1 − ∫ pdf)` (clamped at 0).
    pub declined: [f64; 2],
}

impl Histogram {
    /// Bins `coordinates` (the values drawn in `draws` draws) and integrates `pdf_in_q` (a
    /// density in `dq₀ dq₁`) over every cell with a 4-point Gauss–Legendre rule on 2 × 2
    /// panels per axis: `E = draws ∫_cell pdf`.
    pub fn new(
        domain: &Domain,
        coordinates: &[[f64; 2]],
        draws: usize,
        pdf_in_q: impl Fn([f64; 2]) -> f64,
    ) -> Self {
        let rect = domain.histogram();
        let [rx, ry] = domain.resolution();
        let (wx, wy) = (rect.x[1] - rect.x[0], rect.y[1] - rect.y[0]);
        let mut observed = vec![0.0; rx * ry];
        for q in coordinates {
            let inside =
                q[0] >= rect.x[0] && q[0] <= rect.x[1] && q[1] >= rect.y[0] && q[1] <= rect.y[1];
            if inside {
                let ix = (((q[0] - rect.x[0]) / wx * rx as f64) as usize).min(rx - 1);
                let iy = (((q[1] - rect.y[0]) / wy * ry as f64) as usize).min(ry - 1);
                observed[iy * rx + ix] += 1.0;
            }
        }
        let rule = Rule::new(4, 2);
        let n = draws as f64;
        let mut expected = Vec::with_capacity(rx * ry);
        for iy in 0..ry {
            for ix in 0..rx {
                let x = [
                    rect.x[0] + wx * ix as f64 / rx as f64,
                    rect.x[0] + wx * (ix + 1) as f64 / rx as f64,
                ];
                let y = [
                    rect.y[0] + wy * iy as f64 / ry as f64,
                    rect.y[0] + wy * (iy + 1) as f64 / ry as f64,
                ];
                let e = n * rule.integrate_2d(x, y, |q| {
                    let p = pdf_in_q(q);
                    if p.is_finite() {
                        p.max(0.0)
                    } else {
                        0.0
                    }
                });
                expected.push(e);
            }
        }
        let declined = [
            (draws as f64 - coordinates.len() as f64).max(0.0),
            (n - expected.iter().sum::<f64>()).max(0.0),
        ];
        Self {
            rect,
            resolution: [rx, ry],
            axis_names: domain.axis_names(),
            observed,
            expected,
            declined,
        }
    }

    /// `(O − E)/√E` of cell `i`: 0 where both are 0, `+∞` where samples landed on zero
    /// expected count.
    pub fn residual(&self, i: usize) -> f64 {
        let (o, e) = (self.observed[i], self.expected[i]);
        if e > 0.0 {
            (o - e) / e.sqrt()
        } else if o > 0.0 {
            f64::INFINITY
        } else {
            0.0
        }
    }

    /// The cell of the largest `|residual|`: `(ix, iy, residual)`.
    pub fn worst(&self) -> (usize, usize, f64) {
        let rx = self.resolution[0];
        let (i, r) = (0..self.observed.len())
            .map(|i| (i, self.residual(i)))
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .unwrap_or((0, 0.0));
        (i % rx, i / rx, r)
    }
}
