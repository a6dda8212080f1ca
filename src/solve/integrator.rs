//! The integration loop: steps, breakpoints, event detection and application,
//! sampling, and the run-ending checks (non-finite values, step-size underflow, Zeno,
//! step limit).
//!
//! The numerics live elsewhere (`dopri5` for the step, `controller` for the step
//! size, `events` for crossings and roots); this file sequences them and deliberately
//! does no arithmetic of its own beyond bookkeeping.

use super::controller::{StepController, StepVerdict, initial_step};
use super::dopri5::{all_finite, first_non_finite};
use super::error::SolveError;
use super::events::{
    Bracket, BracketValues, any_crossing, crossing, locate, order_simultaneous, release_levels,
    resolve_pending, strictly_past, zero_between,
};
use super::grid::Grid;
use super::observer::{EventRecord, Observer, StepView};
use super::options::{Method, Options};
use super::system::{Direction, HybridSystem, Mode};
use super::workspace::{Stats, Workspace};

/// What to integrate: the span, the initial condition, the breakpoints and the
/// output grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem<'a> {
    /// Start time, seconds.
    pub t_start: f64,
    /// End time, seconds (`>= t_start`); the last step lands on it exactly.
    pub t_end: f64,
    /// Initial state (length `n_states`).
    pub y_start: &'a [f64],
    /// Initial mode.
    pub mode_start: Mode,
    /// Times no step may cross, sorted non-decreasing (in `stow`, every hull-motion
    /// sample time). Entries outside `(t_start, t_end)` are ignored.
    pub breakpoints: &'a [f64],
    /// Where the observer receives samples.
    pub grid: Grid<'a>,
}

/// Integrate `system` over `problem` with `options`, reporting to `observer`.
///
/// Returns the run's statistics; the final state, time and mode stay in `workspace`
/// ([`Workspace::final_state`]). Allocates only when `workspace` must grow (and to
/// build an error).
pub fn integrate<S: HybridSystem, O: Observer>(
    system: &mut S,
    problem: &Problem<'_>,
    options: &Options,
    workspace: &mut Workspace,
    observer: &mut O,
) -> Result<Stats, SolveError> {
    let n_states = system.n_states();
    let n_guards = system.n_guards();
    validate(problem, options, n_states)?;
    workspace.rk.method = options.method;
    workspace.prepare(n_states, n_guards, options.max_events_in_window);
    if options.method == Method::Implicit {
        workspace.rk.prepare_implicit(system);
    }
    let matrix = (options.method == Method::Implicit).then(|| workspace.rk.implicit_storage());
    workspace.rk.y.copy_from_slice(problem.y_start);
    options.relative_tolerance.expand_into(&mut workspace.rk.relative_tolerance);
    options.absolute_tolerance.expand_into(&mut workspace.rk.absolute_tolerance);
    workspace.final_time = problem.t_start;
    workspace.final_mode = problem.mode_start.clone();
    let breakpoint_next = problem.breakpoints.partition_point(|&time| time <= problem.t_start);
    let run = Run {
        system,
        observer,
        ws: workspace,
        options,
        grid: problem.grid,
        breakpoints: problem.breakpoints,
        t_end: problem.t_end,
        t: problem.t_start,
        mode: problem.mode_start.clone(),
        grid_next: 0,
        breakpoint_next,
        any_armed: false,
        any_pending: false,
        dense_ready: false,
        rates_at_t: false,
        stats: Stats { matrix, ..Stats::default() },
    };
    run.run()
}

/// Check the problem against the system and the options.
fn validate(problem: &Problem<'_>, options: &Options, n_states: usize) -> Result<(), SolveError> {
    options.validate(n_states)?;
    let (start, end) = (problem.t_start, problem.t_end);
    if !(start.is_finite() && end.is_finite() && end >= start) {
        return Err(SolveError::InvalidTimeSpan { start, end });
    }
    if problem.y_start.len() != n_states {
        return Err(SolveError::StateLengthMismatch { expected: n_states, found: problem.y_start.len() });
    }
    if let Some(state_index) = first_non_finite(problem.y_start) {
        return Err(SolveError::NonFiniteState {
            time: start,
            mode: problem.mode_start.clone(),
            state_index,
            state: problem.y_start.to_vec(),
        });
    }
    let mut previous = f64::NEG_INFINITY;
    for (index, &time) in problem.breakpoints.iter().enumerate() {
        if !(time.is_finite() && time >= previous) {
            return Err(SolveError::InvalidBreakpoint { index, time });
        }
        previous = time;
    }
    problem.grid.validate(start, end)
}

/// Evaluate the guards and check them, counting the call.
#[inline]
fn evaluate_guards<S: HybridSystem>(
    system: &mut S,
    stats: &mut Stats,
    t: f64,
    y: &[f64],
    mode: &Mode,
    out: &mut [f64],
) -> Result<(), SolveError> {
    system.guards(t, y, mode, out);
    stats.guard_evaluations += 1;
    if all_finite(out) {
        return Ok(());
    }
    Err(non_finite_guard(t, y, mode, out))
}

/// The error of a guard that is not finite (cold: kept out of the inlined check).
#[cold]
#[inline(never)]
fn non_finite_guard(t: f64, y: &[f64], mode: &Mode, g: &[f64]) -> SolveError {
    SolveError::NonFiniteGuard {
        time: t,
        mode: mode.clone(),
        guard_index: first_non_finite(g).unwrap_or(0),
        state: y.to_vec(),
    }
}

/// The `θ` of a crossing that comes and goes inside `(lo, hi)`: an armed guard whose rate
/// turns there towards its uncrossed side (a rising guard's maximum, a falling guard's
/// minimum; rates in `ws.rate_left` / `ws.rate_right`) is followed to the extremum, where the
/// guards are evaluated into `ws.g_trial`; if one has crossed there, that is the crossing's
/// right end. `None` when no guard turns, or none crosses at its turn.
fn hump_crossing<S: HybridSystem>(
    system: &mut S,
    stats: &mut Stats,
    ws: &mut Workspace,
    (lo, hi): (f64, f64),
    (t_start, h_step, t_new): (f64, f64, f64),
    mode: &Mode,
) -> Result<Option<f64>, SolveError> {
    let time_at = |theta: f64| if theta >= 1.0 { t_new } else { (t_start + theta * h_step).min(t_new) };
    for i in 0..ws.directions.len() {
        let (a, b) = (ws.rate_left[i], ws.rate_right[i]);
        let turns = match ws.directions[i] {
            Some(Direction::Rising) => a > 0.0 && b < 0.0,
            Some(Direction::Falling) => a < 0.0 && b > 0.0,
            Some(Direction::Either) => a * b < 0.0,
            None => false,
        };
        if !turns {
            continue;
        }
        let theta = {
            let (rk, y_eval, rates) = (&ws.rk, &mut ws.y_eval, &mut ws.rate_trial);
            let rate = |theta: f64| {
                rk.dense_state(theta, y_eval);
                system.guard_rates(time_at(theta), y_eval, mode, rates);
                rates[i]
            };
            zero_between(rate, (lo, a), (hi, b), 1e-9 * (hi - lo))
        };
        ws.rk.dense_state(theta, &mut ws.y_eval);
        evaluate_guards(system, stats, time_at(theta), &ws.y_eval, mode, &mut ws.g_trial)?;
        if any_crossing(&ws.directions, &ws.levels, &ws.g_current, &ws.g_trial) {
            return Ok(Some(theta));
        }
    }
    Ok(None)
}

/// The state of one run.
struct Run<'r, S, O> {
    system: &'r mut S,
    observer: &'r mut O,
    ws: &'r mut Workspace,
    options: &'r Options,
    grid: Grid<'r>,
    breakpoints: &'r [f64],
    t_end: f64,
    /// Current time; `ws.rk.y` is the state and `ws.rk.k[0]` its derivative.
    t: f64,
    mode: Mode,
    /// Index of the next grid time to sample.
    grid_next: usize,
    /// Index of the first breakpoint after `t` (or not yet skipped).
    breakpoint_next: usize,
    /// Whether any guard is armed in `mode`.
    any_armed: bool,
    /// Whether a guard's re-arming waits for the first check after an event.
    any_pending: bool,
    /// Whether the dense-output coefficients of the last accepted step are computed.
    dense_ready: bool,
    /// Whether `ws.rate_left` holds the guards' rates at `(t, ws.rk.y, mode)` (the last
    /// check's, at the end of the step that led here).
    rates_at_t: bool,
    stats: Stats,
}

impl<S: HybridSystem, O: Observer> Run<'_, S, O> {
    /// Integrate to the end; the workspace keeps the time and mode reached (on an
    /// error too: those of the last accepted state, which `ws.rk.y` holds).
    fn run(mut self) -> Result<Stats, SolveError> {
        let outcome = self.run_steps();
        self.ws.final_time = self.t;
        self.ws.final_mode = self.mode.clone();
        outcome.map(|()| self.stats)
    }

    fn run_steps(&mut self) -> Result<(), SolveError> {
        self.refresh_directions();
        self.evaluate_derivative()?;
        if self.any_armed {
            let ws = &mut *self.ws;
            evaluate_guards(self.system, &mut self.stats, self.t, &ws.rk.y, &self.mode, &mut ws.g_current)?;
        }
        let mut controller = StepController::new(self.options);
        let mut h = match self.options.initial_step {
            Some(step) => step,
            None => self.estimate_initial_step(),
        };
        let max_step = self.options.max_step;
        let attempts_limit = self.options.max_steps;
        while self.t < self.t_end {
            while self.breakpoint_next < self.breakpoints.len()
                && self.breakpoints[self.breakpoint_next] <= self.t
            {
                self.breakpoint_next += 1;
            }
            let stop = match self.breakpoints.get(self.breakpoint_next) {
                Some(&breakpoint) if breakpoint < self.t_end => breakpoint,
                _ => self.t_end,
            };
            let remaining = stop - self.t;
            h = h.min(max_step);
            // Land exactly on the next stop when the step reaches it or falls short
            // by under 1% (Hairer's stretch, so rounding leaves no sliver step);
            // when it would fall short by less than a step, take two equal steps
            // instead of a step and a sliver.
            let (t_new, lands) = if 1.01 * h >= remaining {
                (stop, true)
            } else if 2.0 * h > remaining {
                (self.t + 0.5 * remaining, false)
            } else {
                (self.t + h, false)
            };
            let h_step = t_new - self.t;
            if self.stats.steps + self.stats.rejected_steps >= attempts_limit {
                return Err(SolveError::TooManySteps {
                    time: self.t,
                    max_steps: attempts_limit,
                    mode: self.mode.clone(),
                    state: self.ws.rk.y.clone(),
                });
            }
            let mut error_squared = self.ws.rk.attempt_step(self.system, self.t, h_step, t_new, &self.mode);
            self.stats.rhs_evaluations += self.ws.rk.last_rhs_evaluations;
            if self.options.method == Method::Implicit {
                self.stats.jacobians += 1;
                self.stats.factorisations += u64::from(self.ws.rk.last_factorised);
            }
            if !error_squared.is_finite() {
                self.diagnose_non_finite(h_step, t_new)?;
                // Everything is finite: the norm itself overflowed, so the step was
                // far too large.
                error_squared = f64::MAX;
            }
            let next_step = match controller.judge(h_step, error_squared) {
                StepVerdict::Reject { retry_step } => {
                    self.stats.rejected_steps += 1;
                    let min_step = self.options.min_step * self.t.abs().max(1.0);
                    if retry_step < min_step {
                        return Err(SolveError::StepSizeUnderflow {
                            time: self.t,
                            step: retry_step,
                            state_index: self.ws.rk.largest_error_index(h_step),
                            mode: self.mode.clone(),
                            state: self.ws.rk.y.clone(),
                        });
                    }
                    h = retry_step;
                    continue;
                }
                StepVerdict::Accept { next_step } => next_step,
            };
            self.stats.steps += 1;
            self.dense_ready = false;
            if self.any_armed
                && let Some(bracket) = self.scan_for_crossing(h_step, t_new)?
            {
                self.apply_events(bracket, h_step, t_new)?;
                if lands && self.t == t_new && t_new < self.t_end {
                    // The event fell on the breakpoint itself; the restart has already
                    // re-evaluated the derivative there.
                    self.stats.breakpoints += 1;
                }
                h = next_step.min(self.estimate_initial_step());
                controller.restart();
                continue;
            }
            if !self.any_armed {
                self.rates_at_t = false;
            }
            self.emit_samples_before(t_new, h_step);
            self.report_step(h_step, t_new, false);
            self.ws.rk.accept();
            self.t = t_new;
            if lands && t_new < self.t_end {
                self.stats.breakpoints += 1;
                if self.options.reevaluate_at_breakpoints {
                    self.evaluate_derivative()?;
                }
            }
            h = next_step;
        }
        self.emit_final_samples();
        Ok(())
    }

    /// `k[0] = f(t, y)`, checked.
    fn evaluate_derivative(&mut self) -> Result<(), SolveError> {
        let rk = &mut self.ws.rk;
        let [k1, ..] = &mut rk.k;
        self.system.rhs(self.t, &rk.y, &self.mode, k1);
        self.stats.rhs_evaluations += 1;
        if all_finite(k1) {
            return Ok(());
        }
        Err(SolveError::NonFiniteDerivative {
            time: self.t,
            mode: self.mode.clone(),
            state_index: first_non_finite(k1).unwrap_or(0),
            state: rk.y.clone(),
        })
    }

    /// Hairer's heuristic at the current point, limited by the maximum step.
    fn estimate_initial_step(&mut self) -> f64 {
        self.stats.rhs_evaluations += 1;
        initial_step(self.system, &mut self.ws.rk, self.t, &self.mode, self.options.max_step)
    }

    /// Re-read every guard's armed direction for the current mode; a guard whose
    /// direction changed crosses at 0 again.
    fn refresh_directions(&mut self) {
        let ws = &mut *self.ws;
        let mut any_armed = false;
        for (index, ((slot, level), pending)) in
            ws.directions.iter_mut().zip(ws.levels.iter_mut()).zip(ws.pending_levels.iter_mut()).enumerate()
        {
            let direction = self.system.guard_direction(index, &self.mode);
            if direction != *slot {
                *level = 0.0;
                *pending = f64::NAN;
            }
            *slot = direction;
            any_armed |= direction.is_some();
        }
        self.any_armed = any_armed;
    }

    /// Cold path: name the non-finite stage derivative or state of the last attempt.
    fn diagnose_non_finite(&self, h_step: f64, t_new: f64) -> Result<(), SolveError> {
        match self.ws.rk.find_non_finite_stage(self.t, h_step, t_new) {
            None => Ok(()),
            Some(stage) if stage.derivative => Err(SolveError::NonFiniteDerivative {
                time: stage.time,
                mode: self.mode.clone(),
                state_index: stage.state_index,
                state: stage.state,
            }),
            Some(stage) => Err(SolveError::NonFiniteState {
                time: stage.time,
                mode: self.mode.clone(),
                state_index: stage.state_index,
                state: stage.state,
            }),
        }
    }

    fn ensure_dense(&mut self, h_step: f64) {
        if !self.dense_ready {
            self.ws.rk.prepare_dense(h_step);
            self.dense_ready = true;
        }
    }

    /// Time at dimensionless position `theta` of the step `[t, t_new]`.
    fn time_at(&self, theta: f64, h_step: f64, t_new: f64) -> f64 {
        if theta >= 1.0 { t_new } else { (self.t + theta * h_step).min(t_new) }
    }

    /// Check the armed guards at the interior points and the end of the accepted step
    /// `[t, t_new]`. Returns the first sub-interval (in `θ`) with a crossing, its end
    /// values in `ws.g_lo` / `ws.g_hi`; with none, `ws.g_current` becomes the values
    /// at `t_new`. (After a crossing `ws.g_current` is scratch: the event restart
    /// rewrites it.)
    fn scan_for_crossing(&mut self, h_step: f64, t_new: f64) -> Result<Option<Bracket>, SolveError> {
        let points = self.options.event_interior_points;
        if points > 0 {
            self.ensure_dense(h_step);
        }
        // With the guards' rates, an extremum between two checks that crosses and comes
        // back is found too (see `hump_crossing`).
        // The rates at the step's start are the last check's when the step before ended
        // without an event: the same arguments, so the same values.
        let with_rates = self.rates_at_t || {
            let ws = &mut *self.ws;
            self.system.guard_rates(self.t, &ws.rk.y, &self.mode, &mut ws.rate_left)
        };
        self.rates_at_t = false;
        if with_rates {
            self.ensure_dense(h_step);
        }
        let ws = &mut *self.ws;
        // `g_current` holds the values at the left end of each sub-interval in turn
        // (copied to `g_lo` only when a crossing is found), so that without events it
        // ends as the values at `t_new` at no copying cost.
        let mut theta_left = 0.0;
        let spacing = 1.0 / (points + 1) as f64;
        for point in 1..=points + 1 {
            let theta_right = if point == points + 1 {
                evaluate_guards(self.system, &mut self.stats, t_new, &ws.rk.y_new, &self.mode, &mut ws.g_hi)?;
                if with_rates {
                    self.system.guard_rates(t_new, &ws.rk.y_new, &self.mode, &mut ws.rate_right);
                }
                1.0
            } else {
                let theta = point as f64 * spacing;
                let time = if theta >= 1.0 { t_new } else { (self.t + theta * h_step).min(t_new) };
                ws.rk.dense_state(theta, &mut ws.y_eval);
                evaluate_guards(self.system, &mut self.stats, time, &ws.y_eval, &self.mode, &mut ws.g_hi)?;
                if with_rates {
                    self.system.guard_rates(time, &ws.y_eval, &self.mode, &mut ws.rate_right);
                }
                theta
            };
            if any_crossing(&ws.directions, &ws.levels, &ws.g_current, &ws.g_hi) {
                ws.g_lo.copy_from_slice(&ws.g_current);
                return Ok(Some(Bracket { lo: theta_left, hi: theta_right }));
            }
            if with_rates {
                let interval = (theta_left, theta_right);
                if let Some(theta) = hump_crossing(
                    self.system,
                    &mut self.stats,
                    ws,
                    interval,
                    (self.t, h_step, t_new),
                    &self.mode,
                )? {
                    ws.g_lo.copy_from_slice(&ws.g_current);
                    std::mem::swap(&mut ws.g_hi, &mut ws.g_trial);
                    return Ok(Some(Bracket { lo: theta_left, hi: theta }));
                }
                std::mem::swap(&mut ws.rate_left, &mut ws.rate_right);
            }
            if point == 1 && self.any_pending {
                resolve_pending(&ws.directions, &mut ws.levels, &mut ws.pending_levels, &ws.g_hi);
                self.any_pending = false;
            }
            release_levels(&ws.directions, &mut ws.levels, &ws.g_hi);
            std::mem::swap(&mut ws.g_current, &mut ws.g_hi);
            theta_left = theta_right;
        }
        // No crossing: the step is accepted, and `rate_left` holds the rates at its end.
        self.rates_at_t = with_rates;
        Ok(None)
    }

    /// Locate the earliest crossing in `bracket`, apply it and every crossing
    /// simultaneous with it, and restart the state at the event time.
    fn apply_events(&mut self, bracket: Bracket, h_step: f64, t_new: f64) -> Result<(), SolveError> {
        self.ensure_dense(h_step);
        let tolerance_time =
            self.options.event_time_tolerance.max(4.0 * f64::EPSILON * t_new.abs().max(self.t.abs()));
        // The root finder works in θ so that the state at the final right end is
        // recomputed from the very θ its guard values came from.
        let tolerance = tolerance_time / h_step;
        let t_start = self.t;
        let mode = &self.mode;
        let bracket = {
            let ws = &mut *self.ws;
            let (rk, y_eval, system, stats) = (&ws.rk, &mut ws.y_eval, &mut *self.system, &mut self.stats);
            locate(
                &ws.directions,
                &ws.levels,
                bracket,
                BracketValues { lo: &mut ws.g_lo, hi: &mut ws.g_hi, trial: &mut ws.g_trial },
                tolerance,
                |theta, out| {
                    let time = if theta >= 1.0 { t_new } else { (t_start + theta * h_step).min(t_new) };
                    if theta >= 1.0 {
                        evaluate_guards(system, stats, time, &rk.y_new, mode, out)
                    } else {
                        rk.dense_state(theta, y_eval);
                        evaluate_guards(system, stats, time, y_eval, mode, out)
                    }
                },
            )?
        };
        let t_event = self.time_at(bracket.hi, h_step, t_new);
        {
            let ws = &mut *self.ws;
            if bracket.hi >= 1.0 {
                ws.y_event.copy_from_slice(&ws.rk.y_new);
            } else {
                ws.rk.dense_state(bracket.hi, &mut ws.y_event);
            }
            order_simultaneous(&ws.directions, &ws.levels, &ws.g_lo, &ws.g_hi, &mut ws.candidates);
        }
        // Grid times before the event see the pre-event solution.
        self.emit_samples_before(t_event, h_step);
        self.report_step(h_step, t_event, true);

        self.ws.fired.clear();
        for candidate in 0..self.ws.candidates.len() {
            let guard_index = self.ws.candidates[candidate].1;
            let ws = &mut *self.ws;
            // Re-test against the current mode and values: an earlier reset at this
            // instant may have disarmed this guard or moved it back.
            let Some(direction) = crossing(
                ws.directions[guard_index],
                ws.levels[guard_index],
                ws.g_lo[guard_index],
                ws.g_hi[guard_index],
            ) else {
                continue;
            };
            ws.y_before.copy_from_slice(&ws.y_event);
            let mode_before = self.mode.clone();
            let mode_after = self.system.reset(guard_index, t_event, &mut ws.y_event, &mode_before);
            if let Some(state_index) = first_non_finite(&ws.y_event) {
                return Err(SolveError::NonFiniteReset {
                    time: t_event,
                    mode: mode_before.clone(),
                    guard_index,
                    state_index,
                    state: ws.y_event.clone(),
                });
            }
            self.stats.events += 1;
            self.observer.event(&EventRecord {
                time: t_event,
                guard_index,
                direction,
                mode_before: &mode_before,
                mode_after: &mode_after,
                state_before: &ws.y_before,
                state_after: &ws.y_event,
            });
            let window = self.options.zeno_window * t_event.abs().max(1.0);
            if ws.zeno.record(guard_index, t_event, window) {
                return Err(SolveError::ZenoBehaviour {
                    time: t_event,
                    guard_index,
                    events: self.options.max_events_in_window + 1,
                    window,
                    mode: mode_after.clone(),
                    state: ws.y_event.clone(),
                });
            }
            ws.fired.push((guard_index, direction));
            let changed = mode_after != mode_before;
            self.mode = mode_after;
            if changed {
                self.refresh_directions();
            }
            let ws = &mut *self.ws;
            evaluate_guards(self.system, &mut self.stats, t_event, &ws.y_event, &self.mode, &mut ws.g_hi)?;
        }

        // A guard still armed in the direction it just crossed, and still past zero
        // after its own reset, is re-armed at its current value if the first check
        // shows it moving back (see `resolve_pending`); otherwise a bounce too weak
        // to bring the state back to zero would let it sink through the guard unseen.
        let ws = &mut *self.ws;
        ws.pending_levels.fill(f64::NAN);
        self.any_pending = false;
        for &(guard_index, direction) in &ws.fired {
            let value = ws.g_hi[guard_index];
            ws.levels[guard_index] = 0.0;
            if ws.directions[guard_index] == Some(direction) && strictly_past(direction, value) {
                ws.pending_levels[guard_index] = value;
                self.any_pending = true;
            }
        }
        ws.rk.y.copy_from_slice(&ws.y_event);
        std::mem::swap(&mut ws.g_current, &mut ws.g_hi);
        if !self.any_armed {
            // Guards are not evaluated while none is armed; nothing reads them then.
            ws.g_current.fill(0.0);
        }
        self.t = t_event;
        self.dense_ready = false;
        self.evaluate_derivative()
    }

    /// Report the accepted step of size `h_step` from `t` to the observer, up to `t_end`:
    /// the step's end, or (`at_event`) the event time, whose state is `ws.y_event`.
    fn report_step(&mut self, h_step: f64, t_end: f64, at_event: bool) {
        let dense = self.observer.wants_dense();
        if dense {
            self.ensure_dense(h_step);
        }
        let ws = &*self.ws;
        let end = if at_event { &ws.y_event } else { &ws.rk.y_new };
        let view = StepView { t_start: self.t, t_end, mode: &self.mode, h: h_step, end, rk: &ws.rk, dense };
        self.observer.step(&view);
    }

    /// Sample every grid time before `t_limit` in the accepted step of size `h_step`
    /// from `t`, on the dense output.
    fn emit_samples_before(&mut self, t_limit: f64, h_step: f64) {
        while self.grid_next < self.grid.len() {
            let time = self.grid.time(self.grid_next);
            if time >= t_limit {
                break;
            }
            if time <= self.t {
                // At the step start (a grid time on a breakpoint or an event time, or
                // just below `t_start` within the slack) the state is exact: no
                // interpolation needed.
                self.observer.sample(time, &self.ws.rk.y, &self.mode);
            } else {
                self.ensure_dense(h_step);
                let theta = ((time - self.t) / h_step).min(1.0);
                let ws = &mut *self.ws;
                ws.rk.dense_state(theta, &mut ws.y_eval);
                self.observer.sample(time, &ws.y_eval, &self.mode);
            }
            self.stats.samples += 1;
            self.grid_next += 1;
        }
    }

    /// Sample the remaining grid times (at `t_end`, within the slack) with the final
    /// state.
    fn emit_final_samples(&mut self) {
        while self.grid_next < self.grid.len() {
            let time = self.grid.time(self.grid_next);
            self.observer.sample(time, &self.ws.rk.y, &self.mode);
            self.stats.samples += 1;
            self.grid_next += 1;
        }
    }
}
