//! Step-size selection: the PI (Lund-stabilised) controller of Hairer's DOPRI5 and
//! Hairer's initial-step heuristic (`HINIT`).
//!
//! This file deliberately does not know about breakpoints or events: the integrator
//! clips the proposed step to the next breakpoint and restarts the controller after
//! an event.

use super::dopri5::RungeKutta;
use super::options::Options;
use super::system::{HybridSystem, Mode};

/// The controller's verdict on one attempted step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum StepVerdict {
    /// Accept the step; try `next_step` next.
    Accept {
        /// Proposed size of the next step.
        next_step: f64,
    },
    /// Reject the step; retry from the same point with `retry_step`.
    Reject {
        /// Proposed size of the retried step.
        retry_step: f64,
    },
}

/// Hairer's step-size controller (`dopri5.f`, section IV.2 of Hairer & Wanner):
/// with `err` the error norm of the step,
///
/// ```text
/// fac = err^(1/5 − 0.75 β) / err_prev^β          (PI: Gustafsson / Lund stabilisation)
/// h_new = h / clamp(fac / safety, 1/step_factor_max, 1/step_factor_min)
/// ```
///
/// accepting when `err <= 1` (then `err_prev := max(err, 1e-4)`). A rejected step is
/// retried with `h / min(1/step_factor_min, err^(1/5 − 0.75 β) / safety)`, and the step
/// after a rejection may not grow.
#[derive(Clone, Debug)]
pub(super) struct StepController {
    /// `α = 1/5 − 0.75 β`.
    exponent: f64,
    beta: f64,
    safety: f64,
    factor_min: f64,
    factor_max: f64,
    /// `ln(max(err, 1e-4))` of the last accepted step.
    previous_log_error: f64,
    rejected_last: bool,
}

/// Hairer's starting value of the previous error norm (`FACOLD`).
#[cfg(test)]
const INITIAL_PREVIOUS_ERROR: f64 = 1e-4;

/// `ln(INITIAL_PREVIOUS_ERROR)`, written out: `f64::ln` is not a `const fn`, and calling it
/// on every accepted step cost a libm call per step.
const LN_INITIAL_PREVIOUS_ERROR: f64 = -9.210_340_371_976_182;

impl StepController {
    /// A controller with the constants of `options`, in its restarted state.
    pub(super) fn new(options: &Options) -> Self {
        StepController {
            exponent: 1.0 / options.method.error_order() - 0.75 * options.beta,
            beta: options.beta,
            safety: options.safety,
            factor_min: options.step_factor_min,
            factor_max: options.step_factor_max,
            previous_log_error: LN_INITIAL_PREVIOUS_ERROR,
            rejected_last: false,
        }
    }

    /// Forget the error history (after an event the solution is a new one).
    pub(super) fn restart(&mut self) {
        self.previous_log_error = LN_INITIAL_PREVIOUS_ERROR;
        self.rejected_last = false;
    }

    /// Judge a step of size `h` with squared error norm `error_squared` (finite,
    /// `>= 0`; the square saves a `sqrt` per step).
    pub(super) fn judge(&mut self, h: f64, error_squared: f64) -> StepVerdict {
        // Below 1e-300 the growth is clamped anyway; the floor keeps the logarithm
        // finite.
        let log_error = 0.5 * fast_ln(error_squared.max(1e-300));
        if error_squared <= 1.0 {
            // h_new = h / clamp(fac / safety, 1/factor_max, 1/factor_min) with
            // fac = err^α / err_prev^β, written as a product (no division).
            let exponent = self.beta * self.previous_log_error - self.exponent * log_error;
            let growth = (self.safety * fast_exp(exponent)).clamp(self.factor_min, self.factor_max);
            let mut next_step = h * growth;
            if self.rejected_last {
                next_step = next_step.min(h);
            }
            self.previous_log_error = log_error.max(LN_INITIAL_PREVIOUS_ERROR);
            self.rejected_last = false;
            StepVerdict::Accept { next_step }
        } else {
            // h / min(1/factor_min, err^α / safety), as a product.
            let shrink = (self.safety * fast_exp(-self.exponent * log_error)).max(self.factor_min);
            self.rejected_last = true;
            StepVerdict::Reject { retry_step: h * shrink }
        }
    }
}

/// Natural logarithm of a positive normal `x` to about 2e-6 absolute: exponent and
/// mantissa from the bits, the mantissa folded into `[√½, √2)`, and
/// `ln m = 2 atanh(t)`, `t = (m−1)/(m+1)`, from its series to `t⁵`.
///
/// The step-size controller evaluates a logarithm and an exponential per step, on
/// the dependency chain that ends each step: libm's pair, at full accuracy, cost
/// about a fifth of a breakpoint-bound run, and the controller needs a factor good
/// to 1e-5 at most. Being plain arithmetic, these are also bit-identical on every
/// platform.
#[inline]
fn fast_ln(x: f64) -> f64 {
    let bits = x.to_bits();
    let mut exponent = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut mantissa = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if mantissa > std::f64::consts::SQRT_2 {
        mantissa *= 0.5;
        exponent += 1;
    }
    let t = (mantissa - 1.0) / (mantissa + 1.0);
    let t2 = t * t;
    // |t| <= 0.172: the first omitted term, 2t⁷/7, is below 2e-6.
    let series = 1.0 + t2 * (1.0 / 3.0 + t2 * (1.0 / 5.0));
    exponent as f64 * std::f64::consts::LN_2 + 2.0 * t * series
}

/// `e^y` for `|y| <= 700` to 4e-6 relative: `y = k ln 2 + r` with
/// `|r| <= ln2/2`, `e^r` by its Taylor polynomial to `r⁵` (in two halves that are
/// evaluated in parallel), `2^k` from the bits. See [`fast_ln`] for why.
#[inline]
fn fast_exp(y: f64) -> f64 {
    let y = y.clamp(-700.0, 700.0);
    let scaled = y * std::f64::consts::LOG2_E;
    // Round half away from zero without a libm call (truncation toward zero).
    let k = if scaled >= 0.0 { (scaled + 0.5) as i64 } else { (scaled - 0.5) as i64 };
    let r = y - k as f64 * std::f64::consts::LN_2;
    let r2 = r * r;
    let low = 1.0 + r + 0.5 * r2;
    let high = r2 * r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0)));
    // `|k| <= 1010`, so the biased exponent stays in the normal range.
    (low + high) * f64::from_bits(((k + 1023) as u64) << 52)
}

/// Hairer's initial-step heuristic (`HINIT` of `dopri5.f`, with RMS norms): with
/// `d0 = ‖y‖`, `d1 = ‖f(t, y)‖` (weighted by `atol + rtol|y|`), `h0 = 0.01 d0/d1`
/// (`1e-6` if either is tiny), one explicit Euler step of `h0` gives
/// `d2 = ‖f(t+h0, y1) − f(t, y)‖ / h0`, and
/// `h = min(100 h0, (0.01 / max(d1, d2))^(1/5), max_step)`.
///
/// Expects `rk.k[0] = f(t, y)`; uses one right-hand-side evaluation (counted by the
/// caller) and the step's scratch buffers.
pub(super) fn initial_step<S: HybridSystem>(
    system: &mut S,
    rk: &mut RungeKutta,
    t: f64,
    mode: &Mode,
    max_step: f64,
) -> f64 {
    let n = rk.y.len();
    if n == 0 {
        return max_step.min(1.0);
    }
    let inverse_n = 1.0 / n as f64;
    let (y, k1, euler_state, euler_derivative, atol, rtol) = rk.scratch();
    let scale = |i: usize| atol[i] + rtol[i] * y[i].abs();
    let mut norm_state = 0.0;
    let mut norm_derivative = 0.0;
    for i in 0..n {
        norm_state += (y[i] / scale(i)).powi(2);
        norm_derivative += (k1[i] / scale(i)).powi(2);
    }
    let norm_state = (norm_state * inverse_n).sqrt();
    let norm_derivative = (norm_derivative * inverse_n).sqrt();
    let h0 = if norm_state <= 1e-5 || norm_derivative <= 1e-5 {
        1e-6
    } else {
        0.01 * norm_state / norm_derivative
    };
    let h0 = h0.min(max_step);

    for i in 0..n {
        euler_state[i] = y[i] + h0 * k1[i];
    }
    system.rhs(t + h0, euler_state, mode, euler_derivative);
    let mut norm_difference = 0.0;
    for i in 0..n {
        norm_difference += ((euler_derivative[i] - k1[i]) / scale(i)).powi(2);
    }
    let second_derivative = (norm_difference * inverse_n).sqrt() / h0;
    let larger = second_derivative.max(norm_derivative);
    let h1 = if larger <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / larger).powf(0.2) };
    let h = (100.0 * h0).min(h1).min(max_step);
    // A non-finite derivative at the Euler point makes `h` NaN; fall back to `h0` so
    // that the first real step reports the non-finite value with its full context.
    if h.is_finite() && h > 0.0 { h } else { h0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_ln_and_exp_match_libm() {
        let sqrt_2 = std::f64::consts::SQRT_2;
        let mut x = 1e-300;
        while x < 1e300 {
            // Either side of the fold at √2, and across the mantissa range.
            for scale in [1.0, 1.37, sqrt_2 * (1.0 - 1e-15), sqrt_2 * (1.0 + 1e-15), 1.99] {
                let value = x * scale;
                assert!((fast_ln(value) - value.ln()).abs() < 2e-6, "ln {value}");
            }
            x *= 10.0;
        }
        let mut y = -60.0;
        while y <= 60.0 {
            assert!((fast_exp(y) / y.exp() - 1.0).abs() < 4e-6, "exp {y}");
            y += 0.0137;
        }
        assert_eq!(fast_exp(0.0), 1.0);
    }

    /// Hairer's formula evaluated with libm.
    fn reference_growth(options: &Options, error_squared: f64, previous_error: f64) -> f64 {
        let alpha = 0.2 - 0.75 * options.beta;
        let fac = error_squared.sqrt().powf(alpha) / previous_error.powf(options.beta);
        1.0 / (fac / options.safety).clamp(1.0 / options.step_factor_max, 1.0 / options.step_factor_min)
    }

    #[test]
    fn accepted_steps_follow_hairers_formula() {
        let options = Options::default();
        for previous_error in [1e-4f64, 1e-3, 0.1, 0.9] {
            let mut error_squared = 1e-30;
            while error_squared <= 1.0 {
                let mut controller = StepController::new(&options);
                controller.previous_log_error = previous_error.ln();
                let StepVerdict::Accept { next_step } = controller.judge(1.0, error_squared) else {
                    panic!("err <= 1 must be accepted");
                };
                let expected = reference_growth(&options, error_squared, previous_error);
                assert!(
                    (next_step / expected - 1.0).abs() < 1e-5,
                    "{error_squared:e}, {previous_error}: {next_step} vs {expected}"
                );
                error_squared *= 1.7;
            }
        }
    }

    #[test]
    fn zero_error_grows_by_the_maximum_factor() {
        let mut controller = StepController::new(&Options::default());
        assert_eq!(controller.judge(1e-3, 0.0), StepVerdict::Accept { next_step: 1e-2 });
    }

    #[test]
    fn large_error_shrinks_by_at_most_the_minimum_factor() {
        let mut controller = StepController::new(&Options::default());
        assert_eq!(controller.judge(1.0, 1e24), StepVerdict::Reject { retry_step: 0.2 });
    }

    #[test]
    fn step_after_rejection_does_not_grow() {
        let mut controller = StepController::new(&Options::default());
        assert!(matches!(controller.judge(1.0, 4.0), StepVerdict::Reject { .. }));
        assert_eq!(controller.judge(0.5, 1e-16), StepVerdict::Accept { next_step: 0.5 });
    }

    #[test]
    fn rejection_follows_hairers_formula() {
        // err = 2: h / min(5, 2^α / 0.9).
        let options = Options::default();
        let mut controller = StepController::new(&options);
        let StepVerdict::Reject { retry_step } = controller.judge(1.0, 4.0) else {
            panic!("err = 2 must be rejected");
        };
        let expected = 1.0 / 5f64.min(2f64.powf(0.2 - 0.75 * options.beta) / options.safety);
        assert!((retry_step / expected - 1.0).abs() < 1e-5, "{retry_step} vs {expected}");
    }
}

#[cfg(test)]
mod constant_tests {
    use super::*;

    #[test]
    fn the_written_out_logarithm_is_the_logarithm() {
        assert_eq!(LN_INITIAL_PREVIOUS_ERROR, INITIAL_PREVIOUS_ERROR.ln());
    }
}
