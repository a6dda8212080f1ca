//! The compiler's phases in order, for callers that want a system or a run from a file:
//! check, lower, load the motions, compile for a backend, run. The CLI, the tests and the
//! benchmarks all come through here, so they see the same diagnostics.

use std::path::Path;
use std::time::Instant;

use crate::codegen::Jit;
use crate::diag::{Diagnostic, Diagnostics, Problem, Remedy, Severity, SourceMap};
use crate::ir::{self, Backend, Interpreter, Lowered};
use crate::motion::Motion;
use crate::run::{self, RunOptions, RunRecord};
use crate::sema::{self, Checked, Loader, MemoryLoader, Override, Purpose};
use crate::solve::Workspace;

/// Checks and lowers the scenario at `path`. `None` when there are errors, or when the file
/// is a library (then `diagnostics` holds no error).
pub fn compile(
    path: &Path,
    loader: &mut dyn Loader,
    sources: &mut SourceMap,
    purpose: Purpose,
    overrides: &[Override],
) -> (Option<Lowered>, Diagnostics) {
    let (checked, diags) = sema::check(path, loader, sources, purpose, overrides);
    let lowered = match checked {
        Some(Checked::Scenario(s)) => Some(ir::lower(*s)),
        Some(Checked::Library) | None => None,
    };
    (lowered, diags)
}

/// Compiles a scenario given as text (for tests and tools), with the embedded stdlib. On
/// errors, returns the rendered diagnostics.
pub fn compile_text(text: &str) -> Result<Lowered, String> {
    let path = Path::new("scenario.stow");
    let mut loader = MemoryLoader::new().with(path, text);
    let mut sources = SourceMap::new();
    let (lowered, diags) = compile(path, &mut loader, &mut sources, Purpose::Run, &[]);
    let diags = diags.into_vec();
    match lowered {
        Some(l) if !diags.iter().any(|d| d.severity() == Severity::Error) => Ok(l),
        _ => Err(crate::diag::render(&sources, &diags, crate::diag::Style::Plain)),
    }
}

/// A compiled scenario with its motions, ready to run.
pub struct Prepared {
    /// The lowered scenario.
    pub lowered: Lowered,
    /// One motion per vehicle.
    pub motions: Vec<Motion>,
    /// Wall time from text to the lowered system, s.
    pub compile_s: f64,
    /// Wall time to read or generate the motions, s.
    pub load_s: f64,
}

/// What preparing a scenario for a run found.
pub enum Preparation {
    /// Ready to run (the diagnostics hold warnings only).
    Ready(Box<Prepared>),
    /// The file is a library: nothing to run.
    Library,
    /// There are errors.
    Failed,
}

/// Checks and lowers the scenario for a run, and reads or generates its motions. Motion
/// errors (a bad table) and spike warnings become diagnostics at the `table(...)`.
pub fn prepare(
    path: &Path,
    loader: &mut dyn Loader,
    sources: &mut SourceMap,
    overrides: &[Override],
) -> (Preparation, Vec<Diagnostic>) {
    let started = Instant::now();
    let (lowered, diags) = compile(path, loader, sources, Purpose::Run, overrides);
    let compile_s = started.elapsed().as_secs_f64();
    let mut diags = diags.into_vec();
    let Some(lowered) = lowered else {
        let has_errors = diags.iter().any(|d| d.severity() == Severity::Error);
        return (if has_errors { Preparation::Failed } else { Preparation::Library }, diags);
    };
    let started = Instant::now();
    match run::load_motions(&lowered.system, loader) {
        Ok((motions, spikes)) => {
            diags.extend(
                spikes.into_iter().map(|(span, message)| Diagnostic::new(Problem::Spike { message }, span)),
            );
            let load_s = started.elapsed().as_secs_f64();
            (Preparation::Ready(Box::new(Prepared { lowered, motions, compile_s, load_s })), diags)
        }
        Err(e) => {
            diags.push(Diagnostic::new(Problem::Motion { message: e.message }, e.span));
            (Preparation::Failed, diags)
        }
    }
}

/// The backends a run can use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BackendKind {
    /// Native code compiled with cranelift.
    Jit,
    /// The reference interpreter.
    Interpreter,
}

/// Runs a prepared scenario with parameters `params` on a backend. A failure is a diagnostic
/// at the element involved. Returns the record and the time to build the backend, s.
pub fn run(
    prepared: &Prepared,
    kind: BackendKind,
    params: &[f64],
    options: &RunOptions,
) -> Result<(RunRecord, f64), Box<Diagnostic>> {
    run_with_progress(prepared, kind, params, options, &mut |_| {})
}

/// [`run`], calling `progress` with the simulated time now and then (see
/// [`run::simulate_with_progress`]).
pub fn run_with_progress(
    prepared: &Prepared,
    kind: BackendKind,
    params: &[f64],
    options: &RunOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<(RunRecord, f64), Box<Diagnostic>> {
    let system = &prepared.lowered.system;
    let started = Instant::now();
    match kind {
        BackendKind::Interpreter => {
            let backend = Interpreter::new(system);
            let build_s = started.elapsed().as_secs_f64();
            run_on_with_progress(prepared, &backend, params, options, progress).map(|r| (r, build_s))
        }
        BackendKind::Jit => {
            let backend = Jit::compile(system).map_err(|e| {
                let message =
                    format!("the JIT cannot compile this scenario here: {e}; the interpreter can run it");
                let d = Diagnostic::new(Problem::RunFailed { message }, system.simulate.span);
                Box::new(d.with_remedy(Remedy::Interpreter))
            })?;
            let build_s = started.elapsed().as_secs_f64();
            run_on_with_progress(prepared, &backend, params, options, progress).map(|r| (r, build_s))
        }
    }
}

/// The fatigue of a completed run: every fatigue block of the scenario evaluated on the
/// run's loads, with the parameters it ran with.
pub fn fatigue(
    prepared: &Prepared,
    record: &RunRecord,
    params: &[f64],
) -> Result<Vec<run::fatigue::BlockResult>, Box<Diagnostic>> {
    run::fatigue::evaluate(&prepared.lowered, record, params)
        .map_err(|e| Box::new(Diagnostic::new(Problem::RunFailed { message: e.message }, e.span)))
}

/// The warnings of a completed run: every output that was infinite or NaN at some samples
/// (W0702), at the operation that made it so.
pub fn run_warnings(prepared: &Prepared, record: &RunRecord, params: &[f64]) -> Vec<Diagnostic> {
    let system = &prepared.lowered.system;
    record
        .non_finite
        .iter()
        .map(|n| {
            let (problem, span) = run::explain_non_finite(system, record, params, n);
            Diagnostic::new(problem, span)
        })
        .collect()
}

/// Runs a prepared scenario on a given backend.
pub fn run_on<B: Backend>(
    prepared: &Prepared,
    backend: &B,
    params: &[f64],
    options: &RunOptions,
) -> Result<RunRecord, Box<Diagnostic>> {
    run_on_with_progress(prepared, backend, params, options, &mut |_| {})
}

/// [`run_on`] with a progress callback.
pub fn run_on_with_progress<B: Backend>(
    prepared: &Prepared,
    backend: &B,
    params: &[f64],
    options: &RunOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<RunRecord, Box<Diagnostic>> {
    let system = &prepared.lowered.system;
    let motions = &prepared.motions;
    run::simulate_with_progress(system, backend, motions, params, options, &mut Workspace::new(), progress)
        .map_err(|e| {
            let span = e.span.unwrap_or(system.simulate.span);
            let d = Diagnostic::new(Problem::RunFailed { message: e.message }, span);
            Box::new(match e.limit {
                Some(run::Limit::OutputValues) => d.with_remedy(Remedy::LiftOutputLimit),
                None => d,
            })
        })
}
