//! A contact's friction (docs/physics.md §8): the elasto-plastic bristle model of Dupont et
//! al. (2002) in the plane's tangent plane. Two states, the bristle deflection `z_b`, reset
//! to 0 at every touchdown and held while the contact is free (where its force is 0 whatever
//! it is); with `ẑ = z_b / |z_b|` and the plastic fraction `α(|z_b|)`:
//!
//! ```text
//! ż_b = v_t − α (v_t · ẑ)₊ z_b / z_max
//! F_t = −μ F_n sat((z_b + τ (1 − α) ż_b) / z_max),   sat(x) = x / max(1, |x|)
//! ```
//!
//! Its signal is `|F_t| = μ F_n |x| / max(1, |x|)`.

use super::contact::ContactSignals;
use super::cx::LowerCx;
use crate::diag::Span;
use crate::expr::{ExprId, ExprPool, Func1, Func2, Node};
use crate::ir::system::ParticleStates;
use crate::sema::scenario::Friction;

/// One tangent direction of a plane: the particle's body along it and the name of the axis.
#[derive(Clone, Copy)]
pub(super) struct Tangent {
    /// The particle's coordinate and velocity along it.
    pub(super) body: ParticleStates,
    /// `x`, `y` or `z`.
    pub(super) axis: &'static str,
}

/// The bristle's states, as the start needs them.
pub(super) struct Bristle {
    /// Its deflection along each tangent, state indices.
    pub(super) states: [u32; 2],
    /// `|F_t|`, N.
    pub(super) magnitude: ExprId,
}

/// Adds the friction of the contact `name` (lowered already: `contact`) on a rigid tangent
/// plane spanned by `tangents`.
pub(super) fn lower(
    cx: &mut LowerCx,
    name: &str,
    contact: &ContactSignals,
    friction: &Friction,
    tangents: [Tangent; 2],
    span: Span,
) -> Bristle {
    let Friction { mu, presliding: z_max, breakaway: z_ba, damping: tau } = *friction;
    let zero = cx.zero;
    let bristle = cx.add_coordinate(
        name,
        (&format!("zb_{}", tangents[0].axis), "m"),
        (&format!("zb_{}", tangents[1].axis), "m"),
        1.0,
        span,
    );
    let states = [bristle.q, bristle.v];
    let z = states.map(|i| cx.state(i, span));
    let v = tangents.map(|t| cx.state(t.body.v, span));
    let in_contact = cx.pool.leaf(Node::Mode(contact.bit), span);
    let pool = &mut cx.pool;
    let one = pool.constant(1.0, span);
    let half = pool.constant(0.5, span);
    let norm = |pool: &mut ExprPool, a: [ExprId; 2]| {
        let aa = pool.mul(a[0], a[0], span);
        let bb = pool.mul(a[1], a[1], span);
        let sum = pool.add(aa, bb, span);
        pool.unary(Func1::Sqrt, sum, span)
    };
    let size = norm(pool, z);
    // α(|z_b|): 0 up to z_ba, 1 from z_max, a half sine between.
    let alpha = {
        let mid_sum = pool.add(z_max, z_ba, span);
        let mid = pool.mul(half, mid_sum, span);
        let from_mid = pool.sub(size, mid, span);
        let width = pool.sub(z_max, z_ba, span);
        let pi = pool.constant(std::f64::consts::PI, span);
        let turned = pool.mul(pi, from_mid, span);
        let phase = pool.div(turned, width, span);
        let sine = pool.unary(Func1::Sin, phase, span);
        let half_sine = pool.mul(half, sine, span);
        let smooth = pool.add(half, half_sine, span);
        let past_max = pool.binary(Func2::Le, z_max, size, span);
        let plastic = pool.select(past_max, one, smooth, span);
        let elastic = pool.binary(Func2::Le, size, z_ba, span);
        pool.select(elastic, zero, plastic, span)
    };
    // ż_b: the loading part of v_t along ẑ flows plastically. Beyond z_ba, |z_b| > 0.
    let along = {
        let a = pool.mul(v[0], z[0], span);
        let b = pool.mul(v[1], z[1], span);
        pool.add(a, b, span)
    };
    let loading = pool.binary(Func2::Max, zero, along, span);
    // Divided by |z_b|, which exceeds z_ba wherever α > 0: bounded below by z_ba (or, with
    // z_ba = 0, by 1e-9 z_max, where α is 0 to within 1e-17), so that neither branch of the
    // run's switch handling ever meets 0/0.
    let floor = {
        let tiny = pool.constant(1e-9, span);
        let least = pool.mul(tiny, z_max, span);
        pool.binary(Func2::Max, z_ba, least, span)
    };
    let divisor = pool.binary(Func2::Max, size, floor, span);
    let rate = [0, 1].map(|k| {
        let flow = pool.mul(alpha, loading, span);
        let scaled = pool.mul(flow, z[k], span);
        let per = pool.mul(divisor, z_max, span);
        let plastic = pool.div(scaled, per, span);
        pool.sub(v[k], plastic, span)
    });
    // F_t = −μ F_n sat((z_b + τ (1 − α) ż_b) / z_max).
    // Every law's force is clipped: a compression-only or clipped contact's force is only
    // negative by rounding, at the instant of a lift-off, and friction never pulls.
    let normal = pool.binary(Func2::Max, zero, contact.force, span);
    let elastic_share = pool.sub(one, alpha, span);
    let tau_share = pool.mul(tau, elastic_share, span);
    let x = [0, 1].map(|k| {
        let damped = pool.mul(tau_share, rate[k], span);
        let total = pool.add(z[k], damped, span);
        pool.div(total, z_max, span)
    });
    let x_size = norm(pool, x);
    let limit = pool.binary(Func2::Max, one, x_size, span);
    let mu_n = pool.mul(mu, normal, span);
    let forces = [0, 1].map(|k| {
        let sat = pool.div(x[k], limit, span);
        let f = pool.mul(mu_n, sat, span);
        pool.neg(f, span)
    });
    let ratio = pool.div(x_size, limit, span);
    let magnitude = pool.mul(mu_n, ratio, span);
    for (t, f) in tangents.iter().zip(forces) {
        cx.add_force(t.body, f, span);
    }
    // The bristle is held while free, and set to 0 at touchdown.
    for (k, &state) in states.iter().enumerate() {
        let held = cx.pool.select(in_contact, rate[k], zero, span);
        cx.late_rates.push((state, held));
        cx.guards[contact.guard].arms[0].reset.jumps.push((state, zero));
    }
    Bristle { states, magnitude }
}
