//! The paper's two-particle sand bag (docs/physics.md §6) written by hand: the 50 mm drop
//! against docs/physics.md §6's figures and an independent reference
//! (`reference_sand_bag.py`: plain-Python fixed-step RK4, h = 2 µs, bisection on the
//! guard), and the bag driven by a rough 1 kHz specific-force input. The reference's
//! numbers are kept here; `tests/drop_test.rs` holds the compiled `models/drop_test.stow`
//! to them too.

use stow::solve::{Direction, Grid, Options};

use super::systems::{GRAVITY, IN_CONTACT, SandBag, rough_specific_force, run};

/// One event of the drop as `reference_sand_bag.py` prints it.
#[derive(Debug, Clone, Copy)]
pub struct ReferenceEvent {
    /// When, s.
    pub time: f64,
    /// `touchdown` or `lift_off`, as `events.csv` names them.
    pub kind: &'static str,
    /// The lower particle's velocity just before, m/s.
    pub velocity_before: f64,
    /// ... and just after (the touchdown's momentum balance with the shelf mass).
    pub velocity_after: f64,
    /// `m_lower |v⁺ − v⁻|`, N·s (0 for a lift-off).
    pub impulse: f64,
    /// The lower particle's acceleration just before, m/s²: how fast its velocity changes
    /// with the event's time, for the tolerance of a velocity at a located event.
    pub acceleration_before: f64,
}

/// The drop's five events from `reference_sand_bag.py`: two bounces, then contact for good.
pub const REFERENCE_EVENTS: [ReferenceEvent; 5] = [
    ReferenceEvent {
        time: 0.1009637554692949,
        kind: "touchdown",
        velocity_before: -0.9904544411530997,
        velocity_after: -0.9537709433326146,
        impulse: 1.3352793206656568,
        acceleration_before: -9.81,
    },
    ReferenceEvent {
        time: 0.22036012418842238,
        kind: "lift_off",
        velocity_before: 0.16831606630727414,
        velocity_after: 0.16831606630727414,
        impulse: 0.0,
        acceleration_before: 6.040056402408158,
    },
    ReferenceEvent {
        time: 0.31150145353147124,
        kind: "touchdown",
        velocity_before: -0.6588023612204627,
        velocity_after: -0.634402273767853,
        impulse: 0.8881631832749926,
        acceleration_before: -10.020733811688794,
    },
    ReferenceEvent {
        time: 0.44582465764986073,
        kind: "lift_off",
        velocity_before: 0.043162363438156603,
        velocity_after: 0.043162363438156603,
        impulse: 0.0,
        acceleration_before: -10.021482115902392,
    },
    ReferenceEvent {
        time: 0.45519773147906184,
        kind: "touchdown",
        velocity_before: -0.03955012356431087,
        velocity_after: -0.038085304173040097,
        impulse: 0.053319425842256095,
        acceleration_before: -7.727328831031516,
    },
];

/// Contact force of the drop at 1.5 s, 3 s and 5 s from `reference_sand_bag.py`.
pub const REFERENCE_FORCES: [(f64, f64); 3] =
    [(1.5, 919.1155399959531), (3.0, 905.4864971190633), (5.0, 906.4391809969624)];

#[test]
fn drop_test_matches_the_sanity_figures_and_the_reference() {
    let mut bag = SandBag::paper();
    let height = 0.05;
    let times: Vec<f64> = REFERENCE_FORCES.iter().map(|&(t, _)| t).collect();
    let options = Options::with_tolerances(1e-8, 1e-10);
    let (result, recorder) =
        run(&mut bag, 5.0, &SandBag::drop_state(height), 0, &[], Grid::Times(&times), &options);
    result.unwrap();

    // docs/physics.md §6: first touchdown at sqrt(2h/g) = 0.10096 s (both particles fall
    // together, so this is exact free fall).
    let touchdown = &recorder.events[0];
    assert_eq!((touchdown.direction, touchdown.mode_after.clone()), (Direction::Falling, IN_CONTACT));
    assert!((touchdown.time - (2.0 * height / GRAVITY).sqrt()).abs() <= 1e-12);
    assert!((touchdown.time - 0.10096).abs() < 5e-6);
    // The touchdown momentum balance with e = 0: v⁺ = m_lower/(m_lower + m_s) v⁻.
    let factor = bag.mass_lower / (bag.mass_lower + bag.shelf_mass);
    assert!((touchdown.state_after[3] / touchdown.state_before[3] - factor).abs() < 1e-15);

    // Two bounces, then contact for good: the same five events as the reference.
    let times: Vec<f64> = recorder.events.iter().map(|e| e.time).collect();
    assert_eq!(times.len(), REFERENCE_EVENTS.len(), "{times:?}");
    for (time, reference) in times.iter().zip(REFERENCE_EVENTS.map(|e| e.time)) {
        assert!((time - reference).abs() < 1e-8, "{time} vs {reference}");
    }

    for ((t, y, mode), (reference_time, reference_force)) in recorder.samples.iter().zip(REFERENCE_FORCES) {
        assert_eq!(*t, reference_time);
        let force = bag.contact_force(y, mode);
        assert!((force / reference_force - 1.0).abs() < 1e-5, "t {t}: {force} vs {reference_force}");
    }
    // At rest the contact carries the cargo and the lumped shelf mass:
    // (91 + 1.4) kg × 9.81 m/s² = 906.4 N (docs/physics.md §6). At 1.5 s the upper mass is
    // still ringing (919.1 N, 1.4% high, in the reference too); by 5 s it is settled.
    let (_, y, mode) = &recorder.samples[2];
    let settled = (91.0 + 1.4) * GRAVITY;
    let force = bag.contact_force(y, mode);
    assert!((force / settled - 1.0).abs() < 1e-3, "{force} vs {settled}");
}

/// The bag on a rough ride (−0.3 g … +2.3 g, 1 kHz input): it leaves the floor and
/// lands again, and the contact force at rtol 1e-6 agrees with rtol 1e-10.
#[test]
fn driven_bag_converges_with_the_tolerance() {
    let duration = 8.0;
    let mut forces = Vec::new();
    for relative_tolerance in [1e-6, 1e-10] {
        let mut bag = SandBag::paper();
        bag.input = rough_specific_force(duration, 1e-3);
        let breakpoints = bag.input.sample_times();
        let (y_start, mode_start) = bag.settled_state();
        let grid = Grid::Uniform { start: 0.0, step: 1e-3, count: breakpoints.len() };
        let options = Options::with_tolerances(relative_tolerance, relative_tolerance * 1e-3);
        let (result, recorder) = run(&mut bag, duration, &y_start, mode_start, &breakpoints, grid, &options);
        let stats = result.unwrap();
        let lift_offs = recorder.events.iter().filter(|e| e.direction == Direction::Rising).count();
        assert!(lift_offs >= 3, "rtol {relative_tolerance}: {lift_offs} lift-offs");
        assert_eq!(stats.breakpoints, breakpoints.len() as u64 - 2, "every interior sample time landed on");
        forces.push(
            recorder.samples.iter().map(|(_, y, mode)| bag.contact_force(y, mode)).collect::<Vec<f64>>(),
        );
    }
    let peak = forces[1].iter().cloned().fold(0.0, f64::max);
    let worst = forces[0].iter().zip(&forces[1]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    // Tolerance proportionality: the coarse run is within 10·rtol of the peak.
    assert!(worst < 1e-5 * peak, "worst difference {worst} N of a {peak} N peak");
}
