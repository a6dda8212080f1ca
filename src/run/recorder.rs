//! The recorder: what a run keeps of the solution as the integrator reports it. Samples and
//! events into the record, and between samples every recorded output followed on the dense
//! output (its extrema, both sides of every event and of every branch change of its switching
//! functions, and its poles), so that the summaries and the histories fatigue counts hold the
//! solution's true loads (docs/physics.md §9).

use super::knots::{Knots, extrema_between};
use super::{
    EventKind, EventRecord, Inputs, NonFiniteOutput, PROGRESS_EVERY_SAMPLES, ReversalFilter, RunOptions,
    RunRecord,
};
use crate::expr::ExprId;
use crate::ir::switches::{Switch, SwitchKind};
use crate::ir::{Backend, System};
use crate::solve::{self, Mode, Observer, StepView};

/// Records samples and events as the integrator reports them, and follows every recorded
/// output between samples: each accepted step is searched for the outputs' extrema on the
/// dense output, with the outputs' time derivatives (`System::output_rates`), so that the
/// summaries and the reversals fatigue counts hold the true peaks (docs/physics.md §9).
pub(super) struct Recorder<'a, B: Backend> {
    backend: B,
    inputs: Inputs<'a>,
    params: &'a [f64],
    columns: Vec<usize>,
    values: Vec<f64>,
    record: RunRecord,
    system: &'a System,
    progress: &'a mut dyn FnMut(f64),
    samples_since_progress: usize,
    /// Each guard's body mass, kg, for the events' impulses.
    body_masses: Vec<f64>,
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
    /// The recorded columns whose outputs are curved (`System::curved_outputs`), their
    /// outputs, and the knots their steps are cut at.
    curved_columns: Vec<usize>,
    curved_outputs: Vec<usize>,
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
    /// The knots of the step for the switching functions, and which of those are curved.
    knots: Knots,
    curved: Vec<usize>,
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

impl Switching {
    /// Empty scratch for the switching functions of `system`, whose state has `n_states`
    /// values and starts in `mode`.
    fn new(system: &System, n_states: usize, mode: Mode) -> Switching {
        let (n, n_outputs) = (system.switches.len(), system.outputs.len());
        Switching {
            start: vec![0.0; n],
            end: vec![0.0; n],
            start_rates: vec![0.0; n],
            end_rates: vec![0.0; n],
            trial: vec![0.0; n],
            cuts: Vec::new(),
            knots: Knots::default(),
            curved: (0..n).filter(|&j| system.switches[j].curved).collect(),
            held_values: vec![0.0; n_outputs],
            held_rates: vec![0.0; n_outputs],
            last_end: vec![f64::NAN; n],
            last_time: 0.0,
            last_state: vec![0.0; n_states],
            last_mode: mode,
        }
    }
}

/// A pole's function that comes within this fraction of its size over an interval to zero,
/// at an extremum, touches zero: `1 / (1 - sin(x))` at `x = π/2`, located to
/// [`EXTREMUM_TIME_TOLERANCE`], comes far closer.
const TOUCHING_ZERO: f64 = 1e-9;

/// An output's extremum is located to this fraction of its step in time: its value is then
/// exact to about the square of it, relative to the output's change over the step.
const EXTREMUM_TIME_TOLERANCE: f64 = 1e-9;

impl<'a, B: Backend> Recorder<'a, B> {
    /// A recorder of `columns` (output indices) into `record`, for a run of `system` with
    /// `params` from a state of `n_states` values in `mode0`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn new(
        backend: B,
        inputs: Inputs<'a>,
        system: &'a System,
        params: &'a [f64],
        (columns, options): (Vec<usize>, &RunOptions),
        record: RunRecord,
        progress: &'a mut dyn FnMut(f64),
        (n_states, mode0): (usize, Mode),
    ) -> Recorder<'a, B> {
        let n_outputs = system.outputs.len();
        let curved_columns: Vec<usize> =
            (0..columns.len()).filter(|&k| system.curved_outputs[columns[k]]).collect();
        let curved_outputs = curved_columns.iter().map(|&k| columns[k]).collect();
        Recorder {
            backend,
            inputs,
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
            body_masses: system
                .guards
                .iter()
                .map(|g| system.pool.eval_params(g.body.1, params).unwrap_or(f64::NAN))
                .collect(),
            keep_series: options.keep_series,
            between_samples: options.between_samples,
            start_values: vec![0.0; n_outputs],
            end_values: vec![0.0; n_outputs],
            start_rates: vec![0.0; n_outputs],
            end_rates: vec![0.0; n_outputs],
            trial_rates: vec![0.0; n_outputs],
            trial_state: vec![0.0; n_states],
            found: Vec::new(),
            values_at: None,
            switching: Switching::new(system, n_states, mode0),
            curved_outputs,
            curved_columns,
            output_knots: Knots::default(),
        }
    }

    /// The record, with every column's last reversal.
    pub(super) fn finish(mut self) -> RunRecord {
        for (filter, reversals) in self.filters.iter_mut().zip(&mut self.record.reversals) {
            filter.finish(reversals);
        }
        self.record
    }

    /// The values at the start of the run.
    pub(super) fn start(&mut self, t: f64, y: &[f64], mode: &Mode) {
        let u = self.inputs.at(t);
        self.backend.outputs(t, y, u, self.params, mode, &mut self.values);
        self.take_point(t, y, mode);
    }

    /// `self.values` at `t` (state `y`, `mode`) are a point of the solution: into the
    /// summaries and reversals.
    fn take_point(&mut self, t: f64, y: &[f64], mode: &Mode) {
        for k in 0..self.columns.len() {
            self.take_value(k, t, y, mode);
        }
    }

    /// Column `k`'s value in `self.values` at `t`, into its summary and reversals. A value
    /// that is not finite between samples is noted as one at a sample is (W0702; fatigue
    /// refuses the case): the filter would leave it out unseen.
    fn take_value(&mut self, k: usize, t: f64, y: &[f64], mode: &Mode) {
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
        let curved = std::mem::take(&mut self.curved_outputs);
        let (p, mode) = (self.params, step.mode);
        let mut eval = |t: f64, values: &mut [f64], rates: &mut [f64]| {
            step.state_at(t, &mut self.trial_state);
            let u = self.inputs.with_slopes_at(t);
            self.backend.outputs(t, &self.trial_state, u, p, mode, values);
            self.backend.output_rates(t, &self.trial_state, u, p, mode, rates);
        };
        knots.refine(&curved, &mut eval);
        self.curved_outputs = curved;
        let tolerance = EXTREMUM_TIME_TOLERANCE * (step.t_end - step.t_start);
        for ci in 0..self.curved_columns.len() {
            let (k, c) = (self.curved_columns[ci], self.curved_outputs[ci]);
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
        if !self.switching.curved.is_empty() {
            let curved = std::mem::take(&mut self.switching.curved);
            let mut eval = |t: f64, values: &mut [f64], rates: &mut [f64]| {
                step.state_at(t, &mut self.trial_state);
                let u = self.inputs.with_slopes_at(t);
                self.backend.switches(t, &self.trial_state, u, p, mode, values);
                self.backend.switch_rates(t, &self.trial_state, u, p, mode, rates);
            };
            knots.refine(&curved, &mut eval);
            self.switching.curved = curved;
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
    fn note_pole(&mut self, switch: &Switch, t: f64, y: &[f64], mode: &Mode) {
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
                self.note_pole(switch, w.last_time, &w.last_state, &w.last_mode);
                self.note_pole(switch, step.t_start, step.start_state(), step.mode);
            }
        }
        // This step's end, for the next.
        w.last_end.copy_from_slice(&w.end);
        w.last_state.copy_from_slice(step.end_state());
        (w.last_time, w.last_mode) = (step.t_end, step.mode.clone());
        self.switching = w;
    }
}

/// The value of a leaf of an expression at a point of the run.
pub(super) fn leaf_value(
    node: crate::expr::Node,
    t: f64,
    y: &[f64],
    u: &[f64],
    p: &[f64],
    mode: &Mode,
) -> Option<f64> {
    use crate::expr::Node;
    match node {
        Node::Time => Some(t),
        Node::Param(i) => p.get(i as usize).copied(),
        Node::Input(i) => u.get(i as usize).copied(),
        Node::State(i) => y.get(i as usize).copied(),
        Node::Mode(bit) => Some(if mode.bit(bit) { 1.0 } else { 0.0 }),
        _ => None,
    }
}

impl<B: Backend> Observer for Recorder<'_, B> {
    fn sample(&mut self, t: f64, y: &[f64], mode: &Mode) {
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
        // The arm that fired: the one armed in the mode before (the integrator resets only an
        // armed guard, so there is one).
        let kind = g.armed(e.mode_before).map_or(EventKind::Touchdown, |a| g.arms[a].kind);
        let v = g.body.0 as usize;
        let (before, after) = (e.state_before[v], e.state_after[v]);
        self.record.events.push(EventRecord {
            time: e.time,
            guard: e.guard_index,
            kind,
            velocity_before: before,
            velocity_after: after,
            impulse: self.body_masses[e.guard_index] * (after - before).abs(),
        });
        // The values after the event (those before it ended the step).
        self.values_at = None;
        let u = self.inputs.at(e.time);
        self.backend.outputs(e.time, e.state_after, u, self.params, e.mode_after, &mut self.values);
        self.take_point(e.time, e.state_after, e.mode_after);
    }
}

/// Counts a non-finite sample of a column, keeping the state of the first (cold path).
#[cold]
pub(super) fn note_non_finite(
    list: &mut Vec<NonFiniteOutput>,
    column: usize,
    t: f64,
    y: &[f64],
    u: &[f64],
    mode: &Mode,
) {
    match list.iter_mut().find(|n| n.column == column) {
        Some(n) => n.count += 1,
        None => list.push(NonFiniteOutput {
            column,
            count: 1,
            time: t,
            state: y.to_vec(),
            inputs: u.to_vec(),
            mode: mode.clone(),
            origin: None,
        }),
    }
}
