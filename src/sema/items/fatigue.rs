//! `fatigue` blocks: the method and its options, the material, the stress expression (per
//! hot spot, with `load` bound), the hot-spot table of unit stresses, the repeats, residue,
//! Miner sum and safety factor.

use crate::diag::{Problem, Span, suggest};
use crate::sema::Checker;
use crate::sema::eval::Scope;
use crate::sema::scenario::*;
use crate::sema::value::{CallArg, Ref, Value};
use crate::syntax::ast;
use crate::units::Dim;

impl Checker<'_> {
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

    pub(super) fn fatigue_block(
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
            Some((v, s)) => self.material_value(v, s),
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
        // Hot spots: one unit-stress record per location, bound as `unit` in the stress; or
        // a modal structure's hot spots, whose stresses `box.structure.stress` gives.
        let hotspots = match props.take("hotspots") {
            None => Some(None),
            Some((v, s)) => self.hotspots(v, s).map(Some),
        };
        let every_case_has_stress = !body.cases.is_empty()
            && body.cases.iter().all(|c| c.body.properties.iter().any(|p| p.name.name == "stress"));
        if stress_ast.is_none() && !every_case_has_stress {
            self.missing_property(&props, "fatigue block", "stress");
            return None;
        }
        let repeats = repeats?;
        // Without its locations the stress cannot be evaluated per location.
        let hotspots = hotspots?;
        let (locations, units): (Vec<String>, Vec<Option<Value>>) = match hotspots {
            None => (vec![String::new()], vec![None]),
            Some(rows) => rows.into_iter().unzip(),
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
            // A case's own `stress` (evaluated per location like the block's) replaces the
            // block's; its `load` is then optional.
            let case_stress = case_body
                .and_then(|b| b.properties.iter().find(|p| p.name.name == "stress"))
                .map(|p| p.value.clone());
            if let Some(b) = case_body {
                let load_only = ast::Block {
                    properties: b.properties.iter().filter(|p| p.name.name != "stress").cloned().collect(),
                    cases: Vec::new(),
                    span: b.span,
                };
                let mut cp = self.props(scope, &load_only, "case", &["load", "stress"]);
                match cp.take("load") {
                    Some((v, _)) => {
                        inner.bind("load", v);
                    }
                    None => {
                        if case_stress.is_none() {
                            self.missing_property(&cp, "case", "load");
                        }
                        // Bound all the same, so the stress does not report `load` again.
                        inner.bind("load", Value::Error);
                    }
                }
            }
            let Some(stress_ast) = case_stress.as_ref().or(stress_ast.as_ref()) else { continue };
            self.current_scope_names.push("load".into());
            let mut stresses = Vec::with_capacity(units.len());
            for (unit, location) in units.iter().zip(&locations) {
                inner.push();
                if let Some(record) = unit {
                    inner.bind("unit", record.clone());
                    self.current_scope_names.push("unit".into());
                }
                let mut stress = self.eval(&inner, stress_ast);
                if unit.is_some() {
                    self.current_scope_names.pop();
                }
                inner.pop();
                // `box.structure.stress`: each location's own hot spot.
                if let Value::Ref(Ref::StructureStresses(m)) = stress {
                    stress = if location.is_empty() {
                        self.report(
                            Problem::TypeMismatch {
                                context: "the stress of a fatigue block without hot spots".into(),
                                expected: "one stress, such as `box.structure.stress.bolt_hole` (or `hotspots = box.structure` for every hot spot)",
                                found: "every hot spot's stress",
                            },
                            stress_ast.span,
                        );
                        Value::Error
                    } else {
                        self.structure_stress(m, location, stress_ast.span, stress_ast.span)
                    };
                }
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
            // One and the same stress at every location, not written with the location's
            // `unit` record: the stress ignores its location (a structure's hot spots always
            // differ), and each location would be reported under a name that is not its own. A
            // stress that reads `unit` may come out equal where the fields it reads are.
            if stresses.len() > 1
                && stresses.iter().all(|&e| e == stresses[0])
                && !mentions(stress_ast, "unit")
            {
                let problem =
                    Problem::SameStressEverywhere { case: case_name.clone(), locations: stresses.len() };
                self.report(problem, stress_ast.span);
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
    /// location. `hotspots = box.structure`: the hot spots of a modal structure, with no
    /// `unit` record (their stresses are `box.structure.stress`).
    fn hotspots(&mut self, v: Value, span: Span) -> Option<Vec<(String, Option<Value>)>> {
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
            Value::Ref(Ref::Structure(m)) => {
                let names: Vec<String> =
                    self.mount_structure(m).map(|s| s.hotspots.iter().map(|(n, _)| n.clone()).collect())?;
                if names.is_empty() {
                    let mount = self.mounts[m].name.clone();
                    let file = self.mount_structure(m).map(|s| s.file.clone()).unwrap_or_default();
                    self.report(
                        Problem::DataFile {
                            path: file,
                            message: format!(
                                "the modal structure of `{mount}` has no hot spots (`stress:NAME` columns)"
                            ),
                        },
                        span,
                    );
                    return None;
                }
                return Some(names.into_iter().map(|n| (n, None)).collect());
            }
            Value::Error => return None,
            other => {
                self.type_mismatch(
                    "the hot spots",
                    "`table(\"file.csv\")` or a modal structure (`box.structure`)",
                    &other,
                    span,
                );
                return None;
            }
        };
        let bytes = self.data_file(&written, span)?;
        match crate::sema::hotspots::parse(&bytes, &written) {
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
                        (row.location, Some(Value::Record(fields)))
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
}

/// Whether expression `e` names `name` anywhere (iteratively: expressions may be deep).
fn mentions(e: &ast::Expr, name: &str) -> bool {
    use ast::ExprKind as K;
    let mut stack = vec![e];
    while let Some(e) = stack.pop() {
        match &e.kind {
            K::Name(n) if n == name => return true,
            K::Number(_) | K::Str(_) | K::Name(_) | K::Error => {}
            K::Quantity { value, .. } => stack.push(value),
            K::Vector(items) => stack.extend(items),
            K::Field { base, .. } | K::Neg(base) => stack.push(base),
            K::Index { base, index } => stack.extend([&**base, &**index]),
            K::Call { args, .. } => stack.extend(args.iter().map(|a| &a.value)),
            K::Binary { left, right, .. } => stack.extend([&**left, &**right]),
            K::If { cond, then, otherwise } => stack.extend([&**cond, &**then, &**otherwise]),
            K::Range { lo, hi } => stack.extend([&**lo, &**hi]),
            K::Record(properties) => stack.extend(properties.iter().map(|p| &p.value)),
        }
    }
    false
}
