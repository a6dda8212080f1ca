//! `stow plot run|material|rainflow|fatigue`: figures as SVG or PNG, the format chosen by
//! the output file's extension, written atomically.
//!
//! This file turns runs, materials, CSV columns and fatigue results into the figure values
//! of `crate::plot` (which draws them without IO), and writes the bytes; `top_view.rs`
//! builds the top view of 3-D cargo that `plot run` draws beside the time histories. The report reuses
//! the builders here, so a figure in a report is the figure `stow plot` writes.

use std::path::PathBuf;

use super::atomic::{OutputPath, write_file};
use super::fatigue::{MethodChoice, ResidueChoice, rainflow_options, run_fatigue};
use super::run::{RunArgs, execute, prepare};
use super::top_view::{record_paths, top_view};
use super::{Context, Error};
use crate::fatigue::{self, Material};
use crate::ir::System;
use crate::plot::{
    Beside, DamageBlock, DamageCase, DamageFigure, EventMark, EventMarkKind, Figure, Format, MaterialFigure,
    RainflowFigure, Series, TimeHistoryFigure, render,
};
use crate::run::fatigue::BlockResult;
use crate::run::{EventKind, RunRecord};

/// The figures `stow plot` draws.
#[derive(Debug, clap::Subcommand)]
pub enum PlotCommand {
    /// Output time histories of a scenario, overlaid per unit, events marked; with 3-D cargo,
    /// beside them the top view of each box: the particles' paths inside the walls.
    ///
    /// Example: stow plot run models/drop_test.stow --to 0.6s -o contact.svg
    Run {
        #[command(flatten)]
        args: RunArgs,
        /// The outputs to draw, comma-separated (default: every output the scenario names;
        /// fatigue stresses such as `bolt_hole.particle.stress` may be named too).
        #[arg(long, value_delimiter = ',', value_name = "NAME,...")]
        outputs: Vec<String>,
        /// Start the time axis here: `--from 0.09s`.
        #[arg(long, value_name = "TIME", allow_hyphen_values = true)]
        from: Option<String>,
        /// End the time axis here: `--to 0.3s`.
        #[arg(long, value_name = "TIME", allow_hyphen_values = true)]
        to: Option<String>,
        #[command(flatten)]
        figure: FigureArgs,
    },
    /// A material's cyclic stress–strain, strain–life and Smith–Watson–Topper curves.
    ///
    /// Example: stow plot material 'steel_uml(uts = 300 MPa)' -o steel.png
    Material {
        /// The material, as in a fatigue block.
        material: String,
        #[command(flatten)]
        figure: FigureArgs,
    },
    /// The range histogram and range–mean matrix of one column of a CSV file.
    ///
    /// Example: stow plot rainflow results/timeseries.csv --column "contact [N]" -o cycles.svg
    Rainflow {
        /// A CSV file with a header row.
        file: PathBuf,
        /// The column to count.
        #[arg(long)]
        column: String,
        /// Bins of the histogram and of each matrix axis, 1 to 200.
        #[arg(long, default_value_t = 12)]
        bins: usize,
        /// The counting method.
        #[arg(long, value_enum, default_value_t = MethodChoice::ThreePoint)]
        method: MethodChoice,
        /// What to do with the residue.
        #[arg(long, value_enum, default_value_t = ResidueChoice::Half)]
        residue: ResidueChoice,
        /// Drop excursions smaller than this (in the column's units).
        #[arg(long, default_value_t = 0.0)]
        hysteresis: f64,
        #[command(flatten)]
        figure: FigureArgs,
    },
    /// Damage and life per fatigue case and location of a scenario.
    ///
    /// Example: stow plot fatigue models/stowage_box.stow -o damage.svg
    Fatigue {
        #[command(flatten)]
        args: RunArgs,
        #[command(flatten)]
        figure: FigureArgs,
    },
}

/// Options every figure takes.
#[derive(Debug, Clone, clap::Args)]
pub struct FigureArgs {
    /// The file to write: `.svg` or `.png`.
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// The figure's title (default: what it shows).
    #[arg(long)]
    pub title: Option<String>,
    /// The size in pixels: `--size 1600x900`.
    #[arg(long, value_name = "WIDTHxHEIGHT")]
    pub size: Option<String>,
}

/// `stow plot ...`.
pub fn plot(cx: &Context, command: &PlotCommand) -> Result<(), Error> {
    match command {
        PlotCommand::Run { args, outputs, from, to, figure } => plot_run(cx, args, outputs, from, to, figure),
        PlotCommand::Material { material, figure } => plot_material(cx, material, figure),
        PlotCommand::Rainflow { file, column, bins, method, residue, hysteresis, figure } => {
            let options = rainflow_options(*method, *residue, *hysteresis);
            plot_rainflow(cx, file, column, *bins, &options, figure)
        }
        PlotCommand::Fatigue { args, figure } => plot_fatigue(cx, args, figure),
    }
}

/// The most bins of `stow plot rainflow`'s histogram and of each axis of its matrix.
pub const MAX_PLOT_BINS: usize = 200;

/// Where and how a figure is written: checked before any work.
pub struct FigureTarget {
    format: Format,
    size: Option<(u32, u32)>,
    output: OutputPath,
}

/// Checks the output's format, size and path (see [`OutputPath::check`]; `inputs` are the
/// files the command reads) before any work.
fn target(figure: &FigureArgs, inputs: &[PathBuf]) -> Result<FigureTarget, Error> {
    let name = figure.output.to_string_lossy();
    let format = Format::from_file_name(&name).ok_or_else(|| Error::FigureExtension(name.to_string()))?;
    let size = figure.size.as_deref().map(parse_size).transpose().map_err(Error::Usage)?;
    let output = OutputPath::check(&figure.output, inputs).map_err(Error::Usage)?;
    Ok(FigureTarget { format, size, output })
}

/// Parses `1600x900`.
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let parsed = text
        .split_once(['x', 'X', '×'])
        .and_then(|(w, h)| Some((w.trim().parse::<u32>().ok()?, h.trim().parse::<u32>().ok()?)));
    parsed.ok_or_else(|| format!("`--size {text}` must be WIDTHxHEIGHT in pixels, e.g. `1600x900`"))
}

/// Renders and writes a figure.
fn write_figure<F: Figure>(cx: &Context, figure: &F, target: &FigureTarget) -> Result<(), Error> {
    let bytes = render(figure, target.format, target.size).map_err(|e| Error::Data(e.to_string()))?;
    write_file(&target.output, &bytes).map_err(Error::write_failed)?;
    if !cx.quiet {
        note!("wrote {}", target.output.given.display());
    }
    Ok(())
}

/// An output's unit as an axis shows it, and the factor from SI: stresses in MPa.
pub fn display_unit(unit: &str) -> (String, f64) {
    match unit {
        "Pa" => ("MPa".into(), 1e-6),
        other => (other.to_string(), 1.0),
    }
}

/// The events of a run as figure marks.
pub fn event_marks(record: &RunRecord) -> Vec<EventMark> {
    record
        .events
        .iter()
        .map(|e| EventMark {
            time: e.time,
            kind: match e.kind {
                EventKind::Touchdown => EventMarkKind::Impact,
                EventKind::LiftOff => EventMarkKind::LiftOff,
            },
        })
        .collect()
}

/// The time-history figure of the recorded outputs `names` of a run.
pub fn time_history(
    record: &RunRecord,
    names: &[String],
    title: String,
    window: Option<(f64, f64)>,
) -> TimeHistoryFigure {
    let series = names
        .iter()
        .filter_map(|n| record.names.iter().position(|m| m == n))
        .map(|i| {
            let (unit, factor) = display_unit(&record.units[i]);
            Series {
                name: record.names[i].clone(),
                unit,
                times: record.times.clone(),
                values: record.series[i].iter().map(|v| v * factor).collect(),
            }
        })
        .collect();
    TimeHistoryFigure { title, series, events: event_marks(record), window }
}

/// Resolves `--outputs` against the system: `Ok((names, any hidden))`.
fn chosen_outputs(system: &System, asked: &[String]) -> Result<(Vec<String>, bool), Error> {
    if asked.is_empty() {
        let names: Vec<String> = system.visible_outputs().map(|(_, o)| o.name.clone()).collect();
        if names.is_empty() {
            return Err(Error::NoVisibleOutput(system.name.clone()));
        }
        return Ok((names, false));
    }
    let mut hidden = false;
    for name in asked {
        match system.outputs.iter().find(|o| &o.name == name) {
            Some(o) => hidden |= !o.visible,
            None => {
                let outputs = system.outputs.iter().map(|o| o.name.clone()).collect();
                return Err(Error::NoSuchOutput { name: name.clone(), outputs });
            }
        }
    }
    Ok((asked.to_vec(), hidden))
}

fn parse_time(flag: &'static str, text: &Option<String>) -> Result<Option<f64>, Error> {
    let Some(text) = text else { return Ok(None) };
    match crate::sema::constant(text, crate::units::Dim::TIME) {
        Ok(t) => Ok(Some(t)),
        Err(reason) => Err(Error::FlagValue { flag, text: text.clone(), reason }),
    }
}

fn plot_run(
    cx: &Context,
    args: &RunArgs,
    outputs: &[String],
    from: &Option<String>,
    to: &Option<String>,
    figure_args: &FigureArgs,
) -> Result<(), Error> {
    target(figure_args, std::slice::from_ref(&args.file))?;
    let (from, to) = match (parse_time("--from", from), parse_time("--to", to)) {
        (Ok(f), Ok(t)) => (f, t),
        (Err(e), Ok(_)) | (Ok(_), Err(e)) => return Err(e),
        // Both are reported.
        (Err(from), Err(to)) => {
            from.print();
            return Err(to);
        }
    };
    let mut prepared = prepare(cx, args)?;
    let target = target(figure_args, &prepared.inputs)?;
    let (names, hidden) = chosen_outputs(&prepared.inner.lowered.system, outputs)?;
    // After the outputs are chosen, so that `--outputs` names what it always named.
    let paths = record_paths(&mut prepared.inner.lowered.system);
    let system = &prepared.inner.lowered.system;
    let params = system.default_params();
    let record = execute(cx, &prepared, args, &params, hidden || !paths.is_empty(), true)?;
    let window = match (from, to) {
        (None, None) => None,
        (f, t) => Some((f.unwrap_or(0.0), t.unwrap_or(record.t_end))),
    };
    let title = figure_args.title.clone().unwrap_or_else(|| format!("{}: {}", system.name, names.join(", ")));
    let history = time_history(&record, &names, title, window);
    match top_view(system, &record, &paths, &params, window) {
        // A scenario with 3-D cargo: the histories and the top view side by side.
        Some(top) => write_figure(cx, &Beside { left: history, right: top }, &target),
        None => write_figure(cx, &history, &target),
    }
}

/// The material figure of a material written as in a fatigue block (its diagnostics are
/// printed).
fn material_figure(cx: &Context, text: &str, title: Option<String>) -> Result<MaterialFigure, Error> {
    let mut loader = super::fs::FsLoader::new(cx.stdlib.clone());
    let material: Material = crate::sema::material_constants(text, &mut loader).map_err(|rendered| {
        // The material's diagnostics, rendered by the checker.
        {
            use std::io::Write as _;
            let _ = write!(std::io::stderr(), "{rendered}");
        }
        Error::Model
    })?;
    material
        .validate()
        .map_err(|e| Error::MaterialCurve { material: text.to_string(), reason: e.to_string() })?;
    Ok(MaterialFigure { title: title.unwrap_or_else(|| format!("Material {text}")), material })
}

fn plot_material(cx: &Context, text: &str, figure_args: &FigureArgs) -> Result<(), Error> {
    let target = target(figure_args, &[])?;
    let figure = material_figure(cx, text, figure_args.title.clone())?;
    write_figure(cx, &figure, &target)
}

fn plot_rainflow(
    cx: &Context,
    file: &std::path::Path,
    column: &str,
    bins: usize,
    options: &fatigue::RainflowOptions,
    figure_args: &FigureArgs,
) -> Result<(), Error> {
    let target = target(figure_args, &[file.to_path_buf()])?;
    if bins == 0 || bins > MAX_PLOT_BINS {
        return Err(Error::PlotBins(bins));
    }
    super::check::readable(file)?;
    let values = super::data::read_column(file, column)?;
    let cycles = fatigue::rainflow(&values, options).map_err(|e| Error::ColumnCycles {
        file: file.to_path_buf(),
        column: column.to_string(),
        reason: e.to_string(),
    })?;
    let title = figure_args.title.clone().unwrap_or_else(|| {
        let name = file.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned());
        format!("Rainflow cycles of {column} ({name})")
    });
    let figure = RainflowFigure { title, quantity: column.to_string(), cycles, bins };
    write_figure(cx, &figure, &target)
}

/// The damage figure of evaluated fatigue blocks.
pub fn damage_figure(results: &[BlockResult], title: String) -> DamageFigure {
    let blocks = results
        .iter()
        .map(|b| DamageBlock {
            name: b.name.clone(),
            material: b.material.clone(),
            locations: b.locations.clone(),
            critical: b.critical.clone(),
            cases: b
                .cases
                .iter()
                .map(|c| DamageCase {
                    name: c.name.clone(),
                    damage_by_location: c.by_location.clone(),
                    life: c.life,
                    life_safety: c.life_safety,
                    change_pct: c.change_pct,
                })
                .collect(),
        })
        .collect();
    DamageFigure { title, blocks }
}

fn plot_fatigue(cx: &Context, args: &RunArgs, figure_args: &FigureArgs) -> Result<(), Error> {
    target(figure_args, std::slice::from_ref(&args.file))?;
    let (prepared, results) = run_fatigue(cx, args)?;
    // Checked again with every file the run read (its tables): none may be replaced.
    let target = target(figure_args, &prepared.inputs)?;
    let lowered = &prepared.inner.lowered;
    let title = figure_args
        .title
        .clone()
        .unwrap_or_else(|| format!("{}: fatigue damage and life", lowered.system.name));
    write_figure(cx, &damage_figure(&results, title), &target)
}
