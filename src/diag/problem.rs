//! [`Problem`]: every problem `stow` reports about a model, each with a stable code, and the
//! single `match` per part of a message (message, label, hint) that holds all the wording.
//!
//! A variant carries what its message needs; nothing outside this file writes model-related
//! text.

use std::fmt::{self, Write as _};

use super::Severity;

/// Every problem `stow` can report about a model, each with a stable code.
///
/// Variants carry what the message needs; text is produced by [`Problem::message`],
/// [`Problem::label`] and [`Problem::hint`].
#[derive(Clone, Debug, PartialEq)]
// The variants' fields are the values their messages show; `message` words each.
#[allow(missing_docs)]
pub enum Problem {
    // ---- reading and parsing: E01xx ----
    /// The parser met something it did not expect.
    Syntax { expected: String, found: String },
    /// A number is followed by a word that is not a unit.
    UnknownUnit { name: String, suggestion: Option<String> },
    /// Parentheses, braces or operators nest deeper than the parser allows.
    NestingTooDeep { limit: usize },
    /// A number literal is too large (or too small) for a 64-bit float.
    NumberOutOfRange { text: String },
    /// The file is not UTF-8 text.
    NotUtf8,
    /// The file is larger than a model file may be.
    FileTooLarge { bytes: usize, limit: usize },
    /// The file holds no items at all.
    EmptyFile,
    /// A string has an escape other than `\"`, `\\`, `\n`, `\t`.
    InvalidEscape { escape: String },
    /// An opening delimiter is never closed.
    Unclosed { delimiter: char },
    /// The model file to check cannot be read (it does not exist, or is a folder...).
    UnreadableFile { path: String, reason: String },

    // ---- names, imports, properties: E02xx ----
    /// A name that is defined nowhere in scope.
    UnknownName { name: String, suggestion: Option<String> },
    /// A name defined twice in the same scope.
    Duplicate { kind: &'static str, name: String },
    /// A property the element does not have.
    UnknownProperty { element: &'static str, name: String, suggestion: Option<String> },
    /// A property the element requires.
    MissingProperty { element: &'static str, name: &'static str },
    /// An import that matches no stdlib module or file.
    UnknownImport { path: String, searched: Vec<String> },
    /// Files that import each other in a circle.
    ImportCycle { chain: Vec<String> },
    /// Imports nested deeper than allowed.
    ImportTooDeep { limit: usize },
    /// A call of a function or model that does not exist.
    UnknownFunction { name: String, suggestion: Option<String> },
    /// A call with the wrong number of positional arguments.
    ArgumentCount { callee: String, expected: String, found: usize },
    /// A named argument the callee does not take.
    UnknownArgument { callee: String, name: String, suggestion: Option<String> },
    /// An argument without a default that was not given.
    MissingArgument { callee: String, name: String },
    /// An argument given twice (by position and by name, or twice by name).
    DuplicateArgument { callee: String, name: String },
    /// A positional argument after a named one.
    PositionalAfterNamed,
    /// A symbolic value that is not one of the choices of its property.
    UnknownChoice { property: String, found: String, choices: Vec<&'static str> },
    /// `a.b` where `a` has no field `b`.
    UnknownField { base: String, field: String, choices: Vec<String>, suggestion: Option<String> },
    /// A particle name an element refers to that its model does not declare.
    UnknownParticle { name: String, suggestion: Option<String> },
    /// A name used as something it is not (a model as a material, a number as a particle...).
    WrongKind { name: String, expected: &'static str, found: &'static str },
    /// A construct in a place where it has no meaning.
    NotAllowedHere { what: String, place: &'static str },
    /// A second `simulate` block.
    SecondSimulate,
    /// A mount given both a `normal` and an angle (`roll` or `pitch`) that orients it.
    NormalAndAngles { angles: Vec<String> },
    /// A contact with a plain name in a `for` loop: it needs an index (`floor[i]`).
    ContactInLoop { name: String },

    // ---- types, units, constants: E03xx ----
    /// A value of the wrong physical dimension.
    DimensionMismatch { context: String, expected: String, found: String },
    /// `a + b` or `a < b` with operands of different dimensions.
    IncompatibleOperands { op: &'static str, left: String, right: String },
    /// A value of the wrong kind (a vector where a number is needed, ...).
    TypeMismatch { context: String, expected: &'static str, found: &'static str },
    /// `x ^ y` with a non-dimensionless or non-constant exponent on a dimensioned base.
    BadPower { reason: &'static str },
    /// A function of a dimensionless argument (exp, ln, sin, ...) given a dimensioned one.
    NotDimensionless { function: String, found: String },
    /// `sqrt` of a dimension with an odd exponent.
    OddSqrt { found: String },
    /// A value that must be known when the model is compiled is not (an array size...).
    NotConstant { what: &'static str },
    /// A constant that must be an integer is not.
    NotInteger { what: &'static str, value: f64 },
    /// Evaluating a constant gave infinity or NaN.
    NonFinite { what: String },
    /// An array index outside the array.
    IndexOutOfRange { name: String, index: i64, len: usize },
    /// A constant division by zero.
    DivisionByZero,
    /// More particles in one cargo than the limit allows.
    TooManyParticles { count: usize, limit: usize },
    /// Loops that unroll into more iterations than the limit allows.
    TooManyIterations { count: usize, limit: usize },
    /// A property that must be known before the run refers to the simulation state.
    DependsOnState { what: String },

    // ---- physics checks: E04xx / W04xx ----
    /// A mass, stiffness or other quantity that must be positive is not.
    NotPositive { what: String, value: String },
    /// A quantity that must not be negative is.
    Negative { what: String, value: String },
    /// A spring or damper from a particle to itself.
    SelfConnection { element: &'static str, particle: String },
    /// A contact naming a particle of another cargo.
    ForeignParticle { particle: String, cargo: String },
    /// A tolerance loose enough to change the results (warning).
    LooseTolerance { what: String, value: String, limit: String },
    /// A fatigue case whose load is the force of a contact with restitution (warning): the
    /// impacts' impulses are not in the history.
    ImpulsiveLoad { case: String, contact: String },
    /// A range written with its larger end first where the order matters.
    ReversedRange { what: String, lo: String, hi: String },
    /// A value outside the range it must lie in (a restitution outside [0, 1]).
    OutsideRange { what: String, value: String, range: &'static str },
    /// An output name that no element provides.
    UnknownOutput { cargo: String, name: String, choices: Vec<String>, suggestion: Option<String> },
    /// A particle with no path through springs and dampers to any contact (warning).
    Unsupported { particle: String },
    /// A mount normal of zero length.
    ZeroNormal,
    /// A contact point or hot spot that a modal structure's data file does not list.
    UnknownPoint { mount: String, what: &'static str, found: String, choices: Vec<String> },
    /// A mount's `forward` along its normal: the mount frame has no `e1`.
    ParallelForward { mount: String },
    /// A fatigue case whose stress is the same at every location of its block.
    SameStressEverywhere { case: String, locations: usize },
    /// A cargo on a modal structure of several contact points that names none (for some of
    /// its contacts, `contacts`; empty: for all).
    MissingPoint { cargo: String, contacts: Vec<String>, mount: String, choices: Vec<String> },
    /// A 3-D element (a contact on walls or a lid, friction, a particle's lateral position) in
    /// a cargo that moves along the normal only.
    NeedsThreeD { what: String, cargo: String },
    /// A 3-D cargo with a contact on walls or a lid but no `walls` or `lid` to bound it.
    MissingBoxPlane { cargo: String, contact: String, property: &'static str },
    /// A settled 3-D cargo with floor friction that stands on more than one floor particle.
    SettledFrictionParticles { cargo: String, count: usize },
    /// A structure point given for a 3-D cargo's wall or lid contact, which is rigid.
    RigidPlanePoint { cargo: String, contact: String, surface: &'static str },
    /// An output that is infinite or NaN at some samples of a run (warning).
    NonFiniteOutput { output: String, count: usize, total: usize, time: String, operation: String },
    /// `until = end` without a motion table to end with.
    EndWithoutTable,
    /// An explicit start that leaves a particle out.
    MissingStartValue { particle: String },
    /// A strain-life exponent that is not negative.
    NotNegativeExponent { what: String, value: String },
    /// The scenario has no `simulate` block, cargo or vehicle it needs.
    MissingItem { what: &'static str },
    /// A data file a model refers to does not exist (a warning for `check`).
    MissingDataFile { path: String, reason: String },
    /// A data file could not be read or parsed.
    DataFile { path: String, message: String },
    /// A motion could not be read or generated (the message names the file, row and column).
    Motion { message: String },
    /// A motion table has a sample that looks like a spike (warning).
    Spike { message: String },
    /// The run failed (the message says when and why).
    RunFailed { message: String },
    /// A scenario parameter no `--set` target matches.
    UnknownSetTarget { name: String, suggestion: Option<String>, known: Vec<String> },
    /// A `--set` value that is not a valid expression.
    BadSetValue { name: String, message: String },
    /// A parameter declared but never used (warning).
    UnusedParameter { name: String },
    /// A unit name after a unit's `*` or `/` that is also a value in scope: it reads as the
    /// unit (`10 N / g` is newtons per gram), which is rarely what was meant (warning).
    UnitShadowsValue { name: String, unit: String },
}

impl Problem {
    /// The stable code of this kind of problem, such as `E0301`.
    pub fn code(&self) -> &'static str {
        use Problem::*;
        match self {
            Syntax { .. } => "E0101",
            UnknownUnit { .. } => "E0102",
            NestingTooDeep { .. } => "E0103",
            NumberOutOfRange { .. } => "E0104",
            NotUtf8 => "E0105",
            FileTooLarge { .. } => "E0106",
            EmptyFile => "E0107",
            InvalidEscape { .. } => "E0108",
            Unclosed { .. } => "E0109",
            UnreadableFile { .. } => "E0110",
            UnknownName { .. } => "E0201",
            Duplicate { .. } => "E0202",
            UnknownProperty { .. } => "E0203",
            MissingProperty { .. } => "E0204",
            UnknownImport { .. } => "E0205",
            ImportCycle { .. } => "E0206",
            ImportTooDeep { .. } => "E0207",
            UnknownFunction { .. } => "E0208",
            ArgumentCount { .. } => "E0209",
            UnknownArgument { .. } => "E0210",
            MissingArgument { .. } => "E0211",
            DuplicateArgument { .. } => "E0212",
            PositionalAfterNamed => "E0213",
            UnknownChoice { .. } => "E0214",
            UnknownField { .. } => "E0215",
            UnknownParticle { .. } => "E0216",
            WrongKind { .. } => "E0217",
            NotAllowedHere { .. } => "E0218",
            SecondSimulate => "E0219",
            NormalAndAngles { .. } => "E0221",
            ContactInLoop { .. } => "E0222",
            UnitShadowsValue { .. } => "W0220",
            DimensionMismatch { .. } => "E0301",
            IncompatibleOperands { .. } => "E0302",
            TypeMismatch { .. } => "E0303",
            BadPower { .. } => "E0304",
            NotDimensionless { .. } => "E0305",
            OddSqrt { .. } => "E0306",
            NotConstant { .. } => "E0307",
            NotInteger { .. } => "E0308",
            NonFinite { .. } => "E0309",
            IndexOutOfRange { .. } => "E0310",
            DivisionByZero => "E0311",
            TooManyParticles { .. } => "E0312",
            TooManyIterations { .. } => "E0313",
            DependsOnState { .. } => "E0314",
            NotPositive { .. } => "E0401",
            Negative { .. } => "E0402",
            SelfConnection { .. } => "E0403",
            ForeignParticle { .. } => "E0404",
            OutsideRange { .. } => "E0405",
            ReversedRange { .. } => "E0414",
            LooseTolerance { .. } => "W0416",
            ImpulsiveLoad { .. } => "W0417",
            UnknownOutput { .. } => "E0406",
            Unsupported { .. } => "W0407",
            ZeroNormal => "E0408",
            UnknownPoint { .. } => "E0415",
            ParallelForward { .. } => "E0416",
            MissingPoint { .. } => "E0417",
            SameStressEverywhere { .. } => "E0418",
            NeedsThreeD { .. } => "E0419",
            MissingBoxPlane { .. } => "E0420",
            SettledFrictionParticles { .. } => "E0421",
            RigidPlanePoint { .. } => "E0422",
            EndWithoutTable => "E0410",
            MissingStartValue { .. } => "E0411",
            NotNegativeExponent { .. } => "E0412",
            MissingItem { .. } => "E0409",
            MissingDataFile { .. } => "W0501",
            DataFile { .. } => "E0502",
            Motion { .. } => "E0503",
            Spike { .. } => "W0504",
            RunFailed { .. } => "E0701",
            NonFiniteOutput { .. } => "W0702",
            UnknownSetTarget { .. } => "E0601",
            BadSetValue { .. } => "E0602",
            UnusedParameter { .. } => "W0603",
        }
    }

    /// How bad this problem is.
    pub fn severity(&self) -> Severity {
        if self.code().starts_with('W') { Severity::Warning } else { Severity::Error }
    }

    /// The one-line message.
    pub fn message(&self) -> String {
        use Problem::*;
        match self {
            Syntax { expected, found } => format!("expected {expected}, found {found}"),
            UnknownUnit { name, .. } => format!("unknown unit `{name}`"),
            NestingTooDeep { limit } => format!("nesting deeper than {limit} levels"),
            NumberOutOfRange { text } => format!("the number `{text}` is out of range"),
            NotUtf8 => "the file is not UTF-8 text".into(),
            FileTooLarge { bytes, limit } => {
                format!(
                    "the file is {} large; a model file may be at most {}",
                    human_bytes(*bytes),
                    human_bytes(*limit)
                )
            }
            EmptyFile => "the file defines nothing".into(),
            InvalidEscape { escape } => format!("unknown escape `{escape}` in a string"),
            Unclosed { delimiter } => format!("this `{delimiter}` is never closed"),
            UnreadableFile { path, reason } => format!("cannot read `{path}`: {reason}"),
            UnknownName { name, .. } => format!("cannot find `{name}` in this scope"),
            Duplicate { kind, name } => format!("the {kind} `{name}` is defined twice"),
            UnknownProperty { element, name, .. } => format!("a {element} has no property `{name}`"),
            MissingProperty { element, name } => format!("this {element} needs {} `{name}`", article(name)),
            UnknownImport { path, .. } => format!("cannot find the module `{path}`"),
            ImportCycle { chain } => format!("import cycle: {}", chain.join(" -> ")),
            ImportTooDeep { limit } => format!("imports nest deeper than {limit} files"),
            UnknownFunction { name, .. } => format!("there is no function or model `{name}`"),
            ArgumentCount { callee, expected, found } => {
                format!(
                    "`{callee}` takes {expected}, but {found} {} given",
                    if *found == 1 { "was" } else { "were" }
                )
            }
            UnknownArgument { callee, name, .. } => format!("`{callee}` has no argument `{name}`"),
            MissingArgument { callee, name } => format!("`{callee}` needs the argument `{name}`"),
            DuplicateArgument { callee, name } => {
                format!("the argument `{name}` of `{callee}` is given twice")
            }
            PositionalAfterNamed => "a positional argument cannot follow a named one".into(),
            UnknownChoice { property, found, .. } => format!("`{found}` is not a valid {property}"),
            UnknownField { base, field, .. } => format!("`{base}` has no `{field}`"),
            UnknownParticle { name, .. } => format!("no particle `{name}` in this model"),
            WrongKind { name, expected, found } => format!("`{name}` is {found}, not {expected}"),
            NotAllowedHere { what, place } => format!("{what} is not allowed in {place}"),
            SecondSimulate => "a scenario has only one `simulate` block".into(),
            ContactInLoop { name } => format!("the contact `{name}` in a `for` loop needs an index"),
            NormalAndAngles { angles } => format!(
                "this mount is oriented twice: by `normal` and by the angle{} {}",
                plural(angles.len()),
                list_choices(angles)
            ),
            DimensionMismatch { context, expected, found } => {
                format!("{context} must be {expected}, but this is {found}")
            }
            IncompatibleOperands { op, left, right } => format!("cannot {op} {left} and {right}"),
            TypeMismatch { context, expected, found } => {
                format!("{context} must be {expected}, but this is {found}")
            }
            BadPower { reason } => format!("invalid power: {reason}"),
            NotDimensionless { function, found } => {
                format!("`{function}` needs a dimensionless argument, but this is {found}")
            }
            OddSqrt { found } => format!("the square root of {found} has no physical unit"),
            NotConstant { what } => format!("{what} must be known when the model is compiled"),
            NotInteger { what, value } => format!("{what} must be a whole number, but this is {value}"),
            NonFinite { what } => format!("{what} is not a finite number"),
            IndexOutOfRange { name, index, len } => {
                format!("index {index} is outside `{name}`, which has {len} element{}", plural(*len))
            }
            DivisionByZero => "division by zero".into(),
            TooManyParticles { count, limit } => {
                format!("this cargo has {count} particles; the limit is {limit}")
            }
            TooManyIterations { count, limit } => {
                format!("the loops of this model run {count} times; the limit is {limit}")
            }
            DependsOnState { what } => format!("{what} must be known before the run starts"),
            EndWithoutTable => "`until = end` needs a vehicle whose motion is a table or a course".into(),
            MissingStartValue { particle } => format!("the start gives no height for `{particle}`"),
            NotNegativeExponent { what, value } => format!("{what} must be negative, but it is {value}"),
            NotPositive { what, value } => format!("{what} must be positive, but it is {value}"),
            Negative { what, value } => format!("{what} must not be negative, but it is {value}"),
            SelfConnection { element, particle } => format!("this {element} joins `{particle}` to itself"),
            ForeignParticle { particle, cargo } => {
                format!("`{particle}` belongs to the cargo `{cargo}`, not to this one")
            }
            OutsideRange { what, value, range } => format!("{what} must lie in {range}, but it is {value}"),
            ReversedRange { what, lo, hi } => format!("the range of {what} `{lo} .. {hi}` is reversed"),
            LooseTolerance { what, value, limit } => {
                format!(
                    "{what} = {value} is loose (above {limit}): impacts may gain or lose energy the model does not have"
                )
            }
            ImpulsiveLoad { case, contact } => format!(
                "the load of the fatigue case `{case}` is the force of `{contact}`, whose restitution is not 0: part of each impact's load is an impulse, which is not in the history"
            ),
            UnknownOutput { cargo, name, .. } => {
                format!("the cargo `{cargo}` has no output, particle or contact `{name}`")
            }
            Unsupported { particle } => format!("the particle `{particle}` rests on nothing"),
            ZeroNormal => "the shelf normal has zero length".into(),
            UnknownPoint { mount, what, found, .. } => {
                format!("the modal structure of `{mount}` has no {what} `{found}`")
            }
            ParallelForward { mount } => {
                format!("the `forward` of mount `{mount}` is parallel to its normal")
            }
            SameStressEverywhere { case, locations } => {
                format!("the stress of case `{case}` is the same at each of its {locations} locations")
            }
            MissingPoint { cargo, contacts, mount, .. } => {
                let of = if contacts.is_empty() {
                    String::new()
                } else {
                    format!(" for {}", list_choices(contacts))
                };
                format!(
                    "the cargo `{cargo}` stands on the modal structure of `{mount}` but names no contact point{of}"
                )
            }
            NeedsThreeD { what, cargo } => {
                format!("{what} needs a 3-D cargo, and `{cargo}` moves along its mount's normal only")
            }
            MissingBoxPlane { cargo, contact, property } => format!(
                "the contact `{contact}` of `{cargo}` needs the cargo's `{property}`, and its cargo block gives none"
            ),
            SettledFrictionParticles { cargo, count } => format!(
                "the settled start of `{cargo}` cannot divide its lateral load between {count} particles on the floor: with floor friction, a settled cargo stands on one"
            ),
            RigidPlanePoint { cargo, contact, surface } => format!(
                "the contact `{contact}` of `{cargo}` is on the box's {surface}, which the model takes as rigid: a structure point for it would have no effect"
            ),
            MissingItem { what } => format!("the scenario has no {what}"),
            MissingDataFile { path, reason } => format!("cannot read the data file `{path}`: {reason}"),
            DataFile { path, message } => format!("in the data file `{path}`: {message}"),
            Motion { message } => message.clone(),
            Spike { message } => message.clone(),
            RunFailed { message } => message.clone(),
            NonFiniteOutput { output, count, total, time, .. } if *count == 0 => format!(
                "the output `{output}` is infinite or NaN between its samples, first at t = {time} s (finite at all {total} samples)"
            ),
            NonFiniteOutput { output, count, total, time, .. } => format!(
                "the output `{output}` is infinite or NaN at {count} of its {total} samples, first at t = {time} s"
            ),
            UnknownSetTarget { name, .. } => format!("`--set {name}=...` matches no parameter"),
            BadSetValue { name, message } => {
                format!("the value given to `--set {name}` is invalid: {message}")
            }
            UnusedParameter { name } => format!("the parameter `{name}` is never used"),
            UnitShadowsValue { name, unit } => {
                format!("`{name}` here is part of the unit `{unit}`, not the value `{name}` in scope")
            }
        }
    }

    /// The text under the primary caret.
    pub fn label(&self) -> String {
        use Problem::*;
        match self {
            Syntax { .. } => "unexpected here".into(),
            UnknownUnit { .. } => "not a unit".into(),
            NestingTooDeep { .. } => "too deep".into(),
            NumberOutOfRange { .. } => "does not fit in a 64-bit float".into(),
            NotUtf8 => "not UTF-8".into(),
            FileTooLarge { .. } | EmptyFile | UnreadableFile { .. } => String::new(),
            InvalidEscape { .. } => "unknown escape".into(),
            Unclosed { .. } => "opened here".into(),
            UnknownName { .. } => "not found".into(),
            Duplicate { .. } => "defined again here".into(),
            UnknownProperty { .. } => "unknown property".into(),
            MissingProperty { name, .. } => format!("missing `{name}`"),
            UnknownImport { .. } => "not found".into(),
            ImportCycle { .. } => "imported again here".into(),
            ImportTooDeep { .. } => "too deep".into(),
            UnknownFunction { .. } => "not found".into(),
            ArgumentCount { .. } => "wrong number of arguments".into(),
            UnknownArgument { .. } => "unknown argument".into(),
            MissingArgument { .. } => "missing argument".into(),
            DuplicateArgument { .. } => "given again here".into(),
            PositionalAfterNamed => "positional argument".into(),
            UnknownChoice { .. } => "not a valid choice".into(),
            UnknownField { .. } => "no such field".into(),
            UnknownParticle { .. } => "not a particle of this model".into(),
            WrongKind { found, .. } => format!("this is {found}"),
            NotAllowedHere { .. } => "not allowed here".into(),
            SecondSimulate => "second `simulate`".into(),
            NormalAndAngles { .. } => "an angle as well as a `normal`".into(),
            ContactInLoop { .. } => "declared by every iteration".into(),
            DimensionMismatch { found, .. } => format!("this is {found}"),
            IncompatibleOperands { op, .. } if needs_same_dimension(op) => "incompatible units".into(),
            IncompatibleOperands { .. } => "cannot be combined".into(),
            TypeMismatch { found, .. } => format!("this is {found}"),
            BadPower { .. } => "invalid power".into(),
            NotDimensionless { found, .. } => format!("this is {found}"),
            OddSqrt { .. } => "odd power".into(),
            NotConstant { .. } => "depends on a run-time value".into(),
            NotInteger { .. } => "not a whole number".into(),
            NonFinite { .. } => "infinite or NaN".into(),
            IndexOutOfRange { .. } => "out of range".into(),
            DivisionByZero => "this is zero".into(),
            TooManyParticles { .. } => "too many particles".into(),
            TooManyIterations { .. } => "too many iterations".into(),
            DependsOnState { .. } => "depends on the simulation state".into(),
            EndWithoutTable => "needs a motion table".into(),
            MissingStartValue { .. } => "incomplete start".into(),
            NotNegativeExponent { .. } => "not negative".into(),
            NotPositive { .. } => "not positive".into(),
            Negative { .. } => "negative".into(),
            SelfConnection { .. } => "same particle at both ends".into(),
            ForeignParticle { .. } => "particle of another cargo".into(),
            OutsideRange { range, .. } => format!("outside {range}"),
            ReversedRange { .. } => "larger end first".into(),
            LooseTolerance { .. } => "loose".into(),
            ImpulsiveLoad { .. } => "this case's load".into(),
            UnknownOutput { .. } => "unknown output".into(),
            Unsupported { .. } => "no spring or damper path to a contact".into(),
            ZeroNormal => "zero vector".into(),
            UnknownPoint { what, .. } => format!("unknown {what}"),
            ParallelForward { .. } => "parallel to the normal".into(),
            MissingPoint { .. } => "needs `point`".into(),
            SameStressEverywhere { .. } => "does not depend on the location".into(),
            NeedsThreeD { .. } => "needs `space = 3d`".into(),
            MissingBoxPlane { property, .. } => format!("needs `{property}`"),
            SettledFrictionParticles { .. } => "starts `settled`".into(),
            RigidPlanePoint { .. } => "a point for a rigid plane".into(),
            MissingItem { .. } => String::new(),
            MissingDataFile { .. } | DataFile { .. } | Motion { .. } | Spike { .. } => {
                "referred to here".into()
            }
            RunFailed { .. } => "the element involved".into(),
            NonFiniteOutput { operation, .. } => format!("{operation} is not finite here"),
            UnknownSetTarget { .. } | BadSetValue { .. } => String::new(),
            UnusedParameter { .. } => "declared here".into(),
            UnitShadowsValue { name, .. } => format!("the unit `{name}`"),
        }
    }

    /// A hint that helps fix the problem, where one does.
    pub fn hint(&self) -> Option<String> {
        use Problem::*;
        let did_you_mean = |s: &Option<String>| s.as_ref().map(|s| format!("did you mean `{s}`?"));
        match self {
            UnknownUnit { suggestion, .. } => did_you_mean(suggestion).or_else(|| {
                Some(
                    "units are SI names such as `m`, `mm`, `kg`, `N/m`, `m/s^2`; see docs/language.md".into(),
                )
            }),
            NestingTooDeep { .. } => Some("split the expression with `let` or `param` definitions".into()),
            NumberOutOfRange { .. } => {
                Some("a number's size must lie between about 4.9e-324 and 1.8e308, or be 0".into())
            }
            FileTooLarge { .. } => {
                Some("generate repeated structure with `for` loops and particle arrays".into())
            }
            EmptyFile => Some(
                "a scenario needs at least a `vehicle`, a `mount`, a `cargo` and a `simulate` block".into(),
            ),
            InvalidEscape { .. } => Some(r#"the escapes are `\"`, `\\`, `\n` and `\t`"#.into()),
            NotUtf8 => Some("save the file as UTF-8".into()),
            UnknownName { suggestion, .. }
            | UnknownProperty { suggestion, .. }
            | UnknownFunction { suggestion, .. }
            | UnknownArgument { suggestion, .. }
            | UnknownParticle { suggestion, .. }
            => did_you_mean(suggestion),
            UnknownSetTarget { suggestion, known, .. } => {
                /// Parameters listed in the hint; the rest are counted.
                const LISTED: usize = 20;
                let list = if known.is_empty() {
                    "the scenario has no parameters to set".to_string()
                } else {
                    let more = known.len().saturating_sub(LISTED);
                    let names = known.iter().take(LISTED).map(|k| format!("`{k}`")).collect::<Vec<_>>();
                    let more = if more > 0 { format!(" and {more} more") } else { String::new() };
                    format!("the parameters are {}{more}", names.join(", "))
                };
                Some(match did_you_mean(suggestion) {
                    Some(d) => format!("{d} {list}"),
                    None => list,
                })
            }
            UnknownField { suggestion, choices, .. } | UnknownOutput { suggestion, choices, .. } => {
                did_you_mean(suggestion).or_else(|| {
                    (!choices.is_empty()).then(|| format!("the choices are {}", list_choices(choices)))
                })
            }
            UnknownImport { searched, .. } => Some(format!("looked for {}", searched.join(", "))),
            UnknownChoice { choices, .. } => Some(format!("the choices are {}", list_choices(choices))),
            PositionalAfterNamed => Some("give this argument by name too".into()),
            IncompatibleOperands { op, .. } if needs_same_dimension(op) => {
                Some("both sides must have the same physical dimension".into())
            }
            // Only the reasons about the exponent; a unit too large has no simple fix.
            BadPower { reason } if reason.contains("exponent") => {
                Some("a dimensioned base needs a constant, whole-number exponent".into())
            }
            NotConstant { .. } => {
                Some("use numbers, `param`s or model arguments with constant values".into())
            }
            Unsupported { .. } => Some("connect it to a contact, or it falls forever".into()),
            ZeroNormal => Some("give the direction the shelf faces, e.g. `(0, 0, 1)`".into()),
            UnknownPoint { found, choices, .. } => {
                did_you_mean(&super::suggest(found, choices.iter().map(String::as_str))).or_else(|| {
                    Some(if choices.is_empty() {
                        "its modal data file lists none".to_string()
                    } else {
                        format!("the choices are {}", list_choices(choices))
                    })
                })
            }
            ParallelForward { .. } => Some(
                "`forward` (hull x, `(1, 0, 0)`, unless given) sets the mount frame's e1 and needs a part across the normal: \
                 give a direction along the shelf"
                    .into(),
            ),
            SameStressEverywhere { .. } => Some(
                "each location would be reported with one stress under its own name: with a table, write the stress with the \
                 location's `unit` record; with `hotspots = MOUNT.structure`, `stress = MOUNT.structure.stress` is each hot spot's own"
                    .into(),
            ),
            NeedsThreeD { .. } => Some(
                "write `space = 3d` in the cargo block: its particles then move in the mount frame, inside its `walls` and under its `lid`"
                    .into(),
            ),
            MissingBoxPlane { property: "walls", .. } => Some(
                "give the travel of the particles' points: `walls = { x = -0.3 m .. 0.3 m, y = -0.2 m .. 0.2 m }`".into(),
            ),
            MissingBoxPlane { .. } => Some("give the lid's height above the floor: `lid = 0.25 m`".into()),
            RigidPlanePoint { .. } => Some(
                "only the floor stands on the modal structure (docs/physics.md §8): name points for the floor contacts only"
                    .into(),
            ),
            SettledFrictionParticles { .. } => Some(
                "how friction shares a static lateral load between several floor particles is not determined by the model: \
                 start with `drop(h)` or give one particle the floor contact"
                    .into(),
            ),
            MissingPoint { choices, .. } if choices.is_empty() => {
                Some("its modal data file lists no contact point (`phi:NAME` columns) to stand on".into())
            }
            MissingPoint { choices, .. } => Some(format!(
                "say where it stands with `point = \"...\"` (or `point = {{ CONTACT = \"...\" }}` per contact); the points are {}",
                list_choices(choices)
            )),
            DependsOnState { .. } => Some(
                "masses, stiffnesses and start values may use parameters, not outputs such as forces".into(),
            ),
            EndWithoutTable => Some("give a time, e.g. `until = 1.5 s`".into()),
            ContactInLoop { name } => Some(format!(
                "name one contact per iteration, `contact {name}[i]: ...`: they are `{name}[0]`, `{name}[1]`, ..., \
                 and `{name}[2].force` reads one"
            )),
            NormalAndAngles { .. } => Some(
                "give either the normal as a vector, `normal = (x, y, z)`, or hull z turned by angles, \
                 `roll = 15 deg` (about hull x) and `pitch = ...` (then about hull y)"
                    .into(),
            ),
            MissingStartValue { .. } => {
                Some("give every particle a height, or use `drop(h)` or `settled`".into())
            }
            MissingDataFile { .. } => Some("`check` goes on without it, but `run` needs it".into()),
            Spike { .. } => Some(
                "the run goes on; check the sensor log if these are not real impacts \
                 (`table(..., spike_threshold = 12)` tunes the detector, `spike_threshold = off` silences it)"
                    .into(),
            ),
            NonFiniteOutput { .. } => Some(
                "its maximum, minimum, mean and RMS are over its finite values; a fatigue case or a sweep refuses it".into(),
            ),
            UnitShadowsValue { name, .. } => Some(format!(
                "after a unit, `*` or `/` and a unit name continue the unit; to use the value `{name}`, \
                 put the quantity before it in parentheses (as in `(10 N) / g`), or rename the value"
            )),
            UnusedParameter { .. } => {
                Some("remove it, or refer to it where it should act (setting it changes nothing)".into())
            }
            ReversedRange { hi, lo, .. } => Some(format!("write the smaller end first: `{hi} .. {lo}`")),
            LooseTolerance { .. } => Some(
                "the results should not change when it is made ten times smaller; check that before trusting them".into(),
            ),
            ImpulsiveLoad { contact, .. } => Some(format!(
                "the impulses are in `events.csv` and the run's summary (`events.impulse` of `{contact}`); a flexible shelf's `force` carries them as a load"
            )),
            OutsideRange { what, .. } if what.contains("restitution") => {
                Some("0 is perfectly inelastic (the paper), 1 perfectly elastic".into())
            }
            _ => None,
        }
    }
}

/// Whether the operation of an `IncompatibleOperands` needs operands of one dimension (a
/// product or a quotient of numbers never does: it fails only for things that are not numbers).
fn needs_same_dimension(op: &str) -> bool {
    matches!(op, "add" | "subtract" | "compare" | "choose between" | "join in a vector")
}

/// "an" before a word that starts with a vowel letter (`an until`), else "a".
fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" }
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

fn list_choices<S: AsRef<str>>(choices: &[S]) -> String {
    let mut out = String::new();
    for (i, c) in choices.iter().enumerate() {
        if i > 0 {
            out.push_str(if i + 1 == choices.len() { " and " } else { ", " });
        }
        let _ = write!(out, "`{}`", c.as_ref());
    }
    out
}

fn human_bytes(n: usize) -> String {
    if n >= 1 << 20 {
        format!("{:.1} MiB", n as f64 / (1u64 << 20) as f64)
    } else if n >= 1 << 10 {
        format!("{:.1} KiB", n as f64 / 1024.0)
    } else {
        format!("{n} bytes")
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "error[{}]: {}", self.code(), self.message())
    }
}
