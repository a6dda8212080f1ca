//! The implicit method (Rodas4, docs/physics.md §10) against the explicit one and against
//! closed forms: the same events, first touchdowns and peaks on stiff impacts and on a
//! stiff particle column, in far fewer steps where the model is stiff; and what `auto` picks.
//! The Jacobian compiled from the model against differences of the right-hand side: the same
//! run.

use stow::codegen::Jit;
use stow::ir::start::initial_state;
use stow::ir::{Backend, Interpreter};
use stow::pipeline::{self, BackendKind, Prepared};
use stow::run::{Driven, Inputs, RunOptions, RunRecord, breakpoints};
use stow::solve::{
    Direction, EventRecord, Grid, HybridSystem, Method, Mode, Observer, Options, Problem, Stats, Workspace,
    integrate,
};

use crate::loads::prepare_text;

fn run(prepared: &Prepared, kind: BackendKind) -> RunRecord {
    let params = prepared.lowered.system.default_params();
    pipeline::run(prepared, kind, &params, &RunOptions::default()).expect("a run").0
}

/// The model of `body` with `method` in its `simulate` block.
fn with_method(body: &str, simulate: &str, method: &str) -> Prepared {
    prepare_text(&format!("{body}\nsimulate {{ {simulate}; method = {method} }}"))
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// Both methods' runs of one model, checked to agree: every event at the same contact and of
/// the same kind, the first touchdown within `time_tolerance`, each output's peak within
/// 0.1 %. Returns (explicit, implicit).
fn both_agree(body: &str, simulate: &str, time_tolerance: f64) -> (RunRecord, RunRecord) {
    let explicit = run(&with_method(body, simulate, "explicit"), BackendKind::Jit);
    let implicit = run(&with_method(body, simulate, "implicit"), BackendKind::Jit);
    assert_eq!(explicit.method, Method::Explicit);
    assert_eq!(implicit.method, Method::Implicit);
    assert_eq!(implicit.method_reason, "`method = implicit`");
    assert_eq!(explicit.stats.jacobians, 0);
    assert!(implicit.stats.jacobians >= implicit.stats.steps);
    let kinds = |r: &RunRecord| r.events.iter().map(|e| (e.guard, e.kind)).collect::<Vec<_>>();
    assert_eq!(kinds(&explicit), kinds(&implicit), "the events differ");
    let (first_e, first_i) = (explicit.first_touchdown(), implicit.first_touchdown());
    assert!(
        (first_e.expect("a touchdown") - first_i.expect("a touchdown")).abs() < time_tolerance,
        "first touchdown {first_e:?} against {first_i:?}"
    );
    for (column, name) in explicit.names.iter().enumerate() {
        let (e, i) = (explicit.summary(column), implicit.summary(column));
        assert!(relative(i.max, e.max) < 1e-3, "{name}: peak {} against {}", i.max, e.max);
    }
    (explicit, implicit)
}

/// A 1 kg ball on a 1e9 N/m contact under 1 g, dropped 10 mm.
const BALL: &str = "model ball(total = 1 kg) {
    particle body { mass = total }
    contact floor: body on shelf { stiffness = 1e9 N/m }
}
vehicle ground { motion = stationary(g = 9.81 m/s^2) }
mount tray on ground { at = (0, 0, 0) m; normal = (0, 0, 1) }
cargo b = ball() in tray { start = drop(10 mm) }
output force = b.floor.force";

#[test]
fn a_stiff_impact_has_the_same_events_and_peak_by_both_methods_and_the_closed_form_peak() {
    let (_, implicit) = both_agree(BALL, "until = 0.08 s; rtol = 1e-8", 1e-9);
    // Energy: m g (h + d) = k d² / 2 at the deepest point, so the peak force k d is
    // m g + sqrt((m g)² + 2 k m g h), and the touchdown is at sqrt(2 h / g).
    let (m, g, k, h): (f64, f64, f64, f64) = (1.0, 9.81, 1e9, 0.01);
    let exact = m * g + ((m * g).powi(2) + 2.0 * k * m * g * h).sqrt();
    let peak = implicit.summary(0).max;
    assert!(relative(peak, exact) < 1e-4, "peak {peak} against {exact}");
    let first = implicit.first_touchdown().expect("a touchdown");
    assert!((first - (2.0 * h / g).sqrt()).abs() < 1e-9, "{first}");
}

/// A column of `n` particles dropped 50 mm onto a stationary tray.
fn column(n: usize) -> String {
    format!(
        "use cargo.particle_column
vehicle ground {{ motion = stationary }}
mount tray on ground {{ at = (0, 0, 0) m; normal = (0, 0, 1) }}
cargo column = particle_column(n = {n}) in tray {{ start = drop(50 mm) }}
output force = column.force
output top = column.p[{}].q",
        n - 1
    )
}

#[test]
fn a_stiff_column_has_the_same_events_and_peaks_by_both_methods_in_far_fewer_implicit_steps() {
    let (explicit, implicit) = both_agree(&column(40), "until = 0.5 s; rtol = 1e-7", 1e-9);
    // The column's damping, c (n − 1) on masses of total / n, holds the explicit step far
    // below what its motion needs; the implicit step is not held (measured: 662 implicit
    // steps against 2,918 explicit, the drop's free fall and impacts being the same for both).
    assert!(
        implicit.stats.steps * 2 < explicit.stats.steps,
        "{} implicit steps against {} explicit",
        implicit.stats.steps,
        explicit.stats.steps
    );
}

#[test]
fn auto_takes_the_implicit_method_for_a_stiff_column_and_the_explicit_one_otherwise() {
    // A column whose explicit run would take more than 10⁵ steps (ρ ≈ 6e5 rad/s, 1 s).
    let stiff = run(&prepare_text(&format!("{}\nsimulate {{ until = 1 s }}", column(200))), BackendKind::Jit);
    assert_eq!(stiff.method, Method::Implicit, "{}", stiff.method_reason);
    assert!(stiff.method_reason.starts_with("auto: stiff, the fastest motion"), "{}", stiff.method_reason);
    let soft = run(&prepare_text(&format!("{}\nsimulate {{ until = 0.05 s }}", column(2))), BackendKind::Jit);
    assert_eq!(soft.method, Method::Explicit, "{}", soft.method_reason);
    assert!(soft.method_reason.starts_with("auto: not stiff"), "{}", soft.method_reason);
    // Stiff, but short: the explicit run is cheap, and stays as every earlier version ran it.
    let short =
        run(&prepare_text(&format!("{}\nsimulate {{ until = 0.05 s }}", column(200))), BackendKind::Jit);
    assert_eq!(short.method, Method::Explicit, "{}", short.method_reason);
    assert!(short.method_reason.starts_with("auto: stiff but short"), "{}", short.method_reason);
}

#[test]
fn the_interpreter_and_the_jit_give_the_same_implicit_run() {
    let prepared = with_method(&column(8), "until = 0.2 s", "implicit");
    let (jit, interp) = (run(&prepared, BackendKind::Jit), run(&prepared, BackendKind::Interpreter));
    assert_eq!(jit.series, interp.series);
    assert_eq!(jit.stats, interp.stats);
}

/// A driven system with its Jacobian hidden: the implicit method takes differences instead.
struct Differenced<S>(S);

impl<S: HybridSystem> HybridSystem for Differenced<S> {
    fn n_states(&self) -> usize {
        self.0.n_states()
    }
    fn n_guards(&self) -> usize {
        self.0.n_guards()
    }
    fn rhs(&mut self, t: f64, y: &[f64], mode: &Mode, dydt: &mut [f64]) {
        self.0.rhs(t, y, mode, dydt)
    }
    fn guards(&mut self, t: f64, y: &[f64], mode: &Mode, g: &mut [f64]) {
        self.0.guards(t, y, mode, g)
    }
    fn guard_direction(&self, guard_index: usize, mode: &Mode) -> Option<Direction> {
        self.0.guard_direction(guard_index, mode)
    }
    fn guard_rates(&mut self, t: f64, y: &[f64], mode: &Mode, out: &mut [f64]) -> bool {
        self.0.guard_rates(t, y, mode, out)
    }
    fn reset(&mut self, guard_index: usize, t: f64, y: &mut [f64], mode: &Mode) -> Mode {
        self.0.reset(guard_index, t, y, mode)
    }
}

/// What a run through the solver saw: every event (guard, direction, time) and every
/// sample (time, state, mode).
#[derive(Default)]
struct Seen {
    events: Vec<(usize, Direction, f64)>,
    samples: Vec<(f64, Vec<f64>, Mode)>,
}

impl Observer for Seen {
    fn sample(&mut self, t: f64, y: &[f64], mode: &Mode) {
        self.samples.push((t, y.to_vec(), mode.clone()));
    }
    fn event(&mut self, e: &EventRecord<'_>) {
        self.events.push((e.guard_index, e.direction, e.time));
    }
}

/// Rodas4 on the prepared scenario through `solve::integrate`, with the compiled Jacobian or
/// (`differences`) with it hidden; the run's statistics and what it saw.
fn rodas4(prepared: &Prepared, differences: bool) -> (Stats, Seen) {
    let system = &prepared.lowered.system;
    let motions = &prepared.motions;
    let params = system.default_params();
    let u0 = Inputs::new(motions).at(0.0).to_vec();
    let (y0, mode0) = initial_state(system, &params, &u0).expect("a start");
    let s = &system.simulate;
    let mut options = Options::with_tolerances(s.rtol, s.atol);
    options.max_step = s.max_step;
    options.method = Method::Implicit;
    let t_end = match s.until {
        stow::spec::Until::Time(t) => t,
        _ => panic!("these runs end at a time"),
    };
    let count = (t_end / s.sample_dt).floor() as usize + 1;
    let breakpoints = breakpoints(motions);
    let problem = Problem {
        t_start: 0.0,
        t_end,
        y_start: &y0,
        mode_start: mode0,
        breakpoints: &breakpoints,
        grid: Grid::Uniform { start: 0.0, step: s.sample_dt, count },
    };
    let jit = Jit::compile(system).expect("compiles");
    let driven = Driven::new(system, jit, motions, &params);
    let mut seen = Seen::default();
    let mut workspace = Workspace::new();
    let stats = if differences {
        integrate(&mut Differenced(driven), &problem, &options, &mut workspace, &mut seen)
    } else {
        let mut driven = driven;
        integrate(&mut driven, &problem, &options, &mut workspace, &mut seen)
    }
    .expect("a run");
    (stats, seen)
}

#[test]
fn the_compiled_jacobian_gives_the_run_of_the_differenced_one() {
    for (what, body, simulate) in [
        // Sampled finely enough to see the ball's contact of 0.1 ms.
        ("ball", BALL.to_string(), "until = 0.08 s; rtol = 1e-8; sample = 1 MHz"),
        ("column", column(12), "until = 0.3 s; rtol = 1e-8; sample = 100 kHz"),
    ] {
        let prepared = with_method(&body, simulate, "implicit");
        let system = &prepared.lowered.system;
        let (own_stats, own) = rodas4(&prepared, false);
        let (fd_stats, fd) = rodas4(&prepared, true);
        // The same events, at the same times.
        assert_eq!(own.events.len(), fd.events.len(), "{what}: {:?} against {:?}", own.events, fd.events);
        assert!(!own.events.is_empty(), "{what}");
        for (a, b) in own.events.iter().zip(&fd.events) {
            assert_eq!((a.0, a.1), (b.0, b.1), "{what}: the events differ");
            assert!((a.2 - b.2).abs() < 1e-9, "{what}: event at {} against {}", a.2, b.2);
        }
        // Each output's peak, from the samples, within 1e-6.
        let params = system.default_params();
        let mut interp = Interpreter::new(system);
        let n_out = system.outputs.len();
        let peaks = |seen: &Seen, interp: &mut Interpreter| {
            let mut inputs = Inputs::new(&prepared.motions);
            let mut peak = vec![0.0f64; n_out];
            let mut out = vec![0.0; n_out];
            for (t, y, mode) in &seen.samples {
                interp.outputs(*t, y, inputs.at(*t), &params, mode, &mut out);
                for (p, o) in peak.iter_mut().zip(&out) {
                    *p = p.max(o.abs());
                }
            }
            peak
        };
        let (own_peaks, fd_peaks) = (peaks(&own, &mut interp), peaks(&fd, &mut interp));
        for (k, (a, b)) in own_peaks.iter().zip(&fd_peaks).enumerate() {
            assert!(*b > 0.0 && relative(*a, *b) < 1e-6, "{what}, output {k}: peak {a} against {b}");
        }
        // Without the differences a step costs its stages only.
        assert!(own_stats.jacobians > 0 && fd_stats.jacobians > 0, "{what}");
        assert!(
            own_stats.rhs_evaluations < fd_stats.rhs_evaluations,
            "{what}: {} right-hand sides against {}",
            own_stats.rhs_evaluations,
            fd_stats.rhs_evaluations
        );
    }
}
