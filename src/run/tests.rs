//! Validation of whole runs against closed forms and invariants, compiled from `.stow` text
//! and run on every backend.

use super::{RunOptions, RunRecord, simulate};
use crate::ir::{Backend, Interpreter, Lowered};
use crate::motion::Motion;
use crate::pipeline::compile_text;
use crate::run::EventKind;
use crate::solve::{Mode, Workspace};

/// The backends every validation runs on.
#[derive(Debug, Clone, Copy)]
enum Which {
    Interpreter,
    Jit,
}

const BACKENDS: [Which; 2] = [Which::Interpreter, Which::Jit];

fn motions(lowered: &Lowered) -> Vec<Motion> {
    use crate::spec::MotionSpec;
    lowered
        .system
        .vehicles
        .iter()
        .map(|v| match &v.motion {
            MotionSpec::Stationary { g } => Motion::Stationary { g: *g },
            other => panic!("these tests use stationary hulls, not {other:?}"),
        })
        .collect()
}

fn run_with<B: Backend>(lowered: &Lowered, backend: &B) -> RunRecord {
    let m = motions(lowered);
    let p = lowered.system.default_params();
    simulate(&lowered.system, backend, &m, &p, &RunOptions::default(), &mut Workspace::new()).unwrap()
}

fn run(text: &str, which: Which) -> (Lowered, RunRecord) {
    let lowered = compile_text(text).unwrap_or_else(|e| panic!("{e}"));
    let record = match which {
        Which::Interpreter => run_with(&lowered, &Interpreter::new(&lowered.system)),
        Which::Jit => run_with(&lowered, &crate::codegen::Jit::compile(&lowered.system).unwrap()),
    };
    (lowered, record)
}

fn drop_text(height: &str, rtol: &str, until: &str, extra_args: &str) -> String {
    drop_text_atol(height, rtol, "1e-9", until, extra_args)
}

fn drop_text_atol(height: &str, rtol: &str, atol: &str, until: &str, extra_args: &str) -> String {
    format!(
        r#"
use cargo.sand_bag
vehicle ground {{ motion = stationary(g = 9.81 m/s^2) }}
mount box on ground {{ at = (0, 0, 0) m; normal = (0, 0, 1) }}
cargo bag = sand_bag({extra_args}) in box {{ start = drop({height}) }}
output contact = bag.force
simulate {{ until = {until}; sample = 10 kHz; rtol = {rtol}; atol = {atol} }}
"#
    )
}

#[test]
fn the_drop_test_lands_at_the_free_fall_time() {
    let want = (2.0f64 * 0.05 / 9.81).sqrt();
    for which in BACKENDS {
        let (_, record) = run(&drop_text("50 mm", "1e-8", "1.5 s", ""), which);
        let t = record.first_touchdown().unwrap();
        assert!((t - want).abs() < 1e-9, "{which:?}: {t} vs {want}");
        assert!((t - 0.10096).abs() < 1e-5, "docs/physics.md §6 sanity figure");
    }
}

#[test]
fn the_shipped_drop_test_matches_the_sanity_figures() {
    let text = include_str!("../../models/drop_test.stow");
    for which in BACKENDS {
        let (_, record) = run(text, which);
        let t = record.first_touchdown().unwrap();
        assert!((t - (0.1f64 / 9.81).sqrt()).abs() < 1e-9, "{which:?}: first touchdown {t}");
        // The bag is still ringing at 1.5 s (the upper mass decays with a 0.4 s time constant),
        // so the force there is near, not at, the settled 906.4 N.
        let last = *record.series[0].last().unwrap();
        assert!((last - 906.4).abs() / 906.4 < 0.03, "{which:?}: {last}");
    }
}

#[test]
fn a_settled_bag_stays_at_the_static_force() {
    let text = drop_text("1 mm", "1e-8", "0.5 s", "").replace("drop(1 mm)", "settled");
    for which in BACKENDS {
        let (_, record) = run(&text, which);
        assert!(record.events.is_empty(), "{which:?}: {:?}", record.events);
        let want = (91.0 + 1.4) * 9.81; // 906.4 N, docs/physics.md §6
        for f in &record.series[0] {
            assert!((f - want).abs() < 1e-6 * want, "{which:?}: {f} vs {want}");
        }
    }
}

#[test]
fn touchdown_velocities_follow_the_momentum_balance() {
    for (e, args) in [(0.0, ""), (0.5, "restitution = 0.5")] {
        for which in BACKENDS {
            let (_, record) = run(&drop_text("50 mm", "1e-8", "0.3 s", args), which);
            let (m, ms) = (0.4 * 91.0, 12.6 / 9.0);
            let first = record.events.iter().find(|ev| ev.kind == EventKind::Touchdown).unwrap();
            let ratio = first.velocity_after / first.velocity_before;
            let want = (m - e * ms) / (m + ms);
            assert!((ratio - want).abs() < 1e-13, "{which:?} e = {e}: {ratio} vs {want}");
        }
    }
}

/// A single particle of 2 kg on a contact spring of 100 kN/m, no damping, no shelf mass.
fn ball(g: &str, until: &str, rtol: &str, sample: &str) -> String {
    format!(
        r#"
model ball(m = 2 kg, k = 1e5 N/m) {{
    particle p {{ mass = m }}
    contact c: p on shelf {{ stiffness = k }}
}}
vehicle ground {{ motion = stationary(g = {g}) }}
mount box on ground {{ at = (0, 0, 0) m }}
cargo b = ball() in box {{ start = {{ p = 1 mm }}; velocity = {{ p = -1 m/s }} }}
output force = b.c.force
output height = b.p.q
output speed = b.p.v
simulate {{ until = {until}; sample = {sample}; rtol = {rtol}; atol = 1e-12 }}
"#
    )
}

#[test]
fn a_particle_on_a_contact_spring_is_a_linear_oscillator_while_in_contact() {
    let (m, k, v0) = (2.0f64, 1e5f64, 1.0f64);
    let omega = (k / m).sqrt();
    for which in BACKENDS {
        let (_, record) = run(&ball("0 m/s^2", "20 ms", "1e-10", "1 MHz"), which);
        let down = record.events.iter().find(|e| e.kind == EventKind::Touchdown).unwrap();
        let up = record.events.iter().find(|e| e.kind == EventKind::LiftOff).unwrap();
        assert!((down.time - 1e-3).abs() < 1e-12, "{which:?}: touchdown at {}", down.time);
        let duration = up.time - down.time;
        let want = std::f64::consts::PI / omega;
        assert!(
            (duration - want).abs() < 1e-9,
            "{which:?}: contact lasts {duration} s, closed form {want} s"
        );
        let peak = record.series[0].iter().copied().fold(0.0, f64::max);
        let want_peak = m * v0 * omega;
        // Sampled at 1 MHz, the true peak lies within (1 - cos(ω dt / 2)) of the largest sample.
        assert!((peak - want_peak).abs() < 1e-6 * want_peak, "{which:?}: peak {peak} vs {want_peak}");
        assert!(
            (up.velocity_after - v0).abs() < 1e-7,
            "it leaves at the speed it came: {}",
            up.velocity_after
        );
    }
}

#[test]
fn elastic_bounces_keep_their_energy_over_a_hundred_bounces() {
    for which in BACKENDS {
        let (_, record) = run(&ball("9.81 m/s^2", "22 s", "1e-10", "1 kHz"), which);
        let touchdowns: Vec<f64> = record
            .events
            .iter()
            .filter(|e| e.kind == EventKind::Touchdown)
            .map(|e| e.velocity_before)
            .collect();
        assert!(touchdowns.len() >= 100, "{which:?}: only {} bounces", touchdowns.len());
        // At touchdown the height is zero, so the energy is all kinetic: ½ m v².
        let e0 = touchdowns[0] * touchdowns[0];
        for (i, v) in touchdowns.iter().enumerate().take(101) {
            let drift = (v * v - e0).abs() / e0;
            assert!(drift < 1e-6, "{which:?}: bounce {i} has lost {drift:e} of its energy");
        }
    }
}

#[test]
fn results_converge_as_the_tolerance_tightens() {
    // The absolute tolerance shrinks with the relative one: at a fixed `atol` of 1e-9 m the
    // positions (a few mm in contact) are only resolved to 1e-9 m, and the lift-off time to
    // about 1e-8 s, whatever `rtol` is.
    let lift_off = |rtol: f64| {
        let text = drop_text_atol("50 mm", &format!("{rtol:e}"), &format!("{:e}", rtol * 1e-3), "0.3 s", "");
        let (_, record) = run(&text, Which::Interpreter);
        record.events.iter().find(|e| e.kind == EventKind::LiftOff).unwrap().time
    };
    let reference = lift_off(1e-12);
    let coarse = (lift_off(1e-6) - reference).abs();
    let fine = (lift_off(1e-10) - reference).abs();
    assert!(coarse < 1e-5, "rtol 1e-6: lift-off off by {coarse} s");
    assert!(fine < coarse / 100.0, "tightening rtol by 1e4 cut the error only from {coarse} to {fine}");
}

#[test]
fn a_particle_array_starts_from_the_heights_named_for_it() {
    // One height and one velocity for every element: the column falls as a rigid body
    // (its springs are unstretched), so the bottom particle lands when
    // 10 mm − 1 m/s · t − g t²/2 = 0.
    let column = |start: &str, velocity: &str| {
        format!(
            "use cargo.particle_column\n\
             vehicle ground {{ motion = stationary(g = 9.81 m/s^2) }}\n\
             mount box on ground {{ at = (0, 0, 0) m; normal = (0, 0, 1) }}\n\
             cargo col = particle_column(n = 3) in box {{ start = {{ p = {start} }}; velocity = {{ p = {velocity} }} }}\n\
             output bottom = col.p[0].q\n\
             output middle = col.p[1].q\n\
             output top = col.p[2].q\n\
             simulate {{ until = 0.05 s; sample = 10 kHz; rtol = 1e-10; atol = 1e-12 }}\n"
        )
    };
    let g = 9.81;
    let want = (-1.0 + (1.0f64 + 2.0 * g * 0.01).sqrt()) / g;
    for which in BACKENDS {
        let (_, record) = run(&column("10 mm", "-1 m/s"), which);
        let t = record.first_touchdown().unwrap();
        assert!((t - want).abs() < 1e-9, "{which:?}: {t} vs {want}");
        // One value per element, in element order.
        let (_, record) = run(&column("(10, 20, 30) mm", "(0, 0, 0) m/s"), which);
        let first: Vec<f64> = (0..3).map(|o| record.series_of(o).unwrap()[0]).collect();
        assert_eq!(first, [0.01, 0.02, 0.03], "{which:?}");
    }
}

#[test]
fn a_ball_thrown_back_by_every_impact_comes_to_rest_on_the_shelf() {
    // A light ball on a heavy shelf with e = 0.5: every touchdown reverses it (docs/physics.md §3:
    // v⁺ = (m − e m_s)/(m + m_s) v⁻ = −0.485 v⁻, upwards), enters contact, and lifts off
    // again, ever weaker, until it rests on the contact spring carrying the lumped shelf
    // mass: q = −(m + m_s) g / k. It must never fall through the shelf.
    let text = "model ball(m = 1 kg) {\n\
                    particle p { mass = m }\n\
                    contact floor: p on shelf { stiffness = 1e6 N/m; damping = 5000 N*s/m; shelf_mass = 100 kg; restitution = 0.5 }\n\
                }\n\
                vehicle ground { motion = stationary(g = 9.81 m/s^2) }\n\
                mount box on ground { at = (0, 0, 0) m }\n\
                cargo ball = ball() in box { start = drop(50 mm) }\n\
                output height = ball.p.q\n\
                simulate { until = 3 s; sample = 1 kHz }\n";
    let rest = -(1.0 + 100.0) * 9.81 / 1e6;
    for which in BACKENDS {
        let (_, record) = run(text, which);
        let heights = record.series_of(0).unwrap();
        let lowest = heights.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(lowest > 10.0 * rest, "{which:?}: the ball sank to {lowest} m");
        let last = *heights.last().unwrap();
        assert!((last - rest).abs() < 1e-6, "{which:?}: it rests at {last} m, not {rest} m");
        let downs = record.events.iter().filter(|e| e.kind == EventKind::Touchdown).count();
        let ups = record.events.iter().filter(|e| e.kind == EventKind::LiftOff).count();
        assert!(downs > 5 && (downs == ups || downs == ups + 1), "{which:?}: {downs} down, {ups} up");
    }
}

mod reversal_filter {
    use super::super::ReversalFilter;

    fn reversals(values: &[f64]) -> Vec<f64> {
        let mut filter = ReversalFilter::default();
        let mut out = Vec::new();
        for (i, &v) in values.iter().enumerate() {
            filter.push(i as f64, v, &mut out);
        }
        filter.finish(&mut out);
        out.into_iter().map(|(_, v)| v).collect()
    }

    #[test]
    fn keeps_the_ends_and_every_turning_point() {
        assert_eq!(
            reversals(&[0.0, 1.0, 2.0, 1.5, 1.0, 3.0, 3.0, -1.0, 0.0]),
            [0.0, 2.0, 1.0, 3.0, -1.0, 0.0]
        );
        // Plateaus and a constant history.
        assert_eq!(reversals(&[1.0, 1.0, 2.0, 2.0, 1.0]), [1.0, 2.0, 1.0]);
        assert_eq!(reversals(&[5.0, 5.0, 5.0]), [5.0]);
        assert_eq!(reversals(&[]), Vec::<f64>::new());
        // Non-finite values are left out.
        assert_eq!(reversals(&[0.0, f64::NAN, 2.0, f64::INFINITY, 1.0]), [0.0, 2.0, 1.0]);
    }

    #[test]
    fn the_reversals_of_reversals_are_themselves() {
        let first = reversals(&[0.0, 3.0, 1.0, 4.0, 1.0, 5.0, 9.0, 2.0, 6.0]);
        assert_eq!(reversals(&first), first);
    }
}

/// The message of a Zeno error on the first contact of `text`, with its default parameters
/// (the error itself made by hand: the integrator's own test reaches it).
fn zeno_message(text: &str) -> String {
    let lowered = compile_text(text).unwrap_or_else(|e| panic!("{e}"));
    let system = &lowered.system;
    let error = crate::solve::SolveError::ZenoBehaviour {
        time: 0.5,
        guard_index: 0,
        events: 101,
        window: 1e-9,
        mode: Mode::from_bits(1),
        state: vec![0.0; system.n_states()],
    };
    super::explain(system, &system.default_params(), &error).message
}

#[test]
fn the_zeno_error_names_the_likely_cause_from_the_parameters() {
    let model = |contact: &str, mount: &str| {
        format!(
            "model ball() {{
                particle p {{ mass = 2 kg }}
                contact floor: p on shelf {{ stiffness = 1e6 N/m; {contact} }}
            }}
            vehicle ground {{ motion = stationary }}
            mount tray on ground {{ at = (0, 0, 0) m; {mount} }}
            cargo b = ball() in tray {{ start = drop(10 mm) }}
            output f = b.floor.force
            simulate {{ until = 1 s }}"
        )
    };
    let rigid = "normal = (0, 0, 1)";
    let flexible = "shelf = flexible(mass = 10 kg, stiffness = 1e6 N/m, damping = 100 N*s/m)";
    // No rest speed: the rebounds never end.
    let m = zeno_message(&model("shelf_mass = 5 kg; restitution = 0.9; rest_speed = 0 m/s", rigid));
    assert!(m.contains("`b.floor` had 101 touchdowns and lift-offs"), "{m}");
    assert!(m.contains("restitution is 0.9") && m.contains("`rest_speed` is 0"), "{m}");
    assert!(m.contains("5 kg under 2 kg"), "{m}");
    // A rest speed that the rebounds stay above.
    let m = zeno_message(&model("shelf_mass = 5 kg; restitution = 0.9", rigid));
    assert!(m.contains("stay faster than its `rest_speed` of 0.001 m/s"), "{m}");
    // Plastic impacts on a flexible shelf that springs back.
    let m = zeno_message(&model("restitution = 0", flexible));
    assert!(m.contains("flexible shelf (10 kg under 2 kg) springs back"), "{m}");
    // No shelf mass: an impact changes nothing.
    let m = zeno_message(&model("restitution = 0.5", rigid));
    assert!(m.contains("the shelf has no lumped mass"), "{m}");
}

/// One hundred balls, each on its own contact (so the mode has 100 bits, two words): ball `i`
/// falls from `i + 1` mm at 1 m/s without gravity, so it lands at `(i + 1) ms` exactly, rides
/// its contact spring for half a period `π √(m/k)` and leaves it at the speed it came with.
#[test]
fn a_scenario_with_a_hundred_contacts_runs() {
    let n = 100;
    let mut text = String::from(
        "model ball(m = 2 kg, k = 1e5 N/m) {\n    particle p { mass = m }\n    contact c: p on shelf { stiffness = k }\n}\n\
         vehicle ground { motion = stationary(g = 0 m/s^2) }\nmount box on ground { at = (0, 0, 0) m }\n",
    );
    for i in 0..n {
        text.push_str(&format!(
            "cargo b{i} = ball() in box {{ start = {{ p = {} mm }}; velocity = {{ p = -1 m/s }} }}\n",
            i + 1
        ));
    }
    text.push_str("output last = b99.c.force\nsimulate { until = 120 ms; sample = 1 kHz; rtol = 1e-10; atol = 1e-12 }\n");
    let half_period = std::f64::consts::PI * (2.0f64 / 1e5).sqrt();
    let mut records = Vec::new();
    for which in BACKENDS {
        let (lowered, record) = run(&text, which);
        assert_eq!(lowered.system.modes.len(), n);
        for i in 0..n {
            let events: Vec<_> = record.events.iter().filter(|e| e.guard == i).collect();
            assert_eq!(events.len(), 2, "{which:?}: ball {i}: {events:?}");
            let (down, up) = (events[0], events[1]);
            assert_eq!(
                (down.kind, up.kind),
                (EventKind::Touchdown, EventKind::LiftOff),
                "{which:?}: ball {i}"
            );
            let landing = (i + 1) as f64 * 1e-3;
            assert!((down.time - landing).abs() < 1e-12, "{which:?}: ball {i} lands at {}", down.time);
            let contact = up.time - down.time;
            assert!((contact - half_period).abs() < 1e-9, "{which:?}: ball {i} in contact for {contact} s");
            assert!(
                (up.velocity_after - 1.0).abs() < 1e-6,
                "{which:?}: ball {i} leaves at {}",
                up.velocity_after
            );
        }
        // While ball 99 (bit 99, in the mode's second word) rides its spring, its force is
        // the spring's: k × 1 m/s × sin(ω t) / ω peaks at √(k m) × 1 m/s = 447.2 N.
        let peak = record.summary(0).max;
        assert!((peak - (1e5f64 * 2.0).sqrt()).abs() < 1e-3, "{which:?}: peak {peak} N");
        records.push(record);
    }
    let bits = |r: &RunRecord| {
        r.events.iter().map(|e| (e.time.to_bits(), e.velocity_after.to_bits())).collect::<Vec<_>>()
    };
    assert_eq!(bits(&records[0]), bits(&records[1]), "both backends, bit for bit");
}

/// A hundred and fifty identical balls land at one instant: 150 events in a nanosecond, but
/// one per contact, which is no accumulation (the Zeno check counts each guard's own events).
/// Each lands at `√(2h/g)` and every ball's events are the first ball's, bit for bit.
#[test]
fn many_contacts_landing_together_are_not_zeno() {
    let n = 150;
    let mut text = String::from(
        "model ball(m = 1 kg, k = 1 MN/m) {\n    particle p { mass = m }\n    contact floor: p on shelf { stiffness = k; shelf_mass = 5 kg; restitution = 0.5 }\n}\n\
         vehicle ground { motion = stationary(g = 9.81 m/s^2) }\nmount box on ground { at = (0, 0, 0) m }\n",
    );
    for i in 0..n {
        text.push_str(&format!("cargo b{i} = ball() in box {{ start = drop(10 mm) }}\n"));
    }
    text.push_str(
        "output last = b149.floor.force\nsimulate { until = 60 ms; sample = 1 kHz; rtol = 1e-8 }\n",
    );
    let landing = (2.0 * 0.01 / 9.81f64).sqrt();
    for which in BACKENDS {
        let (_, record) = run(&text, which);
        let of = |i: usize| {
            record
                .events
                .iter()
                .filter(|e| e.guard == i)
                .map(|e| (e.time.to_bits(), e.kind))
                .collect::<Vec<_>>()
        };
        let first = of(0);
        assert!(first.len() >= 2, "{which:?}: {first:?}");
        let t0 = f64::from_bits(first[0].0);
        assert!((t0 - landing).abs() < 1e-9, "{which:?}: lands at {t0}, closed form {landing}");
        for i in 1..n {
            assert_eq!(of(i), first, "{which:?}: ball {i}");
        }
    }
}
