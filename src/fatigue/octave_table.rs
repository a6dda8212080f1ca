//! A fast table of a smooth positive function, keyed by the bits of its argument: no
//! logarithm or exponential on the hot path.
//!
//! The domain `[2^low, 2^high)` is cut into cells of 1/64 octave, exactly the sets of
//! `f64` values that share their exponent and top six mantissa bits. In each cell the
//! function is a degree-7 polynomial in the cell's remaining mantissa fraction
//! `t ∈ [0, 1)`, interpolated at Chebyshev points. A look-up is a shift, a mask and
//! Horner's rule. Over 1/64 octave a power law `y^α` changes by at most
//! `(1 + 1/64)^α`, so the interpolation error is about `C(α, 8)·64^−8` relative: below
//! 1e-11 for the exponents of strain–life curves (`|α| ≤ 12`).
//!
//! The build checks every cell against a reference at points between the
//! interpolation nodes and refuses the whole table if one misses the tolerance; callers
//! then keep their slower exact path. This file knows nothing of fatigue.

/// Mantissa bits that select the cell within an octave (64 cells per octave).
const CELL_BITS: u32 = 6;

/// Bits of the fraction within a cell.
const FRACTION_BITS: u32 = 52 - CELL_BITS;

/// Degree + 1 of the cell polynomials.
const N_COEFFICIENTS: usize = 8;

/// Relative error the build accepts at its check points.
pub(crate) const OCTAVE_TABLE_TOLERANCE: f64 = 1e-10;

/// Piecewise polynomials of a function over whole octaves.
#[derive(Clone, Debug)]
pub(crate) struct OctaveTable {
    /// The top bits (exponent and cell bits) of the first cell.
    first_key: u64,
    /// Coefficients of each cell's polynomial in `t`, constant term first.
    cells: Vec<[f64; N_COEFFICIENTS]>,
}

/// The argument at fraction `t` of the cell with top bits `key`.
fn argument(key: u64, t: f64) -> f64 {
    let start = f64::from_bits(key << FRACTION_BITS);
    let next = f64::from_bits((key + 1) << FRACTION_BITS);
    // Within one octave the values of a cell are evenly spaced, so this is exact up to
    // rounding of the product.
    start + t * (next - start)
}

impl OctaveTable {
    /// A table of `function` over `[2^low_exponent, 2^high_exponent)`, built from
    /// `function` and checked against `reference` (both finite and > 0 there).
    /// `None` if a cell misses [`OCTAVE_TABLE_TOLERANCE`].
    pub(crate) fn build(
        low_exponent: i32,
        high_exponent: i32,
        function: impl Fn(f64) -> f64,
        reference: impl Fn(f64) -> f64,
    ) -> Option<Self> {
        let first_key = 2f64.powi(low_exponent).to_bits() >> FRACTION_BITS;
        let end_key = 2f64.powi(high_exponent).to_bits() >> FRACTION_BITS;
        // Chebyshev points of the first kind on [0, 1].
        let nodes: [f64; N_COEFFICIENTS] = std::array::from_fn(|k| {
            let angle = std::f64::consts::PI * (k as f64 + 0.5) / N_COEFFICIENTS as f64;
            0.5 * (1.0 - angle.cos())
        });
        let mut cells = Vec::with_capacity((end_key - first_key) as usize);
        for key in first_key..end_key {
            let values: [f64; N_COEFFICIENTS] = std::array::from_fn(|k| function(argument(key, nodes[k])));
            let coefficients = interpolate(&nodes, &values);
            // Check between the nodes and at both ends, where interpolation errs most.
            for t in [0.0, 0.25, 0.5, 0.75, 0.999_999] {
                let exact = reference(argument(key, t));
                let found = horner(&coefficients, t);
                let error = ((found - exact) / exact).abs();
                // NaN (a bad reference) fails too.
                if error.is_nan() || error > OCTAVE_TABLE_TOLERANCE {
                    return None;
                }
            }
            cells.push(coefficients);
        }
        Some(OctaveTable { first_key, cells })
    }

    /// The function at `y`, or `None` outside the table (including `y ≤ 0`, NaN).
    #[inline]
    pub(crate) fn evaluate(&self, y: f64) -> Option<f64> {
        let bits = y.to_bits();
        // Negative numbers have the sign bit set and land far beyond the table.
        let cell = (bits >> FRACTION_BITS).wrapping_sub(self.first_key) as usize;
        let coefficients = self.cells.get(cell)?;
        let fraction = bits & ((1u64 << FRACTION_BITS) - 1);
        let t = fraction as f64 * (1.0 / (1u64 << FRACTION_BITS) as f64);
        Some(horner(coefficients, t))
    }
}

/// The polynomial `Σ c_k t^k`.
#[inline]
fn horner(coefficients: &[f64; N_COEFFICIENTS], t: f64) -> f64 {
    let mut sum = coefficients[N_COEFFICIENTS - 1];
    for &c in coefficients[..N_COEFFICIENTS - 1].iter().rev() {
        sum = sum * t + c;
    }
    sum
}

/// Monomial coefficients of the polynomial through (`nodes[k]`, `values[k]`), by Newton's
/// divided differences.
fn interpolate(nodes: &[f64; N_COEFFICIENTS], values: &[f64; N_COEFFICIENTS]) -> [f64; N_COEFFICIENTS] {
    let mut differences = *values;
    for level in 1..N_COEFFICIENTS {
        for k in (level..N_COEFFICIENTS).rev() {
            differences[k] = (differences[k] - differences[k - 1]) / (nodes[k] - nodes[k - level]);
        }
    }
    // Expand the Newton form from the innermost term outwards.
    let mut coefficients = [0.0; N_COEFFICIENTS];
    for k in (0..N_COEFFICIENTS).rev() {
        // coefficients ← coefficients·(t − nodes[k]) + differences[k]
        for j in (1..N_COEFFICIENTS).rev() {
            coefficients[j] = coefficients[j - 1] - nodes[k] * coefficients[j];
        }
        coefficients[0] = differences[k] - nodes[k] * coefficients[0];
    }
    coefficients
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_power_laws_across_octaves() {
        for exponent in [-11.5f64, -5.75, 0.26, 1.0, 3.0] {
            let f = |y: f64| y.powf(exponent);
            let table = OctaveTable::build(-20, 40, f, f).expect("table");
            for k in 0..100_000 {
                let y = 2f64.powf(-20.0 + 60.0 * (k as f64 + 0.37) / 100_000.0);
                let found = table.evaluate(y).unwrap();
                assert!(((found - f(y)) / f(y)).abs() < 1e-11, "α = {exponent}, y = {y:e}");
            }
        }
    }

    #[test]
    fn outside_the_domain_is_none() {
        let table = OctaveTable::build(0, 4, |y| y, |y| y).unwrap();
        assert_eq!(table.evaluate(1.0), Some(1.0));
        assert!(table.evaluate(0.999).is_none());
        assert!(table.evaluate(16.0).is_none());
        assert!(table.evaluate(-2.0).is_none());
        assert!(table.evaluate(0.0).is_none());
        assert!(table.evaluate(f64::NAN).is_none());
        assert!(table.evaluate(f64::INFINITY).is_none());
        let found = table.evaluate(15.999).unwrap();
        assert!((found - 15.999).abs() < 1e-12);
    }

    #[test]
    fn refuses_a_function_it_cannot_follow() {
        // A kink inside a cell cannot be followed by a polynomial.
        let kinked = |y: f64| if y < 1.3 { 1.0 } else { 2.0 };
        assert!(OctaveTable::build(0, 1, kinked, kinked).is_none());
    }

    #[test]
    fn interpolation_is_exact_for_polynomials() {
        let nodes: [f64; 8] = std::array::from_fn(|k| k as f64 / 7.0);
        let values = nodes.map(|t| 1.0 - 2.0 * t + 3.0 * t * t * t);
        let c = interpolate(&nodes, &values);
        let expected = [1.0, -2.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0];
        for (found, want) in c.iter().zip(expected) {
            assert!((found - want).abs() < 1e-9, "{c:?}");
        }
    }
}
