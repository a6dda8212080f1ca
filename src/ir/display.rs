//! A readable listing of a hybrid system, for `stow emit --ir`.
//!
//! Leaves print by name (`bag.lower.q`, `bag.k`, `hull.fx`, `bag.floor.in_contact`);
//! subexpressions used more than once print once, as `%N = ...` lines before the equations.

use std::collections::HashMap;
use std::fmt::Write as _;

use super::system::{StartHow, System};
use crate::diag::number as fmt_num;
use crate::expr::{ExprId, Func1, Func2, Node};

/// The listing of a system.
pub fn listing(system: &System) -> String {
    let mut out = String::new();
    let mut p = Printer::new(system);
    let _ = writeln!(out, "system {}", system.name);
    let _ = writeln!(out, "\nstates ({}):", system.states.len());
    for (i, s) in system.states.iter().enumerate() {
        let _ = writeln!(out, "  y{i:<4} {:<28} [{}]", s.name, s.unit);
    }
    let _ = writeln!(out, "\nparameters ({}):", system.params.len());
    for (i, par) in system.params.iter().enumerate() {
        let structural = if par.structural { "  (structural)" } else { "" };
        let unit = if par.dim.is_none() { String::new() } else { format!(" {}", par.dim.si_unit()) };
        let _ = writeln!(out, "  p{i:<4} {:<28} = {}{unit}{structural}", par.name, fmt_num(par.value));
    }
    let _ = writeln!(out, "\ninputs ({}):", system.inputs.len());
    for (i, u) in system.inputs.iter().enumerate() {
        let _ = writeln!(out, "  u{i:<4} {:<28} [{}]", u.name, u.unit);
    }
    let _ = writeln!(out, "\nmodes ({}):", system.modes.len());
    for (i, m) in system.modes.iter().enumerate() {
        let _ = writeln!(out, "  bit{i:<2} {}.in_contact", m.name);
    }

    // Everything the listing prints, so shared nodes can be found first.
    let mut roots: Vec<ExprId> = system.rhs.clone();
    for g in &system.guards {
        roots.push(g.function);
        for arm in &g.arms {
            roots.extend(arm.reset.jumps.iter().map(|(_, e)| *e));
            roots.extend(arm.reset.modes.iter().map(|(_, e)| *e));
        }
    }
    roots.extend(system.outputs.iter().map(|o| o.expr));
    p.count_uses(&roots);

    let mut body = String::new();
    let _ = writeln!(body, "\nequations (every mode; mode bits select the contact terms):");
    for (i, &e) in system.rhs.iter().enumerate() {
        let text = p.expr(e);
        let _ = writeln!(body, "  d/dt {} = {text}", system.states[i].name);
    }
    let _ = writeln!(body, "\nguards ({}):", system.guards.len());
    for g in &system.guards {
        let function = p.expr(g.function);
        let _ = writeln!(body, "  {}: g = {function}", g.name);
        for arm in &g.arms {
            let when: Vec<String> =
                arm.when.iter().map(|&(bit, set)| format!("bit{bit} = {}", u8::from(set))).collect();
            let when =
                if when.is_empty() { "always".to_string() } else { format!("when {}", when.join(", ")) };
            let direction = match arm.direction {
                super::system::Crossing::Falling => "falling",
                super::system::Crossing::Rising => "rising",
            };
            let _ = writeln!(body, "    {when}, {direction} g: {}", arm.kind.name());
            for (s, e) in &arm.reset.jumps {
                let text = p.expr(*e);
                let _ = writeln!(body, "      {} := {text}", system.states[*s as usize].name);
            }
            for (bit, e) in &arm.reset.modes {
                let text = p.expr(*e);
                let after = if arm.reset.jumps.is_empty() { "" } else { "  (evaluated after the jumps)" };
                let _ = writeln!(body, "      then bit{bit} := {text}{after}");
            }
        }
    }
    let _ = writeln!(body, "\noutputs ({}):", system.outputs.len());
    for o in &system.outputs {
        let text = p.expr(o.expr);
        let hidden = if o.visible { "" } else { "  (hidden)" };
        let _ = writeln!(body, "  {} [{}] = {text}{hidden}", o.name, o.unit);
    }
    if !system.switches.is_empty() {
        // Where the outputs stop being smooth (`ir::switches`); listed only when there are any.
        let _ = writeln!(body, "\nswitches ({}):", system.switches.len());
        for w in &system.switches {
            let kind = match w.kind {
                super::switches::SwitchKind::Branch => "branch",
                super::switches::SwitchKind::Pole => "pole",
            };
            let _ = writeln!(body, "  {kind} where {} = 0", p.expr(w.function));
        }
    }
    let _ = writeln!(body, "\nstart:");
    for b in &system.starts {
        let _ = writeln!(body, "  mount {}:", b.mount);
        for sp in &b.particles {
            let how = match sp.how {
                StartHow::At(h) => format!("q = {}, v = 0", p.expr(h)),
                StartHow::Moving(q, v) => format!("q = {}, v = {}", p.expr(q), p.expr(v)),
                StartHow::Settled => "settled".to_string(),
            };
            let _ = writeln!(body, "    {}: {how}", system.states[sp.states.q as usize].name);
        }
        if let Some(sh) = &b.shelf {
            let _ = writeln!(body, "    {}: static deflection", system.states[sh.states.q as usize].name);
        }
        for m in &b.modes {
            let name = &system.states[m.states.q as usize].name;
            let load = p.expr(m.load);
            let _ = writeln!(
                body,
                "    {name}: static deflection, {} * eta = {load} - (contact forces at its points)",
                fmt_num(m.stiffness)
            );
        }
    }
    let s = &system.simulate;
    let until = match s.until {
        crate::spec::Until::Time(t) => format!("{} s", fmt_num(t)),
        crate::spec::Until::End => "end of the motion".into(),
    };
    let _ = writeln!(
        body,
        "\nsimulate: until {until}, sample every {} s, rtol {}, atol {}, max step {} s",
        fmt_num(s.sample_dt),
        fmt_num(s.rtol),
        fmt_num(s.atol),
        fmt_num(s.max_step)
    );
    if s.method != crate::spec::MethodChoice::Auto {
        let method = if s.method == crate::spec::MethodChoice::Explicit { "explicit" } else { "implicit" };
        let _ = writeln!(body, "  method {method}");
    }

    if !p.lets.is_empty() {
        let _ = writeln!(out, "\nshared subexpressions ({}):", p.lets.len());
        for (i, text) in p.lets.iter().enumerate() {
            let _ = writeln!(out, "  %{i} = {text}");
        }
    }
    out.push_str(&body);
    out
}

struct Printer<'a> {
    system: &'a System,
    uses: HashMap<ExprId, usize>,
    bound: HashMap<ExprId, usize>,
    lets: Vec<String>,
}

impl<'a> Printer<'a> {
    fn new(system: &'a System) -> Printer<'a> {
        Printer { system, uses: HashMap::new(), bound: HashMap::new(), lets: Vec::new() }
    }

    fn count_uses(&mut self, roots: &[ExprId]) {
        let mut stack: Vec<ExprId> = roots.to_vec();
        while let Some(e) = stack.pop() {
            let n = self.uses.entry(e).or_insert(0);
            *n += 1;
            if *n > 1 {
                continue;
            }
            match self.system.pool.node(e) {
                Node::Unary(_, a) => stack.push(a),
                Node::Binary(_, a, b) => stack.extend([a, b]),
                Node::Select(c, a, b) => stack.extend([c, a, b]),
                _ => {}
            }
        }
    }

    /// The text of an expression; shared compound nodes become `%N`.
    fn expr(&mut self, e: ExprId) -> String {
        self.expr_prec(e, 0, 0)
    }

    fn expr_prec(&mut self, e: ExprId, outer: u8, depth: usize) -> String {
        let node = self.system.pool.node(e);
        let compound = matches!(node, Node::Unary(..) | Node::Binary(..) | Node::Select(..));
        if compound && (self.uses.get(&e).copied().unwrap_or(0) > 1 || depth > 40) {
            if let Some(&i) = self.bound.get(&e) {
                return format!("%{i}");
            }
            let text = self.render(node, 0, 0);
            let i = self.lets.len();
            self.lets.push(text);
            self.bound.insert(e, i);
            return format!("%{i}");
        }
        self.render(node, outer, depth)
    }

    fn render(&mut self, node: Node, outer: u8, depth: usize) -> String {
        let s = self.system;
        match node {
            Node::Const(v) => {
                let t = fmt_num(v);
                if v < 0.0 && outer > 0 { format!("({t})") } else { t }
            }
            Node::Time => "t".into(),
            Node::Param(i) => s.params.get(i as usize).map_or_else(|| format!("p{i}"), |p| p.name.clone()),
            Node::Input(i) => s.inputs.get(i as usize).map_or_else(|| format!("u{i}"), |u| u.name.clone()),
            Node::State(i) => s.states.get(i as usize).map_or_else(|| format!("y{i}"), |x| x.name.clone()),
            Node::Mode(i) => s
                .modes
                .get(i as usize)
                .map_or_else(|| format!("bit{i}"), |m| format!("{}.in_contact", m.name)),
            Node::Signal(i) => format!("signal{i}"),
            Node::Unary(Func1::Neg, a) => {
                let inner = self.expr_prec(a, 4, depth + 1);
                let t = format!("-{inner}");
                if outer > 2 { format!("({t})") } else { t }
            }
            Node::Unary(f, a) => {
                let name = match f {
                    Func1::Abs => "abs",
                    Func1::Sqrt => "sqrt",
                    Func1::Exp => "exp",
                    Func1::Ln => "ln",
                    Func1::Sin => "sin",
                    Func1::Cos => "cos",
                    Func1::Tan => "tan",
                    Func1::Not => "not",
                    Func1::Neg => "-",
                };
                format!("{name}({})", self.expr_prec(a, 0, depth + 1))
            }
            Node::Binary(f, a, b) => {
                let (op, prec) = match f {
                    Func2::Add => ("+", 2),
                    Func2::Sub => ("-", 2),
                    Func2::Mul => ("*", 3),
                    Func2::Div => ("/", 3),
                    Func2::Pow => ("^", 5),
                    Func2::Lt => ("<", 1),
                    Func2::Le => ("<=", 1),
                    Func2::Eq => ("==", 1),
                    Func2::Ne => ("!=", 1),
                    Func2::Min | Func2::Max => {
                        let name = if f == Func2::Min { "min" } else { "max" };
                        let x = self.expr_prec(a, 0, depth + 1);
                        let y = self.expr_prec(b, 0, depth + 1);
                        return format!("{name}({x}, {y})");
                    }
                };
                // Left-associative: the right operand of - and / needs parentheses at equal precedence.
                let left = self.expr_prec(a, prec, depth + 1);
                let right_prec =
                    if matches!(f, Func2::Sub | Func2::Div | Func2::Pow) { prec + 1 } else { prec };
                let right = self.expr_prec(b, right_prec, depth + 1);
                let t = format!("{left} {op} {right}");
                if prec < outer { format!("({t})") } else { t }
            }
            Node::Select(c, a, b) => {
                let c = self.expr_prec(c, 0, depth + 1);
                let a = self.expr_prec(a, 0, depth + 1);
                let b = self.expr_prec(b, 0, depth + 1);
                format!("if {c} {{ {a} }} else {{ {b} }}")
            }
        }
    }
}

/// What a node computes, as a message names it: "this division", "this logarithm".
pub fn operation_name(node: Node) -> &'static str {
    match node {
        Node::Unary(f, _) => match f {
            Func1::Neg => "this negation",
            Func1::Abs => "this absolute value",
            Func1::Sqrt => "this square root",
            Func1::Exp => "this exponential",
            Func1::Ln => "this logarithm",
            Func1::Sin => "this sine",
            Func1::Cos => "this cosine",
            Func1::Tan => "this tangent",
            Func1::Not => "this negated condition",
        },
        Node::Binary(f, _, _) => match f {
            Func2::Add => "this sum",
            Func2::Sub => "this difference",
            Func2::Mul => "this product",
            Func2::Div => "this division",
            Func2::Pow => "this power",
            Func2::Min => "this minimum",
            Func2::Max => "this maximum",
            Func2::Lt | Func2::Le | Func2::Eq | Func2::Ne => "this comparison",
        },
        Node::Select(..) => "this choice",
        Node::State(_) => "this state",
        Node::Input(_) => "this input",
        Node::Param(_) => "this parameter",
        _ => "this value",
    }
}
