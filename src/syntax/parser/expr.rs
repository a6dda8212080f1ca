//! Building expressions: operator precedence by an explicit shunting-yard (no recursion),
//! units, numbers, strings, `if` chains, and the depth bound on every node.
//!
//! Every builder tracks the depth of what it built, and a node deeper than [`MAX_DEPTH`] is
//! reported once and replaced by an [`ExprKind::Error`] leaf, so the tree never grows past
//! the limit and later passes may walk it recursively.

use pest::iterators::Pair;

use super::{Cx, MAX_DEPTH, Rule};
use crate::diag::{Problem, Span};
use crate::syntax::ast::*;

impl Cx<'_, '_> {
    /// `expr` or `expr .. expr`.
    pub(super) fn value(&mut self, pair: Pair<'_, Rule>) -> Expr {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let lo = match inner.next() {
            Some(p) => self.expr(p),
            None => return Expr::error(span),
        };
        match inner.next() {
            Some(hi) => {
                let hi = self.expr(hi);
                Expr { kind: ExprKind::Range { lo: Box::new(lo), hi: Box::new(hi) }, span }
            }
            None => lo,
        }
    }

    pub(super) fn call_parts(&mut self, pair: Pair<'_, Rule>) -> (Ident, Vec<Arg>) {
        let mut inner = pair.into_inner();
        let callee = match inner.next() {
            Some(p) => self.ident(p),
            None => Ident { name: String::new(), span: Span::default() },
        };
        let args = inner
            .map(|arg| {
                let mut parts: Vec<Pair<'_, Rule>> = arg.into_inner().collect();
                let value = match parts.pop() {
                    Some(v) => self.value(v),
                    None => Expr::error(callee.span),
                };
                let name = parts.pop().map(|n| self.ident(n));
                Arg { name, value }
            })
            .collect();
        (callee, args)
    }

    /// Builds an expression from the flat `operand (op operand)*` list, by shunting-yard.
    pub(super) fn expr(&mut self, pair: Pair<'_, Rule>) -> Expr {
        let span = self.span(&pair);
        // Each operand carries its tree depth, so depth is bounded without recursion.
        let mut operands: Vec<Operand> = Vec::new();
        let mut operators: Vec<BinOp> = Vec::new();
        for part in pair.into_inner() {
            if part.as_rule() == Rule::operand {
                let operand = self.operand(part);
                operands.push(operand);
                continue;
            }
            let op = match part.as_rule() {
                Rule::add => BinOp::Add,
                Rule::sub => BinOp::Sub,
                Rule::mul => BinOp::Mul,
                Rule::div => BinOp::Div,
                Rule::pow => BinOp::Pow,
                Rule::lt => BinOp::Lt,
                Rule::le => BinOp::Le,
                Rule::gt => BinOp::Gt,
                Rule::ge => BinOp::Ge,
                Rule::eq => BinOp::Eq,
                Rule::ne => BinOp::Ne,
                _ => continue,
            };
            while let Some(&top) = operators.last() {
                let pops = top.precedence() > op.precedence()
                    || (top.precedence() == op.precedence() && !op.right_associative());
                if !pops {
                    break;
                }
                operators.pop();
                reduce(&mut operands, top);
            }
            operators.push(op);
        }
        while let Some(op) = operators.pop() {
            reduce(&mut operands, op);
        }
        match operands.pop() {
            Some(o) if operands.is_empty() => {
                let (e, depth) = o.finish();
                if depth > MAX_DEPTH {
                    self.diags.report(Problem::NestingTooDeep { limit: MAX_DEPTH }, span);
                    return Expr::error(span);
                }
                e
            }
            _ => Expr::error(span),
        }
    }

    /// `prefix* primary postfix*`. The negations are kept apart until the operand is used, so
    /// that `-a ^ b` can mean `-(a ^ b)`, as in mathematics.
    fn operand(&mut self, pair: Pair<'_, Rule>) -> Operand {
        let span = self.span(&pair);
        let mut negations = Vec::new();
        let mut current: Option<(Expr, usize)> = None;
        for part in pair.into_inner() {
            match part.as_rule() {
                Rule::neg => negations.push(self.span(&part)),
                Rule::field => {
                    let Some((base, depth)) = current.take() else { continue };
                    let Some(word) = part.into_inner().next() else { continue };
                    let field = self.ident(word);
                    let s = base.span.to(field.span);
                    current = Some((
                        Expr { kind: ExprKind::Field { base: Box::new(base), field }, span: s },
                        depth + 1,
                    ));
                }
                Rule::index => {
                    let Some((base, depth)) = current.take() else { continue };
                    let s = base.span.to(self.span(&part));
                    let Some(index) = part.into_inner().next() else { continue };
                    let index = self.expr(index);
                    let d = depth.max(expr_depth(&index)) + 1;
                    current = Some((
                        Expr {
                            kind: ExprKind::Index { base: Box::new(base), index: Box::new(index) },
                            span: s,
                        },
                        d,
                    ));
                }
                _ => current = Some(self.primary(part)),
            }
            // Stop a long chain of `.field` or `[index]` as soon as it is too deep: building
            // (and later dropping) a deeper tree would recurse past the stack.
            if current.as_ref().is_some_and(|(_, depth)| *depth > MAX_DEPTH) {
                return self.too_deep(span);
            }
        }
        let (expr, depth) = current.unwrap_or_else(|| (Expr::error(span), 1));
        if depth + negations.len() > MAX_DEPTH {
            return self.too_deep(span);
        }
        Operand { expr, depth, negations }
    }

    /// Reports an operand nested too deeply, once, and stands a placeholder leaf in for it.
    fn too_deep(&mut self, span: Span) -> Operand {
        self.diags.report(Problem::NestingTooDeep { limit: MAX_DEPTH }, span);
        Operand { expr: Expr::error(span), depth: 1, negations: Vec::new() }
    }

    fn primary(&mut self, pair: Pair<'_, Rule>) -> (Expr, usize) {
        let span = self.span(&pair);
        let leaf = |kind| (Expr { kind, span }, 1);
        match pair.as_rule() {
            Rule::quantity => {
                let mut inner = pair.into_inner();
                let Some(number) = inner.next() else { return (Expr::error(span), 1) };
                let number = self.number(number);
                match inner.next() {
                    Some(unit) => {
                        let unit = self.unit(unit);
                        // Ends where the unit's last token does (not after a comment).
                        let span = Span { end: unit.span.end, ..span };
                        (Expr { kind: ExprKind::Quantity { value: Box::new(number), unit }, span }, 2)
                    }
                    None => (number, 1),
                }
            }
            Rule::tuple => {
                let mut elems = Vec::new();
                let mut unit = None;
                for p in pair.into_inner() {
                    match p.as_rule() {
                        Rule::unit_expr => unit = Some(self.unit(p)),
                        _ => elems.push(self.expr(p)),
                    }
                }
                let depth = elems.iter().map(expr_depth).max().unwrap_or(0) + 1;
                let value = if elems.len() == 1 {
                    // A parenthesised expression: keep its span the parentheses'.
                    let mut e = elems.pop().unwrap_or_else(|| Expr::error(span));
                    if unit.is_none() {
                        e.span = span;
                    }
                    e
                } else {
                    Expr { kind: ExprKind::Vector(elems), span }
                };
                match unit {
                    Some(unit) => {
                        let span = Span { end: unit.span.end, ..span };
                        (Expr { kind: ExprKind::Quantity { value: Box::new(value), unit }, span }, depth + 1)
                    }
                    None => (value, depth),
                }
            }
            Rule::string => {
                let raw = pair.into_inner().next().map_or("", |p| p.as_str());
                leaf(ExprKind::Str(self.unescape(raw, span)))
            }
            Rule::record => {
                let props: Vec<Property> = pair.into_inner().filter_map(|p| self.property(p)).collect();
                let depth = props.iter().map(|p| expr_depth(&p.value)).max().unwrap_or(0) + 1;
                (Expr { kind: ExprKind::Record(props), span }, depth)
            }
            Rule::if_expr => self.if_chain(pair),
            Rule::call => {
                let (callee, args) = self.call_parts(pair);
                let depth = args.iter().map(|a| expr_depth(&a.value)).max().unwrap_or(0) + 1;
                (Expr { kind: ExprKind::Call { callee, args }, span }, depth)
            }
            Rule::name | Rule::space_word => leaf(ExprKind::Name(pair.as_str().to_string())),
            _ => (Expr::error(span), 1),
        }
    }

    /// `if c0 { t0 } else if c1 { t1 } ... else { e }`, folded from the right into nested
    /// [`ExprKind::If`] nodes without recursion. A chain deeper than [`MAX_DEPTH`] is reported
    /// once and replaced by a placeholder leaf.
    fn if_chain(&mut self, pair: Pair<'_, Rule>) -> (Expr, usize) {
        let span = self.span(&pair);
        let mut branch_starts = Vec::new();
        let mut exprs = Vec::new();
        for p in pair.into_inner() {
            match p.as_rule() {
                Rule::if_kw => branch_starts.push(self.span(&p)),
                Rule::else_kw => {}
                _ => exprs.push(p),
            }
        }
        // The pairs are cond, then, cond, then, ..., otherwise.
        if exprs.len() < 3 || exprs.len() % 2 == 0 || branch_starts.len() != exprs.len() / 2 {
            return (Expr::error(span), 1);
        }
        // Reported here, once; the placeholder is a leaf, so no enclosing node reports again.
        if branch_starts.len() >= MAX_DEPTH {
            self.diags.report(Problem::NestingTooDeep { limit: MAX_DEPTH }, span);
            return (Expr::error(span), 1);
        }
        let mut built: Vec<Expr> = exprs.into_iter().map(|p| self.expr(p)).collect();
        let Some(mut result) = built.pop() else { return (Expr::error(span), 1) };
        let mut depth = expr_depth(&result);
        while let (Some(then), Some(cond), Some(start)) = (built.pop(), built.pop(), branch_starts.pop()) {
            depth = depth.max(expr_depth(&cond)).max(expr_depth(&then)) + 1;
            let kind =
                ExprKind::If { cond: Box::new(cond), then: Box::new(then), otherwise: Box::new(result) };
            result = Expr { kind, span: start.to(span) };
        }
        if depth > MAX_DEPTH {
            self.diags.report(Problem::NestingTooDeep { limit: MAX_DEPTH }, span);
            return (Expr::error(span), 1);
        }
        (result, depth)
    }

    fn number(&mut self, pair: Pair<'_, Rule>) -> Expr {
        let span = self.span(&pair);
        let text = pair.as_str();
        // The grammar's digits always read as a number; one that overflows reads as an
        // infinity, and 1e-400 underflows to zero: as wrong as an overflow for a physical
        // constant.
        let in_range = text.parse::<f64>().ok().filter(|value| {
            let underflow =
                *value == 0.0 && text.bytes().any(|b| (b'1'..=b'9').contains(&b)) && !mantissa_is_zero(text);
            value.is_finite() && !underflow
        });
        let Some(value) = in_range else {
            self.diags.report(Problem::NumberOutOfRange { text: text.to_string() }, span);
            // The error node keeps the checker from reporting the infinity or the zero again.
            return Expr::error(span);
        };
        Expr { kind: ExprKind::Number(value), span }
    }

    fn unit(&mut self, pair: Pair<'_, Rule>) -> Unit {
        let mut span = self.span(&pair);
        // The text and the span are built from the unit's own tokens: the pair's text can
        // end with what pest skipped while looking for one more factor (a `// comment`).
        let mut text = String::new();
        let mut end = span.start;
        let mut factors = Vec::new();
        let mut sign = 1;
        for part in pair.into_inner() {
            match part.as_rule() {
                Rule::unit_op => {
                    sign = if part.as_str() == "/" { -1 } else { 1 };
                    text.push_str(part.as_str());
                }
                Rule::unit_factor => {
                    let mut inner = part.into_inner();
                    let name_pair = inner.next();
                    let name = name_pair.as_ref().map_or(String::new(), |p| p.as_str().to_string());
                    text.push_str(&name);
                    if let Some(p) = &name_pair {
                        end = end.max(self.span(p).end);
                    }
                    let power_pair = inner.next();
                    if let Some(p) = &power_pair {
                        text.push('^');
                        text.push_str(p.as_str());
                        end = end.max(self.span(p).end);
                    }
                    let power = match power_pair {
                        Some(p) => match p.as_str().parse::<i32>() {
                            Ok(v) if v.abs() <= 12 => v,
                            _ => {
                                let s = self.span(&p);
                                self.diags.report(
                                    Problem::BadPower { reason: "unit powers lie between -12 and 12" },
                                    s,
                                );
                                1
                            }
                        },
                        None => 1,
                    };
                    factors.push(UnitFactor { name, power: sign * power });
                }
                _ => {}
            }
        }
        span.end = end.max(span.start);
        Unit { factors, text, span }
    }

    fn unescape(&mut self, raw: &str, span: Span) -> String {
        let mut out = String::with_capacity(raw.len());
        let mut chars = raw.chars();
        while let Some(c) = chars.next() {
            if c != '\\' {
                out.push(c);
                continue;
            }
            match chars.next() {
                Some('"') => out.push('"'),
                Some('\\') => out.push('\\'),
                Some('n') => out.push('\n'),
                Some('t') => out.push('\t'),
                other => {
                    let escape = format!("\\{}", other.map(String::from).unwrap_or_default());
                    self.diags.report(Problem::InvalidEscape { escape }, span);
                }
            }
        }
        out
    }
}

/// Whether the digits before any exponent are all zero (`0.0e5` is a real zero).
fn mantissa_is_zero(text: &str) -> bool {
    let mantissa = text.split(['e', 'E']).next().unwrap_or(text);
    mantissa.bytes().all(|b| b == b'0' || b == b'.')
}

/// An operand on the shunting-yard stack: an expression, its depth, and the negations
/// written before it that have not been applied yet.
struct Operand {
    expr: Expr,
    depth: usize,
    negations: Vec<Span>,
}

impl Operand {
    /// Applies the pending negations.
    fn finish(self) -> (Expr, usize) {
        let Operand { mut expr, mut depth, negations } = self;
        for neg in negations.into_iter().rev() {
            let span = neg.to(expr.span);
            expr = Expr { kind: ExprKind::Neg(Box::new(expr)), span };
            depth += 1;
        }
        (expr, depth)
    }
}

/// Pops two operands and pushes `left op right`. A result deeper than [`MAX_DEPTH`] is replaced
/// by a placeholder of depth `MAX_DEPTH + 1`, so the tree never grows past the limit and the
/// caller reports the error once.
fn reduce(operands: &mut Vec<Operand>, op: BinOp) {
    let (Some(right), Some(left)) = (operands.pop(), operands.pop()) else {
        return;
    };
    // `-a ^ b` is `-(a ^ b)`: the left operand's negations move outside the power.
    let outer_negations = if op == BinOp::Pow { left.negations.clone() } else { Vec::new() };
    let (left_expr, left_depth) = if op == BinOp::Pow {
        (left.expr, left.depth)
    } else {
        Operand { negations: left.negations, ..left }.finish()
    };
    let (right_expr, right_depth) = right.finish();
    let depth = left_depth.max(right_depth) + 1 + outer_negations.len();
    let span = outer_negations.first().map_or(left_expr.span, |n| *n).to(right_expr.span);
    let inner_span = left_expr.span.to(right_expr.span);
    if depth > MAX_DEPTH {
        operands.push(Operand { expr: Expr::error(span), depth: MAX_DEPTH + 1, negations: Vec::new() });
        return;
    }
    let expr = Expr {
        kind: ExprKind::Binary { op, left: Box::new(left_expr), right: Box::new(right_expr) },
        span: inner_span,
    };
    operands.push(Operand { expr, depth: depth - outer_negations.len(), negations: outer_negations });
}

/// The depth of an already-built expression (bounded, since every builder checks it).
fn expr_depth(e: &Expr) -> usize {
    match &e.kind {
        ExprKind::Number(_) | ExprKind::Str(_) | ExprKind::Name(_) | ExprKind::Error => 1,
        ExprKind::Quantity { value, .. } => expr_depth(value) + 1,
        ExprKind::Vector(v) => v.iter().map(expr_depth).max().unwrap_or(0) + 1,
        ExprKind::Field { base, .. } => expr_depth(base) + 1,
        ExprKind::Index { base, index } => expr_depth(base).max(expr_depth(index)) + 1,
        ExprKind::Call { args, .. } => args.iter().map(|a| expr_depth(&a.value)).max().unwrap_or(0) + 1,
        ExprKind::Neg(x) => expr_depth(x) + 1,
        ExprKind::Binary { left, right, .. } => expr_depth(left).max(expr_depth(right)) + 1,
        ExprKind::If { cond, then, otherwise } => {
            expr_depth(cond).max(expr_depth(then)).max(expr_depth(otherwise)) + 1
        }
        ExprKind::Range { lo, hi } => expr_depth(lo).max(expr_depth(hi)) + 1,
        ExprKind::Record(props) => props.iter().map(|p| expr_depth(&p.value)).max().unwrap_or(0) + 1,
    }
}
