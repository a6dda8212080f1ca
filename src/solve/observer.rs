//! What the integrator tells its caller while it runs: samples on the output grid,
//! every event with the state before and after its reset, and (for tests and
//! diagnostics) every accepted step.
//!
//! The observer is a generic parameter of [`integrate`](super::integrate), so calls
//! are static and inlined. A closure `FnMut(f64, &[f64], Mode)` is an observer that
//! only takes samples. This file deliberately stores nothing: recording is the
//! caller's business.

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
    pub mode_before: Mode,
    /// Mode the reset returned.
    pub mode_after: Mode,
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
    fn sample(&mut self, t: f64, y: &[f64], mode: Mode);

    /// An event was applied. Called in the order the resets are applied, before any
    /// grid time at or after the event is sampled. Default: ignored.
    fn event(&mut self, event: &EventRecord<'_>) {
        let _ = event;
    }

    /// A step from `t_start` to `t_end` was accepted (`t_end` is the event time when
    /// the step was cut short by an event). Default: ignored.
    fn step(&mut self, t_start: f64, t_end: f64) {
        let _ = (t_start, t_end);
    }
}

impl<F: FnMut(f64, &[f64], Mode)> Observer for F {
    #[inline]
    fn sample(&mut self, t: f64, y: &[f64], mode: Mode) {
        self(t, y, mode)
    }
}

/// An observer that ignores everything (for runs that only want the final state or
/// the statistics).
#[derive(Clone, Copy, Debug, Default)]
pub struct IgnoreOutput;

impl Observer for IgnoreOutput {
    #[inline]
    fn sample(&mut self, _t: f64, _y: &[f64], _mode: Mode) {}
}
