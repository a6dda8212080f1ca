//! One step of Rodas4, Hairer and Wanner's L-stable Rosenbrock method of order 4 with an
//! embedded solution of order 3, and its continuous extension of order 3 (dense output).
//!
//! A Rosenbrock method is linearly implicit: each step solves six linear systems with the
//! one matrix `E = I/(γh) − J`, where `J = ∂f/∂y` at the step's start, instead of iterating
//! a nonlinear one. It is L-stable (its stability function vanishes at infinity), so a step
//! is limited by the accuracy asked, not by the system's fastest motion: a column of stiff
//! springs that forces an explicit method's step down with its highest frequency is
//! integrated in steps the slow motion sets.
//!
//! The coefficients are those of `rodas.f` (E. Hairer and G. Wanner, *Solving Ordinary
//! Differential Equations II*, 2nd ed., §IV.7, method "RODAS", METH = 1), in its
//! transformed form: with the increments `U_i`,
//!
//! ```text
//! E U_i = f(t + c_i h, y + Σ_{j<i} a_ij U_j) + Σ_{j<i} (c_ij / h) U_j + h d_i ∂f/∂t
//! y_new = y + Σ a_6j U_j + U_5 + U_6          (stiffly accurate: y_new is the last stage)
//! error = U_6                                 (the embedded 3rd-order solution's distance)
//! y(t + θh) = (1 − θ) y + θ (y_new + (1 − θ)(w_1 + θ w_2)),   w_k = Σ_{j≤5} h_kj U_j
//! ```
//!
//! `tests` checks them independently: the order of the step on a nonlinear, non-autonomous
//! problem with a closed form (the error falls 16-fold when the step halves), the order of the
//! dense output, the stability function at infinity (`y' = λy`, `λh → −∞`: the step returns
//! `≈ 0`), and the embedded solution's order.
//!
//! The Jacobian comes from the system when it gives its pattern and values
//! ([`HybridSystem::jacobian_pattern`](super::HybridSystem::jacobian_pattern)), else from
//! forward differences of the right-hand side (one evaluation per state, Hairer's increment
//! `√(ε max(10⁻⁵, |y_j|))`); `∂f/∂t` always from one forward difference in `t` (a step never
//! crosses a breakpoint, so the difference stays on the step's own side of a kink in the
//! inputs). The matrix is built, factorised and solved with by `linear.rs`: its kinematic
//! rows eliminated, the rest banded, sparse or dense, and its factors kept while the matrix
//! is the same.
//!
//! This file deliberately knows nothing of events, breakpoints or step-size control, as
//! `dopri5` does not.

use super::linear::Linear;
use super::system::{HybridSystem, Mode};

/// The diagonal `γ` of the method.
const GAMMA: f64 = 0.25;

/// Stage times `c_i` (stages 5 and 6 are at the step's end).
const C2: f64 = 0.386;
const C3: f64 = 0.21;
const C4: f64 = 0.63;

/// Weights of `h ∂f/∂t` per stage (`d_5 = d_6 = 0`).
const D: [f64; 4] = [0.25, -0.1043, 0.1035, -0.0362];

/// Stage couplings `a_ij` (rows 2 to 5; row 6 is row 5 plus `U_5`).
const A21: f64 = 1.544;
const A31: f64 = 0.946_678_528_081_582_6;
const A32: f64 = 0.255_701_169_898_328_4;
const A41: f64 = 3.314_825_187_068_521;
const A42: f64 = 2.896_124_015_972_201;
const A43: f64 = 0.998_641_913_997_781_7;
const A51: f64 = 1.221_224_509_226_641;
const A52: f64 = 6.019_134_481_288_629;
const A53: f64 = 12.537_083_329_320_87;
const A54: f64 = -0.687_886_036_105_895;

/// Increment couplings `c_ij` (divided by `h` in the step).
const C21: f64 = -5.6688;
const C31: f64 = -2.430_093_356_833_875;
const C32: f64 = -0.206_359_915_709_191_5;
const C41: f64 = -0.107_352_905_815_137_5;
const C42: f64 = -9.594_562_251_023_355;
const C43: f64 = -20.470_286_148_096_16;
const C51: f64 = 7.496_443_313_967_647;
const C52: f64 = -10.246_804_314_643_52;
const C53: f64 = -33.999_903_528_199_05;
const C54: f64 = 11.708_908_932_061_6;
const C61: f64 = 8.083_246_795_921_522;
const C62: f64 = -7.981_132_988_064_893;
const C63: f64 = -31.521_594_328_743_71;
const C64: f64 = 16.319_305_431_231_36;
const C65: f64 = -6.058_818_238_834_054;

/// Dense-output weights `h_kj` of the increments `U_1..U_5`.
const H1: [f64; 5] = [
    10.126_235_083_445_86,
    -7.487_995_877_610_167,
    -34.800_918_615_557_47,
    -7.992_771_707_568_823,
    1.025_137_723_295_662,
];
const H2: [f64; 5] = [
    -0.676_280_339_280_125_3,
    6.087_714_651_680_015,
    16.430_843_208_924_78,
    24.767_225_114_183_86,
    -6.594_389_125_716_872,
];

/// Right-hand-side evaluations of one step besides the Jacobian's: stages 2 to 5 (the first
/// is the derivative at the start, which the step is given), the embedded stage, the time
/// difference and the derivative at the step's end.
pub(super) const RHS_PER_STEP: u64 = 7;

/// What a step cost beyond its right-hand sides, for the statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct StepCost {
    /// Right-hand-side evaluations, the Jacobian's differences included.
    pub(super) rhs_evaluations: u64,
    /// Whether the Jacobian came from the system (`false`: from differences).
    pub(super) jacobian_from_system: bool,
    /// Whether the step factorised its matrix (`false`: it reused the last factors).
    pub(super) factorised: bool,
}

/// The buffers of one Rodas4 step that a Runge–Kutta step does not have.
#[derive(Clone, Debug, Default)]
pub(super) struct Rosenbrock {
    linear: Linear,
    /// `∂f/∂t` at the step's start.
    time_derivative: Vec<f64>,
    /// The increments `U_1..U_6`.
    increments: [Vec<f64>; 6],
    /// The derivative at a later time, for `∂f/∂t`.
    later_rate: Vec<f64>,
}

/// The step's vectors that the explicit method shares: `y`, `y_new`, the derivative at the
/// start `f0`, the derivative at the end `f_end` (written), a stage buffer and its
/// derivative, the two dense-output vectors (written), and the tolerances.
pub(super) struct Shared<'a> {
    pub(super) y: &'a [f64],
    pub(super) y_new: &'a mut [f64],
    pub(super) f0: &'a [f64],
    pub(super) f_end: &'a mut [f64],
    pub(super) stage: &'a mut [f64],
    pub(super) stage_rate: &'a mut [f64],
    pub(super) dense: [&'a mut [f64]; 2],
    pub(super) absolute_tolerance: &'a [f64],
    pub(super) relative_tolerance: &'a [f64],
}

impl Rosenbrock {
    /// Size the vectors for `n` states (allocates only when growing).
    pub(super) fn resize(&mut self, n: usize) {
        for buffer in self.increments.iter_mut().chain([&mut self.time_derivative, &mut self.later_rate]) {
            buffer.resize(n, 0.0);
        }
    }

    /// Choose how `E` is stored and factorised for `system` (`linear.rs`).
    pub(super) fn prepare<S: HybridSystem>(&mut self, system: &S) {
        self.linear.prepare(system.n_states(), system.jacobian_pattern());
    }

    /// How `E` is stored: `"banded"`, `"sparse"` or `"dense"`.
    pub(super) fn storage_name(&self) -> &'static str {
        self.linear.storage_name()
    }

    /// Take one step of size `h` from `(t, y)` to `t_new`, writing `y_new`, the derivative
    /// at `(t_new, y_new)` and the dense output's vectors. Returns the *square* of the RMS
    /// error norm (as [`RungeKutta::attempt_step`](super::dopri5::RungeKutta::attempt_step)
    /// does; NaN when a stage is not finite, or when `E` is singular) and the step's cost.
    pub(super) fn attempt_step<S: HybridSystem>(
        &mut self,
        system: &mut S,
        t: f64,
        h: f64,
        t_new: f64,
        mode: &Mode,
        v: Shared<'_>,
    ) -> (f64, StepCost) {
        let n = v.y.len();
        if n == 0 {
            return (0.0, StepCost::default());
        }
        let linearisation = self.linear.linearise(system, (t, v.y, v.f0), mode, 1.0 / (GAMMA * h));
        let cost = StepCost {
            rhs_evaluations: linearisation.rhs_evaluations + RHS_PER_STEP,
            jacobian_from_system: linearisation.jacobian_from_system,
            factorised: linearisation.factorised,
        };
        if linearisation.singular {
            return (f64::NAN, cost);
        }
        self.difference_time(system, t, v.y, v.f0, mode);
        let inverse_h = 1.0 / h;
        let linear = &mut self.linear;
        let fx = &self.time_derivative[..n];
        let [u1, u2, u3, u4, u5, u6] = &mut self.increments;
        let (u1, u2, u3, u4, u5, u6) =
            (&mut u1[..n], &mut u2[..n], &mut u3[..n], &mut u4[..n], &mut u5[..n], &mut u6[..n]);
        let (y, f0) = (&v.y[..n], &v.f0[..n]);
        let (stage, rate) = (&mut v.stage[..n], &mut v.stage_rate[..n]);

        // Stage 1.
        for i in 0..n {
            u1[i] = f0[i] + h * D[0] * fx[i];
        }
        linear.solve(u1);
        // Stage 2.
        for i in 0..n {
            stage[i] = y[i] + A21 * u1[i];
        }
        system.rhs(t + C2 * h, stage, mode, rate);
        for i in 0..n {
            u2[i] = rate[i] + inverse_h * (C21 * u1[i]) + h * D[1] * fx[i];
        }
        linear.solve(u2);
        // Stage 3.
        for i in 0..n {
            stage[i] = y[i] + A31 * u1[i] + A32 * u2[i];
        }
        system.rhs(t + C3 * h, stage, mode, rate);
        for i in 0..n {
            u3[i] = rate[i] + inverse_h * (C31 * u1[i] + C32 * u2[i]) + h * D[2] * fx[i];
        }
        linear.solve(u3);
        // Stage 4.
        for i in 0..n {
            stage[i] = y[i] + A41 * u1[i] + A42 * u2[i] + A43 * u3[i];
        }
        system.rhs(t + C4 * h, stage, mode, rate);
        for i in 0..n {
            u4[i] = rate[i] + inverse_h * (C41 * u1[i] + C42 * u2[i] + C43 * u3[i]) + h * D[3] * fx[i];
        }
        linear.solve(u4);
        // Stage 5, at the step's end.
        for i in 0..n {
            stage[i] = y[i] + A51 * u1[i] + A52 * u2[i] + A53 * u3[i] + A54 * u4[i];
        }
        system.rhs(t_new, stage, mode, rate);
        for i in 0..n {
            u5[i] = rate[i] + inverse_h * (C51 * u1[i] + C52 * u2[i] + C53 * u3[i] + C54 * u4[i]);
        }
        linear.solve(u5);
        // Stage 6, the embedded solution, at the step's end.
        for i in 0..n {
            stage[i] += u5[i];
        }
        system.rhs(t_new, stage, mode, rate);
        for i in 0..n {
            u6[i] =
                rate[i] + inverse_h * (C61 * u1[i] + C62 * u2[i] + C63 * u3[i] + C64 * u4[i] + C65 * u5[i]);
        }
        linear.solve(u6);

        let y_new = &mut v.y_new[..n];
        let (atol, rtol) = (&v.absolute_tolerance[..n], &v.relative_tolerance[..n]);
        let mut sum = 0.0;
        for i in 0..n {
            y_new[i] = stage[i] + u6[i];
            let scale = atol[i] + rtol[i] * y[i].abs().max(y_new[i].abs());
            let ratio = u6[i] / scale;
            sum += ratio * ratio + y_new[i] * 0.0;
        }
        let [w1, w2] = v.dense;
        let (w1, w2) = (&mut w1[..n], &mut w2[..n]);
        for i in 0..n {
            let u = [u1[i], u2[i], u3[i], u4[i], u5[i]];
            w1[i] = (0..5).map(|j| H1[j] * u[j]).sum();
            w2[i] = (0..5).map(|j| H2[j] * u[j]).sum();
        }
        system.rhs(t_new, y_new, mode, v.f_end);
        (sum / n as f64, cost)
    }

    /// `∂f/∂t` by a forward difference.
    fn difference_time<S: HybridSystem>(
        &mut self,
        system: &mut S,
        t: f64,
        y: &[f64],
        f0: &[f64],
        mode: &Mode,
    ) {
        let delta = (f64::EPSILON * t.abs().max(1e-5)).sqrt();
        let later = t + delta;
        let delta = later - t;
        system.rhs(later, y, mode, &mut self.later_rate);
        for (out, (late, now)) in self.time_derivative.iter_mut().zip(self.later_rate.iter().zip(f0)) {
            *out = (late - now) / delta;
        }
    }

    /// The state with the largest weighted error in the last step (cold path).
    pub(super) fn largest_error_index(&self, y: &[f64], y_new: &[f64], atol: &[f64], rtol: &[f64]) -> usize {
        let mut largest = (0, f64::NEG_INFINITY);
        for (i, error) in self.increments[5].iter().enumerate() {
            let ratio = (error / (atol[i] + rtol[i] * y[i].abs().max(y_new[i].abs()))).abs();
            if ratio > largest.1 {
                largest = (i, ratio);
            }
        }
        largest.0
    }
}

/// `out = (1 − θ) y + θ (y_new + (1 − θ)(w_1 + θ w_2))`: the dense output at `θ ∈ [0, 1]`,
/// exactly `y` at 0 and `y_new` at 1.
#[inline]
pub(super) fn dense_evaluate(out: &mut [f64], y: &[f64], y_new: &[f64], w: [&[f64]; 2], theta: f64) {
    let n = y.len();
    let (out, y_new, w1, w2) = (&mut out[..n], &y_new[..n], &w[0][..n], &w[1][..n]);
    let theta1 = 1.0 - theta;
    for i in 0..n {
        out[i] = theta1 * y[i] + theta * (y_new[i] + theta1 * (w1[i] + theta * w2[i]));
    }
}

#[cfg(test)]
mod tests {
    use super::super::dopri5::RungeKutta;
    use super::super::options::Method;
    use super::super::system::{Direction, HybridSystem, Mode};

    /// `ẏ = f(t, y)` from a closure, with no guards.
    struct Ode<F: FnMut(f64, &[f64], &mut [f64])> {
        n: usize,
        f: F,
    }

    impl<F: FnMut(f64, &[f64], &mut [f64])> HybridSystem for Ode<F> {
        fn n_states(&self) -> usize {
            self.n
        }
        fn n_guards(&self) -> usize {
            0
        }
        fn rhs(&mut self, t: f64, y: &[f64], _mode: &Mode, dydt: &mut [f64]) {
            (self.f)(t, y, dydt)
        }
        fn guards(&mut self, _t: f64, _y: &[f64], _mode: &Mode, _g: &mut [f64]) {}
        fn guard_direction(&self, _i: usize, _mode: &Mode) -> Option<Direction> {
            None
        }
        fn reset(&mut self, _i: usize, _t: f64, _y: &mut [f64], mode: &Mode) -> Mode {
            mode.clone()
        }
    }

    fn implicit_stepper(n: usize) -> RungeKutta {
        let mut rk = RungeKutta::with_method(Method::Implicit);
        rk.resize(n);
        rk.absolute_tolerance.fill(1.0);
        rk.relative_tolerance.fill(0.0);
        rk
    }

    /// One step of size `h` from `(t, y)`; the stepper keeps it (not yet accepted).
    fn step<S: HybridSystem>(system: &mut S, rk: &mut RungeKutta, t: f64, y: &[f64], h: f64) -> f64 {
        rk.prepare_implicit(system);
        rk.y.copy_from_slice(y);
        let mode = Mode::from_bits(0);
        let [k1, ..] = &mut rk.k;
        system.rhs(t, y, &mode, k1);
        rk.attempt_step(system, t, h, t + h, &mode)
    }

    /// `n` steps over `[0, 1]` of `ẏ = −2t y²` (`y = 1/(1 + t²)`) and of the stiff
    /// `ż = −1000 (z − cos t) − sin t` (`z = cos t`): the global errors at `t = 1`.
    fn global_error(n: usize) -> [f64; 2] {
        let mut system = Ode {
            n: 2,
            f: |t: f64, y: &[f64], dydt: &mut [f64]| {
                dydt[0] = -2.0 * t * y[0] * y[0];
                dydt[1] = -1000.0 * (y[1] - t.cos()) - t.sin();
            },
        };
        let mut rk = implicit_stepper(2);
        let h = 1.0 / n as f64;
        let mut y = vec![1.0, 1.0];
        for i in 0..n {
            step(&mut system, &mut rk, i as f64 * h, &y, h);
            y.copy_from_slice(&rk.y_new);
        }
        [(y[0] - 0.5).abs(), (y[1] - 1f64.cos()).abs()]
    }

    #[test]
    fn the_step_is_of_order_four_on_a_nonlinear_non_autonomous_problem() {
        let ([coarse, stiff_coarse], [fine, stiff_fine]) = (global_error(20), global_error(40));
        let ratio = coarse / fine;
        assert!((13.0..19.5).contains(&ratio), "error {coarse:e} then {fine:e}: ratio {ratio}");
        // The stiff component (Prothero–Robinson's problem, hλ = −50 and −25) shows the order
        // reduction every Rosenbrock method has there, but stays accurate.
        assert!(stiff_coarse < 1e-6 && stiff_fine < 1e-6, "{stiff_coarse:e} {stiff_fine:e}");
    }

    /// One step of `ẏ = −2t y²` from `t = 0.3`: the errors of the dense output at `θ = 0.4`,
    /// of the step's end, and the embedded estimate.
    fn local_errors(h: f64) -> (f64, f64, f64) {
        let exact = |t: f64| 1.0 / (1.0 + t * t);
        let mut system =
            Ode { n: 1, f: |t: f64, y: &[f64], dydt: &mut [f64]| dydt[0] = -2.0 * t * y[0] * y[0] };
        let mut rk = implicit_stepper(1);
        let t = 0.3;
        let error_squared = step(&mut system, &mut rk, t, &[exact(t)], h);
        let mut out = [0.0];
        rk.prepare_dense(h);
        rk.dense_state(0.4, &mut out);
        ((out[0] - exact(t + 0.4 * h)).abs(), (rk.y_new[0] - exact(t + h)).abs(), error_squared.sqrt())
    }

    #[test]
    fn the_dense_output_is_of_order_three_and_the_estimate_of_order_three() {
        let (dense_coarse, end_coarse, estimate_coarse) = local_errors(0.02);
        let (dense_fine, end_fine, estimate_fine) = local_errors(0.01);
        // Local errors: the dense output's O(h⁴), the step's O(h⁵), the embedded O(h⁴).
        let dense = dense_coarse / dense_fine;
        let end = end_coarse / end_fine;
        let estimate = estimate_coarse / estimate_fine;
        assert!((13.0..19.5).contains(&dense), "dense {dense_coarse:e} / {dense_fine:e} = {dense}");
        assert!((26.0..39.0).contains(&end), "end {end_coarse:e} / {end_fine:e} = {end}");
        assert!((13.0..19.5).contains(&estimate), "estimate {estimate}");
        // The estimate measures the embedded solution's error, which is larger than the step's.
        assert!(estimate_fine > end_fine);
    }

    #[test]
    fn the_dense_output_is_exact_at_the_ends() {
        let mut system =
            Ode { n: 1, f: |t: f64, y: &[f64], dydt: &mut [f64]| dydt[0] = t.sin() - y[0].powi(3) };
        let mut rk = implicit_stepper(1);
        step(&mut system, &mut rk, 0.7, &[0.3], 0.05);
        let mut out = [0.0];
        rk.dense_state(0.0, &mut out);
        assert_eq!(out[0], 0.3);
        rk.dense_state(1.0, &mut out);
        assert_eq!(out[0], rk.y_new[0]);
    }

    /// The stability function `R(z)`: one step of `ẏ = λy` from 1 with `λh = z`.
    fn stability(z: f64) -> f64 {
        let mut system = Ode { n: 1, f: move |_t: f64, y: &[f64], dydt: &mut [f64]| dydt[0] = z * y[0] };
        let mut rk = implicit_stepper(1);
        step(&mut system, &mut rk, 0.0, &[1.0], 1.0);
        rk.y_new[0]
    }

    #[test]
    fn a_very_stiff_decay_is_damped_in_one_long_step() {
        // L-stability: R(z) → 0 as z → −∞, like 1/z for a stiffly accurate method; an A-stable
        // but not L-stable method (the trapezoidal rule) would return ≈ −y.
        assert!(stability(-1e12).abs() < 1e-9, "{}", stability(-1e12));
        let decade = stability(-1e4) / stability(-1e5);
        assert!((9.0..11.0).contains(&decade), "R(−1e4) / R(−1e5) = {decade}");
        // Every step of a non-stiff decay is accurate: R(−0.01) = e^(−0.01) to the order.
        assert!((stability(-0.01) - (-0.01f64).exp()).abs() < 1e-12);
        // A stiff spring–mass (ω = 10⁶ rad/s, heavily damped) over a step of 10⁴ periods
        // stays bounded and settles on the static deflection of the constant force.
        let mut system = Ode {
            n: 2,
            f: |_t: f64, y: &[f64], dydt: &mut [f64]| {
                dydt[0] = y[1];
                dydt[1] = -1e12 * y[0] - 2e6 * y[1] - 9.81;
            },
        };
        // On a linear system a step multiplies the distance from the equilibrium by R(hA),
        // of the order of 1/|hλ| = 10⁻⁴ here (times the method's constant): each step of 0.01 s
        // brings the state a few hundred times closer to the static deflection.
        let static_deflection = -9.81e-12;
        let mut rk = implicit_stepper(2);
        let mut y = [0.0, 0.0];
        let mut distances = Vec::new();
        for i in 0..3 {
            step(&mut system, &mut rk, 0.01 * i as f64, &y, 0.01);
            y.copy_from_slice(&rk.y_new);
            distances.push((y[0] / static_deflection - 1.0).abs());
        }
        for pair in distances.windows(2) {
            assert!(pair[1] < pair[0] / 100.0, "{distances:?}");
        }
        assert!(distances[0] < 1e-2, "{distances:?}");
    }

    #[test]
    fn a_jacobian_from_the_system_gives_the_step_of_the_differenced_one() {
        /// The Van der Pol oscillator, with and without its own Jacobian.
        struct VanDerPol {
            own_jacobian: bool,
            rhs_calls: u64,
        }
        impl HybridSystem for VanDerPol {
            fn n_states(&self) -> usize {
                2
            }
            fn n_guards(&self) -> usize {
                0
            }
            fn rhs(&mut self, _t: f64, y: &[f64], _mode: &Mode, dydt: &mut [f64]) {
                self.rhs_calls += 1;
                dydt[0] = y[1];
                dydt[1] = 5.0 * (1.0 - y[0] * y[0]) * y[1] - y[0];
            }
            fn jacobian_pattern(&self) -> Option<Vec<(usize, usize)>> {
                self.own_jacobian.then(|| vec![(1, 0), (0, 1), (1, 1)])
            }
            fn jacobian_values(&mut self, _t: f64, y: &[f64], _mode: &Mode, out: &mut [f64]) {
                out.copy_from_slice(&[-10.0 * y[0] * y[1] - 1.0, 1.0, 5.0 * (1.0 - y[0] * y[0])]);
            }
            fn guards(&mut self, _t: f64, _y: &[f64], _mode: &Mode, _g: &mut [f64]) {}
            fn guard_direction(&self, _i: usize, _mode: &Mode) -> Option<Direction> {
                None
            }
            fn reset(&mut self, _i: usize, _t: f64, _y: &mut [f64], mode: &Mode) -> Mode {
                mode.clone()
            }
        }
        let mut results = Vec::new();
        for own_jacobian in [true, false] {
            let mut rk = implicit_stepper(2);
            let mut system = VanDerPol { own_jacobian, rhs_calls: 0 };
            step(&mut system, &mut rk, 0.0, &[2.0, 0.0], 0.05);
            assert_eq!(rk.last_jacobian_from_system, own_jacobian);
            // The count the statistics take is the calls made (less the start's derivative,
            // which `step` evaluated).
            assert_eq!(rk.last_rhs_evaluations, system.rhs_calls - 1);
            assert_eq!(rk.last_rhs_evaluations, super::RHS_PER_STEP + if own_jacobian { 0 } else { 2 });
            results.push(rk.y_new.clone());
        }
        for i in 0..2 {
            assert!((results[0][i] - results[1][i]).abs() < 1e-8, "{results:?}");
        }
    }
}
