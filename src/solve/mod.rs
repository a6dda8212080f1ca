//! The variable-step hybrid integrator of `stow`: an adaptive Dormand–Prince 5(4)
//! method with dense output, or for stiff systems the L-stable Rosenbrock method Rodas4
//! ([`Options::method`], `rosenbrock.rs`), with breakpoints and located events with resets,
//! driving any [`HybridSystem`]. The events, breakpoints, resets and Zeno guard below are the
//! same for both methods: they read only the dense output.
//!
//! The solver knows nothing of the model language, the IR or the JIT: it drives the
//! [`HybridSystem`] trait (generic, monomorphised; no `dyn`; the explicit method allocates
//! nothing per step, the implicit one only inside the crates' sparse and dense LUs) and reports to an [`Observer`]. It
//! deliberately does not do backward integration (`t_end >= t_start`), automatic method
//! switching within a run, algebraic constraints, or any IO.
//!
//! # Use
//!
//! ```
//! use stow::solve::{Direction, Grid, HybridSystem, Mode, Options, Problem, Workspace, integrate};
//!
//! /// A ball dropped from 0.05 m onto a floor it sticks to.
//! struct Drop;
//! impl HybridSystem for Drop {
//!     fn n_states(&self) -> usize { 2 }
//!     fn n_guards(&self) -> usize { 1 }
//!     fn rhs(&mut self, _t: f64, y: &[f64], mode: &Mode, dydt: &mut [f64]) {
//!         let stuck = mode.bit(0);
//!         dydt[0] = if stuck { 0.0 } else { y[1] };
//!         dydt[1] = if stuck { 0.0 } else { -9.81 };
//!     }
//!     fn guards(&mut self, _t: f64, y: &[f64], _mode: &Mode, g: &mut [f64]) { g[0] = y[0]; }
//!     fn guard_direction(&self, _i: usize, mode: &Mode) -> Option<Direction> {
//!         mode.is_empty().then_some(Direction::Falling)
//!     }
//!     fn reset(&mut self, _i: usize, _t: f64, y: &mut [f64], mode: &Mode) -> Mode {
//!         y[1] = 0.0;
//!         mode.with(0, true)
//!     }
//! }
//!
//! let problem = Problem {
//!     t_start: 0.0,
//!     t_end: 0.2,
//!     y_start: &[0.05, 0.0],
//!     mode_start: Mode::from_bits(0),
//!     breakpoints: &[],
//!     grid: Grid::Uniform { start: 0.0, step: 0.01, count: 21 },
//! };
//! let mut heights = Vec::new();
//! let mut workspace = Workspace::new();
//! let stats = integrate(
//!     &mut Drop,
//!     &problem,
//!     &Options::default(),
//!     &mut workspace,
//!     &mut |_t: f64, y: &[f64], _mode: &Mode| heights.push(y[0]),
//! )?;
//! assert_eq!(stats.events, 1);
//! assert_eq!(*workspace.final_mode(), 1);
//! assert_eq!(heights.len(), 21);
//! # Ok::<(), stow::solve::SolveError>(())
//! ```
//!
//! # The step: Dormand–Prince 5(4)
//!
//! Hairer's DOPRI5 coefficients (Dormand & Prince 1980; Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, Table II.5.2, and `dopri5.f`), FSAL (the 7th stage is the
//! derivative at the step end and the next step's first), with the 4th-order
//! continuous extension of `dopri5.f`'s `CONTD5` (`y(t + θh) = y + θ(r2 + (1−θ)(r3 +
//! θ(r4 + (1−θ) r5)))`). The error of a step is the RMS norm of the difference of the
//! 5th- and embedded 4th-order solutions, weighted per state by
//! `atol_i + rtol_i · max(|y_i|, |y_new_i|)`; the step is accepted when it is `<= 1`.
//! Tolerances are scalar or per state ([`Tolerance`]).
//!
//! # Step size
//!
//! Hairer's PI controller: `fac = err^(1/5 − 0.75β) / err_prev^β`, `h_new = h /
//! clamp(fac / 0.9, 1/10, 1/0.2)`, `β = 0.04`, `err_prev := max(err, 1e-4)` after an
//! accepted step; a rejected step is retried with `h / min(5, err^(1/5−0.75β)/0.9)`
//! and the step after a rejection may not grow (all constants are [`Options`]). The
//! powers are evaluated as `exp(α ln err − β ln err_prev)` with `ln err_prev` kept
//! from the last step, by a short, platform-independent `ln`/`exp` that puts the
//! factor within 1e-5 of Hairer's (libm's pair, on the dependency chain that ends
//! every step, cost about a fifth of a breakpoint-bound run). The first step is
//! Hairer's `HINIT` heuristic unless given. A rejected step whose retry
//! would be shorter than `min_step · max(1, |t|)` (default `1e-14 · max(1, |t|)`)
//! ends the run ([`SolveError::StepSizeUnderflow`]); so does reaching `max_steps`
//! attempted steps ([`SolveError::TooManySteps`]).
//!
//! # Breakpoints
//!
//! A sorted slice of times no step crosses (in `stow`, every hull-motion sample time
//! and the end time). A cursor walks it: it is never searched from the start, so
//! 10⁷ breakpoints cost O(1) per step (one binary search and one O(n) check that
//! they are sorted, per run). A step that would reach the next breakpoint, or fall
//! short of it by less than 1% (Hairer's stretch, so rounding leaves no sliver), is
//! set to end on it exactly (its last two stages are evaluated at the breakpoint's
//! exact value); one that would fall short by less than a step is replaced by two
//! equal steps. At a breakpoint the derivative is re-evaluated instead of reused
//! (FSAL), because the right-hand side may have a kink or jump there
//! ([`Options::reevaluate_at_breakpoints`]; for a right-hand side that is a pure
//! function of `(t, y, mode)` the value is the same as the last stage's, since that
//! stage is evaluated at the breakpoint's exact time, so `false` saves one evaluation
//! per breakpoint without changing the result).
//!
//! # Events
//!
//! After every accepted step each armed guard is checked at the step end **and at
//! [`Options::event_interior_points`] equally spaced points of the dense output**
//! (default 3), so a guard that dips below zero and comes back within one step is
//! still seen. A crossing of a guard armed Falling means a value `>= 0` followed by a
//! value `< 0`; Rising, `<= 0` then `> 0`; Either, one of the two. A guard exactly at
//! zero that then moves in its armed direction crosses (a drop from height 0).
//!
//! The first sub-interval with a crossing is shrunk on the dense output by a
//! bracketing root finder (Illinois regula falsi with a bisection safeguard) run on
//! all guards at once, so it closes on the earliest crossing of any guard, down to a
//! width of `max(event_time_tolerance, 4ε|t|)` (default `1e-12` s). **The event is taken
//! at the right end of the final bracket**, where the guard has strictly crossed: after
//! the reset a newly armed guard of the opposite direction starts on its correct side,
//! and the same crossing cannot fire again at the same instant.
//!
//! Every guard that crossed inside the final bracket (so its own root is within the
//! tolerance of the event time) is applied at the same instant, ordered by its own
//! secant root in the bracket, ties by guard index; before each, it is re-tested
//! against the mode and values left by the resets before it, and skipped if it no
//! longer crosses. The integrator then restarts at the event time from the reset
//! state: the derivative is re-evaluated, the controller's history is cleared, and the
//! first step is `min(step proposed before the event, HINIT estimate at the event)`.
//!
//! **Re-arming after a reset.** When a guard's own reset leaves it still armed in the
//! direction it crossed and strictly past zero, the first check after the event
//! decides. If the guard has moved back towards zero (the reset reversed it, as a
//! bounce does), it is re-armed at the value the reset left it at until it is back on
//! its uncrossed side: a bounce too weak to carry the state back to zero before it
//! falls again is then still an event (it would otherwise sink through the guard
//! unseen), and ever weaker bounces end in the Zeno check below. If it kept moving
//! away from zero (a reset that does not reverse it, such as an observation event
//! with no jump), the ordinary rule stands: it must come back to its uncrossed side
//! before it can cross again. (The decision is made at the first interior point of
//! the first step after the event; a bounce that rises and sinks back before that
//! point is not seen.)
//!
//! **Zeno.** More than [`Options::max_events_in_window`] events of one guard (default 100) within
//! `zeno_window · max(1, |t|)` seconds (default `1e-9 · max(1, |t|)`, relative because
//! event times near `t` are resolved only to about `ε|t|`) end the run with
//! [`SolveError::ZenoBehaviour`], naming the guard and the time of the last event.
//!
//! Non-finite values end the run with the time, the mode, the state vector and the
//! offending state or guard index ([`SolveError::NonFiniteDerivative`],
//! [`SolveError::NonFiniteState`], [`SolveError::NonFiniteGuard`],
//! [`SolveError::NonFiniteReset`]). The hot path checks only the error norm (which is
//! NaN when any stage or result is); the stage is then found on a cold path.
//!
//! # Output
//!
//! The observer receives every grid time ([`Grid`]) from the dense output, in order;
//! a grid time before an event in the same step sees the pre-event state and mode, a
//! grid time equal to the event time sees the post-event ones. Every applied event is
//! reported with the states before and after its reset ([`EventRecord`]); every
//! accepted step with its ends. [`Stats`] counts steps, rejections, right-hand-side
//! and guard evaluations, events, breakpoints and samples.
//!
//! # Cost per step
//!
//! Six right-hand-side evaluations (plus one at each breakpoint with the default
//! re-evaluation, one per event restart and one per `HINIT`); while any guard is
//! armed, one guard evaluation at the step end and one guard and one dense-output
//! evaluation at each interior point; one dense evaluation per grid time inside the
//! step (none for a grid time on the step start). No allocation, no dynamic dispatch.
//!
//! # Determinism
//!
//! No global state and no hashing: the same inputs give bit-identical outputs.

mod banded;
mod controller;
mod dopri5;
mod error;
mod events;
mod grid;
mod integrator;
mod linear;
mod observer;
mod options;
mod rosenbrock;
pub mod stiffness;
mod system;
mod workspace;

pub use error::SolveError;
pub use events::{sign_change_between, zero_between};
pub use grid::Grid;
pub use integrator::{Problem, integrate};
pub use linear::implicit_storage;
pub use observer::{EventRecord, IgnoreOutput, Observer, StepView};
pub use options::{
    MAX_EVENT_INTERIOR_POINTS, MAX_EVENTS_IN_WINDOW_LIMIT, Method, Options, SolverOption, Tolerance,
};
pub use system::{Direction, HybridSystem, Mode};
pub use workspace::{Stats, Workspace};
