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
    Constraint, CourseSpec, FatigueBlock, FatigueCase, MaterialDef, MeanStress, Method, MethodChoice, Miner,
    MotionSpec, ParamDef, ResidueRule, Rule, Simulate, TableFormat, TableSpec, Until,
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
    /// The mount frame's `e1` in hull axes (its `forward` less the part along the normal,
    /// normalised; `e2 = e3 × e1`), when a modal structure or a 3-D cargo needs the frame.
    pub e1: Option<[ExprId; 3]>,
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
    /// Where its particles move: along the normal, or in three dimensions in a box.
    pub space: Space,
    /// Where it is declared.
    pub span: Span,
}

/// Where a cargo's particles move (docs/physics.md §2, §8).
#[derive(Debug, Clone)]
pub enum Space {
    /// Along the mount normal only (the paper's cargo, the default).
    Normal,
    /// In three dimensions, in the mount frame, inside a box.
    ThreeD(BoxInterior),
}

/// The box a 3-D cargo moves in: where it is placed, and the planes that bound its
/// particles' travel (docs/physics.md §8).
#[derive(Debug, Clone)]
pub struct BoxInterior {
    /// `(x0, y0)`, m: where its particles start.
    pub at: [ExprId; 2],
    /// The walls `x_lo, x_hi, y_lo, y_hi`, m, when given.
    pub walls: Option<[ExprId; 4]>,
    /// The lid's height, m, when given.
    pub lid: Option<ExprId>,
}

impl Space {
    /// Whether the cargo moves in three dimensions.
    pub fn is_3d(&self) -> bool {
        matches!(self, Space::ThreeD(_))
    }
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
    /// The same across the normal, in a 3-D cargo (docs/physics.md §8).
    pub lateral: ExprId,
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

/// What a contact is on (docs/physics.md §3, §8).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Surface {
    /// The shelf: the floor `z = 0` (or the flexible shelf, or the modal structure).
    Floor,
    /// The four walls of a 3-D cargo, `x = x_lo, x_hi`, `y = y_lo, y_hi`.
    Walls,
    /// The lid of a 3-D cargo, `z = z_lid`.
    Lid,
}

impl Surface {
    /// The planes it is made of: their names (empty for a single plane).
    pub fn planes(self) -> &'static [&'static str] {
        match self {
            Surface::Walls => &WALL_PLANES,
            Surface::Floor | Surface::Lid => &[""],
        }
    }
}

/// The planes of `on walls`, in the order their contacts are made (and, at one instant, their
/// events applied).
pub const WALL_PLANES: [&str; 4] = ["x_lo", "x_hi", "y_lo", "y_hi"];

/// The elasto-plastic bristle friction of a contact (docs/physics.md §8, Dupont et al. 2002).
#[derive(Debug, Clone, Copy)]
pub struct Friction {
    /// The friction coefficient `μ`.
    pub mu: ExprId,
    /// The presliding displacement `z_max`, m.
    pub presliding: ExprId,
    /// The breakaway displacement `z_ba`, m (`0 ≤ z_ba < z_max`).
    pub breakaway: ExprId,
    /// The bristle damping time `τ`, s.
    pub damping: ExprId,
}

/// A contact between a particle and its mount's shelf, or a 3-D cargo's walls or lid.
#[derive(Debug, Clone)]
pub struct Contact {
    /// Its name.
    pub name: String,
    /// The index of the particle.
    pub particle: usize,
    /// What it is on.
    pub surface: Surface,
    /// Its friction, if any.
    pub friction: Option<Friction>,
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
    /// A 3-D particle's position along e1 (`axis` 0) or e2 (1), m.
    ParticleLateral { cargo: usize, particle: usize, axis: usize },
    /// A 3-D particle's velocity along e1 (`axis` 0) or e2 (1), m/s.
    ParticleLateralV { cargo: usize, particle: usize, axis: usize },
    /// A contact's friction force `|F_t|`, N (summed over the planes of its walls).
    ContactFriction { cargo: usize, contact: usize },
    /// One plane of a contact on walls: its normal force, N.
    PlaneForce { cargo: usize, contact: usize, plane: usize },
    /// One plane of a contact on walls: its gap, m.
    PlaneGap { cargo: usize, contact: usize, plane: usize },
    /// One plane of a contact on walls: its friction force `|F_t|`, N.
    PlaneFriction { cargo: usize, contact: usize, plane: usize },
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
