//! Lowering: a checked [`Scenario`] to the hybrid [`System`], exactly per `docs/physics.md`.
//!
//! Each element kind lowers in its own module, through the [`LowerCx`](cx::LowerCx) that owns
//! the pool, the state layout, the force sums, the mode bits, the guards and the start blocks:
//!
//! - `mount.rs` (§1): each mount's normal specific force and centripetal factor from its
//!   vehicle's channels, and the acceleration of a body on it;
//! - `particle.rs` (§2): each particle's states, start and equations;
//! - `link.rs`: springs and dampers between particles;
//! - `contact.rs` (§3, §4): contact forces by law, gated by the contact's mode bit; the
//!   guard with its touchdown (momentum balance with restitution) and lift-off arms;
//! - `shelf.rs` (§4): a flexible shelf as its own body on a spring and damper;
//! - `modal.rs` (§7): a modal structure, its modal coordinates driven by the mount's specific
//!   force and the contacts on its points, and its displacements and hot-spot stresses.
//!
//! This file strings them together in a fixed order (every particle's states, then each
//! mount's shelf or modes; then cargo by cargo its particles, links and contacts), replaces the
//! checker's signal placeholders by their equations, and adds the outputs, their rates, their
//! switching functions and, last, the Jacobian of the right-hand side (`ir::jacobian`). Start
//! conditions that need solving are described, not solved: that needs the parameter and input
//! values of a run (see `ir::start`).

mod contact;
mod cx;
mod friction;
mod link;
mod modal;
mod mount;
mod particle;
mod shelf;
mod space;

use std::collections::HashMap;

use super::system::*;
use crate::diag::Span;
use crate::expr::{ExprId, ExprPool, Node};
use crate::sema::Scenario;
use crate::sema::scenario::{FatigueBlock, Shelf, Signal, Space, Start};
use crate::units::{Dim, STANDARD_GRAVITY};
use contact::{ContactSignals, Surface};
use cx::LowerCx;
use link::LinkKind;
use modal::ModalStructureLowering;
use shelf::FlexibleShelf;

/// A lowered scenario: the system, and its fatigue blocks with the outputs of their stresses.
#[derive(Debug, Clone)]
pub struct Lowered {
    /// The hybrid system.
    pub system: System,
    /// The fatigue blocks (their stress expressions are hidden outputs of the system).
    pub fatigue: Vec<FatigueBlock>,
    /// For each block, case and location: the index of the output holding its stress.
    pub fatigue_outputs: Vec<Vec<Vec<usize>>>,
}

/// Lowers a checked scenario (lowering cannot fail: whatever the checker accepts lowers).
pub fn lower(scenario: Scenario) -> Lowered {
    let Scenario {
        name,
        pool,
        params,
        vehicles,
        mounts,
        cargos,
        signals,
        outputs,
        simulate,
        fatigue,
        constraints,
    } = scenario;
    let inputs = input_channels(&vehicles);
    let mut cx = LowerCx::new(pool, simulate.span);

    // States: each cargo's particles (q, v; a 3-D cargo's then x, vx, y, vy), then each
    // flexible shelf (q, v) or modal structure (η, η̇ per mode); bristles as their contacts
    // are lowered.
    let mut particles: Vec<Vec<ParticleStates>> = Vec::with_capacity(cargos.len());
    let mut lateral: Vec<Vec<Option<[ParticleStates; 2]>>> = Vec::with_capacity(cargos.len());
    for c in &cargos {
        let (mut normal, mut across) = (Vec::new(), Vec::new());
        for p in &c.particles {
            normal.push(particle::add(&mut cx, &c.name, p));
            across.push(c.space.is_3d().then(|| space::add_lateral(&mut cx, &c.name, p)));
        }
        particles.push(normal);
        lateral.push(across);
    }
    let mut frames = Vec::with_capacity(mounts.len());
    let mut shelves = Vec::with_capacity(mounts.len());
    let mut structures = Vec::with_capacity(mounts.len());
    for m in &mounts {
        let frame = mount::frame(&mut cx, m);
        shelves.push(match m.shelf {
            Shelf::Flexible { mass, stiffness, damping, span } => {
                Some(FlexibleShelf::add(&mut cx, &m.name, (mass, stiffness, damping), span))
            }
            _ => None,
        });
        structures.push(match &m.shelf {
            Shelf::Modal(structure) => {
                Some(ModalStructureLowering::add(&mut cx, &m.name, structure, &frame, m.normal))
            }
            _ => None,
        });
        frames.push(frame);
    }
    // The hull motion in the mount frame, for the mounts with a 3-D cargo.
    let motions: Vec<Option<space::BoxMotion>> = mounts
        .iter()
        .enumerate()
        .map(|(mi, m)| {
            let boxed = cargos.iter().any(|c| c.mount == mi && c.space.is_3d());
            // The checker builds the frame of every mount with a 3-D cargo.
            let e1 = m.e1.filter(|_| boxed)?;
            Some(space::motion(&mut cx.pool, &frames[mi], e1, m.normal, m.span))
        })
        .collect();
    let mut starts = Vec::with_capacity(mounts.len());
    for ((m, frame), (shelf, structure)) in mounts.iter().zip(&frames).zip(shelves.iter().zip(&structures)) {
        let modes = structure.as_ref().map_or_else(Vec::new, |s| s.start(&mut cx));
        starts.push(StartBlock {
            mount: m.name.clone(),
            specific_force: frame.s,
            particles: Vec::new(),
            springs: Vec::new(),
            contacts: Vec::new(),
            shelf: shelf.as_ref().map(FlexibleShelf::start),
            modes,
            boxes: Vec::new(),
            span: m.span,
        });
    }
    cx.starts = starts;

    let mut rhs = vec![cx.zero; cx.states.len()];
    // The contacts' signals, and the forces on each flexible shelf and modal structure (with
    // the point they act at).
    let mut contact_signals: HashMap<(usize, usize), Vec<ContactSignals>> = HashMap::new();
    let mut shelf_forces: Vec<Vec<ExprId>> = vec![Vec::new(); mounts.len()];
    let mut structure_forces: Vec<Vec<(usize, ExprId)>> = vec![Vec::new(); mounts.len()];
    for (ci, c) in cargos.iter().enumerate() {
        let block = c.mount;
        let offset = cx.starts[block].particles.len();
        let states = &particles[ci];
        let across = &lateral[ci];
        for (pi, p) in c.particles.iter().enumerate() {
            particle::start(&mut cx, block, states[pi], p, &c.start, pi);
            if let Some(l) = across[pi] {
                space::set_lateral_mass(&mut cx, l, p.mass);
            }
        }
        for (kind, links) in [(LinkKind::Spring, &c.springs), (LinkKind::Damper, &c.dampers)] {
            for l in links {
                link::lower(&mut cx, kind, l, (states[l.a], states[l.b]), (block, offset));
                if let (Some(a), Some(b)) = (across[l.a], across[l.b]) {
                    space::lateral_link(&mut cx, kind, l, (a, b));
                }
            }
        }
        let mut start_box = match &c.space {
            Space::ThreeD(interior) => {
                Some(space::start_box(c, interior, offset, across, motions[block].as_ref(), cx.zero))
            }
            Space::Normal => None,
        };
        for (ki, k) in c.contacts.iter().enumerate() {
            let particle = contact::Particle {
                states: states[k.particle],
                mass: c.particles[k.particle].mass,
                start_index: offset + k.particle,
            };
            let name = format!("{}.{}", c.name, k.name);
            let planes = space::planes(k.surface, &c.space);
            let mut signals = Vec::with_capacity(planes.len());
            for plane in planes {
                let name = match plane.name {
                    "" => name.clone(),
                    wall => format!("{name}.{wall}"),
                };
                let bodies = across[k.particle].map(|l| space::axes(states[k.particle], l));
                let (body, surface) = match plane.bound {
                    // The checker gives every contact on a modal structure its point.
                    None => (
                        particle.states,
                        match (&shelves[c.mount], &structures[c.mount], k.point) {
                            (Some(sh), _, _) => Surface::Shelf(sh),
                            (_, Some(structure), Some(point)) => Surface::Modal(structure, point),
                            _ => Surface::Rigid,
                        },
                    ),
                    Some((at, above)) => match bodies {
                        Some(b) => (b[plane.axis], Surface::Bound { at, above }),
                        None => continue,
                    },
                };
                let on = contact::Particle { states: body, ..particle };
                let mut sig = contact::lower(&mut cx, name.clone(), k, &on, surface, block);
                match surface {
                    Surface::Shelf(_) => shelf_forces[c.mount].push(sig.force),
                    Surface::Modal(_, point) => structure_forces[c.mount].push((point, sig.force)),
                    Surface::Rigid | Surface::Bound { .. } => {}
                }
                if let (Some(fr), Some(b)) = (&k.friction, bodies) {
                    let tangents =
                        plane.tangents.map(|a| friction::Tangent { body: b[a], axis: space::AXES[a] });
                    let bristle = friction::lower(&mut cx, &name, &sig, fr, tangents, k.span);
                    sig.friction = bristle.magnitude;
                    if let (None, Some(sb)) = (plane.bound, start_box.as_mut()) {
                        let contact = cx.starts[block].contacts.len() - 1;
                        sb.holds.push(StartHold {
                            contact,
                            bristle: bristle.states,
                            mu: fr.mu,
                            presliding: fr.presliding,
                        });
                    }
                }
                if let (Some((at, above)), Some(sb)) = (plane.bound, start_box.as_mut()) {
                    sb.planes.push((body.q, at, above, name.clone()));
                }
                signals.push(sig);
            }
            contact_signals.insert((ci, ki), signals);
        }
        for (pi, p) in c.particles.iter().enumerate() {
            match (across[pi], motions[c.mount].as_ref()) {
                (Some(l), Some(motion)) => {
                    space::equations(&mut cx, motion, space::axes(states[pi], l), p.span, &mut rhs)
                }
                _ => particle::equations(&mut cx, &frames[c.mount], states[pi], p, &mut rhs),
            }
        }
        if let Some(sb) = start_box {
            cx.starts[block].boxes.push(sb);
        }
    }
    rhs.resize(cx.states.len(), cx.zero);
    for (state, rate) in std::mem::take(&mut cx.late_rates) {
        rhs[state as usize] = rate;
    }
    for (mi, shelf) in shelves.iter().enumerate() {
        if let Some(sh) = shelf {
            sh.equations(&mut cx, &frames[mi], &shelf_forces[mi], &mut rhs, mounts[mi].span);
        }
        if let Some(structure) = &structures[mi] {
            structure.equations(&mut cx, &structure_forces[mi], &mut rhs);
        }
    }

    // Signals: what each placeholder stands for.
    let zero = cx.zero;
    let gn = cx.pool.constant(STANDARD_GRAVITY, simulate.span);
    let mut signal_defs = Vec::with_capacity(signals.len());
    for s in &signals {
        let def = match *s {
            Signal::ParticleQ { cargo, particle } => {
                cx.state(particles[cargo][particle].q, cargos[cargo].span)
            }
            Signal::ParticleV { cargo, particle } => {
                cx.state(particles[cargo][particle].v, cargos[cargo].span)
            }
            Signal::ContactForce { cargo, contact } => {
                let terms = contact_signals[&(cargo, contact)].iter().map(|k| k.force);
                sum(&mut cx.pool, terms, zero, cargos[cargo].span)
            }
            Signal::ContactGap { cargo, contact } => contact_signals[&(cargo, contact)][0].gap,
            Signal::ContactFriction { cargo, contact } => {
                let terms = contact_signals[&(cargo, contact)].iter().map(|k| k.friction);
                sum(&mut cx.pool, terms, zero, cargos[cargo].span)
            }
            Signal::PlaneForce { cargo, contact, plane } => contact_signals[&(cargo, contact)][plane].force,
            Signal::PlaneGap { cargo, contact, plane } => contact_signals[&(cargo, contact)][plane].gap,
            Signal::PlaneFriction { cargo, contact, plane } => {
                contact_signals[&(cargo, contact)][plane].friction
            }
            Signal::ParticleLateral { cargo, particle, axis } => match lateral[cargo][particle] {
                Some(l) => cx.state(l[axis].q, cargos[cargo].span),
                None => zero,
            },
            Signal::ParticleLateralV { cargo, particle, axis } => match lateral[cargo][particle] {
                Some(l) => cx.state(l[axis].v, cargos[cargo].span),
                None => zero,
            },
            Signal::SpecificForce { mount } => frames[mount].s,
            Signal::Gload { mount } => cx.pool.div(frames[mount].s, gn, mounts[mount].span),
            Signal::ShelfForce { mount } => match &shelves[mount] {
                Some(sh) => sh.load(&mut cx, mounts[mount].span),
                None => zero,
            },
            Signal::ShelfQ { mount } => shelves[mount].as_ref().map_or(zero, |sh| sh.q),
            Signal::StructureStress { mount, hotspot } => {
                structures[mount].as_ref().map_or(zero, |s| s.stress(&mut cx.pool, hotspot))
            }
            Signal::StructureU { mount, point } => {
                structures[mount].as_ref().map_or(zero, |s| s.point_motion(&mut cx.pool, point).0)
            }
        };
        signal_defs.push(def);
    }
    let LowerCx { mut pool, states, modes, guards, starts, .. } = cx;
    let mut memo = HashMap::new();
    let mut resolve = |pool: &mut ExprPool, e: ExprId| {
        pool.map_leaves(e, &mut memo, &mut |_, node, _| match node {
            Node::Signal(i) => Some(signal_defs[i as usize]),
            _ => None,
        })
    };
    let mut system_outputs: Vec<OutputDef> = outputs
        .iter()
        .map(|o| OutputDef {
            name: o.name.clone(),
            unit: unit_text(o.dim),
            dim: o.dim,
            expr: resolve(&mut pool, o.value),
            visible: true,
            span: o.span,
        })
        .collect();
    let mut fatigue_outputs = Vec::with_capacity(fatigue.len());
    for block in &fatigue {
        let mut per_case = Vec::new();
        for case in &block.cases {
            let mut per_location = Vec::new();
            for (li, &stress) in case.stress.iter().enumerate() {
                let location = block.locations.get(li).filter(|l| !l.is_empty());
                let name = match location {
                    Some(l) => format!("{}.{}.{l}.stress", block.name, case.name),
                    None => format!("{}.{}.stress", block.name, case.name),
                };
                per_location.push(system_outputs.len());
                system_outputs.push(OutputDef {
                    name,
                    unit: "Pa".into(),
                    dim: Dim::STRESS,
                    expr: resolve(&mut pool, stress),
                    visible: false,
                    span: case.span,
                });
            }
            per_case.push(per_location);
        }
        fatigue_outputs.push(per_case);
    }

    let mut rates = super::derivative::TimeDerivative::new(&rhs, inputs.len());
    let output_rates = system_outputs.iter().map(|o| rates.of(&mut pool, o.expr)).collect();
    let guard_rates = guards.iter().map(|g| rates.of(&mut pool, g.function)).collect();
    let output_exprs: Vec<ExprId> = system_outputs.iter().map(|o| o.expr).collect();
    let switches = super::switches::collect(&mut pool, &output_exprs);
    let switch_rates = switches.iter().map(|s| rates.of(&mut pool, s.function)).collect();
    let mut degree = super::switches::Degree::default();
    let curved_outputs = output_exprs.iter().map(|&e| degree.curved(&pool, e)).collect();
    // Last, so that every node before keeps its id.
    let jacobian = super::jacobian::jacobian(&mut pool, &rhs);

    let mount_infos = mounts
        .iter()
        .map(|m| MountInfo {
            name: m.name.clone(),
            vehicle: m.vehicle,
            at: m.at,
            normal: m.normal,
            structure: match &m.shelf {
                Shelf::Rigid => MountStructure::Rigid,
                Shelf::Flexible { mass, stiffness, damping, .. } => {
                    MountStructure::FlexibleShelf([*mass, *stiffness, *damping])
                }
                Shelf::Modal(s) => MountStructure::Modal {
                    file: s.file.clone(),
                    e1: s.e1,
                    damping: s.damping,
                    frequencies: s.modes.iter().map(|m| m.omega / std::f64::consts::TAU).collect(),
                    points: s.points.iter().map(|(n, _)| n.clone()).collect(),
                    hotspots: s.hotspots.iter().map(|(n, _)| n.clone()).collect(),
                },
            },
        })
        .collect();
    let cargo_infos = cargos
        .iter()
        .map(|c| CargoInfo {
            name: c.name.clone(),
            model: c.model.clone(),
            mount: c.mount,
            start: match c.start {
                Start::Drop(h) => CargoStart::Drop(h),
                Start::Settled => CargoStart::Settled,
                Start::Explicit { .. } => CargoStart::Explicit,
            },
            interior: match &c.space {
                Space::ThreeD(interior) => Some(interior.clone()),
                Space::Normal => None,
            },
        })
        .collect();
    let vehicles =
        vehicles.into_iter().map(|v| VehicleInfo { name: v.name, motion: v.motion, span: v.span }).collect();
    let system = System {
        name,
        pool,
        states,
        params,
        inputs,
        vehicles,
        modes,
        rhs,
        jacobian,
        guards,
        outputs: system_outputs,
        output_rates,
        guard_rates,
        switches,
        switch_rates,
        curved_outputs,
        starts,
        mounts: mount_infos,
        cargos: cargo_infos,
        simulate,
        constraints,
    };
    Lowered { system, fatigue, fatigue_outputs }
}

/// The sum of `terms` (`empty` when there are none): one term is itself, unchanged.
fn sum(pool: &mut ExprPool, mut terms: impl Iterator<Item = ExprId>, empty: ExprId, span: Span) -> ExprId {
    let Some(first) = terms.next() else { return empty };
    terms.fold(first, |total, t| pool.add(total, t, span))
}

/// The input channels: nine per vehicle (specific force, angular velocity, angular
/// acceleration, in hull axes).
fn input_channels(vehicles: &[crate::sema::scenario::Vehicle]) -> Vec<InputInfo> {
    let mut inputs = Vec::new();
    for v in vehicles {
        for (k, ch) in CHANNELS.iter().enumerate() {
            let unit = match k {
                0..=2 => "m/s^2",
                3..=5 => "rad/s",
                _ => "rad/s^2",
            };
            inputs.push(InputInfo { name: format!("{}.{ch}", v.name), unit });
        }
    }
    inputs
}

/// The unit of an output as a column header shows it: `N`, `m/s^2`, `-` for a plain number.
pub fn unit_text(dim: Dim) -> String {
    if dim.is_none() { "-".to_string() } else { dim.si_unit() }
}
