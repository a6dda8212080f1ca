//! The abstract syntax tree of a `.stow` file: what the author wrote, with a span on every
//! node, before any name is resolved or any unit is checked.
//!
//! The tree is plain data (serialisable for `stow emit --ast`). It holds no pest types. Its
//! depth is bounded by the parser (see `parser::MAX_DEPTH`), so walking it recursively is safe.

use serde::Serialize;

use crate::diag::Span;

/// A parsed file.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct File {
    /// The `//!` lines at the top, without the `//!` marker.
    pub docs: Vec<String>,
    /// The top-level items in source order.
    pub items: Vec<Item>,
}

/// A top-level item with its documentation.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Item {
    /// The `///` lines just above it.
    pub docs: Vec<String>,
    /// What it is.
    pub kind: ItemKind,
    /// The whole item.
    #[serde(skip)]
    pub span: Span,
}

/// The kinds of top-level item.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[serde(tag = "item", rename_all = "snake_case")]
// The fields of a variant are the parts of its syntax, as the grammar names them.
#[allow(missing_docs)]
pub enum ItemKind {
    /// `use a.b`
    Use { path: Vec<Ident> },
    /// `param NAME = value`
    Param { name: Ident, value: Expr },
    /// `model NAME(params) { ... }`
    Model(Model),
    /// `material NAME(params) { ... }`
    Material(Material),
    /// `vehicle NAME { ... }`
    Vehicle { name: Ident, body: Block },
    /// `mount NAME on VEHICLE { ... }`
    Mount { name: Ident, vehicle: Ident, body: Block },
    /// `cargo NAME = MODEL(args) in MOUNT { ... }`
    Cargo { name: Ident, model: Ident, args: Vec<Arg>, mount: Ident, body: Block },
    /// `output NAME = expr`
    Output { name: Ident, value: Expr },
    /// `simulate { ... }`
    Simulate { body: Block },
    /// `fatigue NAME { ... }`
    Fatigue { name: Ident, body: Block },
}

/// A name with its span.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Ident {
    /// The name as written.
    pub name: String,
    /// Where.
    #[serde(skip)]
    pub span: Span,
}

impl Ident {
    /// Whether it is the word `shelf` (a contact's default surface, not shown in the tree).
    fn is_shelf(&self) -> bool {
        self.name == "shelf"
    }
}

/// A declared parameter of a model or material.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ParamDecl {
    /// The parameter's name.
    pub name: Ident,
    /// Its default, if any.
    pub default: Option<Expr>,
}

/// `model NAME(params) { elements }`
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Model {
    /// The model's name.
    pub name: Ident,
    /// Its parameters.
    pub params: Vec<ParamDecl>,
    /// Its elements, in order.
    pub body: Vec<Element>,
}

/// `material NAME(params) { properties }`
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Material {
    /// The material's name.
    pub name: Ident,
    /// Its parameters.
    pub params: Vec<ParamDecl>,
    /// Its properties, which may refer to the parameters and to earlier properties.
    pub body: Block,
}

/// An element of a model body, with its documentation.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Element {
    /// The `///` lines just above it.
    pub docs: Vec<String>,
    /// What it is.
    pub kind: ElementKind,
    /// The whole element.
    #[serde(skip)]
    pub span: Span,
}

/// The kinds of model element.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[serde(tag = "element", rename_all = "snake_case")]
// The fields of a variant are the parts of its syntax, as the grammar names them.
#[allow(missing_docs)]
pub enum ElementKind {
    /// `particle NAME[len] { ... }`
    Particle { name: Ident, len: Option<Expr>, body: Block },
    /// `spring a -- b { ... }`
    Spring { a: Endpoint, b: Endpoint, body: Block },
    /// `damper a -- b { ... }`
    Damper { a: Endpoint, b: Endpoint, body: Block },
    /// `contact NAME: particle on shelf|walls|lid { ... }` (`surface` not shown when `shelf`),
    /// or `contact NAME[index]: ...` (an element of a contact array).
    Contact {
        name: Ident,
        index: Option<Expr>,
        particle: Endpoint,
        #[serde(skip_serializing_if = "Ident::is_shelf")]
        surface: Ident,
        body: Block,
    },
    /// `output NAME = expr`
    Output { name: Ident, value: Expr },
    /// `let NAME = expr`
    Let { name: Ident, value: Expr },
    /// `for VAR in lo..hi { ... }`
    For { var: Ident, lo: Expr, hi: Expr, body: Vec<Element> },
}

/// A particle reference at the end of a spring, damper or contact: `p` or `p[i]`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Endpoint {
    /// The particle or particle array.
    pub name: Ident,
    /// The index into the array, if any.
    pub index: Option<Expr>,
    /// The whole reference.
    #[serde(skip)]
    pub span: Span,
}

/// A property block: `{ name = value ... case NAME { ... } }`.
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct Block {
    /// The properties, in order.
    pub properties: Vec<Property>,
    /// The `case` sub-blocks, in order.
    pub cases: Vec<Case>,
    /// The braces and everything between them (or the header, for an element without a block).
    #[serde(skip)]
    pub span: Span,
}

/// `name = value`
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Property {
    /// The property's name.
    pub name: Ident,
    /// Its value.
    pub value: Expr,
}

/// `case NAME { ... }`
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Case {
    /// The case's name.
    pub name: Ident,
    /// Its properties.
    pub body: Block,
}

/// A call argument: positional or named.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Arg {
    /// The name, for `name = value`.
    pub name: Option<Ident>,
    /// The value.
    pub value: Expr,
}

/// An expression with its span.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// Where.
    #[serde(skip)]
    pub span: Span,
}

/// The kinds of expression.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[serde(rename_all = "snake_case")]
// The fields of a variant are the parts of its syntax, as the grammar names them.
#[allow(missing_docs)]
pub enum ExprKind {
    /// A number as written, `12.5`.
    Number(f64),
    /// `expr UNIT`: a number, parenthesised expression or vector with a unit.
    Quantity { value: Box<Expr>, unit: Unit },
    /// `(a, b, c)`
    Vector(Vec<Expr>),
    /// `"text"`
    Str(String),
    /// A name: a variable, a binding, or a symbolic value such as `settled`.
    Name(String),
    /// `base.field`
    Field { base: Box<Expr>, field: Ident },
    /// `base[index]`
    Index { base: Box<Expr>, index: Box<Expr> },
    /// `f(args)`
    Call { callee: Ident, args: Vec<Arg> },
    /// `-x`
    Neg(Box<Expr>),
    /// `a op b`
    Binary { op: BinOp, left: Box<Expr>, right: Box<Expr> },
    /// `if cond { a } else { b }`
    If { cond: Box<Expr>, then: Box<Expr>, otherwise: Box<Expr> },
    /// `lo .. hi`
    Range { lo: Box<Expr>, hi: Box<Expr> },
    /// `{ name = value, ... }`
    Record(Vec<Property>),
    /// What could not be built: an expression the parser already reported an error about
    /// (a number out of range, nesting too deep, a malformed node). The checker takes it as
    /// that reported error and says nothing more; it never reaches evaluation. `emit --ast`
    /// writes it as `"error"` (and emits a tree only when there was no error).
    Error,
}

impl Expr {
    /// The node standing in for one that could not be built, after its error was reported.
    pub fn error(span: Span) -> Expr {
        Expr { kind: ExprKind::Error, span }
    }
}

/// The binary operators.
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`
    Pow,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `==`
    Eq,
    /// `!=`
    Ne,
}

impl BinOp {
    /// Binding power: higher binds tighter.
    pub fn precedence(self) -> u8 {
        match self {
            BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge | BinOp::Eq | BinOp::Ne => 1,
            BinOp::Add | BinOp::Sub => 2,
            BinOp::Mul | BinOp::Div => 3,
            BinOp::Pow => 5,
        }
    }

    /// Whether `a op b op c` groups as `a op (b op c)`.
    pub fn right_associative(self) -> bool {
        self == BinOp::Pow
    }

    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Pow => "^",
            BinOp::Lt => "<",
            BinOp::Le => "<=",
            BinOp::Gt => ">",
            BinOp::Ge => ">=",
            BinOp::Eq => "==",
            BinOp::Ne => "!=",
        }
    }
}

/// A unit as written: factors such as `N`, `s^2`, each multiplied or divided in.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Unit {
    /// The factors in order; the first is always multiplied.
    pub factors: Vec<UnitFactor>,
    /// The unit's text as written, for messages (`N*s/m`).
    pub text: String,
    /// Where.
    #[serde(skip)]
    pub span: Span,
}

/// One factor of a unit: `name^power`, multiplied or divided.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct UnitFactor {
    /// The unit name, `kN`.
    pub name: String,
    /// The integer power, negative when the factor divides.
    pub power: i32,
}
