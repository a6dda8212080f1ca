//! Runs a scenario written into a temporary folder (beside its modal file and motion table)
//! through the library's pipeline on both backends, and measures it against the exact
//! reference: event kinds and count exactly, event times, velocities and impulses, and the
//! extremes of outputs, each as a worst relative difference that the tests bound.

use std::path::Path;

use stow::diag::SourceMap;
use stow::pipeline::{self, BackendKind, Preparation};
use stow::run::{RunOptions, RunRecord};

use super::exact::{Event, Extremes, Kind};
use crate::support::FolderLoader;

/// The sand bag of MODEL.md §6 as a model of the scenario itself, with restitution
/// `restitution` (the stdlib's has a lumped shelf mass, which a structure does not use).
pub fn sand_bag_model(restitution: f64) -> String {
    format!(
        "model bag() {{
    particle upper {{ mass = 54.6 kg }}
    particle lower {{ mass = 36.4 kg }}
    spring upper -- lower {{ stiffness = 75e3 N/m }}
    damper upper -- lower {{ damping = 350 N*s/m }}
    contact floor: lower on shelf {{
        stiffness   = 531e3 N/m
        damping     = 2000 N*s/m
        restitution = {restitution}
        rest_speed  = 1 mm/s
    }}
    output force = floor.force
}}
"
    )
}

/// Writes `files` (name, text) into `folder` and runs `scenario.stow` (one of them) on both
/// backends, keeping the samples.
pub fn run_both(folder: &Path, files: &[(&str, String)]) -> Vec<(BackendKind, RunRecord)> {
    for (name, text) in files {
        std::fs::write(folder.join(name), text).expect("the temporary folder is writable");
    }
    let mut loader = FolderLoader::new(folder);
    let mut sources = SourceMap::new();
    let (preparation, diags) = pipeline::prepare(Path::new("scenario.stow"), &mut loader, &mut sources, &[]);
    let prepared = match preparation {
        Preparation::Ready(prepared) => *prepared,
        _ => panic!("the scenario does not prepare: {diags:?}\n{}", files[0].1),
    };
    let params = prepared.lowered.system.default_params();
    let options = RunOptions { keep_series: true, ..RunOptions::default() };
    [BackendKind::Jit, BackendKind::Interpreter]
        .into_iter()
        .map(|backend| {
            let (record, _) = pipeline::run(&prepared, backend, &params, &options)
                .unwrap_or_else(|d| panic!("{backend:?}: {}", d.problem.message()));
            (backend, record)
        })
        .collect()
}

/// The worst relative differences of a run from the reference.
#[derive(Debug, Default, Clone, Copy)]
pub struct Agreement {
    pub event_time: f64,
    pub velocity: f64,
    pub impulse: f64,
    pub extremes: f64,
}

fn relative(a: f64, b: f64) -> f64 {
    if a == b { 0.0 } else { (a - b).abs() / a.abs().max(b.abs()) }
}

impl Agreement {
    /// The largest of all.
    pub fn worst(&self) -> f64 {
        self.event_time.max(self.velocity).max(self.impulse).max(self.extremes)
    }

    /// Measures `record`'s events against `reference` (same kinds in the same order; the
    /// velocities relative to the largest impact speed, as a velocity that passes through 0
    /// has no relative error of its own).
    pub fn of_events(&mut self, record: &RunRecord, reference: &[Event]) {
        let kinds = |k: Kind| if k == Kind::Touchdown { "touchdown" } else { "lift_off" };
        let got: Vec<&str> = record.events.iter().map(|e| e.kind.name()).collect();
        let want: Vec<&str> = reference.iter().map(|e| kinds(e.kind)).collect();
        assert_eq!(got, want, "the events differ: {:?}\nagainst {reference:?}", record.events);
        let speed = reference.iter().map(|e| e.particle.0.abs()).fold(0.0, f64::max);
        let impulse = reference.iter().map(|e| e.impulse).fold(0.0, f64::max);
        for (event, truth) in record.events.iter().zip(reference) {
            self.event_time = self.event_time.max(relative(event.time, truth.time));
            let dv = (event.velocity_before - truth.particle.0)
                .abs()
                .max((event.velocity_after - truth.particle.1).abs());
            self.velocity = self.velocity.max(dv / speed);
            self.impulse = self.impulse.max((event.impulse - truth.impulse).abs() / impulse);
        }
    }

    /// Measures output `name`'s extremes in `record` against `truth`, relative to the larger
    /// of the two in size (an extreme of 0 is compared on that scale).
    pub fn of_extremes(&mut self, record: &RunRecord, name: &str, truth: &Extremes) {
        let column =
            record.names.iter().position(|n| n == name).unwrap_or_else(|| panic!("no output {name}"));
        let summary = record.summaries[column].finish();
        let scale = truth.max.1.abs().max(truth.min.1.abs());
        let (max, min) = (summary.max, summary.min);
        self.extremes =
            self.extremes.max((max - truth.max.1).abs() / scale).max((min - truth.min.1).abs() / scale);
    }
}

impl Agreement {
    /// Measures run `b` against run `a` of another scenario: the same events (their
    /// velocities relative to the largest impact speed, their impulses to the largest), and the extremes of outputs `names`
    /// (`(name in a, name in b)`) relative to each output's size (an extreme that is 0 but for
    /// rounding, such as a contact force's minimum, is compared on that scale).
    pub fn between(a: &RunRecord, b: &RunRecord, names: &[(&str, &str)]) -> Agreement {
        let mut agreement = Agreement::default();
        let kinds = |r: &RunRecord| r.events.iter().map(|e| e.kind.name()).collect::<Vec<_>>();
        assert_eq!(kinds(a), kinds(b), "the events differ: {:?}\nagainst {:?}", a.events, b.events);
        let speed = a.events.iter().map(|e| e.velocity_before.abs()).fold(0.0, f64::max);
        let impulse = a.events.iter().map(|e| e.impulse).fold(0.0, f64::max);
        for (x, y) in a.events.iter().zip(&b.events) {
            agreement.event_time = agreement.event_time.max(relative(x.time, y.time));
            let dv = (x.velocity_before - y.velocity_before)
                .abs()
                .max((x.velocity_after - y.velocity_after).abs());
            agreement.velocity = agreement.velocity.max(dv / speed);
            agreement.impulse = agreement.impulse.max((x.impulse - y.impulse).abs() / impulse);
        }
        for (name_a, name_b) in names {
            let summary = |r: &RunRecord, name: &str| {
                let column =
                    r.names.iter().position(|n| n == name).unwrap_or_else(|| panic!("no output {name}"));
                r.summaries[column].finish()
            };
            let (x, y) = (summary(a, name_a), summary(b, name_b));
            let scale = x.max.abs().max(x.min.abs()).max(y.max.abs()).max(y.min.abs());
            agreement.extremes =
                agreement.extremes.max((x.max - y.max).abs() / scale).max((x.min - y.min).abs() / scale);
        }
        agreement
    }
}
