//! Materials: a `material` definition instantiated with its arguments (as a property value
//! or checked on its own), and the signs its properties must have.

use crate::diag::{Diagnostic, Problem, Span, suggest};
use crate::expr::ExprId;
use crate::sema::Checker;
use crate::sema::eval::Scope;
use crate::sema::scenario::*;
use crate::sema::value::{CallArg, Value};
use crate::syntax::ast;
use crate::units::Dim;

impl Checker<'_> {
    /// `material = steel_uml(uts = 300 MPa)` or a material name.
    pub(in crate::sema) fn material_value(&mut self, v: Value, span: Span) -> Option<MaterialDef> {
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
        let Some(def) = self.materials.get(&name).cloned() else {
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
        self.instantiate_material(&def, args, span, false, &written)
    }

    /// Evaluates a material's properties with its arguments bound.
    pub(super) fn instantiate_material(
        &mut self,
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
