//! The lowering context every element kind lowers through: the expression pool, the state
//! layout, the equations' force and mass sums, the mode bits, the guards and the start
//! blocks. An element adds its states, forces, guards and starts here and reads nothing of
//! another kind's internals.

use crate::diag::Span;
use crate::expr::{ExprId, ExprPool, Node};
use crate::ir::system::{Guard, ModeInfo, ParticleStates, StartBlock, StateInfo};

/// What the lowering builds, shared by every element kind.
pub(super) struct LowerCx {
    /// Every expression of the system.
    pub(super) pool: ExprPool,
    /// The states, in the order of `y`.
    pub(super) states: Vec<StateInfo>,
    /// Per state of velocity, the sum of the forces on its body, and the mass it divides by.
    force: Vec<ExprId>,
    mass: Vec<ExprId>,
    /// The mode bits.
    pub(super) modes: Vec<ModeInfo>,
    /// The guards.
    pub(super) guards: Vec<Guard>,
    /// How the bodies of each mount start.
    pub(super) starts: Vec<StartBlock>,
    /// The rates of states added while the forces are lowered (a friction's bristle), set in
    /// the right-hand side once every state is known.
    pub(super) late_rates: Vec<(u32, ExprId)>,
    /// The constant 0.
    pub(super) zero: ExprId,
}

impl LowerCx {
    /// A context over `pool`, with `zero` its constant 0.
    pub(super) fn new(mut pool: ExprPool, span: Span) -> LowerCx {
        let zero = pool.constant(0.0, span);
        LowerCx {
            pool,
            states: Vec::new(),
            force: Vec::new(),
            mass: Vec::new(),
            modes: Vec::new(),
            guards: Vec::new(),
            starts: Vec::new(),
            late_rates: Vec::new(),
            zero,
        }
    }

    /// Adds a body moving along the mount normal: its height `NAME.q` (m) and velocity
    /// `NAME.v` (m/s), in that order.
    pub(super) fn add_body(&mut self, name: &str, span: Span) -> ParticleStates {
        let q = self.states.len() as u32;
        self.states.push(StateInfo { name: format!("{name}.q"), unit: "m", tolerance_scale: 1.0, span });
        self.states.push(StateInfo { name: format!("{name}.v"), unit: "m/s", tolerance_scale: 1.0, span });
        self.force.resize(self.states.len(), self.zero);
        self.mass.resize(self.states.len(), self.zero);
        ParticleStates { q, v: q + 1 }
    }

    /// Adds a generalised coordinate and its rate (a structure's mode): states `NAME.Q` and
    /// `NAME.V` with their units, in that order, both with absolute tolerance `atol` times
    /// `tolerance_scale`. It takes no part in the force and mass sums.
    pub(super) fn add_coordinate(
        &mut self,
        name: &str,
        (q_name, q_unit): (&str, &'static str),
        (v_name, v_unit): (&str, &'static str),
        tolerance_scale: f64,
        span: Span,
    ) -> ParticleStates {
        let q = self.states.len() as u32;
        let state = |n: &str, unit| StateInfo { name: format!("{name}.{n}"), unit, tolerance_scale, span };
        self.states.push(state(q_name, q_unit));
        self.states.push(state(v_name, v_unit));
        self.force.resize(self.states.len(), self.zero);
        self.mass.resize(self.states.len(), self.zero);
        ParticleStates { q, v: q + 1 }
    }

    /// The expression of state `index`.
    pub(super) fn state(&mut self, index: u32, span: Span) -> ExprId {
        self.pool.leaf(Node::State(index), span)
    }

    /// Adds `f` to the forces on `body`.
    pub(super) fn add_force(&mut self, body: ParticleStates, f: ExprId, span: Span) {
        let v = body.v as usize;
        self.force[v] = self.pool.add(self.force[v], f, span);
    }

    /// Sets the mass of `body`.
    pub(super) fn set_mass(&mut self, body: ParticleStates, mass: ExprId) {
        self.mass[body.v as usize] = mass;
    }

    /// Adds `extra` to the mass of `body` (a shelf's mass lumped with it while in contact).
    pub(super) fn add_mass(&mut self, body: ParticleStates, extra: ExprId, span: Span) {
        let v = body.v as usize;
        self.mass[v] = self.pool.add(self.mass[v], extra, span);
    }

    /// The sum of the forces on `body` and its mass, as the lowering left them.
    pub(super) fn force_and_mass(&self, body: ParticleStates) -> (ExprId, ExprId) {
        (self.force[body.v as usize], self.mass[body.v as usize])
    }

    /// Adds a mode bit for the element `name`; returns the bit.
    pub(super) fn add_mode(&mut self, name: String, span: Span) -> u32 {
        self.modes.push(ModeInfo { name, span });
        (self.modes.len() - 1) as u32
    }
}
