//! Binning of rainflow cycles (range histogram, range–mean matrix) and totals
//! (cycle count, pseudo-damage `Σ n·ΔS^m`).
//!
//! Bins are closed on the right, `(lower, upper]`, and the first bin also holds its
//! lower edge, as the Python `rainflow` package's `count_cycles(nbins=…)` bins them (a
//! range equal to a bin's upper edge belongs to that bin). Uniform bins are found by
//! division, as the package does, so boundary cases agree with it; explicit edges by
//! binary search. Cycles outside all bins are not dropped silently: their count is kept
//! in `outside`.
//!
//! This file does not count cycles (see `rainflow.rs`) and does no damage calculation
//! beyond the uncalibrated pseudo-damage.

use super::error::{FatigueError, FatigueParameter};
use super::rainflow::Cycle;

/// The edges of a set of adjacent bins, closed on the right.
#[derive(Clone, Debug, PartialEq)]
pub struct BinEdges {
    /// `n_bins + 1` strictly increasing finite edges.
    edges: Vec<f64>,
    /// For uniform bins: lower edge and width, to find a bin by division.
    uniform: Option<(f64, f64)>,
}

impl BinEdges {
    /// `n_bins` equal bins from `lower` to `upper`.
    ///
    /// Errors if `n_bins` is 0 or the bounds are not finite with `upper > lower`.
    pub fn uniform(n_bins: usize, lower: f64, upper: f64) -> Result<Self, FatigueError> {
        if n_bins == 0 {
            return Err(FatigueError::InvalidParameter { parameter: FatigueParameter::BinCount, value: 0.0 });
        }
        if !(lower.is_finite() && upper.is_finite() && upper > lower) {
            return Err(FatigueError::InvalidParameter {
                parameter: FatigueParameter::BinBound,
                value: upper,
            });
        }
        let width = (upper - lower) / n_bins as f64;
        let mut edges: Vec<f64> = (0..n_bins).map(|i| lower + i as f64 * width).collect();
        // The last edge is exactly the bound given, whatever the rounding of the others.
        edges.push(upper);
        Ok(BinEdges { edges, uniform: Some((lower, width)) })
    }

    /// Bins with the given `edges` (at least two, finite, strictly increasing).
    pub fn explicit(edges: Vec<f64>) -> Result<Self, FatigueError> {
        if edges.len() < 2 {
            return Err(FatigueError::InvalidBinEdges { index: edges.len() });
        }
        for (index, pair) in edges.windows(2).enumerate() {
            if !pair[0].is_finite() {
                return Err(FatigueError::InvalidBinEdges { index });
            }
            if !(pair[1].is_finite() && pair[1] > pair[0]) {
                return Err(FatigueError::InvalidBinEdges { index: index + 1 });
            }
        }
        Ok(BinEdges { edges, uniform: None })
    }

    /// Number of bins.
    pub fn n_bins(&self) -> usize {
        self.edges.len() - 1
    }

    /// The `n_bins + 1` edges.
    pub fn edges(&self) -> &[f64] {
        &self.edges
    }

    /// Centre of bin `bin_index`.
    pub fn centre(&self, bin_index: usize) -> f64 {
        0.5 * (self.edges[bin_index] + self.edges[bin_index + 1])
    }

    /// The bin holding `value`, or `None` if it lies outside all bins.
    pub fn bin_of(&self, value: f64) -> Option<usize> {
        let lower = self.edges[0];
        let upper = self.edges[self.edges.len() - 1];
        if !(value >= lower && value <= upper) {
            return None;
        }
        let n_bins = self.n_bins();
        match self.uniform {
            Some((lower, width)) => {
                // Right-closed bins: a value on an upper edge belongs to that bin.
                let quotient = ((value - lower) / width).ceil();
                let index = if quotient < 1.0 { 0 } else { quotient as usize - 1 };
                // Rounding may put the top value one bin too far; it is inside the bounds.
                Some(index.min(n_bins - 1))
            }
            None => {
                let first_edge_at_or_above = self.edges.partition_point(|&edge| edge < value);
                Some(first_edge_at_or_above.saturating_sub(1).min(n_bins - 1))
            }
        }
    }
}

/// A histogram of cycle ranges: the count (full cycles 1, half cycles 0.5) per range bin.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeHistogram {
    bins: BinEdges,
    counts: Vec<f64>,
    outside: f64,
}

impl RangeHistogram {
    /// An empty histogram over `bins`.
    pub fn new(bins: BinEdges) -> Self {
        let n_bins = bins.n_bins();
        RangeHistogram { bins, counts: vec![0.0; n_bins], outside: 0.0 }
    }

    /// `n_bins` equal range bins from 0 to `max_range`, filled with `cycles`.
    ///
    /// With `max_range = max(signal) − min(signal)` this is the Python package's
    /// `count_cycles(signal, nbins=n_bins)`.
    pub fn uniform(n_bins: usize, max_range: f64, cycles: &[Cycle]) -> Result<Self, FatigueError> {
        let mut histogram = RangeHistogram::new(BinEdges::uniform(n_bins, 0.0, max_range)?);
        histogram.add_all(cycles);
        Ok(histogram)
    }

    /// Adds one cycle.
    #[inline]
    pub fn add(&mut self, cycle: &Cycle) {
        match self.bins.bin_of(cycle.range) {
            Some(bin) => self.counts[bin] += cycle.count,
            None => self.outside += cycle.count,
        }
    }

    /// Adds every cycle of `cycles`.
    pub fn add_all(&mut self, cycles: &[Cycle]) {
        for cycle in cycles {
            self.add(cycle);
        }
    }

    /// The bins.
    pub fn bins(&self) -> &BinEdges {
        &self.bins
    }

    /// Count per bin.
    pub fn counts(&self) -> &[f64] {
        &self.counts
    }

    /// Count of the cycles whose range lies outside all bins.
    pub fn outside(&self) -> f64 {
        self.outside
    }
}

/// A range–mean matrix: the count per (range bin, mean bin), stored row by row (one row
/// per range bin).
#[derive(Clone, Debug, PartialEq)]
pub struct RangeMeanMatrix {
    range_bins: BinEdges,
    mean_bins: BinEdges,
    counts: Vec<f64>,
    outside: f64,
}

impl RangeMeanMatrix {
    /// An empty matrix over `range_bins` × `mean_bins`.
    pub fn new(range_bins: BinEdges, mean_bins: BinEdges) -> Self {
        let n_cells = range_bins.n_bins() * mean_bins.n_bins();
        RangeMeanMatrix { range_bins, mean_bins, counts: vec![0.0; n_cells], outside: 0.0 }
    }

    /// Adds one cycle.
    #[inline]
    pub fn add(&mut self, cycle: &Cycle) {
        match (self.range_bins.bin_of(cycle.range), self.mean_bins.bin_of(cycle.mean)) {
            (Some(range_bin), Some(mean_bin)) => {
                self.counts[range_bin * self.mean_bins.n_bins() + mean_bin] += cycle.count;
            }
            _ => self.outside += cycle.count,
        }
    }

    /// Adds every cycle of `cycles`.
    pub fn add_all(&mut self, cycles: &[Cycle]) {
        for cycle in cycles {
            self.add(cycle);
        }
    }

    /// The range bins (rows).
    pub fn range_bins(&self) -> &BinEdges {
        &self.range_bins
    }

    /// The mean bins (columns).
    pub fn mean_bins(&self) -> &BinEdges {
        &self.mean_bins
    }

    /// Count in the cell (`range_bin`, `mean_bin`).
    pub fn count(&self, range_bin: usize, mean_bin: usize) -> f64 {
        self.counts[range_bin * self.mean_bins.n_bins() + mean_bin]
    }

    /// All counts, row by row (`range_bin * n_mean_bins + mean_bin`).
    pub fn counts(&self) -> &[f64] {
        &self.counts
    }

    /// Count of the cycles outside all cells.
    pub fn outside(&self) -> f64 {
        self.outside
    }
}

/// Total number of cycles: full cycles count 1, half cycles 0.5.
pub fn total_count(cycles: &[Cycle]) -> f64 {
    // A float sum starts at -0: no cycles are 0 cycles.
    cycles.iter().map(|cycle| cycle.count).sum::<f64>() + 0.0
}

/// Pseudo-damage `Σ n·ΔS^m` over `cycles` (the paper's uncalibrated relative damage).
///
/// Errors if the exponent `m` is not finite and > 0.
pub fn pseudo_damage(cycles: &[Cycle], exponent: f64) -> Result<f64, FatigueError> {
    if !(exponent.is_finite() && exponent > 0.0) {
        return Err(FatigueError::InvalidParameter {
            parameter: FatigueParameter::PseudoDamageExponent,
            value: exponent,
        });
    }
    let total = cycles.iter().map(|cycle| cycle.count * cycle.range.powf(exponent)).sum::<f64>() + 0.0;
    // Finite ranges whose powers overflow: a number the caller must not print as a result.
    if total.is_infinite() {
        return Err(FatigueError::NumericalOverflow);
    }
    Ok(total)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fatigue::rainflow::{RainflowOptions, rainflow};

    const ASTM: [f64; 9] = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];

    #[test]
    fn astm_pseudo_damage_and_count() {
        // REFERENCES.md: Σ n·ΔS⁵ = 67,838 for the ASTM example; 9 reversals → 4 cycles.
        let cycles = rainflow(&ASTM, &RainflowOptions::default()).unwrap();
        assert_eq!(pseudo_damage(&cycles, 5.0).unwrap(), 67_838.0);
        assert_eq!(total_count(&cycles), 4.0);
        assert!(pseudo_damage(&cycles, 0.0).is_err());
        assert!(pseudo_damage(&cycles, f64::NAN).is_err());
    }

    #[test]
    fn uniform_bins_match_the_package_nbins_cases() {
        // iamlikeme/rainflow tests/test_rainflow.py, test_count_cycles_nbins (TEST_CASE_1,
        // max range = max − min = 9): counts per bin, bins keyed by their upper edge.
        let cycles = rainflow(&ASTM, &RainflowOptions::default()).unwrap();
        let cases: [(usize, Vec<f64>); 5] = [
            (1, vec![4.0]),
            (2, vec![2.0, 2.0]),
            (5, vec![0.0, 0.5, 1.5, 0.5, 1.5]),
            (9, vec![0.0, 0.0, 0.5, 1.5, 0.0, 0.5, 0.0, 1.0, 0.5]),
            (10, vec![0.0, 0.0, 0.0, 0.5, 1.5, 0.0, 0.5, 0.0, 1.0, 0.5]),
        ];
        for (n_bins, expected) in cases {
            let histogram = RangeHistogram::uniform(n_bins, 9.0, &cycles).unwrap();
            assert_eq!(histogram.counts(), expected.as_slice(), "nbins = {n_bins}");
            assert_eq!(histogram.outside(), 0.0);
        }
        // test_count_cycles_binsize_case_1 with binsize 3 (three bins up to 9).
        let histogram = RangeHistogram::uniform(3, 9.0, &cycles).unwrap();
        assert_eq!(histogram.counts(), &[0.5, 2.0, 1.5]);
    }

    #[test]
    fn explicit_edges_match_fatpack_range_count() {
        // Gunnstein/fatpack fatpack/test.py, TestFindRangeCount: ranges_total binned with
        // class_boundaries 0.5, 1.5, …, 12.5.
        let ranges = [4., 1., 8., 6., 1., 4., 4., 11., 2., 3., 7., 11.];
        let cycles: Vec<Cycle> = ranges
            .iter()
            .map(|&range| Cycle { range, mean: 0.0, count: 1.0, start_index: 0, end_index: 0 })
            .collect();
        let edges: Vec<f64> = (0..13).map(|i| 0.5 + i as f64).collect();
        let mut histogram = RangeHistogram::new(BinEdges::explicit(edges).unwrap());
        histogram.add_all(&cycles);
        assert_eq!(histogram.counts(), &[2., 1., 1., 3., 0., 1., 1., 1., 0., 0., 2., 0.]);
        let centres: Vec<f64> = (0..12).map(|i| histogram.bins().centre(i)).collect();
        assert_eq!(centres, (1..=12).map(f64::from).collect::<Vec<_>>());
    }

    #[test]
    fn explicit_edges_are_right_closed_and_keep_the_outside() {
        let bins = BinEdges::explicit(vec![0.0, 1.0, 2.0, 4.0]).unwrap();
        assert_eq!(bins.bin_of(0.0), Some(0));
        assert_eq!(bins.bin_of(1.0), Some(0));
        assert_eq!(bins.bin_of(1.5), Some(1));
        assert_eq!(bins.bin_of(2.0), Some(1));
        assert_eq!(bins.bin_of(4.0), Some(2));
        assert_eq!(bins.bin_of(4.5), None);
        assert_eq!(bins.bin_of(-0.1), None);
        assert_eq!(bins.bin_of(f64::NAN), None);
        let mut histogram = RangeHistogram::new(bins);
        let cycle = Cycle { range: 9.0, mean: 0.0, count: 0.5, start_index: 0, end_index: 1 };
        histogram.add(&cycle);
        assert_eq!(histogram.outside(), 0.5);
    }

    #[test]
    fn invalid_bins_are_errors() {
        assert!(BinEdges::uniform(0, 0.0, 1.0).is_err());
        assert!(BinEdges::uniform(3, 1.0, 1.0).is_err());
        assert!(BinEdges::uniform(3, 0.0, f64::INFINITY).is_err());
        assert_eq!(BinEdges::explicit(vec![0.0]), Err(FatigueError::InvalidBinEdges { index: 1 }));
        assert_eq!(BinEdges::explicit(vec![0.0, 2.0, 1.0]), Err(FatigueError::InvalidBinEdges { index: 2 }));
        assert_eq!(BinEdges::explicit(vec![f64::NAN, 2.0]), Err(FatigueError::InvalidBinEdges { index: 0 }));
    }

    #[test]
    fn range_mean_matrix_of_the_astm_example() {
        // Cycles (range, mean, count): (3, −0.5, ½), (4, −1, ½), (4, 1, 1), (8, 1, ½),
        // (9, 0.5, ½), (8, 0, ½), (6, 1, ½). Range bins (0,3],(3,6],(6,9]; mean bins
        // [−1.5,−0.5],(−0.5,0.5],(0.5,1.5].
        let cycles = rainflow(&ASTM, &RainflowOptions::default()).unwrap();
        let mut matrix = RangeMeanMatrix::new(
            BinEdges::uniform(3, 0.0, 9.0).unwrap(),
            BinEdges::uniform(3, -1.5, 1.5).unwrap(),
        );
        matrix.add_all(&cycles);
        assert_eq!(
            matrix.counts(),
            &[
                0.5, 0.0, 0.0, // range (0, 3]: (3, −0.5)
                0.5, 0.0, 1.5, // range (3, 6]: (4, −1), (4, 1), (6, 1)
                0.0, 1.0, 0.5, // range (6, 9]: (8, 0), (9, 0.5), (8, 1)
            ]
        );
        assert_eq!(matrix.count(1, 2), 1.5);
        assert_eq!(matrix.outside(), 0.0);
    }
}
