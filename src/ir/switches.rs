//! Where an output stops being smooth inside a step: the switching functions of the outputs.
//!
//! An output is followed between samples on the dense output through its rate
//! (`ir::derivative`), which assumes it is smooth over the step. Two kinds of operation break
//! that, and each has a function whose sign change marks the spot:
//!
//! - a **branch**: a comparison on a quantity that changes along the run (`if q > 20 mm`) flips
//!   and the output jumps; `ln`, `sqrt` and fractional powers leave their domain where their
//!   argument passes through zero. The switching function is the comparison's difference or
//!   the argument. A run splits the step there and takes the output on both sides.
//! - a **pole**: a division by, a negative power of, or the tangent of something that passes
//!   through zero (`1 N*m / gap`, `tan(q / 1 mm)`): the output is unbounded there. The
//!   switching function is each factor of the denominator, or the tangent's cosine. A run
//!   reports the output as not finite between its samples (W0702), where the pole is live.
//!
//! Only operations on time-varying quantities (states, inputs, time) count: the mode bits
//! change at events, where a step ends anyway.

use std::collections::HashMap;

use super::expr::{ExprId, ExprPool, Func1, Func2, Node};

/// What happens to an output where a switching function changes sign.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SwitchKind {
    /// The output jumps or leaves its domain (a branch changes).
    Branch,
    /// The output is unbounded (a pole).
    Pole,
}

/// One switching function.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Switch {
    /// The function whose sign change marks the spot.
    pub function: ExprId,
    /// What it marks.
    pub kind: SwitchKind,
    /// The operation it belongs to: the comparison, the division, the tangent.
    pub operation: ExprId,
}

/// The switching functions of the expressions `roots`, each once, built in `pool`.
pub fn collect(pool: &mut ExprPool, roots: &[ExprId]) -> Vec<Switch> {
    let mut varies = Varies::default();
    let mut nodes = Vec::new();
    let mut seen = std::collections::HashSet::new();
    let mut stack: Vec<ExprId> = roots.to_vec();
    while let Some(e) = stack.pop() {
        if !seen.insert(e) {
            continue;
        }
        match pool.node(e) {
            Node::Unary(_, a) => stack.push(a),
            Node::Binary(_, a, b) => stack.extend([a, b]),
            Node::Select(c, a, b) => stack.extend([c, a, b]),
            _ => continue,
        }
        nodes.push(e);
    }
    // In pool order, so the list does not depend on the traversal.
    nodes.sort();
    let mut switches: Vec<Switch> = Vec::new();
    let push = |switches: &mut Vec<Switch>, function: ExprId, kind: SwitchKind, operation: ExprId| {
        if !switches.iter().any(|s| s.function == function && s.kind == kind) {
            switches.push(Switch { function, kind, operation });
        }
    };
    for e in nodes {
        let span = pool.span(e);
        match pool.node(e) {
            Node::Binary(Func2::Lt | Func2::Le, a, b) if varies.of(pool, a) || varies.of(pool, b) => {
                let difference = pool.sub(a, b, span);
                push(&mut switches, difference, SwitchKind::Branch, e);
            }
            Node::Binary(Func2::Div, _, b) if varies.of(pool, b) => {
                for factor in zero_factors(pool, b) {
                    if varies.of(pool, factor) {
                        push(&mut switches, factor, SwitchKind::Pole, e);
                    }
                }
            }
            Node::Binary(Func2::Pow, a, b) if varies.of(pool, a) => {
                let kind = match pool.as_const(b) {
                    Some(x) if x >= 0.0 && x.fract() == 0.0 => continue,
                    Some(x) if x < 0.0 => SwitchKind::Pole,
                    _ => SwitchKind::Branch,
                };
                for factor in zero_factors(pool, a) {
                    if varies.of(pool, factor) {
                        push(&mut switches, factor, kind, e);
                    }
                }
            }
            Node::Unary(Func1::Ln | Func1::Sqrt, a) if varies.of(pool, a) => {
                push(&mut switches, a, SwitchKind::Branch, e);
            }
            Node::Unary(Func1::Tan, a) if varies.of(pool, a) => {
                let cosine = pool.unary(Func1::Cos, a, span);
                push(&mut switches, cosine, SwitchKind::Pole, e);
            }
            _ => {}
        }
    }
    switches
}

/// The factors whose zeros are the zeros of `e`: a product's factors, a power's base, the
/// operand of a negation or an absolute value, recursively; else `e` itself. So `1 / gap^2`,
/// whose denominator touches zero without changing sign, has the switching function `gap`.
fn zero_factors(pool: &ExprPool, e: ExprId) -> Vec<ExprId> {
    let mut factors = Vec::new();
    let mut stack = vec![e];
    while let Some(x) = stack.pop() {
        match pool.node(x) {
            Node::Binary(Func2::Mul, a, b) => stack.extend([a, b]),
            Node::Binary(Func2::Pow, a, b) if pool.as_const(b).is_some_and(|p| p > 0.0) => stack.push(a),
            Node::Unary(Func1::Neg | Func1::Abs, a) => stack.push(a),
            _ => {
                if !factors.contains(&x) {
                    factors.push(x);
                }
            }
        }
    }
    factors
}

/// Whether expressions change inside a step (depend on a state, an input or the time),
/// memoised.
#[derive(Default)]
struct Varies {
    memo: HashMap<ExprId, bool>,
}

impl Varies {
    fn of(&mut self, pool: &ExprPool, e: ExprId) -> bool {
        if let Some(&v) = self.memo.get(&e) {
            return v;
        }
        let v =
            !pool.depends_only_on(e, |leaf| matches!(leaf, Node::Param(_) | Node::Mode(_) | Node::Signal(_)));
        self.memo.insert(e, v);
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diag::Span;

    fn pool_with_state() -> (ExprPool, ExprId, ExprId) {
        let mut pool = ExprPool::new();
        let q = pool.leaf(Node::State(0), Span::default());
        let k = pool.leaf(Node::Param(0), Span::default());
        (pool, q, k)
    }

    #[test]
    fn a_comparison_on_a_state_is_a_branch_with_its_difference() {
        let (mut pool, q, k) = pool_with_state();
        let s = Span::default();
        let c = pool.binary(Func2::Lt, k, q, s);
        let zero = pool.constant(0.0, s);
        let out = pool.select(c, zero, q, s);
        let switches = collect(&mut pool, &[out]);
        assert_eq!(switches.len(), 1);
        assert_eq!(switches[0].kind, SwitchKind::Branch);
        assert_eq!(switches[0].operation, c);
        // k − q: zero where q = k.
        let mut memo = HashMap::new();
        let v = pool.eval_with(switches[0].function, &mut memo, &mut |n| match n {
            Node::State(0) => Some(3.0),
            Node::Param(0) => Some(3.0),
            _ => None,
        });
        assert_eq!(v, Some(0.0));
    }

    #[test]
    fn a_denominator_is_a_pole_by_its_factors_and_a_tangent_by_its_cosine() {
        let (mut pool, q, k) = pool_with_state();
        let s = Span::default();
        let two = pool.constant(2.0, s);
        let squared = pool.binary(Func2::Pow, q, two, s);
        let denominator = pool.mul(k, squared, s);
        let ratio = pool.div(k, denominator, s);
        let tangent = pool.unary(Func1::Tan, q, s);
        let out = pool.add(ratio, tangent, s);
        let switches = collect(&mut pool, &[out]);
        let poles: Vec<_> = switches.iter().filter(|w| w.kind == SwitchKind::Pole).collect();
        assert_eq!(poles.len(), 2, "{switches:?}");
        assert!(poles.iter().any(|w| w.function == q && w.operation == ratio));
        let cosine = pool.unary(Func1::Cos, q, s);
        assert!(poles.iter().any(|w| w.function == cosine && w.operation == tangent));
    }

    #[test]
    fn operations_on_parameters_and_modes_do_not_switch() {
        let (mut pool, q, k) = pool_with_state();
        let s = Span::default();
        let bit = pool.leaf(Node::Mode(0), s);
        let c = pool.binary(Func2::Lt, k, bit, s);
        let ratio = pool.div(q, k, s);
        let root = pool.unary(Func1::Sqrt, k, s);
        let two = pool.constant(2.0, s);
        let square = pool.binary(Func2::Pow, q, two, s);
        let a = pool.select(c, ratio, root, s);
        let out = pool.add(a, square, s);
        assert!(collect(&mut pool, &[out]).is_empty());
    }
}
