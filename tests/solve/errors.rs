//! Runs that must end with a typed error, not a hang or a wrong answer: Zeno,
//! non-finite values, step-size underflow, the step limit, invalid input; and
//! workspace reuse.

use stow::solve::{
    Direction, Grid, HybridSystem, Mode, Options, Problem, SolveError, SolverOption, Workspace, integrate,
};

use super::systems::{ContactLaw, GRAVITY, Oscillator, Particle, Recorder, SandBag, Scalar, run};

/// A ball with restitution 0.5 and an instantaneous impact law: bounce `k` lasts
/// `2 eᵏ v0 / g`, so the bounces accumulate at `t1 + 2 t1 e/(1 − e) = 3 t1`
/// (`t1 = sqrt(2h/g)`). The run must stop there with the Zeno error.
#[test]
fn zeno_ball_is_stopped_at_the_accumulation_time() {
    let height = 0.05;
    let mut ball = Particle {
        mass: 1.0,
        gravity: GRAVITY,
        law: ContactLaw::Impact { restitution: 0.5 },
        probe_velocity: false,
    };
    let (result, recorder) = run(&mut ball, 2.0, &[height, 0.0], 0, &[], Grid::Empty, &Options::default());
    let accumulation = 3.0 * (2.0 * height / GRAVITY).sqrt();
    match result {
        Err(SolveError::ZenoBehaviour { time, guard_index, events, window, .. }) => {
            assert_eq!(guard_index, 0);
            assert_eq!(events, 101);
            assert!((time - accumulation).abs() < 1e-9, "{time} vs {accumulation}");
            assert_eq!(window, 1e-9);
        }
        other => panic!("expected the Zeno error, got {other:?}"),
    }
    assert!(recorder.events.len() > 100);
    assert!(recorder.events.windows(2).all(|pair| pair[0].time <= pair[1].time));
}

/// A system whose guard 1 turns NaN after `nan_guard_after`, and whose reset of
/// guard 0 (a floor at 0) writes NaN when `nan_reset`.
struct Faulty {
    nan_guard_after: f64,
    nan_reset: bool,
}

impl HybridSystem for Faulty {
    fn n_states(&self) -> usize {
        2
    }
    fn n_guards(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], _mode: &Mode, dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = -GRAVITY;
    }
    fn guards(&mut self, t: f64, y: &[f64], _mode: &Mode, g: &mut [f64]) {
        g[0] = y[0];
        g[1] = if t > self.nan_guard_after { f64::NAN } else { 1.0 };
    }
    fn guard_direction(&self, _guard_index: usize, _mode: &Mode) -> Option<Direction> {
        Some(Direction::Falling)
    }
    fn reset(&mut self, _guard_index: usize, _t: f64, y: &mut [f64], mode: &Mode) -> Mode {
        y[1] = if self.nan_reset { f64::NAN } else { -y[1] };
        mode.clone()
    }
}

#[test]
fn non_finite_derivative_names_the_state() {
    // y' = y from 1 reaches 2 at ln 2; beyond 2 the derivative is NaN.
    let mut system = Scalar { derivative: |_t: f64, y: f64| if y > 2.0 { f64::NAN } else { y } };
    let (result, _) = run(&mut system, 1.0, &[1.0], 0, &[], Grid::Empty, &Options::default());
    match result {
        Err(SolveError::NonFiniteDerivative { time, state_index, state, mode }) => {
            assert_eq!((state_index, mode), (0, Mode::from_bits(0)));
            assert!(state[0] > 2.0);
            assert!(time > 2f64.ln() - 0.2 && time < 1.0, "{time}");
        }
        other => panic!("expected a non-finite derivative, got {other:?}"),
    }
}

#[test]
fn non_finite_initial_state_is_reported() {
    let (result, _) = run(
        &mut Oscillator { omega: 1.0 },
        1.0,
        &[1.0, f64::INFINITY],
        0,
        &[],
        Grid::Empty,
        &Options::default(),
    );
    assert!(matches!(result, Err(SolveError::NonFiniteState { state_index: 1, time: 0.0, .. })));
}

#[test]
fn non_finite_guard_names_the_guard() {
    let mut system = Faulty { nan_guard_after: 0.05, nan_reset: false };
    let (result, _) = run(&mut system, 1.0, &[1.0, 0.0], 0, &[], Grid::Empty, &Options::default());
    match result {
        Err(SolveError::NonFiniteGuard { guard_index, time, .. }) => {
            assert_eq!(guard_index, 1);
            assert!(time > 0.05, "{time}");
        }
        other => panic!("expected a non-finite guard, got {other:?}"),
    }
}

#[test]
fn non_finite_reset_names_the_guard_and_state() {
    let mut system = Faulty { nan_guard_after: f64::INFINITY, nan_reset: true };
    let (result, _) = run(&mut system, 1.0, &[0.05, 0.0], 0, &[], Grid::Empty, &Options::default());
    match result {
        Err(SolveError::NonFiniteReset { guard_index, state_index, time, .. }) => {
            assert_eq!((guard_index, state_index), (0, 1));
            assert!((time - (0.1 / GRAVITY).sqrt()).abs() < 1e-12);
        }
        other => panic!("expected a non-finite reset, got {other:?}"),
    }
}

/// `y0' = 1` beside `y1' = 1/(1 − t)²`, which blows up at `t = 1`.
struct BlowUp;

impl HybridSystem for BlowUp {
    fn n_states(&self) -> usize {
        2
    }
    fn n_guards(&self) -> usize {
        0
    }
    fn rhs(&mut self, t: f64, _y: &[f64], _mode: &Mode, dydt: &mut [f64]) {
        dydt[0] = 1.0;
        dydt[1] = 1.0 / ((1.0 - t) * (1.0 - t));
    }
    fn guards(&mut self, _t: f64, _y: &[f64], _mode: &Mode, _g: &mut [f64]) {}
    fn guard_direction(&self, _guard_index: usize, _mode: &Mode) -> Option<Direction> {
        None
    }
    fn reset(&mut self, _guard_index: usize, _t: f64, _y: &mut [f64], mode: &Mode) -> Mode {
        mode.clone()
    }
}

/// Approaching the blow-up (`y1 = 1/(1 − t)`) the steps shrink without bound: the
/// run ends with the underflow error just short of 1, naming state 1.
#[test]
fn step_size_underflow_names_the_state() {
    let (result, _) = run(&mut BlowUp, 2.0, &[0.0, 1.0], 0, &[], Grid::Empty, &Options::default());
    match result {
        Err(SolveError::StepSizeUnderflow { time, step, state_index, .. }) => {
            assert_eq!(state_index, 1);
            assert!(time < 1.0 && time > 1.0 - 1e-6, "{time}");
            assert!(step < 1e-14, "{step:e}");
        }
        other => panic!("expected step-size underflow, got {other:?}"),
    }
}

#[test]
fn step_limit_is_reported() {
    let options = Options { max_steps: 10, ..Options::default() };
    let (result, recorder) =
        run(&mut Oscillator { omega: 10.0 }, 10.0, &[1.0, 0.0], 0, &[], Grid::Empty, &options);
    match result {
        Err(SolveError::TooManySteps { max_steps, time, state, .. }) => {
            assert_eq!(max_steps, 10);
            assert_eq!(recorder.steps.len(), 10);
            assert_eq!(time, recorder.steps[9].1);
            assert_eq!(state.len(), 2);
        }
        other => panic!("expected the step limit, got {other:?}"),
    }
}

#[test]
fn invalid_input_is_rejected_before_any_step() {
    let options = Options::default();
    let check = |y_start: &[f64], t_end: f64, breakpoints: &[f64], grid: Grid<'_>, options: &Options| {
        let (result, recorder) =
            run(&mut Oscillator { omega: 1.0 }, t_end, y_start, 0, breakpoints, grid, options);
        assert!(recorder.steps.is_empty() && recorder.samples.is_empty());
        result.unwrap_err()
    };
    assert_eq!(
        check(&[1.0], 1.0, &[], Grid::Empty, &options),
        SolveError::StateLengthMismatch { expected: 2, found: 1 }
    );
    assert_eq!(
        check(&[1.0, 0.0], -1.0, &[], Grid::Empty, &options),
        SolveError::InvalidTimeSpan { start: 0.0, end: -1.0 }
    );
    assert_eq!(
        check(&[1.0, 0.0], 1.0, &[0.5, 0.4], Grid::Empty, &options),
        SolveError::InvalidBreakpoint { index: 1, time: 0.4 }
    );
    assert!(matches!(
        check(&[1.0, 0.0], 1.0, &[f64::NAN], Grid::Empty, &options),
        SolveError::InvalidBreakpoint { index: 0, .. }
    ));
    assert_eq!(
        check(&[1.0, 0.0], 1.0, &[], Grid::Uniform { start: 0.0, step: 0.1, count: 12 }, &options),
        SolveError::InvalidGridTime { index: 11, time: 11.0 * 0.1 }
    );
    let bad_options = Options { event_time_tolerance: 0.0, ..Options::default() };
    assert_eq!(
        check(&[1.0, 0.0], 1.0, &[], Grid::Empty, &bad_options),
        SolveError::InvalidOption { option: SolverOption::EventTimeTolerance, value: 0.0 }
    );
}

/// One workspace reused across runs and systems gives bit-identical results to a
/// fresh one, and keeps the final state.
#[test]
fn workspace_reuse_is_deterministic() {
    let mut workspace = Workspace::new();
    let grid = Grid::Uniform { start: 0.0, step: 0.01, count: 151 };
    let y_start = SandBag::drop_state(0.05);
    let problem = Problem {
        t_start: 0.0,
        t_end: 1.5,
        y_start: &y_start,
        mode_start: Mode::from_bits(0),
        breakpoints: &[],
        grid,
    };
    let options = Options::with_tolerances(1e-8, 1e-10);
    let mut first = Recorder::default();
    let first_stats =
        integrate(&mut SandBag::paper(), &problem, &options, &mut workspace, &mut first).unwrap();
    let first_final = workspace.final_state().to_vec();
    // A different, smaller system in between.
    let small = Problem { y_start: &[1.0, 0.0], ..problem.clone() };
    integrate(&mut Oscillator { omega: 3.0 }, &small, &options, &mut workspace, &mut Recorder::default())
        .unwrap();
    assert_eq!(workspace.final_state().len(), 2);
    let mut second = Recorder::default();
    let second_stats =
        integrate(&mut SandBag::paper(), &problem, &options, &mut workspace, &mut second).unwrap();
    assert_eq!(first_stats, second_stats);
    assert_eq!(first.samples, second.samples);
    assert_eq!(first.events, second.events);
    assert_eq!(workspace.final_state(), &first_final[..]);
    assert_eq!(workspace.final_time(), 1.5);
    assert_eq!(*workspace.final_mode(), 1);
}

/// A system with no states and one guard on time alone (`g = 0.3 − t`): the run
/// still steps, samples and fires its one event.
struct Clock;

impl HybridSystem for Clock {
    fn n_states(&self) -> usize {
        0
    }
    fn n_guards(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, _y: &[f64], _mode: &Mode, _dydt: &mut [f64]) {}
    fn guards(&mut self, t: f64, _y: &[f64], _mode: &Mode, g: &mut [f64]) {
        g[0] = 0.3 - t;
    }
    fn guard_direction(&self, _guard_index: usize, mode: &Mode) -> Option<Direction> {
        mode.is_empty().then_some(Direction::Falling)
    }
    fn reset(&mut self, _guard_index: usize, _t: f64, _y: &mut [f64], _mode: &Mode) -> Mode {
        Mode::from_bits(1)
    }
}

#[test]
fn a_system_without_states_runs() {
    let grid = Grid::Uniform { start: 0.0, step: 0.25, count: 5 };
    let (result, recorder) = run(&mut Clock, 1.0, &[], 0, &[0.5], grid, &Options::default());
    let stats = result.unwrap();
    assert_eq!(stats.events, 1);
    assert!((recorder.events[0].time - 0.3).abs() <= 1e-12);
    let modes: Vec<Mode> = recorder.samples.iter().map(|sample| sample.2.clone()).collect();
    assert_eq!(modes, [0, 0, 1, 1, 1].map(Mode::from_bits));
}
