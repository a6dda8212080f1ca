//! A banded LU factorisation with partial pivoting, for the implicit method's matrix when the
//! states come in an order that makes it banded (a column of particles, each particle's
//! position and velocity side by side, couples only neighbours: three sub- and two
//! super-diagonals at any length).
//!
//! It is LAPACK's `dgbtrf`/`dgbtrs` scheme: Gaussian elimination by columns, the pivot the
//! largest entry of the column within the `kl` sub-diagonals, the row interchange applied to
//! the columns from the pivot on, so that `U` gains up to `kl` extra super-diagonals; the
//! multipliers stay where they were computed and the solve applies interchanges and
//! eliminations column by column in the same order. The cost is `O(n · kl · (kl + ku))` to
//! factorise and `O(n · (2 kl + ku))` to solve, against the dense `O(n³)` and `O(n²)`.
//!
//! Neither nalgebra nor faer has a banded LU, and a LAPACK binding would need a system
//! library; this is the one factorisation `stow` writes itself. `tests` checks it against
//! nalgebra's dense LU on random banded matrices that need pivoting.

/// A square matrix of order `n` with `lower` sub- and `upper` super-diagonals, stored by rows
/// with room for the fill of pivoting, and after [`factorise`](Self::factorise) its LU
/// factors.
#[derive(Clone, Debug)]
pub(super) struct BandedLu {
    n: usize,
    lower: usize,
    upper: usize,
    /// Row `i`, column `j` (`i − lower ≤ j ≤ i + upper + lower`) at `i · width + j + lower − i`;
    /// after factorising, `U` with its diagonal inverted.
    entries: Vec<f64>,
    /// The row interchanged with row `k` at elimination step `k`.
    pivots: Vec<usize>,
    /// The multipliers of elimination step `k`, for rows `k + 1 ..= k + lower`, at
    /// `k · lower ..`: `L` below its unit diagonal, by columns.
    multipliers: Vec<f64>,
}

impl BandedLu {
    /// A zero matrix of order `n` with `lower` sub- and `upper` super-diagonals.
    pub(super) fn new(n: usize, lower: usize, upper: usize) -> BandedLu {
        BandedLu {
            n,
            lower,
            upper,
            entries: vec![0.0; n * (2 * lower + upper + 1)],
            pivots: vec![0; n],
            multipliers: vec![0.0; n * lower],
        }
    }

    /// The bandwidths `(lower, upper)` of a pattern of `(row, column)` entries.
    pub(super) fn bandwidths(pattern: &[(usize, usize)]) -> (usize, usize) {
        pattern.iter().fold((0, 0), |(lower, upper), &(i, j)| {
            (lower.max(i.saturating_sub(j)), upper.max(j.saturating_sub(i)))
        })
    }

    fn width(&self) -> usize {
        2 * self.lower + self.upper + 1
    }

    /// Where entry `(i, j)` is stored; it must lie in the band (with its fill).
    #[inline]
    fn slot(&self, i: usize, j: usize) -> usize {
        debug_assert!(j + self.lower >= i && j <= i + self.upper + self.lower);
        i * self.width() + j + self.lower - i
    }

    /// Set every entry to zero, for a new matrix on the same band.
    pub(super) fn clear(&mut self) {
        self.entries.fill(0.0);
    }

    /// Add `value` to entry `(i, j)`, which must lie within the bandwidths.
    #[inline]
    pub(super) fn add(&mut self, i: usize, j: usize, value: f64) {
        debug_assert!(j + self.lower >= i && j <= i + self.upper);
        let slot = self.slot(i, j);
        self.entries[slot] += value;
    }

    /// Factorise in place; `false` when the matrix is singular (a zero pivot).
    pub(super) fn factorise(&mut self) -> bool {
        let (n, lower, upper) = (self.n, self.lower, self.upper);
        let width = self.width();
        for k in 0..n {
            let rows = lower.min(n - 1 - k);
            let columns = (upper + lower).min(n - 1 - k);
            let mut pivot = k;
            let mut largest = self.entries[self.slot(k, k)].abs();
            for i in k + 1..k + 1 + rows {
                let candidate = self.entries[self.slot(i, k)].abs();
                if candidate > largest {
                    (pivot, largest) = (i, candidate);
                }
            }
            self.pivots[k] = pivot;
            if largest == 0.0 || !largest.is_finite() {
                return false;
            }
            if pivot != k {
                for j in k..k + 1 + columns {
                    let (a, b) = (self.slot(k, j), self.slot(pivot, j));
                    self.entries.swap(a, b);
                }
            }
            // Row k from its diagonal on, and the rows below it from column k on.
            let (above, below) = self.entries.split_at_mut((k + 1) * width);
            let pivot_row = &mut above[k * width + lower..][..columns + 1];
            let inverse = 1.0 / pivot_row[0];
            pivot_row[0] = inverse;
            let pivot_row = &pivot_row[1..];
            for r in 0..rows {
                // Row k + 1 + r, column k, is `lower − 1 − r` into the row.
                let row = &mut below[r * width + lower - 1 - r..][..columns + 1];
                let multiplier = row[0] * inverse;
                self.multipliers[k * lower + r] = multiplier;
                if multiplier != 0.0 {
                    for (entry, &above) in row[1..].iter_mut().zip(pivot_row) {
                        *entry -= multiplier * above;
                    }
                }
            }
        }
        true
    }

    /// `b = A⁻¹ b` by the factors.
    pub(super) fn solve(&self, b: &mut [f64]) {
        let (n, lower, upper) = (self.n, self.lower, self.upper);
        let width = self.width();
        let b = &mut b[..n];
        for k in 0..n {
            let pivot = self.pivots[k];
            if pivot != k {
                b.swap(k, pivot);
            }
            let bk = b[k];
            let rows = lower.min(n - 1 - k);
            let multipliers = &self.multipliers[k * lower..][..rows];
            for (bi, &m) in b[k + 1..k + 1 + rows].iter_mut().zip(multipliers) {
                *bi -= m * bk;
            }
        }
        for k in (0..n).rev() {
            let columns = (upper + lower).min(n - 1 - k);
            // Row k from its diagonal (stored inverted) on.
            let row = &self.entries[k * width + lower..][..columns + 1];
            // The farthest entries first: `b[k + 1]`, computed last, enters last.
            let mut sum = b[k];
            for (&u, &bj) in row[1..].iter().zip(&b[k + 1..k + 1 + columns]).rev() {
                sum -= u * bj;
            }
            b[k] = sum * row[0];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::BandedLu;
    use nalgebra::{DMatrix, DVector};

    /// A deterministic pseudo-random number in [−1, 1).
    fn noise(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (*seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// A random `n × n` matrix with the given bandwidths and (with both bands) a small
    /// diagonal, so that elimination must pivot.
    fn random_band(n: usize, lower: usize, upper: usize, seed: &mut u64) -> DMatrix<f64> {
        DMatrix::from_fn(n, n, |i, j| {
            let inside = j + lower >= i && j <= i + upper;
            let value = noise(seed);
            if !inside {
                0.0
            } else if i == j && lower > 0 && upper > 0 {
                1e-3 * value
            } else if i == j {
                // A triangular band is singular with a small diagonal: make it dominant.
                5.0 + value
            } else {
                value
            }
        })
    }

    #[test]
    fn it_solves_as_the_dense_lu_does_on_matrices_that_need_pivoting() {
        let mut seed = 7;
        for &(n, lower, upper) in
            &[(1, 0, 0), (5, 1, 1), (12, 3, 2), (40, 2, 5), (9, 8, 8), (30, 0, 3), (30, 4, 0)]
        {
            let a = random_band(n, lower, upper, &mut seed);
            let mut band = BandedLu::new(n, lower, upper);
            for i in 0..n {
                for j in 0..n {
                    if a[(i, j)] != 0.0 {
                        band.add(i, j, a[(i, j)]);
                    }
                }
            }
            assert!(band.factorise(), "n = {n}, bands {lower}/{upper}");
            let pivoted = band.pivots.iter().enumerate().any(|(k, &p)| p != k);
            assert!(
                pivoted || lower == 0 || upper == 0 || n == 1,
                "n = {n}, bands {lower}/{upper}: no interchange"
            );
            let b = DVector::from_fn(n, |_, _| noise(&mut seed));
            let mut x = b.as_slice().to_vec();
            band.solve(&mut x);
            let reference = a.clone().lu().solve(&b).unwrap();
            let residual = (&a * DVector::from_column_slice(&x) - &b).amax();
            for i in 0..n {
                assert!(
                    (x[i] - reference[i]).abs() <= 1e-9 * (1.0 + reference[i].abs()),
                    "n = {n}, bands {lower}/{upper}: x[{i}] = {} against {}",
                    x[i],
                    reference[i]
                );
            }
            let scale = a.amax() * DVector::from_column_slice(&x).amax();
            assert!(residual <= 1e-12 * scale, "residual {residual} against {scale}");
        }
    }

    #[test]
    fn a_singular_matrix_is_reported() {
        let mut band = BandedLu::new(3, 1, 1);
        band.add(0, 0, 1.0);
        band.add(0, 1, 2.0);
        band.add(1, 0, 2.0);
        band.add(1, 1, 4.0);
        band.add(2, 2, 1.0);
        assert!(!band.factorise());
    }

    #[test]
    fn bandwidths_are_read_from_a_pattern() {
        assert_eq!(BandedLu::bandwidths(&[(0, 1), (3, 0), (2, 2)]), (3, 1));
        assert_eq!(BandedLu::bandwidths(&[]), (0, 0));
    }
}
