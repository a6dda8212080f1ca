//! Hostile inputs, generated here rather than committed: huge files, deep nesting, long
//! operator chains, random bytes and random token soup, import cycles, a missing root file.
//! None may panic, overflow the stack or hang; each must end in a diagnostic (or a clean
//! result, for the random inputs that happen to be valid).

use std::path::Path;

use proptest::prelude::*;
use stow::sema::{MemoryLoader, Purpose};

use crate::support::{Outcome, check_text, check_with};

fn assert_reports(outcome: &Outcome, code: &str) {
    assert!(
        outcome.codes().contains(&code),
        "expected {code}, got {:?}:\n{}",
        outcome.codes(),
        outcome.short().chars().take(4000).collect::<String>()
    );
    assert!(outcome.checked.is_none());
}

#[test]
fn a_ten_megabyte_file_is_refused_not_parsed() {
    let line = "param x = (1 + 2) * 3 mm   // filler\n";
    let text = line.repeat(10 * 1024 * 1024 / line.len() + 1);
    assert!(text.len() > 10 * 1024 * 1024);
    let outcome = check_text(text);
    assert_reports(&outcome, "E0106");
    assert_eq!(outcome.diagnostics.len(), 1, "{}", outcome.short());
    assert!(outcome.rendered().contains("the file is 10.0 MiB large; a model file may be at most 4.0 MiB"));
}

#[test]
fn a_file_at_the_size_limit_is_parsed() {
    let limit = stow::syntax::MAX_FILE_BYTES;
    let mut text = "// padding\n".repeat((limit - 100) / 11);
    text.push_str("model m() { }\n");
    assert!(text.len() <= limit);
    let outcome = check_text(text);
    assert_eq!(outcome.errors(), 0, "{}", outcome.short());
}

#[test]
fn a_hundred_thousand_nested_parentheses() {
    let n = 100_000;
    let text = format!("param x = {}1{}\n", "(".repeat(n), ")".repeat(n));
    assert_reports(&check_text(text), "E0103");
}

#[test]
fn a_hundred_thousand_unclosed_parentheses() {
    let text = format!("param x = {}1\n", "(".repeat(100_000));
    let outcome = check_text(text);
    assert!(outcome.errors() > 0);
}

#[test]
fn a_hundred_thousand_nested_braces_and_brackets() {
    let n = 100_000;
    let text = format!("param x = {}1{}\n", "{a = ".repeat(n), "}".repeat(n));
    assert_reports(&check_text(text), "E0103");
    let text = format!("param x = a{}\n", "[b".repeat(n) + &"]".repeat(n));
    assert_reports(&check_text(text), "E0103");
}

#[test]
fn a_hundred_thousand_minus_signs() {
    let text = format!("param x = {}1\n", "-".repeat(100_000));
    assert_reports(&check_text(text), "E0103");
    let text = format!("param x = {}1\n", "- ".repeat(100_000));
    assert_reports(&check_text(text), "E0103");
}

#[test]
fn a_hundred_thousand_term_power_chain() {
    let text = format!("param x = 1{}\n", " ^ 1".repeat(100_000));
    assert_reports(&check_text(text), "E0103");
}

#[test]
fn a_hundred_thousand_term_sum_is_too_deep_too() {
    // Left-associative chains nest as deeply as right-associative ones.
    let text = format!("param x = 1{}\n", " + 1".repeat(100_000));
    assert_reports(&check_text(text), "E0103");
}

#[test]
fn sixty_four_levels_are_allowed() {
    let depth = stow::syntax::MAX_DEPTH;
    // Each pair of parentheses around a sum adds one level to the tree: keep under the limit.
    let text = format!("param x = {}1{}\n", "(".repeat(depth - 2), ")".repeat(depth - 2));
    let outcome = check_text(text);
    assert!(!outcome.codes().contains(&"E0103"), "{}", outcome.short());
}

#[test]
fn an_import_cycle_between_two_files_is_reported() {
    let mut loader = MemoryLoader::new()
        .with("root.stow", "use first\nmodel r() { }\n")
        .with("first.stow", "use second\nmodel f() { }\n")
        .with("second.stow", "use first\nmodel s() { }\n");
    let outcome = check_with(&mut loader, Path::new("root.stow"), Purpose::Check, &[]);
    assert_reports(&outcome, "E0206");
}

/// Every token of the language, and a few that are not, for the token-soup property.
#[rustfmt::skip]
const TOKENS: &[&str] = &[
    "use", "param", "model", "material", "vehicle", "mount", "cargo", "output", "simulate", "fatigue",
    "particle", "spring", "damper", "contact", "let", "for", "in", "on", "shelf", "case", "if", "else",
    "{", "}", "(", ")", "[", "]", ",", ";", "\n", "=", "==", "!=", "<", "<=", ">", ">=", "+", "-", "*",
    "/", "^", "..", "--", ":", ".", "x", "p", "i", "upper", "lower", "floor", "bag", "box", "ground",
    "mass", "stiffness", "damping", "law", "start", "velocity", "until", "sample", "rtol", "motion",
    "at", "normal", "stationary", "table", "course", "drop", "settled", "end", "flexible", "rigid",
    "0", "1", "2.5", ".5", "1e400", "1e-400", "1e9", "50", "mm", "m", "kg", "N/m", "N*s/m", "s",
    "kHz", "gn", "deg", "m^2", "\"a.csv\"", "\"\\q\"", "\"", "sqrt", "exp", "ln", "min", "max", "abs",
    "sand_bag", "steel_uml", "use cargo.sand_bag\n", "strain_life", "load", "stress", "repeats",
    "safety", "miner", "total", "n", "0..3", "p[0]", "p[i]", "//c\n", "///d\n", "//!f\n", "\u{b2}", "\u{0}",
    "\t", "\r\n",
];

/// A valid scenario to splice token soup into, so the checker gets past the parser.
const SCENARIO: &str = "use cargo.sand_bag
use materials.steel_uml
param height = 50 mm
model pair(k = 1 kN/m) {
    particle p[2] { mass = 1 kg }
    for i in 0..1 { spring p[i] -- p[i + 1] { stiffness = k } }
    contact floor: p[0] on shelf { stiffness = 100 kN/m }
    output force = floor.force
}
vehicle ground { motion = stationary }
mount tray on ground { at = (0, 0, 0) m; normal = (0, 0, 1) }
cargo bag = sand_bag(total = 91 kg) in tray { start = drop(height) }
cargo two = pair() in tray { start = settled }
output contact = bag.force
simulate { until = 1 s; sample = 1 kHz }
fatigue hole {
    material = steel_uml(uts = 300 MPa)
    stress = 0.1 MPa/N * load
    case a { load = bag.force }
}
";

fn soup() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(TOKENS), 0..120).prop_map(|t| t.join(" "))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        let outcome = check_text(bytes);
        let _ = outcome.rendered();
    }

    #[test]
    fn arbitrary_token_soup_never_panics(text in soup()) {
        let outcome = check_text(text);
        let _ = outcome.rendered();
    }

    #[test]
    fn token_soup_spliced_into_a_scenario_never_panics(
        at in 0..SCENARIO.len(),
        cut in 0usize..30,
        text in soup(),
    ) {
        let at = (0..=at).rev().find(|&i| SCENARIO.is_char_boundary(i)).unwrap_or(0);
        let end = (at + cut).min(SCENARIO.len());
        let end = (end..=SCENARIO.len()).find(|&i| SCENARIO.is_char_boundary(i)).unwrap_or(SCENARIO.len());
        let spliced = format!("{}{}{}", &SCENARIO[..at], text, &SCENARIO[end..]);
        let outcome = check_text(spliced);
        let _ = outcome.rendered();
        let _ = outcome.short();
    }

    #[test]
    fn arbitrary_strings_never_panic(text in "\\PC{0,300}") {
        let outcome = check_text(text);
        let _ = outcome.rendered();
    }
}

#[test]
fn the_splice_base_is_a_valid_scenario() {
    let outcome = check_text(SCENARIO);
    assert_eq!(outcome.errors(), 0, "{}", outcome.rendered());
    assert!(outcome.checked.is_some());
}

/// Items that start with a character of more than one byte (regression: the parser sliced
/// the text in the middle of it and panicked).
#[test]
fn items_starting_with_a_multibyte_character() {
    for text in ["²", "• param x = 1\n", "param x = 1\n€\nparam y = 2\n", "é"] {
        let outcome = check_text(text);
        assert!(outcome.codes().contains(&"E0101"), "{text:?}: {}", outcome.short());
    }
}

/// A UTF-8 byte order mark is not part of the text.
#[test]
fn a_byte_order_mark_is_ignored() {
    let outcome = check_text("\u{feff}model m() { }\n");
    assert_eq!(outcome.diagnostics, vec![], "{}", outcome.short());
}

/// `else if` chains are a repetition in the grammar and are folded without recursion
/// (regression: 5,000 of them overflowed the stack).
#[test]
fn a_hundred_thousand_else_ifs() {
    for n in [1_000, 5_000, 100_000] {
        let text = format!("param x = {}{{ 2 }}\n", "if 1 < 2 { 1 } else ".repeat(n));
        assert_reports(&check_text(text), "E0103");
    }
}

#[test]
fn a_long_else_if_chain_within_the_limit_is_accepted() {
    // Each `if` adds a level above its condition `1 < 2`, which is two deep itself.
    let n = stow::syntax::MAX_DEPTH - 2;
    let text = format!("param x = {}{{ 2 }}\n", "if 1 < 2 { 1 } else ".repeat(n));
    let outcome = check_text(text);
    assert!(!outcome.codes().contains(&"E0103"), "{}", outcome.short());
}

/// Long chains of `.field` and `[index]` are cut off as soon as they are too deep
/// (regression: 100,000 fields built a tree whose drop overflowed the stack).
#[test]
fn a_hundred_thousand_fields_and_indices() {
    let text = format!("param x = a{}\n", ".b".repeat(100_000));
    assert_reports(&check_text(text), "E0103");
    let text = format!("param x = a{}\n", "[1]".repeat(100_000));
    assert_reports(&check_text(text), "E0103");
}

/// One excursion past the depth limit is one error, however the expression goes on.
#[test]
fn too_deep_is_reported_once() {
    for text in [
        format!("model m() {{ let x = {}1 + 1 }}\n", "-".repeat(100)),
        format!("model m() {{ let x = {}{{ 2 }} + 1 }}\n", "if 1 < 2 { 1 } else ".repeat(100)),
        format!("model m() {{ let x = a{} * 2 }}\n", ".b".repeat(100)),
        format!("model m() {{ let x = 1{} }}\n", " ^ 1".repeat(100)),
    ] {
        let outcome = check_text(text);
        assert_eq!(outcome.codes(), ["E0103"], "{}", outcome.short());
    }
}

/// A root file the loader cannot provide is an error (regression: it was the warning
/// W0501, "cannot read the data file", so a check of nothing gave no error).
#[test]
fn a_missing_root_file_is_reported() {
    let mut loader = MemoryLoader::new();
    let outcome = check_with(&mut loader, Path::new("nowhere.stow"), Purpose::Check, &[]);
    assert_eq!(outcome.codes(), ["E0110"]);
    assert!(outcome.checked.is_none());
    assert_eq!(outcome.short(), "nowhere.stow:1:1: error[E0110]: cannot read `nowhere.stow`: no such file\n");
}

/// A file that is not UTF-8 is reported at its first bad byte, wherever that is.
#[test]
fn not_utf8_is_located_at_the_first_bad_byte() {
    for (bytes, line_col) in [
        (&b"\xff"[..], "1:1"),
        (&b"param x = 1\n\xe9t\xe9\n"[..], "2:1"),
        (&b"param x = \"caf\xc3\""[..], "1:15"),
    ] {
        let outcome = check_text(bytes);
        assert_eq!(outcome.codes(), ["E0105"], "{}", outcome.short());
        assert!(
            outcome.short().starts_with(&format!("model.stow:{line_col}: error[E0105]")),
            "{}",
            outcome.short()
        );
        let _ = outcome.rendered();
    }
}

/// The largest cargo allowed: a column of 100,000 particles, checked in linear time
/// (regression: the support check scanned every link for every particle, which took
/// minutes). A slow check shows as a test that does not finish, not as a timing assertion.
#[test]
fn a_column_of_a_hundred_thousand_particles() {
    let text = "use cargo.particle_column
vehicle ground { motion = stationary }
mount tray on ground { at = (0, 0, 0) m; normal = (0, 0, 1) }
cargo column = particle_column(n = 100000) in tray { start = drop(50 mm) }
output top = column.p[99999].q
simulate { until = 1 s }
";
    let outcome = check_text(text);
    assert_eq!(outcome.diagnostics, vec![], "{}", outcome.short());
    let Some(stow::sema::Checked::Scenario(s)) = &outcome.checked else { panic!("not a scenario") };
    assert_eq!(s.cargos[0].particles.len(), 100_000);
    assert_eq!(s.cargos[0].springs.len(), 99_999);
}

/// A file near the size limit made of many small items is checked in linear time
/// (regression: every item recomputed the sorted list of names in scope, and every
/// parameter copied all earlier ones, so 8,000 parameters took half a minute).
#[test]
fn a_hundred_thousand_parameters_and_outputs() {
    let mut text = String::from(
        "model block() {\n    particle body { mass = 1 kg }\n    contact floor: body on shelf { stiffness = 1 MN/m }\n}\n\
         vehicle ground { motion = stationary }\nmount tray on ground { at = (0, 0, 0) m }\n\
         cargo parcel = block() in tray { start = drop(1 mm) }\nsimulate { until = 1 s }\n",
    );
    for i in 0..50_000 {
        text.push_str(&format!("param p{i} = {i} mm\n"));
    }
    for i in 0..50_000 {
        text.push_str(&format!("output o{i} = p{i} * 2\n"));
    }
    assert!(text.len() < stow::syntax::MAX_FILE_BYTES);
    let outcome = check_text(text);
    assert_eq!(outcome.diagnostics, vec![], "{}", outcome.short().chars().take(2000).collect::<String>());
    let Some(stow::sema::Checked::Scenario(s)) = &outcome.checked else { panic!("not a scenario") };
    assert_eq!(s.outputs.len(), 50_000);
}
