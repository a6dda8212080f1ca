//! `stow run`: compile a scenario, run it, and report or write its results.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::{Map, Value as Json, json};

use super::atomic::{FileSet, OutputPath, check_result_folder, create_result_folder};
use super::fs::FsLoader;
use super::render::{print_diagnostics, print_stdout};
use super::{Context, Error};
use crate::diag::SourceMap;
use crate::diag::number as fmt_num;
use crate::ir::System;
use crate::pipeline::{self, BackendKind, Preparation};
use crate::run::{RunOptions, RunRecord};
use crate::sema::Override;

/// Which backend runs the system.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BackendChoice {
    /// Native code compiled with cranelift.
    Jit,
    /// The reference interpreter.
    Interp,
}

/// The options of `stow run` (shared by the commands that run a scenario first).
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// The scenario.
    pub file: PathBuf,
    /// Override a parameter: `--set height=80mm`, `--set bag.ratio=0.3`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Stop at this time instead of `simulate { until }`: `--until 2s`.
    // A negative time is refused with its reason, not taken for an unknown option.
    #[arg(long, value_name = "TIME", allow_hyphen_values = true)]
    pub until: Option<String>,
    /// The backend.
    #[arg(long, value_enum, default_value_t = BackendChoice::Jit)]
    pub backend: BackendChoice,
    /// Run even if the results would hold more than 100,000,000 output values (a run never
    /// has more than 2^30 samples, nor more than 100,000,000 integration steps).
    #[arg(long)]
    pub force: bool,
}

/// A compiled scenario with its motions and its source files, ready to run.
pub struct Prepared {
    /// The source files, for diagnostics.
    pub sources: SourceMap,
    /// The scenario and its motions.
    pub inner: pipeline::Prepared,
    /// Every file read to prepare it (model, imports, tables): no output may replace one.
    pub inputs: Vec<PathBuf>,
}

/// Parses `--set NAME=VALUE` arguments.
pub fn overrides(set: &[String]) -> Result<Vec<Override>, String> {
    set.iter()
        .map(|s| match s.split_once('=') {
            Some((name, value)) if !name.trim().is_empty() => {
                Ok(Override { name: name.trim().to_string(), value: value.trim().to_string() })
            }
            _ => Err(format!("`--set {s}` must have the form NAME=VALUE")),
        })
        .collect()
}

/// Compiles the scenario and loads its motions, printing diagnostics.
pub fn prepare(cx: &Context, args: &RunArgs) -> Result<Prepared, Error> {
    super::check::readable(&args.file)?;
    let overrides = overrides(&args.set).map_err(Error::Usage)?;
    let mut loader = FsLoader::new(cx.stdlib.clone());
    let mut sources = SourceMap::new();
    let (preparation, diags) = pipeline::prepare(&args.file, &mut loader, &mut sources, &overrides);
    print_diagnostics(cx, &sources, &diags);
    match preparation {
        Preparation::Ready(inner) => Ok(Prepared { sources, inner: *inner, inputs: loader.read }),
        Preparation::Library => {
            Err(Error::Library { file: args.file.clone(), what: "there is nothing to run" })
        }
        // Errors only of the command line (`--set` naming nothing, or a value there that is
        // bad or does not even parse) are usage errors; any in the model or its data makes
        // it a model error.
        Preparation::Failed
            if diags.iter().filter(|d| d.severity() == crate::diag::Severity::Error).all(|d| {
                d.problem.code().starts_with("E06") || sources.file(d.span.file).name.starts_with("--set ")
            }) =>
        {
            Err(Error::CommandLine)
        }
        Preparation::Failed => Err(Error::Model),
    }
}

/// Parses `--until`.
pub fn until(args: &RunArgs) -> Result<Option<f64>, Error> {
    let Some(text) = &args.until else { return Ok(None) };
    match crate::sema::constant(text, crate::units::Dim::TIME) {
        Ok(t) if t > 0.0 => Ok(Some(t)),
        Ok(t) => Err(Error::UntilNotPositive { text: text.clone(), seconds: t }),
        Err(m) => Err(Error::FlagValue { flag: "--until", text: text.clone(), reason: m }),
    }
}

/// Runs a prepared scenario with the chosen backend; a failure's diagnostic is printed.
pub fn execute(
    cx: &Context,
    prepared: &Prepared,
    args: &RunArgs,
    params: &[f64],
    hidden_outputs: bool,
    keep_series: bool,
) -> Result<RunRecord, Error> {
    let options = RunOptions {
        until: until(args)?,
        force: args.force,
        hidden_outputs,
        keep_series,
        // `stow fatigue` needs only the stresses' reversals.
        visible_reversals: keep_series,
        between_samples: true,
    };
    let kind = match args.backend {
        BackendChoice::Jit => BackendKind::Jit,
        BackendChoice::Interp => BackendKind::Interpreter,
    };
    let t_end = crate::run::end_time(&prepared.inner.lowered.system, &prepared.inner.motions, &options)
        .unwrap_or(0.0);
    let mut progress = super::progress::RunProgress::new(t_end, cx.quiet);
    let result =
        pipeline::run_with_progress(&prepared.inner, kind, params, &options, &mut |t| progress.update(t));
    progress.finish();
    match result {
        Ok((record, _)) => {
            let warnings = pipeline::run_warnings(&prepared.inner, &record, params);
            print_diagnostics(cx, &prepared.sources, &warnings);
            Ok(record)
        }
        Err(d) => {
            // A run that fails with values the command line set: show them beside it.
            let mut d = *d;
            for o in overrides(&args.set).unwrap_or_default() {
                if let Some(file) = prepared.sources.find(&format!("--set {}", o.name)) {
                    let span = crate::diag::Span::new(file, 0..prepared.sources.file(file).text.len());
                    d = d.with_related(span, format!("this run sets `{}` from the command line", o.name));
                }
            }
            print_diagnostics(cx, &prepared.sources, &[d]);
            Err(Error::Model)
        }
    }
}

/// The optional files of `run --out DIR`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Extras {
    /// `reversals.csv`.
    pub reversals: bool,
    /// `timeseries.rsp`.
    pub rpc3: bool,
}

impl Extras {
    /// The files `run --out DIR` writes with these, in the order they are put in place.
    pub fn files(self) -> Vec<&'static str> {
        let mut files = RESULT_FILES.to_vec();
        if self.reversals {
            files.push(REVERSALS_FILE);
        }
        if self.rpc3 {
            files.push(RPC3_FILE);
        }
        files
    }
}

/// `stow run`.
pub fn run(
    cx: &Context,
    args: &RunArgs,
    out: Option<&Path>,
    extras: Extras,
    json: bool,
) -> Result<(), Error> {
    let prepared = prepare(cx, args)?;
    // Where the results go is checked before the run, not after it.
    let files = extras.files();
    let targets = out
        .map(|dir| check_result_folder(dir, &files, &prepared.inputs))
        .transpose()
        .map_err(Error::Usage)?;
    let system = &prepared.inner.lowered.system;
    let params = system.default_params();
    let record = execute(cx, &prepared, args, &params, false, true)?;
    let summary = summary_json(system, &record, prepared.inner.compile_s);
    if let (Some(dir), Some(targets)) = (out, &targets) {
        write_results(dir, targets, system, (&record, extras), &summary).map_err(Error::write_failed)?;
    }
    if json {
        print_stdout(&(serde_json::to_string_pretty(&summary).unwrap_or_default() + "\n"))?;
    } else if out.is_none() {
        print_stdout(&summary_text(system, &record, prepared.inner.compile_s))?;
    } else if let Some(dir) = out
        && !cx.quiet
    {
        let extra: String = files[RESULT_FILES.len()..].iter().map(|f| format!(", {f}")).collect();
        note!("wrote {}/timeseries.csv, events.csv{extra} and summary.json", dir.display());
    }
    Ok(())
}

/// The files `run --out DIR` writes, in the order they are put in place.
pub const RESULT_FILES: [&str; 3] = ["timeseries.csv", "events.csv", "summary.json"];

/// The file `run --out DIR --reversals` writes too.
pub const REVERSALS_FILE: &str = "reversals.csv";

/// The file `run --out DIR --rpc3` writes too.
pub const RPC3_FILE: &str = "timeseries.rsp";

/// The samples as an RPC III file: one float32 channel per output, named and in units as the
/// outputs are, `DELTA_T` the sample interval.
pub fn timeseries_rsp(record: &RunRecord) -> Result<Vec<u8>, String> {
    let delta_t = crate::data::rpc3::uniform_interval(&record.times).ok_or_else(|| {
        format!(
            "cannot write {RPC3_FILE}: an RPC III file needs at least two samples at a uniform interval from t = 0, and this run has {}",
            record.times.len()
        )
    })?;
    let channels: Vec<(&str, &str, &[f64])> = record
        .names
        .iter()
        .zip(&record.units)
        .zip(&record.series)
        .map(|((name, unit), values)| (name.as_str(), unit.as_str(), values.as_slice()))
        .collect();
    crate::data::rpc3::write(delta_t, &channels, crate::data::rpc3::Rpc3Encoding::Float32)
        .map_err(|e| format!("cannot write {RPC3_FILE}: {e}"))
}

/// The reversals of every recorded output as CSV, in long form: one row per reversal,
/// outputs in their order, each in time order.
pub fn reversals_csv(record: &RunRecord) -> String {
    let rows: usize = record.reversals.iter().map(Vec::len).sum();
    let mut out = String::with_capacity(32 * rows + 32);
    out.push_str("output,time [s],value,unit\n");
    for ((name, unit), reversals) in record.names.iter().zip(&record.units).zip(&record.reversals) {
        for &(t, v) in reversals {
            let _ = writeln!(out, "{name},{t},{v},{unit}");
        }
    }
    out
}

/// The summary as JSON.
pub fn summary_json(system: &System, record: &RunRecord, compile_s: f64) -> Json {
    let mut outputs = Map::new();
    for (i, name) in record.names.iter().enumerate() {
        let s = record.summary(i);
        let mut entry = json!({"unit": record.units[i], "max": s.max, "t_max": s.t_max, "min": s.min, "t_min": s.t_min, "mean": s.mean, "rms": s.rms});
        if s.non_finite > 0 {
            entry["non_finite_samples"] = json!(s.non_finite);
        }
        outputs.insert(name.clone(), entry);
    }
    let counts: Map<String, Json> =
        record.event_counts(system).into_iter().map(|(n, c)| (n, json!(c))).collect();
    let impulses: Map<String, Json> = record
        .impulses(system.guards.len())
        .into_iter()
        .map(|(g, max, sum)| (system.guards[g].name.clone(), json!({"max": max, "sum": sum})))
        .collect();
    json!({
        "scenario": system.name,
        "t_end": record.t_end,
        "outputs": outputs,
        "events": {"count": counts, "first_touchdown": record.first_touchdown(), "impulse": impulses},
        "stats": {
            "method": record.method.name(),
            "method_reason": record.method_reason,
            "steps": record.stats.steps,
            "rejected": record.stats.rejected_steps,
            "rhs_evals": record.stats.rhs_evaluations,
            "jacobians": record.stats.jacobians,
            "factorisations": record.stats.factorisations,
            "matrix": record.stats.matrix,
            "events": record.stats.events,
            "samples": record.stats.samples,
            "compile_s": compile_s,
            "solve_s": record.solve_s,
        },
    })
}

/// The human summary.
pub fn summary_text(system: &System, record: &RunRecord, compile_s: f64) -> String {
    let mut out = String::new();
    let st = &record.stats;
    let _ = writeln!(
        out,
        "{}: {} s simulated in {} (compiled in {}), {} method; {} steps ({} rejected), {} right-hand sides, {} events",
        system.name,
        fmt_num(record.t_end),
        human_time(record.solve_s),
        human_time(compile_s),
        record.method.name(),
        st.steps,
        st.rejected_steps,
        st.rhs_evaluations,
        st.events
    );
    let _ = writeln!(out);
    let header = ["output", "unit", "max", "at t [s]", "min", "at t [s]", "mean", "rms"];
    let mut rows = vec![header.iter().map(|s| s.to_string()).collect::<Vec<_>>()];
    for (i, name) in record.names.iter().enumerate() {
        let s = record.summary(i);
        rows.push(vec![
            name.clone(),
            record.units[i].clone(),
            sig(s.max),
            format!("{:.6}", s.t_max),
            sig(s.min),
            format!("{:.6}", s.t_min),
            sig(s.mean),
            sig(s.rms),
        ]);
    }
    out.push_str(&table(&rows));
    let counts = record.event_counts(system);
    if counts.is_empty() {
        let _ = writeln!(out, "\nno events");
    } else {
        let list: Vec<String> = counts.iter().map(|(n, c)| format!("{n} {c}")).collect();
        let _ = writeln!(out, "\nevents: {}", list.join(", "));
        if let Some(t) = record.first_touchdown() {
            let _ = writeln!(out, "first touchdown at t = {t:.9} s");
        }
    }
    out
}

/// Aligns rows into columns (the first column left-aligned, the others right-aligned).
pub fn table(rows: &[Vec<String>]) -> String {
    let n = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..n)
        .map(|c| rows.iter().filter_map(|r| r.get(c)).map(|s| s.chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for r in rows {
        let cells: Vec<String> =
            r.iter()
                .enumerate()
                .map(|(c, s)| {
                    if c == 0 { format!("{s:<w$}", w = widths[c]) } else { format!("{s:>w$}", w = widths[c]) }
                })
                .collect();
        let _ = writeln!(out, "{}", cells.join("  ").trim_end());
    }
    out
}

/// Six significant digits.
pub fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.5e}")
    }
}

fn human_time(s: f64) -> String {
    if s < 1e-3 {
        format!("{:.1} µs", s * 1e6)
    } else if s < 1.0 {
        format!("{:.2} ms", s * 1e3)
    } else {
        format!("{s:.2} s")
    }
}

/// The time series as CSV: `t [s]` then one column per output with its unit.
pub fn timeseries_csv(record: &RunRecord) -> String {
    let mut out = String::with_capacity(record.times.len() * (record.series.len() + 1) * 12);
    out.push_str("t [s]");
    for (n, u) in record.names.iter().zip(&record.units) {
        let _ = write!(out, ",{n} [{u}]");
    }
    out.push('\n');
    for (i, t) in record.times.iter().enumerate() {
        let _ = write!(out, "{t}");
        for s in &record.series {
            let _ = write!(out, ",{}", s[i]);
        }
        out.push('\n');
    }
    out
}

/// The events as CSV.
pub fn events_csv(system: &System, record: &RunRecord) -> String {
    let mut out =
        String::from("t [s],contact,kind,velocity_before [m/s],velocity_after [m/s],impulse [N*s]\n");
    for e in &record.events {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{}",
            e.time,
            system.guards[e.guard].name,
            e.kind.name(),
            e.velocity_before,
            e.velocity_after,
            e.impulse
        );
    }
    out
}

fn write_results(
    dir: &Path,
    targets: &[OutputPath],
    system: &System,
    (record, extras): (&RunRecord, Extras),
    summary: &Json,
) -> Result<(), String> {
    // Everything is made before the folder is, so a file that cannot be made leaves no folder.
    let text = serde_json::to_string_pretty(summary).map_err(|e| e.to_string())? + "\n";
    let mut contents: Vec<Vec<u8>> =
        vec![timeseries_csv(record).into_bytes(), events_csv(system, record).into_bytes(), text.into_bytes()];
    if extras.reversals {
        contents.push(reversals_csv(record).into_bytes());
    }
    if extras.rpc3 {
        contents.push(timeseries_rsp(record)?);
    }
    create_result_folder(dir)?;
    let mut set = FileSet::new();
    for (target, bytes) in targets.iter().zip(&contents) {
        set.add(target, bytes)?;
    }
    set.commit()
}
