//! The top view of a run's 3-D cargos (`crate::plot::TopViewFigure`), for `stow plot run`
//! and `stow report`: which states the run must record for it, and the figure from the
//! record.
//!
//! A run records outputs only, so before their run both commands extend the system with the
//! hidden outputs of each 3-D particle's `x` and `y` ([`crate::ir::paths`]) and record hidden
//! outputs; `stow run` never does, so what it writes is unchanged, and a system without 3-D
//! cargo is not touched at all. The paths are the recorded samples; a wall strike is a
//! touchdown of one of the particle's wall guards, placed on the path by interpolating it
//! linearly at the event's time.

use crate::ir::System;
use crate::ir::paths::{CargoPaths, add_path_outputs};
use crate::plot::{CargoView, ParticlePath, TopViewFigure};
use crate::run::{EventKind, RunRecord};

/// Extends `system` with the outputs a top view needs (see [`add_path_outputs`]); empty when
/// it has no 3-D cargo, and then the system is unchanged.
pub fn record_paths(system: &mut System) -> Vec<CargoPaths> {
    add_path_outputs(system)
}

/// The top view of `record`, a run of `system` (extended by [`record_paths`], which gave
/// `paths`) with parameters `params`; only the samples and strikes inside `window` when one
/// is given. `None` when there is no 3-D cargo or the run kept no samples of its paths.
pub fn top_view(
    system: &System,
    record: &RunRecord,
    paths: &[CargoPaths],
    params: &[f64],
    window: Option<(f64, f64)>,
) -> Option<TopViewFigure> {
    let inside = |t: f64| window.is_none_or(|(from, to)| (from..=to).contains(&t));
    let column = |output: usize| record.columns.iter().position(|&c| c == output);
    let mut cargos = Vec::new();
    for cargo_paths in paths {
        let cargo = &system.cargos[cargo_paths.cargo];
        let walls = cargo
            .interior
            .as_ref()
            .and_then(|b| b.walls)
            .map(|w| w.map(|e| system.pool.eval_params(e, params).unwrap_or(f64::NAN)));
        let mut views = Vec::new();
        for particle in &cargo_paths.particles {
            let (Some(cx), Some(cy)) = (column(particle.outputs[0]), column(particle.outputs[1])) else {
                return None;
            };
            let (xs, ys) = (&record.series[cx], &record.series[cy]);
            let points: Vec<(f64, f64)> = record
                .times
                .iter()
                .zip(xs.iter().zip(ys))
                .filter(|(t, _)| inside(**t))
                .map(|(_, (&x, &y))| (x, y))
                .collect();
            let strikes = record
                .events
                .iter()
                .filter(|e| {
                    e.kind == EventKind::Touchdown && particle.walls.contains(&e.guard) && inside(e.time)
                })
                .filter_map(|e| {
                    Some((interpolate(&record.times, xs, e.time)?, interpolate(&record.times, ys, e.time)?))
                })
                .collect();
            views.push(ParticlePath { name: particle.particle.clone(), points, strikes });
        }
        if views.iter().all(|v| v.points.is_empty()) {
            return None;
        }
        let mount = system.mounts.get(cargo.mount).map_or(String::new(), |m| format!(" in {}", m.name));
        cargos.push(CargoView { caption: format!("cargo {}{mount}", cargo.name), walls, paths: views });
    }
    if cargos.is_empty() {
        return None;
    }
    Some(TopViewFigure { title: format!("{}: top view", system.name), cargos })
}

/// The value of the samples `values` at `times` at time `t`, linearly between the samples
/// around it; `None` outside them.
fn interpolate(times: &[f64], values: &[f64], t: f64) -> Option<f64> {
    let i = times.partition_point(|&s| s < t);
    match (i.checked_sub(1), times.get(i)) {
        (_, Some(&s)) if s == t => values.get(i).copied(),
        (Some(j), Some(&s)) => {
            let share = (t - times[j]) / (s - times[j]);
            Some(values[j] + share * (values[i] - values[j]))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::EventRecord;

    const CRATE: &str = "
vehicle hull { motion = stationary }
mount box on hull {
    at     = (0, 0, 0) m
    normal = (0, 0.2588190451, 0.9659258263)
}
param half_width = 0.3 m
model crate(mass = 25 kg) {
    particle body { mass = mass }
    contact floor: body on shelf { stiffness = 2 MN/m }
    contact sides: body on walls { stiffness = 5 MN/m }
}
cargo c = crate() in box {
    space = 3d
    start = drop(5 mm)
    walls = { x = -half_width .. half_width, y = -0.2 m .. 0.25 m }
}
output z = c.body.q
simulate { until = 0.1 s }
";

    /// The crate's system extended for its top view, and a record of it made by hand: the
    /// particle on a circle of 0.1 m about (0.05, 0), sampled every 0.1 s for 1 s, and a
    /// touchdown of its `y_hi` wall at 0.25 s and of the floor at 0.3 s.
    fn synthetic_run() -> (System, Vec<CargoPaths>, RunRecord) {
        let mut system = crate::pipeline::compile_text(CRATE).unwrap_or_else(|e| panic!("{e}")).system;
        let paths = record_paths(&mut system);
        // Every output but the first (`z`): a record's columns are not the system's outputs.
        let columns: Vec<usize> = (1..system.outputs.len()).collect();
        let mut record = RunRecord::new(&system, &columns, 11).expect("memory");
        record.times = (0..=10).map(|i| f64::from(i) * 0.1).collect();
        let angle = |t: f64| std::f64::consts::TAU * t;
        let [ox, oy] = paths[0].particles[0].outputs.map(|o| o - 1);
        record.series = vec![Vec::new(); columns.len()];
        record.series[ox] = record.times.iter().map(|&t| 0.05 + 0.1 * angle(t).cos()).collect();
        record.series[oy] = record.times.iter().map(|&t| 0.1 * angle(t).sin()).collect();
        let guard = |name: &str| system.guards.iter().position(|g| g.name == name).expect("a guard");
        let event = |guard, time| EventRecord {
            time,
            guard,
            kind: EventKind::Touchdown,
            velocity_before: 0.0,
            velocity_after: 0.0,
            impulse: 0.0,
        };
        record.events = vec![event(guard("c.sides.y_hi"), 0.25), event(guard("c.floor"), 0.3)];
        (system, paths, record)
    }

    #[test]
    fn the_outline_is_the_walls_and_the_path_the_recorded_x_and_y() {
        let (system, paths, record) = synthetic_run();
        let params = system.default_params();
        let figure = top_view(&system, &record, &paths, &params, None).expect("a top view");
        assert_eq!(figure.title, "scenario: top view");
        let [view] = figure.cargos.as_slice() else { panic!("one cargo: {figure:?}") };
        assert_eq!(view.caption, "cargo c in box");
        assert_eq!(view.walls, Some([-0.3, 0.3, -0.2, 0.25]), "the walls at the run's parameters");
        let [path] = view.paths.as_slice() else { panic!("one particle") };
        assert_eq!(path.name, "body");
        assert_eq!(path.points.len(), 11);
        for (k, &(x, y)) in path.points.iter().enumerate() {
            let t = std::f64::consts::TAU * (k as f64 * 0.1);
            assert_eq!((x, y), (0.05 + 0.1 * t.cos(), 0.1 * t.sin()), "sample {k}");
        }
        // The wall's touchdown, halfway between the samples at 0.2 s and 0.3 s; the floor's
        // is no wall strike.
        let (a, b) = (path.points[2], path.points[3]);
        let [strike] = path.strikes.as_slice() else { panic!("one strike: {:?}", path.strikes) };
        let middle = (0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1));
        assert!((strike.0 - middle.0).abs() < 1e-15 && (strike.1 - middle.1).abs() < 1e-15, "{strike:?}");

        // Other walls at other parameters.
        let mut params = params;
        let half = system.params.iter().position(|p| p.name == "half_width").expect("a parameter");
        params[half] = 0.5;
        let figure = top_view(&system, &record, &paths, &params, None).expect("a top view");
        assert_eq!(figure.cargos[0].walls, Some([-0.5, 0.5, -0.2, 0.25]));
    }

    #[test]
    fn a_window_keeps_the_samples_and_strikes_inside_it() {
        let (system, paths, record) = synthetic_run();
        let params = system.default_params();
        let figure = top_view(&system, &record, &paths, &params, Some((0.3, 0.65))).expect("a top view");
        let path = &figure.cargos[0].paths[0];
        assert_eq!(path.points.len(), 4, "0.3, 0.4, 0.5 and 0.6 s: {:?}", path.points);
        assert!(path.strikes.is_empty());
    }

    #[test]
    fn without_3d_cargo_or_samples_there_is_no_top_view() {
        let (system, paths, mut record) = synthetic_run();
        let params = system.default_params();
        assert!(top_view(&system, &record, &[], &params, None).is_none());
        record.times.clear();
        record.series.iter_mut().for_each(Vec::clear);
        assert!(top_view(&system, &record, &paths, &params, None).is_none());
    }

    /// A run of `CRATE` with 1 s to slide down the slope, on the interpreter: `extended`
    /// with the top view's outputs or not.
    fn run_crate(extended: bool) -> (System, Vec<CargoPaths>, RunRecord) {
        use crate::pipeline::{BackendKind, Preparation, prepare, run};
        let path = std::path::Path::new("crate.stow");
        let text = format!("{CRATE}output y = c.body.y\n").replace("until = 0.1 s", "until = 0.2 s");
        let mut loader = crate::sema::MemoryLoader::new().with(path, text.as_str());
        let mut sources = crate::diag::SourceMap::new();
        let (Preparation::Ready(mut prepared), _) = prepare(path, &mut loader, &mut sources, &[]) else {
            panic!("the crate prepares")
        };
        let paths = if extended { record_paths(&mut prepared.lowered.system) } else { Vec::new() };
        let params = prepared.lowered.system.default_params();
        let options = crate::run::RunOptions::default();
        let (record, _) = run(&prepared, BackendKind::Interpreter, &params, &options).expect("runs");
        (prepared.lowered.system, paths, record)
    }

    #[test]
    fn the_extended_run_takes_the_same_steps_and_records_the_states() {
        let (_, _, plain) = run_crate(false);
        let (system, paths, extended) = run_crate(true);
        assert_eq!(extended.stats.steps, plain.stats.steps);
        assert_eq!(extended.stats.rhs_evaluations, plain.stats.rhs_evaluations);
        assert_eq!(extended.times, plain.times);
        assert_eq!(extended.events.len(), plain.events.len());
        for (a, b) in extended.events.iter().zip(&plain.events) {
            assert_eq!((a.time, a.guard, a.velocity_before), (b.time, b.guard, b.velocity_before));
        }
        // The outputs the author named, to the bit; then the two new columns.
        assert_eq!(&extended.names[..plain.names.len()], plain.names.as_slice());
        assert_eq!(&extended.series[..plain.series.len()], plain.series.as_slice());
        assert_eq!(extended.names.len(), plain.names.len() + 2);
        // The hidden `c.body.y` is the author's `y`, sample by sample.
        let column = |name: &str| extended.names.iter().position(|n| n == name).expect(name);
        assert_eq!(extended.series[column("c.body.y")], extended.series[column("y")]);
        let figure =
            top_view(&system, &extended, &paths, &system.default_params(), None).expect("a top view");
        let ys: Vec<f64> = figure.cargos[0].paths[0].points.iter().map(|p| p.1).collect();
        assert_eq!(ys, extended.series[column("y")]);
    }

    #[test]
    fn interpolation_is_linear_between_samples_and_none_outside() {
        let times = [0.0, 1.0, 3.0];
        let values = [0.0, 10.0, 30.0];
        assert_eq!(interpolate(&times, &values, 2.0), Some(20.0));
        assert_eq!(interpolate(&times, &values, 1.0), Some(10.0));
        assert_eq!(interpolate(&times, &values, 0.0), Some(0.0));
        assert_eq!(interpolate(&times, &values, 3.5), None);
        assert_eq!(interpolate(&times, &values, -1.0), None);
    }
}
