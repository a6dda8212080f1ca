//! The time derivative of an expression along the solution, built in the same pool by the
//! chain rule (forward mode over the DAG).
//!
//! Along a run, `d/dt e(t, y, u, p, mode) = ∂e/∂t + Σ ∂e/∂y_i · ẏ_i + Σ ∂e/∂u_j · u̇_j`, with
//! `ẏ_i` the right-hand side (its expression is substituted, so the derivative is again a
//! function of `(t, y, u, p, mode)`), `u̇_j` the slope of input channel `j` (a new input,
//! packed after the inputs: `Input(n_inputs + j)`), and parameters and mode bits constant (the
//! mode is constant between events). The run uses the derivatives of the outputs to find
//! their extrema between samples (docs/physics.md §9).
//!
//! Non-smooth functions get the derivative of the branch they take: `|x|`, `min`, `max` and
//! `select` are piecewise smooth, and comparisons are piecewise constant (derivative 0).

use std::collections::HashMap;

use crate::diag::Span;
use crate::expr::{ExprId, ExprPool, Func1, Func2, Node};

/// What a forward-mode derivative makes of the leaves: the derivative of each leaf node
/// (`zero` is the pool's constant 0, for the leaves that are constant).
pub trait LeafRule {
    /// The derivative of `leaf` (a node with no operands), built in `pool`.
    fn leaf(&self, pool: &mut ExprPool, leaf: Node, span: Span, zero: ExprId) -> ExprId;
}

/// The leaves along the solution: `ẏ_i = rhs_i`, `u̇_j = Input(n_inputs + j)`, `ṫ = 1`.
pub struct AlongSolution<'a> {
    rhs: &'a [ExprId],
    n_inputs: u32,
}

impl LeafRule for AlongSolution<'_> {
    fn leaf(&self, pool: &mut ExprPool, leaf: Node, span: Span, zero: ExprId) -> ExprId {
        match leaf {
            Node::Time => pool.constant(1.0, span),
            Node::Input(j) => pool.leaf(Node::Input(self.n_inputs + j), span),
            Node::State(i) => self.rhs[i as usize],
            // Constants, parameters and mode bits; a leftover signal (resolved before
            // lowering ends) is a constant as far as the run can tell.
            _ => zero,
        }
    }
}

/// Forward-mode differentiation over the DAG with the chain rules below and a [`LeafRule`],
/// sharing the derivatives of common subexpressions (memoised until [`Forward::clear`]).
pub struct Forward<L> {
    leaves: L,
    memo: HashMap<ExprId, ExprId>,
    /// Whether a binary node whose operands both have the derivative 0 has the derivative 0
    /// (`(a/b)' = (0 − (a/b)·0)/b` is then the constant 0, not `0/b`). The time derivative
    /// keeps the plain rules, so its expressions stay as they are.
    exact_zeros: bool,
}

/// Builds time derivatives in a pool, sharing the derivatives of common subexpressions.
pub struct TimeDerivative<'a>(Forward<AlongSolution<'a>>);

impl<'a> TimeDerivative<'a> {
    /// Derivatives with `ẏ = rhs` and the slopes of `n_inputs` inputs after them.
    pub fn new(rhs: &'a [ExprId], n_inputs: usize) -> TimeDerivative<'a> {
        TimeDerivative(Forward::new(AlongSolution { rhs, n_inputs: n_inputs as u32 }, false))
    }

    /// `d/dt` of `root`. Iterative (explicit stack), so deep expressions cannot overflow the
    /// native stack. Signals must have been resolved.
    pub fn of(&mut self, pool: &mut ExprPool, root: ExprId) -> ExprId {
        self.0.of(pool, root, |_| false)
    }
}

impl<L: LeafRule> Forward<L> {
    /// A differentiation with the leaf rule `leaves`; `exact_zeros` as the field says.
    pub fn new(leaves: L, exact_zeros: bool) -> Forward<L> {
        Forward { leaves, memo: HashMap::new(), exact_zeros }
    }

    /// Forgets the derivatives built so far and takes a new leaf rule.
    pub fn restart(&mut self, leaves: L) {
        self.leaves = leaves;
        self.memo.clear();
    }

    /// The derivative of `root`, where a node for which `constant` holds is taken to have
    /// the derivative 0 without being looked into (the caller knows it does not depend on
    /// what is differentiated for). Iterative (explicit stack), so deep expressions cannot
    /// overflow the native stack.
    pub fn of(&mut self, pool: &mut ExprPool, root: ExprId, constant: impl Fn(ExprId) -> bool) -> ExprId {
        let mut stack = vec![(root, false)];
        while let Some((e, expanded)) = stack.pop() {
            if self.memo.contains_key(&e) {
                continue;
            }
            if constant(e) {
                let zero = pool.constant(0.0, pool.span(e));
                self.memo.insert(e, zero);
                continue;
            }
            let node = pool.node(e);
            if !expanded {
                let children: &[ExprId] = &match node {
                    Node::Unary(_, a) => vec![a],
                    Node::Binary(_, a, b) => vec![a, b],
                    Node::Select(_, a, b) => vec![a, b],
                    _ => vec![],
                };
                stack.push((e, true));
                stack.extend(children.iter().filter(|c| !self.memo.contains_key(c)).map(|&c| (c, false)));
                continue;
            }
            let d = self.rule(pool, e, node);
            self.memo.insert(e, d);
        }
        self.memo[&root]
    }

    /// The derivative of one node, its operands' derivatives known.
    fn rule(&self, pool: &mut ExprPool, e: ExprId, node: Node) -> ExprId {
        let span = pool.span(e);
        let d = |x: ExprId| -> ExprId { *self.memo.get(&x).expect("operands first") };
        let zero = pool.constant(0.0, span);
        match node {
            Node::Const(_) => zero,
            Node::Time
            | Node::Param(_)
            | Node::Input(_)
            | Node::State(_)
            | Node::Mode(_)
            | Node::Signal(_) => self.leaves.leaf(pool, node, span, zero),
            Node::Unary(f, a) => {
                let da = d(a);
                if da == zero {
                    return zero;
                }
                match f {
                    Func1::Neg => pool.neg(da, span),
                    Func1::Abs => {
                        let negative = pool.binary(Func2::Lt, a, zero, span);
                        let minus = pool.neg(da, span);
                        pool.select(negative, minus, da, span)
                    }
                    Func1::Sqrt => {
                        let two = pool.constant(2.0, span);
                        let twice = pool.mul(two, e, span);
                        pool.div(da, twice, span)
                    }
                    Func1::Exp => pool.mul(e, da, span),
                    Func1::Ln => pool.div(da, a, span),
                    Func1::Sin => {
                        let cos = pool.unary(Func1::Cos, a, span);
                        pool.mul(cos, da, span)
                    }
                    Func1::Cos => {
                        let sin = pool.unary(Func1::Sin, a, span);
                        let minus = pool.neg(sin, span);
                        pool.mul(minus, da, span)
                    }
                    Func1::Tan => {
                        let one = pool.constant(1.0, span);
                        let square = pool.mul(e, e, span);
                        let sec2 = pool.add(one, square, span);
                        pool.mul(sec2, da, span)
                    }
                    Func1::Not => zero,
                }
            }
            Node::Binary(f, a, b) => {
                let (da, db) = (d(a), d(b));
                if self.exact_zeros && da == zero && db == zero {
                    return zero;
                }
                match f {
                    Func2::Add => pool.add(da, db, span),
                    Func2::Sub => pool.sub(da, db, span),
                    Func2::Mul => {
                        let l = pool.mul(da, b, span);
                        let r = pool.mul(a, db, span);
                        pool.add(l, r, span)
                    }
                    Func2::Div => {
                        // (a/b)' = (a' − (a/b) b') / b
                        let q_db = pool.mul(e, db, span);
                        let num = pool.sub(da, q_db, span);
                        pool.div(num, b, span)
                    }
                    Func2::Pow => match pool.as_const(b) {
                        // (a^n)' = n a^(n−1) a'
                        Some(n) => {
                            if da == zero {
                                return zero;
                            }
                            let exponent = pool.constant(n - 1.0, span);
                            let lower = pool.binary(Func2::Pow, a, exponent, span);
                            let factor = pool.constant(n, span);
                            let scaled = pool.mul(factor, lower, span);
                            pool.mul(scaled, da, span)
                        }
                        // (a^b)' = a^b (b' ln a + b a'/a)
                        None => {
                            let ln = pool.unary(Func1::Ln, a, span);
                            let l = pool.mul(db, ln, span);
                            let ratio = pool.div(da, a, span);
                            let r = pool.mul(b, ratio, span);
                            let sum = pool.add(l, r, span);
                            pool.mul(e, sum, span)
                        }
                    },
                    // `min(a, b)` is `b` where `b < a`, else `a` (see `expr::min`); `max`
                    // likewise.
                    Func2::Min => {
                        let takes_b = pool.binary(Func2::Lt, b, a, span);
                        pool.select(takes_b, db, da, span)
                    }
                    Func2::Max => {
                        let takes_b = pool.binary(Func2::Lt, a, b, span);
                        pool.select(takes_b, db, da, span)
                    }
                    Func2::Lt | Func2::Le | Func2::Eq | Func2::Ne => zero,
                }
            }
            Node::Select(c, a, b) => {
                let (da, db) = (d(a), d(b));
                pool.select(c, da, db, span)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diag::Span;

    /// `e(t, y, u)` and its derivative by the rule, against a central difference along
    /// `y(t) = y0 + rhs t`, `u(t) = u0 + slope t` (a linear path: the rhs is constant here).
    fn check(build: impl Fn(&mut ExprPool, [ExprId; 4]) -> ExprId) {
        let s = Span::default();
        let mut pool = ExprPool::new();
        let t = pool.leaf(Node::Time, s);
        let y = pool.leaf(Node::State(0), s);
        let u = pool.leaf(Node::Input(0), s);
        let p = pool.leaf(Node::Param(0), s);
        let e = build(&mut pool, [t, y, u, p]);
        let rhs = [pool.constant(0.7, s)];
        let de = TimeDerivative::new(&rhs, 1).of(&mut pool, e);
        let (y0, u0, slope, param) = (0.9, 1.3, -0.4, 2.5);
        let value = |pool: &ExprPool, id: ExprId, time: f64, with_slope: bool| {
            let mut memo = HashMap::new();
            pool.eval_with(id, &mut memo, &mut |node| match node {
                Node::Time => Some(time),
                Node::State(0) => Some(y0 + 0.7 * time),
                Node::Input(0) => Some(u0 + slope * time),
                Node::Input(1) if with_slope => Some(slope),
                Node::Param(0) => Some(param),
                Node::Mode(0) => Some(1.0),
                _ => None,
            })
            .expect("a value")
        };
        for time in [0.1, 0.35, 0.8] {
            let h = 1e-5;
            let fd = (value(&pool, e, time + h, false) - value(&pool, e, time - h, false)) / (2.0 * h);
            let exact = value(&pool, de, time, true);
            assert!((exact - fd).abs() <= 1e-6 * (1.0 + fd.abs()), "at {time}: {exact} against {fd}");
        }
    }

    #[test]
    fn every_function_has_its_derivative() {
        let s = Span::default();
        check(|p, [t, y, u, k]| {
            let a = p.mul(y, u, s);
            let b = p.div(a, k, s);
            p.add(b, t, s)
        });
        check(|p, [t, y, _, _]| {
            let a = p.unary(Func1::Sin, y, s);
            let b = p.unary(Func1::Cos, t, s);
            p.sub(a, b, s)
        });
        check(|p, [_, y, u, _]| {
            let a = p.unary(Func1::Exp, u, s);
            let b = p.unary(Func1::Ln, y, s);
            let c = p.unary(Func1::Sqrt, y, s);
            let d = p.unary(Func1::Tan, u, s);
            let ab = p.mul(a, b, s);
            let cd = p.mul(c, d, s);
            p.add(ab, cd, s)
        });
        check(|p, [_, y, u, k]| {
            let three = p.constant(3.0, s);
            let a = p.binary(Func2::Pow, y, three, s);
            let b = p.binary(Func2::Pow, y, u, s);
            let c = p.binary(Func2::Pow, k, y, s);
            let ab = p.add(a, b, s);
            p.add(ab, c, s)
        });
        check(|p, [t, y, u, _]| {
            let a = p.binary(Func2::Min, y, u, s);
            let b = p.binary(Func2::Max, y, t, s);
            let c = p.unary(Func1::Abs, u, s);
            let lt = p.binary(Func2::Lt, y, u, s);
            let d = p.select(lt, y, c, s);
            let ab = p.add(a, b, s);
            p.add(ab, d, s)
        });
        check(|p, [_, y, u, _]| {
            let neg = p.neg(y, s);
            let m = p.leaf(Node::Mode(0), s);
            let a = p.mul(m, u, s);
            p.sub(neg, a, s)
        });
    }

    #[test]
    fn a_state_derivative_is_its_right_hand_side() {
        let s = Span::default();
        let mut pool = ExprPool::new();
        let q = pool.leaf(Node::State(0), s);
        let v = pool.leaf(Node::State(1), s);
        let g = pool.constant(-9.81, s);
        let rhs = [v, g];
        let mut d = TimeDerivative::new(&rhs, 0);
        assert_eq!(d.of(&mut pool, q), v);
        assert_eq!(d.of(&mut pool, v), g);
    }
}
