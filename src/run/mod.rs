//! Running a compiled system: start conditions, the hull inputs, the integrator, and the
//! record of outputs and events.
//!
//! [`simulate`] joins a [`System`] and a [`Backend`] to the integrator in `solve` (which knows
//! nothing of the IR) through [`Driven`], an implementation of the integrator's
//! `HybridSystem` trait. Outputs are sampled on the fixed grid of `simulate { sample = ... }`
//! from the dense output, each evaluated in the mode valid at its instant; every event is
//! recorded with the particle's velocity before and after it. The recorder
//! (`recorder.rs`) follows the outputs between samples, with `knots.rs`'s extremum search.
//!
//! No IO happens here: motions come in already read (see [`motions`] for turning a system's
//! motion specifications into motions through a `Loader`).

pub mod fatigue;
mod inputs;
mod knots;
mod motions;
mod record;
mod recorder;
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
use crate::ir::system::{Crossing, Guard, ImpactCause, Struck};
use crate::ir::{Backend, System, start};
use crate::motion::Motion;
use crate::solve::{
    self, Direction, Grid, HybridSystem, Method, Mode, Options, Problem, SolveError, Workspace,
};
use crate::spec::{MethodChoice, Until};
use recorder::{Recorder, leaf_value};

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
    /// A limit the caller may lift to run anyway, for it to word in its own terms (a
    /// command-line flag, an option of an API).
    pub limit: Option<Limit>,
}

/// A limit of [`RunOptions`] that refused a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// The output-size limit, [`MAX_OUTPUT_VALUES`]; [`RunOptions::force`] lifts it.
    OutputValues,
}

/// The system the integrator drives: a backend, the inputs and the parameters.
pub struct Driven<'a, B: Backend> {
    backend: B,
    inputs: Inputs<'a>,
    params: &'a [f64],
    guards: &'a [Guard],
    /// `None` when the gaps' rates read the inputs (then they are interpolated for each
    /// call); else zeros in their place, since a gap is a state or a difference of states and
    /// its rate needs no hull motion.
    rates_without_inputs: Option<Vec<f64>>,
    /// The Jacobian's entries (`ir::jacobian`).
    jacobian: &'a [crate::ir::jacobian::JacobianEntry],
}

impl<'a, B: Backend> Driven<'a, B> {
    /// The system on `backend`, driven by `motions` (one per vehicle) with the parameters
    /// `params`: what a run integrates.
    pub fn new(system: &'a System, backend: B, motions: &'a [Motion], params: &'a [f64]) -> Driven<'a, B> {
        let reads_inputs = system
            .guard_rates
            .iter()
            .any(|&r| !system.pool.depends_only_on(r, |n| !matches!(n, crate::expr::Node::Input(_))));
        Driven {
            backend,
            inputs: Inputs::new(motions),
            params,
            guards: &system.guards,
            rates_without_inputs: (!reads_inputs).then(|| vec![0.0; 2 * system.inputs.len()]),
            jacobian: &system.jacobian,
        }
    }
}

impl<B: Backend> HybridSystem for Driven<'_, B> {
    fn n_states(&self) -> usize {
        self.backend.n_states()
    }

    fn n_guards(&self) -> usize {
        self.guards.len()
    }

    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], mode: &Mode, dydt: &mut [f64]) {
        let u = self.inputs.at(t);
        self.backend.rhs(t, y, u, self.params, mode, dydt);
    }

    #[inline]
    fn guards(&mut self, t: f64, y: &[f64], mode: &Mode, g: &mut [f64]) {
        let u = self.inputs.at(t);
        self.backend.guards(t, y, u, self.params, mode, g);
    }

    fn guard_rates(&mut self, t: f64, y: &[f64], mode: &Mode, out: &mut [f64]) -> bool {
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

    /// The compiled Jacobian: its entries evaluated at the inputs at `t` and scattered into
    /// `out`, every other element 0. `false` (differences instead) for a system with states
    /// but no entries, which the lowering never gives (`dq/dt = v` has one).
    fn jacobian_pattern(&self) -> Option<Vec<(usize, usize)>> {
        // Lowering gives every system with states its Jacobian (`ir::jacobian`).
        let n = self.backend.n_states();
        (!self.jacobian.is_empty() || n == 0)
            .then(|| self.jacobian.iter().map(|e| (e.row as usize, e.col as usize)).collect())
    }

    fn jacobian_values(&mut self, t: f64, y: &[f64], mode: &Mode, out: &mut [f64]) {
        let u = self.inputs.at(t);
        self.backend.jacobian(t, y, u, self.params, mode, out);
    }

    fn guard_direction(&self, i: usize, mode: &Mode) -> Option<Direction> {
        let arm = &self.guards[i].arms[self.guards[i].armed(mode)?];
        Some(match arm.direction {
            Crossing::Falling => Direction::Falling,
            Crossing::Rising => Direction::Rising,
        })
    }

    fn reset(&mut self, i: usize, t: f64, y: &mut [f64], mode: &Mode) -> Mode {
        // The integrator resets only a guard armed in `mode`.
        let Some(arm) = self.guards[i].armed(mode) else { return mode.clone() };
        let u = self.inputs.at(t);
        self.backend.reset(i, arm, t, y, u, self.params, mode)
    }
}

/// Where the start's specific force comes from, for the message of a `settled` start that
/// has no weight: each vehicle's motion at t = 0.
fn weight_source(system: &System, motions: &[Motion]) -> String {
    let mut parts = Vec::new();
    for (vehicle, motion) in system.vehicles.iter().zip(motions) {
        let f = motion.at(0.0, &mut 0);
        let origin = match &vehicle.motion {
            crate::spec::MotionSpec::Table(t) => format!("the first row of `{}`", t.written),
            crate::spec::MotionSpec::Course(_) => "the course's first sample".to_string(),
            crate::spec::MotionSpec::Stationary { .. } => "`stationary`".to_string(),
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

/// The method of a run and why: `simulate { method }`, or for `auto` the explicit method
/// unless the model's fastest motion (the spectral radius `ρ` of its Jacobian at the start,
/// estimated in the start's mode and with every contact closed) holds the explicit step,
/// about `3.3/ρ`, to less than a [`STIFF_RATIO`]th (banded matrix) or
/// [`STIFF_RATIO_UNBANDED`]th (other) of the mean interval between the hull
/// motion's samples, which bounds every step anyway. Refuses, before the run, a model that
/// the explicit method would need more steps than the limit for: an absurd damping or
/// stiffness (`c = 1e300`), or days of simulated time on a stiff contact. Without this the
/// run would only stop at the step limit, minutes later.
fn choose_method<B: Backend>(
    system: &System,
    driven: &mut Driven<'_, B>,
    (y0, mode0): (&[f64], &Mode),
    t_end: f64,
    breakpoints: &[f64],
) -> Result<(Method, String), RunError> {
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
            limit: None,
        });
    }
    let mut closed = Mode::empty(system.modes.len());
    for bit in 0..system.modes.len() as u32 {
        closed.set(bit, true);
    }
    let rho = [mode0, &closed]
        .into_iter()
        .map(|mode| solve::stiffness::spectral_radius(driven, 0.0, y0, mode))
        .fold(0.0, f64::max);
    let stable_step = EXPLICIT_STABILITY / rho;
    let samples = breakpoints.iter().filter(|&&b| b > 0.0 && b < t_end).count();
    let sample_step = t_end / (samples + 1) as f64;
    let fastest = format!(
        "the fastest motion, about {} rad/s, holds the explicit step below {} s, against {} s between the motion's samples",
        crate::diag::approx(rho),
        crate::diag::approx(stable_step),
        crate::diag::approx(sample_step)
    );
    let n_states = y0.len();
    // The compiled Jacobian is stored banded, sparse or (small) dense; only a system without
    // one (its right-hand side does not depend on its states) would be differenced into a
    // dense matrix of every state.
    let dense_fits = !system.jacobian.is_empty() || n_states <= MAX_IMPLICIT_STATES;
    let pattern: Vec<(usize, usize)> =
        system.jacobian.iter().map(|e| (e.row as usize, e.col as usize)).collect();
    let banded = solve::implicit_storage(n_states, (!pattern.is_empty()).then_some(&pattern[..])) == "banded";
    let stiff_ratio = if banded { STIFF_RATIO } else { STIFF_RATIO_UNBANDED };
    let (method, reason) = match system.simulate.method {
        MethodChoice::Explicit => (Method::Explicit, "`method = explicit`".to_string()),
        MethodChoice::Implicit if !dense_fits => {
            return Err(RunError {
                message: format!(
                    "the implicit method factorises the model's whole Jacobian, {n_states} × {n_states} here, which is more than it takes ({MAX_IMPLICIT_STATES} states); use `method = explicit` or `auto`"
                ),
                span: Some(system.simulate.span),
                limit: None,
            });
        }
        MethodChoice::Implicit => (Method::Implicit, "`method = implicit`".to_string()),
        MethodChoice::Auto
            if rho.is_finite()
                && stable_step * stiff_ratio < sample_step
                && t_end / stable_step > AUTO_IMPLICIT_STEPS
                && dense_fits =>
        {
            (Method::Implicit, format!("auto: stiff, {fastest}"))
        }
        MethodChoice::Auto if dense_fits && rho.is_finite() && stable_step * stiff_ratio < sample_step => (
            Method::Explicit,
            format!(
                "auto: stiff but short, about {} explicit steps, {fastest}",
                crate::diag::approx(t_end / stable_step)
            ),
        ),
        MethodChoice::Auto if dense_fits => (Method::Explicit, format!("auto: not stiff, {fastest}")),
        MethodChoice::Auto => (
            Method::Explicit,
            format!(
                "auto: {fastest}, but {n_states} states are more than the implicit method takes ({MAX_IMPLICIT_STATES})"
            ),
        ),
    };
    let limit = Options::default().max_steps as f64;
    let steps = t_end * rho / EXPLICIT_STABILITY;
    // A right-hand side that is not finite at the start is the integrator's to report: it
    // names the state and the time.
    // A rate no cargo has (a damping of 1e12 N*s/m on a gram) is refused by either method:
    // it is a mistake in the model, and the implicit method would only meet it at the first
    // event, as a step too small to take.
    let absurd = rho > ABSURD_RATE;
    if (method == Method::Explicit || absurd) && steps > limit && rho.is_finite() {
        let hint = if absurd {
            "or shorten the run"
        } else {
            "shorten the run, or integrate with `simulate { method = implicit }`"
        };
        return Err(RunError {
            message: format!(
                "the fastest motion of this model (about {} rad/s at the start, from its stiffest or most damped element on its lightest mass) keeps the explicit integrator's step below {} s: {} s would take about {} steps, more than the limit of {}; check the stiffnesses, dampings and masses, {hint}",
                crate::diag::approx(rho),
                crate::diag::approx(stable_step),
                crate::diag::number(t_end),
                crate::diag::approx(steps),
                crate::diag::number(limit),
            ),
            span: Some(system.simulate.span),
            limit: None,
        });
    }
    Ok((method, reason))
}

/// `auto` takes the implicit method only for a run the explicit one would need more steps
/// than this for: below it the explicit run is short anyway, and its results stay those of
/// every earlier version.
pub const AUTO_IMPLICIT_STEPS: f64 = 1e5;

/// A spectral radius no cargo has, rad/s (a 160 GHz motion): refused by either method.
pub const ABSURD_RATE: f64 = 1e12;

/// The most states the implicit method takes for a system without a compiled Jacobian: it
/// then factorises a dense matrix of differences (n² values, n³/3 operations a step), 18 MB
/// at this size.
pub const MAX_IMPLICIT_STATES: usize = 1500;

/// `auto` takes the implicit method when the explicit one's stable step is less than this
/// fraction of the interval between the hull motion's samples and the implicit method's
/// matrix is banded: where the two methods cost the same on the particle column over the
/// course (criterion medians, docs/performance.md: the explicit run takes 0.69 times the
/// implicit one's time at a ratio of 3.9, 30 particles, and 2.6 times at 11.1, 50 particles;
/// the costs cross at about 5).
pub const STIFF_RATIO: f64 = 5.0;

/// The same fraction when the matrix is not banded (sparse or dense): not measured since the
/// banded path, so the crossing measured before it. A column on a flexible shelf (sparse) at
/// 40 particles runs twice as fast explicit as implicit, where [`STIFF_RATIO`] would take
/// the implicit method.
pub const STIFF_RATIO_UNBANDED: f64 = 32.0;

/// What made a recorded output infinite or NaN: the problem (the output, how often, when
/// first) at the operation that gave the non-finite value, or at the output.
pub fn explain_non_finite(
    system: &System,
    record: &RunRecord,
    params: &[f64],
    n: &NonFiniteOutput,
) -> (crate::diag::Problem, Span) {
    let output = &system.outputs[record.columns[n.column]];
    let mut leaf = |node| leaf_value(node, n.time, &n.state, &n.inputs, params, &n.mode);
    let origin = n.origin.or_else(|| system.pool.origin_of_non_finite(output.expr, &mut leaf));
    let operation = origin.map(|e| crate::ir::display::operation_name(system.pool.node(e)));
    // Equal subexpressions share one node, whose span is where it was written first: in
    // another output, maybe. Then the output itself is pointed at. The output's text runs
    // from its name to the end of its value (the value's root node is its own unless the
    // whole value repeats an earlier one).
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
                limit: None,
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
            limit: None,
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
            limit: None,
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
        limit: None,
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
            limit: None,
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
                "the run would store {count} samples of {} outputs ({} values, about {} MB, above the limit of {MAX_OUTPUT_VALUES}); sample less often or shorten the run",
                columns.len(),
                values,
                values * 8 / 1_000_000
            ),
            span: Some(system.simulate.span),
            limit: Some(Limit::OutputValues),
        });
    }

    let mut start_inputs = Inputs::new(motions);
    let u0 = start_inputs.at(0.0).to_vec();
    let (y0, mode0) = start::initial_state(system, params, &u0).map_err(|e| {
        let mut message = e.to_string();
        if matches!(e, start::StartError::NoWeight { .. }) {
            message.push_str(&weight_source(system, motions));
        }
        // A cargo's own problem points at the cargo; the others at their mount's start block.
        let mount = match &e {
            start::StartError::NonFinite { mount }
            | start::StartError::NoEquilibrium { mount, .. }
            | start::StartError::NoWeight { mount, .. } => Some(mount),
            _ => None,
        };
        let block = system.starts.iter().find(|b| Some(&b.mount) == mount).or(system.starts.first());
        RunError { message, span: e.span().or(block.map(|b| b.span)), limit: None }
    })?;
    let breakpoints = breakpoints(motions);
    let mut driven = Driven::new(system, backend.clone(), motions, params);
    let (method, method_reason) = choose_method(system, &mut driven, (&y0, &mode0), t_end, &breakpoints)?;
    let kept = if options.keep_series { count } else { 0 };
    let record = RunRecord::new(system, &columns, kept).ok_or_else(|| RunError {
        message: format!(
            "there is not enough memory for {count} samples of {} outputs ({} MB)",
            columns.len(),
            count.saturating_mul(columns.len() + 1) / 125_000
        ),
        span: Some(system.simulate.span),
        limit: None,
    })?;
    let mut recorder = Recorder::new(
        backend.clone(),
        Inputs::new(motions),
        system,
        params,
        (columns, options),
        record,
        progress,
        (y0.len(), mode0.clone()),
    );
    recorder.start(0.0, &y0, &mode0);
    let mut solver_options = Options::with_tolerances(s.rtol, s.atol);
    if system.states.iter().any(|st| st.tolerance_scale != 1.0) {
        let per_state = system.states.iter().map(|st| s.atol * st.tolerance_scale).collect();
        solver_options.absolute_tolerance = solve::Tolerance::PerState(per_state);
    }
    solver_options.max_step = s.max_step;
    solver_options.method = method;
    // The inputs are continuous at their sample times (only their slopes jump), so the
    // derivative at a breakpoint equals the last stage's: no need to evaluate it again.
    solver_options.reevaluate_at_breakpoints = false;
    let problem = Problem {
        t_start: 0.0,
        t_end,
        y_start: &y0,
        mode_start: mode0.clone(),
        breakpoints: &breakpoints,
        grid: Grid::Uniform { start: 0.0, step: dt, count },
    };
    let started = Instant::now();
    let result = solve::integrate(&mut driven, &problem, &solver_options, workspace, &mut recorder);
    let solve_s = started.elapsed().as_secs_f64();
    let mut record = recorder.finish();
    record.initial_state = y0;
    record.initial_mode = mode0;
    record.t_end = t_end;
    record.solve_s = solve_s;
    record.method = method;
    record.method_reason = method_reason;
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
fn zeno_cause(system: &System, params: &[f64], g: &Guard, cause: &ImpactCause) -> String {
    let value = |e| system.pool.eval_params(e, params).unwrap_or(f64::NAN);
    let n = crate::diag::number;
    let (e, rest, m_p, m_s) =
        (value(cause.restitution), value(cause.rest_speed), value(g.body.1), value(cause.struck_mass));
    let struck = cause.struck.words();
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
    } else if cause.struck != Struck::LumpedMass {
        let (what, check) = match cause.struck {
            Struck::ModalStructure => {
                ("the modal structure (an effective", "its modes' damping and the contact's stiffness")
            }
            _ => ("the flexible shelf (", "the shelf's mass, stiffness and damping"),
        };
        format!(
            "its impacts leave no rebound, yet the bodies part at once after each: {what}{} kg under {} kg) \
             springs back from under the particle; check {check}",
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
            limit: None,
        },
        SolveError::NonFiniteGuard { time, guard_index, state, .. } => RunError {
            message: format!(
                "the gap of `{}` became infinite or NaN at t = {time:.9} s; the state was: {}",
                guard_name(*guard_index),
                state_text(state)
            ),
            span: guard_span(*guard_index),
            limit: None,
        },
        SolveError::NonFiniteReset { time, guard_index, state_index, state, .. } => RunError {
            message: format!(
                "the impact of `{}` at t = {time:.9} s made `{}` infinite or NaN; the state after it: {}",
                guard_name(*guard_index),
                state_name(*state_index),
                state_text(state)
            ),
            span: guard_span(*guard_index),
            limit: None,
        },
        SolveError::ZenoBehaviour { time, guard_index, events, window, .. } => RunError {
            message: format!(
                "`{}` had {events} touchdowns and lift-offs within {window:.3e} s at t = {time:.9} s (Zeno behaviour): {}",
                guard_name(*guard_index),
                system
                    .guards
                    .get(*guard_index)
                    .and_then(|g| Some(zeno_cause(system, params, g, g.impact.as_ref()?)))
                    .unwrap_or_else(|| "the impacts never let it settle into contact".to_string())
            ),
            span: guard_span(*guard_index),
            limit: None,
        },
        SolveError::StepSizeUnderflow { time, step, state, .. } => RunError {
            message: format!(
                "the step size fell to {step:.3e} s at t = {time:.9} s: the equations are too stiff or discontinuous for the tolerances; the state was: {}",
                state_text(state)
            ),
            span: Some(system.simulate.span),
            limit: None,
        },
        SolveError::TooManySteps { time, max_steps, .. } => RunError {
            message: format!("the run reached the limit of {max_steps} steps at t = {time:.6} s"),
            span: Some(system.simulate.span),
            limit: None,
        },
        other => RunError { message: other.to_string(), span: Some(system.simulate.span), limit: None },
    }
}
