//! The checked scenario: what the checker hands to the IR lowering.
//!
//! Names are resolved, units are checked and converted to SI, loops are unrolled and
//! models instantiated. Every number that may vary between runs (a mass, a stiffness, a
//! mount position) is an [`ExprId`] over runtime parameters; quantities that only exist while
//! the system runs (a contact force, a mount's g-load) appear in outputs and fatigue stresses
//! as [`Node::Signal`](crate::expr::Node::Signal) placeholders listed in
//! [`Scenario::signals`], which the lowering replaces by their equations.

use std::path::PathBuf;

use crate::diag::{Problem, Span};
use crate::expr::{ExprId, ExprPool};
use crate::sema::units::Dim;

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

/// A physical constraint on a value that depends on runtime parameters.
///
/// The checker evaluates it on the values it compiles with; `sweep`, `fit` and Monte Carlo
/// samples evaluate the same list for each parameter vector, so a value is refused with the
/// same words wherever it comes from.
#[derive(Debug, Clone)]
pub struct Constraint {
    /// The constrained value, over parameters only.
    pub value: ExprId,
    /// What it must satisfy.
    pub rule: Rule,
    /// What it is, as a message names it: "the damping of contact `floor` of `bag`".
    pub what: String,
    /// Where the value is written.
    pub span: Span,
}

/// What a constrained value must satisfy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// `> 0`.
    Positive,
    /// `>= 0`.
    NonNegative,
    /// In `[0, 1]` (a restitution).
    UnitInterval,
    /// `< 0` (a strain-life exponent).
    Negative,
}

impl Constraint {
    /// The problem with `value`, if it breaks the rule. A value that is not finite breaks
    /// every rule.
    pub fn violation(&self, value: f64) -> Option<Problem> {
        let what = self.what.clone();
        if !value.is_finite() {
            return Some(Problem::NonFinite { what });
        }
        let text = crate::diag::number(value);
        match self.rule {
            Rule::Positive if value <= 0.0 => Some(Problem::NotPositive { what, value: text }),
            Rule::NonNegative if value < 0.0 => Some(Problem::Negative { what, value: text }),
            Rule::UnitInterval if !(0.0..=1.0).contains(&value) => {
                Some(Problem::OutsideRange { what, value: text, range: "[0, 1]" })
            }
            Rule::Negative if value >= 0.0 => Some(Problem::NotNegativeExponent { what, value: text }),
            _ => None,
        }
    }
}

/// A runtime parameter: a top-level `param` or a cargo's model argument.
#[derive(Debug, Clone)]
pub struct ParamDef {
    /// Its full name: `height`, `bag.ratio`.
    pub name: String,
    /// Its dimension.
    pub dim: Dim,
    /// Its value as an expression of earlier parameters (a default may refer to another).
    pub init: ExprId,
    /// Its value in this compilation.
    pub value: f64,
    /// Whether the model's structure depends on it (an array length): changing it needs a
    /// recompilation, not just a new parameter vector.
    pub structural: bool,
    /// Where it is declared.
    pub span: Span,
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

/// Where a hull's motion comes from, with every option resolved to SI.
#[derive(Debug, Clone, PartialEq)]
pub enum MotionSpec {
    /// At rest under gravity `g` (m/s²).
    Stationary {
        /// The gravity, m/s².
        g: f64,
    },
    /// A table read from a file.
    Table(TableSpec),
    /// A synthetic ISO 8608 course.
    Course(CourseSpec),
}

/// The layouts a motion table may have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableFormat {
    /// `t,fx,fy,fz,wx,wy,wz[,alpha_x,alpha_y,alpha_z]` in SI, hull axes.
    Canonical,
    /// An IMU log: time, gyro, accelerometer.
    Imu,
    /// Multibody output: time, inertial acceleration, orientation, body rates.
    Kinematics,
}

/// `table("file.csv", ...)`.
#[derive(Debug, Clone, PartialEq)]
pub struct TableSpec {
    /// The file, resolved against the model file's folder.
    pub path: PathBuf,
    /// The path as written.
    pub written: String,
    /// The layout.
    pub format: TableFormat,
    /// Column-name overrides: (channel, column name).
    pub columns: Vec<(String, String)>,
    /// Unit factors to SI per channel: (channel, factor).
    pub units: Vec<(String, f64)>,
    /// Offset from the IMU to the centre of mass, m.
    pub offset: [f64; 3],
    /// Number of back-to-back repetitions.
    pub repeat: u32,
    /// Start of the window, s.
    pub from: Option<f64>,
    /// End of the window, s.
    pub to: Option<f64>,
    /// Severity scale.
    pub scale: f64,
    /// The spike detector's threshold in robust standard deviations (`None`: off).
    pub spike_threshold: Option<f64>,
    /// Where it is written.
    pub span: Span,
}

/// `course(class = E, speed = 21 mph, length = 300 m, seed = 1)`.
#[derive(Debug, Clone, PartialEq)]
pub struct CourseSpec {
    /// ISO 8608 class letter, `A` to `H`.
    pub class: char,
    /// Speed, m/s.
    pub speed: f64,
    /// Length, m.
    pub length: f64,
    /// Random seed.
    pub seed: u64,
    /// Output sample rate, Hz.
    pub sample_rate: f64,
    /// Where it is written.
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
    /// The shelf's own degree of freedom, if any.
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

/// When to stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Until {
    /// At this time, s.
    Time(f64),
    /// At the end of the hull motion table.
    End,
}

/// The integrator settings of `simulate { }`.
#[derive(Debug, Clone)]
pub struct Simulate {
    /// When to stop.
    pub until: Until,
    /// Output sample interval, s.
    pub sample_dt: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step, s (infinite when not set).
    pub max_step: f64,
    /// Where it is declared (the file start when there is no block).
    pub span: Span,
}

/// The strain-life or stress-life constants of a material, as parameter expressions.
#[derive(Debug, Clone)]
pub struct MaterialDef {
    /// How it was written: `steel_uml(uts = 300 MPa)`.
    pub written: String,
    /// Young's modulus, Pa.
    pub modulus: ExprId,
    /// Fatigue strength coefficient σ'f, Pa.
    pub sigma_f: ExprId,
    /// Fatigue strength exponent b.
    pub b: ExprId,
    /// Fatigue ductility coefficient ε'f.
    pub eps_f: ExprId,
    /// Fatigue ductility exponent c.
    pub c: ExprId,
    /// Cyclic strength coefficient K', Pa.
    pub k_cyclic: ExprId,
    /// Cyclic strain-hardening exponent n'.
    pub n_cyclic: ExprId,
    /// Endurance life, cycles.
    pub endurance: ExprId,
    /// Where it is written.
    pub span: Span,
}

/// Mean-stress correction of the strain-life method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeanStress {
    /// None.
    None,
    /// Morrow.
    Morrow,
    /// Smith–Watson–Topper.
    Swt,
}

/// The damage method of a fatigue block.
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// `strain_life(mean = ..., notch = ...)`.
    StrainLife {
        /// Mean-stress correction.
        mean: MeanStress,
        /// `notch = neuber` (the default): the stress is elastic, Neuber's rule gives the
        /// local values; `false` for `notch = none`, the stress is the local stress.
        neuber: bool,
    },
    /// `stress_life(s_d = ..., n_d = ..., k = ..., k2 = ...)`: a Basquin curve, stress in Pa.
    StressLife {
        /// Endurance amplitude, Pa.
        s_d: f64,
        /// Endurance life, cycles.
        n_d: f64,
        /// Slope above the knee.
        k: f64,
        /// Slope below the knee (infinite: a cut-off).
        k2: f64,
    },
    /// `pseudo_damage(m = 5)`: Σ n·ΔSᵐ.
    PseudoDamage {
        /// The exponent.
        m: f64,
    },
}

/// How a fatigue block counts the residue of its history (docs/physics.md §9).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResidueRule {
    /// The history is one pass of a repeated sequence: counted as repeating (ASTM E1049
    /// §5.4.5; the second pass of the local path), so its largest loop closes once per pass.
    Repeat,
    /// Half cycles at the ends (one pass).
    Half,
    /// The residue is dropped.
    Discard,
}

/// Miner's rule variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Miner {
    /// Every cycle counts.
    Elementary,
    /// Cycles below the endurance do no damage.
    Original,
}

/// One load case of a fatigue block.
#[derive(Debug, Clone)]
pub struct FatigueCase {
    /// Its name.
    pub name: String,
    /// Its elastic stress history per hot spot (one entry without hot spots), Pa.
    pub stress: Vec<ExprId>,
    /// Where it is declared.
    pub span: Span,
}

/// `fatigue NAME { ... }`.
#[derive(Debug, Clone)]
pub struct FatigueBlock {
    /// Its name.
    pub name: String,
    /// The material (absent for `pseudo_damage` and `stress_life`).
    pub material: Option<MaterialDef>,
    /// The method.
    pub method: Method,
    /// Miner's rule variant.
    pub miner: Miner,
    /// The hot spot names (one unnamed entry when there is no table).
    pub locations: Vec<String>,
    /// The load cases, first the reference.
    pub cases: Vec<FatigueCase>,
    /// Repetitions of the segment in one duty cycle.
    pub repeats: f64,
    /// How the history's residue is counted.
    pub residue: ResidueRule,
    /// The safety factor range on life.
    pub safety: Option<(f64, f64)>,
    /// Where it is declared.
    pub span: Span,
}
