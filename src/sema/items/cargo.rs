//! Cargos: a model instantiated in a mount, with its start (`settled`, `drop(h)`, or
//! per-particle heights and velocities), and the check that each particle has a path
//! through springs and dampers to a contact.

use crate::diag::{Problem, Span, suggest};
use crate::expr::ExprId;
use crate::sema::Checker;
use crate::sema::eval::Scope;
use crate::sema::model::Props;
use crate::sema::scenario::*;
use crate::sema::value::{CallArg, Ref, Value};
use crate::syntax::ast;
use crate::units::Dim;

impl Checker<'_> {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn cargo(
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
        let Some(def) = self.models.get(&model.name).cloned() else {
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
        let known = ["start", "velocity", "point", "space", "at", "walls", "lid"];
        let mut props = self.props(scope, body, "cargo", &known);
        // Its space is known before the model is instantiated, so that the model's 3-D
        // elements are checked against it.
        let given = [props.has("walls"), props.has("lid")];
        self.cargos[c].space = self.space(c, &mut props);
        // The model's own names are offered while it is instantiated; then the scenario's again.
        let scenario_names = std::mem::take(&mut self.current_scope_names);
        self.instantiate_model(c, &def, evaluated, model.span, false);
        self.current_scope_names = scenario_names;
        let start = self.start(c, props, body.span);
        self.cargos[c].start = start;
        self.check_box(c, given, body.span);
        self.check_supported(c);
        self.bind_top(scope, name, Value::Ref(Ref::Cargo(c)));
    }

    /// `space = 1d | 3d`, and for a 3-D cargo where it is placed (`at`) and the planes that
    /// bound it (`walls`, `lid`); these are refused in a 1-D cargo.
    fn space(&mut self, c: usize, props: &mut Props) -> Space {
        let three_d = match props.take("space") {
            None => false,
            Some((Value::Symbol(w), _)) if w == "1d" => false,
            Some((Value::Symbol(w), _)) if w == "3d" => true,
            Some((Value::Error, _)) => false,
            Some((other, s)) => {
                self.type_mismatch("the space of a cargo", "`1d` or `3d`", &other, s);
                false
            }
        };
        let (at, walls, lid) = (props.take("at"), props.take("walls"), props.take("lid"));
        if !three_d {
            for (what, given) in [("`at`", &at), ("`walls`", &walls), ("`lid`", &lid)] {
                if let Some((_, s)) = given {
                    let cargo = self.cargos[c].name.clone();
                    self.report(Problem::NeedsThreeD { what: what.into(), cargo }, *s);
                }
            }
            return Space::Normal;
        }
        let cargo = self.cargos[c].name.clone();
        let zero = self.pool.constant(0.0, props.span);
        let at = match at {
            None => [zero; 2],
            Some((Value::Vector { e, dim }, s)) if e.len() == 2 => [e[0], e[1]].map(|x| {
                let v = Value::Num { e: x, dim, unit: None };
                self.expect_param_expr(v, s, "the position of a cargo in its box", Dim::LENGTH)
                    .unwrap_or(zero)
            }),
            Some((Value::Error, _)) => [zero; 2],
            Some((other, s)) => {
                self.type_mismatch("the position of a cargo in its box", "a position `(x, y) m`", &other, s);
                [zero; 2]
            }
        };
        let walls = walls.and_then(|(v, s)| Some((self.walls(&cargo, v, s)?, s)));
        if let Some((w, s)) = walls {
            for (axis, (lo, hi)) in [(w[0], w[1]), (w[2], w[3])].into_iter().enumerate() {
                let name = ["x", "y"][axis];
                let width = self.pool.sub(hi, lo, s);
                let what = format!("the travel along {name} inside the walls of `{cargo}`");
                self.constrain(width, Rule::Positive, &what, s);
                let from_lo = self.pool.sub(at[axis], lo, s);
                let to_hi = self.pool.sub(hi, at[axis], s);
                let what = format!("the start position of `{cargo}` along {name} inside its walls");
                self.constrain(from_lo, Rule::NonNegative, &format!("{what} (from the low wall)"), s);
                self.constrain(to_hi, Rule::NonNegative, &format!("{what} (to the high wall)"), s);
            }
        }
        let walls = walls.map(|(w, _)| w);
        let lid = lid.and_then(|(v, s)| {
            let h = self.expect_param_expr(v, s, "the height of a lid", Dim::LENGTH)?;
            self.constrain(h, Rule::Positive, &format!("the lid height of `{cargo}`"), s);
            Some(h)
        });
        // The mount frame orients the box.
        self.mount_e1(self.cargos[c].mount);
        Space::ThreeD(BoxInterior { at, walls, lid })
    }

    /// `walls = { x = lo .. hi, y = lo .. hi }`: `[x_lo, x_hi, y_lo, y_hi]`.
    fn walls(&mut self, cargo: &str, v: Value, span: Span) -> Option<[ExprId; 4]> {
        let entries = match v {
            Value::Record(entries) => entries,
            Value::Error => return None,
            other => {
                let expected = "a record of ranges `{ x = lo .. hi, y = lo .. hi }`";
                self.type_mismatch("the walls of a cargo", expected, &other, span);
                return None;
            }
        };
        let mut ends: [Option<(ExprId, ExprId)>; 2] = [None, None];
        let mut in_error = false;
        for (field, value, s) in entries {
            let Some(axis) = ["x", "y"].iter().position(|a| *a == field) else {
                let choices = vec!["x".to_string(), "y".to_string()];
                let suggestion = suggest(&field, choices.iter().map(String::as_str));
                self.report(Problem::UnknownField { base: "walls".into(), field, choices, suggestion }, s);
                in_error = true;
                continue;
            };
            match value {
                Value::Range(lo, hi) => {
                    let what = format!("a wall of `{cargo}`");
                    let lo = self.expect_param_expr(*lo, s, &what, Dim::LENGTH);
                    let hi = self.expect_param_expr(*hi, s, &what, Dim::LENGTH);
                    match (lo, hi) {
                        (Some(lo), Some(hi)) => ends[axis] = Some((lo, hi)),
                        _ => in_error = true,
                    }
                }
                Value::Error => in_error = true,
                other => {
                    self.type_mismatch("the walls along an axis", "a range `lo .. hi`", &other, s);
                    in_error = true;
                }
            }
        }
        match ends {
            [Some((x_lo, x_hi)), Some((y_lo, y_hi))] => Some([x_lo, x_hi, y_lo, y_hi]),
            _ if in_error => None,
            [x, _] => {
                let missing = if x.is_none() { "x" } else { "y" };
                self.report(Problem::MissingArgument { callee: "walls".into(), name: missing.into() }, span);
                None
            }
        }
    }

    /// A 3-D cargo's contacts on walls or a lid need its `walls` or `lid`; a settled one
    /// with floor friction holds its lateral load at one particle (docs/physics.md §8).
    /// (`given`: whether the block writes `walls` and `lid`, so that one in error is not also
    /// reported missing.)
    fn check_box(&mut self, c: usize, given: [bool; 2], span: Span) {
        let cargo = &self.cargos[c];
        let Space::ThreeD(interior) = &cargo.space else { return };
        let mut problems = Vec::new();
        for k in &cargo.contacts {
            let property = match k.surface {
                Surface::Walls if interior.walls.is_none() && !given[0] => "walls",
                Surface::Lid if interior.lid.is_none() && !given[1] => "lid",
                _ => continue,
            };
            problems.push(Problem::MissingBoxPlane {
                cargo: cargo.name.clone(),
                contact: k.name.clone(),
                property,
            });
        }
        let drop_under_lid = match (&cargo.start, interior.lid) {
            (Start::Drop(h), Some(lid)) => Some((*h, lid)),
            _ => None,
        };
        // A settled cargo held by friction stands on one floor particle (docs/physics.md §8):
        // how a static lateral load divides between several is not determined by the model.
        if matches!(cargo.start, Start::Settled) {
            let on_floor = |with_friction: bool| {
                let mut particles: Vec<usize> = cargo
                    .contacts
                    .iter()
                    .filter(|k| k.surface == Surface::Floor && (k.friction.is_some() || !with_friction))
                    .map(|k| k.particle)
                    .collect();
                particles.sort_unstable();
                particles.dedup();
                particles.len()
            };
            let (held, standing) = (on_floor(true), on_floor(false));
            if held > 0 && standing > 1 {
                problems
                    .push(Problem::SettledFrictionParticles { cargo: cargo.name.clone(), count: standing });
            }
        }
        for problem in problems {
            self.report(problem, span);
        }
        if let Some((h, lid)) = drop_under_lid {
            let room = self.pool.sub(lid, h, span);
            let what = format!("the room under the lid of `{}` above its drop height", self.cargos[c].name);
            self.constrain(room, Rule::NonNegative, &what, span);
        }
    }

    /// `start = drop(h) | settled | { particle = height, ... }`, `velocity = { ... }`; and
    /// on a modal structure, the `point` its contacts stand on.
    fn start(&mut self, c: usize, mut props: Props, span: Span) -> Start {
        let body_span = span;
        let point = props.take("point");
        self.contact_points(c, point, body_span);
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

    /// `point = "NAME"` (every contact of the cargo) or `point = { CONTACT = "NAME", ... }`:
    /// the contact points of the mount's modal structure its contacts stand on. Needed on a
    /// structure of several points (one point is taken by default), refused elsewhere.
    fn contact_points(&mut self, c: usize, point: Option<(Value, Span)>, span: Span) {
        let mount = self.cargos[c].mount;
        if self.unread_structures.contains(&mount) {
            return;
        }
        let names: Vec<String> = match self.mounts.get(mount).map(|m| &m.shelf) {
            Some(Shelf::Modal(structure)) => structure.points.iter().map(|(n, _)| n.clone()).collect(),
            _ => {
                if let Some((_, s)) = point {
                    let place = "a cargo whose mount has no modal `structure`";
                    self.report(Problem::NotAllowedHere { what: "`point`".into(), place }, s);
                }
                return;
            }
        };
        let mount_name = self.mounts[mount].name.clone();
        let n_contacts = self.cargos[c].contacts.len();
        // Per contact: not given (`None`), given but in error (reported, `Some(None)`), or the
        // point's index.
        let mut chosen: Vec<Option<Option<usize>>> = vec![None; n_contacts];
        let find = |this: &mut Self, found: &str, s: Span| -> Option<usize> {
            let index = names.iter().position(|n| n == found);
            if index.is_none() {
                let problem = Problem::UnknownPoint {
                    mount: mount_name.clone(),
                    what: "contact point",
                    found: found.to_string(),
                    choices: names.clone(),
                };
                this.report(problem, s);
            }
            index
        };
        match point {
            None if names.len() == 1 => chosen = vec![Some(Some(0)); n_contacts],
            None => {
                if self.cargos[c].contacts.iter().any(|k| k.surface == Surface::Floor) {
                    let cargo = self.cargos[c].name.clone();
                    let problem = Problem::MissingPoint {
                        cargo,
                        contacts: Vec::new(),
                        mount: mount_name,
                        choices: names,
                    };
                    self.report(problem, span);
                }
                return;
            }
            Some((Value::Str(name), s)) => {
                let index = find(self, &name, s);
                chosen = vec![Some(index); n_contacts];
            }
            Some((Value::Record(entries), s)) => {
                for (contact, value, es) in entries {
                    let Some(k) = self.cargos[c].contacts.iter().position(|k| k.name == contact) else {
                        let contacts: Vec<String> =
                            self.cargos[c].contacts.iter().map(|k| k.name.clone()).collect();
                        let suggestion = suggest(&contact, contacts.iter().map(String::as_str));
                        let base = self.cargos[c].name.clone();
                        self.report(
                            Problem::UnknownField { base, field: contact, choices: contacts, suggestion },
                            es,
                        );
                        continue;
                    };
                    let surface = self.cargos[c].contacts[k].surface;
                    if surface != Surface::Floor {
                        let problem = Problem::RigidPlanePoint {
                            cargo: self.cargos[c].name.clone(),
                            contact,
                            surface: if surface == Surface::Lid { "lid" } else { "walls" },
                        };
                        self.report(problem, es);
                        continue;
                    }
                    chosen[k] = Some(match value {
                        Value::Str(name) => find(self, &name, es),
                        Value::Error => None,
                        other => {
                            self.type_mismatch("a contact point", "a point name in quotes", &other, es);
                            None
                        }
                    });
                }
                let missing: Vec<String> = self.cargos[c]
                    .contacts
                    .iter()
                    .zip(&chosen)
                    .filter(|(k, p)| p.is_none() && k.surface == Surface::Floor)
                    .map(|(k, _)| k.name.clone())
                    .collect();
                if !missing.is_empty() {
                    let cargo = self.cargos[c].name.clone();
                    let problem =
                        Problem::MissingPoint { cargo, contacts: missing, mount: mount_name, choices: names };
                    self.report(problem, s);
                }
            }
            Some((Value::Error, _)) => return,
            Some((other, s)) => {
                self.type_mismatch(
                    "the contact point",
                    "a point name in quotes, or a record of them per contact",
                    &other,
                    s,
                );
                return;
            }
        }
        // Only the floor stands on the structure: a 3-D cargo's walls and lid are rigid.
        for (k, p) in self.cargos[c].contacts.iter_mut().zip(chosen) {
            k.point = if k.surface == Surface::Floor { p.flatten() } else { None };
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
}
