//! The hybrid system a scenario lowers to: one flat structure that both backends compile and
//! the integrator drives.
//!
//! A run evaluates four kinds of function of `(t, y, u, p, mode)`:
//! - the right-hand side `dy/dt` ([`System::rhs`], one expression per state; the mode enters
//!   through [`Node::Mode`](crate::expr::Node::Mode) bits, so one function serves every mode);
//! - the guards ([`Guard::function`]), one per contact, and their resets ([`Reset`]), which
//!   may jump several states and set or clear mode bits;
//! - the outputs ([`System::outputs`]).
//!
//! `y` holds the states, `u` the input channels (nine per vehicle, see [`CHANNELS`]), `p` the
//! runtime parameters, `mode` one bit per contact (set: in contact), as many as the system
//! has ([`Mode`]).

use crate::diag::{Problem, Span};
use crate::expr::{ExprId, ExprPool};
use crate::ir::jacobian::JacobianEntry;
use crate::ir::switches::Switch;
use crate::solve::Mode;
use crate::spec::{Constraint, MotionSpec, ParamDef, Simulate};
use crate::units::Dim;

/// The nine input channels of a vehicle, in order: specific force, angular velocity and
/// angular acceleration of the hull at its centre of mass, in hull axes.
pub const CHANNELS: [&str; 9] = ["fx", "fy", "fz", "wx", "wy", "wz", "alpha_x", "alpha_y", "alpha_z"];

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
    /// The entries of the Jacobian `∂rhs_row/∂y_col` that are not the constant 0
    /// (`ir::jacobian`), column by column: the implicit method's matrix.
    pub jacobian: Vec<JacobianEntry>,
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
    /// The mounts, as a report shows them (their frames are in the equations).
    pub mounts: Vec<MountInfo>,
    /// The cargos, as a report shows them.
    pub cargos: Vec<CargoInfo>,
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

/// A parameter vector that changes a structural parameter (an array length or a loop bound):
/// the compiled system cannot take it, the scenario must be compiled again with the value.
#[derive(Debug, Clone, PartialEq)]
pub struct StructuralChange {
    /// The parameter's full name.
    pub name: String,
}

impl std::fmt::Display for StructuralChange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "`{}` sets the structure of the model (an array length or a loop bound): changing it needs the scenario compiled again with the new value",
            self.name
        )
    }
}

impl std::error::Error for StructuralChange {}

/// A mount as a report shows it; numbers over the parameters.
#[derive(Debug, Clone)]
pub struct MountInfo {
    /// Its name.
    pub name: String,
    /// The index of its vehicle.
    pub vehicle: usize,
    /// The shelf point in hull axes, m.
    pub at: [ExprId; 3],
    /// The unit shelf normal in hull axes.
    pub normal: [ExprId; 3],
    /// What the cargo stands on.
    pub structure: MountStructure,
}

/// What a mount's cargo stands on, as a report shows it.
#[derive(Debug, Clone)]
pub enum MountStructure {
    /// A rigid shelf.
    Rigid,
    /// A flexible shelf: its mass, stiffness and damping.
    FlexibleShelf([ExprId; 3]),
    /// A modal structure.
    Modal {
        /// Its modal data file, as written.
        file: String,
        /// The mount frame's e1 in hull axes.
        e1: [ExprId; 3],
        /// The damping ratio the model sets for every mode, if it does.
        damping: Option<ExprId>,
        /// The modes' frequencies, Hz.
        frequencies: Vec<f64>,
        /// Its contact points.
        points: Vec<String>,
        /// Its hot spots.
        hotspots: Vec<String>,
    },
}

/// A cargo as a report shows it.
#[derive(Debug, Clone)]
pub struct CargoInfo {
    /// Its name.
    pub name: String,
    /// The model it instantiates.
    pub model: String,
    /// The index of its mount.
    pub mount: usize,
    /// How it starts.
    pub start: CargoStart,
    /// For a 3-D cargo, its box: where it is placed, its walls and lid (docs/physics.md §8).
    pub interior: Option<crate::sema::scenario::BoxInterior>,
}

/// How a cargo starts, as a report says it.
#[derive(Debug, Clone, Copy)]
pub enum CargoStart {
    /// Dropped from this height, m.
    Drop(ExprId),
    /// In static equilibrium.
    Settled,
    /// At heights and velocities given per particle.
    Explicit,
}

/// One state variable.
#[derive(Debug, Clone)]
pub struct StateInfo {
    /// Its name as an author writes it: `bag.lower.q`, `box.shelf.v`.
    pub name: String,
    /// Its SI unit.
    pub unit: &'static str,
    /// Its absolute tolerance in units of the run's `atol`: 1 for heights and velocities
    /// (metres, metres per second); for a structure's modes, the modal coordinate that moves
    /// the structure's most mobile contact point, or the mass its modes capture, by 1 m
    /// (whichever is finer; docs/physics.md §7), so that `atol` means metres there too.
    pub tolerance_scale: f64,
    /// Where the element it belongs to is declared.
    pub span: Span,
}

/// The states of a body that moves along its mount's normal: its height and its velocity,
/// indices into `y` (the velocity always right after the height).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ParticleStates {
    /// The height above the undeformed shelf (or a flexible shelf's deflection), m.
    pub q: u32,
    /// Its rate, m/s.
    pub v: u32,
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

/// An event guard: a function of `(t, y, u, p, mode)` whose zero crossings are events, and
/// what each does.
///
/// In each mode at most one of the guard's [`Arm`]s is armed (the first whose bit test
/// holds): a crossing of the function in that arm's direction is an event of the arm's
/// kind, and the arm's [`Reset`] is applied. A contact has two arms (docs/physics.md §3):
/// free, a falling gap is a touchdown that jumps the velocities by momentum balance and sets
/// the contact's bit; in contact, a rising gap is a lift-off that clears it.
#[derive(Debug, Clone)]
pub struct Guard {
    /// The element it belongs to: `bag.floor`.
    pub name: String,
    /// The guard function (a contact's gap, m).
    pub function: ExprId,
    /// What a crossing does, by mode.
    pub arms: Vec<Arm>,
    /// The body an event record reports the velocity of: a state index and the body's mass
    /// (of the parameters only); an event's impulse is `m |v⁺ − v⁻|`.
    pub body: (u32, ExprId),
    /// For an impact, what a run error names as the likely cause of endless events.
    pub impact: Option<ImpactCause>,
    /// Where the element is declared.
    pub span: Span,
}

impl Guard {
    /// The index of the arm armed in `mode`, if any.
    pub fn armed(&self, mode: &Mode) -> Option<usize> {
        self.arms.iter().position(|arm| arm.when.iter().all(|&(bit, set)| mode.bit(bit) == set))
    }
}

/// One way a guard's crossing is an event.
#[derive(Debug, Clone)]
pub struct Arm {
    /// The mode bits that must hold for the arm to be armed: `(bit, set)`.
    pub when: Vec<(u32, bool)>,
    /// The direction of the crossing.
    pub direction: Crossing,
    /// What the element calls the event.
    pub kind: EventKind,
    /// What it does.
    pub reset: Reset,
}

/// The direction of a guard's crossing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crossing {
    /// From `<= 0` to `> 0`.
    Rising,
    /// From `>= 0` to `< 0`.
    Falling,
}

/// An event's reset: state jumps, then mode bits.
///
/// The `jumps` are evaluated together on the state just before the event and then written;
/// the `modes` are evaluated on the new state, a non-zero value setting the bit and zero
/// clearing it.
#[derive(Debug, Clone, Default)]
pub struct Reset {
    /// `(state index, new value)`.
    pub jumps: Vec<(u32, ExprId)>,
    /// `(mode bit, value)`.
    pub modes: Vec<(u32, ExprId)>,
}

/// The kinds of event the elements name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// A body landed: an impact (docs/physics.md §3).
    Touchdown,
    /// A body left the surface it was on.
    LiftOff,
}

impl EventKind {
    /// The kind as written in event names: `bag.floor.touchdown`.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Touchdown => "touchdown",
            EventKind::LiftOff => "lift_off",
        }
    }

    /// Whether the event is an impact, whose impulse counts in the impulse summaries.
    pub fn is_impact(self) -> bool {
        matches!(self, EventKind::Touchdown)
    }
}

/// A contact's parameters that make impacts repeat (of the parameters only): what a run
/// error names as the likely cause of endless impacts.
#[derive(Debug, Clone)]
pub struct ImpactCause {
    /// The contact's restitution.
    pub restitution: ExprId,
    /// Its rest speed, m/s.
    pub rest_speed: ExprId,
    /// The mass the particle strikes (the lumped shelf mass, the flexible shelf's, or a
    /// modal structure's effective mass at the point, `1 / Σ φ_j²`).
    pub struck_mass: ExprId,
    /// What the particle strikes.
    pub struck: Struck,
}

/// What a contact's particle strikes at a touchdown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Struck {
    /// A rigid shelf, with the contact's lumped mass.
    LumpedMass,
    /// A flexible shelf (docs/physics.md §4).
    FlexibleShelf,
    /// A modal structure at a contact point (§7).
    ModalStructure,
}

impl Struck {
    /// The words for messages: "the flexible shelf".
    pub fn words(self) -> &'static str {
        match self {
            Struck::LumpedMass => "the shelf's lumped mass",
            Struck::FlexibleShelf => "the flexible shelf",
            Struck::ModalStructure => "the modal structure",
        }
    }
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
    /// The modes of a modal structure, if the mount has one (docs/physics.md §7).
    pub modes: Vec<StartMode>,
    /// The 3-D cargos on the mount: what their start adds across the normal (§8).
    pub boxes: Vec<StartBox>,
    /// Where the mount is declared.
    pub span: Span,
}

/// A 3-D cargo's start across the normal (docs/physics.md §8), after its heights are known:
/// its particles at `at` (a settled one's free particles at their static offset through the
/// lateral springs), at rest, its bristles at 0 or, settled, at the deflection that holds the
/// cargo; and every particle inside its walls and under its lid.
#[derive(Debug, Clone)]
pub struct StartBox {
    /// The cargo's name.
    pub cargo: String,
    /// Whether it starts `settled`.
    pub settled: bool,
    /// Its particles: index into the block's particles, and their states along e1 and e2.
    pub particles: Vec<(usize, [ParticleStates; 2])>,
    /// The particles' names (`p[3]`), by index into the block's particles.
    pub names: std::collections::HashMap<usize, String>,
    /// Where it is placed, `(x0, y0)`, m.
    pub at: [ExprId; 2],
    /// The specific force along e1 and e2 (over inputs), m/s².
    pub lateral_force: [ExprId; 2],
    /// Lateral springs: (a, b, stiffness), indices into the block's particles.
    pub springs: Vec<(usize, usize, ExprId)>,
    /// The floor contacts with friction: what holds a settled cargo.
    pub holds: Vec<StartHold>,
    /// The planes that bound it: (state, bound, whether the bound is above the state), and the
    /// plane's name (`sides.x_hi`).
    pub planes: Vec<(u32, ExprId, bool, String)>,
    /// The cargo's declaration, where its start errors point.
    pub span: Span,
}

/// A floor contact's friction as a settled start needs it.
#[derive(Debug, Clone)]
pub struct StartHold {
    /// Index into the block's contacts.
    pub contact: usize,
    /// Its bristle states along e1 and e2.
    pub bristle: [u32; 2],
    /// The friction coefficient.
    pub mu: ExprId,
    /// The presliding displacement, m.
    pub presliding: ExprId,
}

/// A particle's start.
#[derive(Debug, Clone)]
pub struct StartParticle {
    /// Its states.
    pub states: ParticleStates,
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
    /// On a modal structure, the mode shapes `φ_j` at its point, one per mode of the block.
    pub point: Option<Vec<f64>>,
}

/// One mode of a modal structure, as the start solver sees it: `ω² η = −Γ · f_B(0) − Σ φ F`.
#[derive(Debug, Clone)]
pub struct StartMode {
    /// Its modal coordinate and rate.
    pub states: ParticleStates,
    /// `ω²`, 1/s².
    pub stiffness: f64,
    /// `−Γ · f_B`, the static load of the mount's specific force (over inputs), kg^½·m/s².
    pub load: ExprId,
}

/// A flexible shelf, as the start solver sees it.
#[derive(Debug, Clone)]
pub struct StartShelf {
    /// Its states (deflection and velocity).
    pub states: ParticleStates,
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
    pub fn params_with(&self, set: &[(usize, f64)]) -> Result<Vec<f64>, StructuralChange> {
        let mut p: Vec<f64> = Vec::with_capacity(self.params.len());
        for (i, def) in self.params.iter().enumerate() {
            let value = match set.iter().rev().find(|(j, _)| *j == i) {
                Some(&(_, v)) => {
                    if def.structural && v != def.value {
                        return Err(StructuralChange { name: def.name.clone() });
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

    /// Every expression a backend compiles: the right-hand side, the guards and their resets,
    /// the outputs, the switching functions and all their rates, and the Jacobian.
    pub fn roots(&self) -> Vec<ExprId> {
        let mut roots = self.rhs.clone();
        for g in &self.guards {
            roots.push(g.function);
            for arm in &g.arms {
                roots.extend(arm.reset.jumps.iter().chain(&arm.reset.modes).map(|&(_, e)| e));
            }
        }
        roots.extend(self.outputs.iter().map(|o| o.expr));
        roots.extend(self.switches.iter().map(|s| s.function));
        roots.extend(self.output_rates.iter().chain(&self.guard_rates).chain(&self.switch_rates));
        roots.extend(self.jacobian.iter().map(|e| e.value));
        roots
    }

    /// Whether every checker placeholder is resolved: no [`Node::Signal`](crate::expr::Node)
    /// reaches a backend (the lowering replaces each by its equation; a backend would read
    /// one as NaN).
    pub fn signals_resolved(&self) -> bool {
        self.roots()
            .into_iter()
            .all(|e| self.pool.depends_only_on(e, |n| !matches!(n, crate::expr::Node::Signal(_))))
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
