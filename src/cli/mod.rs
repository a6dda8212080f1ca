//! The command line: argument parsing, file IO, rendering of results and diagnostics.
//!
//! This is the only module that touches files, the terminal or the process's exit status.
//! Exit statuses: 0 success, 1 the model (or a data file) has errors, 2 usage or IO errors.

mod check;
mod fs;
mod render;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Exit status for a model with errors.
pub const EXIT_MODEL_ERROR: u8 = 1;
/// Exit status for a usage or IO error.
pub const EXIT_USAGE: u8 = 2;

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
}

/// Runs the tool and returns its exit status.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let status = if e.use_stderr() { EXIT_USAGE } else { 0 };
            let _ = e.print();
            return ExitCode::from(status);
        }
    };
    let context = Context { stdlib: cli.stdlib.clone(), short: cli.short };
    let status = match cli.command {
        Command::Check { files } => check::check(&context, &files),
        Command::Emit { ast, ir, clif, file } => check::emit(&context, &file, ast, ir, clif),
    };
    ExitCode::from(status)
}

/// Options every command shares.
#[derive(Debug, Clone)]
pub struct Context {
    /// `--stdlib DIR`.
    pub stdlib: Option<PathBuf>,
    /// `--short`.
    pub short: bool,
}
