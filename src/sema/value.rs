//! The values the checker computes from expressions, before they become parts of a scenario.
//!
//! A numeric [`Value`] is an expression id with its dimension. Names that refer to scenario
//! objects (a particle, a contact, a cargo, a mount) evaluate to [`Ref`]s, whose fields give
//! signals. Constructor calls the checker does not evaluate itself (`drop(50 mm)`,
//! `stationary(g = ...)`, `steel_uml(...)`) stay [`Value::Call`] until the property that uses
//! them interprets them; bare words (`settled`, `compression_only`) stay [`Value::Symbol`].

use crate::diag::Span;
use crate::expr::ExprId;
use crate::units::Dim;

/// A checked value.
#[derive(Debug, Clone)]
pub enum Value {
    /// A number with a dimension (`None`: unknown, when checking a library without arguments).
    Num {
        /// The expression.
        e: ExprId,
        /// Its dimension.
        dim: Option<Dim>,
        /// The unit the author wrote, when the value is a literal with a unit.
        unit: Option<String>,
    },
    /// A vector of numbers sharing one dimension.
    Vector {
        /// The components.
        e: Vec<ExprId>,
        /// Their dimension.
        dim: Option<Dim>,
    },
    /// The result of a comparison (an expression that is 1 or 0).
    Bool(ExprId),
    /// A string.
    Str(String),
    /// A bare word that names nothing in scope: a symbolic value.
    Symbol(String),
    /// A call the checker does not evaluate itself.
    Call {
        /// The callee.
        name: String,
        /// The arguments: name (if given), value, span.
        args: Vec<CallArg>,
    },
    /// `lo .. hi`.
    Range(Box<Value>, Box<Value>),
    /// `{ name = value, ... }`.
    Record(Vec<(String, Value, Span)>),
    /// A reference to a scenario object.
    Ref(Ref),
    /// The result of an expression that already had an error reported.
    Error,
}

/// An evaluated call argument.
#[derive(Debug, Clone)]
pub struct CallArg {
    /// The name, for `name = value`.
    pub name: Option<String>,
    /// The value.
    pub value: Value,
    /// The argument's span.
    pub span: Span,
    /// The span of the name, or of the value for a positional argument.
    pub name_span: Span,
}

/// A reference to an object of the scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ref {
    /// Particle `index` of cargo `cargo`.
    Particle { cargo: usize, index: usize },
    /// A particle array: `len` particles from `start`.
    ParticleArray { cargo: usize, start: usize, len: usize },
    /// Contact `index` of cargo `cargo`.
    Contact { cargo: usize, index: usize },
    /// One plane (`x_lo`, ...) of a contact on walls.
    ContactPlane { cargo: usize, index: usize, plane: usize },
    /// A contact array of cargo `cargo` (`floor` of `contact floor[i]: ...`): `array` is its
    /// index in the checker's contact names.
    ContactArray { cargo: usize, array: usize },
    /// A cargo.
    Cargo(usize),
    /// A mount.
    Mount(usize),
    /// A mount's flexible shelf.
    Shelf(usize),
    /// A mount's modal structure.
    Structure(usize),
    /// A modal structure's stresses, one per hot spot (`box.structure.stress`).
    StructureStresses(usize),
    /// A modal structure's displacements, one per contact point (`box.structure.u`).
    StructureDisplacements(usize),
    /// A vehicle.
    Vehicle(usize),
}

impl Value {
    /// A plain number's value of a known dimension.
    pub fn num(e: ExprId, dim: Dim) -> Value {
        Value::Num { e, dim: Some(dim), unit: None }
    }

    /// What kind of value this is, for messages: "a number", "a vector", ...
    pub fn kind_name(&self) -> &'static str {
        match self {
            Value::Num { .. } => "a number",
            Value::Vector { .. } => "a vector",
            Value::Bool(_) => "a comparison",
            Value::Str(_) => "a string",
            Value::Symbol(_) => "a name",
            Value::Call { .. } => "a call",
            Value::Range(..) => "a range",
            Value::Record(_) => "a record",
            Value::Ref(r) => r.kind_name(),
            Value::Error => "an error",
        }
    }
}

impl Ref {
    /// What kind of object this is, for messages.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Ref::Particle { .. } => "a particle",
            Ref::ParticleArray { .. } => "a particle array",
            Ref::Contact { .. } => "a contact",
            Ref::ContactPlane { .. } => "a wall of a contact",
            Ref::ContactArray { .. } => "a contact array",
            Ref::Cargo(_) => "a cargo",
            Ref::Mount(_) => "a mount",
            Ref::Shelf(_) => "a shelf",
            Ref::Structure(_) => "a modal structure",
            Ref::StructureStresses(_) => "a modal structure's hot-spot stresses",
            Ref::StructureDisplacements(_) => "a modal structure's point displacements",
            Ref::Vehicle(_) => "a vehicle",
        }
    }
}
