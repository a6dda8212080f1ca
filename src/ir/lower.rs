//! Lowering: a checked [`Scenario`] to the hybrid [`System`], exactly per `docs/physics.md`.
//!
//! - §1: each mount's normal specific force `s = c3 · (f + α × r + ω × (ω × r))` and
//!   centripetal factor `W² = |ω|² − (ω · c3)²`, built from the hull input channels;
//! - §2: each particle `q̇ = v`, `v̇ = −s + W² q + ΣF / M`, where `M` is its mass plus the
//!   lumped shelf mass of every rigid-shelf contact of it that is in contact;
//! - §3: contact forces by law, gated by the contact's mode bit; touchdown by momentum balance
//!   with restitution; lift-off without a jump;
//! - §4: a flexible shelf as its own particle on a spring and damper, with two-body impacts.
//!
//! Signals the checker left as placeholders (a contact force in an output) are replaced here
//! by their equations. Start conditions that need solving are described, not solved: that
//! needs the parameter and input values of a run (see `ir::start`).

use std::collections::HashMap;

use super::system::*;
use crate::diag::Span;
use crate::expr::{ExprId, ExprPool, Func1, Func2, Node};
use crate::sema::Scenario;
use crate::sema::scenario::{ContactLaw, FatigueBlock, Shelf, Signal, Start};
use crate::sema::units::{Dim, STANDARD_GRAVITY};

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

/// Per-mount quantities every element on the mount needs.
struct MountExprs {
    s: ExprId,
    w2: ExprId,
    /// The shelf's states and constants, for a flexible shelf.
    shelf: Option<ShelfExprs>,
}

#[derive(Clone, Copy)]
struct ShelfExprs {
    q: ExprId,
    v: ExprId,
    q_index: u32,
    v_index: u32,
    mass: ExprId,
    stiffness: ExprId,
    damping: ExprId,
}

/// Lowers a checked scenario (lowering cannot fail: whatever the checker accepts lowers).
pub fn lower(scenario: Scenario) -> Lowered {
    let Scenario {
        name,
        mut pool,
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
    // Inputs: nine channels per vehicle.
    let mut inputs = Vec::new();
    for v in &vehicles {
        for (k, ch) in CHANNELS.iter().enumerate() {
            let unit = match k {
                0..=2 => "m/s^2",
                3..=5 => "rad/s",
                _ => "rad/s^2",
            };
            inputs.push(InputInfo { name: format!("{}.{ch}", v.name), unit });
        }
    }

    // States: each cargo's particles (q, v), then each flexible shelf (q, v).
    let mut states = Vec::new();
    let mut particle_q: Vec<Vec<u32>> = Vec::new();
    for c in &cargos {
        let mut qs = Vec::new();
        for p in &c.particles {
            qs.push(states.len() as u32);
            states.push(StateInfo { name: format!("{}.{}.q", c.name, p.name), unit: "m", span: p.span });
            states.push(StateInfo { name: format!("{}.{}.v", c.name, p.name), unit: "m/s", span: p.span });
        }
        particle_q.push(qs);
    }
    let mut mount_exprs = Vec::with_capacity(mounts.len());
    for m in &mounts {
        let span = m.span;
        let base = m.vehicle as u32 * 9;
        let input = |pool: &mut ExprPool, k: u32| pool.leaf(Node::Input(base + k), span);
        let f = [input(&mut pool, 0), input(&mut pool, 1), input(&mut pool, 2)];
        let w = [input(&mut pool, 3), input(&mut pool, 4), input(&mut pool, 5)];
        let a = [input(&mut pool, 6), input(&mut pool, 7), input(&mut pool, 8)];
        let r = m.at;
        let c3 = m.normal;
        // f_P = f + α × r + ω × (ω × r)
        let a_x_r = cross(&mut pool, a, r, span);
        let w_x_r = cross(&mut pool, w, r, span);
        let w_x_w_x_r = cross(&mut pool, w, w_x_r, span);
        let mut f_p = [f[0]; 3];
        for i in 0..3 {
            let t = pool.add(f[i], a_x_r[i], span);
            f_p[i] = pool.add(t, w_x_w_x_r[i], span);
        }
        let s = dot(&mut pool, c3, f_p, span);
        let ww = dot(&mut pool, w, w, span);
        let wc = dot(&mut pool, w, c3, span);
        let wc2 = pool.mul(wc, wc, span);
        let w2 = pool.sub(ww, wc2, span);
        let shelf = match &m.shelf {
            Shelf::Rigid => None,
            Shelf::Flexible { mass, stiffness, damping, span } => {
                let q_index = states.len() as u32;
                states.push(StateInfo { name: format!("{}.shelf.q", m.name), unit: "m", span: *span });
                states.push(StateInfo { name: format!("{}.shelf.v", m.name), unit: "m/s", span: *span });
                Some(ShelfExprs {
                    q: pool.leaf(Node::State(q_index), *span),
                    v: pool.leaf(Node::State(q_index + 1), *span),
                    q_index,
                    v_index: q_index + 1,
                    mass: *mass,
                    stiffness: *stiffness,
                    damping: *damping,
                })
            }
        };
        mount_exprs.push(MountExprs { s, w2, shelf });
    }

    let n_states = states.len();
    let zero = pool.constant(0.0, simulate.span);
    let mut rhs = vec![zero; n_states];
    // Sums of forces per state of velocity, and the mass each velocity equation divides by.
    let mut force: Vec<ExprId> = vec![zero; n_states];
    let mut mass: Vec<ExprId> = vec![zero; n_states];
    let mut modes = Vec::new();
    let mut guards = Vec::new();
    // Definitions of the checker's signals, filled as elements are lowered.
    let mut contact_force: HashMap<(usize, usize), ExprId> = HashMap::new();
    let mut contact_gap: HashMap<(usize, usize), ExprId> = HashMap::new();
    let mut shelf_contact_forces: Vec<Vec<ExprId>> = vec![Vec::new(); mounts.len()];
    let mut starts: Vec<StartBlock> = mounts
        .iter()
        .zip(&mount_exprs)
        .map(|(m, me)| StartBlock {
            mount: m.name.clone(),
            specific_force: me.s,
            particles: Vec::new(),
            springs: Vec::new(),
            contacts: Vec::new(),
            shelf: me.shelf.map(|s| StartShelf {
                q: s.q_index,
                v: s.v_index,
                mass: s.mass,
                stiffness: s.stiffness,
            }),
            span: m.span,
        })
        .collect();

    for (ci, c) in cargos.iter().enumerate() {
        let block = &mut starts[c.mount];
        let offset = block.particles.len();
        let q_of = |i: usize| particle_q[ci][i];
        let state = |pool: &mut ExprPool, idx: u32, span: Span| pool.leaf(Node::State(idx), span);
        for (pi, p) in c.particles.iter().enumerate() {
            let q = q_of(pi);
            mass[q as usize + 1] = p.mass;
            let how = match &c.start {
                Start::Drop(h) => StartHow::At(*h),
                Start::Settled => StartHow::Settled,
                Start::Explicit { q: qs, v: vs } => StartHow::Moving(qs[pi], vs[pi]),
            };
            block.particles.push(StartParticle { q, v: q + 1, mass: p.mass, how });
        }
        for l in &c.springs {
            let (qa, qb) = (state(&mut pool, q_of(l.a), l.span), state(&mut pool, q_of(l.b), l.span));
            let stretch = pool.sub(qb, qa, l.span);
            let f = pool.mul(l.coefficient, stretch, l.span);
            add_force(&mut pool, &mut force, q_of(l.a) as usize + 1, f, l.span);
            let nf = pool.neg(f, l.span);
            add_force(&mut pool, &mut force, q_of(l.b) as usize + 1, nf, l.span);
            block.springs.push((offset + l.a, offset + l.b, l.coefficient));
        }
        for l in &c.dampers {
            let (va, vb) = (state(&mut pool, q_of(l.a) + 1, l.span), state(&mut pool, q_of(l.b) + 1, l.span));
            let rate = pool.sub(vb, va, l.span);
            let f = pool.mul(l.coefficient, rate, l.span);
            add_force(&mut pool, &mut force, q_of(l.a) as usize + 1, f, l.span);
            let nf = pool.neg(f, l.span);
            add_force(&mut pool, &mut force, q_of(l.b) as usize + 1, nf, l.span);
        }
        let shelf = mount_exprs[c.mount].shelf;
        for (ki, k) in c.contacts.iter().enumerate() {
            let span = k.span;
            let bit = modes.len() as u32;
            modes.push(ModeInfo { name: format!("{}.{}", c.name, k.name), span });
            let in_contact = pool.leaf(Node::Mode(bit), span);
            let q_index = q_of(k.particle);
            let v_index = q_index + 1;
            let qp = state(&mut pool, q_index, span);
            let vp = state(&mut pool, v_index, span);
            let (gap, rate) = match shelf {
                None => (qp, vp),
                Some(sh) => (pool.sub(qp, sh.q, span), pool.sub(vp, sh.v, span)),
            };
            let fc = law_force(&mut pool, k.law, k.stiffness, k.damping, gap, rate, span);
            // A select, not a product with the bit: the free mode's force is exactly +0.
            let gated = pool.select(in_contact, fc, zero, span);
            add_force(&mut pool, &mut force, v_index as usize, gated, span);
            contact_force.insert((ci, ki), gated);
            contact_gap.insert((ci, ki), gap);
            // docs/physics.md §3: after every touchdown, mode := in contact, whatever the velocity
            // the impact leaves. A rebound (restitution with a heavy shelf) then leaves
            // contact at the lift-off that follows, as soon as the gap opens. Staying free
            // instead, as a "bounce", failed where the rebounds shrink towards rest: a
            // rebound too small for the event checks to see let the cargo fall through the
            // shelf unseen (kilometres in 30 s of course), where a lift-off too small to see
            // only leaves it in contact, as it physically is.
            let into_contact = pool.constant(1.0, span);
            // The rest speed: an impact whose rebound would separate the bodies slower
            // than `rest_speed` (relative speed e |v_rel⁻| after the restitution law) is
            // plastic, so that a sequence of rebounds ends after finitely many impacts
            // rather than wherever the tolerances lose it. With e = 0 nothing changes.
            let rebound = {
                let speed = pool.unary(Func1::Abs, rate, span);
                let e_speed = pool.mul(k.restitution, speed, span);
                let too_slow = pool.binary(Func2::Lt, e_speed, k.rest_speed, span);
                pool.select(too_slow, zero, k.restitution, span)
            };
            let (touchdown, stays) = match shelf {
                None => {
                    // The shelf's effective mass rides with the particle while in contact.
                    let lumped = pool.mul(in_contact, k.shelf_mass, span);
                    let m = mass[v_index as usize];
                    mass[v_index as usize] = pool.add(m, lumped, span);
                    // v⁺ = (m_p − e m_s) / (m_p + m_s) · v⁻
                    let e_ms = pool.mul(rebound, k.shelf_mass, span);
                    let num = pool.sub(c.particles[k.particle].mass, e_ms, span);
                    let den = pool.add(c.particles[k.particle].mass, k.shelf_mass, span);
                    let ratio = pool.div(num, den, span);
                    let v_new = pool.mul(ratio, vp, span);
                    (vec![(v_index, v_new)], into_contact)
                }
                Some(sh) => {
                    shelf_contact_forces[c.mount].push(gated);
                    // Two-body impact with restitution e, written about the common
                    // velocity v_c = (m_p v_p + m_sh v_sh) / (m_p + m_sh):
                    //   v_p⁺ = v_c − e m_sh/(m_p+m_sh) (v_p − v_sh),
                    //   v_sh⁺ = v_c + e m_p/(m_p+m_sh) (v_p − v_sh),
                    // which is docs/physics.md §4's form rearranged. With e = 0 both are v_c
                    // exactly, so the relative velocity after is exactly 0 (the form
                    // `v_p − (1+e) w (v_p − v_sh)` left a rounding residue of either sign).
                    let mp = c.particles[k.particle].mass;
                    let total = pool.add(mp, sh.mass, span);
                    let rel = pool.sub(vp, sh.v, span);
                    let wp = pool.div(sh.mass, total, span);
                    let wsh = pool.div(mp, total, span);
                    let pull = pool.mul(wp, rel, span);
                    let common = pool.sub(vp, pull, span);
                    let e_rel = pool.mul(rebound, rel, span);
                    let dp = pool.mul(wp, e_rel, span);
                    let dsh = pool.mul(wsh, e_rel, span);
                    let vp_new = pool.sub(common, dp, span);
                    let vsh_new = pool.add(common, dsh, span);
                    (vec![(v_index, vp_new), (sh.v_index, vsh_new)], into_contact)
                }
            };
            let free = vec![(bit, false)];
            let touching = vec![(bit, true)];
            let touchdown_reset = Reset { jumps: touchdown, modes: vec![(bit, stays)] };
            let lift_off_reset = Reset { jumps: Vec::new(), modes: vec![(bit, zero)] };
            guards.push(Guard {
                name: format!("{}.{}", c.name, k.name),
                function: gap,
                arms: vec![
                    Arm {
                        when: free,
                        direction: Crossing::Falling,
                        kind: EventKind::Touchdown,
                        reset: touchdown_reset,
                    },
                    Arm {
                        when: touching,
                        direction: Crossing::Rising,
                        kind: EventKind::LiftOff,
                        reset: lift_off_reset,
                    },
                ],
                body: (v_index, c.particles[k.particle].mass),
                impact: Some(ImpactCause {
                    restitution: k.restitution,
                    rest_speed: k.rest_speed,
                    struck_mass: shelf.map_or(k.shelf_mass, |sh| sh.mass),
                    flexible_shelf: shelf.is_some(),
                }),
                span,
            });
            block.contacts.push(StartContact {
                particle: offset + k.particle,
                stiffness: k.stiffness,
                shelf_mass: if shelf.is_some() { zero } else { k.shelf_mass },
                bit,
            });
        }
        // The equations of the particles.
        let me = &mount_exprs[c.mount];
        for (pi, p) in c.particles.iter().enumerate() {
            let q_index = q_of(pi) as usize;
            let span = p.span;
            let q = pool.leaf(Node::State(q_index as u32), span);
            let v = pool.leaf(Node::State(q_index as u32 + 1), span);
            rhs[q_index] = v;
            rhs[q_index + 1] = acceleration(&mut pool, me, q, force[q_index + 1], mass[q_index + 1], span);
        }
    }
    for (mi, me) in mount_exprs.iter().enumerate() {
        let Some(sh) = me.shelf else { continue };
        let span = mounts[mi].span;
        // m_sh q̈_sh = −m_sh s + m_sh W² q_sh − k_sh q_sh − c_sh v_sh − ΣF_c
        let spring = pool.mul(sh.stiffness, sh.q, span);
        let damper = pool.mul(sh.damping, sh.v, span);
        let mut f = pool.add(spring, damper, span);
        f = pool.neg(f, span);
        for &fc in &shelf_contact_forces[mi] {
            f = pool.sub(f, fc, span);
        }
        rhs[sh.q_index as usize] = sh.v;
        rhs[sh.v_index as usize] = acceleration(&mut pool, me, sh.q, f, sh.mass, span);
    }

    // Signals: what each placeholder stands for.
    let gn = pool.constant(STANDARD_GRAVITY, simulate.span);
    let mut signal_defs = Vec::with_capacity(signals.len());
    for s in &signals {
        let def = match *s {
            Signal::ParticleQ { cargo, particle } => {
                pool.leaf(Node::State(particle_q[cargo][particle]), cargos[cargo].span)
            }
            Signal::ParticleV { cargo, particle } => {
                pool.leaf(Node::State(particle_q[cargo][particle] + 1), cargos[cargo].span)
            }
            Signal::ContactForce { cargo, contact } => contact_force[&(cargo, contact)],
            Signal::ContactGap { cargo, contact } => contact_gap[&(cargo, contact)],
            Signal::SpecificForce { mount } => mount_exprs[mount].s,
            Signal::Gload { mount } => pool.div(mount_exprs[mount].s, gn, mounts[mount].span),
            Signal::ShelfForce { mount } => match mount_exprs[mount].shelf {
                Some(sh) => {
                    let span = mounts[mount].span;
                    let spring = pool.mul(sh.stiffness, sh.q, span);
                    let damper = pool.mul(sh.damping, sh.v, span);
                    let sum = pool.add(spring, damper, span);
                    pool.neg(sum, span)
                }
                None => zero,
            },
            Signal::ShelfQ { mount } => mount_exprs[mount].shelf.map_or(zero, |sh| sh.q),
        };
        signal_defs.push(def);
    }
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
        guards,
        outputs: system_outputs,
        output_rates,
        guard_rates,
        switches,
        switch_rates,
        curved_outputs,
        starts,
        simulate,
        constraints,
    };
    Lowered { system, fatigue, fatigue_outputs }
}

/// `−s + W² q + F / M`.
fn acceleration(
    pool: &mut ExprPool,
    me: &MountExprs,
    q: ExprId,
    force: ExprId,
    mass: ExprId,
    span: Span,
) -> ExprId {
    let neg_s = pool.neg(me.s, span);
    let centripetal = pool.mul(me.w2, q, span);
    let kinematic = pool.add(neg_s, centripetal, span);
    let per_mass = pool.div(force, mass, span);
    pool.add(kinematic, per_mass, span)
}

fn add_force(pool: &mut ExprPool, force: &mut [ExprId], index: usize, f: ExprId, span: Span) {
    force[index] = pool.add(force[index], f, span);
}

/// The contact force while in contact, by law (docs/physics.md §3).
fn law_force(
    pool: &mut ExprPool,
    law: ContactLaw,
    k: ExprId,
    c: ExprId,
    gap: ExprId,
    rate: ExprId,
    span: Span,
) -> ExprId {
    let zero = pool.constant(0.0, span);
    let kq = pool.mul(k, gap, span);
    let neg_kq = pool.neg(kq, span);
    let cv = pool.mul(c, rate, span);
    let neg_cv = pool.neg(cv, span);
    match law {
        ContactLaw::CompressionOnly => {
            let damping = pool.binary(Func2::Max, zero, neg_cv, span);
            pool.add(neg_kq, damping, span)
        }
        ContactLaw::Clipped => {
            let total = pool.sub(neg_kq, cv, span);
            pool.binary(Func2::Max, zero, total, span)
        }
        ContactLaw::Linear => pool.sub(neg_kq, cv, span),
    }
}

fn cross(pool: &mut ExprPool, a: [ExprId; 3], b: [ExprId; 3], span: Span) -> [ExprId; 3] {
    let mut out = [a[0]; 3];
    for (i, o) in out.iter_mut().enumerate() {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let p = pool.mul(a[j], b[k], span);
        let m = pool.mul(a[k], b[j], span);
        *o = pool.sub(p, m, span);
    }
    out
}

fn dot(pool: &mut ExprPool, a: [ExprId; 3], b: [ExprId; 3], span: Span) -> ExprId {
    let mut sum = pool.mul(a[0], b[0], span);
    for i in 1..3 {
        let p = pool.mul(a[i], b[i], span);
        sum = pool.add(sum, p, span);
    }
    sum
}

/// The unit of an output as a column header shows it: `N`, `m/s^2`, `-` for a plain number.
pub fn unit_text(dim: Dim) -> String {
    if dim.is_none() { "-".to_string() } else { dim.si_unit() }
}
