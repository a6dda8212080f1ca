//! The checked scenario: what the checker hands to the IR lowering.
//!
//! Names are resolved, units are checked and converted to SI, loops are unrolled and
//! models instantiated. Every number that may vary between runs (a mass, a stiffness, a
//! mount position) is an [`ExprId`] over runtime parameters; quantities that only exist while
//! the system runs (a contact force, a mount's g-load) appear in outputs and fatigue stresses
//! as [`Node::Signal`](crate::expr::Node::Signal) placeholders listed in
//! [`Scenario::signals`], which the lowering replaces by their equations.

use crate::diag::Span;
use crate::expr::{ExprId, ExprPool};
pub use crate::spec::{
    Constraint, CourseSpec, FatigueBlock, FatigueCase, MaterialDef, MeanStress, Method, Miner, MotionSpec,
    ParamDef, ResidueRule, Rule, Simulate, TableFormat, TableSpec, Until,
};
use crate::units::Dim;

/// A whole checked scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The scenario's name (the file stem).
    pub name: String,
    /// Every expression of the scenario.
    pub pool: ExprPool,
    /// The runtime parameters, in the order their values are computed.
    pub params: Vec<ParamDef>,
    /// The hulls and their motions.
    pub vehicles: Vec<Vehicle>,
    /// The shelves fixed in the hulls.
    pub mounts: Vec<Mount>,
    /// The model instances on the mounts.
    pub cargos: Vec<Cargo>,
    /// What the placeholder signals stand for.
    pub signals: Vec<Signal>,
    /// The scenario's outputs, in order.
    pub outputs: Vec<Output>,
    /// How to integrate.
    pub simulate: Simulate,
    /// The fatigue evaluations.
    pub fatigue: Vec<FatigueBlock>,
    /// The physical constraints on parameter values that every run needs (masses positive,
    /// restitutions in [0, 1], ...): checked here for the compiled values, and again by
    /// every study for each new parameter vector.
    pub constraints: Vec<Constraint>,
}

/// A hull with its prescribed motion.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Its name.
    pub name: String,
    /// Its motion.
    pub motion: MotionSpec,
    /// Where it is declared.
    pub span: Span,
}

/// A shelf fixed in a hull.
#[derive(Debug, Clone)]
pub struct Mount {
    /// Its name.
    pub name: String,
    /// The index of its vehicle.
    pub vehicle: usize,
    /// The shelf point in hull axes, m.
    pub at: [ExprId; 3],
    /// The unit shelf normal in hull axes (already normalised).
    pub normal: [ExprId; 3],
    /// The shelf's own degrees of freedom, if any.
    pub shelf: Shelf,
    /// Where it is declared.
    pub span: Span,
}

/// A mount's shelf.
#[derive(Debug, Clone)]
pub enum Shelf {
    /// No degree of freedom: contacts lump its effective mass with the particle (paper).
    Rigid,
    /// A mass on a spring and damper (docs/physics.md §4).
    Flexible {
        /// Shelf mass, kg.
        mass: ExprId,
        /// Spring to the hull, N/m.
        stiffness: ExprId,
        /// Damper to the hull, N·s/m.
        damping: ExprId,
        /// Where it is written.
        span: Span,
    },
    /// The box's structure by its modes (docs/physics.md §7).
    Modal(ModalStructure),
}

/// A structure given by its modes from a finite-element normal-modes analysis, in the mount
/// frame, mass-normalised (docs/physics.md §7).
#[derive(Debug, Clone)]
pub struct ModalStructure {
    /// The modal data file as written in the model.
    pub file: String,
    /// The mount frame's `e1` in hull axes: the mount's `forward` (hull x unless given) with
    /// its part along the normal removed, normalised (`e2 = e3 × e1`).
    pub e1: [ExprId; 3],
    /// The modes: label, circular frequency `ω` (rad/s), damping ratio `ζ` (the file's, or
    /// the model's `damping` override, which may be a parameter) and participation factors
    /// along e1, e2, e3 (kg^½).
    pub modes: Vec<StructureMode>,
    /// The damping ratio the model sets for every mode in place of the file's, if any.
    pub damping: Option<ExprId>,
    /// The contact points: name and the e3 mode-shape component per mode (kg^-½).
    pub points: Vec<(String, Vec<f64>)>,
    /// The hot spots: name and the modal stress per mode (Pa per kg^½·m).
    pub hotspots: Vec<(String, Vec<f64>)>,
    /// Where it is written.
    pub span: Span,
}

/// One mode of a modal structure.
#[derive(Debug, Clone)]
pub struct StructureMode {
    /// The `mode` label of its row (`7`).
    pub label: String,
    /// Circular frequency `ω = 2π f`, rad/s.
    pub omega: f64,
    /// Damping ratio `ζ`.
    pub damping: ExprId,
    /// Participation factors `Γ` along e1, e2, e3, kg^½.
    pub participation: [f64; 3],
}

/// A model instance on a mount.
#[derive(Debug, Clone)]
pub struct Cargo {
    /// Its name.
    pub name: String,
    /// The model it instantiates.
    pub model: String,
    /// The index of its mount.
    pub mount: usize,
    /// Its particles, in declaration order (arrays expanded).
    pub particles: Vec<Particle>,
    /// Springs between its particles.
    pub springs: Vec<Link>,
    /// Dampers between its particles.
    pub dampers: Vec<Link>,
    /// Contacts of its particles with the shelf.
    pub contacts: Vec<Contact>,
    /// The model's outputs.
    pub outputs: Vec<Output>,
    /// How it starts.
    pub start: Start,
    /// Where it is declared.
    pub span: Span,
}

/// One particle.
#[derive(Debug, Clone)]
pub struct Particle {
    /// Its name, with its index for array elements: `p[3]`.
    pub name: String,
    /// Its mass, kg.
    pub mass: ExprId,
    /// Where it is declared.
    pub span: Span,
}

/// A spring or damper between particles `a` and `b` (indices into the cargo's particles).
#[derive(Debug, Clone)]
pub struct Link {
    /// One end.
    pub a: usize,
    /// The other end.
    pub b: usize,
    /// Stiffness (N/m) or damping (N·s/m).
    pub coefficient: ExprId,
    /// Where it is declared.
    pub span: Span,
}

/// The force law of a contact in contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactLaw {
    /// `-k q + max(0, -c v)` (the paper's).
    CompressionOnly,
    /// `max(0, -k q - c v)`.
    Clipped,
    /// `-k q - c v`.
    Linear,
}

/// A contact between a particle and its mount's shelf.
#[derive(Debug, Clone)]
pub struct Contact {
    /// Its name.
    pub name: String,
    /// The index of the particle.
    pub particle: usize,
    /// Contact stiffness, N/m.
    pub stiffness: ExprId,
    /// Contact damping, N·s/m.
    pub damping: ExprId,
    /// The force law.
    pub law: ContactLaw,
    /// Effective shelf mass lumped with the particle in contact (rigid shelf), kg.
    pub shelf_mass: ExprId,
    /// Coefficient of restitution of the touchdown impact.
    pub restitution: ExprId,
    /// Below this rebound speed (m/s) an impact is plastic (docs/physics.md §3).
    pub rest_speed: ExprId,
    /// On a modal structure, the index of the structure's contact point it stands on.
    pub point: Option<usize>,
    /// Where it is declared.
    pub span: Span,
}

/// How a cargo starts.
#[derive(Debug, Clone)]
pub enum Start {
    /// Every particle at this height (m) above the shelf, at rest, free.
    Drop(ExprId),
    /// Static equilibrium under the initial specific force.
    Settled,
    /// Explicit heights (m) and velocities (m/s) per particle.
    Explicit {
        /// Height of each particle.
        q: Vec<ExprId>,
        /// Velocity of each particle.
        v: Vec<ExprId>,
    },
}

/// What a placeholder signal stands for. The fields are indices into the scenario's cargos,
/// their particles and contacts, and its mounts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Signal {
    /// A particle's height above the undeformed shelf, m.
    ParticleQ { cargo: usize, particle: usize },
    /// A particle's velocity along the normal, m/s.
    ParticleV { cargo: usize, particle: usize },
    /// A contact's force on the shelf, N (0 when free).
    ContactForce { cargo: usize, contact: usize },
    /// A contact's gap (particle height above the shelf surface), m.
    ContactGap { cargo: usize, contact: usize },
    /// A mount's normal specific force `s`, m/s².
    SpecificForce { mount: usize },
    /// A mount's g-load `s / gn`.
    Gload { mount: usize },
    /// A flexible shelf's load into the structure, N.
    ShelfForce { mount: usize },
    /// A flexible shelf's deflection, m.
    ShelfQ { mount: usize },
    /// A modal structure's stress at hot spot `hotspot`, Pa.
    StructureStress { mount: usize, hotspot: usize },
    /// A modal structure's e3 displacement at contact point `point`, m.
    StructureU { mount: usize, point: usize },
}

/// A named output with its dimension.
#[derive(Debug, Clone)]
pub struct Output {
    /// Its name: `contact`, or `bag.force` for a model output.
    pub name: String,
    /// Its value (may hold signals).
    pub value: ExprId,
    /// Its dimension.
    pub dim: Dim,
    /// The unit to report it in, as written by the author where possible (`N`).
    pub unit: String,
    /// Where it is declared.
    pub span: Span,
}
