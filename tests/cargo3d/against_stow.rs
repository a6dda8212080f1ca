//! `stow`'s compiled 3-D cargo against the reference: each scenario is written as text
//! (`compare.rs`), run through the pipeline on both backends at rtol 1e-10, atol 1e-12, and the
//! same case run by the reference, sampled on the run's 1 kHz grid. The crate sliding down a
//! side slope into a wall, the same crate held by friction from the settled start, a
//! frictionless puck in a yawing box, and a 3-D sand bag under a driven hull (lateral and
//! vertical specific force, roll, pitch and yaw) with walls, floor friction and a lid. The
//! reference's own convergence and the sand bag case's dependence on every term are checked
//! here too, so an agreement cannot come from a term neither side has.

use super::compare::{self, Agreement, Compared, HullRows, Measure};
use super::reference::{Cargo, Contact, Friction, Link, Motion, Mount, Output, Plane, Reference, Start};
use super::{GRAVITY, crate_on_floor, grid, reference, relative, resting, slope};

/// The crate of the scenarios: floor with friction `mu` and bristle damping `tau`, the four
/// walls (x ±0.3 m, y ±0.2 m) and the lid at 0.25 m.
fn crate_in_box(mu: f64, tau: f64) -> Cargo {
    let mut cargo = crate_on_floor(Some(Friction { tau, ..Friction::coulomb(mu, 1e-3) }));
    cargo.contacts.extend(Contact::walls("sides", 0, (-0.3, 0.3), (-0.2, 0.2), 5e6, 800.0));
    cargo.contacts.push(Contact::new("top", 0, Plane::Lid(0.25), 5e6, 0.0));
    cargo
}

/// The outputs every crate scenario has, by stow's name, with what the reference computes.
fn crate_outputs(run: &Reference) -> Compared {
    let sides: Vec<usize> =
        ["x_lo", "x_hi", "y_lo", "y_hi"].iter().map(|s| run.contact(&format!("sides.{s}"))).collect();
    vec![
        ("x", Output::Position(0, 0), Measure::Samples),
        ("y", Output::Position(0, 1), Measure::Samples),
        ("z", Output::Position(0, 2), Measure::Samples),
        ("vy", Output::Velocity(0, 1), Measure::Velocity),
        ("floor", Output::Force(vec![0]), Measure::Peak),
        ("friction", Output::Friction(0), Measure::Peak),
        ("wall", Output::Force(sides), Measure::Peak),
        ("wall_y", Output::Force(vec![run.contact("sides.y_hi")]), Measure::Peak),
    ]
}

/// Runs `text` (with `files` beside it) on both backends and holds each to the reference;
/// returns the runs.
fn compare(
    what: &str,
    text: String,
    files: Vec<(&str, String)>,
    run: &Reference,
    outputs: &[(&str, Output, Measure)],
) -> Vec<compare::Run> {
    let started = std::time::Instant::now();
    let solution = run.solve();
    let kinds: Vec<String> = solution
        .events
        .iter()
        .map(|e| format!("{:.6} {}.{:?}", e.time, run.cargo.contacts[e.contact].name, e.kind))
        .collect();
    eprintln!(
        "{what}: the reference has {} events in {} steps ({:.1} s): {kinds:?}",
        solution.events.len(),
        solution.steps,
        started.elapsed().as_secs_f64()
    );
    for (output, extremes) in outputs.iter().zip(&solution.extremes) {
        eprintln!("  {}: max {:?}, min {:?}", output.0, extremes.max, extremes.min);
    }
    let folder = tempfile::tempdir().expect("a temporary folder");
    let mut all = vec![("scenario.stow", text)];
    all.extend(files);
    let runs = compare::run_both(folder.path(), &all);
    for stow_run in &runs {
        let agreement = Agreement::of(stow_run, "c", run, &solution, outputs);
        eprintln!("{what}, {:?}: {agreement:?}, {} steps", stow_run.backend, stow_run.record.stats.steps);
        agreement.assert_close(&format!("{what}, {:?}", stow_run.backend));
    }
    runs
}

#[test]
fn stow_slides_the_crate_down_a_side_slope_into_the_wall_as_the_reference() {
    // Measured against the lead's first cut (main 9f95236): 57 events exact (16 floor bounces,
    // then repeated strikes of y_hi), times within 8.7e-9 s, positions 3.5e-9 m, peaks 2.6e-8.
    // The time is stow's: its wall strikes come 7e-9 s late, its y 3.5e-9 m behind after
    // 0.7 s of sliding, where the reference moves by 3e-11 s when its step is halved.
    let (theta, mu, until) = (15f64.to_radians(), 0.2, 1.5);
    let cargo = crate_in_box(mu, 5e-3);
    let start = Start::drop(&cargo, (0.0, 0.0), 5e-3);
    let mut run = reference(cargo, Motion::stationary(GRAVITY, slope(theta)), start, vec![], until);
    run.sample_times = grid(1e-3, until);
    let outputs = crate_outputs(&run);
    run.outputs = outputs.iter().map(|o| o.1.clone()).collect();
    // stow at rtol = 1e-12: at the suite's 1e-10 its own event times move by 8.7e-9 s against
    // its run at 1e-12 (measured), half of that at 1e-11: the friction's kinks at each
    // lift-off (where F_n reaches 0 and friction with it) converge slowly, and at 1e-10 that
    // alone is as large as this suite's bound.
    let text = compare::crate_scenario(theta, mu, 5.0, "drop(5 mm)", until)
        .replace("rtol   = 1e-10", "rtol   = 1e-12");
    compare("sliding crate", text, vec![], &run, &outputs);
}

#[test]
fn stow_holds_the_crate_on_the_slope_by_friction_from_the_settled_start() {
    // Settled (MODEL.md §8): on the floor at its static compression, the bristle at the
    // deflection that holds m g sin θ. Nothing moves, and the friction is m g sin θ (measured
    // on main 9f95236: positions within 1e-20 m, the friction within 1.2e-16, in 7 steps).
    let (theta, mu, until) = (15f64.to_radians(), 0.4, 0.5);
    let cargo = crate_in_box(mu, 5e-3);
    let start = resting(&cargo, GRAVITY * theta.cos(), [0.0, 1e-3 * theta.tan() / mu]);
    let mut run = reference(cargo, Motion::stationary(GRAVITY, slope(theta)), start, vec![], until);
    run.sample_times = grid(1e-3, until);
    let mut outputs = crate_outputs(&run);
    outputs.retain(|o| !matches!(o.0, "wall" | "wall_y"));
    run.outputs = outputs.iter().map(|o| o.1.clone()).collect();
    let text = compare::crate_scenario(theta, mu, 5.0, "settled", until);
    for stow_run in compare("held crate", text, vec![], &run, &outputs) {
        let column = stow_run.record.names.iter().position(|n| n == "friction").expect("friction");
        let summary = stow_run.record.summaries[column].finish();
        let held = 25.0 * GRAVITY * theta.sin();
        assert!(
            relative(summary.max, held) < 1e-9 && relative(summary.min, held) < 1e-9,
            "{summary:?} against {held} N"
        );
    }
}

#[test]
fn stow_moves_a_frictionless_puck_in_a_yawing_box_as_the_reference() {
    // Yawing at 2 rad/s about the mount's normal, the puck placed at rest (relative to the
    // box) off centre is thrown outwards along a Coriolis-curved path into the walls (measured
    // on main 9f95236: 4 events exact, times within 2.5e-11 s, positions 5e-11 m, peak 1.7e-8).
    let (omega, until, at) = (2.0, 2.0, (0.05, 0.02));
    let mut contacts = vec![Contact::new("floor", 0, Plane::Floor, 1e6, 200.0)];
    contacts.extend(Contact::walls("sides", 0, (-0.15, 0.15), (-0.1, 0.1), 1e6, 100.0));
    let cargo = Cargo { masses: vec![2.0], contacts, ..Cargo::default() };
    let mut start = resting(&cargo, GRAVITY, [0.0; 2]);
    (start.positions[0][0], start.positions[0][1]) = at;
    let rows = vec![
        (0.0, [0.0, 0.0, GRAVITY, 0.0, 0.0, omega, 0.0, 0.0, 0.0]),
        (until, [0.0, 0.0, GRAVITY, 0.0, 0.0, omega, 0.0, 0.0, 0.0]),
    ];
    let motion = Motion {
        mount: Mount::new([0.0; 3], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
        times: rows.iter().map(|r| r.0).collect(),
        rows: rows.iter().map(|r| r.1).collect(),
    };
    let mut run = reference(cargo, motion, start, vec![], until);
    run.sample_times = grid(1e-3, until);
    let sides: Vec<usize> = (1..5).collect();
    let outputs = vec![
        ("x", Output::Position(0, 0), Measure::Samples),
        ("y", Output::Position(0, 1), Measure::Samples),
        ("z", Output::Position(0, 2), Measure::Samples),
        ("wall", Output::Force(sides), Measure::Peak),
    ];
    run.outputs = outputs.iter().map(|o| o.1.clone()).collect();
    let files = vec![("motion.csv", compare::motion_table(&rows))];
    compare("yawing puck", compare::puck_scenario(at, until), files, &run, &outputs);
}

/// The driven hull of the sand bag case: `n` samples over `until`, lateral and vertical
/// specific force (the vertical one below zero for a while: the bag is thrown up into the
/// lid), roll, pitch and yaw rates with their accelerations.
fn driven_hull(n: usize, until: f64) -> HullRows {
    let tau = std::f64::consts::TAU;
    let wave = |amplitude: f64, hz: f64, phase: f64, t: f64| {
        let (s, c) = (tau * hz * t + phase).sin_cos();
        (amplitude * s, amplitude * tau * hz * c)
    };
    (0..n)
        .map(|k| {
            let t = until * k as f64 / (n - 1) as f64;
            let (fx, _) = wave(2.0, 1.1, 1.0, t);
            let (fy, _) = wave(6.0, 1.5, 0.0, t);
            let fy = fy + wave(8.0, 1.0, 4.5, t).0;
            let (fz, _) = wave(14.0, 2.0, 0.5, t);
            let (wx, ax) = wave(0.3, 1.0, 0.0, t);
            let (wy, ay) = wave(0.15, 1.3, 0.7, t);
            let (wz, az) = wave(0.4, 0.8, 0.3, t);
            (t, [fx, fy, GRAVITY + fz, wx, wy, wz, ax, ay, az])
        })
        .collect()
}

/// The sand bag case: MODEL.md §6's bag (lateral spring and damper = axial, the floor's lumped
/// 1.4 kg) with floor friction μ = 0.3 on the lower particle, walls round it (x ±3 cm, y ±6 cm)
/// and a lid 1 cm up over the upper one, dropped from 5 mm under `driven_hull` for 1 s; with
/// the table it is driven by, and the outputs compared (stow's names).
fn sand_bag() -> (Reference, HullRows, Compared) {
    let until = 1.0;
    let rows = driven_hull(401, until);
    let mut floor = Contact::new("floor", 1, Plane::Floor, 531e3, 2000.0);
    floor.shelf_mass = 1.4;
    floor.friction = Some(Friction { tau: 2e-3, ..Friction::coulomb(0.3, 1e-3) });
    let mut contacts = vec![floor];
    contacts.extend(Contact::walls("sides", 1, SAND_BAG_WALLS.0, SAND_BAG_WALLS.1, 1e6, 500.0));
    contacts.push(Contact::new("top", 0, Plane::Lid(SAND_BAG_LID), 1e6, 500.0));
    let cargo = Cargo {
        masses: vec![54.6, 36.4],
        springs: vec![Link { a: 0, b: 1, axial: 75e3, lateral: 75e3 }],
        dampers: vec![Link { a: 0, b: 1, axial: 350.0, lateral: 350.0 }],
        contacts,
    };
    let start = Start::drop(&cargo, (0.0, 0.0), 5e-3);
    let mount = Mount::new([-2.0, -1.25, 1.25], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    let motion =
        Motion { mount, times: rows.iter().map(|r| r.0).collect(), rows: rows.iter().map(|r| r.1).collect() };
    let mut run = reference(cargo, motion, start, vec![], until);
    run.sample_times = grid(1e-3, until);
    let mut outputs = vec![
        ("x_lower", Output::Position(1, 0), Measure::Samples),
        ("y_lower", Output::Position(1, 1), Measure::Samples),
        ("z_lower", Output::Position(1, 2), Measure::Samples),
        ("x_upper", Output::Position(0, 0), Measure::Samples),
        ("y_upper", Output::Position(0, 1), Measure::Samples),
        ("z_upper", Output::Position(0, 2), Measure::Samples),
        ("floor", Output::Force(vec![0]), Measure::Peak),
        ("friction", Output::Friction(0), Measure::Peak),
        ("wall", Output::Force((1..5).collect()), Measure::Peak),
        ("lid", Output::Force(vec![run.contact("top")]), Measure::Peak),
    ];
    for (side, name) in
        [("x_lo", "wall_x_lo"), ("x_hi", "wall_x_hi"), ("y_lo", "wall_y_lo"), ("y_hi", "wall_y_hi")]
    {
        outputs.push((name, Output::Force(vec![run.contact(&format!("sides.{side}"))]), Measure::Peak));
    }
    run.outputs = outputs.iter().map(|o| o.1.clone()).collect();
    (run, rows, outputs)
}

/// The sand bag's walls, `((x_lo, x_hi), (y_lo, y_hi))`, m, and its lid, m.
const SAND_BAG_WALLS: ((f64, f64), (f64, f64)) = ((-0.03, 0.03), (-0.06, 0.06));
const SAND_BAG_LID: f64 = 0.01;

#[test]
fn the_sand_bag_case_needs_every_term_and_the_reference_has_converged_on_it() {
    // Every wall and the lid are struck, and the floor is left and met again.
    let (run, _, _) = sand_bag();
    let solution = run.solve();
    for name in ["floor", "sides.x_lo", "sides.x_hi", "sides.y_lo", "sides.y_hi", "top"] {
        let c = run.contact(name);
        assert!(
            solution.events.iter().filter(|e| e.contact == c).count() >= 2,
            "{name}: {:?}",
            solution.events
        );
    }
    let positions = |s: &super::reference::Solution| -> Vec<f64> {
        s.samples.iter().flat_map(|(_, state)| state.y[..6].to_vec()).collect()
    };
    let worst = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    // Half the step: the same events, their times within 1e-10 s, positions within 1e-10 m
    // (measured: 3.6e-11 s and 5.1e-12 m; the kinks of the friction law and the one-sided
    // damper cost RK4 its order where it crosses them), 100 times below the comparisons'.
    let mut fine = run.clone();
    fine.step = 0.5e-6;
    let finer = fine.solve();
    assert_eq!(solution.events.len(), finer.events.len());
    let mut timing: f64 = 0.0;
    for (a, b) in solution.events.iter().zip(&finer.events) {
        assert!(a.contact == b.contact && a.kind == b.kind, "{a:?} {b:?}");
        timing = timing.max((a.time - b.time).abs());
    }
    let converged = worst(&positions(&solution), &positions(&finer));
    assert!(timing < 1e-10 && converged < 1e-10, "{timing} s, {converged} m");
    // Without the rotation terms, or without friction, the bag moves otherwise by far more
    // than the comparison's 1e-6 m.
    let mut still = run.clone();
    still.rotating = false;
    let without_rotation = worst(&positions(&solution), &positions(&still.solve()));
    let mut slippery = run.clone();
    slippery.cargo.contacts[0].friction = None;
    let without_friction = worst(&positions(&solution), &positions(&slippery.solve()));
    assert!(without_rotation > 1e-3 && without_friction > 1e-3, "{without_rotation} m, {without_friction} m");
    eprintln!(
        "sand bag: {} events; step halved: {timing:e} s, {converged:e} m; without rotation: \
         {without_rotation} m, without friction: {without_friction} m",
        solution.events.len()
    );
}

#[test]
fn stow_moves_a_3d_sand_bag_in_a_driven_box_as_the_reference() {
    // Measured on main 9f95236: 38 events exact, times within 3.2e-9 s, positions 6.6e-10 m,
    // peaks 3.4e-9, in 3921 steps; the same on both backends.
    let (run, rows, outputs) = sand_bag();
    let files = vec![("motion.csv", compare::motion_table(&rows))];
    let text = compare::sand_bag_scenario(0.3, SAND_BAG_WALLS, SAND_BAG_LID, run.until);
    compare("3-D sand bag", text, files, &run, &outputs);
}

/// A corner hit: a frictionless block pushed at 45° into the corner of two walls by a constant
/// lateral specific force meets both at one instant. Each plane is its own guard: two
/// touchdowns at the same time, in the guards' order (`x_hi` before `y_hi`), each jumping only
/// its own normal velocity by the lumped-mass law `v⁺ = (m − e m_s)/(m + m_s) v⁻`; then two
/// lift-offs together. The push rises from 0 to `a` over `τ` (so that the settled start is at
/// rest: a frictionless cargo on a slope has no settled start), and the time is the free
/// slide's: `x = a τ²/6 + a τ (t − τ)/2 + a (t − τ)²/2 = d`, `t = τ/2 + √(2 d / a − τ²/12)`.
#[test]
fn a_corner_hit_is_two_touchdowns_at_one_instant_each_on_its_own_normal() {
    let folder = tempfile::tempdir().expect("a temporary folder");
    let (a, tau, d) = (2.0f64, 1e-3, 0.1);
    let table = compare::motion_table(&[
        (0.0, [0.0, 0.0, GRAVITY, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        (tau, [-a, -a, GRAVITY, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        (1.0, [-a, -a, GRAVITY, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
    ]);
    let scenario = format!(
        r#"vehicle hull {{ motion = table("corner.csv") }}
mount box on hull {{ at = (0, 0, 0) m }}
model block() {{
    particle body {{ mass = 10 kg }}
    contact floor: body on shelf {{ stiffness = 2 MN/m; damping = 2000 N*s/m }}
    contact sides: body on walls {{ stiffness = 5 MN/m; damping = 500 N*s/m; shelf_mass = 3 kg; restitution = 0.5 }}
}}
cargo c = block() in box {{ space = 3d; start = settled; walls = {{ x = -0.1 m .. 0.1 m, y = -0.1 m .. 0.1 m }} }}
output x = c.body.x
output y = c.body.y
{}"#,
        compare::simulate(0.5)
    );
    for run in compare::run_both(folder.path(), &[("scenario.stow", scenario), ("corner.csv", table)]) {
        let events = &run.record.events;
        let name = |i: usize| run.guards[events[i].guard].as_str();
        assert!(events.len() >= 4, "{:?}", run.backend);
        assert_eq!((name(0), name(1)), ("c.sides.x_hi", "c.sides.y_hi"), "{:?}", run.backend);
        assert_eq!(events[0].time, events[1].time, "one instant");
        let arrival = tau / 2.0 + (2.0 * d / a - tau * tau / 12.0).sqrt();
        assert!(relative(events[0].time, arrival) < 1e-9, "{} against {arrival}", events[0].time);
        for e in &events[..2] {
            assert!(e.kind.is_impact());
            let want = (10.0 - 0.5 * 3.0) / 13.0 * e.velocity_before;
            assert!(relative(e.velocity_after, want) < 1e-12, "{} vs {want}", e.velocity_after);
        }
        assert_eq!(events[0].velocity_before, events[1].velocity_before, "the same normal speed on both");
        assert_eq!((name(2), name(3)), ("c.sides.x_hi", "c.sides.y_hi"));
        assert!(events[2..4].iter().all(|e| !e.kind.is_impact()));
        // x and y stay equal: neither impact touched the other's velocity.
        let (x, y) = (&run.record.series[0], &run.record.series[1]);
        assert_eq!(x, y, "{:?}", run.backend);
    }
}
