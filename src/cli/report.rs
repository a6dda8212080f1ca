//! `stow report FILE -o report.html`: run a scenario (and its fatigue blocks) and write one
//! self-contained HTML page about it, atomically.
//!
//! This file gathers the values: the scenario as lowered (mounts, cargos, parameters), the
//! g-load at each mount from the loaded motions, the run's outputs and events, the fatigue
//! results, the figures (rendered by the same builders as `stow plot`; with 3-D cargo, the
//! top view of its box, for which the run records the particles' paths as hidden outputs). `crate::report`
//! turns them into HTML.

use std::path::Path;

use super::atomic::{OutputPath, write_file};
use super::fatigue::evaluate_fatigue;
use super::plot::{damage_figure, time_history};
use super::run::{BackendChoice, RunArgs, execute, prepare};
use super::top_view::{record_paths, top_view};
use super::{Context, Error};
use crate::diag::number as fmt_num;
use crate::ir::System;
use crate::ir::paths::CargoPaths;
use crate::ir::system::{CargoStart, MountStructure};
use crate::motion::{Motion, mount};
use crate::plot::{MaterialFigure, render_svg};
use crate::report::{FatigueRow, MountRow, ParamRow, Report, ReportFigure, SignalRow, render_html};
use crate::run::fatigue::BlockResult;
use crate::run::{RunRecord, summarize};
use crate::spec::MotionSpec;
use crate::units::STANDARD_GRAVITY;

/// Half the width of the report's close-up of a long run, s.
const ZOOM_HALF_WIDTH_S: f64 = 2.5;

/// `stow report FILE -o report.html`.
pub fn report(cx: &Context, args: &RunArgs, output: &Path) -> Result<(), Error> {
    if !output.to_string_lossy().to_ascii_lowercase().ends_with(".html") {
        return Err(Error::ReportExtension(output.to_path_buf()));
    }
    let mut prepared = prepare(cx, args)?;
    let target = OutputPath::check(output, &prepared.inputs).map_err(Error::Usage)?;
    let paths = record_paths(&mut prepared.inner.lowered.system);
    let lowered = &prepared.inner.lowered;
    let system = &lowered.system;
    let params = system.default_params();
    let record = execute(cx, &prepared, args, &params, true, true)?;
    let results = evaluate_fatigue(cx, &prepared, &record, &params)?;
    let mut page = Report {
        scenario: system.name.clone(),
        file: args.file.display().to_string(),
        tool: format!("stow {}", env!("CARGO_PKG_VERSION")),
        command: command_line(args, output),
        ..Report::default()
    };
    describe_scenario(&mut page, system);
    page.inputs = mount_gloads(system, &prepared.inner.motions, &record.times);
    page.outputs = record
        .names
        .iter()
        .enumerate()
        .filter(|(i, _)| system.outputs[record.columns[*i]].visible)
        // The continuous solution's numbers, as `stow run` prints them.
        .map(|(i, name)| summary_row(name, &record.units[i], &record.summary(i)))
        .collect();
    page.events = record.event_counts(system);
    page.first_touchdown = record.first_touchdown();
    page.solver = solver_rows(args, system, &record, prepared.inner.compile_s);
    page.fatigue = fatigue_rows(&results);
    add_figures(&mut page, lowered, (&record, &paths), &results, &params).map_err(Error::Data)?;
    let html = render_html(&page);
    write_file(&target, html.as_bytes()).map_err(Error::write_failed)?;
    if !cx.quiet {
        note!("wrote {}", output.display());
    }
    Ok(())
}

/// A word that needs no quoting in a POSIX shell stays as it is; any other is single-quoted.
pub fn shell_word(word: &str) -> String {
    let plain = !word.is_empty()
        && word.chars().all(|c| {
            c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '/' | '=' | ':' | ',' | '+' | '@')
        });
    if plain { word.to_string() } else { format!("'{}'", word.replace('\'', "'\\''")) }
}

/// The command that makes this report again.
fn command_line(args: &RunArgs, output: &Path) -> String {
    let mut words =
        vec!["stow".to_string(), "report".to_string(), shell_word(&args.file.display().to_string())];
    for s in &args.set {
        words.push("--set".into());
        words.push(shell_word(s));
    }
    if let Some(u) = &args.until {
        words.push("--until".into());
        words.push(shell_word(u));
    }
    if args.backend == BackendChoice::Interp {
        words.push("--backend".into());
        words.push("interp".into());
    }
    if args.force {
        words.push("--force".into());
    }
    words.push("-o".into());
    words.push(shell_word(&output.display().to_string()));
    words.join(" ")
}

/// A number of the system at its compiled parameter values.
fn eval(system: &System, e: crate::expr::ExprId) -> f64 {
    system.pool.eval_params(e, &system.default_params()).unwrap_or(f64::NAN)
}

fn describe_scenario(page: &mut Report, system: &System) {
    page.vehicles = system
        .vehicles
        .iter()
        .map(|v| {
            let motion = match &v.motion {
                MotionSpec::Stationary { g } => format!("stationary, g = {} m/s²", fmt_num(*g)),
                MotionSpec::Table(t) => format!("table {}", t.written),
                MotionSpec::Course(c) => format!(
                    "ISO 8608 class {} course, {} m at {} m/s, seed {}",
                    c.class,
                    fmt_num(c.length),
                    fmt_num(c.speed),
                    c.seed
                ),
            };
            (v.name.clone(), motion)
        })
        .collect();
    page.mounts = system
        .mounts
        .iter()
        .map(|m| {
            let at = m.at.map(|e| eval(system, e));
            let normal = mount::normalise(m.normal.map(|e| eval(system, e))).unwrap_or([f64::NAN; 3]);
            let shelf = match &m.structure {
                MountStructure::Rigid => "rigid".to_string(),
                MountStructure::FlexibleShelf([mass, stiffness, damping]) => format!(
                    "flexible: {} kg, {} N/m, {} N·s/m",
                    fmt_num(eval(system, *mass)),
                    fmt_num(eval(system, *stiffness)),
                    fmt_num(eval(system, *damping))
                ),
                MountStructure::Modal { file, e1, damping, frequencies, points, hotspots } => {
                    let e1 = e1.map(|e| fmt_num(eval(system, e)));
                    let damping = match damping {
                        Some(d) => format!("ζ = {} for every mode", fmt_num(eval(system, *d))),
                        None => "ζ from the file".to_string(),
                    };
                    format!(
                        "modal (`{file}`): {} mode{} from {} to {} Hz, {damping}; frame e1 = ({}); points {}; hot spots {}",
                        frequencies.len(),
                        if frequencies.len() == 1 { "" } else { "s" },
                        fmt_num(frequencies.iter().copied().fold(f64::INFINITY, f64::min)),
                        fmt_num(frequencies.iter().copied().fold(0.0, f64::max)),
                        e1.join(", "),
                        points.join(", "),
                        if hotspots.is_empty() { "none".to_string() } else { hotspots.join(", ") }
                    )
                }
            };
            let vehicle = system.vehicles.get(m.vehicle).map_or(String::new(), |v| v.name.clone());
            MountRow { name: m.name.clone(), vehicle, at, normal, shelf }
        })
        .collect();
    page.cargos = system
        .cargos
        .iter()
        .map(|c| {
            let start = match c.start {
                CargoStart::Drop(h) => format!("dropped from {} m", fmt_num(eval(system, h))),
                CargoStart::Settled => "settled (static equilibrium)".to_string(),
                CargoStart::Explicit => "explicit heights and velocities".to_string(),
            };
            let mount = system.mounts.get(c.mount).map_or(String::new(), |m| format!(" in {}", m.name));
            (c.name.clone(), format!("{}{mount}", c.model), start)
        })
        .collect();
    page.parameters = system
        .params
        .iter()
        .map(|p| ParamRow {
            name: p.name.clone(),
            value: p.value,
            unit: if p.dim.is_none() { "-".into() } else { p.dim.si_unit() },
        })
        .collect();
}

/// The row of a hull input sampled at `times` (piecewise linear: its extremes are samples).
fn signal_row(name: &str, unit: &str, times: &[f64], values: &[f64]) -> SignalRow {
    summary_row(name, unit, &summarize(times, values))
}

fn summary_row(name: &str, unit: &str, s: &crate::run::OutputSummary) -> SignalRow {
    SignalRow {
        name: name.to_string(),
        unit: unit.to_string(),
        min: s.min,
        t_min: s.t_min,
        max: s.max,
        t_max: s.t_max,
        mean: s.mean,
        rms: s.rms,
    }
}

/// The g-load `s / g_n` at each mount at the sample times (docs/physics.md §1).
fn mount_gloads(system: &System, motions: &[Motion], times: &[f64]) -> Vec<SignalRow> {
    system
        .mounts
        .iter()
        .filter_map(|m| {
            let motion = motions.get(m.vehicle)?;
            let at = m.at.map(|e| eval(system, e));
            let normal = mount::normalise(m.normal.map(|e| eval(system, e))).ok()?;
            let mut cursor = 0;
            let gload: Vec<f64> = times
                .iter()
                .map(|&t| {
                    let u = motion.at(t, &mut cursor);
                    let f = [u[0], u[1], u[2]];
                    let w = [u[3], u[4], u[5]];
                    let a = [u[6], u[7], u[8]];
                    let at_point = mount::specific_force_at_point(f, w, a, at);
                    mount::normal_specific_force(at_point, normal) / STANDARD_GRAVITY
                })
                .collect();
            Some(signal_row(&format!("{}.gload", m.name), "-", times, &gload))
        })
        .collect()
}

/// The report's name of an integration method.
fn integrator_name(method: crate::solve::Method) -> &'static str {
    match method {
        crate::solve::Method::Explicit => "Dormand–Prince 5(4), events located on the dense output",
        crate::solve::Method::Implicit => {
            "Rodas4 (L-stable Rosenbrock 4(3)), events located on the dense output"
        }
    }
}

/// The report's line on the implicit method's linear algebra: Jacobians, factorisations and
/// how the matrix was stored.
fn jacobians_text(stats: &crate::solve::Stats) -> String {
    match stats.matrix {
        Some(matrix) => {
            format!("{} Jacobians, {} factorisations ({matrix})", stats.jacobians, stats.factorisations)
        }
        None => "none (explicit method)".into(),
    }
}

fn solver_rows(
    args: &RunArgs,
    system: &crate::ir::System,
    record: &RunRecord,
    compile_s: f64,
) -> Vec<(String, String)> {
    let s = &system.simulate;
    let st = &record.stats;
    let backend = match args.backend {
        BackendChoice::Jit => "native code (cranelift JIT)",
        BackendChoice::Interp => "interpreter",
    };
    vec![
        ("integrator".into(), integrator_name(record.method).into()),
        ("method chosen by".into(), record.method_reason.clone()),
        ("backend".into(), backend.into()),
        ("simulated time".into(), format!("{} s", fmt_num(record.t_end))),
        ("output interval".into(), format!("{} s", fmt_num(s.sample_dt))),
        ("relative tolerance".into(), fmt_num(s.rtol)),
        ("absolute tolerance".into(), fmt_num(s.atol)),
        ("steps".into(), format!("{} ({} rejected)", st.steps, st.rejected_steps)),
        ("right-hand sides".into(), st.rhs_evaluations.to_string()),
        ("Jacobians and factorisations".into(), jacobians_text(st)),
        ("guard evaluations".into(), st.guard_evaluations.to_string()),
        ("events".into(), st.events.to_string()),
        ("samples".into(), st.samples.to_string()),
        ("compile time (wall)".into(), format!("{:.2} ms", compile_s * 1e3)),
        ("solve time (wall)".into(), format!("{:.2} ms", record.solve_s * 1e3)),
    ]
}

fn fatigue_rows(results: &[BlockResult]) -> Vec<FatigueRow> {
    results
        .iter()
        .flat_map(|b| {
            b.cases.iter().map(|c| FatigueRow {
                block: b.name.clone(),
                location: b.critical.clone(),
                case: c.name.clone(),
                damage: c.damage,
                life: c.life,
                life_safety: c.life_safety,
                change_pct: c.change_pct,
                cycles: c.cycles,
            })
        })
        .collect()
}

fn svg_figure<F: crate::plot::Figure>(id: &str, caption: String, figure: &F) -> Result<ReportFigure, String> {
    let svg = render_svg(figure, None).map_err(|e| format!("the figure `{id}`: {e}"))?;
    Ok(ReportFigure { id: id.to_string(), caption, svg })
}

fn add_figures(
    page: &mut Report,
    lowered: &crate::ir::Lowered,
    (record, paths): (&RunRecord, &[CargoPaths]),
    results: &[BlockResult],
    params: &[f64],
) -> Result<(), String> {
    let system = &lowered.system;
    let visible: Vec<String> = system.visible_outputs().map(|(_, o)| o.name.clone()).collect();
    if !visible.is_empty() {
        let title = format!("{}: outputs", system.name);
        let figure = time_history(record, &visible, title, None);
        let caption = format!(
            "Time histories of the scenario's outputs ({}), one panel per unit; impacts and lift-offs of the cargo are marked.",
            visible.join(", ")
        );
        page.load_figures.push(svg_figure("figure-outputs", caption, &figure)?);
        // On a long run the whole history is too dense to compare loads by eye: show the
        // seconds around the largest value of the first output as well.
        if record.t_end > 4.0 * ZOOM_HALF_WIDTH_S
            && let Some(first) = record.names.iter().position(|n| *n == visible[0])
        {
            let peak = record.summary(first).t_max;
            let from = (peak - ZOOM_HALF_WIDTH_S).clamp(0.0, record.t_end - 2.0 * ZOOM_HALF_WIDTH_S);
            let window = (from, from + 2.0 * ZOOM_HALF_WIDTH_S);
            let title = format!("{}: outputs around the largest {}", system.name, visible[0]);
            let figure = time_history(record, &visible, title, Some(window));
            let caption = format!(
                "The same outputs from {} s to {} s, around the largest {} (at {} s).",
                fmt_num(window.0),
                fmt_num(window.1),
                visible[0],
                fmt_num(peak)
            );
            page.load_figures.push(svg_figure("figure-outputs-peak", caption, &figure)?);
        }
    }
    if let Some(figure) = top_view(system, record, paths, params, None) {
        let names: Vec<&str> = figure.cargos.iter().map(|c| c.caption.as_str()).collect();
        let caption = format!(
            "The top view ({}): the particles' paths across the floor, the mount frame's e1 (forward) to the right and e2 up on one scale, inside the walls; starts marked, wall strikes crossed.",
            names.join("; ")
        );
        page.load_figures.push(svg_figure("figure-top-view", caption, &figure)?);
    }
    for (b, (block, outputs)) in lowered.fatigue.iter().zip(&lowered.fatigue_outputs).enumerate() {
        let critical =
            results.get(b).and_then(|r| r.locations.iter().position(|l| *l == r.critical)).unwrap_or(0);
        let names: Vec<String> = outputs
            .iter()
            .filter_map(|per_location| per_location.get(critical))
            .map(|&o| system.outputs[o].name.clone())
            .collect();
        let location = results.get(b).map_or(block.name.clone(), |r| r.critical.clone());
        let cases: Vec<&str> = block.cases.iter().map(|c| c.name.as_str()).collect();
        let title = format!("{}: stress at {location} by case", block.name);
        let figure = time_history(record, &names, title, None);
        let caption = format!(
            "The stress at {location} that fatigue block `{}` counts, case by case ({}): the loads compared through the unit stresses.",
            block.name,
            cases.join(" against ")
        );
        page.load_figures.push(svg_figure(&format!("figure-stress-{}", block.name), caption, &figure)?);
    }
    if !results.is_empty() {
        let title = format!("{}: fatigue damage and life", system.name);
        let caption =
            "Damage per duty cycle per case and location, with each case's change against the first; life at the critical location with the safety factor's range.".to_string();
        page.fatigue_figures.push(svg_figure("figure-damage", caption, &damage_figure(results, title))?);
    }
    for block in &lowered.fatigue {
        let Some(def) = &block.material else { continue };
        let Ok(material) = crate::run::fatigue::material(&system.pool, def, params) else { continue };
        let figure = MaterialFigure { title: format!("Material {}", def.written), material };
        let caption = format!(
            "The material of `{}`, {}: cyclic stress–strain, strain–life and Smith–Watson–Topper curves.",
            block.name, def.written
        );
        page.fatigue_figures.push(svg_figure(&format!("figure-material-{}", block.name), caption, &figure)?);
    }
    Ok(())
}
