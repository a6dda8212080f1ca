//! The parse-stage fixtures: `fixtures/parse/err/*.stow` must each give at least one error
//! (checked as `stow check` does, so the snapshot is what an author sees), and
//! `fixtures/parse/ok/*.stow` must parse without a diagnostic (the snapshot is an outline of
//! the syntax tree with every operation parenthesised). These are the only syntax-tree
//! snapshots: the shipped files are pinned by their results (`shipped`), and `cli` checks
//! that `stow emit --ast` prints the tree as JSON.

use std::fmt::Write as _;
use std::path::Path;

use stow::diag::{Diagnostics, SourceMap};
use stow::sema::Purpose;
use stow::syntax::ast::{
    Arg, Block, Element, ElementKind, Endpoint, Expr, ExprKind, File, ItemKind, ParamDecl,
};

use crate::support::{check_in_folder, diagnostic_snapshot};

/// Runs `f` and turns a panic into a failure that names the fixture.
pub fn no_panic<T>(what: &Path, f: impl FnOnce() -> T + std::panic::UnwindSafe) -> T {
    match std::panic::catch_unwind(f) {
        Ok(v) => v,
        Err(_) => panic!("{} made the compiler panic", what.display()),
    }
}

#[test]
fn parse_errors() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots/parse");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        insta::glob!("fixtures/parse/err", "*.stow", |path| {
            let folder = path.parent().expect("a fixture is in a folder");
            let name = Path::new(path.file_name().expect("a fixture has a name"));
            let source = std::fs::read(path).expect("fixtures are readable");
            let outcome = no_panic(path, || check_in_folder(folder, name, Purpose::Check, &[]));
            assert!(outcome.errors() > 0, "{} gave no error:\n{}", path.display(), outcome.rendered());
            insta::assert_snapshot!("err", diagnostic_snapshot(&source, &outcome));
        });
    });
}

#[test]
fn parse_ok() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots/parse");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        insta::glob!("fixtures/parse/ok", "*.stow", |path| {
            let text = std::fs::read_to_string(path).expect("ok fixtures are UTF-8");
            let mut sources = SourceMap::new();
            let file = sources.add(path.display().to_string(), text.clone());
            let (tree, diags) = no_panic(path, || {
                let mut diags = Diagnostics::new();
                let tree = stow::syntax::parse_file(file, &text, &mut diags);
                (tree, diags.into_vec())
            });
            assert!(
                diags.is_empty(),
                "{} should parse cleanly:\n{}",
                path.display(),
                stow::diag::render(&sources, &diags, stow::diag::Style::Plain)
            );
            insta::assert_snapshot!(
                "ok",
                format!("---- source ----\n{text}---- outline ----\n{}", outline(&tree))
            );
        });
    });
}

/// The tree as indented text with every expression fully parenthesised, so precedence,
/// associativity and the binding of units can be read at a glance.
fn outline(file: &File) -> String {
    let mut out = String::new();
    for d in &file.docs {
        let _ = writeln!(out, "//! {d}");
    }
    for item in &file.items {
        for d in &item.docs {
            let _ = writeln!(out, "/// {d}");
        }
        let line = match &item.kind {
            ItemKind::Use { path } => {
                format!("use {}", path.iter().map(|p| p.name.as_str()).collect::<Vec<_>>().join("."))
            }
            ItemKind::Param { name, value } => format!("param {} = {}", name.name, expr(value)),
            ItemKind::Model(m) => {
                let _ = writeln!(out, "model {}({})", m.name.name, params(&m.params));
                elements(&mut out, &m.body, 1);
                continue;
            }
            ItemKind::Material(m) => {
                let _ = writeln!(out, "material {}({})", m.name.name, params(&m.params));
                block(&mut out, &m.body, 1);
                continue;
            }
            ItemKind::Vehicle { name, body } => {
                let _ = writeln!(out, "vehicle {}", name.name);
                block(&mut out, body, 1);
                continue;
            }
            ItemKind::Mount { name, vehicle, body } => {
                let _ = writeln!(out, "mount {} on {}", name.name, vehicle.name);
                block(&mut out, body, 1);
                continue;
            }
            ItemKind::Cargo { name, model, args, mount, body } => {
                let _ = writeln!(
                    out,
                    "cargo {} = {}({}) in {}",
                    name.name,
                    model.name,
                    arguments(args),
                    mount.name
                );
                block(&mut out, body, 1);
                continue;
            }
            ItemKind::Output { name, value } => format!("output {} = {}", name.name, expr(value)),
            ItemKind::Simulate { body } => {
                let _ = writeln!(out, "simulate");
                block(&mut out, body, 1);
                continue;
            }
            ItemKind::Fatigue { name, body } => {
                let _ = writeln!(out, "fatigue {}", name.name);
                block(&mut out, body, 1);
                continue;
            }
        };
        let _ = writeln!(out, "{line}");
    }
    out
}

fn params(params: &[ParamDecl]) -> String {
    let list: Vec<String> = params
        .iter()
        .map(|p| match &p.default {
            Some(d) => format!("{} = {}", p.name.name, expr(d)),
            None => p.name.name.clone(),
        })
        .collect();
    list.join(", ")
}

fn arguments(args: &[Arg]) -> String {
    let list: Vec<String> = args
        .iter()
        .map(|a| match &a.name {
            Some(n) => format!("{} = {}", n.name, expr(&a.value)),
            None => expr(&a.value),
        })
        .collect();
    list.join(", ")
}

fn endpoint(e: &Endpoint) -> String {
    match &e.index {
        Some(i) => format!("{}[{}]", e.name.name, expr(i)),
        None => e.name.name.clone(),
    }
}

fn elements(out: &mut String, body: &[Element], depth: usize) {
    let pad = "    ".repeat(depth);
    for el in body {
        for d in &el.docs {
            let _ = writeln!(out, "{pad}/// {d}");
        }
        match &el.kind {
            ElementKind::Particle { name, len, body } => {
                let len = len.as_ref().map_or(String::new(), |l| format!("[{}]", expr(l)));
                let _ = writeln!(out, "{pad}particle {}{len}", name.name);
                block(out, body, depth + 1);
            }
            ElementKind::Spring { a, b, body } | ElementKind::Damper { a, b, body } => {
                let kind = if matches!(el.kind, ElementKind::Spring { .. }) { "spring" } else { "damper" };
                let _ = writeln!(out, "{pad}{kind} {} -- {}", endpoint(a), endpoint(b));
                block(out, body, depth + 1);
            }
            ElementKind::Contact { name, particle, surface, body } => {
                let _ =
                    writeln!(out, "{pad}contact {}: {} on {}", name.name, endpoint(particle), surface.name);
                block(out, body, depth + 1);
            }
            ElementKind::Output { name, value } => {
                let _ = writeln!(out, "{pad}output {} = {}", name.name, expr(value));
            }
            ElementKind::Let { name, value } => {
                let _ = writeln!(out, "{pad}let {} = {}", name.name, expr(value));
            }
            ElementKind::For { var, lo, hi, body } => {
                let _ = writeln!(out, "{pad}for {} in {}..{}", var.name, expr(lo), expr(hi));
                elements(out, body, depth + 1);
            }
        }
    }
}

fn block(out: &mut String, b: &Block, depth: usize) {
    let pad = "    ".repeat(depth);
    for p in &b.properties {
        let _ = writeln!(out, "{pad}{} = {}", p.name.name, expr(&p.value));
    }
    for c in &b.cases {
        let _ = writeln!(out, "{pad}case {}", c.name.name);
        block(out, &c.body, depth + 1);
    }
}

/// An expression with every operation in parentheses and every quantity in brackets.
fn expr(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Number(v) => format!("{v}"),
        ExprKind::Quantity { value, unit } => {
            let factors: Vec<String> =
                unit.factors.iter().map(|f| format!("{}^{}", f.name, f.power)).collect();
            format!("[{} {}]", expr(value), factors.join(" "))
        }
        ExprKind::Vector(items) => format!("<{}>", items.iter().map(expr).collect::<Vec<_>>().join(", ")),
        ExprKind::Str(s) => format!("{s:?}"),
        ExprKind::Name(n) => n.clone(),
        ExprKind::Field { base, field } => format!("{}.{}", expr(base), field.name),
        ExprKind::Index { base, index } => format!("{}[{}]", expr(base), expr(index)),
        ExprKind::Call { callee, args } => format!("{}({})", callee.name, arguments(args)),
        ExprKind::Neg(x) => format!("(-{})", expr(x)),
        ExprKind::Binary { op, left, right } => format!("({} {} {})", expr(left), op.symbol(), expr(right)),
        ExprKind::If { cond, then, otherwise } => {
            format!("(if {} then {} else {})", expr(cond), expr(then), expr(otherwise))
        }
        ExprKind::Range { lo, hi } => format!("({} .. {})", expr(lo), expr(hi)),
        ExprKind::Record(props) => {
            let list: Vec<String> =
                props.iter().map(|p| format!("{} = {}", p.name.name, expr(&p.value))).collect();
            format!("{{{}}}", list.join(", "))
        }
        ExprKind::Error => "<error>".into(),
    }
}
