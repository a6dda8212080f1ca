//! Runs a 3-D cargo scenario written into a temporary folder (beside its motion table)
//! through the library's pipeline on both backends, and measures it against the reference:
//! events (kinds and planes exactly, times, velocities), positions at every sample, and the
//! peaks of forces, each as a worst difference the tests bound.
//!
//! The scenario texts use issue 18's language as written in its brief: `space = 3d`,
//! `walls = { x = .. , y = .. }`, `lid`, `on walls`, `on lid`, `friction = coulomb(...)`,
//! `lateral = ...`, and the outputs `c.body.x/y/q`, `c.floor.friction`, `c.sides.force`,
//! `c.sides.y_hi.force`, `c.top.force`.

use std::path::Path;

use stow::diag::SourceMap;
use stow::pipeline::{self, BackendKind, Preparation};
use stow::run::{RunOptions, RunRecord};

use super::reference::{Kind, Output, Reference, Solution};
use crate::support::FolderLoader;

/// One backend's run with the names of the system's guards (`c.sides.y_hi`).
pub struct Run {
    pub backend: BackendKind,
    pub record: RunRecord,
    pub guards: Vec<String>,
}

/// Writes `files` (name, text) into `folder` and runs `scenario.stow` (one of them) on both
/// backends, keeping the samples.
pub fn run_both(folder: &Path, files: &[(&str, String)]) -> Vec<Run> {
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
    let guards: Vec<String> = prepared.lowered.system.guards.iter().map(|g| g.name.clone()).collect();
    let params = prepared.lowered.system.default_params();
    let options = RunOptions { keep_series: true, ..RunOptions::default() };
    [BackendKind::Jit, BackendKind::Interpreter]
        .into_iter()
        .map(|backend| {
            let (record, _) = pipeline::run(&prepared, backend, &params, &options)
                .unwrap_or_else(|d| panic!("{backend:?}: {}", d.problem.message()));
            Run { backend, record, guards: guards.clone() }
        })
        .collect()
}

/// What an output of the scenario is compared as.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Measure {
    /// Every sample of a position, in absolute terms, m.
    Samples,
    /// Every sample of a velocity, in absolute terms, m/s.
    Velocity,
    /// The largest value, relative to it (a force's peak).
    Peak,
}

/// The outputs a case compares: stow's name, the reference's output, how.
pub type Compared = Vec<(&'static str, Output, Measure)>;

/// A motion table's rows: `(t, [f, ω, α])` in hull axes.
pub type HullRows = Vec<(f64, [f64; 9])>;

/// The worst differences of a run from the reference.
#[derive(Debug, Default, Clone, Copy)]
pub struct Agreement {
    /// Event times, s.
    pub event_time: f64,
    /// The particle's normal velocity component before and after an event, in size, m/s.
    pub velocity: f64,
    /// Samples of the `Samples` outputs (positions), m.
    pub samples: f64,
    /// Samples of the `Velocity` outputs, m/s.
    pub velocities: f64,
    /// Peaks of the `Peak` outputs, relative.
    pub peaks: f64,
}

impl Agreement {
    /// Measures `run` against the reference `solution` of `reference` for the cargo named
    /// `cargo`: the events first (the same kinds on the same planes, in order: asserted), then
    /// each `(stow output, reference output, measure)`. The reference must have been sampled
    /// at the run's sample times.
    pub fn of(
        run: &Run,
        cargo: &str,
        reference: &Reference,
        solution: &Solution,
        outputs: &[(&str, Output, Measure)],
    ) -> Agreement {
        let record = &run.record;
        let got: Vec<String> =
            record.events.iter().map(|e| format!("{}.{}", run.guards[e.guard], e.kind.name())).collect();
        let want: Vec<String> = solution
            .events
            .iter()
            .map(|e| {
                let kind = if e.kind == Kind::Touchdown { "touchdown" } else { "lift_off" };
                format!("{cargo}.{}.{kind}", reference.cargo.contacts[e.contact].name)
            })
            .collect();
        assert_eq!(got, want, "{:?}: the events differ", run.backend);
        let mut agreement = Agreement::default();
        for (event, truth) in record.events.iter().zip(&solution.events) {
            agreement.event_time = agreement.event_time.max((event.time - truth.time).abs());
            // The sign of an event's velocity is the record's convention (the particle's
            // component, or the gap's rate): the sizes are compared.
            let dv = (event.velocity_before.abs() - truth.velocity.0.abs())
                .abs()
                .max((event.velocity_after.abs() - truth.velocity.1.abs()).abs());
            agreement.velocity = agreement.velocity.max(dv);
        }
        assert_eq!(record.times.len(), solution.samples.len(), "the reference is sampled at the run's times");
        for (t, (s, _)) in record.times.iter().zip(&solution.samples) {
            assert!((t - s).abs() < 1e-12, "a sample at {t} s against the reference's at {s} s");
        }
        for (name, output, measure) in outputs {
            let column =
                record.names.iter().position(|n| n == name).unwrap_or_else(|| panic!("no output {name}"));
            match measure {
                Measure::Samples | Measure::Velocity => {
                    let truth = reference.series(solution, output);
                    let worst = record.series[column]
                        .iter()
                        .zip(&truth)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max);
                    eprintln!("  {:?} {name}: worst sample difference {worst:e}", run.backend);
                    if *measure == Measure::Samples {
                        agreement.samples = agreement.samples.max(worst);
                    } else {
                        agreement.velocities = agreement.velocities.max(worst);
                    }
                }
                Measure::Peak => {
                    let k = reference.outputs.iter().position(|o| o == output).expect("a reference output");
                    let (peak, truth) = (record.summaries[column].finish().max, solution.extremes[k].max.1);
                    assert!(truth > 0.0, "{name}: no peak in the reference");
                    agreement.peaks = agreement.peaks.max((peak - truth).abs() / truth);
                }
            }
        }
        agreement
    }

    /// Asserts issue 18's bounds for this suite, far tighter than the acceptance's: event
    /// times within 1e-8 s, event velocities within 1e-6 m/s, positions within 1e-6 m, force
    /// peaks within 1e-5 of themselves. Velocities at samples within 1e-5 m/s: a sample inside
    /// an impact inherits the event's timing times the impact's deceleration (1e-8 s at up to
    /// 1000 m/s²; measured: the crate's wall impacts, 7e-9 s late in stow, give 1.5e-6 m/s).
    pub fn assert_close(&self, what: &str) {
        assert!(
            self.event_time < 1e-8
                && self.velocity < 1e-6
                && self.samples < 1e-6
                && self.velocities < 1e-5
                && self.peaks < 1e-5,
            "{what}: {self:?}"
        );
    }
}

/// The integration block of every scenario here: 1 kHz samples, rtol 1e-10, atol 1e-12.
pub fn simulate(until: f64) -> String {
    format!(
        "simulate {{\n    until  = {until} s\n    sample = 1 kHz\n    rtol   = 1e-10\n    atol   = 1e-12\n}}\n"
    )
}

/// Issue 18's crate: 25 kg on a 2 MN/m floor with friction `mu` (presliding 1 mm, bristle
/// damping `tau_ms`), walls of 5 MN/m and a lid, on a stationary hull (g = 9.81 m/s²) whose
/// mount is tilted by `theta` towards hull +y.
pub fn crate_scenario(theta: f64, mu: f64, tau_ms: f64, start: &str, until: f64) -> String {
    let (s, c) = theta.sin_cos();
    format!(
        "model crate(mass = 25 kg, mu = 0.2) {{
    particle body {{ mass = mass }}
    contact floor: body on shelf {{
        stiffness = 2 MN/m
        damping   = 800 N*s/m
        friction  = coulomb(mu = mu, presliding = 1 mm, damping = {tau_ms} ms)
    }}
    contact sides: body on walls {{ stiffness = 5 MN/m; damping = 800 N*s/m }}
    contact top: body on lid {{ stiffness = 5 MN/m }}
    output force = floor.force
}}
vehicle hull {{ motion = stationary(g = 9.81 m/s^2) }}
mount box on hull {{
    at     = (0, 0, 0) m
    normal = (0, {s:e}, {c:e})
}}
cargo c = crate(mu = {mu}) in box {{
    space = 3d
    start = {start}
    at    = (0, 0) m
    walls = {{ x = -0.3 m .. 0.3 m, y = -0.2 m .. 0.2 m }}
    lid   = 0.25 m
}}
output x        = c.body.x
output y        = c.body.y
output z        = c.body.q
output vy       = c.body.vy
output floor    = c.floor.force
output friction = c.floor.friction
output wall     = c.sides.force
output wall_y   = c.sides.y_hi.force
output lid      = c.top.force
{}",
        simulate(until)
    )
}

/// A 2 kg puck, frictionless, on a 1 MN/m floor inside walls of 1 MN/m, placed at `at` in a
/// box yawing at `omega` (the motion table `motion.csv`, mount at the hull's centre).
pub fn puck_scenario(at: (f64, f64), until: f64) -> String {
    format!(
        "model puck() {{
    particle body {{ mass = 2 kg }}
    contact floor: body on shelf {{ stiffness = 1 MN/m; damping = 200 N*s/m }}
    contact sides: body on walls {{ stiffness = 1 MN/m; damping = 100 N*s/m }}
}}
vehicle hull {{ motion = table(\"motion.csv\", spike_threshold = off) }}
mount box on hull {{
    at     = (0, 0, 0) m
    normal = (0, 0, 1)
}}
cargo c = puck() in box {{
    space = 3d
    start = settled
    at    = ({:e}, {:e}) m
    walls = {{ x = -0.15 m .. 0.15 m, y = -0.1 m .. 0.1 m }}
}}
output x    = c.body.x
output y    = c.body.y
output z    = c.body.q
output wall = c.sides.force
{}",
        at.0,
        at.1,
        simulate(until)
    )
}

/// MODEL.md §6's sand bag in 3-D (lateral spring and damper = axial), its lower particle on
/// a floor with friction `mu` and inside walls, its upper one under a lid; on the mount of
/// §6 (2 m rear, 1.25 m right, 1.25 m up), driven by `motion.csv`.
pub fn sand_bag_scenario(mu: f64, walls: ((f64, f64), (f64, f64)), lid: f64, until: f64) -> String {
    let ((x_lo, x_hi), (y_lo, y_hi)) = walls;
    format!(
        "model bag3d() {{
    particle upper {{ mass = 54.6 kg }}
    particle lower {{ mass = 36.4 kg }}
    spring upper -- lower {{ stiffness = 75e3 N/m }}
    damper upper -- lower {{ damping = 350 N*s/m }}
    contact floor: lower on shelf {{
        stiffness  = 531e3 N/m
        damping    = 2000 N*s/m
        shelf_mass = 1.4 kg
        friction   = coulomb(mu = {mu}, presliding = 1 mm, damping = 2 ms)
    }}
    contact sides: lower on walls {{ stiffness = 1 MN/m; damping = 500 N*s/m }}
    contact top: upper on lid {{ stiffness = 1 MN/m; damping = 500 N*s/m }}
}}
vehicle hull {{ motion = table(\"motion.csv\", spike_threshold = off) }}
mount box on hull {{
    at     = (-2.0, -1.25, 1.25) m
    normal = (0, 0, 1)
}}
cargo c = bag3d() in box {{
    space = 3d
    start = drop(5 mm)
    walls = {{ x = {x_lo:e} m .. {x_hi:e} m, y = {y_lo:e} m .. {y_hi:e} m }}
    lid   = {lid:e} m
}}
output x_lower  = c.lower.x
output y_lower  = c.lower.y
output z_lower  = c.lower.q
output x_upper  = c.upper.x
output y_upper  = c.upper.y
output z_upper  = c.upper.q
output floor    = c.floor.force
output friction = c.floor.friction
output wall     = c.sides.force
output wall_x_lo = c.sides.x_lo.force
output wall_x_hi = c.sides.x_hi.force
output wall_y_lo = c.sides.y_lo.force
output wall_y_hi = c.sides.y_hi.force
output lid      = c.top.force
{}",
        simulate(until)
    )
}

/// A canonical motion table (with its `alpha` columns) of `rows` `(t, [f, ω, α])`.
pub fn motion_table(rows: &[(f64, [f64; 9])]) -> String {
    let mut text = String::from("t,fx,fy,fz,wx,wy,wz,alpha_x,alpha_y,alpha_z\n");
    for (t, row) in rows {
        let cells: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
        text.push_str(&format!("{t:e},{}\n", cells.join(",")));
    }
    text
}
