//! The hybrid system a scenario lowers to: one flat structure that both backends compile and
//! the integrator drives.
//!
//! A run evaluates four kinds of function of `(t, y, u, p, mode)`:
//! - the right-hand side `dy/dt` ([`System::rhs`], one expression per state; the mode enters
//!   through [`Node::Mode`](crate::expr::Node::Mode) bits, so one function serves every mode);
//! - the guards ([`Guard::gap`]), one per contact;
//! - the touchdown resets ([`Guard::touchdown`]) and the test whether the bodies stay together
//!   ([`Guard::stays_in_contact`]);
//! - the outputs ([`System::outputs`]).
//!
//! `y` holds the states, `u` the input channels (nine per vehicle, see [`CHANNELS`]), `p` the
//! runtime parameters, `mode` one bit per contact (set: in contact).

use crate::diag::{Problem, Span};
use crate::expr::{ExprId, ExprPool};
use crate::ir::switches::Switch;
use crate::sema::scenario::{Constraint, MotionSpec, ParamDef, Simulate};
use crate::sema::units::Dim;

/// The nine input channels of a vehicle, in order: specific force, angular velocity and
/// angular acceleration of the hull at its centre of mass, in hull axes.
pub const CHANNELS: [&str; 9] = ["fx", "fy", "fz", "wx", "wy", "wz", "alpha_x", "alpha_y", "alpha_z"];

/// The most contacts a scenario may have (one mode bit each, in a `u64`).
pub const MAX_CONTACTS: usize = 64;

/// A lowered scenario.
#[derive(Debug, Clone)]
pub struct System {
    /// The scenario's name.
    pub name: String,
    /// Every expression of the system.
    pub pool: ExprPool,
    /// The states, in the order of `y`.
    pub states: Vec<StateInfo>,
    /// The runtime parameters, in the order of `p` (values are the compiled defaults).
    pub params: Vec<ParamDef>,
    /// The input channels, in the order of `u`.
    pub inputs: Vec<InputInfo>,
    /// The vehicles and their motions (nine channels each, from `vehicle * 9` in `u`).
    pub vehicles: Vec<VehicleInfo>,
    /// The mode bits, one per contact.
    pub modes: Vec<ModeInfo>,
    /// `dy/dt`, one expression per state.
    pub rhs: Vec<ExprId>,
    /// One guard per contact.
    pub guards: Vec<Guard>,
    /// The outputs the author named, then the hidden ones fatigue needs.
    pub outputs: Vec<OutputDef>,
    /// The time derivative of each output along the solution (`ir::derivative`): a function
    /// of `(t, y, u, p, mode)` where `u` holds the inputs and then their slopes, input `j`'s
    /// slope at `n_inputs + j`. A run finds the outputs' extrema between samples with it.
    pub output_rates: Vec<ExprId>,
    /// The time derivative of each guard's gap, as for `output_rates`: the integrator finds
    /// a gap's extremum between its checks with it, so a rebound too brief to be seen at
    /// the checks still separates the bodies.
    pub guard_rates: Vec<ExprId>,
    /// Where the outputs stop being smooth (`ir::switches`): the run locates the sign changes
    /// of these functions inside each step, takes the outputs on both sides of a branch, and
    /// reports a live pole as a value that is not finite.
    pub switches: Vec<Switch>,
    /// The time derivative of each switching function, as for `output_rates`: a branch that
    /// flips and flips back inside one step is found with it.
    pub switch_rates: Vec<ExprId>,
    /// Per output, whether it may turn many times inside one step (`ir::switches::Degree`):
    /// the run cuts its steps finer to find every extremum.
    pub curved_outputs: Vec<bool>,
    /// How each cargo starts.
    pub starts: Vec<StartBlock>,
    /// The integrator settings.
    pub simulate: Simulate,
    /// The physical constraints every parameter vector must meet (checked for the compiled
    /// values already; [`System::check_parameters`] checks them for others).
    pub constraints: Vec<Constraint>,
}

/// A parameter vector that breaks a physical constraint: the problem (worded as the checker
/// words it) and where the constrained value is written.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// What is wrong.
    pub problem: Problem,
    /// The value in the model.
    pub span: Span,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.problem.message())
    }
}

/// One state variable.
#[derive(Debug, Clone)]
pub struct StateInfo {
    /// Its name as an author writes it: `bag.lower.q`, `box.shelf.v`.
    pub name: String,
    /// Its SI unit.
    pub unit: &'static str,
    /// Where the element it belongs to is declared.
    pub span: Span,
}

/// One input channel.
#[derive(Debug, Clone)]
pub struct InputInfo {
    /// `hull.fx`, ...
    pub name: String,
    /// Its SI unit.
    pub unit: &'static str,
}

/// A vehicle's motion, for the run driver to sample.
#[derive(Debug, Clone)]
pub struct VehicleInfo {
    /// Its name.
    pub name: String,
    /// Where its motion comes from.
    pub motion: MotionSpec,
    /// Where it is declared.
    pub span: Span,
}

/// One mode bit.
#[derive(Debug, Clone)]
pub struct ModeInfo {
    /// The contact it belongs to: `bag.floor`.
    pub name: String,
    /// Where the contact is declared.
    pub span: Span,
}

/// A contact's event guard and its resets.
///
/// When the contact's mode bit is clear (free), a **falling** zero crossing of `gap` is a
/// touchdown: the `touchdown` assignments are evaluated on the state just before the impact
/// and written together, then the bit is set if `stays_in_contact` (evaluated on the new
/// state) is non-zero. When the bit is set, a **rising** crossing is a lift-off: the bit is
/// cleared and the state does not jump.
#[derive(Debug, Clone)]
pub struct Guard {
    /// The contact: `bag.floor`.
    pub name: String,
    /// The gap, m: the particle's height above the shelf surface.
    pub gap: ExprId,
    /// The mode bit of the contact.
    pub bit: u32,
    /// The velocity jumps of the touchdown impact: (state index, new value).
    pub touchdown: Vec<(u32, ExprId)>,
    /// After the impact: non-zero if the bodies move together (contact), zero if they separate.
    pub stays_in_contact: ExprId,
    /// The particle state indices `(q, v)` of the contact's particle (for event records).
    pub particle_states: (u32, u32),
    /// The contact particle's mass, kg (of the parameters only): a touchdown's impulse is
    /// `m_p |v⁺ − v⁻|`.
    pub particle_mass: ExprId,
    /// The contact's restitution and rest speed, and the mass the particle strikes (the
    /// lumped shelf mass, or the flexible shelf's), of the parameters only: what a run error
    /// names as the likely cause of endless impacts.
    pub restitution: ExprId,
    pub rest_speed: ExprId,
    pub struck_mass: ExprId,
    /// Whether the particle strikes a flexible shelf.
    pub flexible_shelf: bool,
    /// Where the contact is declared.
    pub span: Span,
}

/// A named output.
#[derive(Debug, Clone)]
pub struct OutputDef {
    /// Its name.
    pub name: String,
    /// Its SI unit (`-` for a plain number).
    pub unit: String,
    /// Its dimension.
    pub dim: Dim,
    /// Its value.
    pub expr: ExprId,
    /// Whether the author asked for it (fatigue stresses are hidden).
    pub visible: bool,
    /// Where it is declared.
    pub span: Span,
}

/// How the particles of one mount start (everything the start solver needs).
#[derive(Debug, Clone)]
pub struct StartBlock {
    /// The mount's name.
    pub mount: String,
    /// The mount's normal specific force `s` and centripetal factor `W²` (over inputs).
    pub specific_force: ExprId,
    /// The particles on the mount: their states, masses and how they start.
    pub particles: Vec<StartParticle>,
    /// Springs between those particles: (a, b, stiffness), indices into `particles`.
    pub springs: Vec<(usize, usize, ExprId)>,
    /// Contacts: (particle, stiffness, lumped shelf mass, mode bit).
    pub contacts: Vec<StartContact>,
    /// The flexible shelf, if the mount has one.
    pub shelf: Option<StartShelf>,
    /// Where the mount is declared.
    pub span: Span,
}

/// A particle's start.
#[derive(Debug, Clone)]
pub struct StartParticle {
    /// State index of its height.
    pub q: u32,
    /// State index of its velocity.
    pub v: u32,
    /// Its mass.
    pub mass: ExprId,
    /// How it starts.
    pub how: StartHow,
}

/// How one particle starts.
#[derive(Debug, Clone, Copy)]
pub enum StartHow {
    /// At this height, at rest.
    At(ExprId),
    /// At this height with this velocity.
    Moving(ExprId, ExprId),
    /// In static equilibrium.
    Settled,
}

/// A contact, as the start solver sees it.
#[derive(Debug, Clone)]
pub struct StartContact {
    /// Index into the block's particles.
    pub particle: usize,
    /// Contact stiffness.
    pub stiffness: ExprId,
    /// Shelf mass lumped with the particle while in contact (rigid shelf only).
    pub shelf_mass: ExprId,
    /// The contact's mode bit.
    pub bit: u32,
}

/// A flexible shelf, as the start solver sees it.
#[derive(Debug, Clone)]
pub struct StartShelf {
    /// State index of its deflection.
    pub q: u32,
    /// State index of its velocity.
    pub v: u32,
    /// Its mass.
    pub mass: ExprId,
    /// Its stiffness to the hull.
    pub stiffness: ExprId,
}

impl System {
    /// The number of states.
    pub fn n_states(&self) -> usize {
        self.states.len()
    }

    /// The parameter values the system was compiled with.
    pub fn default_params(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.value).collect()
    }

    /// The parameter vector with some parameters set: every other parameter is computed from
    /// its default expression in declaration order, so a default that depends on a set
    /// parameter follows it (as it would with `--set`). Structural parameters (array lengths,
    /// loop bounds) cannot change without recompiling: setting one is an error.
    pub fn params_with(&self, set: &[(usize, f64)]) -> Result<Vec<f64>, String> {
        let mut p: Vec<f64> = Vec::with_capacity(self.params.len());
        for (i, def) in self.params.iter().enumerate() {
            let value = match set.iter().rev().find(|(j, _)| *j == i) {
                Some(&(_, v)) => {
                    if def.structural && v != def.value {
                        return Err(format!(
                            "`{}` sets the structure of the model (an array length or a loop bound): changing it needs `--set`, which recompiles",
                            def.name
                        ));
                    }
                    v
                }
                // A default refers only to earlier parameters, which are in `p` already.
                None => self.pool.eval_params(def.init, &p).unwrap_or(def.value),
            };
            p.push(value);
        }
        Ok(p)
    }

    /// Checks a parameter vector against every physical constraint of the model, as the
    /// checker does for the compiled values: every parameter finite, masses positive,
    /// dampings not negative, restitutions in [0, 1], and the rest. The first violation, in
    /// declaration order, is the error.
    pub fn check_parameters(&self, params: &[f64]) -> Result<(), Violation> {
        for (def, &value) in self.params.iter().zip(params) {
            if !value.is_finite() {
                let what = format!("the parameter `{}`", def.name);
                return Err(Violation { problem: Problem::NonFinite { what }, span: def.span });
            }
        }
        let mut memo = std::collections::HashMap::new();
        for c in &self.constraints {
            let value = self
                .pool
                .eval_with(c.value, &mut memo, &mut |node| match node {
                    crate::expr::Node::Param(i) => params.get(i as usize).copied(),
                    _ => None,
                })
                .unwrap_or(f64::NAN);
            if let Some(problem) = c.violation(value) {
                return Err(Violation { problem, span: c.span });
            }
        }
        Ok(())
    }

    /// The index of a parameter by its full name.
    pub fn param_index(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| p.name == name)
    }

    /// The indices of the outputs the author asked for.
    pub fn visible_outputs(&self) -> impl Iterator<Item = (usize, &OutputDef)> {
        self.outputs.iter().enumerate().filter(|(_, o)| o.visible)
    }
}
