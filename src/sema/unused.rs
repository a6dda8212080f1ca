//! Parameters that nothing refers to (W0603): a top-level `param`, or a parameter of a
//! `model` or `material`, whose name appears in no expression where it is visible.
//!
//! This is a syntactic pass over the file being checked: a parameter counts as used when
//! its name is written as a name anywhere in its scope (the whole file for a top-level
//! `param`, the definition's body and the other parameters' defaults for a model's or a
//! material's). A `let` or loop variable that shadows a parameter therefore still counts
//! as a use of it: the pass may miss an unused parameter, but never warns about a used
//! one. Named arguments (`sand_bag(total = ...)`) and property names are not references.

use std::collections::HashSet;

use crate::diag::Span;
use crate::syntax::ast::{
    Arg, Block, Element, ElementKind, Endpoint, Expr, ExprKind, File, ItemKind, ParamDecl,
};

/// The parameters of `file` that nothing refers to, as (name, span of the declaration),
/// in source order.
pub(super) fn unused_parameters(file: &File) -> Vec<(String, Span)> {
    let mut unused = Vec::new();
    // Top-level parameters are visible in every top-level item, wherever it stands (models
    // and materials see only their own parameters).
    let mut file_names = Names::default();
    for item in &file.items {
        match &item.kind {
            ItemKind::Param { value, .. } | ItemKind::Output { value, .. } => file_names.expr(value),
            ItemKind::Vehicle { body, .. } | ItemKind::Mount { body, .. } => file_names.block(body),
            ItemKind::Cargo { args, body, .. } => {
                file_names.args(args);
                file_names.block(body);
            }
            ItemKind::Simulate { body } | ItemKind::Fatigue { body, .. } => file_names.block(body),
            ItemKind::Use { .. } | ItemKind::Model(_) | ItemKind::Material(_) => {}
        }
    }
    // A name declared twice is an error of its own (E0202); which of the two a use meant
    // is not this pass's to say.
    // Counted once, in a map: counting by a scan per parameter made a file of many
    // parameters take quadratic time.
    let mut declared: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    for item in &file.items {
        if let ItemKind::Param { name, .. } = &item.kind {
            *declared.entry(name.name.as_str()).or_default() += 1;
        }
    }
    let declared_once = |name: &str| declared.get(name) == Some(&1);
    for item in &file.items {
        match &item.kind {
            ItemKind::Param { name, .. } if !declared_once(&name.name) => {}
            ItemKind::Param { name, value } => {
                // A parameter's own value does not use it.
                let mut own = Names::default();
                own.expr(value);
                let elsewhere = file_names.count(&name.name) > own.count(&name.name);
                if !elsewhere {
                    unused.push((name.name.clone(), name.span));
                }
            }
            ItemKind::Model(model) => {
                let mut names = Names::default();
                names.defaults(&model.params);
                names.elements(&model.body);
                unused.extend(names.unused(&model.params));
            }
            ItemKind::Material(material) => {
                let mut names = Names::default();
                names.defaults(&material.params);
                names.block(&material.body);
                unused.extend(names.unused(&material.params));
            }
            _ => {}
        }
    }
    unused.sort_by_key(|(_, span)| span.range().start);
    unused
}

/// The names written in some expressions, with how often each appears.
#[derive(Default)]
struct Names {
    seen: Vec<String>,
}

impl Names {
    fn count(&self, name: &str) -> usize {
        self.seen.iter().filter(|n| *n == name).count()
    }

    /// The declared parameters not among the names.
    fn unused(&self, params: &[ParamDecl]) -> Vec<(String, Span)> {
        let seen: HashSet<&str> = self.seen.iter().map(String::as_str).collect();
        let declared_once = |name: &str| params.iter().filter(|p| p.name.name == name).count() == 1;
        params
            .iter()
            .filter(|p| !seen.contains(p.name.name.as_str()) && declared_once(&p.name.name))
            .map(|p| (p.name.name.clone(), p.name.span))
            .collect()
    }

    fn defaults(&mut self, params: &[ParamDecl]) {
        for default in params.iter().filter_map(|p| p.default.as_ref()) {
            self.expr(default);
        }
    }

    fn args(&mut self, args: &[Arg]) {
        for arg in args {
            self.expr(&arg.value);
        }
    }

    fn block(&mut self, block: &Block) {
        for property in &block.properties {
            self.expr(&property.value);
        }
        for case in &block.cases {
            self.block(&case.body);
        }
    }

    fn endpoint(&mut self, endpoint: &Endpoint) {
        self.seen.push(endpoint.name.name.clone());
        if let Some(index) = &endpoint.index {
            self.expr(index);
        }
    }

    fn elements(&mut self, elements: &[Element]) {
        for element in elements {
            match &element.kind {
                ElementKind::Particle { len, body, .. } => {
                    if let Some(len) = len {
                        self.expr(len);
                    }
                    self.block(body);
                }
                ElementKind::Spring { a, b, body } | ElementKind::Damper { a, b, body } => {
                    self.endpoint(a);
                    self.endpoint(b);
                    self.block(body);
                }
                ElementKind::Contact { index, particle, body, .. } => {
                    if let Some(index) = index {
                        self.expr(index);
                    }
                    self.endpoint(particle);
                    self.block(body);
                }
                ElementKind::Output { value, .. } | ElementKind::Let { value, .. } => self.expr(value),
                ElementKind::For { lo, hi, body, .. } => {
                    self.expr(lo);
                    self.expr(hi);
                    self.elements(body);
                }
            }
        }
    }

    /// Every name in `expr` (the parser bounds its depth, so recursion is safe).
    fn expr(&mut self, expr: &Expr) {
        match &expr.kind {
            ExprKind::Number(_) | ExprKind::Str(_) | ExprKind::Error => {}
            ExprKind::Name(name) => self.seen.push(name.clone()),
            ExprKind::Quantity { value, .. } => self.expr(value),
            ExprKind::Vector(items) => {
                for item in items {
                    self.expr(item);
                }
            }
            ExprKind::Field { base, .. } | ExprKind::Neg(base) => self.expr(base),
            ExprKind::Index { base, index } => {
                self.expr(base);
                self.expr(index);
            }
            ExprKind::Call { args, .. } => self.args(args),
            ExprKind::Binary { left, right, .. } => {
                self.expr(left);
                self.expr(right);
            }
            ExprKind::If { cond, then, otherwise } => {
                self.expr(cond);
                self.expr(then);
                self.expr(otherwise);
            }
            ExprKind::Range { lo, hi } => {
                self.expr(lo);
                self.expr(hi);
            }
            ExprKind::Record(properties) => {
                for property in properties {
                    self.expr(&property.value);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diag::{Diagnostics, SourceMap};

    fn unused_in(text: &str) -> Vec<String> {
        let mut sources = SourceMap::new();
        let file = sources.add("test.stow", text);
        let mut diags = Diagnostics::new();
        let ast = crate::syntax::parse_file(file, text, &mut diags);
        assert!(diags.into_vec().is_empty(), "{text}");
        unused_parameters(&ast).into_iter().map(|(name, _)| name).collect()
    }

    #[test]
    fn a_name_written_where_the_parameter_is_visible_is_a_use() {
        let text = "param a = 1 m\nparam b = 2 * a\nparam c = 3 s\n\
            model m(x = 1 kg, y = 2, n = 3) {\n    particle p[n] { mass = x }\n    \
            contact f: p[0] on shelf { stiffness = 1 N/m }\n}\n\
            cargo q = m(x = 2 kg) in tray { start = drop(b) }\n";
        // `a` is used by `b`, `b` by the cargo; `c` by nothing. `x` and `n` by the body; the
        // argument name `x =` of the cargo uses nothing.
        assert_eq!(unused_in(text), ["c", "y"]);
    }

    #[test]
    fn top_level_parameters_are_not_visible_in_models() {
        let text =
            "param k = 1 N/m\nmodel m(mass = 1 kg) {\n    let s = k\n    particle p { mass = mass }\n}\n";
        assert_eq!(unused_in(text), ["k"]);
    }

    #[test]
    fn duplicates_are_left_to_their_error() {
        assert_eq!(unused_in("param a = 1 m\nparam a = 2 m\n"), Vec::<String>::new());
    }
}
