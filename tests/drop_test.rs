//! The compiled `models/drop_test.stow` against an independent truth: the five events of
//! `solve/reference_sand_bag.py` (plain-Python RK4 at h = 2 µs with bisection on the guard,
//! no code shared with the crate) and its contact force at 1.5 s, 3 s and 5 s, on both
//! backends. `solve/sand_bag.rs` holds the hand-written system to the same reference; this
//! module holds what the compiler makes of the shipped file, so an error in parsing, checking,
//! lowering or code generation cannot hide behind a correct integrator.

use std::path::Path;

use stow::diag::SourceMap;
use stow::pipeline::{self, BackendKind, Preparation, Prepared};
use stow::run::RunOptions;
use stow::sema::Override;

use crate::solve::sand_bag::{REFERENCE_EVENTS, REFERENCE_FORCES};
use crate::support::{FolderLoader, crate_root};

/// The reference's parameters, as `--set` overrides of the shipped model. They are the
/// model's defaults today (`stdlib/cargo/sand_bag.stow`, `models/drop_test.stow`); setting
/// them keeps the comparison like for like if a default changes. The reference's
/// `mu = 54.6 kg` and `ml = 36.4 kg` are `total` and `ratio`; its `kc = 531e3 N/m` is the
/// model's `9 * 59 N/mm`, its `ms = 1.4 kg` the model's `12.6 kg / 9`. Its `g = 9.81 m/s²` is
/// no parameter: `stationary(g = 9.81 m/s^2)` in the model, asserted below through the
/// first touchdown's free fall.
const REFERENCE_PARAMETERS: [(&str, &str); 9] = [
    ("height", "50 mm"),
    ("bag.total", "91 kg"),
    ("bag.ratio", "0.4"),
    ("bag.k", "75e3 N/m"),
    ("bag.c", "350 N*s/m"),
    ("bag.k_contact", "531e3 N/m"),
    ("bag.c_contact", "2000 N*s/m"),
    ("bag.shelf_mass", "1.4 kg"),
    ("bag.restitution", "0"),
];

/// The reference's lower mass, kg (the contact particle's).
const MASS_LOWER: f64 = 36.4;
/// The reference's shelf mass, kg.
const SHELF_MASS: f64 = 1.4;
/// The reference's contact stiffness and damping, N/m and N·s/m.
const CONTACT: (f64, f64) = (531e3, 2000.0);
/// The drop height, m.
const HEIGHT: f64 = 0.05;
/// The stationary vehicle's gravity, m/s².
const GRAVITY: f64 = 9.81;

fn prepare_with_reference_parameters() -> Prepared {
    let overrides: Vec<Override> = REFERENCE_PARAMETERS
        .iter()
        .map(|(name, value)| Override { name: name.to_string(), value: value.to_string() })
        .collect();
    let mut loader = FolderLoader::new(crate_root());
    let mut sources = SourceMap::new();
    let (preparation, diags) =
        pipeline::prepare(Path::new("models/drop_test.stow"), &mut loader, &mut sources, &overrides);
    match preparation {
        Preparation::Ready(prepared) => *prepared,
        _ => panic!("models/drop_test.stow does not prepare: {diags:?}"),
    }
}

/// How far the compiled run may be from the reference, from the model's own tolerances.
///
/// The integrator keeps each step's local error below `atol + rtol |y|` (drop_test: rtol
/// 1e-8, atol the default 1e-9). We allow ten of those for the global error (the factor of
/// tolerance proportionality `solve/sand_bag.rs` allows the driven bag), on the heights
/// (largest: the drop height) and on the velocities (largest: the impact speed √(2gh)). A
/// height error `ε_q` moves a crossing of the gap by `ε_q / |v|`, `v` the gap's speed there;
/// a velocity read at a crossing so shifted is off by `|a|` times that on top of `ε_v`. The
/// reference itself (RK4 at 2 µs) is exact to far below these.
///
/// Measured when this test was written: the largest time error 1.4e-8 s (the last, slow
/// touchdown, allowed 3.8e-7 s), the largest velocity error 3.6e-8 m/s (the first lift-off,
/// allowed 6.5e-7 m/s), the largest force error 2.8e-4 N (at 1.5 s, allowed 8.2e-3 N: about
/// the 1e-5 of 919 N that `solve/sand_bag.rs` allows the hand-written system). That test
/// asserts 1e-8 s on every event of the hand-written system, which runs at atol 1e-10; the
/// shipped model's atol, ten times looser, is what sets the errors of its last bounces (at
/// atol 1e-10 the compiled model is within 1.2e-9 s of the reference too).
struct Tolerances {
    /// Heights, m.
    height: f64,
    /// Velocities, m/s.
    velocity: f64,
}

impl Tolerances {
    fn of(prepared: &Prepared) -> Tolerances {
        let simulate = &prepared.lowered.system.simulate;
        let (rtol, atol) = (simulate.rtol, simulate.atol);
        let impact_speed = (2.0 * GRAVITY * HEIGHT).sqrt();
        Tolerances { height: 10.0 * (atol + rtol * HEIGHT), velocity: 10.0 * (atol + rtol * impact_speed) }
    }

    /// For the time of a crossing at gap speed `speed`.
    fn time(&self, speed: f64) -> f64 {
        self.height / speed.abs()
    }

    /// For a velocity read at a crossing at `speed` while accelerating at `acceleration`.
    fn velocity_at(&self, speed: f64, acceleration: f64) -> f64 {
        self.velocity + acceleration.abs() * self.time(speed)
    }
}

#[test]
fn the_compiled_drop_test_meets_the_reference_events_on_both_backends() {
    let prepared = prepare_with_reference_parameters();
    let tolerances = Tolerances::of(&prepared);
    let params = prepared.lowered.system.default_params();
    let mut records = Vec::new();
    for backend in [BackendKind::Jit, BackendKind::Interpreter] {
        let (record, _) = pipeline::run(&prepared, backend, &params, &RunOptions::default())
            .unwrap_or_else(|d| panic!("{backend:?}: {}", d.problem.message()));
        assert_eq!(record.events.len(), REFERENCE_EVENTS.len(), "{backend:?}: {:?}", record.events);

        // The first touchdown ends a free fall of both particles together, a parabola the
        // method integrates exactly: sqrt(2h/g) to rounding, as for the hand-written system.
        let first = &record.events[0];
        assert!((first.time - (2.0 * HEIGHT / GRAVITY).sqrt()).abs() <= 1e-12, "{backend:?}: {first:?}");
        // Every touchdown's momentum balance with e = 0: v⁺ = m_lower/(m_lower + m_s) v⁻, to
        // rounding, as for the hand-written system.
        let factor = MASS_LOWER / (MASS_LOWER + SHELF_MASS);
        for touchdown in record.events.iter().filter(|e| e.kind.name() == "touchdown") {
            let ratio = touchdown.velocity_after / touchdown.velocity_before;
            assert!((ratio - factor).abs() < 1e-15, "{backend:?}: {touchdown:?}");
        }

        for (i, (event, reference)) in record.events.iter().zip(&REFERENCE_EVENTS).enumerate() {
            let at = format!("{backend:?}, event {i}: {event:?} against {reference:?}");
            assert_eq!(event.kind.name(), reference.kind, "{at}");
            let speed = reference.velocity_before;
            assert!((event.time - reference.time).abs() <= tolerances.time(speed), "{at}");
            let velocity = tolerances.velocity_at(speed, reference.acceleration_before);
            assert!((event.velocity_before - reference.velocity_before).abs() <= velocity, "{at}");
            // v⁺ is v⁻ times a factor below 1, so its error is at most v⁻'s.
            assert!((event.velocity_after - reference.velocity_after).abs() <= velocity, "{at}");
            // The impulse m_l |v⁺ − v⁻| = m_l (1 − factor) |v⁻|: within m_l times v⁻'s error.
            assert!((event.impulse - reference.impulse).abs() <= MASS_LOWER * velocity, "{at}");
        }
        records.push(record);
    }
    let bits = |r: &stow::run::RunRecord| {
        r.events
            .iter()
            .map(|e| (e.time.to_bits(), e.velocity_before.to_bits(), e.velocity_after.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&records[0]), bits(&records[1]), "the JIT and the interpreter differ");
}

#[test]
fn the_compiled_drop_test_meets_the_reference_contact_force_on_both_backends() {
    let prepared = prepare_with_reference_parameters();
    let tolerances = Tolerances::of(&prepared);
    // At rest F = k_c |q| (plus damping while the bag sinks): a height error moves it by
    // k_c ε_q, a velocity error by at most c_c ε_v.
    let (stiffness, damping) = CONTACT;
    let force_tolerance = stiffness * tolerances.height + damping * tolerances.velocity;
    let params = prepared.lowered.system.default_params();
    // The reference goes on to 5 s; so does this run (`--until 5s`).
    let options = RunOptions { until: Some(5.0), ..RunOptions::default() };
    let contact =
        prepared.lowered.system.outputs.iter().position(|o| o.name == "contact").expect("the output");
    for backend in [BackendKind::Jit, BackendKind::Interpreter] {
        let (record, _) = pipeline::run(&prepared, backend, &params, &options)
            .unwrap_or_else(|d| panic!("{backend:?}: {}", d.problem.message()));
        assert_eq!(record.events.len(), REFERENCE_EVENTS.len(), "{backend:?}: no event after the fifth");
        let series = record.series_of(contact).expect("the contact force is recorded");
        for (time, reference) in REFERENCE_FORCES {
            let sample = record.times.iter().position(|&t| (t - time).abs() < 1e-9).expect("a sample there");
            let force = series[sample];
            assert!(
                (force - reference).abs() <= force_tolerance,
                "{backend:?}, t {time} s: {force} N against {reference} N (allowed {force_tolerance} N)"
            );
        }
    }
}
