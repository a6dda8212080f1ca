//! Why an integration run stopped early: the one error type of the solver.
//!
//! Every message text of the solver lives in the single `Display` impl below, so the
//! wording is reviewed in one place. Errors carry indices (state, guard) and numbers,
//! never names or spans: the caller maps indices to its own source spans. This file
//! deliberately does no formatting of spans and no IO.

use std::fmt;

use super::options::SolverOption;
use super::system::Mode;

/// An error that ends an integration run.
///
/// Variants that stop a run in progress carry the time, the mode and the full state
/// vector at the point of failure, so the caller can report where it happened.
#[derive(Clone, Debug, PartialEq)]
pub enum SolveError {
    /// The initial state's length differs from [`HybridSystem::n_states`](super::HybridSystem::n_states).
    StateLengthMismatch {
        /// `n_states()` of the system.
        expected: usize,
        /// Length of the initial state given.
        found: usize,
    },
    /// A per-state tolerance vector's length differs from the number of states.
    ToleranceLengthMismatch {
        /// Which tolerance (relative or absolute).
        option: SolverOption,
        /// `n_states()` of the system.
        expected: usize,
        /// Length of the tolerance vector given.
        found: usize,
    },
    /// An option value is out of its allowed range (the message says the range).
    InvalidOption {
        /// The option.
        option: SolverOption,
        /// The value given.
        value: f64,
    },
    /// The time span is not finite or runs backwards (`t_end < t_start`).
    InvalidTimeSpan {
        /// Start time given.
        start: f64,
        /// End time given.
        end: f64,
    },
    /// A breakpoint is not finite or smaller than the one before it.
    InvalidBreakpoint {
        /// Index into the breakpoint slice.
        index: usize,
        /// The breakpoint's value.
        time: f64,
    },
    /// A sampling grid time is not finite, not sorted, or outside the time span.
    InvalidGridTime {
        /// Index into the grid.
        index: usize,
        /// The grid time.
        time: f64,
    },
    /// A state became (or started) non-finite.
    NonFiniteState {
        /// Time of the state.
        time: f64,
        /// Mode at that time.
        mode: Mode,
        /// Index of the first non-finite state.
        state_index: usize,
        /// The state vector.
        state: Vec<f64>,
    },
    /// The right-hand side returned a non-finite derivative.
    NonFiniteDerivative {
        /// Time the right-hand side was evaluated at.
        time: f64,
        /// Mode it was evaluated in.
        mode: Mode,
        /// Index of the first non-finite derivative.
        state_index: usize,
        /// The state it was evaluated at.
        state: Vec<f64>,
    },
    /// A guard function returned a non-finite value.
    NonFiniteGuard {
        /// Time the guards were evaluated at.
        time: f64,
        /// Mode they were evaluated in.
        mode: Mode,
        /// Index of the first non-finite guard.
        guard_index: usize,
        /// The state they were evaluated at.
        state: Vec<f64>,
    },
    /// A reset produced a non-finite state.
    NonFiniteReset {
        /// Event time.
        time: f64,
        /// Mode before the reset.
        mode: Mode,
        /// The guard whose reset it was.
        guard_index: usize,
        /// Index of the first non-finite state after the reset.
        state_index: usize,
        /// The state after the reset.
        state: Vec<f64>,
    },
    /// The step-size controller asked for a step below the minimum step.
    StepSizeUnderflow {
        /// Time at which the step was attempted.
        time: f64,
        /// The step size the controller asked for, seconds.
        step: f64,
        /// The state with the largest weighted error in the rejected step.
        state_index: usize,
        /// Mode at that time.
        mode: Mode,
        /// State at that time.
        state: Vec<f64>,
    },
    /// More than the allowed number of events fell within the Zeno window.
    ZenoBehaviour {
        /// Time of the event that exceeded the limit.
        time: f64,
        /// Guard of that event.
        guard_index: usize,
        /// Number of events found within the window (the limit plus one).
        events: usize,
        /// Length of the window at that time, seconds.
        window: f64,
        /// Mode after that event.
        mode: Mode,
        /// State after that event.
        state: Vec<f64>,
    },
    /// The number of attempted steps reached the limit.
    TooManySteps {
        /// Time reached.
        time: f64,
        /// The limit.
        max_steps: u64,
        /// Mode at that time.
        mode: Mode,
        /// State at that time.
        state: Vec<f64>,
    },
}

impl SolveError {
    /// A stable, short code for the error kind, for logs and tests.
    pub fn code(&self) -> &'static str {
        match self {
            SolveError::StateLengthMismatch { .. } => "solve-state-length",
            SolveError::ToleranceLengthMismatch { .. } => "solve-tolerance-length",
            SolveError::InvalidOption { .. } => "solve-invalid-option",
            SolveError::InvalidTimeSpan { .. } => "solve-invalid-span",
            SolveError::InvalidBreakpoint { .. } => "solve-invalid-breakpoint",
            SolveError::InvalidGridTime { .. } => "solve-invalid-grid",
            SolveError::NonFiniteState { .. } => "solve-non-finite-state",
            SolveError::NonFiniteDerivative { .. } => "solve-non-finite-derivative",
            SolveError::NonFiniteGuard { .. } => "solve-non-finite-guard",
            SolveError::NonFiniteReset { .. } => "solve-non-finite-reset",
            SolveError::StepSizeUnderflow { .. } => "solve-step-underflow",
            SolveError::ZenoBehaviour { .. } => "solve-zeno",
            SolveError::TooManySteps { .. } => "solve-too-many-steps",
        }
    }
}

/// The allowed range of each option, as said in error messages.
fn option_requirement(option: SolverOption) -> &'static str {
    match option {
        SolverOption::RelativeTolerance => "finite and >= 0",
        SolverOption::AbsoluteTolerance => "finite and > 0",
        SolverOption::MaxStep => "> 0 (may be infinite)",
        SolverOption::InitialStep => "finite and > 0",
        SolverOption::MinStep => "finite and > 0",
        SolverOption::MaxSteps => ">= 1",
        SolverOption::EventTimeTolerance => "finite and > 0",
        SolverOption::EventInteriorPoints => "<= 64",
        SolverOption::MaxEventsInWindow => "between 1 and 1000000",
        SolverOption::ZenoWindow => "finite and >= 0",
        SolverOption::Safety => "in (0, 1]",
        SolverOption::StepFactorMin => "in (0, 1]",
        SolverOption::StepFactorMax => "finite and >= 1",
        SolverOption::Beta => "in [0, 0.2)",
    }
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::StateLengthMismatch { expected, found } => {
                write!(f, "the initial state has {found} values but the system has {expected} states")
            }
            SolveError::ToleranceLengthMismatch { option, expected, found } => write!(
                f,
                "option `{}` has {found} values but the system has {expected} states",
                option.name()
            ),
            SolveError::InvalidOption { option, value } => {
                write!(f, "option `{}` must be {} (got {value})", option.name(), option_requirement(*option))
            }
            SolveError::InvalidTimeSpan { start, end } => {
                write!(f, "the time span must be finite and not run backwards (start {start} s, end {end} s)")
            }
            SolveError::InvalidBreakpoint { index, time } => {
                write!(f, "breakpoint {index} ({time} s) is not finite or is smaller than the one before it")
            }
            SolveError::InvalidGridTime { index, time } => write!(
                f,
                "sampling time {index} ({time} s) is not finite, not sorted, or outside the time span"
            ),
            SolveError::NonFiniteState { time, mode, state_index, state } => write!(
                f,
                "state {state_index} is not finite at t = {time} s (mode {mode:#x}, state {state:?})"
            ),
            SolveError::NonFiniteDerivative { time, mode, state_index, state } => write!(
                f,
                "the derivative of state {state_index} is not finite at t = {time} s \
                 (mode {mode:#x}, state {state:?})"
            ),
            SolveError::NonFiniteGuard { time, mode, guard_index, state } => write!(
                f,
                "guard {guard_index} is not finite at t = {time} s (mode {mode:#x}, state {state:?})"
            ),
            SolveError::NonFiniteReset { time, mode, guard_index, state_index, state } => write!(
                f,
                "the reset of guard {guard_index} at t = {time} s made state {state_index} \
                 non-finite (mode before {mode:#x}, state after {state:?})"
            ),
            SolveError::StepSizeUnderflow { time, step, state_index, mode, state } => write!(
                f,
                "the step size fell to {step:e} s at t = {time} s, below the minimum step; \
                 state {state_index} has the largest error (mode {mode:#x}, state {state:?})"
            ),
            SolveError::ZenoBehaviour { time, guard_index, events, window, mode, state } => write!(
                f,
                "Zeno behaviour: {events} events within {window:e} s, the last of guard \
                 {guard_index} at t = {time} s (mode {mode:#x}, state {state:?})"
            ),
            SolveError::TooManySteps { time, max_steps, mode, state } => write!(
                f,
                "reached the limit of {max_steps} steps at t = {time} s (mode {mode:#x}, state {state:?})"
            ),
        }
    }
}

impl std::error::Error for SolveError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeno_message_names_guard_and_time() {
        let error = SolveError::ZenoBehaviour {
            time: 0.25,
            guard_index: 3,
            events: 101,
            window: 1e-9,
            mode: Mode::from_bits(1),
            state: vec![-1e-20, 0.0],
        };
        assert_eq!(
            error.to_string(),
            "Zeno behaviour: 101 events within 1e-9 s, the last of guard 3 at t = 0.25 s \
             (mode 0x1, state [-1e-20, 0.0])"
        );
        assert_eq!(error.code(), "solve-zeno");
    }

    #[test]
    fn invalid_option_message_states_the_range() {
        let error = SolveError::InvalidOption { option: SolverOption::AbsoluteTolerance, value: 0.0 };
        assert_eq!(error.to_string(), "option `absolute_tolerance` must be finite and > 0 (got 0)");
    }
}
