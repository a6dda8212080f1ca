//! The top-level items of a scenario: parameters, vehicles and their motions, mounts,
//! cargos and their start conditions, outputs, `simulate` and `fatigue` blocks, materials.
//!
//! Items are checked by kind, in the order their references need (parameters, vehicles,
//! mounts, cargos, outputs, simulate, fatigue), so an item may refer to one written later.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use super::eval::{Scope, found_text};
use super::model::Props;
use super::scenario::*;
use super::units::{Dim, STANDARD_GRAVITY};
use super::value::{CallArg, Ref, Value};
use super::{Checker, Loaded, Purpose};
use crate::diag::{Diagnostic, Problem, Span, suggest};
use crate::expr::{ExprId, Func1, Func2, Node};
use crate::syntax::ast::{self, ItemKind};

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
                    let scope = Scope::new();
                    let _ = self.instantiate_material(&scope, m, Vec::new(), m.name.span, true, &m.name.name);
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
        let mut outputs: Vec<Output> = Vec::new();
        let mut output_index: HashMap<&str, usize> = HashMap::new();
        for item in items {
            if let ItemKind::Output { name, value } = &item.kind {
                let v = self.eval(&scope, value);
                let unit = match &v {
                    Value::Num { unit: Some(u), .. } => Some(u.clone()),
                    _ => None,
                };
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
                let _ = unit;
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

    /// `motion = stationary(...) | table(...) | course(...)`.
    fn motion(&mut self, scope: &Scope, body: &ast::Block) -> Option<MotionSpec> {
        let mut props = self.props(scope, body, "vehicle", &["motion"]);
        let Some((value, span)) = props.take("motion") else {
            return Some(MotionSpec::Stationary { g: STANDARD_GRAVITY });
        };
        let (name, args) = match value {
            Value::Symbol(s) => (s, Vec::new()),
            Value::Call { name, args } => (name, args),
            Value::Error => return None,
            other => {
                self.type_mismatch("a motion", "`stationary`, `table(...)` or `course(...)`", &other, span);
                return None;
            }
        };
        match name.as_str() {
            "stationary" => {
                let mut a = self.call_props("stationary", &["g"], args, span);
                let g = match a.take("g") {
                    Some((v, s)) => {
                        self.const_number(&v, s, "the gravity of `stationary`", Some(Dim::ACCELERATION))?
                    }
                    None => STANDARD_GRAVITY,
                };
                if g.is_nan() || g < 0.0 {
                    self.report(
                        Problem::Negative { what: "the gravity".into(), value: crate::diag::number(g) },
                        span,
                    );
                }
                Some(MotionSpec::Stationary { g })
            }
            "table" => self.table(args, span).map(MotionSpec::Table),
            "course" => self.course(args, span).map(MotionSpec::Course),
            other => {
                let suggestion = suggest(other, ["stationary", "table", "course"]);
                self.report(Problem::UnknownFunction { name: other.to_string(), suggestion }, span);
                None
            }
        }
    }

    /// A call's arguments as properties (positional ones take the parameters in order).
    fn call_props(&mut self, callee: &str, params: &[&str], args: Vec<CallArg>, span: Span) -> Props {
        let slots = self.match_args(callee, params, args, span);
        let mut props = Props::empty(span);
        for (name, arg) in params.iter().zip(slots) {
            if let Some(arg) = arg {
                props.insert(name, arg.value, arg.span);
            }
        }
        props
    }

    fn table(&mut self, args: Vec<CallArg>, span: Span) -> Option<TableSpec> {
        let params = [
            "path",
            "format",
            "columns",
            "units",
            "offset",
            "repeat",
            "from",
            "to",
            "scale",
            "spike_threshold",
        ];
        let mut a = self.call_props("table", &params, args, span);
        // Every argument is checked, so one bad value does not hide the next.
        let written = match a.take("path") {
            Some((Value::Str(s), _)) => Some(s),
            Some((Value::Error, _)) => None,
            Some((other, s)) => {
                self.type_mismatch("the file of `table`", "a string", &other, s);
                None
            }
            None => {
                self.report(Problem::MissingArgument { callee: "table".into(), name: "path".into() }, span);
                None
            }
        };
        let format = match a.take("format") {
            None => Some(TableFormat::Canonical),
            Some((v, s)) => self
                .expect_choice(&v, s, "table format", &["canonical", "imu", "kinematics"])
                .map(|choice| match choice {
                    "imu" => TableFormat::Imu,
                    "kinematics" => TableFormat::Kinematics,
                    _ => TableFormat::Canonical,
                }),
        };
        // The channels a layout reads, with their dimensions: `columns` and `units` may name
        // only these, and a unit must have its channel's dimension.
        let channels = table_channels(format.unwrap_or(TableFormat::Canonical));
        let channel_names: Vec<&str> = channels.iter().map(|(n, _)| *n).collect();
        let unknown_channel = |this: &mut Self, what: &str, channel: &str, span: Span| {
            let suggestion = suggest(channel, channel_names.iter().copied());
            this.report(
                Problem::UnknownField {
                    base: what.to_string(),
                    field: channel.to_string(),
                    choices: channel_names.iter().map(|n| n.to_string()).collect(),
                    suggestion,
                },
                span,
            );
        };
        let mut columns = Vec::new();
        if let Some((v, s)) = a.take("columns") {
            match v {
                Value::Record(entries) => {
                    for (channel, value, vspan) in entries {
                        if !channel_names.contains(&channel.as_str()) {
                            unknown_channel(self, "columns", &channel, vspan);
                            continue;
                        }
                        match value {
                            Value::Str(col) => columns.push((channel, col)),
                            Value::Symbol(col) => columns.push((channel, col)),
                            other => {
                                self.type_mismatch("a column name", "a string", &other, vspan);
                            }
                        }
                    }
                }
                Value::Error => {}
                other => {
                    self.type_mismatch("`columns`", "a record `{ wx = \"gyro_x\", ... }`", &other, s);
                }
            }
        }
        let mut units = Vec::new();
        if let Some((v, s)) = a.take("units") {
            match v {
                Value::Record(entries) => {
                    for (channel, value, vspan) in entries {
                        let Some(&(_, want)) = channels.iter().find(|(n, _)| *n == channel) else {
                            unknown_channel(self, "units", &channel, vspan);
                            continue;
                        };
                        // A unit is written as a quantity of one: `1 gn`, `1 deg/s`, or a bare
                        // unit name, which the grammar reads as a name: `gn`.
                        let factor = match &value {
                            Value::Symbol(word) => match super::units::unit(word) {
                                Some(u) if u.dim == want => Some(u.factor),
                                Some(u) => {
                                    self.report(
                                        Problem::DimensionMismatch {
                                            context: format!("the unit of `{channel}`"),
                                            expected: want.describe(),
                                            found: u.dim.describe(),
                                        },
                                        vspan,
                                    );
                                    continue;
                                }
                                None => None,
                            },
                            Value::Num { .. } => {
                                match self.const_number(&value, vspan, "a column unit", Some(want)) {
                                    Some(f) => Some(f),
                                    // Reported (a wrong dimension): not again as a bad kind.
                                    None => continue,
                                }
                            }
                            _ => None,
                        };
                        match factor {
                            Some(f) if f.is_finite() && f != 0.0 => units.push((channel, f)),
                            Some(f) => {
                                let value = crate::diag::number(f);
                                let what = format!("the unit of `{channel}`");
                                self.report(Problem::NotPositive { what, value }, vspan);
                            }
                            None => {
                                self.type_mismatch(
                                    "a column unit",
                                    "a unit such as `1 gn` or `1 deg/s`",
                                    &value,
                                    vspan,
                                );
                            }
                        }
                    }
                }
                Value::Error => {}
                other => {
                    self.type_mismatch("`units`", "a record `{ ax = 1 gn, ... }`", &other, s);
                }
            }
        }
        let offset = match a.take("offset") {
            None => Some([0.0; 3]),
            Some((v, s)) => self.const_vector3(&v, s, "the offset of the IMU", Dim::LENGTH),
        };
        let repeat = match a.take("repeat") {
            None => Some(1),
            Some((v, s)) => self.const_integer(&v, s, "`repeat`").and_then(|n| {
                if n < 1 {
                    self.report(Problem::NotPositive { what: "`repeat`".into(), value: n.to_string() }, s);
                    return None;
                }
                Some(u32::try_from(n).unwrap_or(u32::MAX))
            }),
        };
        // `spike_threshold = off` silences W0504 for this table; a number (robust standard
        // deviations) tunes it.
        let spike_threshold = match a.take("spike_threshold") {
            None => Some(Some(crate::motion::DEFAULT_SPIKE_THRESHOLD)),
            Some((Value::Symbol(w), _)) if w == "off" => Some(None),
            Some((v, s)) => self.positive_const(&v, s, "`spike_threshold`", Dim::NONE).map(Some),
        };
        let mut optional = |name: &str, what: &'static str, dim: Dim| match a.take(name) {
            None => Some(None),
            Some((v, s)) => self.const_number(&v, s, what, Some(dim)).map(Some),
        };
        let from = optional("from", "the start of the window", Dim::TIME);
        let to = optional("to", "the end of the window", Dim::TIME);
        let scale = optional("scale", "`scale`", Dim::NONE);
        let written = written?;
        let base = self.base_dirs.last().cloned().unwrap_or_default();
        let path = base.join(&written);
        self.check_data_file(&path, &written, span);
        Some(TableSpec {
            path,
            written,
            format: format?,
            columns,
            units,
            offset: offset?,
            repeat: repeat?,
            from: from?,
            to: to?,
            scale: scale?.unwrap_or(1.0),
            spike_threshold: spike_threshold?,
            span,
        })
    }

    fn check_data_file(&mut self, path: &Path, written: &str, span: Span) {
        if let Err(e) = self.loader.data_file_exists(path) {
            let reason = e.to_string();
            let problem = Problem::MissingDataFile { path: written.to_string(), reason: reason.clone() };
            match self.purpose {
                Purpose::Check => self.report(problem, span),
                Purpose::Run => {
                    self.report(Problem::DataFile { path: written.to_string(), message: reason }, span)
                }
            }
        }
    }

    fn course(&mut self, args: Vec<CallArg>, span: Span) -> Option<CourseSpec> {
        let mut a = self.call_props("course", &["class", "speed", "length", "seed", "sample"], args, span);
        // Every argument is checked, so one bad value does not hide the next.
        let class = match a.take("class") {
            Some((v, s)) => self
                .expect_choice(&v, s, "road class", &["A", "B", "C", "D", "E", "F", "G", "H"])
                .and_then(|choice| choice.chars().next()),
            None => {
                self.report(Problem::MissingArgument { callee: "course".into(), name: "class".into() }, span);
                None
            }
        };
        let mut required = |this: &mut Self, name: &'static str, what: &'static str, dim: Dim| match a
            .take(name)
        {
            Some((v, s)) => {
                let x = this.const_number(&v, s, what, Some(dim))?;
                if x <= 0.0 {
                    this.report(Problem::NotPositive { what: what.into(), value: x.to_string() }, s);
                    return None;
                }
                Some(x)
            }
            None => {
                this.report(Problem::MissingArgument { callee: "course".into(), name: name.into() }, span);
                None
            }
        };
        let speed = required(self, "speed", "the speed of a course", Dim::VELOCITY);
        let length = required(self, "length", "the length of a course", Dim::LENGTH);
        let seed = match a.take("seed") {
            None => Some(1),
            Some((v, s)) => self.const_integer(&v, s, "a seed").and_then(|n| match u64::try_from(n) {
                Ok(seed) => Some(seed),
                Err(_) => {
                    self.report(Problem::Negative { what: "a seed".into(), value: n.to_string() }, s);
                    None
                }
            }),
        };
        let sample_rate = match a.take("sample") {
            None => Some(1000.0),
            Some((v, s)) => self.positive_const(&v, s, "the sample rate of a course", Dim::FREQUENCY),
        };
        Some(CourseSpec {
            class: class?,
            speed: speed?,
            length: length?,
            seed: seed?,
            sample_rate: sample_rate?,
            span,
        })
    }

    fn mount(
        &mut self,
        scope: &Scope,
        name: &ast::Ident,
        vehicle: usize,
        body: &ast::Block,
        span: Span,
    ) -> Mount {
        let mut props = self.props(scope, body, "mount", &["at", "normal", "shelf"]);
        let zero = self.pool.constant(0.0, body.span);
        let one = self.pool.constant(1.0, body.span);
        let at = match props.take("at") {
            Some((v, s)) => {
                self.param_vector3(v, s, "the position of a mount", Dim::LENGTH).unwrap_or([zero; 3])
            }
            None => {
                self.missing_property(&props, "mount", "at");
                [zero; 3]
            }
        };
        let normal = match props.take("normal") {
            Some((v, s)) => match self.param_vector3(v, s, "the normal of a mount", Dim::NONE) {
                Some(n) => self.normalised(n, &name.name, s),
                None => [zero, zero, one],
            },
            None => [zero, zero, one],
        };
        let shelf = match props.take("shelf") {
            None => Shelf::Rigid,
            Some((v, s)) => self.shelf(v, &name.name, s),
        };
        Mount { name: name.name.clone(), vehicle, at, normal, shelf, span }
    }

    /// The normal divided by its length; reports a zero vector. The components are first
    /// divided by the largest of their sizes, so that a normal such as `(1e300, 1e300, 0)`
    /// does not overflow to an infinite length (and a normal of zeros).
    fn normalised(&mut self, n: [ExprId; 3], mount: &str, span: Span) -> [ExprId; 3] {
        let sizes = n.map(|c| self.pool.unary(Func1::Abs, c, span));
        let largest = self.pool.binary(Func2::Max, sizes[0], sizes[1], span);
        let largest = self.pool.binary(Func2::Max, largest, sizes[2], span);
        if let Some(v) = self.eval_now(largest)
            && v == 0.0
        {
            self.report(Problem::ZeroNormal, span);
            let zero = self.pool.constant(0.0, span);
            let one = self.pool.constant(1.0, span);
            return [zero, zero, one];
        }
        // A normal that a parameter vector of a study makes zero is refused there.
        self.constraints.push(Constraint {
            value: largest,
            rule: Rule::Positive,
            what: format!("the length of the normal of mount `{mount}`"),
            span,
        });
        let scaled = n.map(|c| self.pool.div(c, largest, span));
        let squares: Vec<ExprId> = scaled.iter().map(|&c| self.pool.mul(c, c, span)).collect();
        let sum = self.pool.add(squares[0], squares[1], span);
        let sum = self.pool.add(sum, squares[2], span);
        let norm = self.pool.unary(Func1::Sqrt, sum, span);
        scaled.map(|c| self.pool.div(c, norm, span))
    }

    fn shelf(&mut self, v: Value, mount: &str, span: Span) -> Shelf {
        let (name, args) = match v {
            Value::Symbol(s) => (s, Vec::new()),
            Value::Call { name, args } => (name, args),
            Value::Error => return Shelf::Rigid,
            other => {
                self.type_mismatch("a shelf", "`rigid` or `flexible(...)`", &other, span);
                return Shelf::Rigid;
            }
        };
        match name.as_str() {
            "rigid" => Shelf::Rigid,
            "flexible" => {
                let mut a = self.call_props("flexible", &["mass", "stiffness", "damping"], args, span);
                let mass = self.num_prop(&mut a, "mass", "flexible shelf", Dim::MASS, None);
                let stiffness = self.num_prop(&mut a, "stiffness", "flexible shelf", Dim::STIFFNESS, None);
                let damping = self.num_prop(&mut a, "damping", "flexible shelf", Dim::DAMPING, Some(0.0));
                match (mass, stiffness, damping) {
                    (Some(mass), Some(stiffness), Some(damping)) => {
                        let of = format!("the flexible shelf of mount `{mount}`");
                        self.constrain(mass, Rule::Positive, &format!("the mass of {of}"), span);
                        self.constrain(stiffness, Rule::Positive, &format!("the stiffness of {of}"), span);
                        self.constrain(damping, Rule::NonNegative, &format!("the damping of {of}"), span);
                        Shelf::Flexible { mass, stiffness, damping, span }
                    }
                    _ => Shelf::Rigid,
                }
            }
            other => {
                self.report(
                    Problem::UnknownChoice {
                        property: "shelf".into(),
                        found: other.to_string(),
                        choices: vec!["rigid", "flexible"],
                    },
                    span,
                );
                Shelf::Rigid
            }
        }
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

    #[allow(clippy::too_many_arguments)]
    fn cargo(
        &mut self,
        scope: &mut Scope,
        name: &ast::Ident,
        model: &ast::Ident,
        args: &[ast::Arg],
        mount: &ast::Ident,
        body: &ast::Block,
        span: Span,
    ) {
        let mount_index = match scope.get(&mount.name) {
            Some(Value::Ref(Ref::Mount(m))) => Some(*m),
            Some(other) => {
                let found = other.kind_name();
                self.report(
                    Problem::WrongKind { name: mount.name.clone(), expected: "a mount", found },
                    mount.span,
                );
                None
            }
            None => {
                let names: Vec<&str> = self.mounts.iter().map(|m| m.name.as_str()).collect();
                let suggestion = suggest(&mount.name, names);
                self.report(Problem::UnknownName { name: mount.name.clone(), suggestion }, mount.span);
                None
            }
        };
        let Some(def) = self.models.get(&model.name).map(|d| d.def.clone()) else {
            if self.materials.contains_key(&model.name) {
                self.report(
                    Problem::WrongKind { name: model.name.clone(), expected: "a model", found: "a material" },
                    model.span,
                );
            } else {
                let names: Vec<&str> = self.models.keys().map(String::as_str).collect();
                let suggestion = suggest(&model.name, names);
                self.report(Problem::UnknownFunction { name: model.name.clone(), suggestion }, model.span);
            }
            // Bound all the same, so its uses do not report it as unknown again.
            self.bind_top(scope, name, Value::Error);
            return;
        };
        let Some(mount_index) = mount_index else {
            self.bind_top(scope, name, Value::Error);
            return;
        };
        let mut evaluated = Vec::with_capacity(args.len());
        for a in args {
            let value = self.eval(scope, &a.value);
            let name_span = a.name.as_ref().map_or(a.value.span, |n| n.span);
            evaluated.push(CallArg {
                name: a.name.as_ref().map(|n| n.name.clone()),
                value,
                span: name_span.to(a.value.span),
                name_span,
            });
        }
        let c = self.new_cargo(&name.name, &model.name, mount_index, span);
        // The model's own names are offered while it is instantiated; then the scenario's again.
        let scenario_names = std::mem::take(&mut self.current_scope_names);
        self.instantiate_model(c, &def, evaluated, model.span, false);
        self.current_scope_names = scenario_names;
        let start = self.start(scope, c, body);
        self.cargos[c].start = start;
        self.check_supported(c);
        self.bind_top(scope, name, Value::Ref(Ref::Cargo(c)));
    }

    /// `start = drop(h) | settled | { particle = height, ... }`, `velocity = { ... }`.
    fn start(&mut self, scope: &Scope, c: usize, body: &ast::Block) -> Start {
        let mut props = self.props(scope, body, "cargo", &["start", "velocity"]);
        let velocity = props.take("velocity");
        let start = match props.take("start") {
            None => Start::Settled,
            Some((v, s)) => match v {
                Value::Symbol(ref w) if w == "settled" => Start::Settled,
                Value::Call { ref name, .. } if name == "settled" => Start::Settled,
                Value::Call { name, args } if name == "drop" => {
                    let mut a = self.call_props("drop", &["height"], args, s);
                    match a.take("height") {
                        Some((h, hs)) => {
                            match self.expect_param_expr(h, hs, "the height of a drop", Dim::LENGTH) {
                                Some(h) => {
                                    let what = format!("the drop height of `{}`", self.cargos[c].name);
                                    self.constrain(h, Rule::NonNegative, &what, hs);
                                    Start::Drop(h)
                                }
                                None => Start::Settled,
                            }
                        }
                        None => {
                            self.report(
                                Problem::MissingArgument { callee: "drop".into(), name: "height".into() },
                                s,
                            );
                            Start::Settled
                        }
                    }
                }
                Value::Record(entries) => self.explicit_start(c, entries, s, Dim::LENGTH),
                Value::Error => Start::Settled,
                other => {
                    self.type_mismatch("a start", "`drop(h)`, `settled` or a record of heights", &other, s);
                    Start::Settled
                }
            },
        };
        match (velocity, start) {
            (None, start) => start,
            (Some((Value::Record(entries), s)), Start::Explicit { q, .. }) => {
                match self.explicit_start(c, entries, s, Dim::VELOCITY) {
                    Start::Explicit { q: v, .. } => Start::Explicit { q, v },
                    other => other,
                }
            }
            (Some((_, s)), start) => {
                self.report(
                    Problem::NotAllowedHere {
                        what: "`velocity`".into(),
                        place: "a cargo that does not start from explicit heights",
                    },
                    s,
                );
                start
            }
        }
    }

    /// Per-particle start values from a record; particles not named start at 0. A particle
    /// array is named as a whole (`p = (0, 10, 20) mm`, one value per element, or one value
    /// for every element).
    fn explicit_start(
        &mut self,
        c: usize,
        entries: Vec<(String, Value, Span)>,
        span: Span,
        dim: Dim,
    ) -> Start {
        let n = self.cargos[c].particles.len();
        let zero = self.pool.constant(0.0, span);
        let mut values = vec![None; n];
        let mut spans = vec![span; n];
        let what = if dim == Dim::LENGTH { "a start height" } else { "a start velocity" };
        for (name, value, s) in entries {
            if let Some(i) = self.cargos[c].particles.iter().position(|p| p.name == name) {
                values[i] = self.expect_param_expr(value, s, what, dim);
                spans[i] = s;
                continue;
            }
            let prefix = format!("{name}[");
            let elements: Vec<usize> =
                (0..n).filter(|&i| self.cargos[c].particles[i].name.starts_with(&prefix)).collect();
            if elements.is_empty() {
                let names: Vec<String> = self.cargos[c].particles.iter().map(|p| p.name.clone()).collect();
                let suggestion = suggest(&name, names.iter().map(String::as_str));
                self.report(Problem::UnknownParticle { name, suggestion }, s);
                continue;
            }
            let per_element: Vec<Value> = match value {
                Value::Vector { e, dim: d } if e.len() == elements.len() => {
                    e.into_iter().map(|e| Value::Num { e, dim: d, unit: None }).collect()
                }
                Value::Vector { .. } => {
                    self.report(
                        Problem::TypeMismatch {
                            context: format!("the start values of the particle array `{name}`"),
                            expected: "one value per element, or one value for all",
                            found: "a vector of another length",
                        },
                        s,
                    );
                    // Reported: the elements are not missing as well.
                    for i in elements {
                        values[i] = Some(zero);
                    }
                    continue;
                }
                one => vec![one; elements.len()],
            };
            for (i, value) in elements.into_iter().zip(per_element) {
                values[i] = self.expect_param_expr(value, s, what, dim);
                spans[i] = s;
            }
        }
        if dim == Dim::LENGTH {
            for (i, v) in values.iter().enumerate() {
                if v.is_none() {
                    let name = self.cargos[c].particles[i].name.clone();
                    self.report(Problem::MissingStartValue { particle: name }, span);
                }
            }
            // A particle with a contact that starts below the shelf is inside it, in the free
            // mode: its gap never crosses zero downwards, so it would fall through unseen.
            // Refused like `drop(-h)`.
            let mut has_contact = vec![false; n];
            for k in &self.cargos[c].contacts {
                if let Some(slot) = has_contact.get_mut(k.particle) {
                    *slot = true;
                }
            }
            for (i, v) in values.iter().enumerate() {
                if let Some(e) = *v
                    && has_contact[i]
                {
                    let cargo = &self.cargos[c];
                    let what = format!("the start height of `{}.{}`", cargo.name, cargo.particles[i].name);
                    self.constrain(e, Rule::NonNegative, &what, spans[i]);
                }
            }
        }
        let q: Vec<ExprId> = values.into_iter().map(|v| v.unwrap_or(zero)).collect();
        let v = vec![zero; n];
        Start::Explicit { q, v }
    }

    /// Warns about particles with no path through springs and dampers to a contact.
    pub(super) fn check_supported(&mut self, c: usize) {
        let cargo = &self.cargos[c];
        let n = cargo.particles.len();
        // Neighbours through springs and dampers, built once: a search that scanned every
        // link for every particle took minutes for a column of 100,000 particles.
        let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); n];
        for l in cargo.springs.iter().chain(&cargo.dampers) {
            if l.a < n && l.b < n {
                neighbours[l.a].push(l.b);
                neighbours[l.b].push(l.a);
            }
        }
        let mut supported = vec![false; n];
        let mut stack: Vec<usize> = cargo.contacts.iter().map(|k| k.particle).filter(|&p| p < n).collect();
        while let Some(p) = stack.pop() {
            if supported[p] {
                continue;
            }
            supported[p] = true;
            stack.extend(neighbours[p].iter().copied().filter(|&q| !supported[q]));
        }
        let unsupported: Vec<(String, Span)> = cargo
            .particles
            .iter()
            .zip(&supported)
            .filter(|(_, s)| !**s)
            .map(|(p, _)| (p.name.clone(), p.span))
            .collect();
        for (particle, span) in unsupported {
            self.report(Problem::Unsupported { particle }, span);
        }
    }

    fn simulate(&mut self, scope: &Scope, items: &[ast::Item], root: &Loaded) -> Option<Simulate> {
        let mut blocks = items.iter().filter_map(|i| match &i.kind {
            ItemKind::Simulate { body } => Some((body, i.span)),
            _ => None,
        });
        let Some((body, _)) = blocks.next() else {
            self.report(Problem::MissingItem { what: "`simulate` block" }, Span::new(root.file, 0..0));
            return None;
        };
        for (_, extra) in blocks {
            self.report(Problem::SecondSimulate, extra);
        }
        let mut props =
            self.props(scope, body, "simulate block", &["until", "sample", "rtol", "atol", "max_step"]);
        // Every property is checked, so one bad value does not hide the next.
        let until = match props.take("until") {
            Some((Value::Symbol(w), _)) if w == "end" => Some(Until::End),
            Some((v, s)) => self.positive_const(&v, s, "`until`", Dim::TIME).map(Until::Time),
            None => {
                self.missing_property(&props, "simulate block", "until");
                None
            }
        };
        let sample_dt = match props.take("sample") {
            None => Some(1e-3),
            Some((v, s)) => match &v {
                Value::Num { dim: Some(d), .. } if *d == Dim::TIME => {
                    self.positive_const(&v, s, "`sample`", Dim::TIME)
                }
                _ => self.positive_const(&v, s, "`sample`", Dim::FREQUENCY).map(|f| 1.0 / f),
            },
        };
        let mut positive = |name: &str, default: f64, what: &'static str, dim: Dim| match props.take(name) {
            None => Some(default),
            Some((v, s)) => self.positive_const(&v, s, what, dim),
        };
        let rtol = positive("rtol", 1e-6, "`rtol`", Dim::NONE);
        let atol = positive("atol", 1e-9, "`atol`", Dim::NONE);
        let max_step = positive("max_step", f64::INFINITY, "`max_step`", Dim::TIME);
        let rtol_span =
            body.properties.iter().find(|p| p.name.name == "rtol").map_or(body.span, |p| p.value.span);
        let atol_span =
            body.properties.iter().find(|p| p.name.name == "atol").map_or(body.span, |p| p.value.span);
        let rtol = rtol.and_then(|r| self.tolerance(r, "`rtol`", RTOL_RANGE, RTOL_WARN, rtol_span));
        let atol = atol.and_then(|a| self.tolerance(a, "`atol`", ATOL_RANGE, ATOL_WARN, atol_span));
        Some(Simulate {
            until: until?,
            sample_dt: sample_dt?,
            rtol: rtol?,
            atol: atol?,
            max_step: max_step?,
            span: body.span,
        })
    }

    /// A tolerance inside the range the integrator can honour (refused outside it), with a
    /// warning above the value where results stop being trustworthy (a loose tolerance lets
    /// an impact create energy).
    fn tolerance(
        &mut self,
        value: f64,
        what: &str,
        range: (f64, f64),
        warn_above: f64,
        span: Span,
    ) -> Option<f64> {
        let shown = crate::diag::number(value);
        if !(range.0..=range.1).contains(&value) {
            let range = if what == "`rtol`" { "[1e-13, 0.1]" } else { "(0, 1e-3]" };
            self.report(Problem::OutsideRange { what: what.into(), value: shown, range }, span);
            return None;
        }
        if value > warn_above {
            self.report(
                Problem::LooseTolerance {
                    what: what.into(),
                    value: shown,
                    limit: crate::diag::number(warn_above),
                },
                span,
            );
        }
        Some(value)
    }

    fn positive_const(&mut self, v: &Value, span: Span, what: &'static str, dim: Dim) -> Option<f64> {
        let x = self.const_number(v, span, what, Some(dim))?;
        if x <= 0.0 {
            self.report(Problem::NotPositive { what: what.into(), value: crate::diag::number(x) }, span);
            return None;
        }
        Some(x)
    }

    /// A safety factor on life: a constant of at least 1 (a factor below 1 would lengthen
    /// the life it is meant to make safe).
    fn safety_factor(&mut self, v: &Value, span: Span) -> Option<f64> {
        let x = self.const_number(v, span, "a safety factor", Some(Dim::NONE))?;
        if x.is_nan() || x < 1.0 {
            let value = crate::diag::number(x);
            self.report(
                Problem::OutsideRange { what: "a safety factor".into(), value, range: "[1, inf)" },
                span,
            );
            return None;
        }
        Some(x)
    }

    fn fatigue_block(
        &mut self,
        scope: &Scope,
        name: &ast::Ident,
        body: &ast::Block,
        span: Span,
    ) -> Option<FatigueBlock> {
        let known = ["material", "method", "stress", "repeats", "residue", "safety", "miner", "hotspots"];
        // `stress` is evaluated per case, with `load` bound, so it is taken from the AST.
        let stress_ast = body.properties.iter().find(|p| p.name.name == "stress").map(|p| p.value.clone());
        let others = ast::Block {
            properties: body.properties.iter().filter(|p| p.name.name != "stress").cloned().collect(),
            cases: Vec::new(),
            span: body.span,
        };
        let mut props = self.props(scope, &others, "fatigue block", &known);
        // Every property is checked, so one bad value does not hide the next.
        let method = match props.take("method") {
            None => Some(Method::StrainLife { mean: MeanStress::Swt, neuber: true }),
            Some((v, s)) => self.method(v, s),
        };
        let material = match props.take("material") {
            Some((v, s)) => self.material_value(scope, v, s),
            None => {
                if matches!(method, Some(Method::StrainLife { .. })) {
                    self.missing_property(&props, "fatigue block", "material");
                }
                None
            }
        };
        let repeats = match props.take("repeats") {
            None => Some(1.0),
            Some((v, s)) => self.positive_const(&v, s, "`repeats`", Dim::NONE),
        };
        let safety = match props.take("safety") {
            None => Some(None),
            Some((Value::Range(lo, hi), s)) => {
                let lo = self.safety_factor(&lo, s);
                let hi = self.safety_factor(&hi, s);
                match lo.zip(hi) {
                    Some((lo, hi)) if lo > hi => {
                        let (lo, hi) = (crate::diag::number(lo), crate::diag::number(hi));
                        self.report(Problem::ReversedRange { what: "safety factors".into(), lo, hi }, s);
                        None
                    }
                    pair => pair.map(Some),
                }
            }
            Some((v, s)) => self.safety_factor(&v, s).map(|x| Some((x, x))),
        };
        // The residue of the counted history: by default a segment driven `repeats > 1`
        // times is counted as the repeated history (its largest loop closes once per pass),
        // a single pass with half cycles at its ends.
        let residue = match props.take("residue") {
            None => Some(None),
            Some((v, s)) => {
                self.expect_choice(&v, s, "residue", &["repeat", "half", "discard"]).map(|c| match c {
                    "repeat" => Some(ResidueRule::Repeat),
                    "discard" => Some(ResidueRule::Discard),
                    _ => Some(ResidueRule::Half),
                })
            }
        };
        let miner = match props.take("miner") {
            None => Some(Miner::Elementary),
            Some((v, s)) => self
                .expect_choice(&v, s, "Miner rule", &["elementary", "original"])
                .map(|c| if c == "original" { Miner::Original } else { Miner::Elementary }),
        };
        // Hot spots: one unit-stress record per location, bound as `unit` in the stress.
        let hotspots = match props.take("hotspots") {
            None => Some(None),
            Some((v, s)) => self.hotspots(v, s).map(Some),
        };
        let Some(stress_ast) = stress_ast else {
            self.missing_property(&props, "fatigue block", "stress");
            return None;
        };
        let repeats = repeats?;
        // Without its locations the stress cannot be evaluated per location.
        let hotspots = hotspots?;
        let (locations, units): (Vec<String>, Vec<Option<Value>>) = match hotspots {
            None => (vec![String::new()], vec![None]),
            Some(rows) => rows.into_iter().map(|(name, record)| (name, Some(record))).unzip(),
        };
        let mut cases = Vec::new();
        let case_list: Vec<(String, Option<&ast::Block>, Span)> = if body.cases.is_empty() {
            vec![(name.name.clone(), None, span)]
        } else {
            body.cases.iter().map(|c| (c.name.name.clone(), Some(&c.body), c.name.span)).collect()
        };
        for (case_name, case_body, case_span) in case_list {
            if cases.iter().any(|c: &FatigueCase| c.name == case_name) {
                self.report(Problem::Duplicate { kind: "case", name: case_name }, case_span);
                continue;
            }
            let mut inner = scope.clone();
            inner.push();
            if let Some(b) = case_body {
                let mut cp = self.props(scope, b, "case", &["load"]);
                match cp.take("load") {
                    Some((v, _)) => {
                        inner.bind("load", v);
                    }
                    None => {
                        self.missing_property(&cp, "case", "load");
                        // Bound all the same, so the stress does not report `load` again.
                        inner.bind("load", Value::Error);
                    }
                }
            }
            self.current_scope_names.push("load".into());
            let mut stresses = Vec::with_capacity(units.len());
            for unit in &units {
                inner.push();
                if let Some(record) = unit {
                    inner.bind("unit", record.clone());
                    self.current_scope_names.push("unit".into());
                }
                let stress = self.eval(&inner, &stress_ast);
                if unit.is_some() {
                    self.current_scope_names.pop();
                }
                inner.pop();
                let checked = self.expect_num(
                    stress,
                    stress_ast.span,
                    "the stress of a fatigue block",
                    Some(Dim::STRESS),
                );
                match checked {
                    Some((e, _)) => stresses.push(e),
                    None => break,
                }
            }
            self.current_scope_names.pop();
            if stresses.len() != units.len() {
                continue;
            }
            cases.push(FatigueCase { name: case_name, stress: stresses, span: case_span });
        }
        if cases.is_empty() {
            return None;
        }
        Some(FatigueBlock {
            name: name.name.clone(),
            material,
            method: method?,
            miner: miner?,
            locations,
            cases,
            repeats,
            residue: residue?.unwrap_or(if repeats > 1.0 { ResidueRule::Repeat } else { ResidueRule::Half }),
            safety: safety?,
            span,
        })
    }

    /// `hotspots = table("unit_stress.csv")`: a CSV with a `location` column and one column
    /// per unit stress, headed `NAME [UNIT]` (`load [MPa/N]`, `gload [MPa]`). Each row becomes
    /// a record `unit` with a field per column, in SI, for the stress expression of that
    /// location.
    fn hotspots(&mut self, v: Value, span: Span) -> Option<Vec<(String, Value)>> {
        let written = match v {
            Value::Call { name, args } if name == "table" => match args.as_slice() {
                [CallArg { name: None, value: Value::Str(path), .. }] => path.clone(),
                _ => {
                    self.report(
                        Problem::TypeMismatch {
                            context: "the hot spots".into(),
                            expected: "`table(\"file.csv\")`",
                            found: "a call with other arguments",
                        },
                        span,
                    );
                    return None;
                }
            },
            Value::Error => return None,
            other => {
                self.type_mismatch("the hot spots", "`table(\"file.csv\")`", &other, span);
                return None;
            }
        };
        let base = self.base_dirs.last().cloned().unwrap_or_default();
        let path = base.join(&written);
        let bytes = match self.loader.data_file(&path) {
            Ok(b) => b,
            Err(e) => {
                let reason = e.to_string();
                // As for a motion table: `check` goes on without it (the block is left out).
                let problem = match self.purpose {
                    Purpose::Check => Problem::MissingDataFile { path: written, reason },
                    Purpose::Run => Problem::DataFile { path: written, message: reason },
                };
                self.report(problem, span);
                return None;
            }
        };
        match super::hotspots::parse(&bytes, &written) {
            Ok(rows) => Some(
                rows.into_iter()
                    .map(|row| {
                        let fields = row
                            .values
                            .into_iter()
                            .map(|(column, value, dim)| {
                                let e = self.pool.constant(value, span);
                                (column, Value::Num { e, dim: Some(dim), unit: None }, span)
                            })
                            .collect();
                        (row.location, Value::Record(fields))
                    })
                    .collect(),
            ),
            Err(message) => {
                self.report(Problem::DataFile { path: written, message }, span);
                None
            }
        }
    }

    fn method(&mut self, v: Value, span: Span) -> Option<Method> {
        let (name, args) = match v {
            Value::Symbol(s) => (s, Vec::new()),
            Value::Call { name, args } => (name, args),
            Value::Error => return None,
            other => {
                self.type_mismatch(
                    "a fatigue method",
                    "`strain_life(...)`, `stress_life(...)` or `pseudo_damage(...)`",
                    &other,
                    span,
                );
                return None;
            }
        };
        match name.as_str() {
            "strain_life" => {
                let mut a = self.call_props("strain_life", &["mean", "notch"], args, span);
                let mean = match a.take("mean") {
                    None => Some(MeanStress::Swt),
                    Some((v, s)) => self
                        .expect_choice(&v, s, "mean-stress correction", &["swt", "morrow", "none"])
                        .map(|c| match c {
                            "morrow" => MeanStress::Morrow,
                            "none" => MeanStress::None,
                            _ => MeanStress::Swt,
                        }),
                };
                let neuber = match a.take("notch") {
                    None => Some(true),
                    Some((v, s)) => {
                        self.expect_choice(&v, s, "notch rule", &["neuber", "none"]).map(|c| c == "neuber")
                    }
                };
                Some(Method::StrainLife { mean: mean?, neuber: neuber? })
            }
            "stress_life" => {
                let mut a = self.call_props("stress_life", &["s_d", "n_d", "k", "k2"], args, span);
                let s_d = match a.take("s_d") {
                    Some((v, s)) => self.positive_const(&v, s, "the endurance amplitude `s_d`", Dim::STRESS),
                    None => {
                        self.report(
                            Problem::MissingArgument { callee: "stress_life".into(), name: "s_d".into() },
                            span,
                        );
                        None
                    }
                };
                let mut positive = |name: &str, default: f64, what: &'static str| match a.take(name) {
                    None => Some(default),
                    Some((v, s)) => self.positive_const(&v, s, what, Dim::NONE),
                };
                let n_d = positive("n_d", 1e6, "the endurance life `n_d`");
                let k = positive("k", 5.0, "the slope `k`");
                let k2 = positive("k2", f64::INFINITY, "the slope `k2`");
                Some(Method::StressLife { s_d: s_d?, n_d: n_d?, k: k?, k2: k2? })
            }
            "pseudo_damage" => {
                let mut a = self.call_props("pseudo_damage", &["m"], args, span);
                let m = match a.take("m") {
                    None => 5.0,
                    Some((v, s)) => self.positive_const(&v, s, "the exponent `m`", Dim::NONE)?,
                };
                Some(Method::PseudoDamage { m })
            }
            other => {
                let suggestion = suggest(other, ["strain_life", "stress_life", "pseudo_damage"]);
                self.report(Problem::UnknownFunction { name: other.to_string(), suggestion }, span);
                None
            }
        }
    }

    /// `material = steel_uml(uts = 300 MPa)` or a material name.
    pub(super) fn material_value(&mut self, scope: &Scope, v: Value, span: Span) -> Option<MaterialDef> {
        let (name, args) = match v {
            Value::Symbol(s) => (s, Vec::new()),
            Value::Call { name, args } => (name, args),
            Value::Error => return None,
            other => {
                self.type_mismatch(
                    "a material",
                    "a material such as `steel_uml(uts = 300 MPa)`",
                    &other,
                    span,
                );
                return None;
            }
        };
        let Some(def) = self.materials.get(&name).map(|d| d.def.clone()) else {
            if self.models.contains_key(&name) {
                self.report(Problem::WrongKind { name, expected: "a material", found: "a model" }, span);
            } else {
                let names: Vec<&str> = self.materials.keys().map(String::as_str).collect();
                let suggestion = suggest(&name, names);
                self.report(Problem::UnknownFunction { name, suggestion }, span);
            }
            return None;
        };
        let written = self.sources.snippet(span).to_string();
        self.instantiate_material(scope, &def, args, span, false, &written)
    }

    /// Evaluates a material's properties with its arguments bound.
    pub(super) fn instantiate_material(
        &mut self,
        _scope: &Scope,
        def: &ast::Material,
        args: Vec<CallArg>,
        span: Span,
        for_check_only: bool,
        written: &str,
    ) -> Option<MaterialDef> {
        let names: Vec<&str> = def.params.iter().map(|p| p.name.name.as_str()).collect();
        let slots = self.match_args(&def.name.name, &names, args, span);
        let mut scope = Scope::new();
        for (decl, arg) in def.params.iter().zip(slots) {
            let value = match (arg, &decl.default) {
                (Some(a), _) => a.value,
                (None, Some(d)) => self.eval(&scope, d),
                (None, None) if for_check_only => {
                    let nan = self.pool.constant(f64::NAN, decl.name.span);
                    Value::Num { e: nan, dim: None, unit: None }
                }
                (None, None) => {
                    self.report(
                        Problem::MissingArgument {
                            callee: def.name.name.clone(),
                            name: decl.name.name.clone(),
                        },
                        span,
                    );
                    Value::Error
                }
            };
            if !scope.bind(&decl.name.name, value) {
                self.report(
                    Problem::Duplicate { kind: "parameter", name: decl.name.name.clone() },
                    decl.name.span,
                );
            }
        }
        let required: [(&str, Dim); 8] = [
            ("modulus", Dim::STRESS),
            ("sigma_f", Dim::STRESS),
            ("b", Dim::NONE),
            ("eps_f", Dim::NONE),
            ("c", Dim::NONE),
            ("k_cyclic", Dim::STRESS),
            ("n_cyclic", Dim::NONE),
            ("endurance", Dim::NONE),
        ];
        let mut found: Vec<Option<ExprId>> = vec![None; required.len()];
        let mut seen: Vec<(String, Span)> = Vec::new();
        for p in &def.body.properties {
            self.current_scope_names = scope.names().into_iter().map(String::from).collect();
            if let Some((_, first)) = seen.iter().find(|(n, _)| *n == p.name.name) {
                let d = Diagnostic::new(
                    Problem::Duplicate { kind: "property", name: p.name.name.clone() },
                    p.name.span,
                )
                .with_related(*first, "first set here");
                self.diags.push(d);
                continue;
            }
            seen.push((p.name.name.clone(), p.name.span));
            let v = self.eval(&scope, &p.value);
            if let Some(i) = required.iter().position(|(n, _)| *n == p.name.name) {
                let context = format!("the `{}` of a material", p.name.name);
                if let Some(e) = self.expect_param_expr(v.clone(), p.value.span, &context, required[i].1) {
                    found[i] = Some(e);
                }
            }
            scope.bind(&p.name.name, v);
        }
        let mut missing = false;
        for ((name, _), f) in required.iter().zip(&found) {
            if f.is_none() && !def.body.properties.iter().any(|p| p.name.name == *name) {
                self.report(Problem::MissingProperty { element: "material", name }, def.name.span);
                missing = true;
            }
        }
        if missing || found.iter().any(Option::is_none) {
            return None;
        }
        let f: Vec<ExprId> = found.into_iter().flatten().collect();
        let material = MaterialDef {
            written: written.to_string(),
            modulus: f[0],
            sigma_f: f[1],
            b: f[2],
            eps_f: f[3],
            c: f[4],
            k_cyclic: f[5],
            n_cyclic: f[6],
            endurance: f[7],
            span,
        };
        self.check_material_signs(&material);
        Some(material)
    }

    fn check_material_signs(&mut self, m: &MaterialDef) {
        for (e, what, rule) in [
            (m.modulus, "the modulus", Rule::Positive),
            (m.sigma_f, "sigma_f", Rule::Positive),
            (m.eps_f, "eps_f", Rule::Positive),
            (m.k_cyclic, "k_cyclic", Rule::Positive),
            (m.n_cyclic, "n_cyclic", Rule::Positive),
            (m.endurance, "the endurance", Rule::Positive),
            (m.b, "the exponent b", Rule::Negative),
            (m.c, "the exponent c", Rule::Negative),
        ] {
            self.constrain(e, rule, &format!("{what} of `{}`", m.written), m.span);
        }
    }
}

/// The channels a table layout reads (the keys `columns` and `units` may name), with the
/// dimension of each.
fn table_channels(format: TableFormat) -> Vec<(&'static str, Dim)> {
    let angular_velocity = Dim::FREQUENCY;
    let angular_acceleration = Dim::FREQUENCY.pow(2).unwrap_or(Dim::FREQUENCY);
    let gyro = [("wx", angular_velocity), ("wy", angular_velocity), ("wz", angular_velocity)];
    let acceleration = [("ax", Dim::ACCELERATION), ("ay", Dim::ACCELERATION), ("az", Dim::ACCELERATION)];
    match format {
        TableFormat::Canonical => {
            let mut c = vec![("t", Dim::TIME)];
            c.extend([("fx", Dim::ACCELERATION), ("fy", Dim::ACCELERATION), ("fz", Dim::ACCELERATION)]);
            c.extend(gyro);
            c.extend([
                ("alpha_x", angular_acceleration),
                ("alpha_y", angular_acceleration),
                ("alpha_z", angular_acceleration),
            ]);
            c
        }
        TableFormat::Imu => {
            let mut c = vec![("time", Dim::TIME)];
            c.extend(gyro);
            c.extend(acceleration);
            c
        }
        TableFormat::Kinematics => {
            let mut c = vec![("time", Dim::TIME)];
            c.extend(acceleration);
            c.extend([("roll", Dim::NONE), ("pitch", Dim::NONE), ("yaw", Dim::NONE)]);
            c.extend(gyro);
            c
        }
    }
}

/// The relative tolerances the integrator takes: below 1e-13 the step size underflows
/// against double precision; above 0.1 the result is not a solution.
pub const RTOL_RANGE: (f64, f64) = (1e-13, 0.1);
/// Relative tolerances above this are warned about (W0416).
pub const RTOL_WARN: f64 = 1e-3;
/// The absolute tolerances (m for heights, m/s for velocities) the integrator takes: above
/// 1 mm a contact's whole deflection is within it.
pub const ATOL_RANGE: (f64, f64) = (0.0, 1e-3);
/// Absolute tolerances above this are warned about (W0416): 10 µm, a few percent of a
/// typical cargo's static deflection on its contact.
pub const ATOL_WARN: f64 = 1e-5;
