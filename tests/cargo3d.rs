//! Issue 18's 3-D cargo (MODEL.md §8) against an independent reference
//! (`cargo3d/reference.rs`: RK4 at 1 µs, plane crossings bisected on the step). First the
//! reference itself against closed forms: a block sliding down an incline at
//! `g (sin θ − μ cos θ)`, the same block held by friction with its bristle at the static
//! deflection, a frictionless particle in a yawing box (the inertial straight line seen from
//! the rotating frame), free fall to the first touchdown, rebounds that end at the rest speed,
//! energy conserved without damping and friction and lost with them. Then `stow`'s compiled
//! 3-D cargo against the reference through the pipeline on both backends
//! (`cargo3d/against_stow.rs`, with the scenario texts and measures in `cargo3d/compare.rs`):
//! the crate sliding into a wall, the crate held by friction, the frictionless particle in the
//! yawing box, and a 3-D sand bag under a driven hull with walls, friction and a lid.

mod against_stow;
mod compare;
mod reference;

use reference::{
    Cargo, Contact, Friction, Kind, Law, Link, Motion, Mount, Output, Plane, Reference, Start, State,
};

/// The gravity of every case here, m/s².
const GRAVITY: f64 = 9.81;

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

/// A mount at the origin whose normal is tilted by `theta` towards hull +y (a side slope).
fn slope(theta: f64) -> Mount {
    Mount::new([0.0; 3], [0.0, theta.sin(), theta.cos()], [1.0, 0.0, 0.0])
}

/// The crate of issue 18 (25 kg on a 2 MN/m, 800 N·s/m floor with friction `friction`).
fn crate_on_floor(friction: Option<Friction>) -> Cargo {
    let mut floor = Contact::new("floor", 0, Plane::Floor, 2e6, 800.0);
    floor.friction = friction;
    Cargo { masses: vec![25.0], contacts: vec![floor], ..Cargo::default() }
}

/// The crate resting on the floor at `(0, 0)` under the normal specific force `normal`, its
/// bristle at `bristle` (tangent components).
fn resting(cargo: &Cargo, normal: f64, bristle: [f64; 2]) -> Start {
    let mut start = Start::drop(cargo, (0.0, 0.0), 0.0);
    start.positions[0][2] = -cargo.masses[0] * normal / cargo.contacts[0].stiffness;
    start.in_contact[0] = true;
    if let Some(first) = start.bristles.first_mut() {
        *first = bristle;
    }
    start
}

fn reference(cargo: Cargo, motion: Motion, start: Start, outputs: Vec<Output>, until: f64) -> Reference {
    Reference { cargo, motion, start, outputs, until, step: 1e-6, sample_times: Vec::new(), rotating: true }
}

/// Sample times every `dt` over `[0, until]`.
fn grid(dt: f64, until: f64) -> Vec<f64> {
    let n = (until / dt).round() as usize;
    (0..=n).map(|k| k as f64 * dt).collect()
}

#[test]
fn the_mount_frame_of_a_side_slope_sees_gravity_down_the_slope() {
    let theta = 15f64.to_radians();
    let frame = Motion::stationary(GRAVITY, slope(theta)).at(0.3);
    let want = [0.0, -GRAVITY * theta.sin(), GRAVITY * theta.cos()];
    for (got, want) in frame.f.iter().zip(want) {
        assert!((got - want).abs() < 1e-15, "{:?}", frame.f);
    }
    assert_eq!((frame.omega, frame.alpha), ([0.0; 3], [0.0; 3]));
    // A tilted forward direction keeps only its part across the normal.
    let mount = Mount::new([0.0; 3], [0.0, 0.0, 2.0], [1.0, 1.0, 5.0]);
    let s = 0.5f64.sqrt();
    assert!(mount.axes[0].iter().zip([s, s, 0.0]).all(|(a, b)| (a - b).abs() < 1e-15), "{:?}", mount.axes);
    assert!(mount.axes[1].iter().zip([-s, s, 0.0]).all(|(a, b)| (a - b).abs() < 1e-15), "{:?}", mount.axes);
}

#[test]
fn a_dropped_block_touches_the_tilted_floor_when_its_free_fall_says() {
    // Free in B: z̈ = −g cos θ, ÿ = +g sin θ, so the floor is reached at √(2h / (g cos θ)),
    // with y = h tan θ. No lumped mass: the touchdown changes no velocity.
    let theta = 15f64.to_radians();
    let cargo = crate_on_floor(None);
    let start = Start::drop(&cargo, (0.0, 0.0), 5e-3);
    let outputs = vec![Output::Position(0, 1)];
    let mut run = reference(cargo, Motion::stationary(GRAVITY, slope(theta)), start, outputs, 0.04);
    let fall = (2.0 * 5e-3 / (GRAVITY * theta.cos())).sqrt();
    run.sample_times = vec![fall];
    let solution = run.solve();
    let first = &solution.events[0];
    assert_eq!(first.kind, Kind::Touchdown);
    assert!(relative(first.time, fall) < 1e-13, "{} against {fall}", first.time);
    assert!(relative(first.velocity.0, -GRAVITY * theta.cos() * fall) < 1e-12, "{first:?}");
    assert_eq!(first.velocity.0, first.velocity.1);
    let y = solution.samples[0].1.y[1];
    assert!(relative(y, 5e-3 * theta.tan()) < 1e-12, "{y}");
}

#[test]
fn a_block_on_an_incline_slides_at_g_sin_minus_mu_cos() {
    // μ = 0.2 < tan 15°: once the bristle is at z_max (after a few mm of sliding) the
    // friction is Coulomb's, μ m g cos θ, and y is a parabola: its second difference over
    // 0.5 s steps is the acceleration exactly.
    let (theta, mu) = (15f64.to_radians(), 0.2);
    let cargo = crate_on_floor(Some(Friction::coulomb(mu, 1e-3)));
    let start = resting(&cargo, GRAVITY * theta.cos(), [0.0; 2]);
    let outputs = vec![Output::Friction(0), Output::Bristle(0, 1)];
    let mut run = reference(cargo, Motion::stationary(GRAVITY, slope(theta)), start, outputs, 1.5);
    run.sample_times = vec![0.5, 1.0, 1.5];
    let solution = run.solve();
    assert!(solution.events.is_empty(), "{:?}", solution.events);
    let y: Vec<f64> = solution.samples.iter().map(|(_, s)| s.y[1]).collect();
    let measured = (y[2] - 2.0 * y[1] + y[0]) / 0.25;
    let closed = GRAVITY * (theta.sin() - mu * theta.cos());
    assert!(relative(measured, closed) < 1e-9, "{measured} against {closed}");
    let end = &solution.end;
    let sliding = run.output(&Output::Friction(0), &end.y, &end.in_contact);
    assert!(relative(sliding, mu * 25.0 * GRAVITY * theta.cos()) < 1e-12, "{sliding}");
    assert!(relative(run.output(&Output::Bristle(0, 1), &end.y, &end.in_contact), 1e-3) < 1e-12);
    // Never above μ F_n, never a bristle past z_max (beyond rounding).
    assert!(solution.extremes[0].max.1 <= mu * 25.0 * GRAVITY * theta.cos() * (1.0 + 1e-12));
    assert!(solution.extremes[1].max.1 <= 1e-3 * (1.0 + 1e-12), "{:?}", solution.extremes[1]);
    eprintln!("sliding: a = {measured} m/s² against {closed}, {} steps", solution.steps);
}

#[test]
fn a_block_held_by_friction_settles_at_the_static_bristle_deflection() {
    // μ = 0.4 > tan 15°. From a bristle at 0 the block springs down the slope on the bristle
    // (stiffness μ F_n / z_max, damped by τ = 20 ms: ζ ≈ 0.5) to z_b = m g sin θ z_max /
    // (μ F_n) = z_max tan θ / μ, 0.67 z_max. It stays below z_ba all the way, so the bristle
    // is a pure spring and the displacement is the bristle's deflection itself.
    let (theta, mu) = (15f64.to_radians(), 0.4);
    let friction = Friction { tau: 0.02, ..Friction::coulomb(mu, 1e-3) };
    let cargo = crate_on_floor(Some(friction));
    let start = resting(&cargo, GRAVITY * theta.cos(), [0.0; 2]);
    let outputs = vec![Output::Position(0, 1), Output::Bristle(0, 1), Output::Friction(0)];
    let mut run = reference(cargo.clone(), Motion::stationary(GRAVITY, slope(theta)), start, outputs, 3.0);
    run.sample_times = grid(0.01, 3.0);
    let solution = run.solve();
    assert!(solution.events.is_empty(), "{:?}", solution.events);
    let static_deflection = 1e-3 * theta.tan() / mu;
    let (y, bristle) = (solution.extremes[0], solution.extremes[1]);
    assert!(y.max.1 < 1e-3 && y.min.1 > -1e-12, "{y:?}");
    assert!(bristle.max.1 < 0.9e-3 && bristle.max.1 > static_deflection, "{bristle:?}");
    for (_, s) in &solution.samples {
        assert!((s.y[1] - s.y[7]).abs() < 1e-15, "y {} against the bristle {}", s.y[1], s.y[7]);
        assert!(s.y[0] == 0.0 && s.y[6] == 0.0, "nothing moves across the slope");
    }
    let end = &solution.end;
    assert!(relative(end.y[7], static_deflection) < 1e-9, "{} against {static_deflection}", end.y[7]);
    let held = run.output(&Output::Friction(0), &end.y, &end.in_contact);
    assert!(relative(held, 25.0 * GRAVITY * theta.sin()) < 1e-9, "{held}");
    // Started at that deflection (MODEL.md §8's settled start), nothing moves at all.
    let start = resting(&cargo, GRAVITY * theta.cos(), [0.0, static_deflection]);
    let run =
        reference(cargo, Motion::stationary(GRAVITY, slope(theta)), start, vec![Output::Friction(0)], 0.5);
    let solution = run.solve();
    assert!(
        solution.end.y.iter().zip(&run.initial().y).all(|(a, b)| (a - b).abs() < 1e-14),
        "{:?}",
        solution.end
    );
    let held = solution.extremes[0];
    assert!(relative(held.max.1, 25.0 * GRAVITY * theta.sin()) < 1e-12, "{held:?}");
    assert!(relative(held.min.1, 25.0 * GRAVITY * theta.sin()) < 1e-12, "{held:?}");
}

#[test]
fn a_frictionless_particle_in_a_yawing_box_moves_on_the_inertial_straight_line() {
    // f_B = (0, 0, g), ω_B = (0, 0, Ω): ẍ = Ω² x + 2Ω ẏ, ÿ = Ω² y − 2Ω ẋ, solved by the
    // inertial straight line r0 + (v0 + Ω ẑ × r0) t seen from the frame: rotated by −Ωt.
    let omega = 2.0;
    let cargo = Cargo {
        masses: vec![2.0],
        contacts: vec![Contact::new("floor", 0, Plane::Floor, 1e6, 200.0)],
        ..Cargo::default()
    };
    let mut start = resting(&cargo, GRAVITY, [0.0; 2]);
    let (r0, v0) = ([0.05, 0.02], [0.1, -0.05]);
    start.positions[0][..2].copy_from_slice(&r0);
    start.velocities[0][..2].copy_from_slice(&v0);
    let z0 = start.positions[0][2];
    let motion = Motion::constant([0.0, 0.0, GRAVITY], [0.0, 0.0, omega], [0.0; 3]);
    let mut run = reference(cargo, motion, start, vec![], 1.0);
    run.sample_times = grid(0.05, 1.0);
    let solution = run.solve();
    assert!(solution.events.is_empty());
    let inertial = [v0[0] - omega * r0[1], v0[1] + omega * r0[0]];
    for (t, state) in &solution.samples {
        let p = [r0[0] + inertial[0] * t, r0[1] + inertial[1] * t];
        let (s, c) = (omega * t).sin_cos();
        let want = [c * p[0] + s * p[1], -s * p[0] + c * p[1]];
        let r = run.position(&state.y, 0);
        assert!(
            (r[0] - want[0]).abs() < 1e-12 && (r[1] - want[1]).abs() < 1e-12,
            "{t}: {r:?} against {want:?}"
        );
        assert!((r[2] - z0).abs() < 1e-14, "{t}: z {} against {z0}", r[2]);
    }
}

#[test]
fn rebounds_off_a_lumped_floor_fly_ballistically_until_the_rest_speed_ends_them() {
    // m = 1 kg on a floor lumping m_s = 4 kg, e = 0.5: each impact sends the particle back
    // up at (e m_s − m)/(m + m_s) = 0.2 of its speed, with a lift-off at the same instant;
    // the flights are free falls, so the impact times are exact sums. The first impact whose
    // rebound would be slower than the rest speed (e |v| < 1 mm/s) is plastic and stays.
    // The contact's damping (overdamped on 5 kg) keeps the last, plastic impact's particle on
    // the floor.
    let mut floor = Contact::new("floor", 0, Plane::Floor, 1e5, 2000.0);
    (floor.shelf_mass, floor.restitution) = (4.0, 0.5);
    let cargo = Cargo { masses: vec![1.0], contacts: vec![floor], ..Cargo::default() };
    let start = Start::drop(&cargo, (0.0, 0.0), 0.05);
    let run = reference(cargo, Motion::stationary(GRAVITY, slope(0.0)), start, vec![], 0.3);
    let solution = run.solve();
    let (mut t, mut v) = ((2.0 * 0.05 / GRAVITY).sqrt(), -(2.0 * 0.05 * GRAVITY).sqrt());
    let mut expected = Vec::new();
    while 0.5 * v.abs() >= 1e-3 {
        expected.push((t, v, Kind::Touchdown));
        expected.push((t, -0.2 * v, Kind::LiftOff));
        t += 2.0 * 0.2 * v.abs() / GRAVITY;
        v *= 0.2;
    }
    expected.push((t, v, Kind::Touchdown));
    let got: Vec<Kind> = solution.events.iter().map(|e| e.kind).collect();
    assert_eq!(got, expected.iter().map(|e| e.2).collect::<Vec<_>>(), "{:?}", solution.events);
    for (event, (time, before, _)) in solution.events.iter().zip(&expected) {
        assert!((event.time - time).abs() < 1e-13, "{event:?} against {time}");
        assert!((event.velocity.0 - before).abs() < 1e-12, "{event:?} against {before}");
    }
    let last = solution.events.last().expect("events");
    assert!((last.velocity.1 - 0.2 * last.velocity.0).abs() < 1e-15, "plastic: {last:?}");
}

/// Two particles (a lateral spring unlike the axial one) in a box with walls and a lid,
/// thrown across it by a constant lateral specific force; `damping` on every contact and a
/// damper between them.
fn pair_in_a_box(damping: f64, friction: Option<Friction>) -> Reference {
    let mut contacts = Vec::new();
    for (p, name) in [(0, "a"), (1, "b")] {
        let mut floor = Contact::new(&format!("{name}.floor"), p, Plane::Floor, 1e6, damping);
        floor.friction = friction;
        contacts.push(floor);
        contacts.extend(Contact::walls(
            &format!("{name}.sides"),
            p,
            (-0.05, 0.05),
            (-0.04, 0.04),
            1e6,
            damping,
        ));
        contacts.push(Contact::new(&format!("{name}.top"), p, Plane::Lid(0.01), 1e6, damping));
    }
    let cargo = Cargo {
        masses: vec![3.0, 2.0],
        springs: vec![Link { a: 0, b: 1, axial: 5e4, lateral: 2e4 }],
        dampers: vec![Link { a: 0, b: 1, axial: damping / 10.0, lateral: damping / 20.0 }],
        contacts,
    };
    let mut start = Start::drop(&cargo, (0.01, -0.005), 5e-3);
    start.velocities = vec![[0.3, 0.2, 0.6], [-0.2, 0.3, 0.1]];
    start.positions[1] = [-0.01, 0.01, 2e-3];
    let motion = Motion::constant([1.5, -2.0, GRAVITY], [0.0; 3], [0.0; 3]);
    let mut run = reference(cargo, motion, start, vec![], 0.5);
    run.sample_times = grid(1e-3, 0.5);
    run
}

/// The bristles' stored energy `½ (μ F_n / z_max) |z_b|²`, each at its contact's present
/// normal force.
fn bristle_energy(run: &Reference, state: &State) -> f64 {
    let mut total = 0.0;
    for (c, contact) in run.cargo.contacts.iter().enumerate() {
        if let Some(friction) = contact.friction {
            let normal = run.contact_forces(&state.y, &state.in_contact, c).0.max(0.0);
            let z = [
                run.output(&Output::Bristle(c, 0), &state.y, &state.in_contact),
                run.output(&Output::Bristle(c, 1), &state.y, &state.in_contact),
            ];
            total += 0.5 * friction.mu * normal / friction.presliding * (z[0] * z[0] + z[1] * z[1]);
        }
    }
    total
}

#[test]
fn energy_is_conserved_without_damping_and_friction_through_walls_lid_and_floor() {
    // Undamped, the three force laws are one: −k g in contact. Each must conserve the energy,
    // and all three must run the same.
    let mut ends = Vec::new();
    for law in [Law::CompressionOnly, Law::Clipped, Law::Linear] {
        let mut run = pair_in_a_box(0.0, None);
        run.cargo.contacts.iter_mut().for_each(|c| c.law = law);
        let solution = run.solve();
        let touched: std::collections::BTreeSet<&str> = solution
            .events
            .iter()
            .map(|e| run.cargo.contacts[e.contact].name.split('.').nth(1).unwrap_or(""))
            .collect();
        assert!(solution.events.len() > 20 && touched.len() == 3, "{touched:?}: {:?}", solution.events.len());
        let start = run.energy(&run.initial());
        let scale = 5.0 * GRAVITY * 0.01;
        let mut drift: f64 = 0.0;
        for (t, state) in &solution.samples {
            drift = drift.max((run.energy(state) - start).abs() / scale);
            assert!(drift < 1e-10, "{law:?} at {t} s: {} J against {start} J", run.energy(state));
        }
        eprintln!(
            "conservative pair, {law:?}: {} events, {} steps, drift {drift:e}",
            solution.events.len(),
            solution.steps
        );
        ends.push(solution.end.y);
    }
    assert!(ends.iter().all(|y| y == &ends[0]), "the laws differ undamped");
}

/// The crate sliding off at 0.5 m/s along x on a level floor with μ = 0.3 and bristle damping
/// `tau`, from rest on the floor at its static compression (so `F_n` stays `m g`), for 1.5 s.
fn level_slide(tau: f64) -> Reference {
    let cargo = crate_on_floor(Some(Friction { tau, ..Friction::coulomb(0.3, 1e-3) }));
    let mut start = resting(&cargo, GRAVITY, [0.0; 2]);
    start.velocities[0][0] = 0.5;
    let mut run =
        reference(cargo, Motion::stationary(GRAVITY, slope(0.0)), start, vec![Output::Position(0, 0)], 1.5);
    run.sample_times = grid(1e-3, 1.5);
    run
}

#[test]
fn energy_only_decreases_with_damping_and_with_friction() {
    // Damping: the pair in the box with every contact and the pair's damper damped. Friction:
    // the level slide, whose normal force is constant, so the bristle's `½ (μ F_n / z_max)
    // |z_b|²` is a potential and the total can only fall (undamped bristle: it rings after the
    // stop, flowing plastically past z_ba; damped: it settles).
    let cases = [
        (pair_in_a_box(300.0, None), 5.0 * GRAVITY * 0.01),
        (level_slide(0.0), 3.0),
        (level_slide(0.02), 3.0),
    ];
    for (run, scale) in cases {
        let solution = run.solve();
        let energy = |s: &State| run.energy(s) + bristle_energy(&run, s);
        let mut previous = energy(&run.initial());
        let first = previous;
        for (t, state) in &solution.samples {
            let now = energy(state);
            assert!(now <= previous + 1e-12 * scale, "at {t} s: {now} J after {previous} J");
            previous = now;
        }
        assert!(previous < first - 0.1 * scale, "{previous} J from {first} J");
    }
}

#[test]
fn a_block_sliding_on_a_level_floor_stops_after_its_coulomb_distance() {
    // v0 = 0.5 m/s along x on a level floor, μ = 0.3: it decelerates at μ g once the bristle
    // is at z_max (less before, over its first z_max), so it turns between v0² / (2 μ g) and
    // that plus z_max; the loaded bristle then springs it back (τ = 20 ms: ζ ≈ 0.5, no
    // plastic flow the other way) to rest where the bristle is relaxed, z_max further back.
    let run = level_slide(0.02);
    let solution = run.solve();
    let coulomb = 0.25 / (2.0 * 0.3 * GRAVITY);
    let reached = solution.extremes[0].max.1;
    assert!(reached > coulomb && reached < coulomb + 1e-3, "{reached} against {coulomb}");
    let end = &solution.end.y;
    assert!((end[0] - (reached - 1e-3)).abs() < 1e-5, "{end:?}");
    assert!(end[3].abs() < 1e-6 && end[6].abs() < 1e-6, "at rest, the bristle relaxed: {end:?}");
}
