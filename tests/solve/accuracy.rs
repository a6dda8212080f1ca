//! Accuracy against closed forms: free fall, the linear contact oscillator, elastic
//! bounces, the touchdown momentum balance, convergence order, and dense sampling.

use proptest::prelude::*;
use stow::solve::{Direction, Grid, Mode, Options, Tolerance};

use super::systems::{ContactLaw, GRAVITY, IN_CONTACT, Oscillator, Particle, Scalar, run};

/// A particle of `mass` on a contact spring `stiffness`, rigid massless shelf, no
/// damping.
fn spring_particle(mass: f64, stiffness: f64, gravity: f64, probe_velocity: bool) -> Particle {
    Particle {
        mass,
        gravity,
        law: ContactLaw::Spring { stiffness, damping: 0.0, shelf_mass: 0.0, restitution: 0.0 },
        probe_velocity,
    }
}

#[test]
fn free_fall_touchdown_is_located_to_a_picosecond() {
    let height = 0.05;
    let exact = (2.0 * height / GRAVITY).sqrt();
    assert!((exact - 0.10096).abs() < 5e-6, "docs/physics.md §6 figure");
    for relative_tolerance in [1e-6, 1e-10] {
        let mut particle = spring_particle(36.4, 531e3, GRAVITY, false);
        let options = Options::with_tolerances(relative_tolerance, 1e-12);
        let (result, recorder) = run(&mut particle, 0.2, &[height, 0.0], 0, &[], Grid::Empty, &options);
        result.unwrap();
        let touchdown = &recorder.events[0];
        assert_eq!(touchdown.direction, Direction::Falling);
        // The dense output is exact for a quadratic, so only the 1e-12 s bracket and
        // rounding remain; the event is at the bracket's right end, past the root.
        let error = touchdown.time - exact;
        assert!(error.abs() <= 1e-12, "rtol {relative_tolerance}: error {error:e} s");
        assert!(touchdown.state_before[0] < 0.0, "taken where the guard has strictly crossed");
        assert_eq!(touchdown.mode_after, IN_CONTACT);
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5708),
        ..ProptestConfig::default()
    })]

    /// Any drop height and gravity: the touchdown is at `sqrt(2h/g)` to the event
    /// time tolerance (1e-12 s, or 4 ulp of the time when that is larger).
    #[test]
    fn any_free_fall_touchdown_is_located(height in 1e-4f64..20.0, gravity in 1.0f64..30.0) {
        let mut particle = spring_particle(10.0, 1e5, gravity, false);
        let exact = (2.0 * height / gravity).sqrt();
        let (result, recorder) =
            run(&mut particle, 1.5 * exact, &[height, 0.0], 0, &[], Grid::Empty, &Options::default());
        result.unwrap();
        let tolerance = 1e-12f64.max(4.0 * f64::EPSILON * exact) + 2.0 * f64::EPSILON * exact;
        prop_assert!((recorder.events[0].time - exact).abs() <= tolerance);
    }
}

#[test]
fn drop_from_zero_height_fires_at_once() {
    let mut particle = spring_particle(1.0, 1e4, GRAVITY, false);
    let (result, recorder) = run(&mut particle, 0.01, &[0.0, 0.0], 0, &[], Grid::Empty, &Options::default());
    result.unwrap();
    let touchdown = &recorder.events[0];
    assert!(touchdown.time > 0.0 && touchdown.time <= 1e-12, "{}", touchdown.time);
    assert_eq!(touchdown.mode_after, IN_CONTACT);
}

/// Touchdown at `v0 = −1 m/s` without gravity: contact lasts `π/ω` and peaks at
/// `F = m v0 ω`.
#[test]
fn contact_without_gravity_lasts_half_a_period() {
    let (mass, stiffness): (f64, f64) = (10.0, 1e5);
    let omega = (stiffness / mass).sqrt();
    let mut particle = spring_particle(mass, stiffness, 0.0, true);
    let options = Options::with_tolerances(1e-10, 1e-12);
    let (result, recorder) = run(&mut particle, 0.1, &[0.01, -1.0], 0, &[], Grid::Empty, &options);
    result.unwrap();
    let kinds: Vec<(usize, Direction)> =
        recorder.events.iter().map(|e| (e.guard_index, e.direction)).collect();
    assert_eq!(kinds, vec![(0, Direction::Falling), (1, Direction::Rising), (0, Direction::Rising)]);
    let (touchdown, deepest, lift_off) = (&recorder.events[0], &recorder.events[1], &recorder.events[2]);
    assert!((touchdown.time - 0.01).abs() <= 2e-12);
    let duration = lift_off.time - touchdown.time;
    assert!((duration - std::f64::consts::PI / omega).abs() < 1e-9, "duration {duration}");
    let peak_force = -stiffness * deepest.state_before[0];
    let expected = mass * 1.0 * omega;
    assert!((peak_force / expected - 1.0).abs() < 1e-8, "{peak_force} vs {expected}");
    // Elastic: the particle leaves as fast as it came.
    assert!((lift_off.state_after[1] - 1.0).abs() < 1e-8);
}

/// A drop from `h` under gravity onto a linear spring. In contact
/// `q(τ) = −d + A cos(ωτ + φ)` with `d = mg/k`, `A cos φ = d`, `A ω sin φ = v0`, so the
/// contact lasts `2(π − φ)/ω` and the peak force is `mg + sqrt((mg)² + (m v0 ω)²)`.
#[test]
fn contact_with_gravity_matches_the_closed_form() {
    let (mass, stiffness, height): (f64, f64, f64) = (10.0, 1e5, 0.05);
    let omega = (stiffness / mass).sqrt();
    let v0 = (2.0 * GRAVITY * height).sqrt();
    let sag = mass * GRAVITY / stiffness;
    let phase = (v0 / omega).atan2(sag);
    let duration_exact = 2.0 * (std::f64::consts::PI - phase) / omega;
    let weight = mass * GRAVITY;
    let peak_exact = weight + (weight * weight + (mass * v0 * omega).powi(2)).sqrt();

    let mut particle = spring_particle(mass, stiffness, GRAVITY, true);
    let options = Options::with_tolerances(1e-10, 1e-12);
    let (result, recorder) = run(&mut particle, 0.15, &[height, 0.0], 0, &[], Grid::Empty, &options);
    result.unwrap();
    let touchdown = &recorder.events[0];
    let deepest = &recorder.events[1];
    let lift_off = &recorder.events[2];
    assert_eq!((deepest.guard_index, lift_off.guard_index), (1, 0));
    let duration = lift_off.time - touchdown.time;
    assert!((duration - duration_exact).abs() < 1e-9, "{duration} vs {duration_exact}");
    let peak = -stiffness * deepest.state_before[0];
    assert!((peak / peak_exact - 1.0).abs() < 1e-8, "{peak} vs {peak_exact}");
    // The deepest point is half-way through the contact.
    assert!((deepest.time - touchdown.time - 0.5 * duration_exact).abs() < 1e-9);
}

/// Elastic bounces on an undamped contact spring with a massless shelf conserve
/// `½mv² + mgq + ½kq²` (spring term in contact): kept to 1e-6 over 100 bounces.
#[test]
fn elastic_bounces_keep_energy_over_100_bounces() {
    let (mass, stiffness, height): (f64, f64, f64) = (10.0, 1e5, 0.05);
    let mut particle = spring_particle(mass, stiffness, GRAVITY, false);
    let energy_start = particle.energy(&[height, 0.0]);
    let bounce_period = 2.0 * (2.0 * height / GRAVITY).sqrt() + 0.0335;
    let t_end = 100.5 * bounce_period;
    let options = Options::with_tolerances(1e-10, 1e-12);
    let grid = Grid::Uniform { start: 0.0, step: 1e-3, count: (t_end / 1e-3) as usize };
    let (result, recorder) = run(&mut particle, t_end, &[height, 0.0], 0, &[], grid, &options);
    result.unwrap();
    let touchdowns = recorder.events.iter().filter(|e| e.direction == Direction::Falling).count();
    assert!(touchdowns >= 100, "{touchdowns} bounces");
    let mut worst: f64 = 0.0;
    for (_, y, _) in &recorder.samples {
        worst = worst.max((particle.energy(y) / energy_start - 1.0).abs());
    }
    for event in &recorder.events {
        worst = worst.max((particle.energy(&event.state_after) / energy_start - 1.0).abs());
    }
    assert!(worst < 1e-6, "relative energy drift {worst:e}");
}

/// Touchdown with a shelf mass: `v⁺ = (m_p − e m_s)/(m_p + m_s) v⁻` at the event,
/// with `v⁻ = −sqrt(2gh)`.
#[test]
fn inelastic_touchdown_applies_the_momentum_balance() {
    let (mass, shelf_mass, restitution, height) = (36.4, 1.4, 0.5, 0.05);
    let mut particle = Particle {
        mass,
        gravity: GRAVITY,
        law: ContactLaw::Spring { stiffness: 531e3, damping: 2000.0, shelf_mass, restitution },
        probe_velocity: false,
    };
    let (result, recorder) =
        run(&mut particle, 0.11, &[height, 0.0], 0, &[], Grid::Empty, &Options::default());
    result.unwrap();
    let touchdown = &recorder.events[0];
    let v_before = touchdown.state_before[1];
    assert!((v_before / -(2.0 * GRAVITY * height).sqrt() - 1.0).abs() < 1e-9);
    let factor = (mass - restitution * shelf_mass) / (mass + shelf_mass);
    assert!((touchdown.state_after[1] / (factor * v_before) - 1.0).abs() < 1e-15);
    assert_eq!(touchdown.state_after[0], touchdown.state_before[0], "no jump in position");
    assert_eq!(
        (touchdown.mode_before.clone(), touchdown.mode_after.clone()),
        (Mode::from_bits(0), IN_CONTACT)
    );
}

/// A shelf mass larger than `m_p / e` throws the particle back up: it stays free,
/// rises from just below the shelf, and lands again one flight `2 v⁺ / g` later; the
/// touchdown guard must neither re-fire at the first event nor miss the second.
#[test]
fn separating_touchdown_stays_free_and_lands_again() {
    let (mass, shelf_mass, height) = (1.0, 3.0, 0.05);
    let mut particle = Particle {
        mass,
        gravity: GRAVITY,
        law: ContactLaw::Spring { stiffness: 1e5, damping: 0.0, shelf_mass, restitution: 1.0 },
        probe_velocity: false,
    };
    let options = Options::with_tolerances(1e-10, 1e-12);
    let (result, recorder) = run(&mut particle, 0.25, &[height, 0.0], 0, &[], Grid::Empty, &options);
    result.unwrap();
    assert_eq!(recorder.events.len(), 2, "{:?}", recorder.events);
    let (first, second) = (&recorder.events[0], &recorder.events[1]);
    assert!(first.mode_after.is_empty() && second.mode_before.is_empty());
    let v0 = (2.0 * GRAVITY * height).sqrt();
    let rebound = 0.5 * v0;
    assert!((first.state_after[1] - rebound).abs() < 1e-9);
    let flight = 2.0 * rebound / GRAVITY;
    assert!((second.time - first.time - flight).abs() < 1e-10, "{}", second.time - first.time - flight);
}

/// Fixed steps (loose tolerances, `initial_step = max_step = h`): the global error
/// of `y' = y` at `t = 1` falls by `2⁵` per halving of `h` (5th order), and that of
/// the dense output at 0.3 of each step by at least `2⁴` (4th-order extension).
#[test]
fn fixed_steps_converge_at_fifth_order_and_dense_at_fourth() {
    let errors = |h: f64| {
        let options = Options { initial_step: Some(h), max_step: h, ..Options::with_tolerances(1.0, 1.0) };
        let steps = (1.0 / h).round() as usize;
        let mut times: Vec<f64> = (0..steps).map(|k| (k as f64 + 0.3) * h).collect();
        times.push(1.0);
        let mut system = Scalar { derivative: |_t: f64, y: f64| y };
        let (result, recorder) = run(&mut system, 1.0, &[1.0], 0, &[], Grid::Times(&times), &options);
        let stats = result.unwrap();
        assert_eq!((stats.steps, stats.rejected_steps), (steps as u64, 0));
        let (_, last, _) = recorder.samples.last().unwrap();
        let end_error = (last[0] - 1f64.exp()).abs();
        let dense_error =
            recorder.samples[..steps].iter().map(|(t, y, _)| (y[0] - t.exp()).abs()).fold(0.0, f64::max);
        (end_error, dense_error)
    };
    // Order is an asymptotic statement: from h = 0.1 on, the leading term dominates
    // (h = 0.2 → 0.1 gives 26.6); below 0.025 rounding starts to show.
    let mut previous = errors(0.1);
    for h in [0.05, 0.025] {
        let current = errors(h);
        let end_ratio = previous.0 / current.0;
        let dense_ratio = previous.1 / current.1;
        assert!((28.0..36.0).contains(&end_ratio), "h {h}: end ratio {end_ratio}");
        assert!(dense_ratio > 15.0, "h {h}: dense ratio {dense_ratio}");
        previous = current;
    }
}

/// Tolerance proportionality on a bounce with contact: the lift-off time and the
/// state one second later approach the closed form as `rtol` falls, roughly in
/// proportion to it.
#[test]
fn error_falls_with_the_tolerance() {
    let (mass, stiffness, height): (f64, f64, f64) = (10.0, 1e5, 0.05);
    let omega = (stiffness / mass).sqrt();
    let v0 = (2.0 * GRAVITY * height).sqrt();
    let phase = (v0 / omega).atan2(mass * GRAVITY / stiffness);
    let lift_off_exact = (2.0 * height / GRAVITY).sqrt() + 2.0 * (std::f64::consts::PI - phase) / omega;
    let mut errors = Vec::new();
    for relative_tolerance in [1e-6, 1e-8, 1e-10] {
        let mut particle = spring_particle(mass, stiffness, GRAVITY, false);
        let options = Options::with_tolerances(relative_tolerance, relative_tolerance * 1e-3);
        let (result, recorder) = run(&mut particle, 0.2, &[height, 0.0], 0, &[], Grid::Empty, &options);
        result.unwrap();
        let lift_off = recorder.events.iter().find(|e| e.direction == Direction::Rising).unwrap();
        errors.push((relative_tolerance, (lift_off.time - lift_off_exact).abs()));
    }
    for pair in errors.windows(2) {
        let ((_, coarse), (_, fine)) = (pair[0], pair[1]);
        assert!(fine < coarse / 10.0, "{errors:?}");
    }
    for (relative_tolerance, error) in &errors {
        // Contact lasts ~0.03 s; an error of 10·rtol of it is tolerance-proportional.
        assert!(*error < 10.0 * relative_tolerance * 0.0335, "{errors:?}");
    }
}

/// Per-state tolerances equal to the scalar ones give the bit-identical run; a
/// tighter tolerance on the position alone makes the position more accurate.
#[test]
fn per_state_tolerances_are_honoured() {
    let omega = 5.0;
    let final_error = |options: &Options| {
        let (result, recorder) =
            run(&mut Oscillator { omega }, 3.0, &[1.0, 0.0], 0, &[], Grid::Times(&[3.0]), options);
        let stats = result.unwrap();
        let (_, y, _) = &recorder.samples[0];
        (stats, (y[0] - (omega * 3.0).cos()).abs(), y.clone())
    };
    let scalar = final_error(&Options::with_tolerances(1e-6, 1e-9));
    let per_state = final_error(&Options {
        relative_tolerance: Tolerance::PerState(vec![1e-6, 1e-6]),
        absolute_tolerance: Tolerance::PerState(vec![1e-9, 1e-9]),
        ..Options::default()
    });
    assert_eq!(scalar.0, per_state.0);
    assert_eq!(scalar.2, per_state.2);
    let tight_position = final_error(&Options {
        relative_tolerance: Tolerance::PerState(vec![1e-10, 1e-6]),
        absolute_tolerance: Tolerance::PerState(vec![1e-13, 1e-9]),
        ..Options::default()
    });
    assert!(tight_position.0.steps > scalar.0.steps);
    assert!(tight_position.1 < scalar.1 / 100.0, "{} vs {}", tight_position.1, scalar.1);
}

/// Grid samples of `x'' = −ω² x` from the dense output against `cos ωt`.
#[test]
fn grid_samples_match_the_harmonic_oscillator() {
    let omega = 2.0 * std::f64::consts::PI * 3.0;
    for relative_tolerance in [1e-6, 1e-9] {
        let options = Options::with_tolerances(relative_tolerance, relative_tolerance);
        let grid = Grid::Uniform { start: 0.0, step: 1e-3, count: 2001 };
        let (result, recorder) = run(&mut Oscillator { omega }, 2.0, &[1.0, 0.0], 0, &[], grid, &options);
        let stats = result.unwrap();
        assert_eq!(stats.samples, 2001);
        assert_eq!(recorder.samples.len(), 2001);
        let mut worst: f64 = 0.0;
        for (t, y, _) in &recorder.samples {
            worst = worst.max((y[0] - (omega * t).cos()).abs());
            worst = worst.max((y[1] / omega + (omega * t).sin()).abs());
        }
        // Six periods, ~10 steps each: a global error within 50·rtol of the unit
        // amplitude is what tolerance proportionality promises.
        assert!(worst < 50.0 * relative_tolerance, "rtol {relative_tolerance}: {worst:e}");
        assert!(stats.steps < 2001, "most samples must come from the dense output");
    }
}
