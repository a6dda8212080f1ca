//! A cargo that moves in three dimensions (docs/physics.md §8): its particles' states across
//! the normal, the hull motion in the mount frame B, the equations of motion with the Euler,
//! centripetal and Coriolis terms, the lateral springs and dampers, the planes of its box
//! (walls and lid) as contacts, and what its start adds.
//!
//! Along e3 a 3-D particle keeps the 1-D particle's states (`q`, `v`) and equation, with the
//! terms that vanish at `x = y = 0`, `ẋ = ẏ = 0` added; across it, `x`, `vx`, `y`, `vy`.

use super::cx::LowerCx;
use super::link::{self, LinkKind};
use super::mount::{MountFrame, cross, dot};
use crate::diag::Span;
use crate::expr::{ExprId, ExprPool};
use crate::ir::system::{ParticleStates, StartBox};
use crate::sema::scenario::{BoxInterior, Cargo, Link, Particle, Space, Start, Surface, WALL_PLANES};

/// The names of the mount frame's axes.
pub(super) const AXES: [&str; 3] = ["x", "y", "z"];

/// One plane of a contact's surface.
pub(super) struct Plane {
    /// Its name within the contact (`x_lo`), empty for a single plane.
    pub(super) name: &'static str,
    /// The axis of its normal: 0 (e1), 1 (e2), 2 (e3).
    pub(super) axis: usize,
    /// For a wall or the lid, where it is and whether it bounds the coordinate from above;
    /// `None` for the floor (the mount's shelf, flexible shelf or modal structure).
    pub(super) bound: Option<(ExprId, bool)>,
    /// The axes of its tangent plane.
    pub(super) tangents: [usize; 2],
}

/// The planes of a contact on `surface` in a cargo moving in `space` (none for walls or a lid
/// the checker refused).
pub(super) fn planes(surface: Surface, space: &Space) -> Vec<Plane> {
    let interior = match space {
        Space::ThreeD(interior) => Some(interior),
        Space::Normal => None,
    };
    match surface {
        Surface::Floor => vec![Plane { name: "", axis: 2, bound: None, tangents: [0, 1] }],
        Surface::Lid => match interior.and_then(|b| b.lid) {
            Some(lid) => vec![Plane { name: "", axis: 2, bound: Some((lid, true)), tangents: [0, 1] }],
            None => Vec::new(),
        },
        Surface::Walls => match interior.and_then(|b| b.walls) {
            Some(w) => WALL_PLANES
                .iter()
                .enumerate()
                .map(|(i, &name)| {
                    let axis = i / 2;
                    Plane { name, axis, bound: Some((w[i], i % 2 == 1)), tangents: [1 - axis, 2] }
                })
                .collect(),
            None => Vec::new(),
        },
    }
}

/// What a 3-D cargo's start adds across the normal, before its contacts add their holds and
/// planes: its particles (at `offset` in the start block) and lateral springs.
pub(super) fn start_box(
    c: &Cargo,
    interior: &BoxInterior,
    offset: usize,
    lateral: &[Option<[ParticleStates; 2]>],
    motion: Option<&BoxMotion>,
    zero: ExprId,
) -> StartBox {
    StartBox {
        cargo: c.name.clone(),
        settled: matches!(c.start, Start::Settled),
        particles: lateral.iter().enumerate().filter_map(|(i, l)| Some((offset + i, (*l)?))).collect(),
        names: c.particles.iter().enumerate().map(|(i, p)| (offset + i, p.name.clone())).collect(),
        at: interior.at,
        lateral_force: motion.map_or([zero; 2], |m| [m.f[0], m.f[1]]),
        springs: c.springs.iter().map(|l| (offset + l.a, offset + l.b, l.lateral)).collect(),
        holds: Vec::new(),
        planes: Vec::new(),
        span: c.span,
    }
}

/// The hull motion in the mount frame B, over inputs.
pub(super) struct BoxMotion {
    /// `f_B`: the specific force at the mount point along e1, e2, e3 (e3's is the frame's `s`).
    pub(super) f: [ExprId; 3],
    /// `ω_B` and `α_B`.
    w: [ExprId; 3],
    alpha: [ExprId; 3],
    /// `|ω|²` and the frame's centripetal factor `W² = |ω|² − ω_3²`.
    w_squared: ExprId,
    w2: ExprId,
    /// `−s`, shared with the 1-D form.
    s: ExprId,
}

/// The mount frame's axes `e1, e2, e3` in hull axes, and the hull motion in them.
pub(super) fn motion(
    pool: &mut ExprPool,
    frame: &MountFrame,
    e1: [ExprId; 3],
    e3: [ExprId; 3],
    span: Span,
) -> BoxMotion {
    let e2 = cross(pool, e3, e1, span);
    let along = |pool: &mut ExprPool, v: [ExprId; 3]| [dot(pool, e1, v, span), dot(pool, e2, v, span)];
    let [f1, f2] = along(pool, frame.f_p);
    let [w1, w2] = along(pool, frame.w);
    let [a1, a2] = along(pool, frame.alpha);
    let a3 = dot(pool, e3, frame.alpha, span);
    BoxMotion {
        f: [f1, f2, frame.s],
        w: [w1, w2, frame.w_normal],
        alpha: [a1, a2, a3],
        w_squared: frame.w_squared,
        w2: frame.w2,
        s: frame.s,
    }
}

/// Adds a 3-D particle's states across the normal: `CARGO.PARTICLE.x`, `.vx`, `.y`, `.vy`.
pub(super) fn add_lateral(cx: &mut LowerCx, cargo: &str, p: &Particle) -> [ParticleStates; 2] {
    let name = format!("{cargo}.{}", p.name);
    ["x", "y"].map(|a| cx.add_coordinate(&name, (a, "m"), (&format!("v{a}"), "m/s"), 1.0, p.span))
}

/// The particle's three bodies, e1, e2, e3.
pub(super) fn axes(normal: ParticleStates, lateral: [ParticleStates; 2]) -> [ParticleStates; 3] {
    [lateral[0], lateral[1], normal]
}

/// Sets the mass of the particle's bodies across the normal.
pub(super) fn set_lateral_mass(cx: &mut LowerCx, lateral: [ParticleStates; 2], mass: ExprId) {
    for body in lateral {
        cx.set_mass(body, mass);
    }
}

/// A spring's or damper's lateral force on its two particles: `k_t (x_b − x_a)` on `a`
/// along e1 and e2, the opposite on `b`.
pub(super) fn lateral_link(
    cx: &mut LowerCx,
    kind: LinkKind,
    l: &Link,
    (a, b): ([ParticleStates; 2], [ParticleStates; 2]),
) {
    for (ba, bb) in a.into_iter().zip(b) {
        link::couple(cx, kind, l.lateral, (ba, bb), l.span);
    }
}

/// The particle's equations (docs/physics.md §8), once every force on it is known:
/// `ρ̈ = −[f_B + α_B × ρ + ω_B × (ω_B × ρ) + 2 ω_B × ρ̇] + F / M`, per component, each with
/// its own mass `M` (a plane's lumped mass rides along its normal only). Along e3 it is
/// written as the 1-D form `−s + W² z + F / M` less the terms that vanish on the normal.
pub(super) fn equations(
    cx: &mut LowerCx,
    motion: &BoxMotion,
    bodies: [ParticleStates; 3],
    span: Span,
    rhs: &mut [ExprId],
) {
    let rho = bodies.map(|b| cx.state(b.q, span));
    let rate = bodies.map(|b| cx.state(b.v, span));
    let pool = &mut cx.pool;
    let BoxMotion { f, w, alpha, w_squared, w2, s } = *motion;
    let euler = cross(pool, alpha, rho, span);
    let coriolis_half = cross(pool, w, rate, span);
    let w_rho = dot(pool, w, rho, span);
    let mut kinematic = [f[0]; 3];
    for k in 0..2 {
        // (ω × (ω × ρ))_k = ω_k (ω · ρ) − ρ_k |ω|²
        let a = pool.mul(w[k], w_rho, span);
        let b = pool.mul(rho[k], w_squared, span);
        let centripetal = pool.sub(a, b, span);
        let coriolis = pool.add(coriolis_half[k], coriolis_half[k], span);
        let t1 = pool.add(f[k], euler[k], span);
        let t2 = pool.add(t1, centripetal, span);
        let t3 = pool.add(t2, coriolis, span);
        kinematic[k] = pool.neg(t3, span);
    }
    // Along e3: (ω × (ω × ρ))_3 = −W² z + ω_3 (ω_1 x + ω_2 y).
    let neg_s = pool.neg(s, span);
    let centripetal = pool.mul(w2, rho[2], span);
    let normal = pool.add(neg_s, centripetal, span);
    let wx = pool.mul(w[0], rho[0], span);
    let wy = pool.mul(w[1], rho[1], span);
    let across = pool.add(wx, wy, span);
    let centripetal_across = pool.mul(w[2], across, span);
    let coriolis = pool.add(coriolis_half[2], coriolis_half[2], span);
    let euler_centripetal = pool.add(euler[2], centripetal_across, span);
    let extra = pool.add(euler_centripetal, coriolis, span);
    kinematic[2] = pool.sub(normal, extra, span);
    for (k, body) in bodies.into_iter().enumerate() {
        let (force, mass) = cx.force_and_mass(body);
        let per_mass = cx.pool.div(force, mass, span);
        rhs[body.q as usize] = rate[k];
        rhs[body.v as usize] = cx.pool.add(kinematic[k], per_mass, span);
    }
}
