//! Integrator settings: tolerances, step limits, event and Zeno parameters, and the
//! step-size controller constants, with their validation.
//!
//! Defaults follow Hairer's DOPRI5 where it has one. This file deliberately does not
//! integrate anything; [`Options::validate`] is called once per run by
//! [`integrate`](super::integrate), never per step.

use super::error::SolveError;

/// A tolerance: one value for every state, or one value per state.
#[derive(Clone, Debug, PartialEq)]
pub enum Tolerance {
    /// The same value for every state.
    Scalar(f64),
    /// One value per state, in state order (length must equal `n_states`).
    PerState(Vec<f64>),
}

impl Tolerance {
    /// Write this tolerance expanded to one value per state into `out`
    /// (`out.len()` is the number of states; a length mismatch is checked first by
    /// [`Options::validate`]).
    pub(super) fn expand_into(&self, out: &mut [f64]) {
        match self {
            Tolerance::Scalar(value) => out.fill(*value),
            Tolerance::PerState(values) => {
                for (slot, value) in out.iter_mut().zip(values) {
                    *slot = *value;
                }
            }
        }
    }

    fn check(
        &self,
        option: SolverOption,
        n_states: usize,
        strictly_positive: bool,
    ) -> Result<(), SolveError> {
        let values: &[f64] = match self {
            Tolerance::Scalar(value) => std::slice::from_ref(value),
            Tolerance::PerState(values) => {
                if values.len() != n_states {
                    return Err(SolveError::ToleranceLengthMismatch {
                        option,
                        expected: n_states,
                        found: values.len(),
                    });
                }
                values
            }
        };
        for &value in values {
            let in_range = value.is_finite() && if strictly_positive { value > 0.0 } else { value >= 0.0 };
            if !in_range {
                return Err(SolveError::InvalidOption { option, value });
            }
        }
        Ok(())
    }
}

/// The method that takes the steps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Method {
    /// Dormand–Prince 5(4): six right-hand sides a step, no linear algebra; its step is
    /// bounded by the system's fastest motion (about `3.3 / ρ` for a spectral radius `ρ`).
    #[default]
    Explicit,
    /// Rodas4, an L-stable Rosenbrock method of order 4(3): a Jacobian, one LU factorisation
    /// and six solves a step; its step is bounded by the accuracy asked, not by stiffness.
    Implicit,
}

impl Method {
    /// The name written in a model's `simulate { method = ... }`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Explicit => "explicit",
            Method::Implicit => "implicit",
        }
    }

    /// The order of the method's embedded error estimate plus one: the exponent of the step
    /// controller is its inverse.
    pub(super) fn error_order(self) -> f64 {
        match self {
            Method::Explicit => 5.0,
            Method::Implicit => 4.0,
        }
    }
}

/// Names of the options, for error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SolverOption {
    /// [`Options::relative_tolerance`].
    RelativeTolerance,
    /// [`Options::absolute_tolerance`].
    AbsoluteTolerance,
    /// [`Options::max_step`].
    MaxStep,
    /// [`Options::initial_step`].
    InitialStep,
    /// [`Options::min_step`].
    MinStep,
    /// [`Options::max_steps`].
    MaxSteps,
    /// [`Options::event_time_tolerance`].
    EventTimeTolerance,
    /// [`Options::event_interior_points`].
    EventInteriorPoints,
    /// [`Options::max_events_in_window`].
    MaxEventsInWindow,
    /// [`Options::zeno_window`].
    ZenoWindow,
    /// [`Options::safety`].
    Safety,
    /// [`Options::step_factor_min`].
    StepFactorMin,
    /// [`Options::step_factor_max`].
    StepFactorMax,
    /// [`Options::beta`].
    Beta,
}

impl SolverOption {
    /// The option's field name in [`Options`].
    pub fn name(self) -> &'static str {
        match self {
            SolverOption::RelativeTolerance => "relative_tolerance",
            SolverOption::AbsoluteTolerance => "absolute_tolerance",
            SolverOption::MaxStep => "max_step",
            SolverOption::InitialStep => "initial_step",
            SolverOption::MinStep => "min_step",
            SolverOption::MaxSteps => "max_steps",
            SolverOption::EventTimeTolerance => "event_time_tolerance",
            SolverOption::EventInteriorPoints => "event_interior_points",
            SolverOption::MaxEventsInWindow => "max_events_in_window",
            SolverOption::ZenoWindow => "zeno_window",
            SolverOption::Safety => "safety",
            SolverOption::StepFactorMin => "step_factor_min",
            SolverOption::StepFactorMax => "step_factor_max",
            SolverOption::Beta => "beta",
        }
    }
}

/// Largest accepted [`Options::event_interior_points`].
pub const MAX_EVENT_INTERIOR_POINTS: usize = 64;

/// Largest accepted [`Options::max_events_in_window`] (the Zeno ring buffer holds this
/// many event times).
pub const MAX_EVENTS_IN_WINDOW_LIMIT: usize = 1_000_000;

/// Settings of one integration run. Build with `Options::default()` and change
/// fields; [`integrate`](super::integrate) validates them.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Relative tolerance `rtol` of the local error, per state or scalar. Default 1e-6.
    pub relative_tolerance: Tolerance,
    /// Absolute tolerance `atol` of the local error, per state or scalar; must be > 0
    /// so the error scale never vanishes at a zero state. Default 1e-9.
    pub absolute_tolerance: Tolerance,
    /// Largest step, seconds (may be `f64::INFINITY`). Default infinite.
    pub max_step: f64,
    /// First step, seconds; `None` uses Hairer's initial-step heuristic. Default `None`.
    pub initial_step: Option<f64>,
    /// Relative minimum step: a rejected step whose successor would be shorter than
    /// `min_step * max(1, |t|)` ends the run with [`SolveError::StepSizeUnderflow`].
    /// Steps shortened only to land on a breakpoint are exempt. Default 1e-14.
    pub min_step: f64,
    /// Limit on attempted (accepted plus rejected) steps. Default 100,000,000.
    pub max_steps: u64,
    /// Width of the final root bracket of an event, seconds; the effective width is
    /// `max(event_time_tolerance, 4 ε |t|)`. Default 1e-12.
    pub event_time_tolerance: f64,
    /// Number of equally spaced interior points of each step at which armed guards
    /// are also checked, so that two crossings inside one step are not both missed.
    /// Default 3.
    pub event_interior_points: usize,
    /// Zeno limit: more than this many events of one guard within the Zeno window end the
    /// run (events of different guards at one instant are not an accumulation). Each guard
    /// that fires keeps this many event times. Default 100.
    pub max_events_in_window: usize,
    /// Relative Zeno window: the window at time `t` is `zeno_window * max(1, |t|)`
    /// seconds (relative, because event times near `t` are resolved only to about
    /// `ε |t|`). Default 1e-9.
    pub zeno_window: f64,
    /// Re-evaluate the derivative at each breakpoint instead of reusing the last
    /// stage (FSAL), because the right-hand side has a kink or jump there.
    /// Default `true`.
    pub reevaluate_at_breakpoints: bool,
    /// Safety factor of the step-size controller. Default 0.9 (Hairer).
    pub safety: f64,
    /// Smallest ratio new step / old step. Default 0.2 (Hairer).
    pub step_factor_min: f64,
    /// Largest ratio new step / old step. Default 10 (Hairer).
    pub step_factor_max: f64,
    /// Lund stabilisation exponent `β` of the PI controller (0 gives the classical
    /// I controller). Default 0.04 (Hairer's DOPRI5).
    pub beta: f64,
    /// The method. Default [`Method::Explicit`].
    pub method: Method,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            relative_tolerance: Tolerance::Scalar(1e-6),
            absolute_tolerance: Tolerance::Scalar(1e-9),
            max_step: f64::INFINITY,
            initial_step: None,
            min_step: 1e-14,
            max_steps: 100_000_000,
            event_time_tolerance: 1e-12,
            event_interior_points: 3,
            max_events_in_window: 100,
            zeno_window: 1e-9,
            reevaluate_at_breakpoints: true,
            safety: 0.9,
            step_factor_min: 0.2,
            step_factor_max: 10.0,
            beta: 0.04,
            method: Method::Explicit,
        }
    }
}

impl Options {
    /// Default options with the given scalar relative and absolute tolerances.
    pub fn with_tolerances(relative_tolerance: f64, absolute_tolerance: f64) -> Self {
        Options {
            relative_tolerance: Tolerance::Scalar(relative_tolerance),
            absolute_tolerance: Tolerance::Scalar(absolute_tolerance),
            ..Options::default()
        }
    }

    /// Check every option against its range, for a system with `n_states` states.
    pub fn validate(&self, n_states: usize) -> Result<(), SolveError> {
        self.relative_tolerance.check(SolverOption::RelativeTolerance, n_states, false)?;
        self.absolute_tolerance.check(SolverOption::AbsoluteTolerance, n_states, true)?;
        let invalid = |option: SolverOption, value: f64| Err(SolveError::InvalidOption { option, value });
        if !is_positive(self.max_step) {
            return invalid(SolverOption::MaxStep, self.max_step);
        }
        if let Some(initial_step) = self.initial_step
            && !is_finite_positive(initial_step)
        {
            return invalid(SolverOption::InitialStep, initial_step);
        }
        if !is_finite_positive(self.min_step) {
            return invalid(SolverOption::MinStep, self.min_step);
        }
        if self.max_steps == 0 {
            return invalid(SolverOption::MaxSteps, 0.0);
        }
        if !is_finite_positive(self.event_time_tolerance) {
            return invalid(SolverOption::EventTimeTolerance, self.event_time_tolerance);
        }
        if self.event_interior_points > MAX_EVENT_INTERIOR_POINTS {
            return invalid(SolverOption::EventInteriorPoints, self.event_interior_points as f64);
        }
        if self.max_events_in_window == 0 || self.max_events_in_window > MAX_EVENTS_IN_WINDOW_LIMIT {
            return invalid(SolverOption::MaxEventsInWindow, self.max_events_in_window as f64);
        }
        if !(0.0..=f64::MAX).contains(&self.zeno_window) {
            return invalid(SolverOption::ZenoWindow, self.zeno_window);
        }
        if !in_unit_interval(self.safety) {
            return invalid(SolverOption::Safety, self.safety);
        }
        if !in_unit_interval(self.step_factor_min) {
            return invalid(SolverOption::StepFactorMin, self.step_factor_min);
        }
        if !(1.0..=f64::MAX).contains(&self.step_factor_max) {
            return invalid(SolverOption::StepFactorMax, self.step_factor_max);
        }
        if !(0.0..0.2).contains(&self.beta) {
            return invalid(SolverOption::Beta, self.beta);
        }
        Ok(())
    }
}

/// `value > 0` (false for NaN).
fn is_positive(value: f64) -> bool {
    value > 0.0
}

/// `value` finite and `> 0`.
fn is_finite_positive(value: f64) -> bool {
    value.is_finite() && value > 0.0
}

/// `value` in `(0, 1]` (false for NaN).
fn in_unit_interval(value: f64) -> bool {
    value > 0.0 && value <= 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        assert_eq!(Options::default().validate(4), Ok(()));
    }

    #[test]
    fn zero_absolute_tolerance_is_rejected() {
        let options = Options::with_tolerances(1e-6, 0.0);
        assert_eq!(
            options.validate(2),
            Err(SolveError::InvalidOption { option: SolverOption::AbsoluteTolerance, value: 0.0 })
        );
    }

    #[test]
    fn per_state_tolerance_length_is_checked() {
        let options =
            Options { relative_tolerance: Tolerance::PerState(vec![1e-6; 3]), ..Options::default() };
        assert_eq!(
            options.validate(4),
            Err(SolveError::ToleranceLengthMismatch {
                option: SolverOption::RelativeTolerance,
                expected: 4,
                found: 3
            })
        );
    }

    #[test]
    fn nan_options_are_rejected() {
        let options = Options { max_step: f64::NAN, ..Options::default() };
        assert!(matches!(
            options.validate(1),
            Err(SolveError::InvalidOption { option: SolverOption::MaxStep, .. })
        ));
        let options = Options { beta: f64::NAN, ..Options::default() };
        assert!(matches!(
            options.validate(1),
            Err(SolveError::InvalidOption { option: SolverOption::Beta, .. })
        ));
    }
}
