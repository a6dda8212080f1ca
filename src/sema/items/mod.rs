//! The top-level items of a scenario, checked by kind, one file each: vehicles and their
//! motions (`motion.rs`), mounts and shelves (`mount.rs`), cargos and their start conditions
//! (`cargo.rs`), `simulate` (`simulate.rs`), `fatigue` blocks and methods (`fatigue.rs`),
//! materials (`material.rs`). This file holds the order they are checked in, the parameters
//! and outputs, and the value helpers several kinds share.
//!
//! Items are checked by kind, in the order their references need (parameters, vehicles,
//! mounts, cargos, outputs, simulate, fatigue), so an item may refer to one written later.

mod cargo;
mod fatigue;
mod material;
mod motion;
pub(super) mod mount;
mod simulate;

use std::collections::{HashMap, HashSet};

use super::eval::{Scope, found_text};
use super::model::Props;
use super::scenario::*;
use super::value::{CallArg, Ref, Value};
use super::{Checker, Loaded, Purpose};
use crate::diag::{Diagnostic, Problem, Span, suggest};
use crate::expr::{ExprId, Node};
use crate::syntax::ast::{self, ItemKind};
use crate::units::{Dim, STANDARD_GRAVITY};

impl Checker<'_> {
    /// Checks each model and material of the root file on its own, with its defaults.
    pub(super) fn check_definitions(&mut self, root: &Loaded) {
        let params_before = self.params.len();
        let signals_before = self.signals.len();
        let constraints_before = self.constraints.len();
        let diagnostics_before = self.diags.len();
        for item in &root.ast.items {
            match &item.kind {
                ItemKind::Model(m) => {
                    let c = self.new_cargo(&m.name.name, &m.name.name, usize::MAX, item.span);
                    self.instantiate_model(c, m, Vec::new(), m.name.span, true);
                    self.check_supported(c);
                    self.cargos.truncate(c);
                }
                ItemKind::Material(m) => {
                    let _ = self.instantiate_material(m, Vec::new(), m.name.span, true, &m.name.name);
                }
                _ => {}
            }
        }
        // The problems found here are found again in each cargo that uses the definitions
        // unchanged: the scenario's check drops those repeats.
        self.definition_problems = diagnostics_before..self.diags.len();
        // The stand-alone checks leave nothing behind in the scenario.
        self.params.truncate(params_before);
        self.constraints.truncate(constraints_before);
        for s in self.signals.drain(signals_before..) {
            self.signal_ids.remove(&s);
        }
    }

    pub(super) fn check_scenario(&mut self, root: &Loaded, name: String) -> Option<Scenario> {
        let mut scope = Scope::new();
        let items = &root.ast.items;
        // The names offered as suggestions grow with the scope, one at a time: recomputing
        // them for every item made a file of many items take quadratic time.
        self.current_scope_names.clear();
        // Parameters, in order: each may use the ones before it.
        for item in items {
            if let ItemKind::Param { name, value } = &item.kind {
                let mut v = self.eval(&scope, value);
                if let Some(o) = self.take_override(&name.name) {
                    v = self.checked_override(&o, v, value.span);
                }
                let v = self.bind_param_value(name.name.clone(), v, value.span);
                if scope.bind(&name.name, v) {
                    self.current_scope_names.push(name.name.clone());
                } else {
                    self.report(Problem::Duplicate { kind: "parameter", name: name.name.clone() }, name.span);
                }
            }
        }
        // A motion in error (a bad `table` option) is reported; `until = end` is then not
        // "without a table" as well.
        let mut motion_in_error = false;
        for item in items {
            if let ItemKind::Vehicle { name, body } = &item.kind {
                let motion = self.motion(&scope, body);
                motion_in_error |= motion.is_none();
                let index = self.vehicles.len();
                self.vehicles.push(Vehicle {
                    name: name.name.clone(),
                    motion: motion.unwrap_or(MotionSpec::Stationary { g: STANDARD_GRAVITY }),
                    span: item.span,
                });
                self.bind_top(&mut scope, name, Value::Ref(Ref::Vehicle(index)));
            }
        }
        for item in items {
            if let ItemKind::Mount { name, vehicle, body } = &item.kind {
                let v = match scope.get(&vehicle.name) {
                    Some(Value::Ref(Ref::Vehicle(v))) => Some(*v),
                    Some(other) => {
                        let found = other.kind_name();
                        self.report(
                            Problem::WrongKind { name: vehicle.name.clone(), expected: "a vehicle", found },
                            vehicle.span,
                        );
                        None
                    }
                    None => {
                        let names: Vec<&str> = self.vehicles.iter().map(|v| v.name.as_str()).collect();
                        let suggestion = suggest(&vehicle.name, names);
                        self.report(
                            Problem::UnknownName { name: vehicle.name.clone(), suggestion },
                            vehicle.span,
                        );
                        None
                    }
                };
                let mount = self.mount(&scope, name, v.unwrap_or(usize::MAX), body, item.span);
                let index = self.mounts.len();
                self.mounts.push(mount);
                self.bind_top(&mut scope, name, Value::Ref(Ref::Mount(index)));
            }
        }
        for item in items {
            if let ItemKind::Cargo { name, model, args, mount, body } = &item.kind {
                self.cargo(&mut scope, name, model, args, mount, body, item.span);
            }
        }
        self.unused_forwards();
        let mut outputs: Vec<Output> = Vec::new();
        let mut output_index: HashMap<&str, usize> = HashMap::new();
        for item in items {
            if let ItemKind::Output { name, value } = &item.kind {
                let v = self.eval(&scope, value);
                let Some((e, dim)) = self.expect_num(v, value.span, "an output", None) else { continue };
                if let Some(prev) = output_index.get(name.name.as_str()).map(|&i| &outputs[i]) {
                    let d = Diagnostic::new(
                        Problem::Duplicate { kind: "output", name: name.name.clone() },
                        name.span,
                    )
                    .with_related(prev.span, "first defined here");
                    self.diags.push(d);
                    continue;
                }
                let dim = dim.unwrap_or(Dim::NONE);
                output_index.insert(&name.name, outputs.len());
                outputs.push(Output {
                    name: name.name.clone(),
                    value: e,
                    dim,
                    unit: dim.si_unit(),
                    span: name.span,
                });
            }
        }
        let simulate = self.simulate(&scope, items, root);
        let mut fatigue = Vec::new();
        let mut fatigue_names: HashSet<&str> = HashSet::new();
        for item in items {
            if let ItemKind::Fatigue { name, body } = &item.kind {
                if !fatigue_names.insert(&name.name) {
                    self.report(
                        Problem::Duplicate { kind: "fatigue block", name: name.name.clone() },
                        name.span,
                    );
                    continue;
                }
                if let Some(block) = self.fatigue_block(&scope, name, body, item.span) {
                    fatigue.push(block);
                }
            }
        }
        self.check_scenario_completeness(root, &simulate, motion_in_error);
        let simulate = simulate?;
        self.param_names = self.params.iter().map(|p| p.name.clone()).collect();
        Some(Scenario {
            name,
            pool: std::mem::take(&mut self.pool),
            params: std::mem::take(&mut self.params),
            vehicles: std::mem::take(&mut self.vehicles),
            mounts: std::mem::take(&mut self.mounts),
            cargos: std::mem::take(&mut self.cargos),
            signals: std::mem::take(&mut self.signals),
            outputs,
            simulate,
            fatigue,
            constraints: std::mem::take(&mut self.constraints),
        })
    }

    fn bind_top(&mut self, scope: &mut Scope, name: &ast::Ident, value: Value) {
        if scope.bind(&name.name, value) {
            self.current_scope_names.push(name.name.clone());
        } else {
            self.report(Problem::Duplicate { kind: "name", name: name.name.clone() }, name.span);
        }
    }

    fn check_scenario_completeness(
        &mut self,
        root: &Loaded,
        simulate: &Option<Simulate>,
        motion_in_error: bool,
    ) {
        let at_start = Span::new(root.file, 0..0);
        if self.vehicles.is_empty() {
            self.report(Problem::MissingItem { what: "`vehicle`" }, at_start);
        }
        if self.mounts.is_empty() {
            self.report(Problem::MissingItem { what: "`mount`" }, at_start);
        }
        // A cargo item whose model or mount is unknown has been reported already: only a
        // scenario that writes none lacks one.
        if !root.ast.items.iter().any(|i| matches!(i.kind, ItemKind::Cargo { .. })) {
            self.report(Problem::MissingItem { what: "`cargo`" }, at_start);
        }
        if let Some(s) = simulate
            && s.until == Until::End
            && !motion_in_error
            && !self.vehicles.iter().any(|v| matches!(v.motion, MotionSpec::Table(_) | MotionSpec::Course(_)))
        {
            self.report(Problem::EndWithoutTable, s.span);
        }
    }

    /// The bytes of a data file a model names (a hot-spot table, modal data), relative to the
    /// file that names it. When it cannot be read, `check` warns and goes on without it (the
    /// element is left out), `run` refuses, as for a motion table.
    fn data_file(&mut self, written: &str, span: Span) -> Option<Vec<u8>> {
        let base = self.base_dirs.last().cloned().unwrap_or_default();
        let path = base.join(written);
        match self.loader.data_file(&path) {
            Ok(b) => Some(b),
            Err(e) => {
                let reason = e.to_string();
                let problem = match self.purpose {
                    Purpose::Check => Problem::MissingDataFile { path: written.to_string(), reason },
                    Purpose::Run => Problem::DataFile { path: written.to_string(), message: reason },
                };
                self.report(problem, span);
                None
            }
        }
    }

    /// A call's arguments as properties (positional ones take the parameters in order).
    pub(in crate::sema) fn call_props(
        &mut self,
        callee: &str,
        params: &[&str],
        args: Vec<CallArg>,
        span: Span,
    ) -> Props {
        let slots = self.match_args(callee, params, args, span);
        let mut props = Props::empty(span);
        for (name, arg) in params.iter().zip(slots) {
            if let Some(arg) = arg {
                props.insert(name, arg.value, arg.span);
            }
        }
        props
    }

    /// A 3-vector of parameter expressions with a dimension.
    fn param_vector3(&mut self, v: Value, span: Span, what: &str, dim: Dim) -> Option<[ExprId; 3]> {
        match v {
            Value::Vector { e, dim: d } if e.len() == 3 => {
                if let Some(d) = d
                    && d != dim
                {
                    let found = found_text(&Value::Vector { e: e.clone(), dim: Some(d) });
                    self.report(
                        Problem::DimensionMismatch {
                            context: what.to_string(),
                            expected: format!("a vector of {}", dim.describe()),
                            found,
                        },
                        span,
                    );
                    return None;
                }
                if e.iter().any(|&c| !self.pool.depends_only_on(c, |n| matches!(n, Node::Param(_)))) {
                    self.report(Problem::DependsOnState { what: what.to_string() }, span);
                    return None;
                }
                Some([e[0], e[1], e[2]])
            }
            Value::Error => None,
            other => {
                let found = match &other {
                    Value::Vector { .. } => "a vector without three components",
                    o => o.kind_name(),
                };
                self.report(
                    Problem::TypeMismatch {
                        context: what.to_string(),
                        expected: "a vector `(x, y, z)`",
                        found,
                    },
                    span,
                );
                None
            }
        }
    }

    fn const_vector3(&mut self, v: &Value, span: Span, what: &'static str, dim: Dim) -> Option<[f64; 3]> {
        let e = self.param_vector3(v.clone(), span, what, dim)?;
        let mut out = [0.0; 3];
        for (o, c) in out.iter_mut().zip(e) {
            *o = self.const_number(&Value::num(c, dim), span, what, Some(dim))?;
        }
        Some(out)
    }

    fn positive_const(&mut self, v: &Value, span: Span, what: &'static str, dim: Dim) -> Option<f64> {
        let x = self.const_number(v, span, what, Some(dim))?;
        if x <= 0.0 {
            self.report(Problem::NotPositive { what: what.into(), value: crate::diag::number(x) }, span);
            return None;
        }
        Some(x)
    }
}
