//! Running a compiled system: start conditions, the hull inputs, the integrator, and the
//! record of outputs and events.
//!
//! [`simulate`] joins a [`System`] and a [`Backend`] to the integrator in `solve` (which knows
//! nothing of the IR) through [`Driven`], an implementation of the integrator's
//! `HybridSystem` trait. Outputs are sampled on the fixed grid of `simulate { sample = ... }`
//! from the dense output, each evaluated in the mode valid at its instant; every event is
//! recorded with the particle's velocity before and after it.
//!
//! No IO happens here: motions come in already read (see [`motions`] for turning a system's
//! motion specifications into motions through a `Loader`).

pub mod fatigue;
mod inputs;
mod motions;
mod record;
#[cfg(test)]
mod tests;

use std::time::Instant;

pub use inputs::{Inputs, breakpoints, end_of_motion};
pub use motions::{LoadedMotions, MotionError, load_motions};
pub use record::{
    EventKind, EventRecord, NonFiniteOutput, OnlineSummary, OutputSummary, ReversalFilter, RunRecord,
    summarize,
};

use crate::diag::Span;
use crate::expr::ExprId;
use crate::ir::switches::{Switch, SwitchKind};
use crate::ir::{Backend, System, start};
use crate::motion::Motion;
use crate::sema::scenario::Until;
use crate::solve::{
    self, Direction, Grid, HybridSystem, Mode, Observer, Options, Problem, SolveError, StepView, Workspace,
};

/// A run's progress is reported every this many output samples (never per step or per
/// right-hand side, so it costs nothing measurable).
pub const PROGRESS_EVERY_SAMPLES: usize = 2000;

/// The most output values (samples × outputs) a run stores without `--force`.
pub const MAX_OUTPUT_VALUES: usize = 100_000_000;

/// The most output samples a run may have, even with `--force` (a sample interval or an end
/// time that would need more is refused before the run, with the numbers).
pub const MAX_SAMPLES: usize = 1 << 30;

/// How to run, beyond what the system says.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Overrides `simulate { until = ... }`.
    pub until: Option<f64>,
    /// Skip the output-size limit.
    pub force: bool,
    /// Record the hidden outputs too (fatigue stresses).
    pub hidden_outputs: bool,
    /// Keep the samples (`RunRecord::times` and `series`). Without them a run keeps only
    /// the summaries, the reversals and the events: what fatigue and sweeps need.
    pub keep_series: bool,
    /// Keep the reversals of the outputs the author named too (`run --reversals`); those of
    /// the hidden outputs (the fatigue stresses) are always kept. Their summaries are kept
    /// either way.
    pub visible_reversals: bool,
    /// Follow the outputs between samples (their extrema on the dense output). Always on
    /// for results; off only to measure what it costs (`benches/run.rs`): the summaries
    /// and the fatigue histories then miss every peak between samples.
    pub between_samples: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            until: None,
            force: false,
            hidden_outputs: true,
            keep_series: true,
            visible_reversals: true,
            between_samples: true,
        }
    }
}

/// Why a run did not complete.
#[derive(Debug, Clone, PartialEq)]
pub struct RunError {
    /// What went wrong, in full.
    pub message: String,
    /// The model element involved, when there is one.
    pub span: Option<Span>,
}

/// The system the integrator drives: a backend, the inputs and the parameters.
pub struct Driven<'a, B: Backend> {
    backend: B,
    inputs: Inputs<'a>,
    params: &'a [f64],
    bits: Vec<u32>,
    /// `None` when the gaps' rates read the inputs (then they are interpolated for each
    /// call); else zeros in their place, since a gap is a state or a difference of states and
    /// its rate needs no hull motion.
    rates_without_inputs: Option<Vec<f64>>,
}

impl<B: Backend> HybridSystem for Driven<'_, B> {
    fn n_states(&self) -> usize {
        self.backend.n_states()
    }

    fn n_guards(&self) -> usize {
        self.bits.len()
    }

    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], mode: Mode, dydt: &mut [f64]) {
        let u = self.inputs.at(t);
        self.backend.rhs(t, y, u, self.params, mode, dydt);
    }

    #[inline]
    fn guards(&mut self, t: f64, y: &[f64], mode: Mode, g: &mut [f64]) {
        let u = self.inputs.at(t);
        self.backend.guards(t, y, u, self.params, mode, g);
    }

    fn guard_rates(&mut self, t: f64, y: &[f64], mode: Mode, out: &mut [f64]) -> bool {
        match &self.rates_without_inputs {
            Some(zeros) => self.backend.guard_rates(t, y, zeros, self.params, mode, out),
            None => {
                self.inputs.set_slopes(t);
                let u = self.inputs.with_slopes_at(t);
                self.backend.guard_rates(t, y, u, self.params, mode, out);
            }
        }
        true
    }

    fn guard_direction(&self, i: usize, mode: Mode) -> Option<Direction> {
        // Free: a touchdown is a falling gap. In contact: a lift-off is a rising one.
        if (mode >> self.bits[i]) & 1 == 0 { Some(Direction::Falling) } else { Some(Direction::Rising) }
    }

    fn reset(&mut self, i: usize, t: f64, y: &mut [f64], mode: Mode) -> Mode {
        let bit = 1u64 << self.bits[i];
        if mode & bit != 0 {
            return mode & !bit;
        }
        let u = self.inputs.at(t);
        let stays = self.backend.touchdown(i, t, y, u, self.params, mode);
        if stays { mode | bit } else { mode }
    }
}

/// Records samples and events as the integrator reports them, and follows every recorded
/// output between samples: each accepted step is searched for the outputs' extrema on the
/// dense output, with the outputs' time derivatives (`System::output_rates`), so that the
/// summaries and the reversals fatigue counts hold the true peaks (docs/physics.md §9).
struct Recorder<'a, B: Backend> {
    backend: B,
    inputs: Inputs<'a>,
    params: &'a [f64],
    columns: Vec<usize>,
    values: Vec<f64>,
    record: RunRecord,
    system: &'a System,
    progress: &'a mut dyn FnMut(f64),
    samples_since_progress: usize,
    /// Each guard's particle mass, kg, for the impulses.
    particle_masses: Vec<f64>,
    /// Whether the samples are kept (`RunOptions::keep_series`).
    keep_series: bool,
    /// Whether the outputs are followed between samples (`RunOptions::between_samples`).
    between_samples: bool,
    /// Per recorded column, the turning points seen so far.
    filters: Vec<ReversalFilter>,
    /// Per recorded column, whether its reversals are kept (`RunOptions::visible_reversals`).
    with_reversals: Vec<bool>,
    /// Scratch: outputs and rates at a step's start and end, and at a trial point.
    start_values: Vec<f64>,
    end_values: Vec<f64>,
    start_rates: Vec<f64>,
    end_rates: Vec<f64>,
    trial_rates: Vec<f64>,
    trial_state: Vec<f64>,
    /// Extrema found in the current step, `(t, column)`, sorted by time before use.
    found: Vec<(f64, usize)>,
    /// The time whose outputs `end_values` holds, when no event has happened since.
    values_at: Option<f64>,
    /// Scratch for the switching functions, where the outputs stop being smooth.
    switching: Switching,
    /// The recorded columns whose outputs are curved (`System::curved_outputs`), and the
    /// knots their steps are cut at.
    curved_columns: Vec<usize>,
    output_knots: Knots,
}

/// The switching functions of a step (`System::switches`) and what the recorder needs to
/// split the step at their branches.
#[derive(Debug, Default)]
struct Switching {
    /// Their values and rates at the step's start and end, and values at a trial point.
    start: Vec<f64>,
    end: Vec<f64>,
    start_rates: Vec<f64>,
    end_rates: Vec<f64>,
    trial: Vec<f64>,
    /// The branch changes in the step: `(before, after)`, a time on each side, in time order.
    cuts: Vec<(f64, f64)>,
    /// The knots of the step for the switching functions.
    knots: Knots,
    /// The step's end values and rates of the outputs, kept while the pieces are searched.
    held_values: Vec<f64>,
    held_rates: Vec<f64>,
    /// The last step's end: the switching functions (NaN before the first step), the time,
    /// the state and the mode.
    last_end: Vec<f64>,
    last_time: f64,
    last_state: Vec<f64>,
    last_mode: Mode,
}

/// A pole's function that comes within this fraction of its size over an interval to zero,
/// at an extremum, touches zero: `1 / (1 - sin(x))` at `x = π/2`, located to
/// [`EXTREMUM_TIME_TOLERANCE`], comes far closer.
const TOUCHING_ZERO: f64 = 1e-9;

/// A curved function (`ir::switches::Degree`) is resolved on an interval when the cubic
/// through its ends' values and rates is within this fraction of its size at the test
/// points: then it has no turn the cubic test misses that moves it by more.
const RESOLUTION: f64 = 1e-6;

/// How many times an interval of a step is halved at most to resolve a curved function
/// (2^12 intervals in a step): beyond, the function is noise at the step's scale.
const MAX_HALVINGS: u8 = 12;

/// Times inside a step and, at each, the values and rates of a family of functions (the
/// outputs, or the switching functions), between which every curved one of them is
/// resolved.
#[derive(Debug, Default)]
struct Knots {
    times: Vec<f64>,
    /// `width` values per knot.
    values: Vec<f64>,
    rates: Vec<f64>,
    width: usize,
    /// How often the interval after each knot was halved.
    halvings: Vec<u8>,
    /// Scratch for a trial point.
    trial_values: Vec<f64>,
    trial_rates: Vec<f64>,
}

impl Knots {
    /// One knot at `t` for a family of `width` functions.
    fn reset(&mut self, width: usize, t: f64, (values, rates): (&[f64], &[f64])) {
        self.width = width;
        self.times.clear();
        self.values.clear();
        self.rates.clear();
        self.halvings.clear();
        self.push(t, (values, rates));
    }

    /// A knot after the last.
    fn push(&mut self, t: f64, (values, rates): (&[f64], &[f64])) {
        self.times.push(t);
        self.values.extend_from_slice(&values[..self.width]);
        self.rates.extend_from_slice(&rates[..self.width]);
        self.halvings.push(0);
    }

    fn len(&self) -> usize {
        self.times.len()
    }

    /// Function `j`'s value and rate at knot `i`.
    fn at(&self, i: usize, j: usize) -> (f64, f64) {
        (self.values[i * self.width + j], self.rates[i * self.width + j])
    }

    /// Halves intervals until the cubic through each interval's ends fits every function of
    /// `curved` at the test points (the interval's middle; its quarters too, the first time,
    /// so that a function periodic over the interval is not taken for flat). `eval` gives
    /// the family's values and rates at a time.
    fn refine(&mut self, curved: &[usize], eval: &mut impl FnMut(f64, &mut [f64], &mut [f64])) {
        let w = self.width;
        self.trial_values.resize(w, 0.0);
        self.trial_rates.resize(w, 0.0);
        let (mut mid_values, mut mid_rates) = (vec![0.0; w], vec![0.0; w]);
        let mut i = 0;
        while i + 1 < self.len() {
            let halvings = self.halvings[i];
            if halvings >= MAX_HALVINGS {
                i += 1;
                continue;
            }
            let (ta, tb) = (self.times[i], self.times[i + 1]);
            let mid = 0.5 * (ta + tb);
            eval(mid, &mut mid_values, &mut mid_rates);
            let mut resolved = self.fits(i, curved, 0.5, &mid_values, &mid_rates);
            if resolved && halvings == 0 {
                for theta in [0.25, 0.75] {
                    let mut values = std::mem::take(&mut self.trial_values);
                    let mut rates = std::mem::take(&mut self.trial_rates);
                    eval(ta + theta * (tb - ta), &mut values, &mut rates);
                    resolved &= self.fits(i, curved, theta, &values, &rates);
                    (self.trial_values, self.trial_rates) = (values, rates);
                }
            }
            if resolved {
                i += 1;
                continue;
            }
            self.times.insert(i + 1, mid);
            let at = (i + 1) * w;
            self.values.splice(at..at, mid_values.iter().copied());
            self.rates.splice(at..at, mid_rates.iter().copied());
            self.halvings[i] = halvings + 1;
            self.halvings.insert(i + 1, halvings + 1);
        }
    }

    /// Whether the cubic Hermite interpolant of each `curved` function on interval `i`
    /// matches `values` and `rates` at `θ` (within [`RESOLUTION`] of the function's size).
    fn fits(&self, i: usize, curved: &[usize], theta: f64, values: &[f64], rates: &[f64]) -> bool {
        let span = self.times[i + 1] - self.times[i];
        let t = theta;
        let (h00, h10, h01, h11) = (
            2.0 * t * t * t - 3.0 * t * t + 1.0,
            t * t * t - 2.0 * t * t + t,
            -2.0 * t * t * t + 3.0 * t * t,
            t * t * t - t * t,
        );
        let (d00, d10, d01, d11) = (
            6.0 * t * t - 6.0 * t,
            3.0 * t * t - 4.0 * t + 1.0,
            -6.0 * t * t + 6.0 * t,
            3.0 * t * t - 2.0 * t,
        );
        curved.iter().all(|&j| {
            let ((o0, r0), (o1, r1)) = (self.at(i, j), self.at(i + 1, j));
            let (v, r) = (values[j], rates[j]);
            if !(v.is_finite()
                && r.is_finite()
                && o0.is_finite()
                && o1.is_finite()
                && r0.is_finite()
                && r1.is_finite())
            {
                // Nothing to resolve: a value that is not finite is noted where it is taken.
                return true;
            }
            let h = h00 * o0 + h10 * span * r0 + h01 * o1 + h11 * span * r1;
            let dh = (d00 * o0 + d10 * span * r0 + d01 * o1 + d11 * span * r1) / span;
            let size = o0.abs().max(o1.abs()).max(v.abs());
            let rate_size = (r0.abs().max(r1.abs()).max(r.abs())) * span;
            (v - h).abs() <= RESOLUTION * size && (r - dh).abs() * span <= RESOLUTION * rate_size.max(size)
        })
    }
}

/// An output's extremum is located to this fraction of its step in time: its value is then
/// exact to about the square of it, relative to the output's change over the step.
const EXTREMUM_TIME_TOLERANCE: f64 = 1e-9;

impl<B: Backend> Recorder<'_, B> {
    /// The values at the start of the run.
    fn start(&mut self, t: f64, y: &[f64], mode: Mode) {
        let u = self.inputs.at(t);
        self.backend.outputs(t, y, u, self.params, mode, &mut self.values);
        self.take_point(t, y, mode);
    }

    /// `self.values` at `t` (state `y`, `mode`) are a point of the solution: into the
    /// summaries and reversals.
    fn take_point(&mut self, t: f64, y: &[f64], mode: Mode) {
        for k in 0..self.columns.len() {
            self.take_value(k, t, y, mode);
        }
    }

    /// Column `k`'s value in `self.values` at `t`, into its summary and reversals. A value
    /// that is not finite between samples is noted as one at a sample is (W0702; fatigue
    /// refuses the case): the filter would leave it out unseen.
    fn take_value(&mut self, k: usize, t: f64, y: &[f64], mode: Mode) {
        let v = self.values[self.columns[k]];
        if !v.is_finite() {
            // Counted with the samples when a sample sees it; noted with no count otherwise.
            if !self.record.non_finite.iter().any(|n| n.column == k) {
                let u = self.inputs.at(t).to_vec();
                note_non_finite(&mut self.record.non_finite, k, t, y, &u, mode);
                if let Some(n) = self.record.non_finite.last_mut() {
                    n.count = 0;
                }
            }
            return;
        }
        self.record.summaries[k].point(t, v);
        if self.with_reversals[k] {
            self.filters[k].push(t, v, &mut self.record.reversals[k]);
        }
    }

    /// The outputs' rates at `t` on the step's dense output, into `trial_rates`.
    fn rates_at(&mut self, step: &StepView<'_>, t: f64) {
        step.state_at(t, &mut self.trial_state);
        let u = self.inputs.with_slopes_at(t);
        self.backend.output_rates(t, &self.trial_state, u, self.params, step.mode, &mut self.trial_rates);
    }

    /// Finds the extrema of recorded column `k` (output `c`) inside `(t0, t1)`, a piece of the
    /// step where the outputs are smooth, into `found`; `start_*` and `end_*` hold the
    /// outputs and rates at its ends.
    fn search_column(&mut self, step: &StepView<'_>, (t0, t1): (f64, f64), k: usize, c: usize) {
        let ends = ((self.start_values[c], self.start_rates[c]), (self.end_values[c], self.end_rates[c]));
        let tolerance = EXTREMUM_TIME_TOLERANCE * (step.t_end - step.t_start);
        let rate = |t: f64| {
            self.rates_at(step, t);
            self.trial_rates[c]
        };
        let (times, n) = extrema_between(rate, (t0, t1), ends, tolerance);
        self.found.extend(times[..n].iter().map(|&t| (t, k)));
    }
}

impl<B: Backend> Recorder<'_, B> {
    /// The extrema of every recorded column inside the piece `(t0, t1)` of the step (see
    /// [`Recorder::search_column`]), into their summaries and filters.
    fn search_piece(&mut self, step: &StepView<'_>, piece: (f64, f64)) {
        self.found.clear();
        for k in 0..self.columns.len() {
            if !self.system.curved_outputs[self.columns[k]] {
                self.search_column(step, piece, k, self.columns[k]);
            }
        }
        if !self.curved_columns.is_empty() {
            self.search_curved(step, piece);
        }
        if self.found.is_empty() {
            return;
        }
        // Each column's extrema in time order, into its own summary and filter only: a
        // column's history is then the same whatever else is recorded beside it.
        self.found.sort_by(|a, b| a.0.total_cmp(&b.0));
        for i in 0..self.found.len() {
            let (t, k) = self.found[i];
            step.state_at(t, &mut self.trial_state);
            let u = self.inputs.at(t);
            self.backend.outputs(t, &self.trial_state, u, self.params, step.mode, &mut self.values);
            let y = std::mem::take(&mut self.trial_state);
            self.take_value(k, t, &y, step.mode);
            self.trial_state = y;
        }
    }

    /// The extrema of the curved columns inside the piece `(t0, t1)` into `found`: the piece
    /// is cut until each is resolved (see [`Knots::refine`]), and each interval searched.
    fn search_curved(&mut self, step: &StepView<'_>, (t0, t1): (f64, f64)) {
        let mut knots = std::mem::take(&mut self.output_knots);
        knots.reset(self.system.outputs.len(), t0, (&self.start_values, &self.start_rates));
        knots.push(t1, (&self.end_values, &self.end_rates));
        let curved: Vec<usize> = self.curved_columns.iter().map(|&k| self.columns[k]).collect();
        let (p, mode) = (self.params, step.mode);
        let mut eval = |t: f64, values: &mut [f64], rates: &mut [f64]| {
            step.state_at(t, &mut self.trial_state);
            let u = self.inputs.with_slopes_at(t);
            self.backend.outputs(t, &self.trial_state, u, p, mode, values);
            self.backend.output_rates(t, &self.trial_state, u, p, mode, rates);
        };
        knots.refine(&curved, &mut eval);
        let tolerance = EXTREMUM_TIME_TOLERANCE * (step.t_end - step.t_start);
        for &k in &self.curved_columns.clone() {
            let c = self.columns[k];
            for i in 0..knots.len() - 1 {
                let rate = |t: f64| {
                    self.rates_at(step, t);
                    self.trial_rates[c]
                };
                let interval = (knots.times[i], knots.times[i + 1]);
                let (times, n) =
                    extrema_between(rate, interval, (knots.at(i, c), knots.at(i + 1, c)), tolerance);
                self.found.extend(times[..n].iter().map(|&t| (t, k)));
            }
        }
        self.output_knots = knots;
    }

    /// The outputs and their rates at `t` on the step's dense output, into `end_values` and
    /// `end_rates`.
    fn piece_end_at(&mut self, step: &StepView<'_>, t: f64) {
        step.state_at(t, &mut self.trial_state);
        let u = self.inputs.with_slopes_at(t);
        let (y, p, mode) = (&self.trial_state, self.params, step.mode);
        self.backend.outputs(t, y, u, p, mode, &mut self.end_values);
        self.backend.output_rates(t, y, u, p, mode, &mut self.end_rates);
    }

    /// `self.values` at `t` on the step's dense output are a point of the solution.
    fn take_point_on(&mut self, step: &StepView<'_>, t: f64) {
        step.state_at(t, &mut self.trial_state);
        let y = std::mem::take(&mut self.trial_state);
        self.take_point(t, &y, step.mode);
        self.trial_state = y;
    }

    /// The switching functions' rates at `t` on the step's dense output, into
    /// `switching.trial`.
    fn switch_rates_at(&mut self, step: &StepView<'_>, t: f64) {
        step.state_at(t, &mut self.trial_state);
        let u = self.inputs.with_slopes_at(t);
        self.backend.switch_rates(t, &self.trial_state, u, self.params, step.mode, &mut self.switching.trial);
    }

    /// The switching functions at `t` on the step's dense output, into `switching.trial`.
    fn switches_at(&mut self, step: &StepView<'_>, t: f64) {
        step.state_at(t, &mut self.trial_state);
        let u = self.inputs.at(t);
        self.backend.switches(t, &self.trial_state, u, self.params, step.mode, &mut self.switching.trial);
    }

    /// Locates every sign change of a switching function inside the step: the branch
    /// changes into `switching.cuts` (true if there is any), and a pole where it is live
    /// noted as a value that is not finite.
    fn find_cuts(&mut self, step: &StepView<'_>) -> bool {
        let (t0, t1) = (step.t_start, step.t_end);
        let (p, mode) = (self.params, step.mode);
        let w = &mut self.switching;
        let u = self.inputs.with_slopes_at(t0);
        self.backend.switches(t0, step.start_state(), u, p, mode, &mut w.start);
        self.backend.switch_rates(t0, step.start_state(), u, p, mode, &mut w.start_rates);
        let u = self.inputs.with_slopes_at(t1);
        self.backend.switches(t1, step.end_state(), u, p, mode, &mut w.end);
        self.backend.switch_rates(t1, step.end_state(), u, p, mode, &mut w.end_rates);
        w.cuts.clear();
        let tolerance = EXTREMUM_TIME_TOLERANCE * (t1 - t0);
        // The knots between which every switching function is resolved: the step's ends,
        // and more where a curved one turns too much for the cubic test.
        let mut knots = std::mem::take(&mut self.switching.knots);
        knots.reset(self.system.switches.len(), t0, (&self.switching.start, &self.switching.start_rates));
        knots.push(t1, (&self.switching.end, &self.switching.end_rates));
        if self.system.switches.iter().any(|w| w.curved) {
            let curved: Vec<usize> =
                (0..self.system.switches.len()).filter(|&j| self.system.switches[j].curved).collect();
            let mut eval = |t: f64, values: &mut [f64], rates: &mut [f64]| {
                step.state_at(t, &mut self.trial_state);
                let u = self.inputs.with_slopes_at(t);
                self.backend.switches(t, &self.trial_state, u, p, mode, values);
                self.backend.switch_rates(t, &self.trial_state, u, p, mode, rates);
            };
            knots.refine(&curved, &mut eval);
        }
        let system = self.system;
        for (j, switch) in system.switches.iter().enumerate() {
            // The function's size over the step, beside which a zero it touches is nothing.
            let size = (0..knots.len()).fold(0.0_f64, |m, i| m.max(knots.at(i, j).0.abs()));
            for i in 0..knots.len() - 1 {
                let (ta, tb) = (knots.times[i], knots.times[i + 1]);
                let ends = (knots.at(i, j), knots.at(i + 1, j));
                // The sign changes lie between the interval's ends and the function's extrema.
                let rate = |t: f64| {
                    self.switch_rates_at(step, t);
                    self.switching.trial[j]
                };
                let (extrema, n) = extrema_between(rate, (ta, tb), ends, tolerance);
                let mut points = [(ta, ends.0.0), (0.0, 0.0), (0.0, 0.0), (tb, ends.1.0)];
                for (e, &t) in extrema[..n].iter().enumerate() {
                    self.switches_at(step, t);
                    points[1 + e] = (t, self.switching.trial[j]);
                }
                points.copy_within(3..4, 1 + n);
                let points = &points[..n + 2];
                if switch.kind == SwitchKind::Pole {
                    // A zero the function touches without changing sign (`1 - sin(x)`): an
                    // extremum whose value is nothing beside the function's size.
                    let size = points.iter().fold(size, |m, p| m.max(p.1.abs()));
                    for &(t, value) in &points[1..n + 1] {
                        if value.abs() <= TOUCHING_ZERO * size {
                            self.note_pole_on(step, switch, t);
                        }
                    }
                }
                for pair in points.windows(2) {
                    let (a, b) = (pair[0], pair[1]);
                    // Strictly opposite signs (a zero or NaN end is no change).
                    if a.1 * b.1 >= 0.0 || (a.1 * b.1).is_nan() {
                        continue;
                    }
                    let f = |t: f64| {
                        self.switches_at(step, t);
                        self.switching.trial[j]
                    };
                    let (before, after) = solve::sign_change_between(f, a, b, tolerance);
                    match switch.kind {
                        SwitchKind::Branch => self.switching.cuts.push((before, after)),
                        SwitchKind::Pole => {
                            self.note_pole_on(step, switch, before);
                            self.note_pole_on(step, switch, after);
                        }
                    }
                }
            }
        }
        self.switching.knots = knots;
        self.poles_since_last_step(step);
        let cuts = &mut self.switching.cuts;
        cuts.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Two branches that change together are one cut.
        cuts.dedup_by(|later, earlier| later.0 <= earlier.1);
        !cuts.is_empty()
    }

    /// A pole at `t` (state `y`, `mode`): every recorded output that one of the switch's
    /// operations reaches there (whose value would not be finite if the operation's were
    /// infinite, of either sign: `min` and `max` pass one of them) is noted as not finite,
    /// with that operation as its origin.
    #[cold]
    fn note_pole(&mut self, switch: &Switch, t: f64, y: &[f64], mode: Mode) {
        let u = self.inputs.at(t).to_vec();
        let pool = &self.system.pool;
        for k in 0..self.columns.len() {
            if self.record.non_finite.iter().any(|n| n.column == k) {
                continue;
            }
            let output = self.system.outputs[self.columns[k]].expr;
            let mut memo = std::collections::HashMap::new();
            let value =
                pool.eval_with(output, &mut memo, &mut |node| leaf_value(node, t, y, &u, self.params, mode));
            if value.is_some_and(|v| !v.is_finite()) {
                // Not finite by itself here: the operation that made it is found from the state.
                note_non_finite(&mut self.record.non_finite, k, t, y, &u, mode);
                if let Some(n) = self.record.non_finite.last_mut() {
                    n.count = 0;
                }
                continue;
            }
            let reaches = |operation: ExprId, infinity: f64| {
                let mut memo = std::collections::HashMap::from([(operation, infinity)]);
                let value = pool
                    .eval_with(output, &mut memo, &mut |node| leaf_value(node, t, y, &u, self.params, mode));
                value.is_some_and(|v| !v.is_finite())
            };
            let live = switch
                .operations
                .iter()
                .copied()
                .find(|&op| reaches(op, f64::INFINITY) || reaches(op, f64::NEG_INFINITY));
            if let Some(operation) = live {
                note_non_finite(&mut self.record.non_finite, k, t, y, &u, mode);
                if let Some(n) = self.record.non_finite.last_mut() {
                    n.count = 0;
                    n.origin = Some(operation);
                }
            }
        }
    }

    /// [`Recorder::note_pole`] at `t` on the step's dense output.
    fn note_pole_on(&mut self, step: &StepView<'_>, switch: &Switch, t: f64) {
        step.state_at(t, &mut self.trial_state);
        let y = std::mem::take(&mut self.trial_state);
        self.note_pole(switch, t, &y, step.mode);
        self.trial_state = y;
    }

    /// Poles at the step's start, where a pole's function changed sign (or is zero) since the
    /// last step's end: at an event, which ends a step where a gap is zero.
    fn poles_since_last_step(&mut self, step: &StepView<'_>) {
        let mut w = std::mem::take(&mut self.switching);
        let system = self.system;
        for (j, switch) in system.switches.iter().enumerate() {
            if switch.kind == SwitchKind::Pole && w.last_end[j] * w.start[j] <= 0.0 {
                self.note_pole(switch, w.last_time, &w.last_state, w.last_mode);
                self.note_pole(switch, step.t_start, step.start_state(), step.mode);
            }
        }
        // This step's end, for the next.
        w.last_end.copy_from_slice(&w.end);
        w.last_state.copy_from_slice(step.end_state());
        (w.last_time, w.last_mode) = (step.t_end, step.mode);
        self.switching = w;
    }
}

/// The local extrema inside `(t0, t1)` of a smooth function with values and rates `(o, r)`
/// at the ends and rate `rate(t)`, each located to `tolerance` in time: a sign change of the
/// rate between the ends is one; with the same sign at both, the cubic through the ends
/// tells whether a peak and a valley may lie between, and the rate at its turning point
/// decides. Returns the times and how many (at most two).
fn extrema_between(
    mut rate: impl FnMut(f64) -> f64,
    (t0, t1): (f64, f64),
    ((o0, a), (o1, b)): ((f64, f64), (f64, f64)),
    tolerance: f64,
) -> ([f64; 2], usize) {
    if !(a.is_finite() && b.is_finite()) {
        return ([0.0; 2], 0);
    }
    if a * b < 0.0 {
        return ([solve::zero_between(rate, (t0, a), (t1, b), tolerance), 0.0], 1);
    }
    let span = t1 - t0;
    let Some(vertex) = cubic_turning_point(o0, o1, a * span, b * span) else {
        return ([0.0; 2], 0);
    };
    let tv = t0 + vertex * span;
    let rv = rate(tv);
    if !(rv.is_finite() && rv * a < 0.0) {
        return ([0.0; 2], 0);
    }
    let first = solve::zero_between(&mut rate, (t0, a), (tv, rv), tolerance);
    let second = solve::zero_between(&mut rate, (tv, rv), (t1, b), tolerance);
    ([first, second], 2)
}

/// Where the cubic through values `o0`, `o1` and slopes `m0`, `m1` (per unit of `θ`) at
/// `θ = 0` and `1` turns inside `(0, 1)`, when its slope changes sign there: the point that
/// decides whether a peak and a valley, or two zero crossings, lie between two ends that do
/// not show them.
fn cubic_turning_point(o0: f64, o1: f64, m0: f64, m1: f64) -> Option<f64> {
    if m0 == 0.0 || m1 == 0.0 || m0 * m1 < 0.0 {
        return None;
    }
    let qa = 6.0 * o0 + 3.0 * m0 - 6.0 * o1 + 3.0 * m1;
    let qb = -6.0 * o0 - 4.0 * m0 + 6.0 * o1 - 2.0 * m1;
    let qc = m0;
    if qa == 0.0 || qb * qb - 4.0 * qa * qc <= 0.0 {
        return None;
    }
    let vertex = -qb / (2.0 * qa);
    (vertex > 0.0 && vertex < 1.0).then_some(vertex)
}

/// The value of a leaf of an expression at a point of the run.
fn leaf_value(node: crate::expr::Node, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: Mode) -> Option<f64> {
    use crate::expr::Node;
    match node {
        Node::Time => Some(t),
        Node::Param(i) => p.get(i as usize).copied(),
        Node::Input(i) => u.get(i as usize).copied(),
        Node::State(i) => y.get(i as usize).copied(),
        Node::Mode(bit) => Some(if bit < 64 && (mode >> bit) & 1 == 1 { 1.0 } else { 0.0 }),
        _ => None,
    }
}

impl<B: Backend> Observer for Recorder<'_, B> {
    fn sample(&mut self, t: f64, y: &[f64], mode: Mode) {
        let u = self.inputs.at(t);
        self.backend.outputs(t, y, u, self.params, mode, &mut self.values);
        if self.keep_series {
            self.record.times.push(t);
        }
        for (column, &c) in self.columns.iter().enumerate() {
            let value = self.values[c];
            if !value.is_finite() {
                note_non_finite(&mut self.record.non_finite, column, t, y, u, mode);
            }
            self.record.summaries[column].sample(t, value);
            if self.keep_series {
                self.record.series[column].push(value);
            }
        }
        self.record.samples += 1;
        self.samples_since_progress += 1;
        if self.samples_since_progress >= PROGRESS_EVERY_SAMPLES {
            self.samples_since_progress = 0;
            (self.progress)(t);
        }
    }

    fn wants_dense(&self) -> bool {
        self.between_samples
    }

    fn step(&mut self, step: &StepView<'_>) {
        let (t0, t1) = (step.t_start, step.t_end);
        if t1 <= t0 || !self.between_samples {
            return;
        }
        // A step never crosses a sample time of the motions: one slope per channel.
        self.inputs.set_slopes(0.5 * (t0 + t1));
        let (p, mode) = (self.params, step.mode);
        let u = self.inputs.with_slopes_at(t0);
        if self.values_at == Some(t0) {
            // The last step's end, with nothing between: the same point.
            std::mem::swap(&mut self.start_values, &mut self.end_values);
        } else {
            self.backend.outputs(t0, step.start_state(), u, p, mode, &mut self.start_values);
        }
        self.backend.output_rates(t0, step.start_state(), u, p, mode, &mut self.start_rates);
        let u = self.inputs.with_slopes_at(t1);
        self.backend.outputs(t1, step.end_state(), u, p, mode, &mut self.end_values);
        self.backend.output_rates(t1, step.end_state(), u, p, mode, &mut self.end_rates);
        if self.system.switches.is_empty() || !self.find_cuts(step) {
            self.search_piece(step, (t0, t1));
        } else {
            // The outputs are smooth between the branch changes: each piece is searched on
            // its own, and the outputs on both sides of each change are points.
            let mut s = std::mem::take(&mut self.switching);
            std::mem::swap(&mut s.held_values, &mut self.end_values);
            std::mem::swap(&mut s.held_rates, &mut self.end_rates);
            let mut piece_start = t0;
            for &(before, after) in &s.cuts {
                self.piece_end_at(step, before);
                self.search_piece(step, (piece_start, before));
                self.values.copy_from_slice(&self.end_values);
                self.take_point_on(step, before);
                self.piece_end_at(step, after);
                std::mem::swap(&mut self.start_values, &mut self.end_values);
                std::mem::swap(&mut self.start_rates, &mut self.end_rates);
                self.values.copy_from_slice(&self.start_values);
                self.take_point_on(step, after);
                piece_start = after;
            }
            std::mem::swap(&mut s.held_values, &mut self.end_values);
            std::mem::swap(&mut s.held_rates, &mut self.end_rates);
            self.switching = s;
            self.search_piece(step, (piece_start, t1));
        }
        self.values.copy_from_slice(&self.end_values);
        self.take_point(t1, step.end_state(), mode);
        self.values_at = Some(t1);
    }

    fn event(&mut self, e: &solve::EventRecord<'_>) {
        let g = &self.system.guards[e.guard_index];
        let (_, v) = g.particle_states;
        let kind = match e.direction {
            Direction::Falling => EventKind::Touchdown,
            _ => EventKind::LiftOff,
        };
        let (before, after) = (e.state_before[v as usize], e.state_after[v as usize]);
        self.record.events.push(EventRecord {
            time: e.time,
            guard: e.guard_index,
            kind,
            velocity_before: before,
            velocity_after: after,
            impulse: self.particle_masses[e.guard_index] * (after - before).abs(),
        });
        // The values after the event (those before it ended the step).
        self.values_at = None;
        let u = self.inputs.at(e.time);
        self.backend.outputs(e.time, e.state_after, u, self.params, e.mode_after, &mut self.values);
        self.take_point(e.time, e.state_after, e.mode_after);
    }
}

/// Where the start's specific force comes from, for the message of a `settled` start that
/// has no weight: each vehicle's motion at t = 0.
fn weight_source(system: &System, motions: &[Motion]) -> String {
    let mut parts = Vec::new();
    for (vehicle, motion) in system.vehicles.iter().zip(motions) {
        let f = motion.at(0.0, &mut 0);
        let origin = match &vehicle.motion {
            crate::sema::scenario::MotionSpec::Table(t) => format!("the first row of `{}`", t.written),
            crate::sema::scenario::MotionSpec::Course(_) => "the course's first sample".to_string(),
            crate::sema::scenario::MotionSpec::Stationary { .. } => "`stationary`".to_string(),
        };
        parts.push(format!(
            "`{}` starts with f = ({}, {}, {}) m/s² from {origin}",
            vehicle.name,
            crate::diag::approx(f[0]),
            crate::diag::approx(f[1]),
            crate::diag::approx(f[2])
        ));
    }
    format!(
        "; {}; a mount normal pointing down (against f) gives a negative g-load too; or start with `drop(h)`",
        parts.join("; ")
    )
}

/// The largest acceleration of a particle at the start of a run, m/s² (about 10⁸ g): beyond
/// it the model cannot be a vehicle's, and the run would only end at the step limit.
pub const MAX_START_ACCELERATION: f64 = 1e9;

/// The stability limit of the explicit integrator: its step is stable while `h ρ` is below
/// about this (DOPRI5's stability region reaches about 3.3 along the negative real axis).
const EXPLICIT_STABILITY: f64 = 3.3;

/// Refuses, before the run, a model whose fastest motion (the spectral radius of its
/// Jacobian at the start, estimated in the start's mode and with every contact closed) keeps
/// the explicit integrator's step so small that the run would need more steps than the
/// limit: an absurd damping or stiffness (`c = 1e300`), or days of simulated time on a
/// stiff contact. Without this the run would only stop at the step limit, minutes later.
fn check_stiffness<B: Backend>(
    system: &System,
    driven: &mut Driven<'_, B>,
    y0: &[f64],
    mode0: Mode,
    t_end: f64,
) -> Result<(), RunError> {
    // An acceleration no vehicle has (a mount a light-year from a rotating hull's centre, a
    // table in the wrong units) would drive the run into the step limit too.
    let mut rates = vec![0.0; y0.len()];
    driven.rhs(0.0, y0, mode0, &mut rates);
    // The rates of the velocities.
    let fastest = rates
        .iter()
        .zip(&system.states)
        .filter(|(_, s)| s.unit == "m/s")
        .fold(0.0f64, |m, (a, _)| m.max(a.abs()));
    if fastest > MAX_START_ACCELERATION {
        return Err(RunError {
            message: format!(
                "the cargo starts with an acceleration of {} m/s² ({} g), more than any vehicle gives ({} m/s²): check the mount position, the motion's units and the masses",
                crate::diag::approx(fastest),
                crate::diag::approx(fastest / crate::motion::STANDARD_GRAVITY),
                crate::diag::number(MAX_START_ACCELERATION)
            ),
            span: Some(system.simulate.span),
        });
    }
    let closed = system.guards.iter().fold(mode0, |m, g| m | (1u64 << g.bit));
    let rho = [mode0, closed]
        .into_iter()
        .map(|mode| solve::stiffness::spectral_radius(driven, 0.0, y0, mode))
        .fold(0.0, f64::max);
    let limit = Options::default().max_steps as f64;
    let steps = t_end * rho / EXPLICIT_STABILITY;
    // A right-hand side that is not finite at the start is the integrator's to report: it
    // names the state and the time.
    if steps > limit && rho.is_finite() {
        return Err(RunError {
            message: format!(
                "the fastest motion of this model (about {} rad/s at the start, from its stiffest or most damped element on its lightest mass) keeps the explicit integrator's step below {} s: {} s would take about {} steps, more than the limit of {}; check the stiffnesses, dampings and masses, or shorten the run",
                crate::diag::approx(rho),
                crate::diag::approx(EXPLICIT_STABILITY / rho),
                crate::diag::number(t_end),
                crate::diag::approx(steps),
                crate::diag::number(limit),
            ),
            span: Some(system.simulate.span),
        });
    }
    Ok(())
}

/// Counts a non-finite sample of a column, keeping the state of the first (cold path).
#[cold]
fn note_non_finite(list: &mut Vec<NonFiniteOutput>, column: usize, t: f64, y: &[f64], u: &[f64], mode: Mode) {
    match list.iter_mut().find(|n| n.column == column) {
        Some(n) => n.count += 1,
        None => list.push(NonFiniteOutput {
            column,
            count: 1,
            time: t,
            state: y.to_vec(),
            inputs: u.to_vec(),
            mode,
            origin: None,
        }),
    }
}

/// What made a recorded output infinite or NaN: the problem (the output, how often, when
/// first) at the operation that gave the non-finite value, or at the output.
pub fn explain_non_finite(
    system: &System,
    record: &RunRecord,
    params: &[f64],
    n: &NonFiniteOutput,
) -> (crate::diag::Problem, Span) {
    let output = &system.outputs[record.columns[n.column]];
    let mut leaf = |node| leaf_value(node, n.time, &n.state, &n.inputs, params, n.mode);
    let origin = n.origin.or_else(|| system.pool.origin_of_non_finite(output.expr, &mut leaf));
    let operation = origin.map(|e| crate::ir::display::operation_name(system.pool.node(e)));
    // Equal subexpressions share one node, whose span is where it was written first: in
    // another output, maybe. Then the output itself is pointed at.
    // The output's text: from its name to the end of its value (the value's root node is
    // its own unless the whole value repeats an earlier one).
    let root = system.pool.span(output.expr);
    let end = if root.file == output.span.file && root.start >= output.span.start {
        root.end
    } else {
        output.span.end
    };
    let inside = |at: Span| at.file == output.span.file && at.start >= output.span.start && at.end <= end;
    let span = origin.map(|e| system.pool.span(e)).filter(|&at| inside(at)).unwrap_or(output.span);
    let problem = crate::diag::Problem::NonFiniteOutput {
        output: output.name.clone(),
        count: n.count,
        total: record.samples,
        time: crate::diag::number(n.time),
        operation: operation.unwrap_or("its value").to_string(),
    };
    (problem, span)
}

/// The end time of a run: `--until`, else `simulate { until }`, where `end` is the end of the
/// shortest motion table.
pub fn end_time(system: &System, motions: &[Motion], options: &RunOptions) -> Result<f64, RunError> {
    let end = end_of_motion(motions);
    let t = match (options.until, system.simulate.until) {
        (Some(t), _) | (None, Until::Time(t)) => t,
        (None, Until::End) => {
            return end.ok_or_else(|| RunError {
                message: "`until = end` needs a vehicle whose motion is a table or a course".into(),
                span: Some(system.simulate.span),
            });
        }
    };
    // Past the end of a table its last sample would be held: a motion nobody recorded.
    // (The slack is the rounding of a table's last time.)
    if let Some(end) = end
        && t > end * (1.0 + 1e-12)
    {
        return Err(RunError {
            message: format!(
                "the run would go on to t = {} s, after the end of its motion at {} s; stop at `until = end`, or lengthen the motion with `repeat`",
                crate::diag::number(t),
                crate::diag::number(end)
            ),
            span: Some(system.simulate.span),
        });
    }
    Ok(t)
}

/// Runs the system with the given backend, motions (one per vehicle) and parameters.
pub fn simulate<B: Backend>(
    system: &System,
    backend: &B,
    motions: &[Motion],
    params: &[f64],
    options: &RunOptions,
    workspace: &mut Workspace,
) -> Result<RunRecord, RunError> {
    simulate_with_progress(system, backend, motions, params, options, workspace, &mut |_| {})
}

/// [`simulate`], calling `progress` with the simulated time every
/// [`PROGRESS_EVERY_SAMPLES`] output samples (for a progress bar).
pub fn simulate_with_progress<B: Backend>(
    system: &System,
    backend: &B,
    motions: &[Motion],
    params: &[f64],
    options: &RunOptions,
    workspace: &mut Workspace,
    progress: &mut dyn FnMut(f64),
) -> Result<RunRecord, RunError> {
    let t_end = end_time(system, motions, options)?;
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(RunError {
            message: format!("the run must end after t = 0 s, not at {t_end} s"),
            span: Some(system.simulate.span),
        });
    }
    let dt = system.simulate.sample_dt;
    let count = sample_count(t_end, dt).ok_or_else(|| RunError {
        message: format!(
            "sampling {} s every {} s needs {} samples; the limit is {MAX_SAMPLES}: sample less often or shorten the run",
            crate::diag::number(t_end),
            crate::diag::number(dt),
            crate::diag::approx((t_end / dt).floor() + 1.0),
        ),
        span: Some(system.simulate.span),
    })?;
    let s = &system.simulate;
    let min_steps = t_end / s.max_step;
    let step_limit = Options::default().max_steps;
    if min_steps > step_limit as f64 {
        return Err(RunError {
            message: format!(
                "`max_step = {} s` over {} s needs at least {} steps; the limit is {step_limit}: raise `max_step` or shorten the run",
                crate::diag::number(s.max_step),
                crate::diag::number(t_end),
                crate::diag::approx(min_steps),
            ),
            span: Some(s.span),
        });
    }
    let columns: Vec<usize> = system
        .outputs
        .iter()
        .enumerate()
        .filter(|(_, o)| o.visible || options.hidden_outputs)
        .map(|(i, _)| i)
        .collect();
    let values = count.saturating_mul(columns.len().max(1));
    if options.keep_series && values > MAX_OUTPUT_VALUES && !options.force {
        return Err(RunError {
            message: format!(
                "the run would store {count} samples of {} outputs ({} values, about {} MB); sample less often, shorten the run, or pass --force",
                columns.len(),
                values,
                values * 8 / 1_000_000
            ),
            span: Some(system.simulate.span),
        });
    }

    let mut start_inputs = Inputs::new(motions);
    let u0 = start_inputs.at(0.0).to_vec();
    let (y0, mode0) = start::initial_state(system, params, &u0).map_err(|e| {
        let mut message = e.to_string();
        if matches!(e, start::StartError::NoWeight { .. }) {
            message.push_str(&weight_source(system, motions));
        }
        RunError { message, span: system.starts.first().map(|b| b.span) }
    })?;
    let breakpoints = breakpoints(motions);
    let bits: Vec<u32> = system.guards.iter().map(|g| g.bit).collect();
    let reads_inputs = system
        .guard_rates
        .iter()
        .any(|&r| !system.pool.depends_only_on(r, |n| !matches!(n, crate::expr::Node::Input(_))));
    let rates_without_inputs = (!reads_inputs).then(|| vec![0.0; 2 * system.inputs.len()]);
    let mut driven =
        Driven { backend: backend.clone(), inputs: Inputs::new(motions), params, bits, rates_without_inputs };
    check_stiffness(system, &mut driven, &y0, mode0, t_end)?;
    let kept = if options.keep_series { count } else { 0 };
    let record = RunRecord::new(system, &columns, kept).ok_or_else(|| RunError {
        message: format!(
            "there is not enough memory for {count} samples of {} outputs ({} MB)",
            columns.len(),
            count.saturating_mul(columns.len() + 1) / 125_000
        ),
        span: Some(system.simulate.span),
    })?;
    let n_outputs = system.outputs.len();
    let mut recorder = Recorder {
        backend: backend.clone(),
        inputs: Inputs::new(motions),
        params,
        values: vec![0.0; n_outputs],
        record,
        filters: vec![ReversalFilter::default(); columns.len()],
        with_reversals: columns
            .iter()
            .map(|&c| options.visible_reversals || !system.outputs[c].visible)
            .collect(),
        columns,
        system,
        progress,
        samples_since_progress: 0,
        particle_masses: system
            .guards
            .iter()
            .map(|g| system.pool.eval_params(g.particle_mass, params).unwrap_or(f64::NAN))
            .collect(),
        keep_series: options.keep_series,
        between_samples: options.between_samples,
        start_values: vec![0.0; n_outputs],
        end_values: vec![0.0; n_outputs],
        start_rates: vec![0.0; n_outputs],
        end_rates: vec![0.0; n_outputs],
        trial_rates: vec![0.0; n_outputs],
        trial_state: vec![0.0; y0.len()],
        found: Vec::new(),
        values_at: None,
        switching: Switching {
            start: vec![0.0; system.switches.len()],
            end: vec![0.0; system.switches.len()],
            start_rates: vec![0.0; system.switches.len()],
            end_rates: vec![0.0; system.switches.len()],
            trial: vec![0.0; system.switches.len()],
            cuts: Vec::new(),
            knots: Knots::default(),
            held_values: vec![0.0; n_outputs],
            held_rates: vec![0.0; n_outputs],
            last_end: vec![f64::NAN; system.switches.len()],
            last_time: 0.0,
            last_state: vec![0.0; y0.len()],
            last_mode: mode0,
        },
        curved_columns: Vec::new(),
        output_knots: Knots::default(),
    };
    recorder.curved_columns =
        (0..recorder.columns.len()).filter(|&k| system.curved_outputs[recorder.columns[k]]).collect();
    recorder.start(0.0, &y0, mode0);
    let mut solver_options = Options::with_tolerances(s.rtol, s.atol);
    solver_options.max_step = s.max_step;
    // The inputs are continuous at their sample times (only their slopes jump), so the
    // derivative at a breakpoint equals the last stage's: no need to evaluate it again.
    solver_options.reevaluate_at_breakpoints = false;
    let problem = Problem {
        t_start: 0.0,
        t_end,
        y_start: &y0,
        mode_start: mode0,
        breakpoints: &breakpoints,
        grid: Grid::Uniform { start: 0.0, step: dt, count },
    };
    let started = Instant::now();
    let result = solve::integrate(&mut driven, &problem, &solver_options, workspace, &mut recorder);
    let solve_s = started.elapsed().as_secs_f64();
    let mut record = recorder.record;
    for (filter, reversals) in recorder.filters.iter_mut().zip(&mut record.reversals) {
        filter.finish(reversals);
    }
    record.initial_state = y0;
    record.initial_mode = mode0;
    record.t_end = t_end;
    record.solve_s = solve_s;
    match result {
        Ok(stats) => {
            record.stats = stats;
            Ok(record)
        }
        Err(e) => Err(explain(system, params, &e)),
    }
}

/// The likely cause of a contact's endless impacts, from its parameters: a restitution with
/// no rest speed (rebounds that never end), rebounds kept above the rest speed, or plastic
/// impacts after which the bodies part at once.
fn zeno_cause(system: &System, params: &[f64], g: &crate::ir::system::Guard) -> String {
    let value = |e| system.pool.eval_params(e, params).unwrap_or(f64::NAN);
    let n = crate::diag::number;
    let (e, rest, m_p, m_s) =
        (value(g.restitution), value(g.rest_speed), value(g.particle_mass), value(g.struck_mass));
    let struck = if g.flexible_shelf { "the flexible shelf" } else { "the shelf's lumped mass" };
    if e > 0.0 && m_s > 0.0 && rest == 0.0 {
        format!(
            "its restitution is {} and its `rest_speed` is 0, so nothing ends the rebounds on {struck} ({} kg under {} kg): \
             each keeps a fixed share of the last one's speed, and infinitely many come in a finite time; \
             give the contact a rest speed (1 mm/s unless set) or lower its restitution",
            n(e),
            n(m_s),
            n(m_p)
        )
    } else if e > 0.0 && m_s > 0.0 {
        format!(
            "its rebounds (restitution {}, on {struck} of {} kg under {} kg) stay faster than its `rest_speed` of {} m/s: \
             something keeps driving them; raise the rest speed or lower the restitution",
            n(e),
            n(m_s),
            n(m_p),
            n(rest)
        )
    } else if g.flexible_shelf {
        format!(
            "its impacts leave no rebound, yet the bodies part at once after each: the flexible shelf ({} kg under {} kg) \
             springs back from under the particle; check the shelf's mass, stiffness and damping",
            n(m_s),
            n(m_p)
        )
    } else {
        format!(
            "its impacts change no velocity (no rebound{}), so the particle ({} kg) grazes the shelf again and again: \
             something drives it at the contact; check the contact's stiffness and damping and the springs on the particle",
            if m_s > 0.0 { "" } else { ": the shelf has no lumped mass" },
            n(m_p)
        )
    }
}

/// The number of output samples from 0 to `t_end` every `dt` (both ends included, with a
/// relative slack of 1e-12 so that rounding does not drop the last one), or `None` when
/// it is not finite or above [`MAX_SAMPLES`].
pub fn sample_count(t_end: f64, dt: f64) -> Option<usize> {
    let intervals = (t_end / dt * (1.0 + 1e-12)).floor();
    // Compared as floats first: a cast of a huge or NaN value to `usize` saturates or gives 0.
    if !(intervals.is_finite() && intervals >= 0.0 && intervals < MAX_SAMPLES as f64) {
        return None;
    }
    Some(intervals as usize + 1)
}

/// Says what a solver error means in the author's terms, with the element's span (and, for
/// endless impacts, their likely cause from the parameters `params`).
pub fn explain(system: &System, params: &[f64], e: &SolveError) -> RunError {
    let state_name = |i: usize| system.states.get(i).map_or_else(|| format!("state {i}"), |s| s.name.clone());
    let state_span = |i: usize| system.states.get(i).map(|s| s.span);
    let guard_name = |i: usize| system.guards.get(i).map_or_else(|| format!("guard {i}"), |g| g.name.clone());
    let guard_span = |i: usize| system.guards.get(i).map(|g| g.span);
    let state_text = |state: &[f64]| {
        let parts: Vec<String> =
            state.iter().enumerate().take(12).map(|(i, v)| format!("{} = {v:.6e}", state_name(i))).collect();
        let more = if state.len() > 12 { format!(", ... ({} states)", state.len()) } else { String::new() };
        format!("{}{more}", parts.join(", "))
    };
    match e {
        SolveError::NonFiniteState { time, state_index, state, .. }
        | SolveError::NonFiniteDerivative { time, state_index, state, .. } => RunError {
            message: format!(
                "the state `{}` became infinite or NaN at t = {time:.9} s; the state was: {}",
                state_name(*state_index),
                state_text(state)
            ),
            span: state_span(*state_index),
        },
        SolveError::NonFiniteGuard { time, guard_index, state, .. } => RunError {
            message: format!(
                "the gap of `{}` became infinite or NaN at t = {time:.9} s; the state was: {}",
                guard_name(*guard_index),
                state_text(state)
            ),
            span: guard_span(*guard_index),
        },
        SolveError::NonFiniteReset { time, guard_index, state_index, state, .. } => RunError {
            message: format!(
                "the impact of `{}` at t = {time:.9} s made `{}` infinite or NaN; the state after it: {}",
                guard_name(*guard_index),
                state_name(*state_index),
                state_text(state)
            ),
            span: guard_span(*guard_index),
        },
        SolveError::ZenoBehaviour { time, guard_index, events, window, .. } => RunError {
            message: format!(
                "`{}` had {events} impacts within {window:.3e} s at t = {time:.9} s (Zeno behaviour): {}",
                guard_name(*guard_index),
                system.guards.get(*guard_index).map_or_else(
                    || "the impacts never let it settle into contact".to_string(),
                    |g| zeno_cause(system, params, g)
                )
            ),
            span: guard_span(*guard_index),
        },
        SolveError::StepSizeUnderflow { time, step, state, .. } => RunError {
            message: format!(
                "the step size fell to {step:.3e} s at t = {time:.9} s: the equations are too stiff or discontinuous for the tolerances; the state was: {}",
                state_text(state)
            ),
            span: Some(system.simulate.span),
        },
        SolveError::TooManySteps { time, max_steps, .. } => RunError {
            message: format!("the run reached the limit of {max_steps} steps at t = {time:.6} s"),
            span: Some(system.simulate.span),
        },
        other => RunError { message: other.to_string(), span: Some(system.simulate.span) },
    }
}
