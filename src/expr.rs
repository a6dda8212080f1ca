//! The expression DAG shared by the checker, the hybrid-system IR and both backends.
//!
//! Every numeric quantity of a scenario (a mass, a contact force, a stress history) is an
//! [`ExprId`] into one [`ExprPool`]. Nodes are hash-consed, so structurally equal
//! subexpressions are stored once (common-subexpression elimination), and operations on
//! constants are folded as nodes are built. Each node keeps the span of the source text it
//! first came from, so a run-time failure can point at model text.
//!
//! Values are `f64`; booleans are `1.0` / `0.0` (comparisons produce them, `Select` reads
//! them). The pool does no unit checking: dimensions are the checker's business.

use std::collections::HashMap;

use crate::diag::Span;

/// An index into an [`ExprPool`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExprId(pub u32);

/// Functions of one argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func1 {
    /// `-x`
    Neg,
    /// `|x|`
    Abs,
    /// `sqrt(x)`
    Sqrt,
    /// `exp(x)`
    Exp,
    /// `ln(x)`
    Ln,
    /// `sin(x)`
    Sin,
    /// `cos(x)`
    Cos,
    /// `tan(x)`
    Tan,
    /// `1` where `x != 0`, else `0`.
    Not,
}

/// Functions of two arguments, including arithmetic and comparisons.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func2 {
    /// `a + b`
    Add,
    /// `a - b`
    Sub,
    /// `a * b`
    Mul,
    /// `a / b`
    Div,
    /// `a ^ b`
    Pow,
    /// `min(a, b)`
    Min,
    /// `max(a, b)`
    Max,
    /// `a < b` as 1 or 0
    Lt,
    /// `a <= b`
    Le,
    /// `a == b`
    Eq,
    /// `a != b`
    Ne,
}

/// One node of the DAG.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Node {
    /// A constant.
    Const(f64),
    /// Simulation time `t`, in seconds.
    Time,
    /// Runtime parameter `i` (a sweep changes these without recompiling).
    Param(u32),
    /// Input channel `i` (a hull motion channel at time `t`).
    Input(u32),
    /// State `i`.
    State(u32),
    /// Mode bit `i` as 1 or 0 (a contact's "in contact" flag).
    Mode(u32),
    /// A named quantity the checker could not express yet (a contact force, a mount g-load):
    /// replaced by its definition when the hybrid system is lowered; never evaluated.
    Signal(u32),
    /// `f(a)`
    Unary(Func1, ExprId),
    /// `f(a, b)`
    Binary(Func2, ExprId, ExprId),
    /// `if c != 0 { a } else { b }`
    Select(ExprId, ExprId, ExprId),
}

/// The hashable form of a node (constants by their bits).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Key {
    Const(u64),
    Time,
    Param(u32),
    Input(u32),
    State(u32),
    Mode(u32),
    Signal(u32),
    Unary(Func1, ExprId),
    Binary(Func2, ExprId, ExprId),
    Select(ExprId, ExprId, ExprId),
}

impl Key {
    fn of(node: Node) -> Key {
        match node {
            // Normalise -0.0 to 0.0 so the two share a node; they compare equal anyway.
            Node::Const(v) => Key::Const(if v == 0.0 { 0 } else { v.to_bits() }),
            Node::Time => Key::Time,
            Node::Param(i) => Key::Param(i),
            Node::Input(i) => Key::Input(i),
            Node::State(i) => Key::State(i),
            Node::Mode(i) => Key::Mode(i),
            Node::Signal(i) => Key::Signal(i),
            Node::Unary(f, a) => Key::Unary(f, a),
            Node::Binary(f, a, b) => Key::Binary(f, a, b),
            Node::Select(c, a, b) => Key::Select(c, a, b),
        }
    }
}

/// A hash-consed, constant-folding store of expression nodes.
#[derive(Clone, Debug, Default)]
pub struct ExprPool {
    nodes: Vec<Node>,
    spans: Vec<Span>,
    index: HashMap<Key, ExprId>,
}

impl ExprPool {
    /// An empty pool.
    pub fn new() -> ExprPool {
        ExprPool::default()
    }

    /// The number of distinct nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the pool is empty.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind an id.
    pub fn node(&self, id: ExprId) -> Node {
        self.nodes[id.0 as usize]
    }

    /// The span of the source text the node first came from.
    pub fn span(&self, id: ExprId) -> Span {
        self.spans[id.0 as usize]
    }

    /// The constant value of a node, if it is a constant.
    pub fn as_const(&self, id: ExprId) -> Option<f64> {
        match self.node(id) {
            Node::Const(v) => Some(v),
            _ => None,
        }
    }

    /// Interns a node as it is, without folding.
    fn intern(&mut self, node: Node, span: Span) -> ExprId {
        let key = Key::of(node);
        if let Some(&id) = self.index.get(&key) {
            return id;
        }
        let id = ExprId(self.nodes.len() as u32);
        self.nodes.push(node);
        self.spans.push(span);
        self.index.insert(key, id);
        id
    }

    /// A constant.
    pub fn constant(&mut self, value: f64, span: Span) -> ExprId {
        self.intern(Node::Const(value), span)
    }

    /// A leaf: time, a parameter, an input, a state, a mode bit or a signal.
    pub fn leaf(&mut self, node: Node, span: Span) -> ExprId {
        debug_assert!(!matches!(node, Node::Unary(..) | Node::Binary(..) | Node::Select(..)));
        self.intern(node, span)
    }

    /// `f(a)`, folded when `a` is constant.
    pub fn unary(&mut self, f: Func1, a: ExprId, span: Span) -> ExprId {
        if let Some(x) = self.as_const(a) {
            let v = eval1(f, x);
            if v.is_finite() {
                return self.constant(v, span);
            }
        }
        // --x is x.
        if f == Func1::Neg
            && let Node::Unary(Func1::Neg, inner) = self.node(a)
        {
            return inner;
        }
        self.intern(Node::Unary(f, a), span)
    }

    /// `f(a, b)`, folded when both are constant and simplified by identities: `x + 0`, `x * 1`,
    /// `x / 1`, `x ^ 1` (exact in floating point), `x * 0 = 0` (exact for finite `x`: a
    /// constant zero factor, such as a zero mount coordinate, removes its term), and negations
    /// absorbed into `+` and `-`.
    pub fn binary(&mut self, f: Func2, a: ExprId, b: ExprId, span: Span) -> ExprId {
        let (ca, cb) = (self.as_const(a), self.as_const(b));
        if let (Some(x), Some(y)) = (ca, cb) {
            let v = eval2(f, x, y);
            if v.is_finite() {
                return self.constant(v, span);
            }
        }
        match (f, ca, cb) {
            (Func2::Add, Some(0.0), _) => return b,
            (Func2::Add | Func2::Sub, _, Some(0.0)) => return a,
            (Func2::Mul, Some(1.0), _) => return b,
            (Func2::Mul | Func2::Div | Func2::Pow, _, Some(1.0)) => return a,
            (Func2::Sub, Some(0.0), _) => return self.unary(Func1::Neg, b, span),
            (Func2::Mul, Some(0.0), _) | (Func2::Mul, _, Some(0.0)) => return self.constant(0.0, span),
            _ => {}
        }
        let negated = |pool: &ExprPool, e: ExprId| match pool.node(e) {
            Node::Unary(Func1::Neg, inner) => Some(inner),
            _ => None,
        };
        match (f, negated(self, a), negated(self, b)) {
            (Func2::Add, _, Some(nb)) => return self.binary(Func2::Sub, a, nb, span),
            (Func2::Add, Some(na), None) => return self.binary(Func2::Sub, b, na, span),
            (Func2::Sub, _, Some(nb)) => return self.binary(Func2::Add, a, nb, span),
            _ => {}
        }
        // Commutative operations get a canonical operand order, so `a*b` and `b*a` share a node.
        // `min` and `max` are not among them: which of two equal zeros they return depends on
        // the order.
        let (a, b) = match f {
            Func2::Add | Func2::Mul | Func2::Eq | Func2::Ne if b < a => (b, a),
            _ => (a, b),
        };
        self.intern(Node::Binary(f, a, b), span)
    }

    /// `if c { a } else { b }`, folded when `c` is constant or both branches are the same.
    pub fn select(&mut self, c: ExprId, a: ExprId, b: ExprId, span: Span) -> ExprId {
        if a == b {
            return a;
        }
        if let Some(v) = self.as_const(c) {
            return if v != 0.0 { a } else { b };
        }
        self.intern(Node::Select(c, a, b), span)
    }

    /// `a + b`
    pub fn add(&mut self, a: ExprId, b: ExprId, span: Span) -> ExprId {
        self.binary(Func2::Add, a, b, span)
    }

    /// `a - b`
    pub fn sub(&mut self, a: ExprId, b: ExprId, span: Span) -> ExprId {
        self.binary(Func2::Sub, a, b, span)
    }

    /// `a * b`
    pub fn mul(&mut self, a: ExprId, b: ExprId, span: Span) -> ExprId {
        self.binary(Func2::Mul, a, b, span)
    }

    /// `a / b`
    pub fn div(&mut self, a: ExprId, b: ExprId, span: Span) -> ExprId {
        self.binary(Func2::Div, a, b, span)
    }

    /// `-a`
    pub fn neg(&mut self, a: ExprId, span: Span) -> ExprId {
        self.unary(Func1::Neg, a, span)
    }

    /// Whether the expression depends on nothing but constants and the given kinds of leaf.
    pub fn depends_only_on(&self, id: ExprId, mut allowed: impl FnMut(Node) -> bool) -> bool {
        let mut stack = vec![id];
        let mut seen = std::collections::HashSet::new();
        while let Some(e) = stack.pop() {
            if !seen.insert(e) {
                continue;
            }
            match self.node(e) {
                Node::Const(_) => {}
                Node::Unary(_, a) => stack.push(a),
                Node::Binary(_, a, b) => stack.extend([a, b]),
                Node::Select(c, a, b) => stack.extend([c, a, b]),
                leaf => {
                    if !allowed(leaf) {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// Evaluates an expression with no states, inputs, modes or signals (a parameter
    /// expression), given the parameter values. `None` if it needs anything else.
    pub fn eval_params(&self, id: ExprId, params: &[f64]) -> Option<f64> {
        let mut memo = HashMap::new();
        self.eval_with(id, &mut memo, &mut |node| match node {
            Node::Param(i) => params.get(i as usize).copied(),
            _ => None,
        })
    }

    /// Evaluates with a lookup for the leaves (constants and operations are handled here).
    /// Iterative (explicit stack), so deep expressions cannot overflow the native stack.
    pub fn eval_with(
        &self,
        id: ExprId,
        memo: &mut HashMap<ExprId, f64>,
        leaf: &mut dyn FnMut(Node) -> Option<f64>,
    ) -> Option<f64> {
        let mut stack = vec![(id, false)];
        while let Some((e, children_done)) = stack.pop() {
            if memo.contains_key(&e) {
                continue;
            }
            let node = self.node(e);
            let children: &[ExprId] = &match node {
                Node::Unary(_, a) => vec![a],
                Node::Binary(_, a, b) => vec![a, b],
                Node::Select(c, a, b) => vec![c, a, b],
                _ => vec![],
            };
            if !children_done && !children.is_empty() {
                stack.push((e, true));
                stack.extend(children.iter().map(|&c| (c, false)));
                continue;
            }
            let get = |m: &HashMap<ExprId, f64>, c: ExprId| m.get(&c).copied();
            let v = match node {
                Node::Const(v) => v,
                Node::Unary(f, a) => eval1(f, get(memo, a)?),
                Node::Binary(f, a, b) => eval2(f, get(memo, a)?, get(memo, b)?),
                Node::Select(c, a, b) => {
                    if get(memo, c)? != 0.0 {
                        get(memo, a)?
                    } else {
                        get(memo, b)?
                    }
                }
                other => leaf(other)?,
            };
            memo.insert(e, v);
        }
        memo.get(&id).copied()
    }

    /// Where a non-finite value of `id` comes from: the node whose value is infinite or NaN
    /// while the operands it uses are finite (a division by zero, the logarithm of zero), or
    /// a non-finite leaf. `None` when the value is finite or cannot be evaluated.
    pub fn origin_of_non_finite(
        &self,
        id: ExprId,
        leaf: &mut dyn FnMut(Node) -> Option<f64>,
    ) -> Option<ExprId> {
        let mut memo = HashMap::new();
        if self.eval_with(id, &mut memo, leaf)?.is_finite() {
            return None;
        }
        let bad = |c: ExprId| memo.get(&c).is_some_and(|v| !v.is_finite());
        let mut e = id;
        loop {
            let next = match self.node(e) {
                Node::Unary(_, a) => bad(a).then_some(a),
                Node::Binary(_, a, b) => [a, b].into_iter().find(|&c| bad(c)),
                // Only the branch taken counts.
                Node::Select(c, a, b) => {
                    let chosen = if memo.get(&c).is_some_and(|&v| v != 0.0) { a } else { b };
                    [c, chosen].into_iter().find(|&x| bad(x))
                }
                _ => None,
            };
            match next {
                Some(n) => e = n,
                None => return Some(e),
            }
        }
    }

    /// A bottom-up fold over the DAG: `f(node, operands' values)` for every node under `root`
    /// once, memoised in `memo` (shared across calls, so later folds reuse earlier ones).
    /// Iterative, so deep expressions cannot overflow the native stack.
    pub fn fold<T: Copy>(
        &self,
        root: ExprId,
        memo: &mut HashMap<ExprId, T>,
        mut f: impl FnMut(Node, &[T]) -> T,
    ) -> T {
        let mut stack = vec![(root, false)];
        while let Some((e, children_done)) = stack.pop() {
            if memo.contains_key(&e) {
                continue;
            }
            let node = self.node(e);
            let children: &[ExprId] = &match node {
                Node::Unary(_, a) => vec![a],
                Node::Binary(_, a, b) => vec![a, b],
                Node::Select(c, a, b) => vec![c, a, b],
                _ => vec![],
            };
            if !children_done && !children.is_empty() {
                stack.push((e, true));
                stack.extend(children.iter().map(|&c| (c, false)));
                continue;
            }
            let values: Vec<T> = children.iter().map(|c| memo[c]).collect();
            let v = f(node, &values);
            memo.insert(e, v);
        }
        memo[&root]
    }

    /// Rebuilds an expression with every leaf mapped by `f` (which returns the replacement
    /// node id for a leaf, or `None` to keep it), folding and sharing as it goes.
    pub fn map_leaves(
        &mut self,
        id: ExprId,
        memo: &mut HashMap<ExprId, ExprId>,
        f: &mut dyn FnMut(&mut ExprPool, Node, Span) -> Option<ExprId>,
    ) -> ExprId {
        let mut stack = vec![(id, false)];
        while let Some((e, children_done)) = stack.pop() {
            if memo.contains_key(&e) {
                continue;
            }
            let node = self.node(e);
            let span = self.span(e);
            let children: Vec<ExprId> = match node {
                Node::Unary(_, a) => vec![a],
                Node::Binary(_, a, b) => vec![a, b],
                Node::Select(c, a, b) => vec![c, a, b],
                _ => vec![],
            };
            if !children_done && !children.is_empty() {
                stack.push((e, true));
                stack.extend(children.iter().map(|&c| (c, false)));
                continue;
            }
            let m = |c: ExprId| memo[&c];
            let new = match node {
                Node::Unary(g, a) => self.unary(g, m(a), span),
                Node::Binary(g, a, b) => self.binary(g, m(a), m(b), span),
                Node::Select(c, a, b) => self.select(m(c), m(a), m(b), span),
                Node::Const(_) => e,
                leaf => f(self, leaf, span).unwrap_or(e),
            };
            memo.insert(e, new);
        }
        memo[&id]
    }
}

/// The value of a one-argument function: the one definition both backends call.
pub fn eval1(f: Func1, x: f64) -> f64 {
    match f {
        Func1::Neg => -x,
        Func1::Abs => x.abs(),
        Func1::Sqrt => x.sqrt(),
        Func1::Exp => x.exp(),
        Func1::Ln => x.ln(),
        Func1::Sin => x.sin(),
        Func1::Cos => x.cos(),
        Func1::Tan => x.tan(),
        Func1::Not => f64::from(x == 0.0),
    }
}

/// The value of a two-argument function: the one definition both backends call.
pub fn eval2(f: Func2, a: f64, b: f64) -> f64 {
    match f {
        Func2::Add => a + b,
        Func2::Sub => a - b,
        Func2::Mul => a * b,
        Func2::Div => a / b,
        Func2::Pow => pow(a, b),
        Func2::Min => min(a, b),
        Func2::Max => max(a, b),
        Func2::Lt => f64::from(a < b),
        Func2::Le => f64::from(a <= b),
        Func2::Eq => f64::from(a == b),
        Func2::Ne => f64::from(a != b),
    }
}

/// `min(a, b)`, spelled out so that every backend computes the same bits: NaN loses to a
/// number (as `f64::min`), and of two equal values (`-0` and `+0`) the first is kept, which
/// `f64::min` leaves unspecified.
pub fn min(a: f64, b: f64) -> f64 {
    if a.is_nan() || b < a { b } else { a }
}

/// `max(a, b)`, spelled out like [`min`].
pub fn max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b > a { b } else { a }
}

/// `a ^ b`, with small integer exponents as exact products (so `x^2` is `x*x` in both backends).
pub fn pow(a: f64, b: f64) -> f64 {
    if b == 2.0 {
        a * a
    } else if b == 3.0 {
        a * a * a
    } else if b == -1.0 {
        1.0 / a
    } else if b == 0.5 {
        a.sqrt()
    } else {
        a.powf(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_fold_and_nodes_are_shared() {
        let mut p = ExprPool::new();
        let s = Span::default();
        let two = p.constant(2.0, s);
        let three = p.constant(3.0, s);
        let six = p.mul(two, three, s);
        assert_eq!(p.as_const(six), Some(6.0));
        let x = p.leaf(Node::State(0), s);
        let y = p.leaf(Node::Param(1), s);
        let a = p.mul(x, y, s);
        let b = p.mul(y, x, s);
        assert_eq!(a, b, "commutative operands are ordered");
        let one = p.constant(1.0, s);
        assert_eq!(p.mul(x, one, s), x);
        let nothing = p.constant(0.0, s);
        let product = p.mul(nothing, y, s);
        assert_eq!(p.as_const(product), Some(0.0));
        let minus_y = p.neg(y, s);
        let sum = p.add(x, minus_y, s);
        assert_eq!(sum, p.sub(x, y, s));
        let zero = p.constant(0.0, s);
        assert_eq!(p.add(zero, x, s), x);
        let neg = p.neg(x, s);
        assert_eq!(p.neg(neg, s), x);
    }

    #[test]
    fn evaluation_matches_arithmetic() {
        let mut p = ExprPool::new();
        let s = Span::default();
        let k = p.leaf(Node::Param(0), s);
        let m = p.leaf(Node::Param(1), s);
        let ratio = p.div(k, m, s);
        let w = p.unary(Func1::Sqrt, ratio, s);
        let v = p.eval_params(w, &[75_000.0, 54.6]).unwrap();
        assert_eq!(v, (75_000.0f64 / 54.6).sqrt());
        let st = p.leaf(Node::State(0), s);
        assert_eq!(p.eval_params(st, &[]), None);
    }

    #[test]
    fn deep_expressions_evaluate_without_recursion() {
        let mut p = ExprPool::new();
        let s = Span::default();
        let x = p.leaf(Node::Param(0), s);
        let mut e = x;
        for _ in 0..200_000 {
            e = p.add(e, x, s);
        }
        assert_eq!(p.eval_params(e, &[1.0]), Some(200_001.0));
    }
}
