//! Per-measurement accumulation that costs O(contributions) per sample.
//!
//! Each measurement keeps a Welford accumulator of its *non-zero* per-sample values
//! (the sum of that sample's contributions, in the order they came) and nothing else;
//! the zeros of the samples that did not touch it are merged in once, when the run is
//! finished (Chan, Golub & LeVeque 1979), as one accumulator of `N − n` zeros built by
//! doubling. So every measurement's mean is over all `N` samples, a sample touching two
//! of a million pixels costs two updates, and the result depends only on the sequence of
//! per-sample values: not on how a sample's contributions to a pixel were split or
//! interleaved with other pixels', nor on where the zeros fall.

use crate::runner::Tally;
use crate::stats::{Accumulator, TailSketch};

/// Values each tail sketch keeps (2 KiB): `stats::tail` measured log-normal σ = 1 falsely
/// diagnosed heavy in 17/500 seeds with 64, 2/500 with 256.
pub const TAIL_CAPACITY: usize = 256;

/// Sensors with at most this many cells get a tail sketch each; larger ones (cameras)
/// share one over all their cells' per-sample values, so memory stays `O(cells)`.
pub const SKETCH_PER_CELL_UP_TO: usize = 16;

#[derive(Clone, Copy, Debug, Default)]
struct Cell {
    nonzero: Accumulator,
    pending: f64,
    /// The sample (1-based) that last touched this cell; 0: never.
    stamp: u64,
}

/// Where an [`super::Estimator`] writes one sample's contributions.
#[derive(Clone, Debug)]
pub struct Splats {
    cells: Vec<Cell>,
    /// The largest per-sample values: one sketch per cell, or one for all cells.
    tails: Vec<TailSketch>,
    terms: usize,
    /// `cells.len() / terms`, kept (no integer division per contribution).
    measurements: usize,
    touched: Vec<usize>,
    samples: u64,
    misplaced: u64,
    open: bool,
}

impl Splats {
    /// For `measurements` measurements of `terms` values each (see
    /// [`super::Estimator::terms`]).
    pub fn new(measurements: usize, terms: usize) -> Self {
        let terms = terms.max(1);
        let cells = measurements * terms;
        let sketches = if cells <= SKETCH_PER_CELL_UP_TO {
            cells
        } else {
            1
        };
        let sketch = TailSketch::new(TAIL_CAPACITY).expect("the capacity is in range");
        Self {
            cells: vec![Cell::default(); cells],
            tails: vec![sketch; sketches],
            terms,
            measurements,
            touched: Vec::with_capacity(64),
            samples: 0,
            misplaced: 0,
            open: false,
        }
    }

    #[inline]
    pub fn measurements(&self) -> usize {
        self.measurements
    }
    pub fn terms(&self) -> usize {
        self.terms
    }

    /// Starts a sample.
    #[inline]
    pub fn begin(&mut self) {
        debug_assert!(!self.open, "begin without end");
        self.samples += 1;
        self.open = true;
    }

    /// Adds `value` to measurement `j` of the current sample (to its total; with bounce
    /// terms, to term 0). An index out of range is counted in [`Splats::misplaced`].
    #[inline]
    pub fn add(&mut self, j: usize, value: f64) {
        self.add_cell(j, 0, value);
    }

    /// Adds `value` to the `k`-bounce term of measurement `j`. With one term per
    /// measurement every `k` goes to the total; with `K + 1` terms, `k > K` is misplaced.
    #[inline]
    pub fn add_bounce(&mut self, j: usize, k: usize, value: f64) {
        let k = if self.terms == 1 { 0 } else { k };
        self.add_cell(j, k, value);
    }

    #[inline]
    fn add_cell(&mut self, j: usize, k: usize, value: f64) {
        if k >= self.terms || j >= self.measurements() {
            self.misplaced += 1;
            return;
        }
        let i = j * self.terms + k;
        let single = self.cells.len() == 1;
        let cell = &mut self.cells[i];
        if cell.stamp != self.samples {
            cell.stamp = self.samples;
            cell.pending = value;
            // One cell needs no list of the touched: its stamp says it all.
            if !single {
                self.touched.push(i);
            }
        } else {
            cell.pending += value;
        }
    }

    /// Ends the sample: each touched measurement's sum enters its accumulator (a sum of
    /// exactly 0 counts as one of the zeros; NaN and ±∞ are pushed and counted).
    #[inline]
    pub fn end(&mut self) {
        if let ([cell], [tail]) = (self.cells.as_mut_slice(), self.tails.as_mut_slice()) {
            if cell.stamp == self.samples && cell.pending != 0.0 {
                cell.nonzero.push(cell.pending);
                tail.push(cell.pending);
            }
            self.open = false;
            return;
        }
        let per_cell = self.tails.len() == self.cells.len();
        for &i in &self.touched {
            let cell = &mut self.cells[i];
            if cell.pending != 0.0 {
                cell.nonzero.push(cell.pending);
                self.tails[if per_cell { i } else { 0 }].push(cell.pending);
            }
        }
        self.touched.clear();
        self.open = false;
    }

    /// Number of samples begun.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// Contributions sent to a measurement or term that does not exist.
    pub fn misplaced(&self) -> u64 {
        self.misplaced
    }

    /// The tail sketches over all samples (zeros included): one per cell for a sensor of
    /// at most [`SKETCH_PER_CELL_UP_TO`] cells, else one over every cell's values.
    pub fn finish_tails(&self) -> Vec<TailSketch> {
        let per_cell = self.tails.len() == self.cells.len();
        let mut tails = self.tails.clone();
        if per_cell {
            for (t, c) in tails.iter_mut().zip(&self.cells) {
                t.push_zeros(self.samples - c.nonzero.total());
            }
        } else if let Some(t) = tails.first_mut() {
            let nonzero: u64 = self.cells.iter().map(|c| c.nonzero.total()).sum();
            t.push_zeros(self.samples * self.cells.len() as u64 - nonzero);
        }
        tails
    }

    /// One accumulator per cell (measurement-major, `terms` per measurement), each over
    /// all samples.
    pub fn finish(&self) -> Vec<Accumulator> {
        self.cells
            .iter()
            .map(|c| {
                let mut acc = c.nonzero;
                acc.merge(&zeros(self.samples - c.nonzero.total()));
                acc
            })
            .collect()
    }
}

impl Tally for Splats {
    fn merge(&mut self, other: &Self) {
        debug_assert_eq!(self.cells.len(), other.cells.len());
        for (a, b) in self.cells.iter_mut().zip(&other.cells) {
            a.nonzero.merge(&b.nonzero);
        }
        for (a, b) in self.tails.iter_mut().zip(&other.tails) {
            a.merge(b);
        }
        self.samples += other.samples;
        self.misplaced += other.misplaced;
    }
}

/// An accumulator of `n` zeros in O(log n) exact merges.
pub(crate) fn zeros(mut n: u64) -> Accumulator {
    let mut out = Accumulator::new();
    let mut power = Accumulator::from_slice(&[0.0]);
    while n > 0 {
        if n & 1 == 1 {
            out.merge(&power);
        }
        let p = power;
        power.merge(&p);
        n >>= 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeros_by_doubling_are_exact() {
        for n in [0u64, 1, 2, 3, 7, 64, 1000, 123_457] {
            let z = zeros(n);
            assert_eq!(z.count(), n);
            if n > 0 {
                assert_eq!(z.mean(), 0.0);
                assert_eq!(z.m2(), 0.0);
            }
        }
    }

    /// Per-sample values of 3 measurements over 10 samples, with zeros.
    const VALUES: [[f64; 3]; 10] = [
        [1.5, 0.0, 0.0],
        [0.0, 0.0, 2.0],
        [0.25, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [3.0, 1.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 4.0, 0.5],
        [0.0, 0.0, 0.0],
        [0.75, 0.0, 0.0],
    ];

    fn run(split: bool, reverse: bool) -> Vec<Accumulator> {
        let mut s = Splats::new(3, 1);
        for row in VALUES {
            s.begin();
            let order: Vec<usize> = if reverse {
                vec![2, 1, 0]
            } else {
                vec![0, 1, 2]
            };
            for j in order {
                if row[j] != 0.0 {
                    if split {
                        // Dyadic halves sum exactly; an explicit zero is also added.
                        s.add(j, 0.5 * row[j]);
                        s.add(j, 0.0);
                        s.add(j, 0.5 * row[j]);
                    } else {
                        s.add(j, row[j]);
                    }
                }
            }
            s.end();
        }
        s.finish()
    }

    #[test]
    fn mean_over_all_samples_and_grouping_independent() {
        let plain = run(false, false);
        assert_eq!(plain, run(true, false));
        assert_eq!(plain, run(true, true));
        for j in 0..3 {
            let dense = Accumulator::from_slice(&VALUES.map(|r| r[j]));
            assert_eq!(plain[j].count(), 10);
            assert!((plain[j].mean() - dense.mean()).abs() < 1e-15);
            assert!((plain[j].variance() - dense.variance()).abs() < 1e-14);
            assert_eq!(plain[j].min(), dense.min());
            assert_eq!(plain[j].max(), dense.max());
        }
        // Sibling: dropping the zeros (mean over touched samples only) is detectably wrong.
        let mut s = Splats::new(3, 1);
        for row in VALUES {
            s.begin();
            s.add(0, row[0]);
            s.end();
        }
        assert!((s.cells[0].nonzero.mean() - plain[0].mean()).abs() > 0.5);
    }

    #[test]
    fn batches_merge_to_the_whole() {
        let whole = run(false, false);
        let mut a = Splats::new(3, 1);
        let mut b = Splats::new(3, 1);
        for (i, row) in VALUES.iter().enumerate() {
            let s = if i < 4 { &mut a } else { &mut b };
            s.begin();
            for (j, &v) in row.iter().enumerate() {
                s.add(j, v);
            }
            s.end();
        }
        a.merge(&b);
        let merged = a.finish();
        for j in 0..3 {
            assert_eq!(merged[j].count(), 10);
            assert!((merged[j].mean() - whole[j].mean()).abs() < 1e-15);
            assert!((merged[j].m2() - whole[j].m2()).abs() < 1e-13);
        }
    }

    #[test]
    fn non_finite_counted_and_misplaced_counted() {
        let mut s = Splats::new(2, 3);
        s.begin();
        s.add_bounce(1, 2, f64::NAN);
        s.add_bounce(1, 3, 1.0);
        s.add(5, 1.0);
        s.end();
        s.begin();
        s.end();
        let out = s.finish();
        assert_eq!(out[5].non_finite(), 1);
        assert_eq!(out[5].count(), 1);
        assert_eq!(s.misplaced(), 2);
        assert_eq!(out[0].count(), 2);
    }
}
