//! Reusable memory of the integrator, and the statistics of a run.
//!
//! A [`Workspace`] holds every vector an integration needs. It is sized at the start
//! of a run (allocating only when a run needs more than any before it) and never
//! during one, so parameter sweeps and fits running thousands of integrations reuse
//! one workspace without allocating. It also keeps the final state of the last run.
//! This file deliberately holds no numerics.

use super::dopri5::RungeKutta;
use super::events::ZenoMonitor;
use super::system::{Direction, Mode};

/// Counters of one integration run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps (a step cut short by an event counts once).
    pub steps: u64,
    /// Rejected step attempts.
    pub rejected_steps: u64,
    /// Right-hand-side evaluations (6 per attempted explicit step, 7 per implicit one and one
    /// per state for a Jacobian by differences, plus the initial one, one
    /// per initial-step estimate, one per breakpoint re-evaluation and one per
    /// restart after an event).
    pub rhs_evaluations: u64,
    /// Calls of [`HybridSystem::guards`](super::HybridSystem::guards).
    pub guard_evaluations: u64,
    /// Applied events (resets).
    pub events: u64,
    /// Breakpoints landed on.
    pub breakpoints: u64,
    /// Samples delivered to the observer.
    pub samples: u64,
    /// Jacobians evaluated by the implicit method (one per attempted step; 0 for the explicit
    /// method).
    pub jacobians: u64,
    /// Matrices factorised by the implicit method: one per attempted step whose matrix is not
    /// the last factorised one (a linear system at a steady step size reuses it).
    pub factorisations: u64,
    /// How the implicit method stored and factorised its matrix: `"banded"`, `"sparse"` or
    /// `"dense"`; `None` for the explicit method.
    pub matrix: Option<&'static str>,
}

/// Reusable buffers of the integrator. Create once with [`Workspace::new`] and pass
/// to every [`integrate`](super::integrate) call.
#[derive(Clone, Debug, Default)]
pub struct Workspace {
    /// The Runge–Kutta step's buffers; `rk.y` is the current state.
    pub(super) rk: RungeKutta,
    /// Dense-output evaluation scratch.
    pub(super) y_eval: Vec<f64>,
    /// The guards' rates at the left and right ends of the interval being checked, and
    /// at a trial point (when the system provides them).
    pub(super) rate_left: Vec<f64>,
    pub(super) rate_right: Vec<f64>,
    pub(super) rate_trial: Vec<f64>,
    /// The state being reset at an event.
    pub(super) y_event: Vec<f64>,
    /// Copy of the state before a reset, for the observer.
    pub(super) y_before: Vec<f64>,
    /// Guard values at the current time.
    pub(super) g_current: Vec<f64>,
    /// Guard values at the left end of a bracket.
    pub(super) g_lo: Vec<f64>,
    /// Guard values at the right end of a bracket.
    pub(super) g_hi: Vec<f64>,
    /// Guard values at a root-finder trial point.
    pub(super) g_trial: Vec<f64>,
    /// Crossing level of each guard (0, or the re-arming level after its own reset).
    pub(super) levels: Vec<f64>,
    /// Value a guard was left at by its own reset, strictly past zero, until the
    /// first check after the event decides its re-arming (NaN: none).
    pub(super) pending_levels: Vec<f64>,
    /// Armed direction of each guard in the current mode.
    pub(super) directions: Vec<Option<Direction>>,
    /// Simultaneous crossings of the current event, `(fraction, guard_index)`.
    pub(super) candidates: Vec<(f64, usize)>,
    /// Guards applied at the current event, with their crossing direction.
    pub(super) fired: Vec<(usize, Direction)>,
    /// Zeno monitor.
    pub(super) zeno: ZenoMonitor,
    /// Time reached by the last run.
    pub(super) final_time: f64,
    /// Mode at the end of the last run.
    pub(super) final_mode: Mode,
}

impl Workspace {
    /// An empty workspace; the first run sizes it.
    pub fn new() -> Self {
        Workspace::default()
    }

    /// The state at the end of the last run (empty before any run; after a failed
    /// run, the last accepted state).
    pub fn final_state(&self) -> &[f64] {
        &self.rk.y
    }

    /// The time reached by the last run (of the last accepted state after a failed
    /// run).
    pub fn final_time(&self) -> f64 {
        self.final_time
    }

    /// The mode at the end of the last run.
    pub fn final_mode(&self) -> &Mode {
        &self.final_mode
    }

    /// Size every buffer for a run (allocates only when growing).
    pub(super) fn prepare(&mut self, n_states: usize, n_guards: usize, max_events_in_window: usize) {
        self.rk.resize(n_states);
        for buffer in [&mut self.y_eval, &mut self.y_event, &mut self.y_before] {
            buffer.resize(n_states, 0.0);
        }
        for buffer in [
            &mut self.g_current,
            &mut self.g_lo,
            &mut self.g_hi,
            &mut self.g_trial,
            &mut self.levels,
            &mut self.rate_left,
            &mut self.rate_right,
            &mut self.rate_trial,
        ] {
            buffer.clear();
            buffer.resize(n_guards, 0.0);
        }
        self.pending_levels.clear();
        self.pending_levels.resize(n_guards, f64::NAN);
        self.directions.clear();
        self.directions.resize(n_guards, None);
        self.candidates.clear();
        self.candidates.reserve(n_guards);
        self.fired.clear();
        self.fired.reserve(n_guards);
        self.zeno.reset(n_guards, max_events_in_window);
    }
}
