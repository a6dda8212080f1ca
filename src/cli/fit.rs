//! `stow fit`: identify parameters of a scenario so one of its outputs reproduces a
//! reference time history (a finite-element result or a drop test) read from a CSV file.
//!
//! The scenario is compiled once (with `--set` applied) and its backend built once; every
//! evaluation of the optimiser is one run with a new parameter vector. `--fix` holds
//! parameters at values for the whole fit without recompiling (the paper's first stage:
//! `ratio = 0.99`, `k = c = 0`, values the checker would refuse as a model file's). The fit
//! itself is `study::fit`; this file reads the reference, prints the report and the `--set`
//! line that reproduces the result.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use serde_json::{Value as Json, json};

use super::render::print_stdout;
use super::run::{BackendChoice, RunArgs, prepare, sig, table, until};
use super::{Context, Error};
use crate::codegen::Jit;
use crate::ir::{Backend, Interpreter};
use crate::run::RunOptions;
use crate::solve::Workspace;
use crate::study::fit::{self, Bounds, FitOptions, FitParameter, FitResult, Objective};
use crate::study::scenario::{Scenario, parameters, signal};
use crate::study::signal::{Reference, Series};
use crate::study::spec::{self, Target};
use crate::study::{reference, spec::SpecError};
use crate::units::Dim;

/// What `--objective` takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ObjectiveChoice {
    /// The whole history: RMS error at the reference's times over the reference's RMS.
    History,
    /// The peak load.
    Peak,
    /// The first frequency of the settling response.
    Frequency,
    /// The sum of the three relative errors.
    Combined,
}

impl ObjectiveChoice {
    fn objective(self) -> Objective {
        match self {
            ObjectiveChoice::History => Objective::History,
            ObjectiveChoice::Peak => Objective::Peak,
            ObjectiveChoice::Frequency => Objective::Frequency,
            ObjectiveChoice::Combined => Objective::Combined,
        }
    }
}

/// The options of `stow fit`.
#[derive(Debug, Clone, clap::Args)]
pub struct FitArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// The reference time history: a CSV file whose first column is time in seconds (at most
    /// 1 GiB, each line at most 1 MiB).
    #[arg(long, value_name = "CSV")]
    pub reference: PathBuf,
    /// The reference's column to match: its header, or the header's name before ` [unit]`.
    #[arg(long, value_name = "NAME")]
    pub column: String,
    /// The scenario's output to compare with it (default: the column's name).
    #[arg(long, value_name = "NAME")]
    pub output: Option<String>,
    /// The parameters to fit, each with optional bounds (with units, as `--set` takes them):
    /// `--vary bag.ratio=0.05..0.95,bag.k,bag.c`. Bounded parameters are fitted through a
    /// logistic transform, unbounded ones (which must start positive) by their logarithm.
    #[arg(long, value_name = "NAME[=LO..HI]", value_delimiter = ',', required = true)]
    pub vary: Vec<String>,
    /// Hold a parameter at a value during the fit without recompiling: `--fix bag.k=0N/m`.
    #[arg(long, value_name = "NAME=VALUE")]
    pub fix: Vec<String>,
    /// What to match.
    #[arg(long, value_enum, default_value_t = ObjectiveChoice::History)]
    pub objective: ObjectiveChoice,
    /// The most runs the optimiser may make.
    #[arg(long, value_name = "N", default_value_t = FitOptions::default().max_evaluations)]
    pub max_evaluations: usize,
    /// Print the result as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Everything the report needs besides the fit's result.
struct Setup {
    targets: Vec<(Target, FitParameter)>,
    held: Vec<(Target, f64)>,
    output: usize,
    output_name: String,
    output_unit: String,
    column: String,
    /// Multiplies the reference's values into the output's SI unit.
    scale: f64,
}

/// `stow fit`.
pub fn fit(cx: &Context, args: &FitArgs) -> Result<(), Error> {
    let text = super::fs::read_text_data(&args.reference)
        .map_err(|e| e.to_string())
        .and_then(|b| String::from_utf8(b).map_err(|_| "it is not UTF-8 text".to_string()));
    let text = text.map_err(|reason| Error::CannotRead { path: args.reference.clone(), reason })?;
    let column = reference::read(&text, &args.column).map_err(|e| Error::Reference {
        file: args.reference.clone(),
        reason: e.to_string(),
        // The column asked for is not there: the command line is wrong. Anything else is a
        // data file with errors, as for a motion table.
        usage: matches!(
            e,
            reference::ReferenceError::NoColumn { .. } | reference::ReferenceError::TimeColumn
        ),
    })?;
    let prepared = prepare(cx, &args.run)?;
    let until = until(&args.run)?;
    let lowered = &prepared.inner.lowered;
    let system = &lowered.system;
    let setup = setup(system, args, &column)?;
    let mut series = column.series.clone();
    for v in &mut series.values {
        *v *= setup.scale;
    }
    let reference = Reference::new(series).map_err(|e| Error::Reference {
        file: args.reference.clone(),
        reason: e.to_string(),
        usage: false,
    })?;
    if args.max_evaluations == 0 {
        return Err(Error::NoEvaluations);
    }
    let output = setup.output;
    let scenario = Scenario {
        lowered,
        motions: &prepared.inner.motions,
        options: RunOptions {
            until,
            force: args.run.force,
            hidden_outputs: false,
            keep_series: true,
            visible_reversals: false,
            between_samples: true,
        },
    };
    let options = FitOptions {
        objective: args.objective.objective(),
        max_evaluations: args.max_evaluations,
        ..FitOptions::default()
    };
    let started = Instant::now();
    let result = match args.run.backend {
        BackendChoice::Jit => match Jit::compile(system) {
            Ok(jit) => run_fit(&scenario, &jit, output, &setup, &reference, &options),
            Err(e) => return Err(Error::JitUnavailable { reason: e.to_string(), command: "fit" }),
        },
        BackendChoice::Interp => {
            run_fit(&scenario, &Interpreter::new(system), output, &setup, &reference, &options)
        }
    };
    let elapsed = started.elapsed().as_secs_f64();
    let result = result.map_err(|e| Error::Data(e.to_string()))?;
    let set_line = set_line(args, &setup, &result);
    if args.json {
        let report = report_json(args, &setup, &reference, &result, &set_line, elapsed);
        print_stdout(&(serde_json::to_string_pretty(&report).unwrap_or_default() + "\n"))?;
    } else {
        print_stdout(&report_text(
            args,
            system.name.as_str(),
            &setup,
            &reference,
            &result,
            &set_line,
            elapsed,
        ))?;
    }
    Ok(())
}

/// Resolves the fitted and held parameters, the output and the reference's unit.
fn setup(
    system: &crate::ir::System,
    args: &FitArgs,
    column: &reference::ReferenceColumn,
) -> Result<Setup, Error> {
    let usage = |e: &dyn std::fmt::Display| Error::Usage(e.to_string());
    let targets = spec::fit_parameters(system, &args.vary).map_err(|e| usage(&e))?;
    let mut held = Vec::new();
    for f in &args.fix {
        let (name, value) = f
            .split_once('=')
            .ok_or_else(|| usage(&SpecError::Form { text: f.clone(), expected: "NAME=VALUE" }))?;
        let t = spec::target(system, name).map_err(|e| usage(&e))?;
        if targets.iter().any(|(v, _)| v.name == t.name) {
            return Err(Error::FittedAndHeld(t.name));
        }
        let v = spec::value(&t, value).map_err(|e| usage(&e))?;
        held.push((t, v));
    }
    // The held values, then each fitted parameter's bounds, must be physical: a fit never
    // searches, or returns, values that `stow run` refuses.
    let base: Vec<(usize, f64)> = held.iter().map(|(t, v)| (t.index, *v)).collect();
    crate::study::scenario::parameters(system, &base).map_err(Error::Usage)?;
    for (t, p) in &targets {
        if let fit::Bounds::Interval { lo, hi } = p.bounds {
            crate::study::scenario::check_bounds(system, &base, t.index, lo, hi).map_err(Error::Usage)?;
        }
    }
    let output_name =
        args.output.clone().unwrap_or_else(|| reference::split_header(&column.header).0.to_string());
    let Some((output_index, output)) = system.visible_outputs().find(|(_, o)| o.name == output_name) else {
        let outputs = system.visible_outputs().map(|(_, o)| o.name.clone()).collect();
        return Err(Error::NoOutputForColumn { output: output_name, column: column.header.clone(), outputs });
    };
    let scale = match column.unit.as_deref() {
        None => 1.0,
        Some(u) if u == output.unit => 1.0,
        Some(u) => {
            crate::sema::constant(&format!("1 {u}"), output.dim).map_err(|reason| Error::ColumnUnit {
                column: column.header.clone(),
                unit: u.to_string(),
                output_unit: output.unit.clone(),
                reason,
            })?
        }
    };
    Ok(Setup {
        targets,
        held,
        output: output_index,
        output_name,
        output_unit: output.unit.clone(),
        column: column.header.clone(),
        scale,
    })
}

/// Runs the fit on one backend.
fn run_fit<B: Backend>(
    scenario: &Scenario<'_>,
    backend: &B,
    output: usize,
    setup: &Setup,
    reference: &Reference,
    options: &FitOptions,
) -> Result<FitResult, fit::FitError> {
    let system = &scenario.lowered.system;
    let parameters_to_fit: Vec<FitParameter> = setup.targets.iter().map(|(_, p)| p.clone()).collect();
    let held: Vec<(usize, f64)> = setup.held.iter().map(|(t, v)| (t.index, *v)).collect();
    let indices: Vec<usize> = setup.targets.iter().map(|(t, _)| t.index).collect();
    let mut workspace = Workspace::new();
    let mut set: Vec<(usize, f64)> = Vec::with_capacity(held.len() + indices.len());
    fit::fit(&parameters_to_fit, reference, options, |values: &[f64]| -> Result<Series, String> {
        set.clear();
        set.extend_from_slice(&held);
        set.extend(indices.iter().copied().zip(values.iter().copied()));
        let params = parameters(system, &set)?;
        signal(scenario, backend, output, &params, &mut workspace)
    })
}

/// A value with its SI unit as `--set` takes it: `75000 N/m`, `0.4`.
fn with_unit(value: f64, dim: Dim) -> String {
    if dim.is_none() { format!("{value}") } else { format!("{value} {}", dim.si_unit()) }
}

/// The shell arguments that reproduce the fit: the command's own `--set`s for parameters
/// not fitted, then one per fitted value.
fn set_line(args: &FitArgs, setup: &Setup, result: &FitResult) -> Vec<String> {
    let fitted: Vec<&str> = setup.targets.iter().map(|(t, _)| t.name.as_str()).collect();
    let mut line: Vec<String> = args
        .run
        .set
        .iter()
        .filter(|s| s.split_once('=').is_none_or(|(n, _)| !fitted.contains(&n.trim())))
        .cloned()
        .collect();
    line.extend(
        setup
            .targets
            .iter()
            .zip(&result.values)
            .map(|((t, _), &v)| format!("{}={}", t.name, with_unit(v, t.dim))),
    );
    line
}

/// `--set 'a=1 N/m' --set b=2`, quoted for a POSIX shell.
fn shell_sets(line: &[String]) -> String {
    line.iter()
        .map(|s| {
            if s.chars().all(|c| c.is_ascii_alphanumeric() || "._=-+/".contains(c)) {
                format!("--set {s}")
            } else {
                format!("--set '{}'", s.replace('\'', r"'\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

fn bounds_text(p: &FitParameter) -> String {
    match p.bounds {
        Bounds::Interval { lo, hi } => format!("{} .. {}", sig(lo), sig(hi)),
        Bounds::Positive => "> 0".into(),
    }
}

fn report_text(
    args: &FitArgs,
    scenario: &str,
    setup: &Setup,
    reference: &Reference,
    result: &FitResult,
    set_line: &[String],
    elapsed: f64,
) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "fit of {scenario} to `{}` column `{}` (objective {}): {} runs ({} failed) in {elapsed:.2} s, {}",
        args.reference.display(),
        setup.column,
        args.objective.objective().name(),
        result.evaluations,
        result.failed_evaluations,
        match result.stop {
            fit::Stop::Converged => "converged",
            fit::Stop::RestartsUsed => "converged (restarts used up)",
            fit::Stop::Budget => "stopped at --max-evaluations",
        }
    );
    let _ = writeln!(out);
    let mut rows =
        vec![vec!["parameter".to_string(), "start".into(), "fitted".into(), "unit".into(), "bounds".into()]];
    for ((t, p), &v) in setup.targets.iter().zip(&result.values) {
        rows.push(vec![
            t.name.clone(),
            sig(p.effective_start()),
            sig(v),
            unit_or_dash(t.dim),
            bounds_text(p),
        ]);
    }
    for (t, v) in &setup.held {
        rows.push(vec![t.name.clone(), sig(*v), "held".into(), unit_or_dash(t.dim), String::new()]);
    }
    out.push_str(&table(&rows));
    let _ = writeln!(out);
    let c = &result.comparison;
    let unit = &setup.output_unit;
    let frequency = |f: &Result<f64, crate::study::signal::SignalError>| match f {
        Ok(f) => format!("{} Hz", sig(*f)),
        Err(_) => "none".into(),
    };
    let mut rows =
        vec![vec![setup.output_name.clone(), "model".to_string(), "reference".into(), "error".into()]];
    rows.push(vec![
        "peak".into(),
        format!("{} {unit}", sig(c.peak_model)),
        format!("{} {unit}", sig(c.peak_reference)),
        format!("{:+.3} %", c.peak_error_pct()),
    ]);
    rows.push(vec![
        "first frequency".into(),
        frequency(&c.frequency_model),
        frequency(&c.frequency_reference),
        c.frequency_error_pct().map_or_else(|| "-".into(), |e| format!("{e:+.3} %")),
    ]);
    rows.push(vec![
        "RMS error".into(),
        format!("{} {unit}", sig(c.rms_error)),
        format!("{} {unit} RMS", sig(c.rms_reference)),
        format!("{:.3} % of the RMS", c.relative_rms() * 100.0),
    ]);
    out.push_str(&table(&rows));
    if let (Err(e), true) = (&c.frequency_model, reference.frequency.is_ok()) {
        let _ = writeln!(out, "\nthe model has no first frequency: {e}");
    }
    if let Err(e) = &reference.frequency {
        let _ = writeln!(out, "\nthe reference has no first frequency: {e}");
    }
    let _ = writeln!(out, "\nobjective {} at the start, {} fitted", sig(result.start_cost), sig(result.cost));
    let _ = writeln!(out, "reproduce with: stow run {} {}", args.run.file.display(), shell_sets(set_line));
    if !setup.held.is_empty() {
        let held: Vec<String> =
            setup.held.iter().map(|(t, v)| format!("{}={}", t.name, with_unit(*v, t.dim))).collect();
        let _ = writeln!(
            out,
            "(this stage also held {} with --fix; `stow run` cannot: carry the fitted values into the next stage with --set)",
            held.join(", ")
        );
    }
    out
}

fn unit_or_dash(dim: Dim) -> String {
    if dim.is_none() { "-".into() } else { dim.si_unit() }
}

fn finite(v: f64) -> Json {
    if v.is_finite() { json!(v) } else { Json::Null }
}

fn report_json(
    args: &FitArgs,
    setup: &Setup,
    reference: &Reference,
    result: &FitResult,
    set_line: &[String],
    elapsed: f64,
) -> Json {
    let c = &result.comparison;
    let parameters: Vec<Json> = setup
        .targets
        .iter()
        .zip(&result.values)
        .map(|((t, p), &v)| {
            let bounds = match p.bounds {
                Bounds::Interval { lo, hi } => json!([lo, hi]),
                Bounds::Positive => Json::Null,
            };
            json!({"name": t.name, "unit": unit_or_dash(t.dim), "start": p.effective_start(), "value": v, "bounds": bounds})
        })
        .collect();
    let held: Vec<Json> = setup
        .held
        .iter()
        .map(|(t, v)| json!({"name": t.name, "unit": unit_or_dash(t.dim), "value": v}))
        .collect();
    json!({
        "scenario": args.run.file.display().to_string(),
        "reference": {
            "file": args.reference.display().to_string(),
            "column": setup.column,
            "peak": reference.peak,
            "frequency": reference.frequency.as_ref().ok(),
        },
        "output": {"name": setup.output_name, "unit": setup.output_unit},
        "objective": args.objective.objective().name(),
        "parameters": parameters,
        "held": held,
        "peak": {"model": finite(c.peak_model), "reference": c.peak_reference, "error_pct": finite(c.peak_error_pct())},
        "frequency": {
            "model": c.frequency_model.as_ref().ok(),
            "reference": c.frequency_reference.as_ref().ok(),
            "error_pct": c.frequency_error_pct(),
        },
        "rms_error": finite(c.rms_error),
        "relative_rms": finite(c.relative_rms()),
        "cost": finite(result.cost),
        "start_cost": finite(result.start_cost),
        "evaluations": result.evaluations,
        "failed_evaluations": result.failed_evaluations,
        "rounds": result.rounds,
        "stop": match result.stop {
            fit::Stop::Converged => "converged",
            fit::Stop::RestartsUsed => "restarts_used",
            fit::Stop::Budget => "budget",
        },
        "elapsed_s": elapsed,
        "set": set_line,
        "command": format!("stow run {} {}", args.run.file.display(), shell_sets(set_line)),
    })
}
