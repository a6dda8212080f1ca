//! What the integrator tells its caller while it runs: samples on the output grid,
//! every event with the state before and after its reset, and (for tests and
//! diagnostics) every accepted step.
//!
//! The observer is a generic parameter of [`integrate`](super::integrate), so calls
//! are static and inlined. A closure `FnMut(f64, &[f64], &Mode)` is an observer that
//! only takes samples. This file deliberately stores nothing: recording is the
//! caller's business.

use super::dopri5::RungeKutta;
use super::system::{Direction, Mode};

/// One applied event, as reported to [`Observer::event`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventRecord<'a> {
    /// Event time: the right end of the final root bracket, where the guard has
    /// strictly crossed.
    pub time: f64,
    /// The guard whose reset was applied.
    pub guard_index: usize,
    /// The direction the guard crossed in ([`Direction::Rising`] or
    /// [`Direction::Falling`]).
    pub direction: Direction,
    /// Mode before the reset.
    pub mode_before: &'a Mode,
    /// Mode the reset returned.
    pub mode_after: &'a Mode,
    /// State just before the reset (after earlier resets at the same instant).
    pub state_before: &'a [f64],
    /// State after the reset.
    pub state_after: &'a [f64],
}

/// Receives the output of an integration run.
pub trait Observer {
    /// The state at grid time `t`, in `mode`. Called once per grid time, in grid
    /// order. A grid time before an event in the same step sees the pre-event state
    /// and mode; a grid time equal to the event time sees the post-event ones.
    fn sample(&mut self, t: f64, y: &[f64], mode: &Mode);

    /// An event was applied. Called in the order the resets are applied, before any
    /// grid time at or after the event is sampled. Default: ignored.
    fn event(&mut self, event: &EventRecord<'_>) {
        let _ = event;
    }

    /// A step was accepted, from `step.t_start` to `step.t_end` (the event time when the
    /// step was cut short by an event). Called after the samples before `t_end`, and
    /// before any event at `t_end`. Default: ignored.
    fn step(&mut self, step: &StepView<'_>) {
        let _ = step;
    }

    /// Whether [`Observer::step`] needs the solution inside the step
    /// ([`StepView::state_at`]); the integrator then prepares the dense output of every
    /// step, which costs a few vector operations. Default: no.
    fn wants_dense(&self) -> bool {
        false
    }
}

/// One accepted step as an observer sees it: its span, its mode, and (when the observer
/// [wants it](Observer::wants_dense)) the continuous solution across it.
pub struct StepView<'a> {
    /// Start time.
    pub t_start: f64,
    /// End time: the step's end, or the event time that cut it short.
    pub t_end: f64,
    /// The mode throughout.
    pub mode: &'a Mode,
    /// The full step's size, the scale of the dense output's `θ`.
    pub(super) h: f64,
    /// The state at `t_end`, exactly as the integrator continues from it.
    pub(super) end: &'a [f64],
    /// The step's buffers, with the dense output prepared when the observer wants it.
    pub(super) rk: &'a RungeKutta,
    pub(super) dense: bool,
}

impl StepView<'_> {
    /// The state at the start.
    pub fn start_state(&self) -> &[f64] {
        &self.rk.y
    }

    /// The state at the end (before any event there).
    pub fn end_state(&self) -> &[f64] {
        self.end
    }

    /// The continuous solution at `t` in `[t_start, t_end]` into `out` (the integrator's
    /// 4th-order dense output; exactly the start and end states at the ends). Only for an
    /// observer that [wants it](Observer::wants_dense); otherwise it panics.
    pub fn state_at(&self, t: f64, out: &mut [f64]) {
        assert!(self.dense, "the observer did not ask for the dense output");
        if t <= self.t_start {
            out.copy_from_slice(&self.rk.y);
        } else if t >= self.t_end {
            out.copy_from_slice(self.end);
        } else {
            self.rk.dense_state((t - self.t_start) / self.h, out);
        }
    }
}

impl<F: FnMut(f64, &[f64], &Mode)> Observer for F {
    #[inline]
    fn sample(&mut self, t: f64, y: &[f64], mode: &Mode) {
        self(t, y, mode)
    }
}

/// An observer that ignores everything (for runs that only want the final state or
/// the statistics).
#[derive(Clone, Copy, Debug, Default)]
pub struct IgnoreOutput;

impl Observer for IgnoreOutput {
    #[inline]
    fn sample(&mut self, _t: f64, _y: &[f64], _mode: &Mode) {}
}
