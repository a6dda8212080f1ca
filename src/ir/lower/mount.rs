//! The mount (docs/physics.md §1): the mount point's normal specific force
//! `s = c3 · (f + α × r + ω × (ω × r))` and centripetal factor `W² = |ω|² − (ω · c3)²` from
//! its vehicle's nine input channels, and the acceleration every body on the mount feels,
//! `−s + W² q + F / M`. Its signals: `s` and the g-load `s / gn`.

use super::cx::LowerCx;
use crate::diag::Span;
use crate::expr::{ExprId, ExprPool, Node};
use crate::sema::scenario::Mount;

/// Per-mount quantities every element on the mount needs.
pub(super) struct MountFrame {
    /// The normal specific force `s`, m/s².
    pub(super) s: ExprId,
    /// The centripetal factor `W²`, 1/s².
    pub(super) w2: ExprId,
    /// The specific force at the mount point `f_P`, hull axes, m/s².
    pub(super) f_p: [ExprId; 3],
    /// The hull's angular velocity `ω` and acceleration `α`, hull axes.
    pub(super) w: [ExprId; 3],
    pub(super) alpha: [ExprId; 3],
    /// `ω · c3` and `|ω|²`.
    pub(super) w_normal: ExprId,
    pub(super) w_squared: ExprId,
}

/// Builds the mount's frame quantities from its vehicle's channels (nine per vehicle in `u`).
pub(super) fn frame(cx: &mut LowerCx, m: &Mount) -> MountFrame {
    let pool = &mut cx.pool;
    let span = m.span;
    let base = m.vehicle as u32 * 9;
    let mut input = |k: u32| pool.leaf(Node::Input(base + k), span);
    let f = [input(0), input(1), input(2)];
    let w = [input(3), input(4), input(5)];
    let a = [input(6), input(7), input(8)];
    let r = m.at;
    let c3 = m.normal;
    // f_P = f + α × r + ω × (ω × r)
    let a_x_r = cross(pool, a, r, span);
    let w_x_r = cross(pool, w, r, span);
    let w_x_w_x_r = cross(pool, w, w_x_r, span);
    let mut f_p = [f[0]; 3];
    for i in 0..3 {
        let t = pool.add(f[i], a_x_r[i], span);
        f_p[i] = pool.add(t, w_x_w_x_r[i], span);
    }
    let s = dot(pool, c3, f_p, span);
    let ww = dot(pool, w, w, span);
    let wc = dot(pool, w, c3, span);
    let wc2 = pool.mul(wc, wc, span);
    let w2 = pool.sub(ww, wc2, span);
    MountFrame { s, w2, f_p, w, alpha: a, w_normal: wc, w_squared: ww }
}

impl MountFrame {
    /// `−s + W² q + F / M`: the acceleration of a body at height `q` with forces `force` on
    /// mass `mass`.
    pub(super) fn acceleration(
        &self,
        pool: &mut ExprPool,
        q: ExprId,
        force: ExprId,
        mass: ExprId,
        span: Span,
    ) -> ExprId {
        let neg_s = pool.neg(self.s, span);
        let centripetal = pool.mul(self.w2, q, span);
        let kinematic = pool.add(neg_s, centripetal, span);
        let per_mass = pool.div(force, mass, span);
        pool.add(kinematic, per_mass, span)
    }
}

pub(super) fn cross(pool: &mut ExprPool, a: [ExprId; 3], b: [ExprId; 3], span: Span) -> [ExprId; 3] {
    let mut out = [a[0]; 3];
    for (i, o) in out.iter_mut().enumerate() {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let p = pool.mul(a[j], b[k], span);
        let m = pool.mul(a[k], b[j], span);
        *o = pool.sub(p, m, span);
    }
    out
}

pub(super) fn dot(pool: &mut ExprPool, a: [ExprId; 3], b: [ExprId; 3], span: Span) -> ExprId {
    let mut sum = pool.mul(a[0], b[0], span);
    for i in 1..3 {
        let p = pool.mul(a[i], b[i], span);
        sum = pool.add(sum, p, span);
    }
    sum
}
