//! Mounts: where a shelf sits on its vehicle (position, normal, shelf axis) and the shelf
//! itself, rigid or flexible.

use crate::diag::{Problem, Span};
use crate::expr::{ExprId, Func1, Func2};
use crate::sema::Checker;
use crate::sema::eval::Scope;
use crate::sema::scenario::*;
use crate::sema::value::Value;
use crate::syntax::ast;
use crate::units::Dim;

impl Checker<'_> {
    pub(super) fn mount(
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
}
