//! The implicit method (Rodas4, docs/physics.md §10) against the explicit one and against
//! closed forms: the same events, first touchdowns and peaks on stiff impacts and on a
//! stiff particle column, in far fewer steps where the model is stiff; and what `auto` picks.

use stow::pipeline::{self, BackendKind, Prepared};
use stow::run::{RunOptions, RunRecord};
use stow::solve::Method;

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
    let stiff =
        run(&prepare_text(&format!("{}\nsimulate {{ until = 0.05 s }}", column(40))), BackendKind::Jit);
    assert_eq!(stiff.method, Method::Implicit, "{}", stiff.method_reason);
    assert!(stiff.method_reason.starts_with("auto: stiff, the fastest motion"), "{}", stiff.method_reason);
    let soft = run(&prepare_text(&format!("{}\nsimulate {{ until = 0.05 s }}", column(2))), BackendKind::Jit);
    assert_eq!(soft.method, Method::Explicit, "{}", soft.method_reason);
    assert!(soft.method_reason.starts_with("auto: not stiff"), "{}", soft.method_reason);
}

#[test]
fn the_interpreter_and_the_jit_give_the_same_implicit_run() {
    let prepared = with_method(&column(8), "until = 0.2 s", "implicit");
    let (jit, interp) = (run(&prepared, BackendKind::Jit), run(&prepared, BackendKind::Interpreter));
    assert_eq!(jit.series, interp.series);
    assert_eq!(jit.stats, interp.stats);
}
