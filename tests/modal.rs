//! Issue 17's independent references for a modal structure: lumped structures in physical
//! coordinates (`modal/lumped.rs`), solved exactly between events by the matrix exponential
//! (`modal/exact.rs`), and their exact modes as a modal data file. This module checks the
//! reference itself against closed forms (the modes' orthogonality and completeness, the
//! static deflection of a chain, free fall to the first touchdown, each mode's response to a
//! ramp of specific force, the momentum and energy of an impact, energy conservation of an
//! undamped elastic run), then against today's flexible shelf (MODEL.md §4, a one-node
//! structure) through the pipeline on both backends; then the compiled modal structure against
//! it (all modes kept: 1e-6) and the one-mode structure against the flexible shelf (1e-12).

mod compare;
mod exact;
mod lumped;

use nalgebra::DVector;

use exact::{Cargo, Contact, Event, Kind, Law, Motion, Output, Physical};
use lumped::{End, HotSpot, Spring, Structure, chain, frame};

/// The stationary hull's gravity, m/s².
const GRAVITY: f64 = 9.81;

/// The seed paper's sand bag (MODEL.md §6), its lower particle on node `node`, with
/// restitution `restitution`, dropped from `drop`.
fn sand_bag(node: usize, restitution: f64, drop: f64) -> Cargo {
    Cargo {
        masses: vec![54.6, 36.4],
        springs: vec![(0, 1, 75e3)],
        dampers: vec![(0, 1, 350.0)],
        contact: Contact {
            particle: 1,
            node,
            stiffness: 531e3,
            damping: 2000.0,
            law: Law::CompressionOnly,
            restitution,
            rest_speed: 1e-3,
        },
        drop,
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

#[test]
fn the_exact_modes_are_mass_orthonormal_and_complete() {
    for structure in [chain(), frame()] {
        let modes = structure.modes();
        let (m, k, phi) = (structure.mass(), structure.stiffness(), &modes.shapes);
        let n = structure.n_dofs();
        let generalised_mass = phi.transpose() * &m * phi;
        let generalised_stiffness = phi.transpose() * &k * phi;
        for i in 0..n {
            for j in 0..n {
                let identity = f64::from(u8::from(i == j));
                assert!((generalised_mass[(i, j)] - identity).abs() < 1e-12, "φᵀMφ ({i},{j})");
                let diagonal = identity * modes.omega[i].powi(2);
                assert!((generalised_stiffness[(i, j)] - diagonal).abs() < 1e-9 * modes.omega[n - 1].powi(2));
            }
        }
        // Completeness: Σ_j φ_j(c)² = (M⁻¹)_cc = 1/m_c, what the impact's effective mass
        // with all modes kept must be (MODEL.md §7 against the node mass struck alone).
        for node in 0..structure.nodes.len() {
            let c = structure.z_dof(node);
            let sum: f64 = (0..n).map(|j| phi[(c, j)].powi(2)).sum();
            assert!(relative(sum, 1.0 / structure.nodes[node].1) < 1e-13, "node {node}: {sum}");
        }
        // Σ_j Γ_j3 φ_j = R3, and Σ_j Γ_j3² = the total mass (the effective masses add up).
        let rebuilt = (0..n).fold(DVector::zeros(n), |acc, j| acc + phi.column(j) * modes.gamma[j][2]);
        assert!((rebuilt - structure.rigid(2)).amax() < 1e-12);
        let total: f64 = structure.nodes.iter().map(|(_, m)| m).sum();
        let effective: f64 = modes.gamma.iter().map(|g| g[2].powi(2)).sum();
        assert!(relative(effective, total) < 1e-13);
        assert!(modes.zeta.iter().all(|&z| z > 0.0 && z < 0.05), "{:?}", modes.zeta);
    }
    // The frame's modes take part along e1 (the chain's cannot).
    assert!(frame().modes().gamma.iter().filter(|g| g[0].abs() > 0.1).count() >= 2);
    assert!(chain().modes().gamma.iter().all(|g| g[0] == 0.0));
}

#[test]
fn the_chain_deflects_statically_as_its_closed_form() {
    let structure = chain();
    let masses: Vec<f64> = structure.nodes.iter().map(|(_, m)| *m).collect();
    let k: Vec<f64> = structure.springs.iter().map(|s| s.stiffness).collect();
    // Each spring carries the weight of everything above it.
    let u1 = -(masses[0] + masses[1] + masses[2]) * GRAVITY / k[0];
    let u2 = u1 - (masses[1] + masses[2]) * GRAVITY / k[1];
    let u3 = u2 - masses[2] * GRAVITY / k[2];
    let u = structure.static_deflection(0.0, GRAVITY);
    for (got, want) in u.iter().zip([u1, u2, u3]) {
        assert!(relative(*got, want) < 1e-14, "{got} against {want}");
    }
    // The modal form of MODEL.md §7's start, η_j = −Γ_j · f / ω_j², gives the same.
    let modes = structure.modes();
    let modal = (0..3).fold(DVector::zeros(3), |acc, j| {
        acc + modes.shapes.column(j) * (-modes.gamma[j][2] * GRAVITY / modes.omega[j].powi(2))
    });
    assert!((modal - u).amax() < 1e-15);
}

/// A damped oscillator's exact response from `(η, η̇)` over `t` to the forcing `−Γ (f0 + s t)`.
fn oscillator(omega: f64, zeta: f64, (eta, rate): (f64, f64), forcing: (f64, f64), t: f64) -> (f64, f64) {
    let (f0, slope) = forcing;
    let particular = |t: f64| {
        (-(f0 + slope * t) / omega.powi(2) + 2.0 * zeta * slope / omega.powi(3), -slope / omega.powi(2))
    };
    let damped = omega * (1.0 - zeta * zeta).sqrt();
    let a = eta - particular(0.0).0;
    let b = (rate - particular(0.0).1 + zeta * omega * a) / damped;
    let decay = (-zeta * omega * t).exp();
    let (sin, cos) = (damped * t).sin_cos();
    let value = particular(t).0 + decay * (a * cos + b * sin);
    let derivative =
        particular(t).1 + decay * (-zeta * omega * (a * cos + b * sin) + damped * (-a * sin + b * cos));
    (value, derivative)
}

#[test]
fn the_structure_follows_each_modes_closed_form_under_a_ramped_specific_force() {
    // Lateral and vertical specific force, linear between samples; the cargo held far above.
    let structure = frame();
    let samples = vec![(0.0, 0.0, GRAVITY), (0.02, 3.0, 14.0), (0.05, -2.0, 6.0), (0.08, 1.0, 9.0)];
    let cargo = sand_bag(0, 0.0, 10.0);
    let outputs: Vec<Output> = (0..3).map(Output::Displacement).collect();
    let physical =
        Physical { structure: &structure, cargo, motion: Motion { samples: samples.clone() }, outputs };
    let solution = physical.solve();
    assert!(solution.events.is_empty());
    let modes = structure.modes();
    let m = structure.mass();
    for (j, omega) in modes.omega.iter().enumerate() {
        let phi = modes.shapes.column(j);
        // Modal coordinates of the start (the static deflection under the first sample).
        let start = structure.static_deflection(0.0, GRAVITY);
        let mut state = ((phi.transpose() * &m * &start)[(0, 0)], 0.0);
        let gamma = modes.gamma[j];
        for window in samples.windows(2) {
            let ((t0, a1, a3), (t1, b1, b3)) = (window[0], window[1]);
            let force =
                (gamma[0] * a1 + gamma[2] * a3, (gamma[0] * (b1 - a1) + gamma[2] * (b3 - a3)) / (t1 - t0));
            for fraction in [0.25, 0.5, 1.0] {
                let t = t0 + fraction * (t1 - t0);
                let (eta, _) = oscillator(*omega, modes.zeta[j], state, force, t - t0);
                let z = physical.state_at(&solution, t);
                let reference = (phi.transpose() * &m * z.rows(2, structure.n_dofs()))[(0, 0)];
                let scale = start.amax() * m.amax().sqrt();
                assert!(
                    (eta - reference).abs() < 1e-10 * scale,
                    "mode {j} at {t} s: {eta} against {reference}"
                );
            }
            state = oscillator(*omega, modes.zeta[j], state, force, t1 - t0);
        }
    }
    // And the cargo falls freely: q = h − ∫∫ f3, exact for the piecewise-linear f3.
    let (mut q, mut v) = (10.0, 0.0);
    for window in samples.windows(2) {
        let ((t0, _, a3), (t1, _, b3)) = (window[0], window[1]);
        let (dt, slope) = (t1 - t0, (b3 - a3) / (t1 - t0));
        q += v * dt - a3 * dt * dt / 2.0 - slope * dt.powi(3) / 6.0;
        v -= a3 * dt + slope * dt * dt / 2.0;
    }
    // The scan marches by one matrix product per 10 µs, so rounding adds up over its 8000
    // steps to about 1e-12 of the height (the modes above, smaller, stay within 1e-10 of
    // their scale; the drop's first touchdown below within 1e-11).
    let z = physical.state_at(&solution, 0.08);
    assert!((z[0] - q).abs() < 1e-11 && (z[1] - q).abs() < 1e-11, "{} {} against {q}", z[0], z[1]);
}

/// Checks an impact of the reference against its momentum balance with the node mass and
/// restitution `e` on the relative normal velocity; returns the kinetic energy it lost.
fn check_impact(event: &Event, masses: (f64, f64), e: f64) -> f64 {
    let (mp, mc) = masses;
    let momentum = mp * (event.particle.1 - event.particle.0) + mc * (event.node.1 - event.node.0);
    assert!(momentum.abs() < 1e-13 * mp * event.particle.0.abs(), "{event:?}");
    let (w_before, w_after) = (event.particle.0 - event.node.0, event.particle.1 - event.node.1);
    assert!((w_after + e * w_before).abs() < 1e-13 * w_before.abs(), "{event:?}");
    let energy = |p: (f64, f64)| 0.5 * (mp * p.0 * p.0 + mc * p.1 * p.1);
    let before = energy((event.particle.0, event.node.0));
    let lost = before - energy((event.particle.1, event.node.1));
    let reduced = 1.0 / (1.0 / mp + 1.0 / mc);
    let expected = 0.5 * reduced * (1.0 - e * e) * w_before * w_before;
    assert!((lost - expected).abs() < 1e-14 * before, "{event:?}: lost {lost} J, expected {expected} J");
    lost
}

#[test]
fn the_reference_drop_falls_freely_then_keeps_momentum_at_every_impact() {
    let structure = chain();
    let node = structure.node("node3");
    let drop = 0.05;
    for restitution in [0.0, 0.4] {
        let cargo = sand_bag(node, restitution, drop);
        let mp = cargo.masses[1];
        let outputs = vec![Output::ContactForce, Output::Displacement(node), Output::Stress(0)];
        let physical =
            Physical { structure: &structure, cargo, motion: Motion::stationary(GRAVITY, 1.0), outputs };
        let solution = physical.solve();
        // Free fall onto the node at its static deflection: δ = h − u_c0 − g t²/2.
        let u0 = structure.static_deflection(0.0, GRAVITY)[structure.z_dof(node)];
        let first = &solution.events[0];
        let fall = (2.0 * (drop - u0) / GRAVITY).sqrt();
        assert!(relative(first.time, fall) < 1e-11, "{} against {fall}", first.time);
        assert!(relative(first.particle.0, -GRAVITY * fall) < 1e-11);
        assert!(first.node.0.abs() < 1e-12, "the structure waits at rest: {first:?}");
        let touchdowns: Vec<&Event> = solution.events.iter().filter(|e| e.kind == Kind::Touchdown).collect();
        assert!(touchdowns.len() >= 2, "{:?}", solution.events);
        for event in touchdowns {
            let e =
                if restitution * (event.particle.0 - event.node.0).abs() < 1e-3 { 0.0 } else { restitution };
            check_impact(event, (mp, structure.nodes[node].1), e);
        }
        // The touchdowns and lift-offs alternate.
        for pair in solution.events.windows(2) {
            assert_ne!(pair[0].kind, pair[1].kind, "{:?}", solution.events);
        }
        let force = solution.extremes[0];
        // Never pulling: at a lift-off the gap has just opened, by a rounding (−k δ ≈ −1e-12 N).
        assert!(force.max.1 > 1000.0 && force.min.1 > -1e-12 * force.max.1, "{force:?}");
        eprintln!("e = {restitution}: {} events, peak force {:?}", solution.events.len(), force.max);
    }
}

/// The total energy of the undamped system in a stationary hull: kinetic, springs (the
/// structure's, the cargo's, the contact's while the gap is closed), and the work of gravity.
fn energy(physical: &Physical, structure: &Structure, z: &DVector<f64>) -> f64 {
    let np = physical.cargo.masses.len();
    let nu = structure.n_dofs();
    let n = np + nu;
    let (q, u) = (z.rows(0, np), z.rows(np, nu));
    let (qd, ud) = (z.rows(n, np), z.rows(n + np, nu));
    let m = structure.mass();
    let mut total =
        0.5 * (ud.transpose() * &m * ud)[(0, 0)] + 0.5 * (u.transpose() * structure.stiffness() * u)[(0, 0)];
    total += GRAVITY * (structure.rigid(2).transpose() * &m * u)[(0, 0)];
    for (i, mass) in physical.cargo.masses.iter().enumerate() {
        total += 0.5 * mass * qd[i] * qd[i] + mass * GRAVITY * q[i];
    }
    for &(a, b, k) in &physical.cargo.springs {
        total += 0.5 * k * (q[a] - q[b]).powi(2);
    }
    let contact = &physical.cargo.contact;
    let gap = q[contact.particle] - u[structure.z_dof(contact.node)];
    if gap < 0.0 {
        total += 0.5 * contact.stiffness * gap * gap;
    }
    total
}

#[test]
fn an_undamped_elastic_reference_conserves_energy_through_contacts_and_impacts() {
    let mut structure = frame();
    structure.rayleigh = (0.0, 0.0);
    let node = structure.node("lid");
    let mut cargo = sand_bag(node, 1.0, 0.05);
    cargo.dampers.clear();
    cargo.contact.damping = 0.0;
    // Undamped, the linear law is compression-only's force; it takes the other phase logic.
    cargo.contact.law = Law::Linear;
    cargo.contact.rest_speed = 0.0;
    let physical =
        Physical { structure: &structure, cargo, motion: Motion::stationary(GRAVITY, 0.6), outputs: vec![] };
    let solution = physical.solve();
    assert!(solution.events.len() >= 4, "{:?}", solution.events);
    let start = energy(&physical, &structure, &physical.state_at(&solution, 0.0));
    for event in solution.events.iter().filter(|e| e.kind == Kind::Touchdown) {
        check_impact(event, (36.4, structure.nodes[node].1), 1.0);
    }
    let times = solution.events.iter().map(|e| e.time).chain((1..60).map(|i| 0.01 * f64::from(i)));
    for t in times {
        let now = energy(&physical, &structure, &physical.state_at(&solution, t));
        assert!((now - start).abs() < 1e-9 * 36.4 * GRAVITY * 0.05, "at {t} s: {now} against {start}");
    }
}

/// A one-node structure: the flexible shelf of MODEL.md §4 as a lumped model (mass on a
/// spring to the mount, damping `c = a m`: Rayleigh with `b = 0`), with its spring's force
/// over 1 m² as a hot spot.
fn shelf(mass: f64, stiffness: f64, damping: f64) -> Structure {
    Structure {
        nodes: vec![("floor", mass)],
        springs: vec![Spring { a: End::Node(0), b: End::Ground, stiffness, direction: (0.0, 1.0) }],
        hot_spots: vec![HotSpot { name: "spring", spring: 0, area: 1.0 }],
        rayleigh: (damping / mass, 0.0),
        planar: false,
    }
}

/// The drop of the bag onto `models/sand_column_drop.stow`'s floor (12.6 kg on 5 MN/m, 2 %
/// damping), written as a scenario whose mount carries `support`.
fn shelf_drop_scenario(
    support: &str,
    point: &str,
    outputs: &str,
    restitution: f64,
    (rtol, atol): (f64, f64),
) -> String {
    format!(
        "{}
vehicle ground {{ motion = stationary(g = 9.81 m/s^2) }}
mount box on ground {{
    at     = (0, 0, 0) m
    normal = (0, 0, 1)
    {support}
}}
cargo bag = bag() in box {{ start = drop(50 mm){point} }}
output contact = bag.force
{outputs}
simulate {{
    until  = 0.8 s
    sample = 1 kHz
    rtol   = {rtol:e}
    atol   = {atol:e}
}}
",
        compare::sand_bag_model(restitution)
    )
}

#[test]
fn the_reference_meets_todays_flexible_shelf() {
    // The reference's one-node structure is MODEL.md §4's shelf, which the crate has run for
    // long: this holds the reference and this module's comparisons to an implementation
    // written apart from them, before any modal structure exists: dropped on a hull at rest
    // (e = 0 and 0.5) and on the driven hull of `DRIVEN`. Measured: events exact (5 at e = 0,
    // 41 at e = 0.5, 5 driven), the worst relative difference 2.3e-9 (a velocity at e = 0.5;
    // event times within 3e-10, extremes within 1e-9), the same on both backends.
    // The reference's shelf 1e-5 heavier fails it (2e-6 in the extremes).
    let (mass, stiffness, damping) = (12.6, 5e6, 500.0);
    let structure = shelf(mass, stiffness, damping);
    let folder = tempfile::tempdir().expect("a temporary folder");
    let driven = "vehicle ground { motion = table(\"motion.csv\", spike_threshold = off) }";
    for (restitution, hull) in [(0.0, None), (0.5, None), (0.0, Some(driven))] {
        let support = format!(
            "shelf  = flexible(mass = {mass} kg, stiffness = {stiffness} N/m, damping = {damping} N*s/m)"
        );
        let mut text =
            shelf_drop_scenario(&support, "", "output sag = box.shelf.q", restitution, (1e-10, 1e-12));
        let motion = match hull {
            None => Motion::stationary(GRAVITY, 0.8),
            Some(vehicle) => {
                text = text.replace("vehicle ground { motion = stationary(g = 9.81 m/s^2) }", vehicle);
                text = text.replace("until  = 0.8 s", "until  = 0.6 s");
                Motion { samples: DRIVEN.to_vec() }
            }
        };
        let runs =
            compare::run_both(folder.path(), &[("scenario.stow", text), ("motion.csv", driven_table())]);
        let outputs = vec![Output::ContactForce, Output::Displacement(0)];
        let cargo = sand_bag(0, restitution, 0.05);
        let physical = Physical { structure: &structure, cargo, motion, outputs };
        let reference = physical.solve();
        for (backend, record) in &runs {
            let mut agreement = compare::Agreement::default();
            agreement.of_events(record, &reference.events);
            agreement.of_extremes(record, "contact", &reference.extremes[0]);
            agreement.of_extremes(record, "sag", &reference.extremes[1]);
            assert!(agreement.worst() < 1e-6, "e = {restitution}, {backend:?}: {agreement:?}");
        }
    }
}

// The comparisons with the compiled modal structure (issue 17's language: `structure =
// modal("modes.csv")` on a mount, `point = "NODE"` on the cargo, the outputs
// `box.structure.stress.HOTSPOT` and `box.structure.u.POINT`): each is the reference run
// above against the scenario's.

/// The hull motion of the driven case: vertical and lateral specific force, no rotation.
const DRIVEN: [(f64, f64, f64); 9] = [
    (0.0, 0.0, GRAVITY),
    (0.05, 2.0, 11.0),
    (0.1, -3.0, 8.0),
    (0.15, 4.0, 13.0),
    (0.2, -1.0, 7.0),
    (0.3, 2.0, 10.0),
    (0.4, 0.0, 12.0),
    (0.5, -2.0, 9.0),
    (0.6, 0.0, GRAVITY),
];

/// `DRIVEN` as a canonical motion table.
fn driven_table() -> String {
    let mut text = String::from("t,fx,fy,fz,wx,wy,wz\n");
    for (t, f1, f3) in DRIVEN {
        text.push_str(&format!("{t:e},{f1:e},0,{f3:e},0,0,0\n"));
    }
    text
}

/// The scenario of a modal structure from `modes.csv`, the bag at `point`, under `motion`.
fn modal_scenario(
    motion: &str,
    point: &str,
    outputs: &[(&str, String)],
    restitution: f64,
    until: f64,
) -> String {
    let outputs: String = outputs.iter().map(|(name, of)| format!("output {name} = {of}\n")).collect();
    format!(
        "{}
vehicle hull {{ motion = {motion} }}
mount box on hull {{
    at        = (0, 0, 0) m
    normal    = (0, 0, 1)
    structure = modal(\"modes.csv\")
}}
cargo bag = bag() in box {{ start = drop(50 mm); point = \"{point}\" }}
output contact = bag.force
{outputs}
simulate {{
    until  = {until} s
    sample = 1 kHz
    rtol   = 1e-10
    atol   = 1e-12
}}
",
        compare::sand_bag_model(restitution)
    )
}

/// Runs the physical `structure` with the bag on node `point` and its modal file through
/// the pipeline, and bounds every difference by 1e-6 relative, on both backends.
fn modal_equals_physical(
    structure: &Structure,
    point: &str,
    motion: Motion,
    table: Option<String>,
    restitution: f64,
) {
    let node = structure.node(point);
    let until = motion.samples.last().expect("a sample").0;
    let mut outputs = vec![Output::ContactForce, Output::Displacement(node)];
    let mut names = vec![("u".to_string(), format!("box.structure.u.{point}"))];
    for (h, spot) in structure.hot_spots.iter().enumerate() {
        outputs.push(Output::Stress(h));
        names.push((format!("stress_{}", spot.name), format!("box.structure.stress.{}", spot.name)));
    }
    let physical = Physical { structure, cargo: sand_bag(node, restitution, 0.05), motion, outputs };
    let reference = physical.solve();
    let motion_text = if table.is_some() {
        "table(\"motion.csv\", spike_threshold = off)"
    } else {
        "stationary(g = 9.81 m/s^2)"
    };
    let named: Vec<(&str, String)> = names.iter().map(|(n, o)| (n.as_str(), o.clone())).collect();
    let scenario = modal_scenario(motion_text, point, &named, restitution, until);
    let mut files =
        vec![("scenario.stow", scenario), ("modes.csv", lumped::modal_file(structure, &structure.modes()))];
    files.extend(table.map(|t| ("motion.csv", t)));
    let folder = tempfile::tempdir().expect("a temporary folder");
    for (backend, record) in compare::run_both(folder.path(), &files) {
        let mut agreement = compare::Agreement::default();
        agreement.of_events(&record, &reference.events);
        agreement.of_extremes(&record, "contact", &reference.extremes[0]);
        for (k, (name, _)) in names.iter().enumerate() {
            agreement.of_extremes(&record, name, &reference.extremes[k + 1]);
        }
        eprintln!("{point}, e = {restitution}, {backend:?}: {} events, {agreement:?}", record.events.len());
        assert!(agreement.worst() < 1e-6, "{point}, e = {restitution}, {backend:?}: {agreement:?}");
    }
}

#[test]
fn the_modal_drop_equals_the_physical_chain() {
    for restitution in [0.0, 0.4] {
        modal_equals_physical(&chain(), "node3", Motion::stationary(GRAVITY, 0.8), None, restitution);
    }
}

#[test]
fn the_modal_hull_driven_case_equals_the_physical_frame() {
    // The frame's modes take part along e1, so the lateral specific force moves the lid.
    let motion = Motion { samples: DRIVEN.to_vec() };
    modal_equals_physical(&frame(), "lid", motion, Some(driven_table()), 0.0);
}

#[test]
fn the_one_mode_structure_equals_the_flexible_shelf() {
    // MODEL.md §7's one-mode case is §4's shelf: φ = 1/√m, Γ3 = √m, ω² = k/m,
    // ζ = c/(2√(k m)), and a hot spot with σ = k φ (the spring's force over 1 m²). Compared
    // without hull rotation: §7's structure feels none, §4's shelf has an m W² q term.
    let (mass, stiffness, damping) = (12.6_f64, 5e6_f64, 500.0_f64);
    let modes = format!(
        "mode,f [Hz],zeta,gamma_1 [kg^0.5],gamma_2 [kg^0.5],gamma_3 [kg^0.5],phi:floor [kg^-0.5],stress:spring [MPa/(kg^0.5*m)]\n1,{:e},{:e},0,0,{:e},{:e},{:e}\n",
        (stiffness / mass).sqrt() / (2.0 * std::f64::consts::PI),
        damping / (2.0 * (stiffness * mass).sqrt()),
        mass.sqrt(),
        1.0 / mass.sqrt(),
        stiffness / mass.sqrt() / 1e6,
    );
    let folder = tempfile::tempdir().expect("a temporary folder");
    for restitution in [0.0, 0.5] {
        let support = format!(
            "shelf  = flexible(mass = {mass} kg, stiffness = {stiffness} N/m, damping = {damping} N*s/m)"
        );
        // Two formulations agree to 1e-12 only where both are converged to it: the tightest
        // tolerances (at rtol 1e-10 each is within 1e-9 of the truth, and so of the other).
        let tight = (1e-13, 1e-15);
        let shelf_text = shelf_drop_scenario(&support, "", "output sag = box.shelf.q", restitution, tight);
        let shelf_runs = compare::run_both(folder.path(), &[("scenario.stow", shelf_text)]);
        let modal_text = shelf_drop_scenario(
            "structure = modal(\"modes.csv\")",
            "; point = \"floor\"",
            "output sag = box.structure.u.floor",
            restitution,
            tight,
        );
        let modal_runs =
            compare::run_both(folder.path(), &[("scenario.stow", modal_text), ("modes.csv", modes.clone())]);
        for ((backend, shelf), (_, modal)) in shelf_runs.iter().zip(&modal_runs) {
            let agreement =
                compare::Agreement::between(shelf, modal, &[("contact", "contact"), ("sag", "sag")]);
            eprintln!("e = {restitution}, {backend:?}: {} events, {agreement:?}", shelf.events.len());
            // The extremes to 1e-12 of each output's size. An event is located to 1e-12 s
            // (`Options::event_time_tolerance`), so two formulations place it up to that apart
            // and the velocities there differ by g times it: events are held to 1e-10. The
            // equations themselves agree to 1e-13 (`ir::modal_tests`).
            assert!(agreement.extremes < 1e-12, "e = {restitution}, {backend:?}: {agreement:?}");
            assert!(agreement.worst() < 1e-10, "e = {restitution}, {backend:?}: {agreement:?}");
        }
    }
}
