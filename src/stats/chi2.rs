//! Chi-square goodness-of-fit test of a 2-D sampler against its claimed density, in the
//! spirit of Mitsuba 3's `chi2.py` (Jakob et al.): histogram the samples, integrate the pdf
//! over each cell, pool sparse cells, and compare `X² = Σ (O − E)²/E` with the chi-square
//! distribution (Pearson 1900; Cochran 1952 on pooling cells with small `E`).

use super::dist::chi2_sf;
use super::error::sig;
use serde::Serialize;
use std::fmt;
use thiserror::Error;

/// The rectangle `[x₀, x₁] × [y₀, y₁]` of the sampler's 2-D parameterisation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Chi2Domain {
    /// `[x₀, x₁]`.
    pub x: [f64; 2],
    /// `[y₀, y₁]`.
    pub y: [f64; 2],
}

/// Settings of [`chi2_test`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Chi2Config {
    /// Histogram cells along x and y; each must be odd (so no cell edge sits on the centre
    /// line, where samplers often have seams) and > 0.
    pub resolution: [usize; 2],
    /// Sub-cells per axis per cell for the quadrature of the pdf (each sub-cell gets a
    /// 2×2-point Gauss–Legendre rule, exact for bicubic pdfs).
    pub sub_cells: usize,
    /// Cells with a smaller expected count are pooled until the pool reaches it.
    pub min_expected: f64,
    /// Significance level.
    pub alpha: f64,
}

impl Default for Chi2Config {
    fn default() -> Self {
        Self {
            resolution: [21, 41],
            sub_cells: 8,
            min_expected: 5.0,
            alpha: 1e-4,
        }
    }
}

/// One histogram cell: indices, extent, observed and expected counts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Chi2Cell {
    /// Column (x) index.
    pub ix: usize,
    /// Row (y) index.
    pub iy: usize,
    /// `[x₀, x₁]` of the cell.
    pub x: [f64; 2],
    /// `[y₀, y₁]` of the cell.
    pub y: [f64; 2],
    /// Samples that landed in it.
    pub observed: f64,
    /// `N ∫_cell pdf`.
    pub expected: f64,
}

/// Bad configuration, domain, samples or pdf.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Chi2Error {
    /// A resolution that is zero or even.
    #[error("resolution {0:?} must be odd and > 0 on both axes")]
    Resolution([usize; 2]),
    /// `sub_cells` is zero.
    #[error("sub_cells must be > 0")]
    SubCells,
    /// `min_expected` not finite and > 0.
    #[error("min_expected {0} must be finite and > 0")]
    MinExpected(f64),
    /// `alpha` not in (0, 1).
    #[error("alpha {0} must be in (0, 1)")]
    Alpha(f64),
    /// An empty or non-finite domain.
    #[error("domain {0:?} must be finite with x₀ < x₁ and y₀ < y₁")]
    Domain(Chi2Domain),
    /// No samples.
    #[error("no samples")]
    NoSamples,
    /// The pdf returned a negative or non-finite value.
    #[error("pdf({x}, {y}) = {value}: must be finite and ≥ 0")]
    Pdf {
        /// x of the evaluation.
        x: f64,
        /// y of the evaluation.
        y: f64,
        /// The offending value.
        value: f64,
    },
    /// More pooled bins than `dist::chi2_sf` supports degrees of freedom for.
    #[error("{0} degrees of freedom: beyond the supported range of the chi-square tail (use a coarser histogram)")]
    TooManyBins(usize),
    /// Fewer than two pooled bins: no degrees of freedom left.
    #[error("only {0} bin(s) after pooling: need more samples or a finer histogram")]
    TooFewBins(usize),
}

/// Outcome of [`chi2_test`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Chi2Report {
    /// Pearson's `X²` over the pooled bins.
    pub statistic: f64,
    /// Degrees of freedom: pooled bins − 1.
    pub dof: usize,
    /// `P(χ²_dof ≥ X²)`.
    pub p_value: f64,
    /// Significance level used.
    pub alpha: f64,
    /// `p ≥ α`, no sample outside the domain and none in a zero-pdf cell.
    pub passed: bool,
    /// Up to 5 cells with the largest `(O − E)²/E`, worst first.
    pub worst_cells: Vec<Chi2Cell>,
    /// The first cell of zero expected count that received samples (immediate failure).
    pub zero_expected_hit: Option<Chi2Cell>,
    /// Samples outside the domain or non-finite (each is a failure).
    pub outside_domain: usize,
    /// Total number of samples given.
    pub samples: usize,
    /// `∫ pdf` over the domain by the cells' quadrature, finer in the cells refined for a
    /// sliver of support (should be 1 if the sampler never leaves the domain).
    pub pdf_integral: f64,
    /// Histogram resolution used.
    pub resolution: [usize; 2],
}

/// 2-point Gauss–Legendre nodes on [0, 1]: ½ ∓ 1/(2√3), weights ½ each (A&S 25.4.29).
const GL2: [f64; 2] = [0.5 - 0.288_675_134_594_812_9, 0.5 + 0.288_675_134_594_812_9];

fn validate(config: &Chi2Config, domain: &Chi2Domain) -> Result<(), Chi2Error> {
    let [rx, ry] = config.resolution;
    if rx == 0 || ry == 0 || rx % 2 == 0 || ry % 2 == 0 {
        return Err(Chi2Error::Resolution(config.resolution));
    }
    if config.sub_cells == 0 {
        return Err(Chi2Error::SubCells);
    }
    if !(config.min_expected > 0.0 && config.min_expected.is_finite()) {
        return Err(Chi2Error::MinExpected(config.min_expected));
    }
    if !(config.alpha > 0.0 && config.alpha < 1.0) {
        return Err(Chi2Error::Alpha(config.alpha));
    }
    let ok = |r: [f64; 2]| r[0].is_finite() && r[1].is_finite() && r[0] < r[1];
    if !ok(domain.x) || !ok(domain.y) {
        return Err(Chi2Error::Domain(*domain));
    }
    Ok(())
}

/// Integral of `pdf` over `[x₀,x₁]×[y₀,y₁]` by composite 2×2 Gauss–Legendre on `s × s`
/// sub-cells.
fn integrate(
    pdf: &impl Fn([f64; 2]) -> f64,
    x: [f64; 2],
    y: [f64; 2],
    s: usize,
) -> Result<f64, Chi2Error> {
    integrate_cut(pdf, x, y, [s, s]).map(|(integral, _)| integral)
}

/// [`integrate`] on `s[0] × s[1]` sub-cells, and whether the cell is cut by the support's
/// boundary (the pdf is 0 at some of its nodes and positive at others).
fn integrate_cut(
    pdf: &impl Fn([f64; 2]) -> f64,
    x: [f64; 2],
    y: [f64; 2],
    s: [usize; 2],
) -> Result<(f64, bool), Chi2Error> {
    let (hx, hy) = ((x[1] - x[0]) / s[0] as f64, (y[1] - y[0]) / s[1] as f64);
    let (mut sum, mut zeros) = (0.0, 0usize);
    for i in 0..s[0] {
        for j in 0..s[1] {
            for gx in GL2 {
                for gy in GL2 {
                    let p = [x[0] + (i as f64 + gx) * hx, y[0] + (j as f64 + gy) * hy];
                    let v = pdf(p);
                    if !(v >= 0.0 && v.is_finite()) {
                        return Err(Chi2Error::Pdf {
                            x: p[0],
                            y: p[1],
                            value: v,
                        });
                    }
                    sum += v;
                    zeros += usize::from(v == 0.0);
                }
            }
        }
    }
    Ok((sum * 0.25 * hx * hy, zeros > 0 && zeros < 4 * s[0] * s[1]))
}

/// Pearson chi-square test that `samples` are distributed with density `pdf` (w.r.t.
/// dx dy) over `domain`. See the module docs for the method.
pub fn chi2_test(
    config: &Chi2Config,
    domain: &Chi2Domain,
    samples: &[[f64; 2]],
    pdf: impl Fn([f64; 2]) -> f64,
) -> Result<Chi2Report, Chi2Error> {
    validate(config, domain)?;
    if samples.is_empty() {
        return Err(Chi2Error::NoSamples);
    }
    let [rx, ry] = config.resolution;
    let (wx, wy) = (domain.x[1] - domain.x[0], domain.y[1] - domain.y[0]);
    let mut observed = vec![0.0f64; rx * ry];
    let mut outside_domain = 0;
    // Also false for NaN, for which every comparison is false.
    let in_domain = |s: &[f64; 2]| {
        s[0] >= domain.x[0] && s[0] <= domain.x[1] && s[1] >= domain.y[0] && s[1] <= domain.y[1]
    };
    let cell_of = |s: &[f64; 2]| {
        let ix = (((s[0] - domain.x[0]) / wx * rx as f64) as usize).min(rx - 1);
        let iy = (((s[1] - domain.y[0]) / wy * ry as f64) as usize).min(ry - 1);
        iy * rx + ix
    };
    for s in samples {
        if !in_domain(s) {
            outside_domain += 1;
            continue;
        }
        observed[cell_of(s)] += 1.0;
    }
    let n = samples.len() as f64;
    let mut cells = Vec::with_capacity(rx * ry);
    let mut pdf_integral = 0.0;
    for iy in 0..ry {
        for ix in 0..rx {
            let x = [
                domain.x[0] + wx * ix as f64 / rx as f64,
                domain.x[0] + wx * (ix + 1) as f64 / rx as f64,
            ];
            let y = [
                domain.y[0] + wy * iy as f64 / ry as f64,
                domain.y[0] + wy * (iy + 1) as f64 / ry as f64,
            ];
            // A cell cut by the support's boundary again `CUT` times finer per axis: the
            // rule resolves a discontinuity only to the sub-cells' width, and at the apex
            // of polar coordinates a cut cell's share of the support can be a sliver.
            const CUT: usize = 8;
            let s = config.sub_cells;
            let (mut integral, cut) = integrate_cut(&pdf, x, y, [s, s])?;
            if cut {
                integral = integrate(&pdf, x, y, config.sub_cells * CUT)?;
            }
            pdf_integral += integral;
            cells.push(Chi2Cell {
                ix,
                iy,
                x,
                y,
                observed: observed[iy * rx + ix],
                expected: n * integral,
            });
        }
    }
    // A cell whose quadrature nodes all miss the support (a sliver of it past the cell's
    // edge, or at the apex of polar coordinates, thin along one axis) has `E = 0` though
    // samples land there: if the pdf is positive at each of them, the first `REFINED`
    // such cells are integrated `REFINE` times finer per axis, then, if still 0, on
    // sub-cells `THIN` times finer along one axis and 2 across it, each axis in turn (the
    // larger), the samples choosing the cell, not the nodes; a sample where the pdf is 0
    // keeps its cell a hit, as does a sliver finer still.
    const REFINE: usize = 16;
    const THIN: usize = 1024;
    const REFINED: usize = 64;
    let suspects: Vec<usize> = (0..cells.len())
        .filter(|&i| cells[i].expected == 0.0 && cells[i].observed > 0.0)
        .take(REFINED)
        .collect();
    if !suspects.is_empty() {
        let mut pdf_zero_at_a_sample = vec![false; cells.len()];
        for p in samples.iter().filter(|p| in_domain(p)) {
            let i = cell_of(p);
            if cells[i].expected == 0.0 {
                let v = pdf(*p);
                pdf_zero_at_a_sample[i] |= v <= 0.0 || v.is_nan();
            }
        }
        for i in suspects.into_iter().filter(|&i| !pdf_zero_at_a_sample[i]) {
            let c = &mut cells[i];
            let s = config.sub_cells;
            let mut integral = integrate(&pdf, c.x, c.y, s * REFINE)?;
            if integral == 0.0 {
                let along_x = integrate_cut(&pdf, c.x, c.y, [s * THIN, 2])?.0;
                let along_y = integrate_cut(&pdf, c.x, c.y, [2, s * THIN])?.0;
                integral = along_x.max(along_y);
            }
            pdf_integral += integral;
            c.expected = n * integral;
        }
    }
    let zero_expected_hit = cells
        .iter()
        .find(|c| c.expected == 0.0 && c.observed > 0.0)
        .copied();

    // Pool: ascending expected count; a bin closes once it reaches min_expected; a last
    // open bin is merged into the previous one. Empty cells (E = O = 0) are skipped.
    let mut order: Vec<&Chi2Cell> = cells.iter().filter(|c| c.expected > 0.0).collect();
    order.sort_by(|a, b| a.expected.total_cmp(&b.expected));
    let mut bins: Vec<(f64, f64)> = Vec::new();
    let (mut po, mut pe) = (0.0, 0.0);
    for c in order {
        po += c.observed;
        pe += c.expected;
        if pe >= config.min_expected {
            bins.push((po, pe));
            po = 0.0;
            pe = 0.0;
        }
    }
    if pe > 0.0 {
        match bins.last_mut() {
            Some(last) => {
                last.0 += po;
                last.1 += pe;
            }
            None => bins.push((po, pe)),
        }
    }
    if bins.len() < 2 {
        return Err(Chi2Error::TooFewBins(bins.len()));
    }
    let statistic: f64 = bins.iter().map(|(o, e)| (o - e) * (o - e) / e).sum();
    let dof = bins.len() - 1;
    let p_value = chi2_sf(statistic, dof as f64).map_err(|_| Chi2Error::TooManyBins(dof))?;

    let mut worst: Vec<Chi2Cell> = cells.iter().filter(|c| c.expected > 0.0).copied().collect();
    let score = |c: &Chi2Cell| (c.observed - c.expected).powi(2) / c.expected;
    worst.sort_by(|a, b| score(b).total_cmp(&score(a)));
    worst.truncate(5);
    let passed = p_value >= config.alpha && outside_domain == 0 && zero_expected_hit.is_none();
    Ok(Chi2Report {
        statistic,
        dof,
        p_value,
        alpha: config.alpha,
        passed,
        worst_cells: worst,
        zero_expected_hit,
        outside_domain,
        samples: samples.len(),
        pdf_integral,
        resolution: config.resolution,
    })
}

impl fmt::Display for Chi2Cell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "cell ({}, {}) x ∈ [{}, {}], y ∈ [{}, {}]: observed {}, expected {}",
            self.ix,
            self.iy,
            sig(self.x[0], 4),
            sig(self.x[1], 4),
            sig(self.y[0], 4),
            sig(self.y[1], 4),
            self.observed,
            sig(self.expected, 4),
        )
    }
}

impl fmt::Display for Chi2Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let cmp = if self.p_value < self.alpha {
            "<"
        } else {
            "≥"
        };
        writeln!(
            f,
            "chi-square test of {} samples on a {}×{} histogram: X² = {} with {} dof, p = {} {cmp} α = {}; ∫pdf over the domain = {}",
            self.samples,
            self.resolution[0],
            self.resolution[1],
            sig(self.statistic, 5),
            self.dof,
            sig(self.p_value, 2),
            sig(self.alpha, 2),
            sig(self.pdf_integral, 6),
        )?;
        if (self.pdf_integral - 1.0).abs() > 1e-3 {
            writeln!(f, "  note: the pdf integrates to {} over the domain, not 1 (normalisation bug, or mass outside the domain)", sig(self.pdf_integral, 6))?;
        }
        if self.outside_domain > 0 {
            writeln!(f, "  {} samples fell outside the domain or were NaN: the sampler leaves its parameterisation", self.outside_domain)?;
        }
        if let Some(c) = &self.zero_expected_hit {
            writeln!(f, "  samples landed where the pdf integrates to 0: {c}")?;
        }
        if self.passed {
            write!(f, "PASS: the samples are consistent with the pdf")
        } else {
            if self.p_value < self.alpha {
                writeln!(
                    f,
                    "  the sampler and the pdf disagree; worst cells ((O − E)²/E):"
                )?;
                for c in &self.worst_cells {
                    writeln!(f, "    {c}")?;
                }
            }
            write!(f, "FAIL")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    const UNIT: Chi2Domain = Chi2Domain {
        x: [0.0, 1.0],
        y: [0.0, 1.0],
    };

    fn uniform(n: usize, seed: u64) -> Vec<[f64; 2]> {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        (0..n).map(|_| [rng.random(), rng.random()]).collect()
    }

    #[test]
    fn uniform_sampler_passes() {
        let r = chi2_test(&Chi2Config::default(), &UNIT, &uniform(100_000, 1), |_| 1.0).unwrap();
        assert!(r.passed, "{r}");
        assert!((r.pdf_integral - 1.0).abs() < 1e-12);
        assert_eq!(r.dof, 21 * 41 - 1);
        assert!(r.to_string().contains("PASS"));
    }

    #[test]
    fn wrong_pdf_is_rejected() {
        // Uniform samples checked against pdf 2x: clearly rejected, and explained.
        let r = chi2_test(&Chi2Config::default(), &UNIT, &uniform(100_000, 2), |p| {
            2.0 * p[0]
        })
        .unwrap();
        assert!(!r.passed && r.p_value < 1e-100, "{r}");
        // Sibling of the uniform pass: an unnormalised pdf fails and is pointed out.
        let half = chi2_test(&Chi2Config::default(), &UNIT, &uniform(10_000, 8), |_| 0.5).unwrap();
        assert!(
            !half.passed && half.to_string().contains("integrates to 0.5"),
            "{half}"
        );
        let text = r.to_string();
        assert!(
            text.contains("FAIL") && text.contains("worst cells"),
            "{text}"
        );
        // The worst cell is at the left edge where 2x is smallest relative to uniform... or
        // the right edge; either way it is an edge column.
        let ix = r.worst_cells[0].ix;
        assert!(ix == 0 || ix == 20, "{ix}");
    }

    #[test]
    fn non_uniform_sampler_with_its_pdf_passes() {
        // Inverse-CDF sampler of p(x, y) = 2x on a non-unit domain [1, 3] × [-1, 0]:
        // p = (x − 1)/2 on x ∈ [1, 3], so x = 1 + 2√u.
        let d = Chi2Domain {
            x: [1.0, 3.0],
            y: [-1.0, 0.0],
        };
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        let s: Vec<[f64; 2]> = (0..200_000)
            .map(|_| [1.0 + 2.0 * rng.random::<f64>().sqrt(), -rng.random::<f64>()])
            .collect();
        let r = chi2_test(&Chi2Config::default(), &d, &s, |p| 0.5 * (p[0] - 1.0)).unwrap();
        assert!(r.passed, "{r}");
        // Sibling: the same samples against the uniform pdf fail.
        let r = chi2_test(&Chi2Config::default(), &d, &s, |_| 0.5).unwrap();
        assert!(!r.passed);
    }

    #[test]
    fn pooling_handles_sparse_cells() {
        // 2 000 samples on 21×41 cells: E ≈ 2.3 per cell, so cells are pooled in pairs+.
        let r = chi2_test(&Chi2Config::default(), &UNIT, &uniform(2_000, 4), |_| 1.0).unwrap();
        assert!(r.passed, "{r}");
        assert!(r.dof < 21 * 41 / 2, "{}", r.dof);
    }

    #[test]
    fn zero_pdf_cell_hit_fails_and_is_named() {
        let mut s = uniform(50_000, 5);
        for p in &mut s {
            p[0] *= 0.5; // samples only in x < 0.5 ...
        }
        s.push([0.9, 0.5]); // ... except one, where the pdf is 0.
        let pdf = |p: [f64; 2]| {
            if p[0] < 10.0 / 21.0 + 0.5 / 21.0 {
                2.0
            } else {
                0.0
            }
        };
        let r = chi2_test(&Chi2Config::default(), &UNIT, &s, pdf).unwrap();
        let hit = r.zero_expected_hit.expect("hit");
        assert_eq!((hit.ix, hit.iy), (18, 20));
        assert!(
            !r.passed && r.to_string().contains("pdf integrates to 0"),
            "{r}"
        );
    }

    /// A support that ends 1 % of a cell past a cell edge, nearer than any of the cell's
    /// quadrature nodes: the samples in that sliver are counted against the cell's finer
    /// integral, not as samples where the pdf is 0 (which `zero_pdf_cell_hit_fails_and_is_named`
    /// still catches).
    #[test]
    fn a_sliver_of_support_past_a_cell_edge_is_integrated_finer() {
        let edge = 10.0 / 21.0 + 0.01 / 21.0;
        let mut s = uniform(50_000, 7);
        for p in &mut s {
            p[0] *= edge;
        }
        let sliver = s.iter().filter(|p| p[0] >= 10.0 / 21.0).count();
        assert!(sliver > 10, "{sliver}");
        let pdf = |p: [f64; 2]| if p[0] < edge { 1.0 / edge } else { 0.0 };
        let r = chi2_test(&Chi2Config::default(), &UNIT, &s, pdf).unwrap();
        assert!(r.zero_expected_hit.is_none() && r.passed, "{r}");
        assert!((r.pdf_integral - 1.0).abs() < 1e-3, "{r}");
        // Sibling: two samples in that cell's middle, where the pdf is 0, stay a hit
        // (refined, the sliver's small E would have been pooled away).
        let mut t: Vec<[f64; 2]> = s.iter().copied().filter(|p| p[0] < 10.0 / 21.0).collect();
        t.extend([[10.5 / 21.0, 0.3], [10.5 / 21.0, 0.7]]);
        let r = chi2_test(&Chi2Config::default(), &UNIT, &t, pdf).unwrap();
        assert_eq!(r.zero_expected_hit.map(|c| c.ix), Some(10), "{r}");
        assert!(!r.passed, "{r}");
    }

    /// A pdf that is a disk's indicator: the cells its outline cuts are integrated 8 times
    /// finer, so that `∫ pdf` over the histogram is 1 to 1e-4 (the cells' 2×2 rule on
    /// 8 × 8 sub-cells alone resolves the outline to a sub-cell's width).
    #[test]
    fn cells_cut_by_the_support_are_integrated_finer() {
        let (c, r2) = (0.5, 0.3f64 * 0.3);
        let area = std::f64::consts::PI * r2;
        let pdf = |p: [f64; 2]| {
            let (dx, dy) = (p[0] - c, p[1] - c);
            if dx * dx + dy * dy < r2 {
                1.0 / area
            } else {
                0.0
            }
        };
        let s: Vec<[f64; 2]> = uniform(200_000, 8)
            .into_iter()
            .filter(|p| pdf(*p) > 0.0)
            .collect();
        let r = chi2_test(&Chi2Config::default(), &UNIT, &s, pdf).unwrap();
        assert!(r.passed, "{r}");
        assert!((r.pdf_integral - 1.0).abs() < 1e-4, "{r}");
        // Sibling: samples from a disk of radius 0.29 against the same pdf are rejected.
        let near = |p: &[f64; 2]| (p[0] - c).powi(2) + (p[1] - c).powi(2) < 0.29 * 0.29;
        let t: Vec<[f64; 2]> = uniform(200_000, 9).into_iter().filter(near).collect();
        let r = chi2_test(&Chi2Config::default(), &UNIT, &t, pdf).unwrap();
        assert!(!r.passed && r.p_value < 1e-4, "{r}");
    }

    #[test]
    fn outside_samples_fail() {
        let mut s = uniform(50_000, 6);
        s.push([1.5, 0.5]);
        s.push([f64::NAN, 0.5]);
        let r = chi2_test(&Chi2Config::default(), &UNIT, &s, |_| 1.0).unwrap();
        assert_eq!(r.outside_domain, 2);
        assert!(!r.passed && r.to_string().contains("outside"), "{r}");
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let s = uniform(100, 7);
        let even = Chi2Config {
            resolution: [20, 41],
            ..Chi2Config::default()
        };
        assert_eq!(
            chi2_test(&even, &UNIT, &s, |_| 1.0),
            Err(Chi2Error::Resolution([20, 41]))
        );
        let zero = Chi2Config {
            resolution: [0, 41],
            ..Chi2Config::default()
        };
        assert!(chi2_test(&zero, &UNIT, &s, |_| 1.0).is_err());
        let a = Chi2Config {
            alpha: f64::NAN,
            ..Chi2Config::default()
        };
        assert!(chi2_test(&a, &UNIT, &s, |_| 1.0).is_err());
        let d = Chi2Domain {
            x: [1.0, 0.0],
            y: [0.0, 1.0],
        };
        assert!(chi2_test(&Chi2Config::default(), &d, &s, |_| 1.0).is_err());
        assert_eq!(
            chi2_test(&Chi2Config::default(), &UNIT, &[], |_| 1.0),
            Err(Chi2Error::NoSamples)
        );
        assert!(matches!(
            chi2_test(&Chi2Config::default(), &UNIT, &s, |_| -1.0),
            Err(Chi2Error::Pdf { .. })
        ));
        assert!(matches!(
            chi2_test(&Chi2Config::default(), &UNIT, &s, |_| f64::NAN),
            Err(Chi2Error::Pdf { .. })
        ));
        let tiny = Chi2Config {
            resolution: [1, 1],
            ..Chi2Config::default()
        };
        assert_eq!(
            chi2_test(&tiny, &UNIT, &s, |_| 1.0),
            Err(Chi2Error::TooFewBins(1))
        );
    }
}
