//! Event and breakpoint semantics: no step crosses a breakpoint, crossings hidden
//! inside one step, simultaneous events, and what the observer sees around an event.

use proptest::prelude::*;
use stow::solve::{Direction, Grid, Mode, Options};

use super::systems::{Dip, GRAVITY, Oscillator, SandBag, TwoBalls, rough_specific_force, run};

/// Whether any breakpoint lies strictly inside a recorded step.
fn crossed_breakpoints(steps: &[(f64, f64)], breakpoints: &[f64]) -> Vec<(f64, f64, f64)> {
    let mut crossed = Vec::new();
    for &(start, end) in steps {
        let first = breakpoints.partition_point(|&b| b <= start);
        if let Some(&b) = breakpoints.get(first)
            && b < end
        {
            crossed.push((start, end, b));
        }
    }
    crossed
}

/// The driven sand bag with 1 kHz input samples: every step ends on or before the
/// next sample time, every sample time inside the span is a step end exactly, and
/// the bag leaves the floor at least once, so steps are also cut by events.
#[test]
fn steps_never_cross_a_breakpoint() {
    let mut bag = SandBag::paper();
    bag.input = rough_specific_force(4.0, 1e-3);
    let breakpoints = bag.input.sample_times();
    let (y_start, mode_start) = bag.settled_state();
    let options = Options::with_tolerances(1e-6, 1e-9);
    let (result, recorder) = run(&mut bag, 4.0, &y_start, mode_start, &breakpoints, Grid::Empty, &options);
    let stats = result.unwrap();
    assert!(stats.events >= 2, "the bag must lift off and land: {stats:?}");
    assert_eq!(crossed_breakpoints(&recorder.steps, &breakpoints), vec![]);
    let inside: Vec<f64> = breakpoints.iter().copied().filter(|&b| b > 0.0 && b < 4.0).collect();
    for b in &inside {
        assert!(recorder.steps.iter().any(|&(_, end)| end == *b), "breakpoint {b} not landed on");
    }
    assert_eq!(stats.breakpoints, inside.len() as u64);
}

/// Re-evaluating the derivative at breakpoints costs one evaluation per breakpoint;
/// for a right-hand side that is a function of `(t, y)` evaluated at the breakpoint's
/// exact time it gives the same value as the last stage, so the solution is
/// bit-identical either way.
#[test]
fn reevaluation_at_breakpoints_costs_one_evaluation_each() {
    let breakpoints: Vec<f64> = (1..100).map(|k| k as f64 * 0.01).collect();
    let grid = Grid::Uniform { start: 0.0, step: 0.005, count: 201 };
    let mut outputs = Vec::new();
    for reevaluate in [true, false] {
        let options =
            Options { reevaluate_at_breakpoints: reevaluate, ..Options::with_tolerances(1e-8, 1e-10) };
        let (result, recorder) =
            run(&mut Oscillator { omega: 10.0 }, 1.0, &[1.0, 0.0], 0, &breakpoints, grid, &options);
        outputs.push((result.unwrap(), recorder.samples));
    }
    let (with, without) = (&outputs[0], &outputs[1]);
    assert_eq!(with.0.steps, without.0.steps);
    assert_eq!(with.0.rhs_evaluations, without.0.rhs_evaluations + 99);
    assert_eq!(with.1, without.1);
}

proptest! {
    // A fixed seed keeps the test deterministic; failures are reported, not persisted
    // (the test file is not a crate root, so proptest cannot place a regressions file).
    #![proptest_config(ProptestConfig {
        cases: 64,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5707),
        ..ProptestConfig::default()
    })]

    /// Any sorted breakpoint list (duplicates, points outside the span) is respected.
    #[test]
    fn arbitrary_breakpoints_are_never_crossed(mut breakpoints in prop::collection::vec(-0.5f64..2.5, 0..40)) {
        breakpoints.sort_by(f64::total_cmp);
        let (result, recorder) = run(
            &mut Oscillator { omega: 7.0 },
            2.0,
            &[1.0, 0.0],
            0,
            &breakpoints,
            Grid::Empty,
            &Options::with_tolerances(1e-7, 1e-9),
        );
        let stats = result.unwrap();
        prop_assert_eq!(crossed_breakpoints(&recorder.steps, &breakpoints), vec![]);
        let mut inside: Vec<f64> = breakpoints.iter().copied().filter(|&b| b > 0.0 && b < 2.0).collect();
        inside.dedup();
        prop_assert_eq!(stats.breakpoints, inside.len() as u64);
        prop_assert_eq!(recorder.steps.last().unwrap().1, 2.0);
    }
}

/// A guard that dips below zero and comes back inside one step: invisible at the
/// step ends (with no interior points nothing fires), found by the interior check,
/// and both crossings located.
#[test]
fn two_crossings_inside_one_step_are_both_found() {
    let options_blind = Options { event_interior_points: 0, ..Options::default() };
    // The steps do not depend on the guard, so find the longest step first.
    let far = Dip { centre: 10.0, half_width: 0.1, direction: Direction::Either };
    let (result, recorder) = run(&mut far.clone(), 1.0, &[0.0], 0, &[], Grid::Empty, &options_blind);
    result.unwrap();
    let (start, end) =
        recorder.steps.iter().copied().max_by(|a, b| (a.1 - a.0).total_cmp(&(b.1 - b.0))).unwrap();
    let (centre, half_width) = (0.5 * (start + end), 0.1 * (end - start));
    let dip = Dip { centre, half_width, direction: Direction::Either };

    let (result, recorder) = run(&mut dip.clone(), 1.0, &[0.0], 0, &[], Grid::Empty, &options_blind);
    assert_eq!(result.unwrap().events, 0, "the dip is inside one step of {}", end - start);
    assert!(recorder.events.is_empty());

    let (result, recorder) = run(&mut dip.clone(), 1.0, &[0.0], 0, &[], Grid::Empty, &Options::default());
    result.unwrap();
    let found: Vec<(Direction, f64)> = recorder.events.iter().map(|e| (e.direction, e.time)).collect();
    assert_eq!(found.len(), 2, "{found:?}");
    assert_eq!((found[0].0, found[1].0), (Direction::Falling, Direction::Rising));
    assert!((found[0].1 - (centre - half_width)).abs() <= 1e-12, "{found:?}");
    assert!((found[1].1 - (centre + half_width)).abs() <= 1e-12, "{found:?}");
}

/// Two balls dropped from the same height land at the same instant: both resets
/// are applied at one bit-identical event time, in guard order, and the mode has
/// both bits.
#[test]
fn simultaneous_touchdowns_are_applied_together() {
    let height = 0.05;
    let (result, recorder) = run(
        &mut TwoBalls { gravity: GRAVITY },
        0.2,
        &[height, 0.0, height, 0.0],
        0,
        &[],
        Grid::Empty,
        &Options::default(),
    );
    result.unwrap();
    let events = &recorder.events;
    assert_eq!(events.len(), 2);
    assert_eq!((events[0].guard_index, events[1].guard_index), (0, 1));
    assert_eq!(events[0].time, events[1].time);
    assert_eq!(
        [&events[0].mode_after, &events[1].mode_before, &events[1].mode_after],
        [0b01, 0b01, 0b11].map(Mode::from_bits).each_ref()
    );
    // The second reset sees the first one's result.
    assert_eq!(events[1].state_before, events[0].state_after);
    assert!((events[0].time - (2.0 * height / GRAVITY).sqrt()).abs() <= 1e-12);
}

/// Crossings 1e-13 s apart (inside the 1e-12 s tolerance) are one instant, applied
/// in the order of their own roots (the lower ball, index 1, first); crossings
/// 1e-9 s apart are two events.
#[test]
fn near_simultaneous_touchdowns_follow_the_tolerance() {
    let height = 0.05;
    let speed = (2.0 * GRAVITY * height).sqrt();
    for (offset, same_instant) in [(1e-13, true), (1e-9, false)] {
        let lower = height - offset * speed;
        let (result, recorder) = run(
            &mut TwoBalls { gravity: GRAVITY },
            0.2,
            &[height, 0.0, lower, 0.0],
            0,
            &[],
            Grid::Empty,
            &Options::default(),
        );
        result.unwrap();
        let events = &recorder.events;
        assert_eq!(events.len(), 2);
        assert_eq!((events[0].guard_index, events[1].guard_index), (1, 0), "offset {offset}");
        let gap = events[1].time - events[0].time;
        if same_instant {
            assert_eq!(gap, 0.0);
        } else {
            assert!((gap - offset).abs() < 1e-12, "gap {gap:e}");
        }
    }
}

/// Grid times around an event: before it (same step) the pre-event state and mode,
/// at the event time exactly the post-event ones; the event is reported before the
/// sample at its time.
#[test]
fn samples_at_the_event_time_see_the_reset_state() {
    let height = 0.05;
    let y_start = [height, 0.0, 1.0, 0.0];
    let probe =
        run(&mut TwoBalls { gravity: GRAVITY }, 0.2, &y_start, 0, &[], Grid::Empty, &Options::default());
    let event_time = probe.1.events[0].time;
    let times = [event_time - 1e-7, event_time, event_time + 1e-7];
    let (result, recorder) = run(
        &mut TwoBalls { gravity: GRAVITY },
        0.2,
        &y_start,
        0,
        &[],
        Grid::Times(&times),
        &Options::default(),
    );
    result.unwrap();
    assert_eq!(recorder.events[0].time, event_time, "deterministic");
    let before = &recorder.samples[0];
    let at = &recorder.samples[1];
    let after = &recorder.samples[2];
    assert_eq!(before.2, 0);
    assert!(before.1[0] > 0.0 && before.1[1] < -0.9);
    assert_eq!(at.2, 0b01);
    assert_eq!(at.1, recorder.events[0].state_after);
    assert_eq!(after.2, 0b01);
    assert_eq!(after.1[1], 0.0);
    assert_eq!(
        &recorder.sequence[..4],
        &[('s', times[0]), ('e', event_time), ('s', times[1]), ('s', times[2])]
    );
}
