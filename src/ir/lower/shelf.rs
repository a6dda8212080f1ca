//! The flexible shelf (docs/physics.md §4): a body on a spring and damper to the hull, whose
//! equation `m_sh q̈ = −m_sh s + m_sh W² q − k q − c v − ΣF_c` takes the forces of the contacts
//! on it. Its signals: its deflection and its load into the structure, `−(k q + c v)`.

use super::cx::LowerCx;
use super::mount::MountFrame;
use crate::diag::Span;
use crate::expr::ExprId;
use crate::ir::system::{ParticleStates, StartShelf};

/// A flexible shelf being lowered.
#[derive(Debug, Clone, Copy)]
pub(super) struct FlexibleShelf {
    /// Its deflection and velocity, as states and as expressions.
    pub(super) states: ParticleStates,
    pub(super) q: ExprId,
    pub(super) v: ExprId,
    pub(super) mass: ExprId,
    pub(super) stiffness: ExprId,
    pub(super) damping: ExprId,
}

impl FlexibleShelf {
    /// Adds the shelf of mount `mount` (its states `MOUNT.shelf.q`, `.v`).
    pub(super) fn add(
        cx: &mut LowerCx,
        mount: &str,
        (mass, stiffness, damping): (ExprId, ExprId, ExprId),
        span: Span,
    ) -> FlexibleShelf {
        let states = cx.add_body(&format!("{mount}.shelf"), span);
        let (q, v) = (cx.state(states.q, span), cx.state(states.v, span));
        FlexibleShelf { states, q, v, mass, stiffness, damping }
    }

    /// What the start solver needs of it.
    pub(super) fn start(&self) -> StartShelf {
        StartShelf { states: self.states, mass: self.mass, stiffness: self.stiffness }
    }

    /// Its load into the structure, `−(k q + c v)`, N.
    pub(super) fn load(&self, cx: &mut LowerCx, span: Span) -> ExprId {
        let pool = &mut cx.pool;
        let spring = pool.mul(self.stiffness, self.q, span);
        let damper = pool.mul(self.damping, self.v, span);
        let sum = pool.add(spring, damper, span);
        pool.neg(sum, span)
    }

    /// Its equations, with `contact_forces` the forces of the contacts on it (on their
    /// particles: the shelf takes them with the opposite sign).
    pub(super) fn equations(
        &self,
        cx: &mut LowerCx,
        frame: &MountFrame,
        contact_forces: &[ExprId],
        rhs: &mut [ExprId],
        span: Span,
    ) {
        let pool = &mut cx.pool;
        // m_sh q̈_sh = −m_sh s + m_sh W² q_sh − k_sh q_sh − c_sh v_sh − ΣF_c
        let spring = pool.mul(self.stiffness, self.q, span);
        let damper = pool.mul(self.damping, self.v, span);
        let mut f = pool.add(spring, damper, span);
        f = pool.neg(f, span);
        for &fc in contact_forces {
            f = pool.sub(f, fc, span);
        }
        rhs[self.states.q as usize] = self.v;
        rhs[self.states.v as usize] = frame.acceleration(pool, self.q, f, self.mass, span);
    }
}
