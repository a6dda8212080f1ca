//! The one error type of the command line: every way a command can fail, its message (one
//! `Display` holds every message `cli` words itself) and its exit status.
//!
//! The layers below `cli` return typed errors; a command turns them into an [`Error`], adding
//! the flag it came from where that helps, and returns it. The dispatcher
//! ([`super::main`]) prints it once, as `error: MESSAGE` on stderr with control characters
//! escaped, and exits with [`Error::status`]. Diagnostics are not `Error`s: they are printed
//! where they arise (`render.rs`), and [`Error::Model`] or [`Error::CommandLine`] stands for
//! "already printed".

use std::fmt;
use std::path::PathBuf;

use super::data::ColumnError;
use super::interrupt::{EXIT_INTERRUPTED, interrupted};
use super::{EXIT_MODEL_ERROR, EXIT_USAGE};

/// Why a command failed.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// The model or a data file has errors, already printed as diagnostics (exit 1, nothing
    /// more is printed).
    Model,
    /// Errors of the command line alone, already printed (a diagnostic about `--set`, or one
    /// of several files that cannot be read): exit 2, nothing more is printed.
    CommandLine,
    /// A usage or IO error worded by a layer below (an option's parser, an output path's
    /// check): exit 2.
    Usage(String),
    /// A data file, a run or a figure failed, worded by a layer below: exit 1.
    Data(String),
    /// A result file could not be written (exit 2).
    Write(String),
    /// Ctrl-C (or SIGTERM, SIGHUP) while results were written: they were not (exit 130).
    Interrupted,
    /// A file that does not exist.
    Missing(PathBuf),
    /// A path that is not a file (a folder).
    NotAFile(PathBuf),
    /// A file cannot be read.
    CannotRead { path: PathBuf, reason: String },
    /// `stow emit` without a stage.
    NoStage,
    /// A library where a scenario is needed; `what` says what there is not (`there is
    /// nothing to run`).
    Library { file: PathBuf, what: &'static str },
    /// `stow fatigue` of a scenario without a fatigue block.
    NoFatigueBlock(PathBuf),
    /// `stow course --class` not A to H.
    RoadClass(char),
    /// `stow rainflow --bins` out of range.
    RainflowBins(usize),
    /// `stow plot rainflow --bins` out of range.
    PlotBins(usize),
    /// A flag's value that does not parse: `--until 2`, `--from x`.
    FlagValue { flag: &'static str, text: String, reason: String },
    /// `--until` at or before 0 s.
    UntilNotPositive { text: String, seconds: f64 },
    /// `--swt` that is not a stress.
    SwtNotAStress(String),
    /// `--swt` below 0 (or NaN), in Pa.
    SwtNegative(f64),
    /// `--strain-amplitude` outside [0, 1).
    StrainAmplitude(f64),
    /// A material whose constants are not physical, so that its strain-life curve cannot be
    /// built (exit 1).
    MaterialCurve { material: String, reason: String },
    /// A CSV column whose cycles cannot be counted (exit 1).
    ColumnCycles { file: PathBuf, column: String, reason: String },
    /// A reference time history that is wrong: `usage` when it is the command line that is
    /// (the column asked for is not there), else its data (exit 1).
    Reference { file: PathBuf, reason: String, usage: bool },
    /// A parameter both `--vary` and `--fix`.
    FittedAndHeld(String),
    /// `stow fit` without an output of the reference column's name.
    NoOutputForColumn { output: String, column: String, outputs: Vec<String> },
    /// A reference column whose unit does not convert to the output's.
    ColumnUnit { column: String, unit: String, output_unit: String, reason: String },
    /// `stow plot run` of a scenario without visible outputs, and no `--outputs`.
    NoVisibleOutput(String),
    /// `--outputs` naming no output.
    NoSuchOutput { name: String, outputs: Vec<String> },
    /// `stow fit --max-evaluations 0`.
    NoEvaluations,
    /// The JIT cannot compile the scenario on this machine (exit 1); `command` is `fit` or
    /// `sweep`.
    JitUnavailable { reason: String, command: &'static str },
    /// A figure's file name without `.svg` or `.png`.
    FigureExtension(String),
    /// A report's file name without `.html`.
    ReportExtension(PathBuf),
    /// `stow sweep` with both `--vary` and `--sample`.
    GridAndSample,
    /// `--sample` without `--samples`.
    SampleWithoutCount,
    /// `--samples` without `--sample`.
    CountWithoutSample,
    /// `--seed` for a grid.
    SeedWithoutSample,
    /// A parameter both `--set` and varied.
    SetAndVaried(String),
    /// `--jobs` out of range.
    Jobs(usize),
    /// A sweep run with more variants than one run holds.
    TooManyVariants { in_this_run: usize, variants: usize, shards: usize },
}

impl Error {
    /// The exit status: 1 for a model or data file with errors, 2 for a usage or IO error,
    /// 130 for an interrupt.
    pub fn status(&self) -> u8 {
        match self {
            Error::Model
            | Error::Data(_)
            | Error::MaterialCurve { .. }
            | Error::ColumnCycles { .. }
            | Error::JitUnavailable { .. } => EXIT_MODEL_ERROR,
            Error::Reference { usage: false, .. } => EXIT_MODEL_ERROR,
            Error::Interrupted => EXIT_INTERRUPTED,
            _ => EXIT_USAGE,
        }
    }

    /// A result file's write failure: [`Error::Interrupted`] if it failed because of Ctrl-C,
    /// else [`Error::Write`].
    pub fn write_failed(message: String) -> Error {
        if interrupted() { Error::Interrupted } else { Error::Write(message) }
    }

    /// Prints the error on stderr (nothing when it was already printed), control characters
    /// escaped.
    pub fn print(&self) {
        let prefix = match self {
            Error::Model | Error::CommandLine => return,
            Error::Interrupted => "interrupted",
            _ => "error",
        };
        note!("{prefix}: {}", super::render::escape_control(&self.to_string()));
    }
}

impl From<ColumnError> for Error {
    fn from(e: ColumnError) -> Error {
        match e {
            ColumnError::Usage(m) => Error::Usage(m),
            ColumnError::Data(m) => Error::Data(m),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Model | Error::CommandLine => Ok(()),
            Error::Usage(m) | Error::Data(m) | Error::Write(m) => f.write_str(m),
            Error::Interrupted => f.write_str("the previous results are as they were"),
            Error::Missing(path) => write!(f, "`{}` does not exist", path.display()),
            Error::NotAFile(path) => write!(f, "`{}` is not a file", path.display()),
            Error::CannotRead { path, reason } => write!(f, "cannot read `{}`: {reason}", path.display()),
            Error::NoStage => f.write_str("say which stage to emit: --ast, --ir or --clif"),
            Error::Library { file, what } => {
                write!(f, "`{}` is a library (models and materials only): {what}", file.display())
            }
            Error::NoFatigueBlock(file) => write!(f, "`{}` has no `fatigue` block", file.display()),
            Error::RoadClass(class) => {
                write!(f, "`--class {class}` is not an ISO 8608 road class (A to H)")
            }
            Error::RainflowBins(bins) => {
                write!(f, "`--bins {bins}`: the histogram takes 1 to {} bins", super::fatigue::MAX_BINS)
            }
            Error::PlotBins(bins) => write!(
                f,
                "`--bins {bins}`: the figure takes 1 to {} bins (the range–mean matrix has their square)",
                super::plot::MAX_PLOT_BINS
            ),
            Error::FlagValue { flag, text, reason } => write!(f, "`{flag} {text}`: {reason}"),
            Error::UntilNotPositive { text, seconds } => {
                write!(f, "`--until {text}` must be after 0 s, not {seconds} s")
            }
            Error::SwtNotAStress(reason) => {
                write!(f, "`--swt`: {reason} (give σmax·εa as a stress, e.g. `2.5 MPa`)")
            }
            Error::SwtNegative(pa) => write!(
                f,
                "`--swt`: the Smith–Watson–Topper parameter σmax·εa must be at least 0, not {} Pa",
                crate::diag::number(*pa)
            ),
            Error::StrainAmplitude(ea) => write!(
                f,
                "`--strain-amplitude {}`: a strain amplitude is a fraction from 0 to below 1 (0.002 is 0.2 %, or 2000 µε)",
                crate::diag::number(*ea)
            ),
            Error::MaterialCurve { material, reason } => write!(f, "`{material}`: {reason}"),
            Error::ColumnCycles { file, column, reason } => {
                write!(f, "`{}`, column `{column}`: {reason}", file.display())
            }
            Error::Reference { file, reason, .. } => write!(f, "`{}`: {reason}", file.display()),
            Error::FittedAndHeld(name) => write!(f, "`{name}` is both fitted (`--vary`) and held (`--fix`)"),
            Error::NoOutputForColumn { output, column, outputs } => write!(
                f,
                "the scenario has no output `{output}` to compare with the column `{column}`; its outputs are: {} (choose one with `--output`)",
                outputs.join(", ")
            ),
            Error::ColumnUnit { column, unit, output_unit, reason } => write!(
                f,
                "the column `{column}` is in `{unit}`, which does not convert to the output's `{output_unit}`: {reason}"
            ),
            Error::NoVisibleOutput(system) => {
                write!(f, "`{system}` has no `output`: name one with `--outputs`")
            }
            Error::NoSuchOutput { name, outputs } => {
                write!(f, "there is no output `{name}`; the outputs are {}", outputs.join(", "))
            }
            Error::NoEvaluations => f.write_str("`--max-evaluations` must be at least 1"),
            Error::JitUnavailable { reason, command } => write!(
                f,
                "the JIT cannot compile this scenario here: {reason}; {command} it with `--backend interp`"
            ),
            Error::FigureExtension(name) => {
                write!(f, "`{name}`: the figure's file name must end in `.svg` or `.png`")
            }
            Error::ReportExtension(file) => {
                write!(f, "`{}`: the report's file name must end in `.html`", file.display())
            }
            Error::GridAndSample => {
                f.write_str("a sweep is a grid (`--vary`) or a Monte Carlo sample (`--sample`), not both")
            }
            Error::SampleWithoutCount => {
                f.write_str("`--sample` needs `--samples N`, the number of variants")
            }
            Error::CountWithoutSample => {
                f.write_str("`--samples` counts Monte Carlo variants: give the distributions with `--sample`")
            }
            Error::SeedWithoutSample => f.write_str(
                "`--seed` seeds a Monte Carlo sample (`--sample`); a grid (`--vary`) draws nothing",
            ),
            Error::SetAndVaried(name) => write!(f, "`{name}` is both set (`--set`) and varied: drop one"),
            Error::Jobs(n) => write!(
                f,
                "`--jobs {n}`: the number of worker threads must be 1 to {}",
                super::sweep::MAX_JOBS
            ),
            Error::TooManyVariants { in_this_run, variants, shards } => write!(
                f,
                "this run would have {in_this_run} of the study's {variants} variants; one `stow sweep` runs at most {}: split it with `--shard I/{shards}` (or more shards) and join the files with `stow merge`",
                super::sweep::MAX_VARIANTS_PER_RUN
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuses_and_messages() {
        assert_eq!(Error::Model.status(), 1);
        assert_eq!(Error::Model.to_string(), "");
        assert_eq!(Error::CommandLine.status(), 2);
        assert_eq!(Error::NoStage.status(), 2);
        assert_eq!(Error::Data("x".into()).status(), 1);
        assert_eq!(Error::Interrupted.status(), 130);
        let reference = |usage| Error::Reference { file: "r.csv".into(), reason: "bad".into(), usage };
        assert_eq!((reference(true).status(), reference(false).status()), (2, 1));
        assert_eq!(reference(false).to_string(), "`r.csv`: bad");
        assert_eq!(
            Error::from(ColumnError::Data("a.csv: line 3".into())),
            Error::Data("a.csv: line 3".into())
        );
        assert_eq!(Error::RainflowBins(0).to_string(), "`--bins 0`: the histogram takes 1 to 10000 bins");
    }
}
