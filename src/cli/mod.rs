//! The command line: argument parsing, file IO, rendering of results and diagnostics.
//!
//! This is the only module that touches files, the terminal or the process's exit status.
//! Exit statuses: 0 success, 1 the model (or a data file) has errors, 2 usage or IO errors.
//! A command returns an `Error` (`error.rs`), printed here once with its exit status.

/// `eprintln!` that cannot panic: a message to a closed or full stderr (`2>/dev/full`,
/// `2>&1 | true`) is dropped, and the exit status still says how the command went.
macro_rules! note {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

mod atomic;
mod check;
mod course;
mod data;
pub use data::parse_column;
mod error;
use error::Error;
mod fatigue;
mod fit;
use crate::fs;
mod interrupt;
mod plot;
mod progress;
mod render;
mod report;
mod run;
mod sweep;
mod top_view;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

/// Exit status for a model with errors.
pub const EXIT_MODEL_ERROR: u8 = 1;
/// Exit status for a usage or IO error.
pub const EXIT_USAGE: u8 = 2;

/// The exit statuses, as `--help` shows them under every command.
pub const EXIT_STATUS_HELP: &str = "Exit status:
  0  success
  1  the model or a data file has errors (each reported with its file, line and column), or a run failed
  2  a usage or IO error (a missing file, a bad option, a file that cannot be written)";

/// A model compiler for the durability of off-road vehicle stowage.
#[derive(Debug, Parser)]
#[command(name = "stow", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    /// Use the stdlib in this folder instead of the embedded one.
    #[arg(long, global = true, value_name = "DIR")]
    stdlib: Option<PathBuf>,
    /// Diagnostics one per line (`file:line:col: error[CODE]: message`).
    #[arg(long, global = true)]
    short: bool,
    /// No progress bar and no `wrote FILE` notes on stderr (errors and warnings are still
    /// printed).
    #[arg(short, long, global = true)]
    quiet: bool,
    /// Do not print warnings (errors are still printed).
    #[arg(long, global = true)]
    no_warnings: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Check model files: syntax, names, units, physics constraints.
    ///
    /// Example: stow check models/drop_test.stow models/stowage_box.stow
    Check {
        /// The files to check.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print the results as JSON on stdout: `{"files": [{"file", "ok", "errors",
        /// "warnings", "diagnostics": [{"code", "severity", "message", "file", "line",
        /// "column"}]}]}`.
        #[arg(long)]
        json: bool,
    },
    /// Print a compiler stage of a model.
    ///
    /// Example: stow emit --ast models/drop_test.stow
    Emit {
        /// The parsed syntax tree, as JSON.
        #[arg(long, group = "stage")]
        ast: bool,
        /// The hybrid system: states, parameters, equations, guards, resets, outputs.
        #[arg(long, group = "stage")]
        ir: bool,
        /// The cranelift IR the JIT compiles: one function each for the right-hand side, the
        /// guards, every touchdown and the outputs.
        #[arg(long, group = "stage")]
        clif: bool,
        /// The model file.
        file: PathBuf,
    },
    /// Run a scenario and summarise its outputs and events.
    ///
    /// Example: stow run models/drop_test.stow --set height=80mm --out results/
    Run {
        #[command(flatten)]
        args: run::RunArgs,
        /// Write timeseries.csv, events.csv and summary.json into this folder.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Also write reversals.csv into the --out folder: every output's peaks and valleys
        /// on the continuous solution (between samples too, and both sides of every event),
        /// the history fatigue counts, for other fatigue tools.
        #[arg(long, requires = "out")]
        reversals: bool,
        /// Also write timeseries.rsp into the --out folder: the samples as an MTS RPC III
        /// file, one float32 channel per output, named and in units as the outputs are.
        #[arg(long, requires = "out")]
        rpc3: bool,
        /// Print the summary as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Run a scenario and evaluate its fatigue blocks: damage, life, life with the safety
    /// factor, and each case's change against the first.
    ///
    /// Example: stow fatigue models/stowage_box.stow --json
    Fatigue {
        #[command(flatten)]
        args: run::RunArgs,
        /// Print the results as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Identify parameters so an output reproduces a reference time history (an FE result
    /// or a drop test): Nelder–Mead on one compiled scenario.
    ///
    /// Example: stow fit models/drop_test.stow --reference ref.csv --column contact --vary bag.ratio=0.05..0.95,bag.k,bag.c,bag.k_contact,bag.c_contact
    Fit {
        #[command(flatten)]
        args: fit::FitArgs,
    },
    /// Run a scenario over a grid or a Monte Carlo sample of its parameters, in parallel:
    /// one CSV row per variant, and the probability that the damage reaches 1.
    ///
    /// Example: stow sweep models/stowage_box.stow --sample 'bag.ratio=normal(0.4, 0.04)' --samples 200 --seed 7 --out sweep.csv
    Sweep {
        #[command(flatten)]
        args: sweep::SweepArgs,
    },
    /// Join the CSV files of a sweep split with `--shard` into the file an unsharded run
    /// writes.
    ///
    /// Example: stow merge shard1.csv shard2.csv -o sweep.csv
    Merge {
        #[command(flatten)]
        args: sweep::MergeArgs,
    },
    /// Count the cycles of one column of a CSV file (ASTM E1049-85 rainflow).
    ///
    /// Example: stow rainflow results/timeseries.csv --column "contact [N]" --bins 20
    Rainflow {
        #[command(flatten)]
        args: fatigue::RainflowArgs,
    },
    /// Show a material's constants, and the life at a strain or SWT amplitude.
    ///
    /// Example: stow material 'steel_uml(uts = 300 MPa)' --strain-amplitude 0.002
    Material {
        /// The material, as in a fatigue block.
        material: String,
        /// The life at this strain amplitude (no mean-stress correction).
        #[arg(long, value_name = "EPS_A")]
        strain_amplitude: Option<f64>,
        /// The life at this Smith–Watson–Topper parameter σmax·εa, as a stress: `2.5 MPa`.
        #[arg(long, value_name = "STRESS")]
        swt: Option<String>,
        /// Print as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Draw a figure as SVG or PNG (by the output file's extension): a run's time
    /// histories, a material's curves, a CSV column's rainflow cycles, or fatigue damage.
    ///
    /// Example: stow plot run models/drop_test.stow -o contact.svg
    Plot {
        #[command(subcommand)]
        figure: plot::PlotCommand,
    },
    /// Run a scenario and write one self-contained HTML report: the scenario, its inputs,
    /// the loads (figures inline), the fatigue table, solver statistics and the command
    /// that reproduces it.
    ///
    /// Example: stow report models/stowage_box.stow -o report.html
    Report {
        #[command(flatten)]
        args: run::RunArgs,
        /// The HTML file to write.
        #[arg(short, long, value_name = "FILE")]
        output: PathBuf,
    },
    /// Write a synthetic ISO 8608 durability course (a heavy truck's hull motion) as a
    /// canonical motion table, or as an MTS RPC III file when FILE ends in .rsp, .drv or .tim.
    ///
    /// Example: stow course --class E --speed 21mph --length 300m --seed 1 -o models/data/course_e_21mph.csv
    Course {
        /// ISO 8608 road class, A (very good) to H.
        #[arg(long)]
        class: char,
        /// Driving speed, with a unit: `21mph`, `9.4 m/s`, `30 km/h`.
        #[arg(long)]
        speed: String,
        /// Length of the course, with a unit: `300m`, `1 km`.
        #[arg(long)]
        length: String,
        /// Seed of the road's random phases.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output sample rate (default 1 kHz).
        #[arg(long, value_name = "RATE")]
        sample: Option<String>,
        /// The file to write: CSV, or RPC III by its extension.
        #[arg(short, long, value_name = "FILE")]
        output: PathBuf,
    },
    /// Print a shell completion script for bash, zsh, fish, elvish or PowerShell.
    ///
    /// Example: stow completions bash > ~/.local/share/bash-completion/completions/stow
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
}

/// Runs the tool and returns its exit status.
pub fn main() -> ExitCode {
    let parsed = command().try_get_matches().and_then(|m| Cli::from_arg_matches(&m));
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) => {
            let status = if e.use_stderr() { EXIT_USAGE } else { 0 };
            let _ = e.print();
            return ExitCode::from(status);
        }
    };
    interrupt::install();
    let context = Context {
        stdlib: cli.stdlib.clone(),
        short: cli.short,
        quiet: cli.quiet,
        no_warnings: cli.no_warnings,
    };
    let result = match cli.command {
        Command::Check { files, json } => check::check(&context, &files, json),
        Command::Emit { ast, ir, clif, file } => check::emit(&context, &file, ast, ir, clif),
        Command::Run { args, out, reversals, rpc3, json } => {
            run::run(&context, &args, out.as_deref(), run::Extras { reversals, rpc3 }, json)
        }
        Command::Fatigue { args, json } => fatigue::fatigue(&context, &args, json),
        Command::Fit { args } => fit::fit(&context, &args),
        Command::Sweep { args } => sweep::sweep(&context, &args),
        Command::Merge { args } => sweep::merge(&args),
        Command::Rainflow { args } => fatigue::rainflow(&args),
        Command::Material { material, strain_amplitude, swt, json } => {
            fatigue::material(&context, &material, strain_amplitude, swt.as_deref(), json)
        }
        Command::Plot { figure } => plot::plot(&context, &figure),
        Command::Report { args, output } => report::report(&context, &args, &output),
        Command::Completions { shell } => {
            let mut out = Vec::new();
            clap_complete::generate(shell, &mut command(), "stow", &mut out);
            render::print_stdout(&String::from_utf8_lossy(&out))
        }
        Command::Course { class, speed, length, seed, sample, output } => {
            course::course(class, &speed, &length, seed, sample.as_deref(), &output, context.quiet)
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            e.print();
            ExitCode::from(e.status())
        }
    }
}

/// The command line's definition, with the exit statuses under every command's help.
pub fn command() -> clap::Command {
    fn with_exit_statuses(command: clap::Command) -> clap::Command {
        command.after_help(EXIT_STATUS_HELP).mut_subcommands(with_exit_statuses)
    }
    with_exit_statuses(Cli::command())
}

/// Options every command shares.
#[derive(Debug, Clone)]
pub struct Context {
    /// `--stdlib DIR`.
    pub stdlib: Option<PathBuf>,
    /// `--short`.
    pub short: bool,
    /// `--quiet`.
    pub quiet: bool,
    /// `--no-warnings`.
    pub no_warnings: bool,
}
