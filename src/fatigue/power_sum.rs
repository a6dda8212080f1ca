//! The inverse of a sum of two powers, `A·x^p + B·x^q = y` for `x > 0`: the one
//! nonlinear equation behind Neuber's rule on the Ramberg–Osgood curve
//! (`σ²/E + K'^(−1/n')·σ^(1+1/n') = σe²/E`), the Coffin–Manson–Basquin life
//! (`(σ'f/E)(2N)^b + ε'f(2N)^c = εa`) and the Smith–Watson–Topper life.
//!
//! With `x = λ·t`, `λ = (A/B)^(1/(q−p))`, `K = A·λ^p`, every such equation becomes the
//! unit equation `t^p + t^q = y/K`, whose solution in logarithms, `w(z) = ln t` for
//! `z = ln(y/K)`, depends on the exponents only. Two solvers of the unit equation:
//!
//! - a safeguarded Newton iteration on `F(w) = ln(e^(pw) + e^(qw)) − z`, which is
//!   increasing and convex, started from an upper bound so it converges monotonically
//!   and never leaves its bracket (the reference, and the fallback);
//! - a table of quintic Hermite pieces of `w(z)` (values and first and second derivatives,
//!   all exact, at the nodes), built once per pair of exponents, with node spacing halved
//!   until the error at every interval midpoint is below [`TABLE_TOLERANCE`] against the
//!   Newton solution. Outside the table the solution is the straight asymptote `z/p` or
//!   `z/q`, exact to rounding there. One table look-up costs a few multiplications
//!   instead of about five iterations with an exponential and a logarithm each.
//!
//! Everything is in logarithms (`ln x`, `ln y`), so no intermediate overflows for any
//! finite input. This file does not know what the equations mean; callers do.

/// Largest error of the table in `w = ln t` (so the relative error of `x`) that the
/// table build accepts, checked at every interval midpoint against Newton.
pub(crate) const TABLE_TOLERANCE: f64 = 2e-11;

/// The unit equation is solved with the table over `|w| ≤ ASYMPTOTE_SPAN / (q − p)`;
/// beyond it the smaller term is below `e^−39 ≈ 1e-17` of the larger.
const ASYMPTOTE_SPAN: f64 = 39.0;

/// Most intervals a table may have before the build gives up and uses Newton.
const MAX_TABLE_INTERVALS: usize = 1 << 16;

/// `ln(1 + e^x)` without overflow.
#[inline]
fn softplus(x: f64) -> f64 {
    if x > 0.0 { x + (-x).exp().ln_1p() } else { x.exp().ln_1p() }
}

/// The logistic function `1 / (1 + e^(−x))` without overflow.
#[inline]
fn logistic(x: f64) -> f64 {
    if x >= 0.0 {
        1.0 / (1.0 + (-x).exp())
    } else {
        let e = x.exp();
        e / (1.0 + e)
    }
}

/// `ln(e^a + e^b)` without overflow.
#[inline]
fn log_add_exp(a: f64, b: f64) -> f64 {
    let (high, low) = if a > b { (a, b) } else { (b, a) };
    if low == f64::NEG_INFINITY {
        return high;
    }
    high + (low - high).exp().ln_1p()
}

/// The unit equation `e^(pw) + e^(qw) = e^z`, `0 < p < q`, and its two solvers.
#[derive(Clone, Debug)]
struct UnitEquation {
    p: f64,
    q: f64,
    /// The table, or `None` if the exponents are too close for one to be practical.
    table: Option<UnitTable>,
}

/// Quintic pieces of `w(z)` on a uniform grid of `z`.
#[derive(Clone, Debug)]
struct UnitTable {
    z_low: f64,
    z_high: f64,
    inverse_step: f64,
    /// Coefficients of `w` as a polynomial in the local coordinate `s ∈ [0, 1)`.
    pieces: Vec<[f64; 6]>,
}

impl UnitEquation {
    /// The equation for exponents `0 < p < q`; builds the table if `with_table`.
    fn new(p: f64, q: f64, with_table: bool) -> Self {
        let mut equation = UnitEquation { p, q, table: None };
        if with_table {
            equation.table = equation.build_table();
        }
        equation
    }

    /// `F(w) = ln(e^(pw) + e^(qw))`.
    #[inline]
    fn log_sum(&self, w: f64) -> f64 {
        self.p * w + softplus((self.q - self.p) * w)
    }

    /// `F'(w)`, between `p` and `q`.
    #[inline]
    fn log_sum_slope(&self, w: f64) -> f64 {
        self.p + (self.q - self.p) * logistic((self.q - self.p) * w)
    }

    /// Safeguarded Newton solution `w` of `F(w) = z`.
    fn solve_newton(&self, z: f64) -> f64 {
        let (p, q) = (self.p, self.q);
        // Each term alone reaching e^z bounds w above; each reaching e^z / 2 below.
        let mut high = (z / p).min(z / q);
        let shifted = z - std::f64::consts::LN_2;
        let mut low = (shifted / p).min(shifted / q);
        let mut w = high;
        for _ in 0..200 {
            let residual = self.log_sum(w) - z;
            if residual == 0.0 {
                return w;
            }
            if residual > 0.0 {
                high = w;
            } else {
                low = w;
            }
            let mut next = w - residual / self.log_sum_slope(w);
            if !(next > low && next < high) {
                // Rounding pushed the step out of the bracket: bisect instead.
                next = 0.5 * (low + high);
            }
            if (next - w).abs() <= 2.0 * f64::EPSILON * w.abs().max(1.0) {
                return next;
            }
            w = next;
        }
        w
    }

    /// `w(z)`, its first and second derivatives, for the Hermite pieces.
    fn solution_with_derivatives(&self, z: f64) -> [f64; 3] {
        let w = self.solve_newton(z);
        let spread = self.q - self.p;
        let sigma = logistic(spread * w);
        let slope = 1.0 / (self.p + spread * sigma);
        // w'' = −F''(w)·w'^3 with F'' = (q − p)²·σ(1 − σ).
        let curvature = -spread * spread * sigma * (1.0 - sigma) * slope * slope * slope;
        [w, slope, curvature]
    }

    /// Builds the table, refining until the midpoint error is below the tolerance.
    fn build_table(&self) -> Option<UnitTable> {
        let span = ASYMPTOTE_SPAN / (self.q - self.p);
        let z_low = self.log_sum(-span);
        let z_high = self.log_sum(span);
        // The error scales with the largest slope 1/p; start near the size that usually
        // suffices, then refine.
        let mut n_intervals = (((z_high - z_low) / (0.5 * self.p)).ceil() as usize).max(64);
        while n_intervals <= MAX_TABLE_INTERVALS {
            let table = self.table_with(z_low, z_high, n_intervals);
            let step = (z_high - z_low) / n_intervals as f64;
            let worst = (0..n_intervals)
                .map(|i| {
                    let z = z_low + (i as f64 + 0.5) * step;
                    (table.evaluate(z, self.p, self.q) - self.solve_newton(z)).abs()
                })
                .fold(0.0, f64::max);
            if worst <= TABLE_TOLERANCE {
                return Some(table);
            }
            n_intervals *= 2;
        }
        None
    }

    /// A table with `n_intervals` equal intervals over `[z_low, z_high]`.
    fn table_with(&self, z_low: f64, z_high: f64, n_intervals: usize) -> UnitTable {
        let step = (z_high - z_low) / n_intervals as f64;
        let nodes: Vec<[f64; 3]> =
            (0..=n_intervals).map(|i| self.solution_with_derivatives(z_low + i as f64 * step)).collect();
        let pieces = nodes
            .windows(2)
            .map(|pair| {
                let [w0, slope0, curvature0] = pair[0];
                let [w1, slope1, curvature1] = pair[1];
                // Quintic Hermite in s = (z − z_i)/step, derivatives scaled to s.
                let (d0, d1) = (slope0 * step, slope1 * step);
                let (c0, c1) = (curvature0 * step * step, curvature1 * step * step);
                let rise = w1 - w0;
                [
                    w0,
                    d0,
                    0.5 * c0,
                    10.0 * rise - 6.0 * d0 - 4.0 * d1 - 1.5 * c0 + 0.5 * c1,
                    -15.0 * rise + 8.0 * d0 + 7.0 * d1 + 1.5 * c0 - c1,
                    6.0 * rise - 3.0 * d0 - 3.0 * d1 - 0.5 * c0 + 0.5 * c1,
                ]
            })
            .collect();
        UnitTable { z_low, z_high, inverse_step: n_intervals as f64 / (z_high - z_low), pieces }
    }

    /// `w(z)`: from the table if there is one, else by Newton.
    #[inline]
    fn solve(&self, z: f64) -> f64 {
        match &self.table {
            Some(table) => table.evaluate(z, self.p, self.q),
            None => self.solve_newton(z),
        }
    }
}

impl UnitTable {
    /// `w(z)` from the pieces, or the asymptote outside them.
    #[inline]
    fn evaluate(&self, z: f64, p: f64, q: f64) -> f64 {
        if z <= self.z_low {
            return z / p;
        }
        if z >= self.z_high {
            return z / q;
        }
        let position = (z - self.z_low) * self.inverse_step;
        // Rounding may put z_high − ε at the last index + 1; clamp to the last piece.
        let index = (position as usize).min(self.pieces.len() - 1);
        let s = position - index as f64;
        let c = &self.pieces[index];
        c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))))
    }
}

/// The change of variable that turns `A·x^a + B·x^b = y` into the unit equation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Scaling {
    /// `ln λ`, with `x = λ t`.
    ln_lambda: f64,
    /// `ln K`, with `t^p + t^q = y / K`.
    ln_scale: f64,
}

/// Which solver of the unit equation to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Solver {
    /// The table (Newton where there is none).
    Table,
    /// Newton always: the reference.
    Newton,
}

/// The equation `A·x^a + B·x^b = y` for fixed exponents `a, b > 0`, solvable for many
/// coefficients and right-hand sides.
#[derive(Clone, Debug)]
pub(crate) struct PowerSum {
    /// Whether the first term has the larger exponent (so the terms are swapped).
    swapped: bool,
    /// The smaller exponent, `p`.
    low_exponent: f64,
    /// The larger exponent, `q`; equal to `p` in the degenerate case.
    high_exponent: f64,
    /// `1 / (q − p)` (0 in the degenerate case).
    inverse_spread: f64,
    /// The unit equation, or `None` when the exponents are equal.
    unit: Option<UnitEquation>,
}

impl PowerSum {
    /// The equation with exponents `first_exponent` (of `A`) and `second_exponent` (of
    /// `B`), both finite and > 0, with a table for fast solves.
    pub(crate) fn new(first_exponent: f64, second_exponent: f64) -> Self {
        PowerSum::build(first_exponent, second_exponent, true)
    }

    /// The same equation without a table: cheap to make, every solve by Newton.
    pub(crate) fn newton_only(first_exponent: f64, second_exponent: f64) -> Self {
        PowerSum::build(first_exponent, second_exponent, false)
    }

    fn build(first_exponent: f64, second_exponent: f64, with_table: bool) -> Self {
        let swapped = first_exponent > second_exponent;
        let (low_exponent, high_exponent) =
            if swapped { (second_exponent, first_exponent) } else { (first_exponent, second_exponent) };
        let unit = if high_exponent > low_exponent {
            Some(UnitEquation::new(low_exponent, high_exponent, with_table))
        } else {
            None
        };
        let inverse_spread = if unit.is_some() { 1.0 / (high_exponent - low_exponent) } else { 0.0 };
        PowerSum { swapped, low_exponent, high_exponent, inverse_spread, unit }
    }

    /// The change of variable `x = λ t` for the coefficients `A = e^ln_first`,
    /// `B = e^ln_second` (both finite): compute once when the coefficients are fixed.
    #[inline]
    pub(crate) fn scaling(&self, ln_first: f64, ln_second: f64) -> Scaling {
        let (ln_low, ln_high) = if self.swapped { (ln_second, ln_first) } else { (ln_first, ln_second) };
        match &self.unit {
            // Equal exponents: (A + B) x^p = y, so ln x = (ln y − ln(A + B)) / p.
            None => Scaling { ln_lambda: 0.0, ln_scale: log_add_exp(ln_low, ln_high) },
            Some(_) => {
                // A λ^p = B λ^q = K turns the equation into t^p + t^q = y/K.
                let ln_lambda = (ln_low - ln_high) * self.inverse_spread;
                Scaling { ln_lambda, ln_scale: ln_low + self.low_exponent * ln_lambda }
            }
        }
    }

    /// `ln x` solving `A·x^a + B·x^b = y` with the coefficients of `scaling`, given
    /// `ln y` (`−∞` gives `−∞`, `+∞` gives `+∞`).
    #[inline]
    pub(crate) fn ln_root_scaled(&self, scaling: &Scaling, ln_target: f64, solver: Solver) -> f64 {
        let z = ln_target - scaling.ln_scale;
        if !z.is_finite() {
            // y = 0 or y = ∞: the root is 0 or ∞, whatever the solver.
            return z;
        }
        let w = match (&self.unit, solver) {
            (None, _) => z / self.low_exponent,
            (Some(unit), Solver::Table) => unit.solve(z),
            (Some(unit), Solver::Newton) => unit.solve_newton(z),
        };
        scaling.ln_lambda + w
    }

    /// `ln x` solving `A·x^a + B·x^b = y`, given `ln A`, `ln B` (finite) and `ln y`.
    #[inline]
    pub(crate) fn ln_root(&self, ln_first: f64, ln_second: f64, ln_target: f64, solver: Solver) -> f64 {
        let scaling = self.scaling(ln_first, ln_second);
        self.ln_root_scaled(&scaling, ln_target, solver)
    }

    /// `ln x` solving `B·x^b = y` alone (the first coefficient is zero).
    #[inline]
    pub(crate) fn ln_root_second_only(&self, ln_second: f64, ln_target: f64) -> f64 {
        let exponent = if self.swapped { self.low_exponent } else { self.high_exponent };
        (ln_target - ln_second) / exponent
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Residual of `A x^a + B x^b = y` relative to y, evaluated directly.
    fn relative_residual(a: f64, ea: f64, b: f64, eb: f64, y: f64, ln_x: f64) -> f64 {
        let x = ln_x.exp();
        (a * x.powf(ea) + b * x.powf(eb) - y).abs() / y
    }

    #[test]
    fn newton_solves_the_equation_to_rounding() {
        for (ea, eb) in [(2.0, 1.0 + 1.0 / 0.15), (0.087, 0.58), (0.58, 0.087), (0.156, 0.698)] {
            let equation = PowerSum::new(ea, eb);
            for &(a, b) in &[(1.0 / 210e9, 1e-60), (2.1e-3, 0.59), (1.4, 290.0)] {
                for k in -40..=40 {
                    let y = 10f64.powf(k as f64 * 0.25);
                    let ln_x = equation.ln_root(f64::ln(a), f64::ln(b), y.ln(), Solver::Newton);
                    assert!(
                        relative_residual(a, ea, b, eb, y, ln_x) < 1e-12,
                        "exponents {ea} {eb}, coefficients {a} {b}, y = {y}"
                    );
                }
            }
        }
    }

    #[test]
    fn table_agrees_with_newton_over_a_dense_sweep() {
        // The exponent pairs of UML steel and aluminium (Neuber, Coffin–Manson–Basquin,
        // SWT), the FatPy material, and two extremes.
        let pairs = [
            (2.0, 1.0 + 1.0 / 0.15),
            (2.0, 1.0 + 1.0 / 0.11),
            (0.087, 0.58),
            (0.174, 0.667),
            (0.095, 0.69),
            (0.078, 0.62),
            (0.156, 0.698),
            (0.03, 1.2),
            (0.4, 0.45),
        ];
        for (p, q) in pairs {
            let unit = UnitEquation::new(p, q, true);
            assert!(unit.table.is_some(), "no table for {p} {q}");
            let mut worst: f64 = 0.0;
            for k in 0..200_001 {
                let z = -60.0 + k as f64 * 6e-4;
                let error = (unit.solve(z) - unit.solve_newton(z)).abs();
                worst = worst.max(error);
            }
            // REQUIREMENT (brief): within 1e-6 relative of Newton; the build aims at 2e-11.
            assert!(worst < 1e-10, "exponents {p} {q}: worst ln error {worst:e}");
        }
    }

    #[test]
    fn equal_exponents_have_a_closed_form() {
        let equation = PowerSum::new(0.5, 0.5);
        let ln_x = equation.ln_root(0.0, 0.0, 2f64.ln(), Solver::Table);
        // 2 x^0.5 = 2 → x = 1.
        assert!(ln_x.abs() < 1e-15);
    }

    #[test]
    fn zero_and_infinite_targets_give_zero_and_infinite_roots() {
        let equation = PowerSum::new(0.087, 0.58);
        assert_eq!(equation.ln_root(0.0, 0.0, f64::NEG_INFINITY, Solver::Table), f64::NEG_INFINITY);
        assert_eq!(equation.ln_root(0.0, 0.0, f64::INFINITY, Solver::Table), f64::INFINITY);
        // B x^b = y alone, second exponent 0.58.
        let ln_x = equation.ln_root_second_only(0.0, 0.58f64 * 3.0);
        assert!((ln_x - 3.0).abs() < 1e-15);
    }

    #[test]
    fn helpers_do_not_overflow() {
        assert_eq!(softplus(1000.0), 1000.0);
        assert_eq!(softplus(-1000.0), 0.0);
        assert_eq!(logistic(-1000.0), 0.0);
        assert_eq!(logistic(1000.0), 1.0);
        assert!((log_add_exp(1000.0, 1000.0) - (1000.0 + std::f64::consts::LN_2)).abs() < 1e-12);
        assert_eq!(log_add_exp(f64::NEG_INFINITY, 3.0), 3.0);
    }
}
