//! The loads fatigue counts (docs/physics.md §3, §9), against closed forms: a stiff impact's
//! peak between samples, damage that does not depend on `sample`, a repeated segment counted
//! as repeated, rebounds that end at the rest speed, and the impulse of a touchdown.

use std::path::Path;

use stow::diag::SourceMap;
use stow::pipeline::{self, BackendKind, Preparation, Prepared};
use stow::run::{EventKind, RunOptions, RunRecord};

use crate::support::{FolderLoader, crate_root};

/// Prepares a model given as text (in a folder of its own, beside a link to the shipped
/// data), or panics with its diagnostics.
pub fn prepare_text(text: &str) -> Prepared {
    let folder = tempfile::tempdir().expect("a folder");
    std::fs::write(folder.path().join("m.stow"), text).expect("written");
    std::os::unix::fs::symlink(crate_root().join("models/data"), folder.path().join("data")).expect("linked");
    let mut loader = FolderLoader::new(folder.path());
    let mut sources = SourceMap::new();
    let (preparation, diags) = pipeline::prepare(Path::new("m.stow"), &mut loader, &mut sources, &[]);
    match preparation {
        Preparation::Ready(p) => *p,
        _ => panic!("the model does not prepare: {diags:?}\n{text}"),
    }
}

fn run(prepared: &Prepared, kind: BackendKind) -> RunRecord {
    let params = prepared.lowered.system.default_params();
    pipeline::run(prepared, kind, &params, &RunOptions::default()).expect("a run").0
}

fn damages(prepared: &Prepared, record: &RunRecord) -> Vec<f64> {
    let params = prepared.lowered.system.default_params();
    let results = stow::run::fatigue::evaluate(&prepared.lowered, record, &params).expect("fatigue");
    results.iter().flat_map(|b| b.cases.iter().map(|c| c.damage)).collect()
}

/// A 1 kg ball on a 1e9 N/m contact under 1 g: started by `start`, with the rest of the
/// scenario (outputs, fatigue blocks) and the `simulate` settings given.
fn ball_with(start: &str, rest: &str, simulate: &str) -> String {
    format!(
        "model ball(total = 1 kg) {{
            particle body {{ mass = total }}
            contact floor: body on shelf {{ stiffness = 1e9 N/m }}
        }}
        vehicle ground {{ motion = stationary(g = 9.81 m/s^2) }}
        mount tray on ground {{ at = (0, 0, 0) m; normal = (0, 0, 1) }}
        cargo b = ball() in tray {{ {start} }}
        {rest}
        simulate {{ {simulate} }}"
    )
}

/// The ball dropped 10 mm, its contact force and a fatigue block on it, sampled at `sample`.
fn ball(sample: &str) -> String {
    ball_with(
        "start = drop(10 mm)",
        "output force = b.floor.force
        fatigue floor {
            method = pseudo_damage(m = 3)
            stress = 1 kPa/N * b.floor.force
        }",
        &format!("until = 0.08 s; sample = {sample}; rtol = 1e-8"),
    )
}

#[test]
fn a_stiff_impact_between_samples_is_reported_with_its_true_peak() {
    // Energy: the contact compresses until m g (h + d) = k d² / 2, so the peak force
    // k d is m g + sqrt((m g)² + 2 k m g h).
    let (m, g, k, h): (f64, f64, f64, f64) = (1.0, 9.81, 1e9, 0.01);
    let exact = m * g + ((m * g).powi(2) + 2.0 * k * m * g * h).sqrt();
    // The impact lasts π sqrt(m/k) ≈ 0.1 ms: a 1 kHz grid is unlikely to hit its peak.
    let touchdown = (2.0 * h / g).sqrt();
    let duration = std::f64::consts::PI * (m / k).sqrt();
    let prepared = prepare_text(&ball("1 kHz"));
    for kind in [BackendKind::Jit, BackendKind::Interpreter] {
        let record = run(&prepared, kind);
        let samples_max = record.series[0].iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(samples_max < 0.5 * exact, "the samples see {samples_max} N of {exact} N: pick another case");
        let s = record.summary(0);
        assert!((s.max / exact - 1.0).abs() < 1e-4, "{kind:?}: peak {} N, exact {exact} N", s.max);
        let t_peak = touchdown + duration / 2.0;
        assert!((s.t_max - t_peak).abs() < 1e-3 * duration, "{kind:?}: at {} s, exact {t_peak} s", s.t_max);
        // The history fatigue counts holds the peak: 0, the peak, 0.
        let values: Vec<f64> = record.reversals[0].iter().map(|&(_, v)| v).collect();
        assert!(values.contains(&s.max), "{values:?}");
    }
}

#[test]
fn a_stiff_impacts_damage_does_not_depend_on_the_sample_rate() {
    let coarse = prepare_text(&ball("1 kHz"));
    let fine = prepare_text(&ball("1 MHz"));
    let (a, b) =
        (damages(&coarse, &run(&coarse, BackendKind::Jit)), damages(&fine, &run(&fine, BackendKind::Jit)));
    assert!((a[0] / b[0] - 1.0).abs() < 5e-3, "1 kHz {a:?}, 1 MHz {b:?}");
    // One impact, one cycle from 0 to the peak: Σ ΔS^m with ΔS the peak stress.
    let (m, g, k, h): (f64, f64, f64, f64) = (1.0, 9.81, 1e9, 0.01);
    let peak = 1e3 * (m * g + ((m * g).powi(2) + 2.0 * k * m * g * h).sqrt());
    assert!(a[0] > 0.0 && a[0] <= peak.powi(3) * (1.0 + 1e-4), "{a:?} against {}", peak.powi(3));
}

#[test]
fn the_stowage_boxs_damage_is_the_same_at_any_sample_rate() {
    let text = std::fs::read_to_string(crate_root().join("models/stowage_box.stow")).expect("the box");
    assert!(text.contains("sample = 1 kHz"));
    let at = |rate: &str| {
        let prepared = prepare_text(&text.replace("sample = 1 kHz", &format!("sample = {rate}")));
        damages(&prepared, &run(&prepared, BackendKind::Jit))
    };
    let (slow, reference, fast) = (at("100 Hz"), at("1 kHz"), at("10 kHz"));
    for case in 0..reference.len() {
        for other in [&slow, &fast] {
            assert!(
                (other[case] / reference[case] - 1.0).abs() < 2e-3,
                "case {case}: {} against {}",
                other[case],
                reference[case]
            );
        }
    }
}

#[test]
fn the_maximum_is_never_below_a_sample_and_bounds_a_fine_grid() {
    // The stowage box's contact force: the reported maximum is a point of the solution, at
    // least every sample, and a 100 kHz grid comes within its own resolution of it.
    let text = std::fs::read_to_string(crate_root().join("models/stowage_box.stow")).expect("the box");
    let fine = prepare_text(
        &text.replace("sample = 1 kHz", "sample = 100 kHz").replace("until  = end", "until = 10 s"),
    );
    let record = run(&fine, BackendKind::Jit);
    for (i, series) in record.series.iter().enumerate() {
        let s = record.summary(i);
        let sampled = series.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lowest = series.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(s.max >= sampled && s.min <= lowest, "{}: {} < {sampled}", record.names[i], s.max);
        let scale = sampled.abs().max(lowest.abs()).max(1e-300);
        assert!(
            (s.max - sampled) / scale < 1e-2,
            "{}: {} against the samples' {sampled}",
            record.names[i],
            s.max
        );
    }
}

#[test]
fn the_first_touchdown_passes_the_impulse_of_a_plastic_impact() {
    // The drop test: the sand bag's lower particle (0.4 × 91 kg) lands at sqrt(2 g h) on a
    // shelf of 12.6/9 kg effective mass, and leaves with the common velocity: the impulse is
    // m_p v m_s / (m_p + m_s).
    let prepared =
        prepare_text(&std::fs::read_to_string(crate_root().join("models/drop_test.stow")).unwrap());
    let record = run(&prepared, BackendKind::Jit);
    let first = record.events.iter().find(|e| e.kind == EventKind::Touchdown).expect("a touchdown");
    let (mp, ms, g, h): (f64, f64, f64, f64) = (0.4 * 91.0, 12.6 / 9.0, 9.81, 0.05);
    let v = (2.0 * g * h).sqrt();
    let exact = mp * v * ms / (mp + ms);
    assert!((first.impulse / exact - 1.0).abs() < 1e-6, "{} against {exact}", first.impulse);
    assert!(record.events.iter().filter(|e| e.kind == EventKind::LiftOff).all(|e| e.impulse == 0.0));
    let (_, max, sum) = record.impulses(prepared.lowered.system.guards.len())[0];
    assert_eq!(max, first.impulse, "the first impact is the hardest");
    assert!(sum > max);
}

/// A 1 kg ball bouncing with restitution 0.6 on a rigid shelf of 20 kg effective mass (the
/// contact's damping only acts once the ball rests: every rebound leaves at once).
fn bouncing(rtol: &str, rest_speed: &str) -> String {
    format!(
        "model ball(total = 1 kg) {{
            particle body {{ mass = total }}
            contact floor: body on shelf {{
                stiffness = 1 MN/m; damping = 2 kN*s/m; shelf_mass = 20 kg; restitution = 0.6{rest_speed}
            }}
        }}
        vehicle ground {{ motion = stationary(g = 9.81 m/s^2) }}
        mount tray on ground {{ at = (0, 0, 0) m; normal = (0, 0, 1) }}
        cargo b = ball() in tray {{ start = drop(10 mm) }}
        simulate {{ until = 1 s; sample = 1 kHz; rtol = {rtol} }}"
    )
}

#[test]
fn rebounds_end_at_the_rest_speed_after_the_number_of_impacts_the_closed_form_gives() {
    let (m, ms, e, g, h): (f64, f64, f64, f64, f64) = (1.0, 20.0, 0.6, 9.81, 0.01);
    // Each touchdown leaves v⁺ = (m − e m_s)/(m + m_s) v⁻ (upwards here), a free flight
    // returns it at the same speed; the impact whose rebound would separate slower than
    // the rest speed, e |v⁻| < v_rest, is plastic and ends the sequence.
    let ratio = (e * ms - m) / (m + ms);
    for (rest, written) in [(1e-3, String::new()), (0.02, "; rest_speed = 20 mm/s".to_string())] {
        let mut v = (2.0 * g * h).sqrt();
        let mut t = (2.0 * h / g).sqrt();
        let mut expected = vec![t];
        while e * v >= rest {
            v *= ratio;
            t += 2.0 * v / g;
            expected.push(t);
        }
        for rtol in ["1e-6", "1e-8", "1e-10"] {
            let prepared = prepare_text(&bouncing(rtol, &written));
            let record = run(&prepared, BackendKind::Jit);
            let touchdowns: Vec<f64> =
                record.events.iter().filter(|e| e.kind == EventKind::Touchdown).map(|e| e.time).collect();
            assert_eq!(touchdowns.len(), expected.len(), "rtol {rtol}, rest {rest}: {touchdowns:?}");
            for (a, b) in touchdowns.iter().zip(&expected) {
                assert!((a - b).abs() < 1e-4 * b, "rtol {rtol}: touchdown at {a} s, exact {b} s");
            }
        }
    }
}

#[test]
fn a_rebounding_sand_bag_on_a_flexible_shelf_has_the_same_impacts_at_every_tolerance() {
    // e = 0.5 on a flexible shelf: after each impact the bag and the shelf part for a few
    // microseconds, ever shorter; the rest speed ends the sequence, and the gaps' rates find
    // every parting, however brief, so the count is the model's, not the tolerance's.
    let model = |rtol: &str| {
        format!(
            "use cargo.sand_bag
            vehicle ground {{ motion = stationary(g = 9.81 m/s^2) }}
            mount box on ground {{
                at     = (0, 0, 0) m
                normal = (0, 0, 1)
                shelf  = flexible(mass = 5 kg, stiffness = 2 MN/m, damping = 100 N*s/m)
            }}
            cargo bag = sand_bag(restitution = 0.5) in box {{ start = drop(50 mm) }}
            output contact = bag.force
            simulate {{ until = 1.5 s; sample = 10 kHz; rtol = {rtol} }}"
        )
    };
    let runs: Vec<RunRecord> = ["1e-6", "1e-8", "1e-10"]
        .iter()
        .map(|rtol| run(&prepare_text(&model(rtol)), BackendKind::Jit))
        .collect();
    let touchdowns = |r: &RunRecord| r.events.iter().filter(|e| e.kind == EventKind::Touchdown).count();
    let reference = &runs[2];
    assert!(touchdowns(reference) > 10, "{} touchdowns", touchdowns(reference));
    for r in &runs[..2] {
        assert_eq!(touchdowns(r), touchdowns(reference));
        assert_eq!(r.events.len(), reference.events.len());
        let (a, b) = (r.summary(0).max, reference.summary(0).max);
        assert!((a / b - 1.0).abs() < 1e-5, "peak {a} against {b}");
    }
}

/// The ball dropped or thrown in free flight for 0.1 s, with extra outputs, sampled at
/// `sample` (at 1 Hz, the only sample is the first).
fn flight(start: &str, outputs: &str, sample: &str) -> String {
    ball_with(start, outputs, &format!("until = 0.1 s; sample = {sample}; rtol = 1e-8"))
}

#[test]
fn an_output_that_jumps_inside_a_step_is_taken_on_both_sides_of_the_jump() {
    // Falling from 10 mm, the output is 0 above 5 mm and k q below: its largest value is
    // k · 5 mm = 5 N, just after the jump at t = sqrt(2 · 5 mm / g), whatever the samples.
    let outputs = "output jump = if b.body.q > 5 mm { 0 N } else { 1 kN/m * b.body.q }";
    let t_jump = (2.0 * 0.005 / 9.81_f64).sqrt();
    for sample in ["1 Hz", "100 kHz"] {
        let prepared = prepare_text(&flight("start = drop(10 mm)", outputs, sample));
        for kind in [BackendKind::Jit, BackendKind::Interpreter] {
            let record = run(&prepared, kind);
            let s = record.summary(0);
            assert!((s.max / 5.0 - 1.0).abs() < 1e-6, "{sample}, {kind:?}: max {} N", s.max);
            assert!(
                (s.t_max - t_jump).abs() < 1e-6,
                "{sample}, {kind:?}: at {} s, exact {t_jump} s",
                s.t_max
            );
            // The history fatigue counts rises from 0 to the peak at the jump.
            let values: Vec<f64> = record.reversals[0].iter().map(|&(_, v)| v).collect();
            assert_eq!(values[0], 0.0, "{values:?}");
            assert!((values[1] / 5.0 - 1.0).abs() < 1e-6, "{sample}, {kind:?}: {values:?}");
        }
    }
}

#[test]
fn a_branch_that_flips_and_flips_back_inside_one_step_is_seen() {
    // Thrown up at 0.5 m/s from 10 mm, the ball's apex is 10 mm + v²/2g = 22.742 mm: it is
    // above 22.7 mm for 5.9 ms, inside one step of a flight the integrator takes in a few
    // (a free flight is exact for it). The output is 1 N there and 0 elsewhere.
    let outputs = "output top = if b.body.q > 22.7 mm { 1 N } else { 0 N }";
    let (v0, g, rise): (f64, f64, f64) = (0.5, 9.81, 0.0127);
    let t_first = (v0 - (v0 * v0 - 2.0 * g * rise).sqrt()) / g;
    let prepared =
        prepare_text(&flight("start = { body = 10 mm }; velocity = { body = 0.5 m/s }", outputs, "1 Hz"));
    for kind in [BackendKind::Jit, BackendKind::Interpreter] {
        let record = run(&prepared, kind);
        let s = record.summary(0);
        assert_eq!(s.max, 1.0, "{kind:?}");
        assert!((s.t_max - t_first).abs() < 1e-6, "{kind:?}: at {} s, exact {t_first} s", s.t_max);
        let values: Vec<f64> = record.reversals[0].iter().map(|&(_, v)| v).collect();
        assert_eq!(values, [0.0, 1.0, 0.0], "{kind:?}");
    }
}

/// The problem a run reports for its first output's values that are not finite.
fn non_finite_problem(prepared: &Prepared, record: &RunRecord) -> Option<(String, usize)> {
    let params = prepared.lowered.system.default_params();
    let n = record.non_finite.first()?;
    let (problem, span) = stow::run::explain_non_finite(&prepared.lowered.system, record, &params, n);
    Some((format!("{}: {}", problem.message(), problem.label()), span.start as usize))
}

#[test]
fn a_pole_between_samples_is_reported_at_its_operation() {
    // tan(q / 5 mm) is unbounded where q / 5 mm = π/2, at q = 7.854 mm on the way down from
    // 10 mm: between the samples at 1 Hz, inside a step.
    let text = flight("start = drop(10 mm)", "output steep = 1 N * tan(b.body.q / 5 mm)", "1 Hz");
    let prepared = prepare_text(&text);
    for kind in [BackendKind::Jit, BackendKind::Interpreter] {
        let record = run(&prepared, kind);
        let (message, at) = non_finite_problem(&prepared, &record).expect("the pole is reported");
        assert!(message.contains("between its samples"), "{message}");
        assert!(message.contains("this tangent"), "{message}");
        assert_eq!(&text[at..at + 3], "tan", "{message}");
        let t_pole = (2.0 * (0.01 - 0.005 * std::f64::consts::FRAC_PI_2) / 9.81_f64).sqrt();
        assert!((record.non_finite[0].time - t_pole).abs() < 1e-6, "{kind:?}: {}", record.non_finite[0].time);
    }
}

#[test]
fn a_pole_where_a_gap_closes_at_an_impact_is_reported() {
    // 1 / q is unbounded at the touchdown, where the step ends with q = 0; guarded by
    // `q > 0` it still is (from above). Guarded by `q > 1 mm`, it is not.
    for (output, pole) in [
        ("output near = 1 N*m / b.body.q", true),
        ("output near = if b.body.q > 0 m { 1 N*m / b.body.q } else { 0 N }", true),
        ("output near = if b.body.q > 1 mm { 1 N*m / b.body.q } else { 0 N }", false),
    ] {
        let prepared = prepare_text(&flight("start = drop(10 mm)", output, "1 Hz"));
        let record = run(&prepared, BackendKind::Jit);
        let problem = non_finite_problem(&prepared, &record);
        assert_eq!(problem.is_some(), pole, "{output}: {problem:?}");
        if let Some((message, _)) = problem {
            assert!(message.contains("this division"), "{message}");
            let t_touchdown = (2.0 * 0.01 / 9.81_f64).sqrt();
            assert!((record.non_finite[0].time - t_touchdown).abs() < 1e-6, "{}", record.non_finite[0].time);
        }
    }
}

/// A particle that moves at 1 m/s with no force on it, so that `c.p.q` is the time in
/// metres per second, with extra outputs over `until`, sampled at `sample`.
fn clock(outputs: &str, sample: &str, until: &str) -> String {
    format!(
        "model free() {{ particle p {{ mass = 1 kg }} }}
        vehicle ground {{ motion = stationary(g = 0 m/s^2) }}
        mount tray on ground {{ at = (0, 0, 0) m; normal = (0, 0, 1) }}
        cargo c = free() in tray {{ start = {{ p = 0 m }}; velocity = {{ p = 1 m/s }} }}
        {outputs}
        simulate {{ until = {until}; sample = {sample} }}"
    )
}

#[test]
fn an_output_that_turns_many_times_in_a_step_has_every_extremum() {
    // A free flight takes the integrator a few long steps; w = sin(200 t) (1 + t) turns
    // where 200 cos(200 t) (1 + t) + sin(200 t) = 0, near every (π/2 + kπ)/200.
    let f = |t: f64| (200.0 * t).sin() * (1.0 + t);
    let df = |t: f64| 200.0 * (200.0 * t).cos() * (1.0 + t) + (200.0 * t).sin();
    let d2f = |t: f64| -40000.0 * (200.0 * t).sin() * (1.0 + t) + 400.0 * (200.0 * t).cos();
    let mut extrema = Vec::new();
    for k in 0.. {
        let mut t = (std::f64::consts::FRAC_PI_2 + k as f64 * std::f64::consts::PI) / 200.0;
        if t > 2.0 {
            break;
        }
        for _ in 0..50 {
            t -= df(t) / d2f(t);
        }
        if t > 0.0 && t < 2.0 {
            extrema.push((t, f(t)));
        }
    }
    let max = extrema.iter().map(|e| e.1).fold(f64::NEG_INFINITY, f64::max);
    let min = extrema.iter().map(|e| e.1).fold(f64::INFINITY, f64::min);
    for sample in ["1 Hz", "10 kHz"] {
        let prepared =
            prepare_text(&clock("output w = sin(200 * c.p.q / 1 m) * (1 + c.p.q / 1 m)", sample, "2 s"));
        for kind in [BackendKind::Jit, BackendKind::Interpreter] {
            let record = run(&prepared, kind);
            let s = record.summary(0);
            assert!((s.max / max - 1.0).abs() < 1e-8, "{sample} {kind:?}: max {} against {max}", s.max);
            assert!((s.min / min - 1.0).abs() < 1e-8, "{sample} {kind:?}: min {} against {min}", s.min);
            // Every extremum, and the two ends.
            let reversals = &record.reversals[0];
            assert_eq!(reversals.len(), extrema.len() + 2, "{sample} {kind:?}");
            for (&(t, v), &(te, ve)) in reversals[1..].iter().zip(&extrema) {
                assert!(
                    (t - te).abs() < 1e-6 && (v - ve).abs() < 1e-8,
                    "{sample} {kind:?}: ({t}, {v}) against ({te}, {ve})"
                );
            }
        }
    }
}

#[test]
fn a_condition_that_flips_many_times_in_a_step_gives_every_jump() {
    // sin(10 t + 0.5) > 0 flips at t = (kπ − 0.5)/10, six times before 2 s.
    let prepared = prepare_text(&clock(
        "output sq = if sin(10 * c.p.q / 1 m + 0.5) > 0 { 1 } else { 0 }",
        "1 Hz",
        "2 s",
    ));
    for kind in [BackendKind::Jit, BackendKind::Interpreter] {
        let record = run(&prepared, kind);
        let values: Vec<f64> = record.reversals[0].iter().map(|r| r.1).collect();
        assert_eq!(values, [1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0], "{kind:?}");
        // Each reversal holds its value from one jump to the next (a flat run is one
        // reversal): its time is at a jump, or at an end of the run.
        let jumps: Vec<f64> = (1..=6).map(|k| (k as f64 * std::f64::consts::PI - 0.5) / 10.0).collect();
        for r in &record.reversals[0] {
            let at_jump = jumps.iter().any(|j| (r.0 - j).abs() < 1e-6);
            assert!(at_jump || r.0 == 0.0 || r.0 == 2.0, "{kind:?}: a reversal at {} s", r.0);
        }
    }
}

#[test]
fn a_flat_maximum_is_at_its_first_time_whatever_the_samples() {
    for sample in ["1 Hz", "1 kHz"] {
        let prepared =
            prepare_text(&clock("output step = if c.p.q > 0.3337 m { 5 N } else { 0 N }", sample, "1 s"));
        let s = run(&prepared, BackendKind::Jit).summary(0);
        assert_eq!(s.max, 5.0);
        assert!((s.t_max - 0.3337).abs() < 1e-6, "{sample}: t_max {}", s.t_max);
    }
}

#[test]
fn poles_that_touch_zero_or_hide_in_min_and_max_are_reported() {
    // Each output is unbounded once in the run: where 1 − sin(t) touches zero (t = π/2), where
    // |t − 0.5| does (ln, a negative power, a square root below a division), and where q − 0.7
    // changes sign under a `min`, which passes the pole's −∞ side.
    for (output, at, operation) in [
        ("output a = 1 N / (1 - sin(c.p.q / 1 m))", std::f64::consts::FRAC_PI_2, "this division"),
        ("output a = 1 N * ln(abs(c.p.q - 0.5 m) / 1 m)", 0.5, "this logarithm"),
        ("output a = 1 N * ((c.p.q - 0.5 m) / 1 m) ^ -2", 0.5, "this power"),
        ("output a = 1 N*m / sqrt(abs(c.p.q - 0.5 m) * 1 m)", 0.5, "this division"),
        ("output a = min(1 N*m / (c.p.q - 0.7 m), 5 N)", 0.7, "this division"),
        ("output a = max(1 N*m / (c.p.q - 0.7 m), 5 N)", 0.7, "this division"),
    ] {
        let prepared = prepare_text(&clock(output, "1 Hz", "2 s"));
        for kind in [BackendKind::Jit, BackendKind::Interpreter] {
            let record = run(&prepared, kind);
            let (message, _) =
                non_finite_problem(&prepared, &record).unwrap_or_else(|| panic!("{output}: no report"));
            assert!(
                message.contains("between its samples") && message.contains(operation),
                "{output}: {message}"
            );
            let t = record.non_finite[0].time;
            assert!((t - at).abs() < 1e-6, "{output}, {kind:?}: at {t}, exact {at}");
        }
    }
    // Bounded, and not reported: a division the `if` keeps away from its pole, and the
    // same denominator far from zero.
    for output in [
        "output a = if c.p.q > 0.6 m { 1 N*m / (c.p.q - 0.5 m) } else { 0 N }",
        "output a = 1 N / (2 - sin(c.p.q / 1 m))",
    ] {
        let prepared = prepare_text(&clock(output, "1 Hz", "2 s"));
        let record = run(&prepared, BackendKind::Jit);
        assert!(record.non_finite.is_empty(), "{output}: {:?}", non_finite_problem(&prepared, &record));
    }
}

#[test]
fn each_output_with_a_pole_is_reported_at_its_own_text_whatever_else_is_recorded() {
    // Both poles are at t = π/2, where sin touches 1: the first output's cuts must not hide
    // the second's, and the second, which shares `1 - sin(q)` with the first, is pointed at
    // in its own line.
    let outputs = "output p3 = 1 / (sin(c.p.q / 1 m)^2 - 2 * sin(c.p.q / 1 m) + 1)
        output p4 = ln(1 - sin(c.p.q / 1 m))
        output p5 = tan(sin(c.p.q / 1 m) * 1.5707963267948966)";
    let text = clock(outputs, "1 Hz", "2 s");
    let prepared = prepare_text(&text);
    let params = prepared.lowered.system.default_params();
    for kind in [BackendKind::Jit, BackendKind::Interpreter] {
        let record = run(&prepared, kind);
        for (column, name) in ["p3", "p4", "p5"].iter().enumerate() {
            let n = record.non_finite.iter().find(|n| n.column == column);
            let n =
                n.unwrap_or_else(|| panic!("{kind:?}: `{name}` is not reported: {:?}", record.non_finite));
            assert!((n.time - std::f64::consts::FRAC_PI_2).abs() < 1e-6, "{name}: at {}", n.time);
            let (_, span) = stow::run::explain_non_finite(&prepared.lowered.system, &record, &params, n);
            let at = span.start as usize;
            let line = format!(
                "{}{}",
                text[..at].rsplit('\n').next().unwrap_or_default(),
                text[at..].split('\n').next().unwrap_or_default()
            );
            assert!(
                line.trim_start().starts_with(&format!("output {name}")),
                "{name} is pointed at `{line}`"
            );
        }
    }
}
