//! Springs and dampers between two particles of a cargo: `F = k (q_b − q_a)` or
//! `F = c (v_b − v_a)` on `a`, and its opposite on `b`. A spring also stiffens the `settled`
//! start (docs/physics.md §5).

use super::cx::LowerCx;
use crate::ir::system::ParticleStates;
use crate::sema::scenario::Link;

/// What a link acts on: the relative position (a spring) or velocity (a damper).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum LinkKind {
    Spring,
    Damper,
}

/// Adds the link's forces to its two particles (`a`, `b`: their states); a spring also goes
/// into the start block `block` (its particles at `offset` there).
pub(super) fn lower(
    cx: &mut LowerCx,
    kind: LinkKind,
    l: &Link,
    (a, b): (ParticleStates, ParticleStates),
    (block, offset): (usize, usize),
) {
    couple(cx, kind, l.coefficient, (a, b), l.span);
    if kind == LinkKind::Spring {
        cx.starts[block].springs.push((offset + l.a, offset + l.b, l.coefficient));
    }
}

/// `coefficient` times the relative position (a spring) or velocity (a damper) of `b` to
/// `a`, on `a`, and its opposite on `b`: one component of a link (along the normal, or across
/// it in a 3-D cargo).
pub(super) fn couple(
    cx: &mut LowerCx,
    kind: LinkKind,
    coefficient: crate::expr::ExprId,
    (a, b): (ParticleStates, ParticleStates),
    span: crate::diag::Span,
) {
    let (ia, ib) = match kind {
        LinkKind::Spring => (a.q, b.q),
        LinkKind::Damper => (a.v, b.v),
    };
    let (xa, xb) = (cx.state(ia, span), cx.state(ib, span));
    let relative = cx.pool.sub(xb, xa, span);
    let f = cx.pool.mul(coefficient, relative, span);
    cx.add_force(a, f, span);
    let nf = cx.pool.neg(f, span);
    cx.add_force(b, nf, span);
}
