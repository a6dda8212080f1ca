//! Model instantiation: binding a model's parameters and elaborating its body into the
//! particles, springs, dampers, contacts and outputs of one cargo.
//!
//! Arguments become runtime parameters named `CARGO.PARAM`, so a sweep can change them
//! without recompiling; loops are unrolled and particle arrays expanded here. Elements are
//! elaborated in order: a name must be declared before it is used.

use super::Checker;
use super::contact_names::ContactName;
use super::eval::{Scope, describe, dims_agree, found_text};
use super::registry::{self, Property, PropertyKind};
use super::scenario::{
    Cargo, Constraint, Contact, ContactLaw, Friction, Link, Output, Particle, Rule, Space, Start, Surface,
};
use super::value::{CallArg, Ref, Value};
use crate::diag::{Diagnostic, Problem, Span, suggest};
use crate::expr::{ExprId, Node};
use crate::syntax::ast::{self, ElementKind};
use crate::units::Dim;

/// The most loop iterations one model may unroll, in total.
pub const MAX_ITERATIONS: usize = 1_000_000;

/// A contact's default rest speed, m/s: an impact whose rebound would separate the bodies
/// slower than this is plastic (docs/physics.md §3).
pub const DEFAULT_REST_SPEED: f64 = 1e-3;

/// The properties found in a block, taken one by one by the code that knows their meaning.
pub(super) struct Props {
    entries: Vec<(String, Value, Span, Span)>,
    /// Known property names that an unknown property was reported as a likely typo of.
    misspelt: Vec<String>,
    /// The block's span (for missing properties).
    pub span: Span,
}

impl Props {
    /// No properties (for calls whose arguments are filled in one by one).
    pub fn empty(span: Span) -> Props {
        Props { entries: Vec::new(), misspelt: Vec::new(), span }
    }

    /// Whether an unknown property of the block was reported as a typo of `name`: then a
    /// missing `name` is that same mistake, already reported.
    pub fn is_misspelt(&self, name: &str) -> bool {
        self.misspelt.iter().any(|m| m == name)
    }

    /// Adds a property.
    pub fn insert(&mut self, name: &str, value: Value, span: Span) {
        self.entries.push((name.to_string(), value, span, span));
    }

    /// Whether the block writes `name` (and it is not taken yet).
    pub fn has(&self, name: &str) -> bool {
        self.entries.iter().any(|(n, ..)| n == name)
    }

    /// Takes a property: its value, the span of its value and the span of its name.
    pub fn take(&mut self, name: &str) -> Option<(Value, Span)> {
        let i = self.entries.iter().position(|(n, ..)| n == name)?;
        let (_, v, value_span, _) = self.entries.remove(i);
        Some((v, value_span))
    }
}

/// How a model parameter is bound.
struct ParamBinding {
    name: String,
    value: Value,
    span: Span,
}

impl Checker<'_> {
    /// Evaluates a block's properties, reporting unknown and duplicate names.
    pub(super) fn props(
        &mut self,
        scope: &Scope,
        block: &ast::Block,
        element: &'static str,
        known: &[&str],
    ) -> Props {
        let mut entries: Vec<(String, Value, Span, Span)> = Vec::new();
        let mut misspelt = Vec::new();
        for p in &block.properties {
            let name = p.name.name.as_str();
            if !known.contains(&name) {
                let suggestion = suggest(name, known.iter().copied());
                misspelt.extend(suggestion.clone());
                self.report(
                    Problem::UnknownProperty { element, name: name.to_string(), suggestion },
                    p.name.span,
                );
                continue;
            }
            if let Some((_, _, _, first)) = entries.iter().find(|(n, ..)| n == name) {
                let d = Diagnostic::new(
                    Problem::Duplicate { kind: "property", name: name.to_string() },
                    p.name.span,
                )
                .with_related(*first, "first set here");
                self.diags.push(d);
                continue;
            }
            let value = self.eval(scope, &p.value);
            entries.push((name.to_string(), value, p.value.span, p.name.span));
        }
        Props { entries, misspelt, span: block.span }
    }

    /// Reports a required property that is missing, unless it is only misspelt (reported).
    pub(super) fn missing_property(&mut self, props: &Props, element: &'static str, name: &'static str) {
        if !props.is_misspelt(name) {
            self.report(Problem::MissingProperty { element, name }, props.span);
        }
    }

    /// A numeric property of a given dimension that must be known before the run (it may
    /// depend on parameters, not on the state). `default` is in SI.
    pub(super) fn num_prop(
        &mut self,
        props: &mut Props,
        name: &'static str,
        element: &'static str,
        dim: Dim,
        default: Option<f64>,
    ) -> Option<ExprId> {
        let Some((value, span)) = props.take(name) else {
            return match default {
                Some(v) => Some(self.pool.constant(v, props.span)),
                None => {
                    self.missing_property(props, element, name);
                    None
                }
            };
        };
        let context = format!("the {name} of a {element}");
        self.expect_param_expr(value, span, &context, dim)
    }

    /// Every numeric property of an element of `kind`, in the registry's order, each with
    /// its dimension and default from the registry (`None`: in error or missing, reported).
    pub(super) fn numbers(
        &mut self,
        props: &mut Props,
        kind: &registry::ElementKind,
    ) -> Vec<(&'static Property, Option<ExprId>)> {
        let mut values: Vec<(&'static Property, Option<ExprId>)> = Vec::new();
        for p in kind.properties {
            match p.kind {
                PropertyKind::Number { dim, default, .. } => {
                    values.push((p, self.num_prop(props, p.name, kind.keyword, dim, default)));
                }
                PropertyKind::Lateral { of } => {
                    let (Some(&(_, value)), Some(PropertyKind::Number { dim, .. })) =
                        (values.iter().find(|(q, _)| q.name == of), kind.property(of).map(|q| q.kind))
                    else {
                        continue;
                    };
                    let lateral = match props.take(p.name) {
                        None => value,
                        Some((v, span)) => {
                            let context = format!("the lateral {of} of a {}", kind.keyword);
                            self.expect_param_expr(v, span, &context, dim)
                        }
                    };
                    values.push((p, lateral));
                }
                PropertyKind::Friction | PropertyKind::Choice { .. } => {}
            }
        }
        values
    }

    /// Constrains each numeric property to its registry range: `the WORDS of ELEMENT`.
    pub(super) fn constrain_numbers(
        &mut self,
        values: &[(&'static Property, Option<ExprId>)],
        element: &str,
        span: Span,
    ) {
        for &(p, value) in values {
            match (p.kind, value) {
                (PropertyKind::Number { rule, words, .. }, Some(e)) => {
                    self.constrain(e, rule, &format!("the {words} of {element}"), span);
                }
                (PropertyKind::Lateral { of }, Some(e)) => {
                    // Constrained only when given: by default it is `of`'s value, constrained.
                    let axial = values.iter().find(|(q, _)| q.name == of);
                    if let Some(&(q, axial)) = axial
                        && axial != Some(e)
                        && let PropertyKind::Number { rule, words, .. } = q.kind
                    {
                        self.constrain(e, rule, &format!("the lateral {words} of {element}"), span);
                    }
                }
                _ => {}
            }
        }
    }

    /// A number of the given dimension that may depend on parameters only.
    pub(super) fn expect_param_expr(
        &mut self,
        value: Value,
        span: Span,
        context: &str,
        dim: Dim,
    ) -> Option<ExprId> {
        let e = self.expect_num(value, span, context, Some(dim))?.0;
        if !self.pool.depends_only_on(e, |n| matches!(n, Node::Param(_))) {
            self.report(Problem::DependsOnState { what: context.to_string() }, span);
            return None;
        }
        Some(e)
    }

    /// A number of the given dimension (any dimension for `None`); returns it and its dimension.
    pub(super) fn expect_num(
        &mut self,
        value: Value,
        span: Span,
        context: &str,
        dim: Option<Dim>,
    ) -> Option<(ExprId, Option<Dim>)> {
        match value {
            Value::Num { e, dim: d, .. } if dims_agree(dim, d) => Some((e, d.or(dim))),
            v @ Value::Num { .. } => {
                let expected = describe(dim);
                self.report(
                    Problem::DimensionMismatch {
                        context: context.to_string(),
                        expected,
                        found: found_text(&v),
                    },
                    span,
                );
                None
            }
            Value::Error => None,
            Value::Symbol(s) => {
                self.unknown_name(&s, span);
                None
            }
            Value::Call { name, .. } => {
                let candidates = ["sqrt", "exp", "ln", "sin", "cos", "tan", "abs", "min", "max"];
                let suggestion = suggest(&name, candidates);
                self.report(Problem::UnknownFunction { name, suggestion }, span);
                None
            }
            other => {
                self.type_mismatch(context.to_string(), "a number", &other, span);
                None
            }
        }
    }

    /// A symbolic choice: one of `choices`, written as a bare word (or a call without arguments).
    pub(super) fn expect_choice(
        &mut self,
        value: &Value,
        span: Span,
        property: &str,
        choices: &[&'static str],
    ) -> Option<&'static str> {
        let word = match value {
            Value::Symbol(s) => s.as_str(),
            Value::Call { name, args } if args.is_empty() => name.as_str(),
            Value::Error => return None,
            _ => {
                self.type_mismatch(format!("the {property}"), "one of its named choices", value, span);
                return None;
            }
        };
        match choices.iter().find(|c| **c == word) {
            Some(c) => Some(c),
            None => {
                self.report(
                    Problem::UnknownChoice {
                        property: property.to_string(),
                        found: word.to_string(),
                        choices: choices.to_vec(),
                    },
                    span,
                );
                None
            }
        }
    }

    /// Matches call arguments to declared parameters. Returns, per parameter, the argument
    /// given for it (if any). Reports unknown, duplicate, surplus and misplaced arguments.
    pub(super) fn match_args(
        &mut self,
        callee: &str,
        params: &[&str],
        args: Vec<CallArg>,
        call_span: Span,
    ) -> Vec<Option<CallArg>> {
        let mut slots: Vec<Option<CallArg>> = vec![None; params.len()];
        let mut seen_named = false;
        let mut position = 0;
        for arg in args {
            match &arg.name {
                None => {
                    if seen_named {
                        self.report(Problem::PositionalAfterNamed, arg.span);
                        continue;
                    }
                    if position >= params.len() {
                        let expected = format!(
                            "at most {} argument{}",
                            params.len(),
                            if params.len() == 1 { "" } else { "s" }
                        );
                        self.report(
                            Problem::ArgumentCount { callee: callee.into(), expected, found: position + 1 },
                            arg.span,
                        );
                        position += 1;
                        continue;
                    }
                    slots[position] = Some(arg);
                    position += 1;
                }
                Some(name) => {
                    seen_named = true;
                    match params.iter().position(|p| p == name) {
                        Some(i) if slots[i].is_some() => {
                            self.report(
                                Problem::DuplicateArgument { callee: callee.into(), name: name.clone() },
                                arg.name_span,
                            );
                        }
                        Some(i) => slots[i] = Some(arg),
                        None => {
                            let suggestion = suggest(name, params.iter().copied());
                            self.report(
                                Problem::UnknownArgument {
                                    callee: callee.into(),
                                    name: name.clone(),
                                    suggestion,
                                },
                                arg.name_span,
                            );
                        }
                    }
                }
            }
        }
        let _ = call_span;
        slots
    }

    /// Instantiates `model` as the cargo at `cargo_index` (already pushed, empty).
    pub(super) fn instantiate_model(
        &mut self,
        cargo_index: usize,
        model: &ast::Model,
        args: Vec<CallArg>,
        call_span: Span,
        for_check_only: bool,
    ) {
        let cargo_name = self.cargos[cargo_index].name.clone();
        let names: Vec<&str> = model.params.iter().map(|p| p.name.name.as_str()).collect();
        let slots = self.match_args(&model.name.name, &names, args, call_span);
        let mut scope = Scope::new();
        let mut bindings = Vec::new();
        for (decl, arg) in model.params.iter().zip(slots) {
            let full = format!("{cargo_name}.{}", decl.name.name);
            let (mut value, span) = match (arg, &decl.default) {
                (Some(arg), Some(default)) => {
                    let value = self.argument_like_default(
                        &model.name.name,
                        decl,
                        &scope,
                        arg.value,
                        arg.span,
                        default,
                    );
                    (value, arg.span)
                }
                (Some(arg), None) => (arg.value, arg.span),
                (None, Some(default)) => (self.eval(&scope, default), default.span),
                (None, None) if for_check_only => (
                    Value::Num { e: self.unknown_param(&full, decl.name.span), dim: None, unit: None },
                    decl.name.span,
                ),
                (None, None) => {
                    self.report(
                        Problem::MissingArgument {
                            callee: model.name.name.clone(),
                            name: decl.name.name.clone(),
                        },
                        call_span,
                    );
                    (Value::Error, decl.name.span)
                }
            };
            if let Some(o) = self.take_override(&full) {
                value = self.checked_override(&o, value, span);
            }
            let value = self.bind_param_value(full, value, span);
            bindings.push(ParamBinding { name: decl.name.name.clone(), value, span: decl.name.span });
        }
        for b in bindings {
            if !scope.bind(&b.name, b.value) {
                self.report(Problem::Duplicate { kind: "parameter", name: b.name }, b.span);
            }
        }
        let mut iterations = 0;
        // The names offered as suggestions: the model's parameters, then each name as an
        // element binds it (recomputing them from the scope for every element made a model
        // of many named particles take quadratic time).
        self.current_scope_names = scope.names().into_iter().map(String::from).collect();
        self.elaborate(cargo_index, &model.body, &mut scope, false, &mut iterations);
    }

    /// An argument given to a model parameter that has a default must have the default's
    /// dimension: a wrong unit (`sand_bag(k = 75 kN)`) is reported at the user's call, with
    /// the default as a secondary label, and not deep inside the library model where the
    /// parameter is used.
    fn argument_like_default(
        &mut self,
        model: &str,
        decl: &ast::ParamDecl,
        scope: &Scope,
        value: Value,
        span: Span,
        default: &ast::Expr,
    ) -> Value {
        // The default is evaluated for its dimension only: whatever it reports is not the
        // user's problem here.
        let before = self.diags.len();
        let default_value = self.eval(scope, default);
        self.diags.truncate(before);
        match (&default_value, &value) {
            (Value::Num { dim: Some(want), .. }, Value::Num { dim: Some(have), .. }) if want != have => {
                let diagnostic = Diagnostic::new(
                    Problem::DimensionMismatch {
                        context: format!("the argument `{}` of `{model}`", decl.name.name),
                        expected: format!("{}, like its default", describe(Some(*want))),
                        found: found_text(&value),
                    },
                    span,
                )
                .with_related(default.span, "the default");
                self.diags.push(diagnostic);
                Value::Error
            }
            _ => value,
        }
    }

    /// A parameter with no value (checking a library model on its own): unknown dimension.
    pub(super) fn unknown_param(&mut self, name: &str, span: Span) -> ExprId {
        let init = self.pool.constant(f64::NAN, span);
        self.add_param(name.to_string(), Dim::NONE, init, span)
    }

    /// Turns an argument value into a runtime parameter when it is a number.
    pub(super) fn bind_param_value(&mut self, full_name: String, value: Value, span: Span) -> Value {
        match value {
            Value::Num { e, dim: Some(dim), unit } => {
                if !self.pool.depends_only_on(e, |n| matches!(n, Node::Param(_))) {
                    self.report(
                        Problem::DependsOnState { what: format!("the parameter `{full_name}`") },
                        span,
                    );
                    return Value::Error;
                }
                // An overflow such as `1e300 * 1e300` (NaN stands for a value not known yet).
                // Named without its cargo, as written: a default is checked once per cargo.
                if self.eval_now(e).is_some_and(f64::is_infinite) {
                    let written = full_name.rsplit('.').next().unwrap_or(&full_name);
                    self.report(Problem::NonFinite { what: format!("the parameter `{written}`") }, span);
                    return Value::Error;
                }
                let p = self.add_param(full_name, dim, e, span);
                Value::Num { e: p, dim: Some(dim), unit }
            }
            other => other,
        }
    }

    /// Evaluates an override and checks it has the same kind and dimension as the value it replaces.
    pub(super) fn checked_override(&mut self, o: &super::Override, original: Value, span: Span) -> Value {
        let new = self.override_value(o);
        match (&original, &new) {
            (Value::Num { dim: d0, .. }, Value::Num { dim: d1, .. }) if !dims_agree(*d0, *d1) => {
                let problem = Problem::BadSetValue {
                    name: o.name.clone(),
                    message: format!(
                        "it must be {}, like its default, but it is {}",
                        describe(*d0),
                        found_text(&new)
                    ),
                };
                self.report(problem, span);
                Value::Error
            }
            // A bare word for a number (`nan`, `inf`, a typo): it would be looked up where the
            // parameter is used, deep in a library model, as an unknown name.
            (Value::Num { .. }, Value::Symbol(word)) => {
                let problem = Problem::BadSetValue {
                    name: o.name.clone(),
                    message: format!(
                        "`{word}` is not a number: give a finite value with its unit, as its default has ({})",
                        found_text(&original)
                    ),
                };
                self.report(problem, span);
                Value::Error
            }
            _ => new,
        }
    }

    /// Elaborates elements into the cargo, in order.
    fn elaborate(
        &mut self,
        c: usize,
        body: &[ast::Element],
        scope: &mut Scope,
        in_loop: bool,
        iterations: &mut usize,
    ) {
        for element in body {
            match &element.kind {
                ElementKind::Particle { name, len, body } => {
                    if in_loop {
                        self.report(
                            Problem::NotAllowedHere {
                                what: "a particle".into(),
                                place: "a `for` loop (use a particle array)",
                            },
                            element.span,
                        );
                        continue;
                    }
                    self.particle(c, scope, name, len.as_ref(), body);
                }
                ElementKind::Spring { a, b, body } | ElementKind::Damper { a, b, body } => {
                    let is_spring = matches!(element.kind, ElementKind::Spring { .. });
                    let kind = if is_spring { &registry::SPRING } else { &registry::DAMPER };
                    let pa = self.endpoint(c, scope, a);
                    let pb = self.endpoint(c, scope, b);
                    let mut props = self.props(scope, body, kind.keyword, &kind.property_names());
                    let values = self.numbers(&mut props, kind);
                    let (Some(pa), Some(pb), Some(coefficient), Some(lateral)) =
                        (pa, pb, values[0].1, values[1].1)
                    else {
                        continue;
                    };
                    if pa == pb {
                        let particle = self.particle_name(c, pa);
                        self.report(
                            Problem::SelfConnection { element: kind.keyword, particle },
                            a.span.to(b.span),
                        );
                        continue;
                    }
                    let words = format!(
                        "the {} `{} -- {}` of {}",
                        kind.keyword,
                        self.particle_name(c, pa),
                        self.particle_name(c, pb),
                        self.owner(c)
                    );
                    self.constrain_numbers(&values, &words, body.span);
                    let link = Link { a: pa, b: pb, coefficient, lateral, span: element.span };
                    if is_spring {
                        self.cargos[c].springs.push(link);
                    } else {
                        self.cargos[c].dampers.push(link);
                    }
                }
                ElementKind::Contact { name, index, particle, surface, body } => {
                    let declared = self.contact_name(c, scope, name, index.as_ref(), in_loop);
                    self.contact(c, scope, name, declared, particle, surface, body, element.span);
                }
                ElementKind::Output { name, value } => {
                    if in_loop {
                        self.report(
                            Problem::NotAllowedHere { what: "an output".into(), place: "a `for` loop" },
                            element.span,
                        );
                        continue;
                    }
                    let v = self.eval(scope, value);
                    let Some((e, dim)) = self.expect_num(v, value.span, "an output", None) else { continue };
                    let dim = dim.unwrap_or(Dim::NONE);
                    if self.cargos[c].outputs.iter().any(|o| o.name == name.name) {
                        self.report(
                            Problem::Duplicate { kind: "output", name: name.name.clone() },
                            name.span,
                        );
                        continue;
                    }
                    self.cargos[c].outputs.push(Output {
                        name: name.name.clone(),
                        value: e,
                        dim,
                        unit: dim.si_unit(),
                        span: element.span,
                    });
                }
                ElementKind::Let { name, value } => {
                    let v = self.eval(scope, value);
                    if scope.bind(&name.name, v) {
                        self.current_scope_names.push(name.name.clone());
                    } else {
                        self.report(Problem::Duplicate { kind: "name", name: name.name.clone() }, name.span);
                    }
                }
                ElementKind::For { var, lo, hi, body } => {
                    let lo_v = self.eval(scope, lo);
                    let hi_v = self.eval(scope, hi);
                    let (Some(lo_i), Some(hi_i)) = (
                        self.const_integer(&lo_v, lo.span, "a loop bound"),
                        self.const_integer(&hi_v, hi.span, "a loop bound"),
                    ) else {
                        continue;
                    };
                    let count = usize::try_from(hi_i - lo_i).unwrap_or(0);
                    if *iterations + count > MAX_ITERATIONS {
                        self.report(
                            Problem::TooManyIterations { count: *iterations + count, limit: MAX_ITERATIONS },
                            lo.span.to(hi.span),
                        );
                        continue;
                    }
                    *iterations += count;
                    let errors_before = self.diags.error_count();
                    let names_before = self.current_scope_names.len();
                    for i in lo_i..hi_i {
                        scope.push();
                        let value = Value::num(self.pool.constant(i as f64, var.span), Dim::NONE);
                        scope.bind(&var.name, value);
                        self.current_scope_names.push(var.name.clone());
                        self.elaborate(c, body, scope, true, iterations);
                        scope.pop();
                        self.current_scope_names.truncate(names_before);
                        // One mistake in a loop body is one mistake, not one per iteration.
                        if self.diags.error_count() > errors_before {
                            break;
                        }
                    }
                }
            }
        }
    }

    fn particle(
        &mut self,
        c: usize,
        scope: &mut Scope,
        name: &ast::Ident,
        len: Option<&ast::Expr>,
        body: &ast::Block,
    ) {
        let count = match len {
            None => None,
            Some(len_expr) => {
                let v = self.eval(scope, len_expr);
                let Some(n) = self.const_integer(&v, len_expr.span, "the length of a particle array") else {
                    return;
                };
                if n < 1 {
                    self.report(
                        Problem::NotPositive {
                            what: "the length of a particle array".into(),
                            value: n.to_string(),
                        },
                        len_expr.span,
                    );
                    return;
                }
                Some(n as usize)
            }
        };
        let total = self.cargos[c].particles.len() + count.unwrap_or(1);
        if total > super::MAX_PARTICLES {
            self.report(Problem::TooManyParticles { count: total, limit: super::MAX_PARTICLES }, name.span);
            return;
        }
        let kind = &registry::PARTICLE;
        let mut props = self.props(scope, body, kind.keyword, &kind.property_names());
        let values = self.numbers(&mut props, kind);
        let Some(mass) = values[0].1 else {
            // Still declare it, so later elements do not report it as unknown.
            self.declare_particles(c, scope, name, count, None, body.span);
            return;
        };
        let element = format!("particle `{}` of {}", name.name, self.owner(c));
        self.constrain_numbers(&values, &element, body.span);
        self.declare_particles(c, scope, name, count, Some(mass), body.span);
    }

    fn declare_particles(
        &mut self,
        c: usize,
        scope: &mut Scope,
        name: &ast::Ident,
        count: Option<usize>,
        mass: Option<ExprId>,
        span: Span,
    ) {
        let mass = mass.unwrap_or_else(|| self.pool.constant(f64::NAN, span));
        let start = self.cargos[c].particles.len();
        let value = match count {
            None => Value::Ref(Ref::Particle { cargo: c, index: start }),
            Some(n) => Value::Ref(Ref::ParticleArray { cargo: c, start, len: n }),
        };
        // A second particle of the same name is reported and left out: the name keeps
        // meaning the first, and the second is not a particle nothing can reach.
        if !scope.bind(&name.name, value) {
            self.report(Problem::Duplicate { kind: "name", name: name.name.clone() }, name.span);
            return;
        }
        self.current_scope_names.push(name.name.clone());
        match count {
            None => {
                self.cargos[c].particles.push(Particle { name: name.name.clone(), mass, span: name.span })
            }
            Some(n) => {
                for i in 0..n {
                    self.cargos[c].particles.push(Particle {
                        name: format!("{}[{i}]", name.name),
                        mass,
                        span: name.span,
                    });
                }
            }
        }
    }

    /// Resolves a particle reference of cargo `c`.
    fn endpoint(&mut self, c: usize, scope: &Scope, ep: &ast::Endpoint) -> Option<usize> {
        let value = match scope.get(&ep.name.name) {
            Some(v) => v.clone(),
            None => {
                let particles: Vec<String> = self.cargos[c]
                    .particles
                    .iter()
                    .map(|p| p.name.split('[').next().unwrap_or("").to_string())
                    .collect();
                let suggestion = suggest(&ep.name.name, particles.iter().map(String::as_str));
                self.report(
                    Problem::UnknownParticle { name: ep.name.name.clone(), suggestion },
                    ep.name.span,
                );
                return None;
            }
        };
        let r = match (value, &ep.index) {
            (Value::Ref(r @ Ref::Particle { .. }), None) => r,
            (Value::Ref(Ref::ParticleArray { cargo, start, len }), Some(index)) => {
                let iv = self.eval(scope, index);
                let i = self.const_integer(&iv, index.span, "an index")?;
                if i < 0 || i as usize >= len {
                    self.report(
                        Problem::IndexOutOfRange { name: ep.name.name.clone(), index: i, len },
                        index.span,
                    );
                    return None;
                }
                Ref::Particle { cargo, index: start + i as usize }
            }
            (Value::Ref(Ref::ParticleArray { .. }), None) => {
                self.report(
                    Problem::WrongKind {
                        name: ep.name.name.clone(),
                        expected: "a particle (index it: `p[i]`)",
                        found: "a particle array",
                    },
                    ep.span,
                );
                return None;
            }
            (Value::Error, _) => return None,
            // A parameter without a value, in a model checked on its own: it may well be
            // given a particle (of another cargo) when the model is used.
            (Value::Num { dim: None, .. }, _) => return None,
            (other, _) => {
                self.report(
                    Problem::WrongKind {
                        name: ep.name.name.clone(),
                        expected: "a particle",
                        found: other.kind_name(),
                    },
                    ep.span,
                );
                return None;
            }
        };
        let Ref::Particle { cargo, index } = r else { return None };
        if cargo != c {
            let owner = self.cargos[cargo].name.clone();
            self.report(
                Problem::ForeignParticle { particle: self.particle_name(cargo, index), cargo: owner },
                ep.span,
            );
            return None;
        }
        Some(index)
    }

    #[allow(clippy::too_many_arguments)]
    fn contact(
        &mut self,
        c: usize,
        scope: &mut Scope,
        name: &ast::Ident,
        declared: Option<ContactName>,
        particle: &ast::Endpoint,
        surface: &ast::Ident,
        body: &ast::Block,
        span: Span,
    ) {
        let surface_kind = match surface.name.as_str() {
            "walls" => Surface::Walls,
            "lid" => Surface::Lid,
            _ => Surface::Floor,
        };
        if surface_kind != Surface::Floor && !self.may_be_3d(c) {
            let what = format!("a contact on `{}`", surface.name);
            self.report(Problem::NeedsThreeD { what, cargo: self.cargos[c].name.clone() }, surface.span);
        }
        let p = self.endpoint(c, scope, particle);
        let kind = &registry::CONTACT;
        let mut props = self.props(scope, body, kind.keyword, &kind.property_names());
        let values = self.numbers(&mut props, kind);
        let value = |name: &str| values.iter().find(|(p, _)| p.name == name).and_then(|&(_, v)| v);
        let (stiffness, damping, shelf_mass) = (value("stiffness"), value("damping"), value("shelf_mass"));
        let (restitution, rest_speed) = (value("restitution"), value("rest_speed"));
        let law = match props.take("law") {
            None => Some(ContactLaw::CompressionOnly),
            Some((v, s)) => {
                let choices = match kind.property("law").map(|p| p.kind) {
                    Some(PropertyKind::Choice { choices, .. }) => choices,
                    _ => &[],
                };
                self.expect_choice(&v, s, "contact law", choices).map(|w| match w {
                    "clipped" => ContactLaw::Clipped,
                    "linear" => ContactLaw::Linear,
                    _ => ContactLaw::CompressionOnly,
                })
            }
        };
        let full_name = declared.as_ref().map_or(&name.name, |d| &d.full);
        let element = format!("contact `{full_name}` of {}", self.owner(c));
        self.constrain_numbers(&values, &element, body.span);
        let friction = match props.take("friction") {
            None => None,
            Some((v, s)) => {
                if !self.may_be_3d(c) {
                    let what = "friction".to_string();
                    self.report(Problem::NeedsThreeD { what, cargo: self.cargos[c].name.clone() }, s);
                }
                self.friction(v, s, &element)
            }
        };
        // A name in error has been reported.
        let Some(declared) = declared else { return };
        let Some(particle) = p else {
            // Bound all the same, so its uses do not report it as unknown again.
            if declared.is_plain() {
                scope.bind(&name.name, Value::Error);
            } else {
                scope.bind_outermost(&name.name, Value::Error);
            }
            return;
        };
        // A property in error has been reported (so the scenario will not be used): a
        // placeholder stands in for it, and the contact still exists for the names that
        // refer to it and for the check that every particle is supported.
        let placeholder = self.pool.constant(f64::NAN, body.span);
        let index = self.cargos[c].contacts.len();
        self.cargos[c].contacts.push(Contact {
            name: declared.full.clone(),
            particle,
            surface: surface_kind,
            friction,
            stiffness: stiffness.unwrap_or(placeholder),
            damping: damping.unwrap_or(placeholder),
            law: law.unwrap_or(ContactLaw::CompressionOnly),
            shelf_mass: shelf_mass.unwrap_or(placeholder),
            restitution: restitution.unwrap_or(placeholder),
            rest_speed: rest_speed.unwrap_or(placeholder),
            point: None,
            span,
        });
        self.bind_contact(c, scope, name, declared, index);
    }

    /// Whether cargo `c` may move in three dimensions: it does, or it is a model checked on
    /// its own (whose cargo is not known).
    pub(super) fn may_be_3d(&self, c: usize) -> bool {
        let cargo = &self.cargos[c];
        cargo.mount == usize::MAX || cargo.space.is_3d()
    }

    /// `coulomb(mu = μ, presliding = z_max, breakaway = z_ba, damping = τ)`: a contact's
    /// bristle friction (docs/physics.md §8), its values constrained (`0 ≤ z_ba < z_max`).
    fn friction(&mut self, v: Value, span: Span, element: &str) -> Option<Friction> {
        let args = match v {
            Value::Call { name, args } if name == "coulomb" => args,
            Value::Error => return None,
            other => {
                self.type_mismatch("a friction law", "`coulomb(mu = ...)`", &other, span);
                return None;
            }
        };
        let mut props = self.call_props("coulomb", &["mu", "presliding", "breakaway", "damping"], args, span);
        let mu = self.num_prop(&mut props, "mu", "friction law", Dim::NONE, None);
        let presliding = self.num_prop(&mut props, "presliding", "friction law", Dim::LENGTH, Some(1e-3));
        let breakaway = match props.take("breakaway") {
            Some((b, bs)) => self.expect_param_expr(b, bs, "the breakaway of a friction law", Dim::LENGTH),
            None => presliding.map(|z| {
                let share = self.pool.constant(0.9, span);
                self.pool.mul(share, z, span)
            }),
        };
        let damping = self.num_prop(&mut props, "damping", "friction law", Dim::TIME, Some(0.0));
        let checks = [
            (mu, Rule::NonNegative, "the friction coefficient"),
            (presliding, Rule::Positive, "the presliding displacement"),
            (breakaway, Rule::NonNegative, "the breakaway displacement"),
            (damping, Rule::NonNegative, "the bristle damping time"),
        ];
        for (value, rule, words) in checks {
            if let Some(e) = value {
                self.constrain(e, rule, &format!("{words} of {element}"), span);
            }
        }
        let (mu, presliding, breakaway, damping) = (mu?, presliding?, breakaway?, damping?);
        let margin = self.pool.sub(presliding, breakaway, span);
        let what = format!("the presliding less the breakaway displacement of {element}");
        self.constrain(margin, Rule::Positive, &what, span);
        Some(Friction { mu, presliding, breakaway, damping })
    }

    /// Whose element a message names: the cargo (`` `bag` ``), or the model when it is
    /// checked on its own (`` model `sand_bag` ``).
    pub(super) fn owner(&self, c: usize) -> String {
        let cargo = &self.cargos[c];
        if cargo.mount == usize::MAX {
            format!("model `{}`", cargo.model)
        } else {
            format!("`{}`", cargo.name)
        }
    }

    /// Records a physical constraint on a parameter expression, and reports it now if the
    /// compiled values break it. The same constraint is checked again by every study for
    /// each parameter vector (see [`Constraint`]).
    pub(super) fn constrain(&mut self, e: ExprId, rule: Rule, what: &str, span: Span) {
        let constraint = Constraint { value: e, rule, what: what.to_string(), span };
        // A value in error is a NaN placeholder, reported already.
        if let Some(v) = self.eval_now(e)
            && !v.is_nan()
            && let Some(problem) = constraint.violation(v)
        {
            let mut diagnostic = crate::diag::Diagnostic::new(problem, span);
            for (at, label) in self.overrides_behind(e) {
                diagnostic = diagnostic.with_related(at, label);
            }
            self.diags.push(diagnostic);
        }
        self.constraints.push(constraint);
    }

    /// The `--set` overrides among the parameters `e` depends on, as (the parameter's
    /// declaration, a label naming the override): a bad value in a library model is then
    /// traced to the command line that caused it.
    fn overrides_behind(&self, e: ExprId) -> Vec<(Span, String)> {
        let mut params = Vec::new();
        self.pool.depends_only_on(e, |node| {
            if let Node::Param(i) = node {
                params.push(i as usize);
            }
            true
        });
        params.sort_unstable();
        params.dedup();
        params
            .into_iter()
            .filter_map(|i| {
                let def = self.params.get(i)?;
                let (o, _) = self.overrides.iter().find(|(o, _)| o.name == def.name)?;
                Some((def.span, format!("`{}` is set by `--set {}={}`", def.name, o.name, o.value)))
            })
            .collect()
    }

    /// An empty cargo to instantiate a model into.
    pub(super) fn new_cargo(&mut self, name: &str, model: &str, mount: usize, span: Span) -> usize {
        self.cargos.push(Cargo {
            name: name.to_string(),
            model: model.to_string(),
            mount,
            particles: Vec::new(),
            springs: Vec::new(),
            dampers: Vec::new(),
            contacts: Vec::new(),
            outputs: Vec::new(),
            start: Start::Settled,
            space: Space::Normal,
            span,
        });
        self.cargos.len() - 1
    }
}
