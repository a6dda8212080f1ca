//! The particle (docs/physics.md §2): a body moving along its mount's normal, `q̇ = v`,
//! `v̇ = −s + W² q + ΣF / M`, where `M` is its mass plus whatever its contacts lump with it;
//! how it starts (§5); its signals, its height and velocity.

use super::cx::LowerCx;
use super::mount::MountFrame;
use crate::expr::ExprId;
use crate::ir::system::{ParticleStates, StartHow, StartParticle};
use crate::sema::scenario::{Particle, Start};

/// Adds the states of a cargo's particle: `CARGO.PARTICLE.q`, `.v`.
pub(super) fn add(cx: &mut LowerCx, cargo: &str, p: &Particle) -> ParticleStates {
    cx.add_body(&format!("{cargo}.{}", p.name), p.span)
}

/// Sets the particle's mass and how it starts (the `index`-th particle of its cargo).
pub(super) fn start(
    cx: &mut LowerCx,
    block: usize,
    states: ParticleStates,
    p: &Particle,
    start: &Start,
    index: usize,
) {
    cx.set_mass(states, p.mass);
    let how = match start {
        Start::Drop(h) => StartHow::At(*h),
        Start::Settled => StartHow::Settled,
        Start::Explicit { q, v } => StartHow::Moving(q[index], v[index]),
    };
    cx.starts[block].particles.push(StartParticle { states, mass: p.mass, how });
}

/// The particle's equations, once every force on it is known.
pub(super) fn equations(
    cx: &mut LowerCx,
    frame: &MountFrame,
    states: ParticleStates,
    p: &Particle,
    rhs: &mut [ExprId],
) {
    let span = p.span;
    let q = cx.state(states.q, span);
    let v = cx.state(states.v, span);
    let (force, mass) = cx.force_and_mass(states);
    rhs[states.q as usize] = v;
    rhs[states.v as usize] = frame.acceleration(&mut cx.pool, q, force, mass, span);
}
