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

use crate::expr::{ExprId, ExprPool, Func1, Func2, Node};

/// What happens to an output where a switching function changes sign.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SwitchKind {
    /// The output jumps or leaves its domain (a branch changes).
    Branch,
    /// The output is unbounded (a pole).
    Pole,
}

/// One switching function.
#[derive(Debug, Clone, PartialEq)]
pub struct Switch {
    /// The function whose sign change (or, for a pole, whose zero) marks the spot.
    pub function: ExprId,
    /// What it marks.
    pub kind: SwitchKind,
    /// The operations it belongs to, in pool order: the comparisons, the divisions, the
    /// tangents (one function may serve several, in several outputs).
    pub operations: Vec<ExprId>,
    /// Whether the function may turn many times inside one step ([`curved`]), so that the
    /// run must cut steps finer to find its sign changes.
    pub curved: bool,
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
    let push =
        |switches: &mut Vec<Switch>, function: ExprId, kind: SwitchKind, operation: ExprId| match switches
            .iter_mut()
            .find(|s| s.function == function && s.kind == kind)
        {
            Some(s) => s.operations.push(operation),
            None => switches.push(Switch { function, kind, operations: vec![operation], curved: false }),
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
            // ln is unbounded where its argument reaches zero (and not defined past it).
            Node::Unary(Func1::Ln, a) if varies.of(pool, a) => {
                for factor in zero_factors(pool, a) {
                    if varies.of(pool, factor) {
                        push(&mut switches, factor, SwitchKind::Pole, e);
                    }
                }
            }
            Node::Unary(Func1::Sqrt, a) if varies.of(pool, a) => {
                push(&mut switches, a, SwitchKind::Branch, e);
            }
            Node::Unary(Func1::Tan, a) if varies.of(pool, a) => {
                let cosine = pool.unary(Func1::Cos, a, span);
                push(&mut switches, cosine, SwitchKind::Pole, e);
            }
            _ => {}
        }
    }
    let mut degree = Degree::default();
    for s in &mut switches {
        s.curved = degree.curved(pool, s.function);
    }
    switches
}

/// Whether an expression may turn many times inside one step: not a polynomial of degree 2
/// or less in the states, inputs and time (an `if`, `min`, `max` or `abs` counts as its
/// branches, whose changes are located on their own). The integrator's steps resolve the
/// states; such a polynomial of them has no more turns in a step than the cubic test finds,
/// but `sin(200 q)` or `1 / q` can have any number, and the run cuts their steps finer.
#[derive(Default)]
pub struct Degree {
    memo: HashMap<ExprId, u32>,
}

/// The degree of an expression that is no polynomial.
const NOT_POLYNOMIAL: u32 = u32::MAX;

impl Degree {
    /// Whether `e` is curved (see [`Degree`]).
    pub fn curved(&mut self, pool: &ExprPool, e: ExprId) -> bool {
        self.of(pool, e) > 2
    }

    /// The degree of `e` in the states, inputs and time ([`NOT_POLYNOMIAL`] if it is none).
    fn of(&mut self, pool: &ExprPool, root: ExprId) -> u32 {
        pool.fold(root, &mut self.memo, |node, d| {
            let constant = |i: usize| d[i] == 0;
            match node {
                Node::Const(_) | Node::Param(_) | Node::Mode(_) | Node::Signal(_) => 0,
                Node::State(_) | Node::Input(_) | Node::Time => 1,
                Node::Unary(Func1::Neg | Func1::Abs, _) => d[0],
                Node::Unary(Func1::Not, _) => 0,
                Node::Unary(..) => {
                    if constant(0) {
                        0
                    } else {
                        NOT_POLYNOMIAL
                    }
                }
                Node::Binary(Func2::Add | Func2::Sub | Func2::Min | Func2::Max, _, _) => d[0].max(d[1]),
                Node::Binary(Func2::Mul, _, _) => d[0].saturating_add(d[1]),
                Node::Binary(Func2::Div, _, _) => {
                    if constant(1) {
                        d[0]
                    } else {
                        NOT_POLYNOMIAL
                    }
                }
                Node::Binary(Func2::Pow, _, b) => match pool.as_const(b) {
                    Some(x) if x >= 0.0 && x.fract() == 0.0 && x <= 64.0 => d[0].saturating_mul(x as u32),
                    _ if constant(0) && constant(1) => 0,
                    _ => NOT_POLYNOMIAL,
                },
                // Piecewise constant: their changes are the branches' switching functions.
                Node::Binary(Func2::Lt | Func2::Le | Func2::Eq | Func2::Ne, _, _) => 0,
                // The branches (operands 1 and 2; the condition is operand 0).
                Node::Select(..) => d[1].max(d[2]),
            }
        })
    }
}

/// The factors whose zeros are the zeros of `e`: a product's factors, a quotient's
/// numerator, a positive power's base, the operand of a negation, an absolute value or a
/// square root, recursively; else `e` itself. So `1 / gap^2` and `1 / sqrt(abs(gap))`,
/// whose denominators touch zero without changing sign, have the switching function `gap`.
/// (A denominator that touches zero otherwise, `1 - sin(x)`, is found by the run at the
/// function's extremum.)
fn zero_factors(pool: &ExprPool, e: ExprId) -> Vec<ExprId> {
    let mut factors = Vec::new();
    let mut stack = vec![e];
    while let Some(x) = stack.pop() {
        match pool.node(x) {
            Node::Binary(Func2::Mul, a, b) => stack.extend([a, b]),
            Node::Binary(Func2::Pow, a, b) if pool.as_const(b).is_some_and(|p| p > 0.0) => stack.push(a),
            Node::Binary(Func2::Div, a, _) => stack.push(a),
            Node::Unary(Func1::Neg | Func1::Abs | Func1::Sqrt, a) => stack.push(a),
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
/// memoised per node, so that a walk never revisits what an earlier one saw.
#[derive(Default)]
struct Varies {
    memo: HashMap<ExprId, bool>,
}

impl Varies {
    fn of(&mut self, pool: &ExprPool, root: ExprId) -> bool {
        pool.fold(root, &mut self.memo, |node, operands| {
            matches!(node, Node::State(_) | Node::Input(_) | Node::Time) || operands.iter().any(|&v| v)
        })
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
        assert_eq!(switches[0].operations, [c]);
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
        assert!(poles.iter().any(|w| w.function == q && w.operations == [ratio]));
        let cosine = pool.unary(Func1::Cos, q, s);
        assert!(poles.iter().any(|w| w.function == cosine && w.operations == [tangent]));
    }

    #[test]
    fn products_of_two_states_are_smooth_and_functions_of_them_curved() {
        let (mut pool, q, k) = pool_with_state();
        let s = Span::default();
        let v = pool.leaf(Node::State(1), s);
        let mut degree = Degree::default();
        let product = pool.mul(q, v, s);
        let scaled = pool.mul(k, product, s);
        let clipped = pool.binary(Func2::Max, scaled, k, s);
        assert!(!degree.curved(&pool, clipped));
        let cubic = pool.mul(product, q, s);
        assert!(degree.curved(&pool, cubic));
        let sine = pool.unary(Func1::Sin, q, s);
        assert!(degree.curved(&pool, sine));
        let ratio = pool.div(k, q, s);
        assert!(degree.curved(&pool, ratio));
        let constant = pool.unary(Func1::Sin, k, s);
        assert!(!degree.curved(&pool, constant));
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
