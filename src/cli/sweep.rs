//! `stow sweep` and `stow merge`: run a scenario over a grid or a Monte Carlo sample of its
//! parameters, in parallel, into one CSV row per variant; and join the CSVs of a study split
//! with `--shard` into the file one machine would have written.
//!
//! The scenario is compiled once with the JIT; every thread runs its own clone. The CSV is
//! written whole or not at all (`atomic`). The reliability summary (the probability that a
//! fatigue case's damage reaches 1 within the duty cycle, with its 95 % Wilson interval) is
//! computed from the CSV text itself, so a sweep and the merge of its shards report the same.

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use serde_json::{Value as Json, json};

use super::atomic::{OutputPath, write_file};
use super::render::print_stdout;
use super::run::{BackendChoice, RunArgs, prepare, table, until};
use super::{Context, Error};
use crate::codegen::Jit;
use crate::ir::Interpreter;
use crate::motion::Motion;
use crate::run::RunOptions;
use crate::study::fingerprint::Fingerprint;
use crate::study::reliability::Proportion;
use crate::study::scenario::Scenario;
use crate::study::spec;
use crate::study::sweep::{self, Plan, Row, Shard};
use crate::study::table::{self as sweep_table, Study};

/// The most worker threads `--jobs` takes.
pub const MAX_JOBS: usize = 256;

/// The most variants one `stow sweep` runs (its rows are held in memory until the CSV is
/// written); a larger study is split with `--shard`.
pub const MAX_VARIANTS_PER_RUN: usize = 1_000_000;

/// The options of `stow sweep`.
#[derive(Debug, Clone, clap::Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// A grid axis: N values (1 to 1,000,000) from LO to HI, both included (units as `--set`
    /// takes them):
    /// `--vary 'bag.k=50 kN/m..100 kN/m:6'`. Several axes make their cartesian product, the
    /// first varying slowest.
    #[arg(long, value_name = "NAME=LO..HI:N")]
    pub vary: Vec<String>,
    /// A sampled parameter: `--sample 'bag.ratio=normal(0.4, 0.04)'` or
    /// `--sample 'bag.total=uniform(80 kg, 100 kg)'`.
    #[arg(long, value_name = "NAME=DIST")]
    pub sample: Vec<String>,
    /// How many Monte Carlo variants.
    #[arg(long, value_name = "N")]
    pub samples: Option<usize>,
    /// The Monte Carlo seed: variant i draws from the stream i of ChaCha20 seeded with it
    /// (default 1; a grid has no seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads, 1 to 256 (default: the machine's cores; never more than the
    /// variants).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Run only every N-th variant, starting at the I-th: I counts from 1 (`--shard 1/4` ..
    /// `--shard 4/4`, as a Slurm array `--array=1-4` numbers its tasks); join the shards'
    /// files with `stow merge`. One run takes at most 1,000,000 variants: split a larger
    /// study.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// The CSV file to write.
    #[arg(long, short, value_name = "FILE")]
    pub out: PathBuf,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The options of `stow merge`.
#[derive(Debug, Clone, clap::Args)]
pub struct MergeArgs {
    /// The shards' CSV files, in any order (each at most 1 GiB, each line at most 1 MiB).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// The merged CSV file to write.
    #[arg(long, short, value_name = "FILE")]
    pub output: PathBuf,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `stow sweep`.
pub fn sweep(cx: &Context, args: &SweepArgs) -> Result<(), Error> {
    if !args.vary.is_empty() && !args.sample.is_empty() {
        return Err(Error::GridAndSample);
    }
    if !args.sample.is_empty() && args.samples.is_none() {
        return Err(Error::SampleWithoutCount);
    }
    if args.sample.is_empty() && args.samples.is_some() {
        return Err(Error::CountWithoutSample);
    }
    if args.sample.is_empty() && args.seed.is_some() {
        return Err(Error::SeedWithoutSample);
    }
    // A parameter both set and varied would be set for nothing: the sweep's value wins.
    let varied =
        args.vary.iter().chain(&args.sample).filter_map(|v| v.split_once('=').map(|(n, _)| n.trim()));
    for name in varied {
        if args.run.set.iter().any(|s| s.split_once('=').is_some_and(|(n, _)| n.trim() == name)) {
            return Err(Error::SetAndVaried(name.to_string()));
        }
    }
    let shard = args
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()
        .map_err(|e| Error::Usage(e.to_string()))?
        .unwrap_or(Shard::ALL);
    let jobs = match args.jobs {
        Some(n) if n == 0 || n > MAX_JOBS => return Err(Error::Jobs(n)),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let prepared = prepare(cx, &args.run)?;
    let target = OutputPath::check(&args.out, &prepared.inputs).map_err(Error::Usage)?;
    let until = until(&args.run)?;
    let lowered = &prepared.inner.lowered;
    let system = &lowered.system;
    let plan = if args.sample.is_empty() {
        spec::grid_axes(system, &args.vary)
            .map_err(|e| e.to_string())
            .and_then(|a| Plan::grid(a).map_err(|e| e.to_string()))
    } else {
        spec::sample_axes(system, &args.sample).map_err(|e| e.to_string()).and_then(|a| {
            Plan::monte_carlo(a, args.samples.unwrap_or(0), args.seed.unwrap_or(1)).map_err(|e| e.to_string())
        })
    };
    let plan = plan.map_err(Error::Usage)?;
    // The rows of one run are held in memory until the file is written: a study larger than
    // that is split across runs.
    let in_this_run = plan.len().div_ceil(shard.count);
    if in_this_run > MAX_VARIANTS_PER_RUN {
        let shards = plan.len().div_ceil(MAX_VARIANTS_PER_RUN);
        return Err(Error::TooManyVariants { in_this_run, variants: plan.len(), shards });
    }
    let variants: Vec<usize> = shard.variants(plan.len()).collect();
    // More threads than variants would only wait.
    let jobs = jobs.min(variants.len().max(1));
    let scenario = Scenario {
        lowered,
        motions: &prepared.inner.motions,
        // A variant's measures need the summaries and the reversals, not the samples.
        options: RunOptions {
            until,
            force: args.run.force,
            hidden_outputs: true,
            keep_series: false,
            visible_reversals: false,
            between_samples: true,
        },
    };
    let bar = progress_bar(variants.len());
    let tick = || bar.inc(1);
    let started = Instant::now();
    let rows = match args.run.backend {
        BackendChoice::Jit => match Jit::compile(system) {
            Ok(jit) => sweep::run(&scenario, &jit, &plan, &variants, jobs, &tick),
            Err(e) => {
                bar.finish_and_clear();
                return Err(Error::JitUnavailable { reason: e.to_string(), command: "sweep" });
            }
        },
        BackendChoice::Interp => {
            sweep::run(&scenario, &Interpreter::new(system), &plan, &variants, jobs, &tick)
        }
    };
    let elapsed = started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let rows = rows.map_err(|e| Error::Usage(e.to_string()))?;
    let header = sweep_table::header(&plan.targets(), &sweep::Columns::of(lowered));
    let study = Study { fingerprint: fingerprint(&prepared, args, &plan), variants: plan.len() };
    let text = sweep_table::csv(&header, &rows, &study);
    write_file(&target, text.as_bytes()).map_err(Error::write_failed)?;
    report_failures(&rows);
    let reliability = sweep_table::reliability(&args.out.display().to_string(), &text).unwrap_or_default();
    let failed = rows.iter().filter(|r| r.outcome.is_err()).count();
    let summary = Summary {
        scenario: &system.name,
        plan: plan_text(&plan),
        variants: rows.len(),
        total: plan.len(),
        shard,
        jobs,
        elapsed,
        failed,
        out: &args.out,
        reliability: &reliability,
    };
    if args.json {
        print_stdout(&(serde_json::to_string_pretty(&summary.json()).unwrap_or_default() + "\n"))?;
    } else {
        print_stdout(&summary.text())?;
    }
    // Every variant failed: each was reported as a warning above.
    if failed > 0 && failed == rows.len() { Err(Error::Model) } else { Ok(()) }
}

/// The study's fingerprint (see `study::fingerprint`): the model's sources, the overrides,
/// `--until`, the hull motions and the plan. Not the shard, the jobs or the backend (both
/// backends give the same bits), so every shard of one study has the same.
fn fingerprint(prepared: &super::run::Prepared, args: &SweepArgs, plan: &Plan) -> String {
    let mut f = Fingerprint::new();
    for file in prepared.sources.files() {
        f.add(file.name.as_bytes()).add(file.text.as_bytes());
    }
    for set in &args.run.set {
        f.add(set.as_bytes());
    }
    f.add(args.run.until.as_deref().unwrap_or("").as_bytes());
    for motion in &prepared.inner.motions {
        match motion {
            Motion::Stationary { g } => f.add(b"stationary").add_numbers(&[*g]),
            Motion::Table(table) => {
                f.add(b"table").add_numbers(table.times());
                for row in table.rows() {
                    f.add_numbers(row);
                }
                &mut f
            }
        };
    }
    f.add(format!("{plan:?}").as_bytes());
    f.hex()
}

/// A bar on stderr when it is a terminal; hidden otherwise (logs, pipes, batch jobs).
fn progress_bar(len: usize) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len as u64);
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} variants, {eta} left") {
        bar.set_style(style);
    }
    bar
}

/// Warns about failed variants on stderr: the count, and the first few messages.
fn report_failures(rows: &[Row]) {
    let failed: Vec<&Row> = rows.iter().filter(|r| r.outcome.is_err()).collect();
    for r in failed.iter().take(3) {
        if let Err(m) = &r.outcome {
            note!("warning: variant {} failed: {m}", r.variant);
        }
    }
    if failed.len() > 3 {
        note!("warning: {} more variants failed (see the `error` column)", failed.len() - 3);
    }
}

fn plan_text(plan: &Plan) -> String {
    match plan {
        Plan::Grid { axes } => {
            let sizes: Vec<String> = axes.iter().map(|a| a.values.len().to_string()).collect();
            format!("grid {}", sizes.join(" × "))
        }
        Plan::MonteCarlo { axes, samples, seed } => {
            let d: Vec<String> = axes
                .iter()
                .map(|a| {
                    let unit = a.target.unit();
                    let unit = if unit.is_empty() { unit } else { format!(" {unit}") };
                    format!("{} ~ {}{unit}", a.target.name, a.distribution.describe())
                })
                .collect();
            format!("Monte Carlo, {samples} samples, seed {seed}: {}", d.join(", "))
        }
    }
}

/// What a sweep or a merge reports.
struct Summary<'a> {
    scenario: &'a str,
    plan: String,
    variants: usize,
    total: usize,
    shard: Shard,
    jobs: usize,
    elapsed: f64,
    failed: usize,
    out: &'a Path,
    reliability: &'a [(String, Proportion)],
}

impl Summary<'_> {
    fn text(&self) -> String {
        let mut out = String::new();
        let shard = if self.shard == Shard::ALL {
            String::new()
        } else {
            format!(" (shard {}/{} of {})", self.shard.number, self.shard.count, self.total)
        };
        let rate = if self.elapsed > 0.0 { self.variants as f64 / self.elapsed } else { 0.0 };
        let _ = writeln!(
            out,
            "swept {}: {} variants{shard}, {}, on {} jobs in {:.2} s ({rate:.0} variants/s); {} failed",
            self.scenario, self.variants, self.plan, self.jobs, self.elapsed, self.failed
        );
        let _ = writeln!(out, "wrote {}", self.out.display());
        out.push_str(&reliability_text(self.reliability));
        out
    }

    fn json(&self) -> Json {
        json!({
            "scenario": self.scenario,
            "plan": self.plan,
            "variants": self.variants,
            "total": self.total,
            "shard": {"number": self.shard.number, "count": self.shard.count},
            "jobs": self.jobs,
            "elapsed_s": self.elapsed,
            "failed": self.failed,
            "out": self.out.display().to_string(),
            "reliability": reliability_json(self.reliability),
        })
    }
}

fn reliability_text(reliability: &[(String, Proportion)]) -> String {
    let mut out = String::new();
    if reliability.is_empty() {
        return out;
    }
    let _ = writeln!(
        out,
        "\nprobability that the damage reaches 1 within the duty cycle (95 % Wilson interval):"
    );
    let mut rows = vec![vec!["case".to_string(), "failures".into(), "P".into(), "interval".into()]];
    for (case, p) in reliability {
        if p.trials == 0 {
            rows.push(vec![case.clone(), "no variant ran".into(), "-".into(), "-".into()]);
            continue;
        }
        rows.push(vec![
            case.clone(),
            format!("{} of {}", p.count, p.trials),
            format!("{:.4}", p.estimate),
            format!("{:.4} .. {:.4}", p.lower, p.upper),
        ]);
    }
    out.push_str(&table(&rows));
    out
}

fn reliability_json(reliability: &[(String, Proportion)]) -> Json {
    Json::Array(
        reliability
            .iter()
            .map(|(case, p)| {
                json!({
                    "case": case,
                    "failures": p.count,
                    "trials": p.trials,
                    "probability": p.estimate,
                    "interval": [p.lower, p.upper],
                    "method": "wilson",
                    "confidence": 0.95,
                })
            })
            .collect(),
    )
}

/// `stow merge`.
pub fn merge(args: &MergeArgs) -> Result<(), Error> {
    let target = OutputPath::check(&args.output, &args.files).map_err(Error::Usage)?;
    let mut files = Vec::with_capacity(args.files.len());
    for path in &args.files {
        let text = super::fs::read_text_data(path)
            .map_err(|e| e.to_string())
            .and_then(|b| String::from_utf8(b).map_err(|_| "it is not UTF-8 text".to_string()));
        let text = text.map_err(|reason| Error::CannotRead { path: path.clone(), reason })?;
        files.push((path.display().to_string(), text));
    }
    let (merged, rows) = sweep_table::merge(&files).map_err(|e| Error::Data(e.to_string()))?;
    // A merge's write failure is reported as an error even when Ctrl-C caused it.
    write_file(&target, merged.as_bytes()).map_err(Error::Write)?;
    let name = args.output.display().to_string();
    let reliability = sweep_table::reliability(&name, &merged).unwrap_or_default();
    if args.json {
        let j = json!({
            "files": args.files.len(),
            "variants": rows,
            "out": name,
            "reliability": reliability_json(&reliability),
        });
        print_stdout(&(serde_json::to_string_pretty(&j).unwrap_or_default() + "\n"))?;
    } else {
        let mut out = format!("merged {} files: {rows} variants into {name}\n", args.files.len());
        out.push_str(&reliability_text(&reliability));
        print_stdout(&out)?;
    }
    Ok(())
}
