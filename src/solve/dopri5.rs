//! One Dormand–Prince 5(4) step with its error estimate and its 4th-order continuous
//! extension (dense output).
//!
//! Coefficients are Hairer's DOPRI5 (`dopri5.f`, E. Hairer and G. Wanner; the
//! tableau of Dormand & Prince 1980 as printed in Hairer, Nørsett & Wanner, *Solving
//! Ordinary Differential Equations I*, 2nd ed., Table II.5.2, and the dense output of
//! §II.6, eq. (6.12), in the form of `dopri5.f`'s `CONTD5`). The method is FSAL: the
//! seventh stage is the derivative at the step end and becomes the first stage of the
//! next step.
//!
//! This file deliberately knows nothing of events, breakpoints or step-size control:
//! it takes a step of a given size and reports the error norm.

use super::options::Method;
use super::rosenbrock::{self, Rosenbrock, Shared};
use super::system::{HybridSystem, Mode};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;

/// Error coefficients `b_i − b̂_i` (5th-order weights minus the embedded 4th-order ones).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Dense-output coefficients of `dopri5.f`.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Stage nodes `c_i`, for the cold diagnostic path and the tests.
const NODES: [f64; 7] = [0.0, C2, C3, C4, C5, 1.0, 1.0];

/// The coupling matrix `a_ij` by rows, for the cold diagnostic path and the tests
/// (the hot path spells the same constants out).
const COUPLING: [[f64; 6]; 7] = [
    [0.0; 6],
    [A21, 0.0, 0.0, 0.0, 0.0, 0.0],
    [A31, A32, 0.0, 0.0, 0.0, 0.0],
    [A41, A42, A43, 0.0, 0.0, 0.0],
    [A51, A52, A53, A54, 0.0, 0.0],
    [A61, A62, A63, A64, A65, 0.0],
    [A71, 0.0, A73, A74, A75, A76],
];

/// A stage whose derivative or result was found non-finite (cold path).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct NonFiniteStage {
    /// Time the stage was evaluated at.
    pub(super) time: f64,
    /// The stage's argument state.
    pub(super) state: Vec<f64>,
    /// The first non-finite index.
    pub(super) state_index: usize,
    /// `true`: the derivative at `state` is non-finite; `false`: the step result
    /// `state` itself is.
    pub(super) derivative: bool,
}

/// The buffers of one DOPRI5 step, sized once per run.
#[derive(Clone, Debug, Default)]
pub(super) struct RungeKutta {
    /// State at the step start.
    pub(super) y: Vec<f64>,
    /// State at the step end.
    pub(super) y_new: Vec<f64>,
    /// Argument of the current stage.
    stage: Vec<f64>,
    /// Stage derivatives; `k[0]` is `f(t, y)` (FSAL), `k[6]` is `f(t_new, y_new)`.
    pub(super) k: [Vec<f64>; 7],
    /// Continuous-extension coefficients `r2..r5` of `CONTD5` (`r1` is `y`).
    dense: [Vec<f64>; 4],
    /// Absolute tolerance per state.
    pub(super) absolute_tolerance: Vec<f64>,
    /// Relative tolerance per state.
    pub(super) relative_tolerance: Vec<f64>,
    /// The method that takes the steps: this DOPRI5, or Rodas4 with these buffers and its
    /// own (`k[1]` its stage derivative, `k[6]` the derivative at the step's end, `dense[0..2]`
    /// its dense output).
    pub(super) method: Method,
    implicit: Rosenbrock,
    /// Right-hand-side evaluations of the last attempted step.
    pub(super) last_rhs_evaluations: u64,
    /// Whether the last attempted step's Jacobian came from the system (Rodas4 only).
    pub(super) last_jacobian_from_system: bool,
    /// Whether the last attempted step factorised its matrix (Rodas4 only).
    pub(super) last_factorised: bool,
}

impl RungeKutta {
    /// Empty buffers for `method`; [`resize`](Self::resize) sizes them.
    #[cfg(test)]
    pub(super) fn with_method(method: Method) -> Self {
        RungeKutta { method, ..RungeKutta::default() }
    }

    /// Size every buffer for `n_states` (allocates only when growing).
    pub(super) fn resize(&mut self, n_states: usize) {
        for buffer in [
            &mut self.y,
            &mut self.y_new,
            &mut self.stage,
            &mut self.absolute_tolerance,
            &mut self.relative_tolerance,
        ] {
            buffer.resize(n_states, 0.0);
        }
        for buffer in self.k.iter_mut().chain(self.dense.iter_mut()) {
            buffer.resize(n_states, 0.0);
        }
        if self.method == Method::Implicit {
            self.implicit.resize(n_states);
        }
    }

    /// Make Rodas4 ready for `system` (how its matrix is stored and factorised).
    pub(super) fn prepare_implicit<S: HybridSystem>(&mut self, system: &S) {
        self.implicit.prepare(system);
    }

    /// How Rodas4 stores its matrix: `"banded"`, `"sparse"` or `"dense"`.
    pub(super) fn implicit_storage(&self) -> &'static str {
        self.implicit.storage_name()
    }

    /// Scratch access for callers between steps: `y`, `k[0]`, then two free
    /// vectors (the stage argument and `k[1]`, both unused outside
    /// [`attempt_step`](Self::attempt_step)), then the absolute and relative
    /// tolerances.
    #[allow(clippy::type_complexity)]
    pub(super) fn scratch(&mut self) -> (&[f64], &[f64], &mut [f64], &mut [f64], &[f64], &[f64]) {
        let [k1, k2, ..] = &mut self.k;
        (&self.y, k1, &mut self.stage, k2, &self.absolute_tolerance, &self.relative_tolerance)
    }

    /// Take one step of size `h` from `(t, y)` with `k[0] = f(t, y)`, ending at
    /// `t_new` (passed separately so that a step landing on a breakpoint evaluates
    /// its last stages exactly there). Writes `y_new` and `k[1..7]`; returns the
    /// *square* of the RMS error norm, `mean((e_i / (atol_i + rtol_i·max(|y_i|,
    /// |y_new_i|)))²)` (the controller works with the square and saves a `sqrt`),
    /// which is NaN when any stage or `y_new` is non-finite.
    pub(super) fn attempt_step<S: HybridSystem>(
        &mut self,
        system: &mut S,
        t: f64,
        h: f64,
        t_new: f64,
        mode: &Mode,
    ) -> f64 {
        if self.method == Method::Implicit {
            return self.attempt_implicit_step(system, t, h, t_new, mode);
        }
        self.last_rhs_evaluations = 6;
        let n = self.y.len();
        let y = &self.y[..n];
        let stage = &mut self.stage[..n];
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        let k1 = &k1[..n];

        combine(stage, y, h, [A21], [k1]);
        system.rhs(t + C2 * h, stage, mode, k2);
        let k2 = &k2[..n];
        combine(stage, y, h, [A31, A32], [k1, k2]);
        system.rhs(t + C3 * h, stage, mode, k3);
        let k3 = &k3[..n];
        combine(stage, y, h, [A41, A42, A43], [k1, k2, k3]);
        system.rhs(t + C4 * h, stage, mode, k4);
        let k4 = &k4[..n];
        combine(stage, y, h, [A51, A52, A53, A54], [k1, k2, k3, k4]);
        system.rhs(t + C5 * h, stage, mode, k5);
        let k5 = &k5[..n];
        combine(stage, y, h, [A61, A62, A63, A64, A65], [k1, k2, k3, k4, k5]);
        system.rhs(t_new, stage, mode, k6);
        let k6 = &k6[..n];
        let y_new = &mut self.y_new[..n];
        combine(y_new, y, h, [A71, A73, A74, A75, A76], [k1, k3, k4, k5, k6]);
        system.rhs(t_new, y_new, mode, k7);
        let k7 = &k7[..n];

        if n == 0 {
            return 0.0;
        }
        let sum = error_sum(
            y,
            y_new,
            &self.absolute_tolerance,
            &self.relative_tolerance,
            h,
            [k1, k3, k4, k5, k6, k7],
        );
        sum / n as f64
    }

    /// [`attempt_step`](Self::attempt_step) by Rodas4.
    #[cold]
    #[inline(never)]
    fn attempt_implicit_step<S: HybridSystem>(
        &mut self,
        system: &mut S,
        t: f64,
        h: f64,
        t_new: f64,
        mode: &Mode,
    ) -> f64 {
        let [k1, k2, .., k7] = &mut self.k;
        let [w1, w2, ..] = &mut self.dense;
        let shared = Shared {
            y: &self.y,
            y_new: &mut self.y_new,
            f0: k1,
            f_end: k7,
            stage: &mut self.stage,
            stage_rate: k2,
            dense: [w1, w2],
            absolute_tolerance: &self.absolute_tolerance,
            relative_tolerance: &self.relative_tolerance,
        };
        let (error_squared, cost) = self.implicit.attempt_step(system, t, h, t_new, mode, shared);
        self.last_rhs_evaluations = cost.rhs_evaluations;
        self.last_jacobian_from_system = cost.jacobian_from_system;
        self.last_factorised = cost.factorised;
        error_squared
    }

    /// Compute the continuous-extension coefficients of the last attempted step of
    /// size `h` (call before [`dense_state`](Self::dense_state)); Rodas4 computed its own
    /// in the step.
    pub(super) fn prepare_dense(&mut self, h: f64) {
        if self.method == Method::Implicit {
            return;
        }
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let [r2, r3, r4, r5] = &mut self.dense;
        dense_coefficients(&self.y, &self.y_new, h, [k1, k3, k4, k5, k6, k7], [r2, r3, r4, r5]);
    }

    /// The dense output at `theta = (t − t_start)/h ∈ [0, 1]` of the last step whose
    /// coefficients were prepared, into `out`. Exactly `y` at `theta = 0`.
    #[inline]
    pub(super) fn dense_state(&self, theta: f64, out: &mut [f64]) {
        if self.method == Method::Implicit {
            let [w1, w2, ..] = &self.dense;
            rosenbrock::dense_evaluate(out, &self.y, &self.y_new, [w1, w2], theta);
            return;
        }
        let [r2, r3, r4, r5] = &self.dense;
        dense_evaluate(out, &self.y, [r2, r3, r4, r5], theta);
    }

    /// Accept the last step: `y_new` becomes `y` and the last stage becomes the first
    /// (FSAL). O(1): the buffers are swapped, not copied.
    pub(super) fn accept(&mut self) {
        std::mem::swap(&mut self.y, &mut self.y_new);
        let [k1, .., k7] = &mut self.k;
        std::mem::swap(k1, k7);
    }

    /// Cold path after a step-size underflow: the state with the largest weighted
    /// error in the last attempted step of size `h` (the one forcing the step down).
    pub(super) fn largest_error_index(&self, h: f64) -> usize {
        if self.method == Method::Implicit {
            return self.implicit.largest_error_index(
                &self.y,
                &self.y_new,
                &self.absolute_tolerance,
                &self.relative_tolerance,
            );
        }
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let mut largest = (0, f64::NEG_INFINITY);
        for i in 0..self.y.len() {
            let error = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let scale = self.absolute_tolerance[i]
                + self.relative_tolerance[i] * self.y[i].abs().max(self.y_new[i].abs());
            let ratio = (error / scale).abs();
            if ratio > largest.1 {
                largest = (i, ratio);
            }
        }
        largest.0
    }

    /// Cold path after a non-finite error norm: find the first stage whose derivative
    /// is non-finite (rebuilding its argument from the stored stages), or else the
    /// non-finite entry of `y_new`.
    pub(super) fn find_non_finite_stage(&self, t: f64, h: f64, t_new: f64) -> Option<NonFiniteStage> {
        if self.method == Method::Implicit {
            // Rodas4 keeps no stage states: a non-finite stage shows in `y_new`, and the
            // derivative at the step's end is the last evaluated.
            return first_non_finite(&self.y_new)
                .map(|state_index| NonFiniteStage {
                    time: t_new,
                    state: self.y_new.clone(),
                    state_index,
                    derivative: false,
                })
                .or_else(|| {
                    first_non_finite(&self.k[6]).map(|state_index| NonFiniteStage {
                        time: t_new,
                        state: self.y_new.clone(),
                        state_index,
                        derivative: true,
                    })
                });
        }
        let n = self.y.len();
        for (stage_number, derivative) in self.k.iter().enumerate() {
            if let Some(state_index) = first_non_finite(derivative) {
                let mut state = self.y.clone();
                for (i, slot) in state.iter_mut().enumerate().take(n) {
                    let increment: f64 =
                        (0..stage_number).map(|j| COUPLING[stage_number][j] * self.k[j][i]).sum();
                    *slot += h * increment;
                }
                let time = if NODES[stage_number] == 1.0 { t_new } else { t + NODES[stage_number] * h };
                return Some(NonFiniteStage { time, state, state_index, derivative: true });
            }
        }
        first_non_finite(&self.y_new).map(|state_index| NonFiniteStage {
            time: t_new,
            state: self.y_new.clone(),
            state_index,
            derivative: false,
        })
    }
}

/// Every slice cut to length `n`, so that indexing below `n` needs no bounds check.
/// (A plain loop: `[T; M]::map` with a closure is not always inlined.)
#[inline(always)]
fn truncate<const M: usize>(mut slices: [&[f64]; M], n: usize) -> [&[f64]; M] {
    for slice in slices.iter_mut() {
        *slice = &slice[..n];
    }
    slices
}

/// `out = y + h · Σ_j a_j k_j` elementwise, summed left to right. The slices come
/// in as parameters so that the compiler knows they do not alias (fields reached
/// through `&mut self` carry no such guarantee) and emits plain loops.
#[inline(always)]
fn combine<const M: usize>(out: &mut [f64], y: &[f64], h: f64, a: [f64; M], k: [&[f64]; M]) {
    let n = out.len();
    let y = &y[..n];
    let k = truncate(k, n);
    for i in 0..n {
        let mut sum = a[0] * k[0][i];
        for j in 1..M {
            sum += a[j] * k[j][i];
        }
        out[i] = y[i] + h * sum;
    }
}

/// `Σ_i (e_i / (atol_i + rtol_i·max(|y_i|, |y_new_i|)))²` with
/// `e = h · Σ_j E_j k_j` over the stages `[k1, k3, k4, k5, k6, k7]`.
#[inline(always)]
fn error_sum(y: &[f64], y_new: &[f64], atol: &[f64], rtol: &[f64], h: f64, k: [&[f64]; 6]) -> f64 {
    let n = y.len();
    let (y_new, atol, rtol) = (&y_new[..n], &atol[..n], &rtol[..n]);
    let [k1, k3, k4, k5, k6, k7] = truncate(k, n);
    let mut sum = 0.0;
    for i in 0..n {
        let error = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        let scale = atol[i] + rtol[i] * y[i].abs().max(y_new[i].abs());
        let ratio = error / scale;
        // `y_new * 0` is 0 for a finite value and NaN otherwise: a non-finite state
        // whose scale would hide it (error / inf = 0) still poisons the norm.
        sum += ratio * ratio + y_new[i] * 0.0;
    }
    sum
}

/// The `CONTD5` coefficients `r2..r5` from the step's ends and stages
/// `[k1, k3, k4, k5, k6, k7]` (slices as parameters: see [`combine`]).
#[inline(always)]
fn dense_coefficients(y: &[f64], y_new: &[f64], h: f64, k: [&[f64]; 6], r: [&mut [f64]; 4]) {
    let n = y.len();
    let y_new = &y_new[..n];
    let [k1, k3, k4, k5, k6, k7] = truncate(k, n);
    let [r2, r3, r4, r5] = r;
    let (r2, r3, r4, r5) = (&mut r2[..n], &mut r3[..n], &mut r4[..n], &mut r5[..n]);
    for i in 0..n {
        let difference = y_new[i] - y[i];
        let b_spline = h * k1[i] - difference;
        r2[i] = difference;
        r3[i] = b_spline;
        r4[i] = difference - h * k7[i] - b_spline;
        r5[i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
    }
}

/// `out = y + θ(r2 + (1−θ)(r3 + θ(r4 + (1−θ) r5)))` (slices as parameters: see
/// [`combine`]).
#[inline(always)]
fn dense_evaluate(out: &mut [f64], y: &[f64], r: [&[f64]; 4], theta: f64) {
    let n = y.len();
    let out = &mut out[..n];
    let [r2, r3, r4, r5] = truncate(r, n);
    let theta1 = 1.0 - theta;
    for i in 0..n {
        out[i] = y[i] + theta * (r2[i] + theta1 * (r3[i] + theta * (r4[i] + theta1 * r5[i])));
    }
}

/// Whether every value is finite, without an early exit: `v · 0` is 0 for a finite
/// value and NaN otherwise, so the sum is NaN exactly when one is not. Cheaper than
/// a search for the short guard vectors checked after every evaluation.
#[inline]
pub(super) fn all_finite(values: &[f64]) -> bool {
    values.iter().fold(0.0, |sum, &value| sum + value * 0.0) == 0.0
}

/// Index of the first non-finite value of `values`.
pub(super) fn first_non_finite(values: &[f64]) -> Option<usize> {
    values.iter().position(|value| !value.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Weights of the 5th-order solution (the last row of the coupling matrix: FSAL).
    fn weights() -> [f64; 7] {
        let row = COUPLING[6];
        [row[0], row[1], row[2], row[3], row[4], row[5], 0.0]
    }

    /// Weights of the embedded 4th-order solution, `b̂ = b − e`.
    fn embedded_weights() -> [f64; 7] {
        let b = weights();
        let e = [E1, 0.0, E3, E4, E5, E6, E7];
        let mut out = [0.0; 7];
        for i in 0..7 {
            out[i] = b[i] - e[i];
        }
        out
    }

    fn coupling(i: usize, j: usize) -> f64 {
        if j < 6 { COUPLING[i][j] } else { 0.0 }
    }

    #[test]
    fn nodes_are_row_sums() {
        for (i, row) in COUPLING.iter().enumerate() {
            let sum: f64 = row.iter().sum();
            assert!((sum - NODES[i]).abs() < 1e-15, "row {i}: {sum} vs {}", NODES[i]);
        }
    }

    /// The order conditions up to order 5 for the 5th-order weights (all 17 trees)
    /// and up to order 4 for the embedded weights (8 trees), written out.
    #[test]
    fn order_conditions_hold() {
        let c = NODES;
        let check = |b: &[f64; 7], order: usize| {
            let sum1 = |f: &dyn Fn(usize) -> f64| (0..7).map(|i| b[i] * f(i)).sum::<f64>();
            let ac = |i: usize| (0..7).map(|j| coupling(i, j) * c[j]).sum::<f64>();
            let ac2 = |i: usize| (0..7).map(|j| coupling(i, j) * c[j] * c[j]).sum::<f64>();
            let aac = |i: usize| (0..7).map(|j| coupling(i, j) * ac(j)).sum::<f64>();
            let ac3 = |i: usize| (0..7).map(|j| coupling(i, j) * c[j].powi(3)).sum::<f64>();
            let acac = |i: usize| (0..7).map(|j| coupling(i, j) * c[j] * ac(j)).sum::<f64>();
            let aac2 = |i: usize| (0..7).map(|j| coupling(i, j) * ac2(j)).sum::<f64>();
            let aaac = |i: usize| (0..7).map(|j| coupling(i, j) * aac(j)).sum::<f64>();
            let mut conditions: Vec<(f64, f64)> = vec![
                (sum1(&|_| 1.0), 1.0),
                (sum1(&|i| c[i]), 1.0 / 2.0),
                (sum1(&|i| c[i] * c[i]), 1.0 / 3.0),
                (sum1(&ac), 1.0 / 6.0),
                (sum1(&|i| c[i].powi(3)), 1.0 / 4.0),
                (sum1(&|i| c[i] * ac(i)), 1.0 / 8.0),
                (sum1(&ac2), 1.0 / 12.0),
                (sum1(&aac), 1.0 / 24.0),
            ];
            if order >= 5 {
                conditions.extend([
                    (sum1(&|i| c[i].powi(4)), 1.0 / 5.0),
                    (sum1(&|i| c[i] * c[i] * ac(i)), 1.0 / 10.0),
                    (sum1(&|i| ac(i) * ac(i)), 1.0 / 20.0),
                    (sum1(&|i| c[i] * ac2(i)), 1.0 / 15.0),
                    (sum1(&ac3), 1.0 / 20.0),
                    (sum1(&|i| c[i] * aac(i)), 1.0 / 30.0),
                    (sum1(&acac), 1.0 / 40.0),
                    (sum1(&aac2), 1.0 / 60.0),
                    (sum1(&aaac), 1.0 / 120.0),
                ]);
            }
            for (index, (value, expected)) in conditions.iter().enumerate() {
                assert!(
                    (value - expected).abs() < 1e-14,
                    "order {order} condition {index}: {value} vs {expected}"
                );
            }
        };
        check(&weights(), 5);
        check(&embedded_weights(), 4);
        // The embedded solution is only 4th order: its first 5th-order condition fails.
        let b_hat = embedded_weights();
        let fifth: f64 = (0..7).map(|i| b_hat[i] * NODES[i].powi(4)).sum();
        assert!((fifth - 0.2).abs() > 1e-6);
    }

    /// `y' = 5 t⁴` from `y(0) = 0`: the dense output of a 4th-order extension cannot be
    /// exact for `t⁵`, but it is for `y' = 4 t³` (`y = t⁴`), at every `theta`.
    struct Power {
        exponent: i32,
    }

    impl HybridSystem for Power {
        fn n_states(&self) -> usize {
            1
        }
        fn n_guards(&self) -> usize {
            0
        }
        fn rhs(&mut self, t: f64, _y: &[f64], _mode: &Mode, dydt: &mut [f64]) {
            dydt[0] = f64::from(self.exponent) * t.powi(self.exponent - 1);
        }
        fn guards(&mut self, _t: f64, _y: &[f64], _mode: &Mode, _g: &mut [f64]) {}
        fn guard_direction(&self, _i: usize, _mode: &Mode) -> Option<super::super::Direction> {
            None
        }
        fn reset(&mut self, _i: usize, _t: f64, _y: &mut [f64], mode: &Mode) -> Mode {
            mode.clone()
        }
    }

    fn one_step(exponent: i32, t: f64, h: f64) -> (RungeKutta, f64) {
        let mut system = Power { exponent };
        let mut rk = RungeKutta::default();
        rk.resize(1);
        rk.absolute_tolerance[0] = 1.0;
        rk.relative_tolerance[0] = 0.0;
        rk.y[0] = t.powi(exponent);
        let [k1, ..] = &mut rk.k;
        system.rhs(t, &[], &Mode::from_bits(0), k1);
        let error = rk.attempt_step(&mut system, t, h, t + h, &Mode::from_bits(0));
        rk.prepare_dense(h);
        (rk, error)
    }

    #[test]
    fn dense_output_is_exact_for_quartic_solution() {
        let (t, h) = (0.3, 0.5);
        let (rk, _) = one_step(4, t, h);
        assert!((rk.y_new[0] - (t + h).powi(4)).abs() < 1e-15);
        for step in 0..=10 {
            let theta = f64::from(step) / 10.0;
            let mut out = [0.0];
            rk.dense_state(theta, &mut out);
            let exact = (t + theta * h).powi(4);
            assert!((out[0] - exact).abs() < 1e-15, "theta {theta}: {} vs {exact}", out[0]);
        }
        let mut out = [0.0];
        rk.dense_state(0.0, &mut out);
        assert_eq!(out[0], rk.y[0]);
    }

    #[test]
    fn quintic_solution_is_exact_at_step_end_but_not_in_between() {
        let (t, h) = (0.0, 1.0);
        let (rk, error_squared) = one_step(5, t, h);
        let error = error_squared.sqrt();
        // 5th-order weights integrate t⁴ exactly (quadrature order 5) ...
        assert!((rk.y_new[0] - 1.0).abs() < 1e-15);
        // ... the embedded 4th-order solution does not, so the estimate is non-zero:
        // e = Σ e_i c_i⁴ · 5 h⁵ = 5 (b − b̂)·c⁴.
        let expected: f64 =
            5.0 * [E1, 0.0, E3, E4, E5, E6, E7].iter().zip(NODES).map(|(e, c)| e * c.powi(4)).sum::<f64>();
        assert!((error - expected.abs()).abs() < 1e-15);
        let mut out = [0.0];
        rk.dense_state(0.5, &mut out);
        assert!((out[0] - 0.5f64.powi(5)).abs() > 1e-6);
    }
}
