//! Expression evaluation: AST expressions to checked [`Value`]s, with dimensions.
//!
//! Arithmetic builds nodes in the scenario's expression pool (folding constants as it goes);
//! every operator and function checks the dimensions of its operands. Names are looked up in a
//! [`Scope`]; a name bound to nothing is a symbolic value, left for the property that uses it
//! to accept or reject. Errors are reported once, and the failed value becomes
//! [`Value::Error`], which every consumer accepts silently, so one mistake gives one message.

use std::collections::HashMap;

use super::Checker;
use super::value::{CallArg, Ref, Value};
use crate::diag::{Problem, Span, suggest};
use crate::expr::{ExprId, Func1, Func2};
use crate::sema::scenario::{Signal, Surface, WALL_PLANES};
use crate::syntax::ast::{BinOp, Expr, ExprKind};
use crate::units::{self, Dim};

/// Lexical scopes: a stack of name → value maps, innermost last.
#[derive(Debug, Default, Clone)]
pub struct Scope {
    frames: Vec<HashMap<String, Value>>,
}

impl Scope {
    /// A scope with one empty frame.
    pub fn new() -> Scope {
        Scope { frames: vec![HashMap::new()] }
    }

    /// Opens an inner frame.
    pub fn push(&mut self) {
        self.frames.push(HashMap::new());
    }

    /// Closes the innermost frame.
    pub fn pop(&mut self) {
        self.frames.pop();
    }

    /// Binds a name in the innermost frame. Returns false, and keeps the first binding, if
    /// the name was already bound there: the first definition is the one errors point to.
    pub fn bind(&mut self, name: &str, value: Value) -> bool {
        match self.frames.last_mut() {
            Some(frame) => match frame.entry(name.to_string()) {
                std::collections::hash_map::Entry::Occupied(_) => false,
                std::collections::hash_map::Entry::Vacant(slot) => {
                    slot.insert(value);
                    true
                }
            },
            None => false,
        }
    }

    /// Looks a name up, innermost first.
    pub fn get(&self, name: &str) -> Option<&Value> {
        self.frames.iter().rev().find_map(|f| f.get(name))
    }

    /// Every bound name, for suggestions.
    pub fn names(&self) -> Vec<&str> {
        let mut names: Vec<&str> = self.frames.iter().flat_map(|f| f.keys().map(String::as_str)).collect();
        names.sort_unstable();
        names.dedup();
        names
    }
}

/// The math functions of the language.
const FUNCTIONS: [&str; 9] = ["sqrt", "exp", "ln", "sin", "cos", "tan", "abs", "min", "max"];

impl Checker<'_> {
    /// Evaluates an expression in a scope.
    pub(super) fn eval(&mut self, scope: &Scope, e: &Expr) -> Value {
        let span = e.span;
        match &e.kind {
            ExprKind::Number(v) => Value::num(self.pool.constant(*v, span), Dim::NONE),
            // The parser reported why this node could not be built: nothing more to say.
            ExprKind::Error => Value::Error,
            ExprKind::Quantity { value, unit } => {
                let inner = self.eval(scope, value);
                // `10 N / g` with a value `g` in scope: the grammar reads newtons per gram. Units
                // are written without spaces (`N/m`, even with a mass `m` in scope); spaces
                // around the operator are the sign of a division by the value.
                let spaced = self
                    .sources
                    .file(unit.span.file)
                    .text
                    .get(unit.span.range())
                    .is_some_and(|text| text.trim().contains(char::is_whitespace));
                for factor in unit.factors.iter().skip(1).filter(|_| spaced) {
                    if scope.get(&factor.name).is_some() {
                        let problem =
                            Problem::UnitShadowsValue { name: factor.name.clone(), unit: unit.text.clone() };
                        self.report(problem, unit.span);
                    }
                }
                let factors: Vec<(String, i32)> =
                    unit.factors.iter().map(|f| (f.name.clone(), f.power)).collect();
                let (factor, udim) = match units::resolve(&factors) {
                    Ok(r) => r,
                    // The grammar admits only known unit names, so a known name here means
                    // its powers overflowed (`s*s*s*...`), not that it is unknown.
                    Err(name) if units::unit(&name).is_some() => {
                        self.report(
                            Problem::BadPower { reason: "the resulting unit is too large" },
                            unit.span,
                        );
                        return Value::Error;
                    }
                    Err(name) => {
                        self.report(Problem::UnknownUnit { name, suggestion: None }, unit.span);
                        return Value::Error;
                    }
                };
                let k = self.pool.constant(factor, unit.span);
                match inner {
                    Value::Num { e, dim, .. } => {
                        let e = self.pool.mul(e, k, span);
                        let dim = dim.and_then(|d| d.times(udim));
                        Value::Num { e, dim, unit: Some(unit.text.clone()) }
                    }
                    Value::Vector { e: comps, dim } => {
                        let comps = comps.into_iter().map(|c| self.pool.mul(c, k, span)).collect();
                        Value::Vector { e: comps, dim: dim.and_then(|d| d.times(udim)) }
                    }
                    Value::Error => Value::Error,
                    other => {
                        self.type_mismatch("a value with a unit", "a number", &other, value.span);
                        Value::Error
                    }
                }
            }
            ExprKind::Vector(items) => {
                let mut comps = Vec::with_capacity(items.len());
                let mut dim: Option<Option<Dim>> = None;
                for item in items {
                    match self.eval(scope, item) {
                        Value::Num { e, dim: d, .. } => {
                            match dim {
                                None => dim = Some(d),
                                Some(prev) if !dims_agree(prev, d) => {
                                    let problem = Problem::IncompatibleOperands {
                                        op: "join in a vector",
                                        left: describe(prev),
                                        right: describe(d),
                                    };
                                    self.report(problem, item.span);
                                    return Value::Error;
                                }
                                Some(prev) => dim = Some(prev.or(d)),
                            }
                            comps.push(e);
                        }
                        Value::Error => return Value::Error,
                        other => {
                            self.type_mismatch("a vector component", "a number", &other, item.span);
                            return Value::Error;
                        }
                    }
                }
                Value::Vector { e: comps, dim: dim.flatten() }
            }
            ExprKind::Str(s) => Value::Str(s.clone()),
            ExprKind::Name(name) => match scope.get(name) {
                Some(v) => v.clone(),
                None => Value::Symbol(name.clone()),
            },
            ExprKind::Field { base, field } => {
                let base_value = self.eval(scope, base);
                self.field(base_value, &base.span, &field.name, field.span, span)
            }
            ExprKind::Index { base, index } => {
                let base_value = self.eval(scope, base);
                let index_value = self.eval(scope, index);
                self.index(base_value, base, index_value, index.span, span)
            }
            ExprKind::Call { callee, args } => {
                let mut evaluated = Vec::with_capacity(args.len());
                for a in args {
                    let value = self.eval(scope, &a.value);
                    let name_span = a.name.as_ref().map_or(a.value.span, |n| n.span);
                    let arg_span = name_span.to(a.value.span);
                    evaluated.push(CallArg {
                        name: a.name.as_ref().map(|n| n.name.clone()),
                        value,
                        span: arg_span,
                        name_span,
                    });
                }
                if FUNCTIONS.contains(&callee.name.as_str()) && scope.get(&callee.name).is_none() {
                    return self.math_call(&callee.name, evaluated, span);
                }
                Value::Call { name: callee.name.clone(), args: evaluated }
            }
            ExprKind::Neg(inner) => match self.eval(scope, inner) {
                Value::Num { e, dim, .. } => Value::Num { e: self.pool.neg(e, span), dim, unit: None },
                Value::Vector { e: comps, dim } => {
                    Value::Vector { e: comps.into_iter().map(|c| self.pool.neg(c, span)).collect(), dim }
                }
                Value::Error => Value::Error,
                other => {
                    self.type_mismatch("the operand of `-`", "a number", &other, inner.span);
                    Value::Error
                }
            },
            ExprKind::Binary { op, left, right } => {
                let l = self.eval(scope, left);
                let r = self.eval(scope, right);
                self.binary(*op, l, left.span, r, right.span, span)
            }
            ExprKind::If { cond, then, otherwise } => {
                let c = self.eval(scope, cond);
                let a = self.eval(scope, then);
                let b = self.eval(scope, otherwise);
                let c = match c {
                    Value::Bool(c) => c,
                    Value::Error => return Value::Error,
                    other => {
                        self.type_mismatch("the condition of `if`", "a comparison", &other, cond.span);
                        return Value::Error;
                    }
                };
                match (a, b) {
                    (Value::Num { e: ea, dim: da, .. }, Value::Num { e: eb, dim: db, .. }) => {
                        if !dims_agree(da, db) {
                            let problem = Problem::IncompatibleOperands {
                                op: "choose between",
                                left: describe(da),
                                right: describe(db),
                            };
                            self.report(problem, span);
                            return Value::Error;
                        }
                        Value::Num { e: self.pool.select(c, ea, eb, span), dim: da.or(db), unit: None }
                    }
                    (Value::Error, _) | (_, Value::Error) => Value::Error,
                    (a, b) => {
                        // Non-numeric branches (symbols, strings) must be decided when compiling.
                        match self.pool.as_const(c) {
                            Some(v) if v != 0.0 => a,
                            Some(_) => b,
                            None => {
                                self.report(
                                    Problem::NotConstant { what: "a condition choosing between non-numbers" },
                                    cond.span,
                                );
                                Value::Error
                            }
                        }
                    }
                }
            }
            ExprKind::Range { lo, hi } => {
                let lo = self.eval(scope, lo);
                let hi = self.eval(scope, hi);
                Value::Range(Box::new(lo), Box::new(hi))
            }
            ExprKind::Record(props) => {
                // A field given twice is reported, and the first one stays (as for properties).
                let mut fields: Vec<(String, Value, Span)> = Vec::with_capacity(props.len());
                for p in props {
                    if let Some((_, _, first)) = fields.iter().find(|(n, _, _)| *n == p.name.name) {
                        let d = crate::diag::Diagnostic::new(
                            Problem::Duplicate { kind: "field", name: p.name.name.clone() },
                            p.name.span,
                        )
                        .with_related(*first, "first set here");
                        self.diags.push(d);
                        continue;
                    }
                    let value = self.eval(scope, &p.value);
                    fields.push((p.name.name.clone(), value, p.name.span));
                }
                Value::Record(fields)
            }
        }
    }

    /// `base.field`.
    fn field(&mut self, base: Value, base_span: &Span, field: &str, field_span: Span, span: Span) -> Value {
        let unknown = |this: &mut Self, base_name: String, choices: Vec<String>| {
            let suggestion = suggest(field, choices.iter().map(String::as_str));
            this.report(
                Problem::UnknownField { base: base_name, field: field.to_string(), choices, suggestion },
                field_span,
            );
            Value::Error
        };
        match base {
            Value::Ref(Ref::Particle { cargo, index }) => {
                let particle = index;
                let lateral = ["x", "y", "vx", "vy"].iter().position(|f| *f == field);
                match (field, lateral) {
                    ("q", _) => self.signal(Signal::ParticleQ { cargo, particle }, Dim::LENGTH, span),
                    ("v", _) => self.signal(Signal::ParticleV { cargo, particle }, Dim::VELOCITY, span),
                    (_, Some(_)) if !self.may_be_3d(cargo) => {
                        let what = format!("the lateral `{field}` of a particle");
                        let cargo = self.cargos[cargo].name.clone();
                        self.report(Problem::NeedsThreeD { what, cargo }, field_span);
                        Value::Error
                    }
                    (_, Some(k)) if k < 2 => {
                        self.signal(Signal::ParticleLateral { cargo, particle, axis: k }, Dim::LENGTH, span)
                    }
                    (_, Some(k)) => {
                        let signal = Signal::ParticleLateralV { cargo, particle, axis: k - 2 };
                        self.signal(signal, Dim::VELOCITY, span)
                    }
                    _ => {
                        let name = self.particle_name(cargo, index);
                        let mut choices = vec!["q".to_string(), "v".to_string()];
                        if self.may_be_3d(cargo) {
                            choices.extend(["x", "y", "vx", "vy"].map(String::from));
                        }
                        unknown(self, name, choices)
                    }
                }
            }
            Value::Ref(Ref::Contact { cargo, index }) => {
                let contact = index;
                let k = &self.cargos[cargo].contacts[index];
                let (walls, friction) = (k.surface == Surface::Walls, k.friction.is_some());
                let plane = WALL_PLANES.iter().position(|p| *p == field);
                match field {
                    "force" => self.signal(Signal::ContactForce { cargo, contact }, Dim::FORCE, span),
                    "gap" if !walls => self.signal(Signal::ContactGap { cargo, contact }, Dim::LENGTH, span),
                    "friction" if friction => {
                        self.signal(Signal::ContactFriction { cargo, contact }, Dim::FORCE, span)
                    }
                    _ if walls && plane.is_some() => {
                        Value::Ref(Ref::ContactPlane { cargo, index, plane: plane.unwrap_or(0) })
                    }
                    _ => {
                        let name = k.name.clone();
                        let mut choices = vec!["force".to_string()];
                        if walls {
                            choices.extend(WALL_PLANES.map(String::from));
                        } else {
                            choices.push("gap".into());
                        }
                        if friction {
                            choices.push("friction".into());
                        }
                        unknown(self, name, choices)
                    }
                }
            }
            Value::Ref(Ref::ContactPlane { cargo, index, plane }) => {
                let contact = index;
                let friction = self.cargos[cargo].contacts[index].friction.is_some();
                match field {
                    "force" => self.signal(Signal::PlaneForce { cargo, contact, plane }, Dim::FORCE, span),
                    "gap" => self.signal(Signal::PlaneGap { cargo, contact, plane }, Dim::LENGTH, span),
                    "friction" if friction => {
                        self.signal(Signal::PlaneFriction { cargo, contact, plane }, Dim::FORCE, span)
                    }
                    _ => {
                        let name =
                            format!("{}.{}", self.cargos[cargo].contacts[index].name, WALL_PLANES[plane]);
                        let mut choices = vec!["force".to_string(), "gap".to_string()];
                        if friction {
                            choices.push("friction".into());
                        }
                        unknown(self, name, choices)
                    }
                }
            }
            Value::Ref(Ref::Mount(m)) => match field {
                "gload" => self.signal(Signal::Gload { mount: m }, Dim::NONE, span),
                "specific_force" => self.signal(Signal::SpecificForce { mount: m }, Dim::ACCELERATION, span),
                "shelf" if self.mount_is_flexible(m) => Value::Ref(Ref::Shelf(m)),
                "structure" if self.mount_structure(m).is_some() => Value::Ref(Ref::Structure(m)),
                // Reported where the structure failed to read.
                "structure" if self.unread_structures.contains(&m) => Value::Error,
                _ => {
                    let mut choices = vec!["gload".to_string(), "specific_force".to_string()];
                    if self.mount_is_flexible(m) {
                        choices.push("shelf".into());
                    }
                    if self.mount_structure(m).is_some() {
                        choices.push("structure".into());
                    }
                    let name = self.mounts[m].name.clone();
                    unknown(self, name, choices)
                }
            },
            Value::Ref(Ref::Shelf(m)) => match field {
                "force" => self.signal(Signal::ShelfForce { mount: m }, Dim::FORCE, span),
                "q" => self.signal(Signal::ShelfQ { mount: m }, Dim::LENGTH, span),
                _ => {
                    let name = format!("{}.shelf", self.mounts[m].name);
                    unknown(self, name, vec!["force".into(), "q".into()])
                }
            },
            Value::Ref(Ref::Structure(m)) => match field {
                "stress" => Value::Ref(Ref::StructureStresses(m)),
                "u" => Value::Ref(Ref::StructureDisplacements(m)),
                _ => {
                    let name = format!("{}.structure", self.mounts[m].name);
                    unknown(self, name, vec!["stress".into(), "u".into()])
                }
            },
            Value::Ref(Ref::StructureStresses(m)) => self.structure_stress(m, field, field_span, span),
            Value::Ref(Ref::StructureDisplacements(m)) => {
                self.structure_signal(m, StructureMember::Point, field, field_span, span)
            }
            Value::Ref(Ref::Cargo(c)) => match self.cargo_field(c, field) {
                Some(v) => v,
                None => {
                    let choices = self.cargo_field_names(c);
                    let suggestion = suggest(field, choices.iter().map(String::as_str));
                    let cargo = self.cargos[c].name.clone();
                    self.report(
                        Problem::UnknownOutput { cargo, name: field.to_string(), choices, suggestion },
                        field_span,
                    );
                    Value::Error
                }
            },
            Value::Record(entries) => match entries.iter().find(|(n, _, _)| n == field) {
                Some((_, v, _)) => v.clone(),
                None => {
                    let choices = entries.iter().map(|(n, _, _)| n.clone()).collect();
                    unknown(self, "this record".into(), choices)
                }
            },
            Value::Vector { e, dim } if e.len() <= 3 && matches!(field, "x" | "y" | "z") => {
                let i = match field {
                    "x" => 0,
                    "y" => 1,
                    _ => 2,
                };
                match e.get(i) {
                    Some(&c) => Value::Num { e: c, dim, unit: None },
                    None => unknown(self, "this vector".into(), vec!["x".into(), "y".into()]),
                }
            }
            Value::Symbol(name) => {
                self.unknown_name(&name, *base_span);
                Value::Error
            }
            Value::Error => Value::Error,
            other => {
                self.type_mismatch(
                    format!("the base of `.{field}`"),
                    "a particle, contact, cargo, mount or record",
                    &other,
                    *base_span,
                );
                Value::Error
            }
        }
    }

    /// `box.structure.stress.HOT_SPOT`: the stress at a hot spot of a modal structure, Pa.
    pub(super) fn structure_stress(&mut self, m: usize, hotspot: &str, at: Span, span: Span) -> Value {
        self.structure_signal(m, StructureMember::HotSpot, hotspot, at, span)
    }

    /// A modal structure's displacement at a contact point (m) or stress at a hot spot (Pa),
    /// by name; an unknown name is reported with the choices.
    fn structure_signal(
        &mut self,
        m: usize,
        member: StructureMember,
        name: &str,
        at: Span,
        span: Span,
    ) -> Value {
        let names: Vec<String> = self
            .mount_structure(m)
            .map(|s| match member {
                StructureMember::Point => &s.points,
                StructureMember::HotSpot => &s.hotspots,
            })
            .map(|list| list.iter().map(|(n, _)| n.clone()).collect())
            .unwrap_or_default();
        let Some(index) = names.iter().position(|n| n == name) else {
            let what = match member {
                StructureMember::Point => "contact point",
                StructureMember::HotSpot => "hot spot",
            };
            let mount = self.mounts[m].name.clone();
            let problem = Problem::UnknownPoint { mount, what, found: name.to_string(), choices: names };
            self.report(problem, at);
            return Value::Error;
        };
        match member {
            StructureMember::Point => {
                self.signal(Signal::StructureU { mount: m, point: index }, Dim::LENGTH, span)
            }
            StructureMember::HotSpot => {
                self.signal(Signal::StructureStress { mount: m, hotspot: index }, Dim::STRESS, span)
            }
        }
    }

    /// `base[index]`.
    fn index(&mut self, base: Value, base_expr: &Expr, index: Value, index_span: Span, span: Span) -> Value {
        let Some(i) = self.const_integer(&index, index_span, "an index") else {
            return Value::Error;
        };
        match base {
            Value::Ref(Ref::ParticleArray { cargo, start, len }) => {
                if i < 0 || i as usize >= len {
                    let name = match &base_expr.kind {
                        ExprKind::Name(n) => n.clone(),
                        _ => "the array".into(),
                    };
                    self.report(Problem::IndexOutOfRange { name, index: i, len }, index_span);
                    return Value::Error;
                }
                Value::Ref(Ref::Particle { cargo, index: start + i as usize })
            }
            Value::Vector { e, dim } => match usize::try_from(i).ok().and_then(|i| e.get(i)) {
                Some(&c) => Value::Num { e: c, dim, unit: None },
                None => {
                    self.report(
                        Problem::IndexOutOfRange { name: "the vector".into(), index: i, len: e.len() },
                        index_span,
                    );
                    Value::Error
                }
            },
            Value::Error => Value::Error,
            Value::Symbol(name) => {
                self.unknown_name(&name, base_expr.span);
                Value::Error
            }
            other => {
                self.type_mismatch("an indexed value", "a particle array or a vector", &other, span);
                Value::Error
            }
        }
    }

    /// `sqrt`, `exp`, `ln`, `sin`, `cos`, `tan`, `abs`, `min`, `max`.
    fn math_call(&mut self, name: &str, args: Vec<CallArg>, span: Span) -> Value {
        let want = if matches!(name, "min" | "max") { 2 } else { 1 };
        if args.len() != want || args.iter().any(|a| a.name.is_some()) {
            let expected = format!("{want} positional argument{}", if want == 1 { "" } else { "s" });
            self.report(Problem::ArgumentCount { callee: name.into(), expected, found: args.len() }, span);
            return Value::Error;
        }
        let mut nums = Vec::with_capacity(2);
        for a in &args {
            match &a.value {
                Value::Num { e, dim, .. } => nums.push((*e, *dim, a.span)),
                Value::Error => return Value::Error,
                Value::Symbol(s) => {
                    self.unknown_name(s, a.span);
                    return Value::Error;
                }
                other => {
                    self.type_mismatch(format!("the argument of `{name}`"), "a number", other, a.span);
                    return Value::Error;
                }
            }
        }
        let (x, dx, xspan) = nums[0];
        match name {
            "min" | "max" => {
                let (y, dy, _) = nums[1];
                if !dims_agree(dx, dy) {
                    self.report(
                        Problem::IncompatibleOperands {
                            op: "compare",
                            left: describe(dx),
                            right: describe(dy),
                        },
                        span,
                    );
                    return Value::Error;
                }
                let f = if name == "min" { Func2::Min } else { Func2::Max };
                Value::Num { e: self.pool.binary(f, x, y, span), dim: dx.or(dy), unit: None }
            }
            "abs" => Value::Num { e: self.pool.unary(Func1::Abs, x, span), dim: dx, unit: None },
            "sqrt" => {
                let dim = match dx.map(|d| (d, d.sqrt())) {
                    Some((_, Some(h))) => Some(h),
                    Some((d, None)) => {
                        self.report(Problem::OddSqrt { found: d.describe() }, xspan);
                        return Value::Error;
                    }
                    None => None,
                };
                self.check_const_domain(x, xspan, |v| v >= 0.0, "sqrt");
                Value::Num { e: self.pool.unary(Func1::Sqrt, x, span), dim, unit: None }
            }
            _ => {
                if let Some(d) = dx
                    && !d.is_none()
                {
                    self.report(
                        Problem::NotDimensionless { function: name.into(), found: d.describe() },
                        xspan,
                    );
                    return Value::Error;
                }
                let f = match name {
                    "exp" => Func1::Exp,
                    "ln" => Func1::Ln,
                    "sin" => Func1::Sin,
                    "cos" => Func1::Cos,
                    _ => Func1::Tan,
                };
                if f == Func1::Ln {
                    self.check_const_domain(x, xspan, |v| v > 0.0, "ln");
                }
                Value::Num { e: self.pool.unary(f, x, span), dim: Some(Dim::NONE), unit: None }
            }
        }
    }

    /// Reports a constant argument outside a function's domain.
    fn check_const_domain(&mut self, x: ExprId, span: Span, ok: impl Fn(f64) -> bool, function: &str) {
        if let Some(v) = self.pool.as_const(x)
            && !ok(v)
        {
            // "`sqrt(-4)` is not a finite number": the result, not the argument, is at fault.
            self.report(Problem::NonFinite { what: format!("`{function}({v})`") }, span);
        }
    }

    /// `l op r`.
    fn binary(&mut self, op: BinOp, l: Value, lspan: Span, r: Value, rspan: Span, span: Span) -> Value {
        use Value::{Num, Vector};
        let incompatible = |this: &mut Self, what: &'static str, l: &Value, r: &Value| {
            let (left, right) = (value_description(l), value_description(r));
            this.report(Problem::IncompatibleOperands { op: what, left, right }, span);
            Value::Error
        };
        match (op, &l, &r) {
            (_, Value::Error, _) | (_, _, Value::Error) => Value::Error,
            (_, Value::Symbol(s), _) => {
                self.unknown_name(s, lspan);
                Value::Error
            }
            (_, _, Value::Symbol(s)) => {
                self.unknown_name(s, rspan);
                Value::Error
            }
            (BinOp::Add | BinOp::Sub, Num { e: a, dim: da, .. }, Num { e: b, dim: db, .. }) => {
                if !dims_agree(*da, *db) {
                    return incompatible(self, if op == BinOp::Add { "add" } else { "subtract" }, &l, &r);
                }
                let f = if op == BinOp::Add { Func2::Add } else { Func2::Sub };
                Num { e: self.pool.binary(f, *a, *b, span), dim: da.or(*db), unit: None }
            }
            (BinOp::Add | BinOp::Sub, Vector { e: a, dim: da }, Vector { e: b, dim: db }) => {
                if !dims_agree(*da, *db) || a.len() != b.len() {
                    return incompatible(self, if op == BinOp::Add { "add" } else { "subtract" }, &l, &r);
                }
                let f = if op == BinOp::Add { Func2::Add } else { Func2::Sub };
                let e = a.iter().zip(b).map(|(&x, &y)| self.pool.binary(f, x, y, span)).collect();
                Vector { e, dim: da.or(*db) }
            }
            (BinOp::Mul, Num { e: a, dim: da, .. }, Num { e: b, dim: db, .. }) => {
                let dim = combine(*da, *db, Dim::times);
                Num { e: self.pool.mul(*a, *b, span), dim, unit: None }
            }
            (BinOp::Mul, Num { e: k, dim: dk, .. }, Vector { e: v, dim: dv })
            | (BinOp::Mul, Vector { e: v, dim: dv }, Num { e: k, dim: dk, .. }) => {
                let e = v.iter().map(|&x| self.pool.mul(x, *k, span)).collect();
                Vector { e, dim: combine(*dv, *dk, Dim::times) }
            }
            (BinOp::Div, Num { e: a, dim: da, .. }, Num { e: b, dim: db, .. }) => {
                if self.pool.as_const(*b) == Some(0.0) {
                    self.report(Problem::DivisionByZero, rspan);
                    return Value::Error;
                }
                Num { e: self.pool.div(*a, *b, span), dim: combine(*da, *db, Dim::per), unit: None }
            }
            (BinOp::Div, Vector { e: v, dim: dv }, Num { e: k, dim: dk, .. }) => {
                if self.pool.as_const(*k) == Some(0.0) {
                    self.report(Problem::DivisionByZero, rspan);
                    return Value::Error;
                }
                let e = v.iter().map(|&x| self.pool.div(x, *k, span)).collect();
                Vector { e, dim: combine(*dv, *dk, Dim::per) }
            }
            (BinOp::Pow, Num { e: a, dim: da, .. }, Num { e: b, dim: db, .. }) => {
                if let Some(d) = db
                    && !d.is_none()
                {
                    self.report(Problem::BadPower { reason: "the exponent has a unit" }, rspan);
                    return Value::Error;
                }
                let dim = match da {
                    Some(d) if !d.is_none() => {
                        let Some(n) = self.pool.as_const(*b) else {
                            self.report(
                                Problem::BadPower {
                                    reason: "the exponent of a dimensioned base is not constant",
                                },
                                rspan,
                            );
                            return Value::Error;
                        };
                        if n.fract() != 0.0 || n.abs() > 12.0 {
                            self.report(
                                Problem::BadPower {
                                    reason: "the exponent of a dimensioned base is not a small whole number",
                                },
                                rspan,
                            );
                            return Value::Error;
                        }
                        match d.pow(n as i32) {
                            Some(p) => Some(p),
                            None => {
                                self.report(
                                    Problem::BadPower { reason: "the resulting unit is too large" },
                                    span,
                                );
                                return Value::Error;
                            }
                        }
                    }
                    other => *other,
                };
                Num { e: self.pool.binary(Func2::Pow, *a, *b, span), dim, unit: None }
            }
            (
                BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge | BinOp::Eq | BinOp::Ne,
                Num { e: a, dim: da, .. },
                Num { e: b, dim: db, .. },
            ) => {
                if !dims_agree(*da, *db) {
                    return incompatible(self, "compare", &l, &r);
                }
                let (f, x, y) = match op {
                    BinOp::Lt => (Func2::Lt, *a, *b),
                    BinOp::Le => (Func2::Le, *a, *b),
                    BinOp::Gt => (Func2::Lt, *b, *a),
                    BinOp::Ge => (Func2::Le, *b, *a),
                    BinOp::Eq => (Func2::Eq, *a, *b),
                    _ => (Func2::Ne, *a, *b),
                };
                Value::Bool(self.pool.binary(f, x, y, span))
            }
            _ => {
                let what = match op {
                    BinOp::Add => "add",
                    BinOp::Sub => "subtract",
                    BinOp::Mul => "multiply",
                    BinOp::Div => "divide",
                    BinOp::Pow => "raise to a power",
                    _ => "compare",
                };
                incompatible(self, what, &l, &r)
            }
        }
    }

    /// A signal placeholder as a value.
    fn signal(&mut self, signal: Signal, dim: Dim, span: Span) -> Value {
        let e = self.signal_expr(signal, span);
        Value::num(e, dim)
    }

    /// Reports an unknown name with a suggestion from what is in scope.
    pub(super) fn unknown_name(&mut self, name: &str, span: Span) {
        let candidates = self.scope_names_for_suggestion();
        let suggestion = suggest(name, candidates.iter().map(String::as_str));
        self.report(Problem::UnknownName { name: name.to_string(), suggestion }, span);
    }

    /// A value that must be a whole-number constant (an array length, an index, a loop bound).
    pub(super) fn const_integer(&mut self, v: &Value, span: Span, what: &'static str) -> Option<i64> {
        let value = self.const_number(v, span, what, Some(Dim::NONE))?;
        if value.fract() != 0.0 || value.abs() > 1e9 {
            self.report(Problem::NotInteger { what, value }, span);
            return None;
        }
        Some(value as i64)
    }

    /// A value that must be a number known when compiling, in SI, of the given dimension.
    /// Parameters it depends on are marked structural.
    pub(super) fn const_number(
        &mut self,
        v: &Value,
        span: Span,
        what: &'static str,
        dim: Option<Dim>,
    ) -> Option<f64> {
        let (e, d) = match v {
            Value::Num { e, dim, .. } => (*e, *dim),
            Value::Error => return None,
            Value::Symbol(s) => {
                self.unknown_name(s, span);
                return None;
            }
            other => {
                self.type_mismatch(what, "a number", other, span);
                return None;
            }
        };
        if let (Some(want), Some(have)) = (dim, d)
            && want != have
        {
            self.report(
                Problem::DimensionMismatch {
                    context: what.into(),
                    expected: want.describe(),
                    found: found_text(v),
                },
                span,
            );
            return None;
        }
        match self.eval_now(e) {
            Some(value) if value.is_finite() => {
                self.mark_structural(e);
                Some(value)
            }
            Some(_) => {
                self.report(Problem::NonFinite { what: what.into() }, span);
                None
            }
            None => {
                self.report(Problem::NotConstant { what }, span);
                None
            }
        }
    }
}

/// Whether two possibly-unknown dimensions may be the same.
pub(super) fn dims_agree(a: Option<Dim>, b: Option<Dim>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => a == b,
        _ => true,
    }
}

fn combine(a: Option<Dim>, b: Option<Dim>, f: fn(Dim, Dim) -> Option<Dim>) -> Option<Dim> {
    match (a, b) {
        (Some(a), Some(b)) => f(a, b),
        _ => None,
    }
}

/// A dimension for messages.
pub(super) fn describe(d: Option<Dim>) -> String {
    d.map_or_else(|| "a value of unknown unit".to_string(), Dim::describe)
}

/// How a value is described as "found" in a message: in the unit the author wrote if any.
pub(super) fn found_text(v: &Value) -> String {
    match v {
        Value::Num { dim: Some(d), unit: Some(u), .. } => match d.quantity_name() {
            Some(name) if !d.is_none() => format!("{name} ({u})"),
            _ => format!("a quantity in {u}"),
        },
        Value::Num { dim, .. } => describe(*dim),
        Value::Vector { dim, .. } => format!("a vector of {}", describe(*dim)),
        other => other.kind_name().to_string(),
    }
}

fn value_description(v: &Value) -> String {
    match v {
        Value::Num { .. } | Value::Vector { .. } => found_text(v),
        other => other.kind_name().to_string(),
    }
}

/// What of a modal structure a name refers to.
#[derive(Clone, Copy)]
enum StructureMember {
    /// A contact point (`MOUNT.structure.u.POINT`).
    Point,
    /// A hot spot (`MOUNT.structure.stress.HOTSPOT`).
    HotSpot,
}
