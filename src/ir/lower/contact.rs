//! The contact of a particle with its mount's shelf (docs/physics.md §3, §4): its force by
//! law, gated by its mode bit; its guard, the gap, with two arms: free, a falling gap is a
//! touchdown (the momentum balance with restitution and the rest speed, then the bit set);
//! in contact, a rising gap is a lift-off (the bit cleared). On a rigid shelf the shelf's
//! effective mass rides with the particle while in contact; on a flexible one the impact is
//! between two bodies; on a modal structure (§7) between the particle and the structure's
//! modes at the contact's point. Its signals: its force and its gap.

use super::cx::LowerCx;
use super::modal::ModalStructureLowering;
use super::shelf::FlexibleShelf;
use crate::diag::Span;
use crate::expr::{ExprId, ExprPool, Func1, Func2, Node};
use crate::ir::system::{
    Arm, Crossing, EventKind, Guard, ImpactCause, ParticleStates, Reset, StartContact, Struck,
};
use crate::sema::scenario::{Contact, ContactLaw};

/// A lowered contact's signals, and what its friction builds on.
#[derive(Debug, Clone, Copy)]
pub(super) struct ContactSignals {
    /// The normal force between the particle and the surface, N (exactly +0 when free).
    pub(super) force: ExprId,
    /// The gap, m.
    pub(super) gap: ExprId,
    /// The friction force `|F_t|`, N (0 without friction).
    pub(super) friction: ExprId,
    /// Its mode bit (set: in contact).
    pub(super) bit: u32,
    /// Its guard, whose first arm is the touchdown.
    pub(super) guard: usize,
}

/// The particle a contact acts on, with its mass and its index in the start block.
pub(super) struct Particle {
    pub(super) states: ParticleStates,
    pub(super) mass: ExprId,
    pub(super) start_index: usize,
}

/// What a contact's particle stands on.
#[derive(Clone, Copy)]
pub(super) enum Surface<'a> {
    /// The rigid shelf `q = 0`.
    Rigid,
    /// A flexible shelf.
    Shelf(&'a FlexibleShelf),
    /// A modal structure at one of its contact points.
    Modal(&'a ModalStructureLowering<'a>, usize),
    /// A rigid plane of a 3-D cargo's box across the particle's coordinate at `at`: a wall
    /// or the lid (docs/physics.md §8). `above`: the plane bounds the coordinate from above
    /// (`x_hi`, `y_hi`, the lid), so the gap is `at − q`; else from below, `q − at`.
    Bound { at: ExprId, above: bool },
}

/// Lowers contact `k` of cargo `cargo` (named `CARGO.CONTACT`) on its particle, onto
/// `surface`, in start block `block`.
pub(super) fn lower(
    cx: &mut LowerCx,
    name: String,
    k: &Contact,
    particle: &Particle,
    surface: Surface,
    block: usize,
) -> ContactSignals {
    let span = k.span;
    let zero = cx.zero;
    let bit = cx.add_mode(name.clone(), span);
    let in_contact = cx.pool.leaf(Node::Mode(bit), span);
    let ParticleStates { q: q_index, v: v_index } = particle.states;
    let qp = cx.state(q_index, span);
    let vp = cx.state(v_index, span);
    let pool = &mut cx.pool;
    let (gap, rate) = match surface {
        Surface::Rigid => (qp, vp),
        Surface::Bound { at, above: false } => (pool.sub(qp, at, span), vp),
        Surface::Bound { at, above: true } => (pool.sub(at, qp, span), pool.neg(vp, span)),
        Surface::Shelf(sh) => (pool.sub(qp, sh.q, span), pool.sub(vp, sh.v, span)),
        Surface::Modal(structure, point) => {
            let (u, u_rate) = structure.point_motion(pool, point);
            (pool.sub(qp, u, span), pool.sub(vp, u_rate, span))
        }
    };
    let fc = law_force(pool, k.law, (k.stiffness, k.damping), (gap, rate), span);
    // A select, not a product with the bit: the free mode's force is exactly +0.
    let gated = pool.select(in_contact, fc, zero, span);
    let on_particle = match surface {
        Surface::Bound { above: true, .. } => pool.neg(gated, span),
        _ => gated,
    };
    cx.add_force(particle.states, on_particle, span);
    // docs/physics.md §3: after every touchdown, mode := in contact, whatever the velocity
    // the impact leaves. A rebound (restitution with a heavy shelf) then leaves contact at
    // the lift-off that follows, as soon as the gap opens. Staying free instead, as a
    // "bounce", failed where the rebounds shrink towards rest: a rebound too small for the
    // event checks to see let the cargo fall through the shelf unseen (kilometres in 30 s of
    // course), where a lift-off too small to see only leaves it in contact, as it physically
    // is.
    let pool = &mut cx.pool;
    let into_contact = pool.constant(1.0, span);
    // The rest speed: an impact whose rebound would separate the bodies slower than
    // `rest_speed` (relative speed e |v_rel⁻| after the restitution law) is plastic, so that
    // a sequence of rebounds ends after finitely many impacts rather than wherever the
    // tolerances lose it. With e = 0 nothing changes.
    let rebound = {
        let speed = pool.unary(Func1::Abs, rate, span);
        let e_speed = pool.mul(k.restitution, speed, span);
        let too_slow = pool.binary(Func2::Lt, e_speed, k.rest_speed, span);
        pool.select(too_slow, zero, k.restitution, span)
    };
    let mp = particle.mass;
    let jumps = match surface {
        Surface::Rigid | Surface::Bound { .. } => {
            // The shelf's effective mass rides with the particle while in contact (along the
            // plane's normal only: this body is the particle's coordinate across the plane).
            let lumped = pool.mul(in_contact, k.shelf_mass, span);
            cx.add_mass(particle.states, lumped, span);
            let pool = &mut cx.pool;
            // v⁺ = (m_p − e m_s) / (m_p + m_s) · v⁻ (of either sign of the normal)
            let e_ms = pool.mul(rebound, k.shelf_mass, span);
            let num = pool.sub(mp, e_ms, span);
            let den = pool.add(mp, k.shelf_mass, span);
            let ratio = pool.div(num, den, span);
            let v_new = pool.mul(ratio, vp, span);
            vec![(v_index, v_new)]
        }
        Surface::Modal(structure, point) => {
            // docs/physics.md §7: with the relative normal velocity w = v_p − Σ φ_j η̇_j,
            //   P = −(1 + e) w / (1/m_p + Σ φ_j²),  v_p += P / m_p,  η̇_j −= φ_j P.
            let phi = structure.shapes(point);
            let one = pool.constant(1.0, span);
            let inv_mp = pool.div(one, mp, span);
            let s = pool.constant(structure.flexibility(point), span);
            let den = pool.add(inv_mp, s, span);
            let one_e = pool.add(one, rebound, span);
            let push = pool.mul(one_e, rate, span);
            let per = pool.div(push, den, span);
            let impulse = pool.neg(per, span);
            let dv = pool.mul(impulse, inv_mp, span);
            let mut jumps = vec![(v_index, pool.add(vp, dv, span))];
            for ((&c, rate_state), eta_rate) in phi.iter().zip(structure.rate_states()).zip(structure.rates())
            {
                if c != 0.0 {
                    let k = pool.constant(c, span);
                    let d = pool.mul(k, impulse, span);
                    jumps.push((rate_state, pool.sub(eta_rate, d, span)));
                }
            }
            jumps
        }
        Surface::Shelf(sh) => {
            // Two-body impact with restitution e, written about the common velocity
            // v_c = (m_p v_p + m_sh v_sh) / (m_p + m_sh):
            //   v_p⁺ = v_c − e m_sh/(m_p+m_sh) (v_p − v_sh),
            //   v_sh⁺ = v_c + e m_p/(m_p+m_sh) (v_p − v_sh),
            // which is docs/physics.md §4's form rearranged. With e = 0 both are v_c exactly,
            // so the relative velocity after is exactly 0 (the form `v_p − (1+e) w (v_p −
            // v_sh)` left a rounding residue of either sign).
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
            vec![(v_index, vp_new), (sh.states.v, vsh_new)]
        }
    };
    let touchdown = Arm {
        when: vec![(bit, false)],
        direction: Crossing::Falling,
        kind: EventKind::Touchdown,
        reset: Reset { jumps, modes: vec![(bit, into_contact)] },
    };
    let lift_off = Arm {
        when: vec![(bit, true)],
        direction: Crossing::Rising,
        kind: EventKind::LiftOff,
        reset: Reset { jumps: Vec::new(), modes: vec![(bit, zero)] },
    };
    let guard = cx.guards.len();
    cx.guards.push(Guard {
        name,
        function: gap,
        arms: vec![touchdown, lift_off],
        body: (v_index, mp),
        impact: Some(ImpactCause {
            restitution: k.restitution,
            rest_speed: k.rest_speed,
            struck_mass: match surface {
                Surface::Rigid | Surface::Bound { .. } => k.shelf_mass,
                Surface::Shelf(sh) => sh.mass,
                Surface::Modal(structure, point) => {
                    cx.pool.constant(1.0 / structure.flexibility(point), span)
                }
            },
            struck: match surface {
                Surface::Rigid | Surface::Bound { .. } => Struck::LumpedMass,
                Surface::Shelf(_) => Struck::FlexibleShelf,
                Surface::Modal(..) => Struck::ModalStructure,
            },
        }),
        span,
    });
    // The walls and the lid take no part in the static solve along the normal: a settled
    // cargo starts free of them (the start checks that it is inside).
    if !matches!(surface, Surface::Bound { .. }) {
        cx.starts[block].contacts.push(StartContact {
            particle: particle.start_index,
            stiffness: k.stiffness,
            shelf_mass: if matches!(surface, Surface::Rigid) { k.shelf_mass } else { zero },
            bit,
            point: match surface {
                Surface::Modal(structure, point) => Some(structure.shapes(point).to_vec()),
                _ => None,
            },
        });
    }
    ContactSignals { force: gated, gap, friction: zero, bit, guard }
}

/// The contact force while in contact, by law (docs/physics.md §3).
fn law_force(
    pool: &mut ExprPool,
    law: ContactLaw,
    (k, c): (ExprId, ExprId),
    (gap, rate): (ExprId, ExprId),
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
