//! Unit tests of the parser: precedence, units, recovery, depth bounds.

use super::*;

fn parse(text: &str) -> (File, Diagnostics) {
    let mut diags = Diagnostics::new();
    let file = parse_file(FileId(0), text, &mut diags);
    (file, diags)
}

fn expr_of(text: &str) -> Expr {
    let (file, diags) = parse(&format!("param x = {text}\n"));
    assert!(!diags.has_errors(), "{text}: {:?}", diags.as_slice());
    match file.items.into_iter().next().map(|i| i.kind) {
        Some(ItemKind::Param { value, .. }) => value,
        other => panic!("not a param: {other:?}"),
    }
}

fn show(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Number(v) => format!("{v}"),
        ExprKind::Name(n) => n.clone(),
        ExprKind::Neg(x) => format!("(-{})", show(x)),
        ExprKind::Binary { op, left, right } => {
            format!("({} {} {})", show(left), op.symbol(), show(right))
        }
        ExprKind::Quantity { value, unit } => format!("[{} {}]", show(value), unit.text),
        ExprKind::Field { base, field } => format!("{}.{}", show(base), field.name),
        ExprKind::Call { callee, args } => {
            format!("{}({})", callee.name, args.iter().map(|a| show(&a.value)).collect::<Vec<_>>().join(", "))
        }
        ExprKind::Range { lo, hi } => format!("{}..{}", show(lo), show(hi)),
        other => format!("{other:?}"),
    }
}

#[test]
fn precedence_and_associativity() {
    assert_eq!(show(&expr_of("1 + 2 * 3")), "(1 + (2 * 3))");
    assert_eq!(show(&expr_of("1 - 2 - 3")), "((1 - 2) - 3)");
    assert_eq!(show(&expr_of("2 ^ 3 ^ 2")), "(2 ^ (3 ^ 2))");
    assert_eq!(show(&expr_of("-2 ^ 2")), "(-(2 ^ 2))");
    assert_eq!(show(&expr_of("a / b <= 0.003")), "((a / b) <= 0.003)");
}

#[test]
fn units_bind_to_numbers() {
    assert_eq!(show(&expr_of("0.1 MPa/N * load")), "([0.1 MPa/N] * load)");
    assert_eq!(show(&expr_of("12.6 kg / 9")), "([12.6 kg] / 9)");
    assert_eq!(show(&expr_of("9 * 59 N/mm")), "(9 * [59 N/mm])");
    assert_eq!(show(&expr_of("2000 N*s/m")), "[2000 N*s/m]");
    assert_eq!(show(&expr_of("9.81 m/s^2")), "[9.81 m/s^2]");
    assert_eq!(show(&expr_of("91 kg * box.specific_force")), "([91 kg] * box.specific_force)");
    assert_eq!(show(&expr_of("1.3 .. 1.5")), "1.3..1.5");
}

#[test]
fn every_item_is_parsed_after_an_error() {
    let (file, diags) = parse("param a = \nparam b = 2\nmodel m( { }\nparam c = 3\n");
    assert_eq!(diags.error_count(), 2, "{:?}", diags.as_slice());
    assert_eq!(file.items.len(), 2);
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let text = format!("param x = {}1{}\n", "(".repeat(10_000), ")".repeat(10_000));
    let (_, diags) = parse(&text);
    assert!(diags.as_slice().iter().any(|d| matches!(d.problem, Problem::NestingTooDeep { .. })));
    let long = format!("param x = 1{}\n", " ^ 2".repeat(100_000));
    let (_, diags) = parse(&long);
    assert!(diags.as_slice().iter().any(|d| matches!(d.problem, Problem::NestingTooDeep { .. })));
    let negs = format!("param x = {}1\n", "- ".repeat(100_000));
    let (_, diags) = parse(&negs);
    assert!(diags.as_slice().iter().any(|d| matches!(d.problem, Problem::NestingTooDeep { .. })));
}

#[test]
fn unknown_units_are_named() {
    let (_, diags) = parse("param x = 5 mmm\n");
    assert_eq!(
        diags.as_slice()[0].problem,
        Problem::UnknownUnit { name: "mmm".into(), suggestion: Some("mm".into()) }
    );
}

#[test]
fn out_of_range_numbers_are_errors() {
    let (_, diags) = parse("param x = 1e400\nparam y = 1e-400\nparam z = 0.0e5\n");
    assert_eq!(diags.error_count(), 2);
}

#[test]
fn a_node_that_could_not_be_built_is_an_error_node() {
    let (file, diags) = parse("param x = 1e400\nparam y = 2 * 1e-400\n");
    assert_eq!(diags.error_count(), 2);
    let values: Vec<&Expr> = file
        .items
        .iter()
        .filter_map(|i| match &i.kind {
            ItemKind::Param { value, .. } => Some(value),
            _ => None,
        })
        .collect();
    assert_eq!(values[0].kind, ExprKind::Error);
    assert!(matches!(&values[1].kind, ExprKind::Binary { right, .. } if right.kind == ExprKind::Error));
    // `emit --ast` writes it as the word "error", not as a number.
    let json = serde_json::to_value(&file).expect("the tree serialises");
    assert_eq!(json["items"][0]["kind"]["value"]["kind"], "error");
}
