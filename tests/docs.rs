//! `docs/language.md` against the implementation: the unit table lists exactly the units
//! of `src/sema/units.rs` with their SI factors and dimensions, and every diagnostic
//! section's example produces its code and the message the section shows.

use stow::sema::units::UNITS;

use crate::support::{check_text, crate_root};

fn language_md() -> String {
    std::fs::read_to_string(crate_root().join("docs/language.md")).expect("docs/language.md exists")
}

/// The rows of the table under the `## Units` heading: (unit, SI factor, SI unit).
fn unit_rows(doc: &str) -> Vec<(String, String, String)> {
    let section = doc.split("\n## Units").nth(1).expect("a `## Units` section");
    let section = section.split("\n## ").next().unwrap_or(section);
    section
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| {
            let cells: Vec<String> =
                l.trim_matches('|').split('|').map(|c| c.trim().trim_matches('`').to_string()).collect();
            (cells[0].clone(), cells[2].clone(), cells[3].clone())
        })
        .collect()
}

#[test]
fn the_unit_table_is_the_implementations() {
    let doc = language_md();
    let rows = unit_rows(&doc);
    let documented: Vec<&str> = rows.iter().map(|r| r.0.as_str()).collect();
    let mut expected: Vec<&str> = UNITS.iter().map(|u| u.name).collect();
    expected.push("km/h");
    assert_eq!(documented, expected, "the table must list every unit of units.rs, in its order, then km/h");
    for (name, factor, si) in &rows {
        if name == "km/h" {
            continue;
        }
        let unit = stow::sema::units::unit(name).expect("a known unit");
        let documented_factor: f64 = match factor.as_str() {
            "π/180" => std::f64::consts::PI / 180.0,
            f => f.parse().unwrap_or_else(|_| panic!("{name}: factor `{f}` is not a number")),
        };
        assert_eq!(documented_factor, unit.factor, "{name}: factor");
        assert_eq!(si, &unit.dim.si_unit(), "{name}: SI unit");
    }
}

/// A `### CODE` section of the diagnostics chapter: its code, its first `stow` example and
/// the first line of its `text` block (the message the example gives).
struct CodeSection {
    code: String,
    example: Option<String>,
    message: Option<String>,
}

fn code_sections(doc: &str) -> Vec<CodeSection> {
    let mut sections = Vec::new();
    for part in doc.split("\n### ").skip(1) {
        let code = part.split_whitespace().next().unwrap_or_default().trim_matches('`').to_string();
        if !(code.len() == 5 && (code.starts_with('E') || code.starts_with('W'))) {
            continue;
        }
        let part = part.split("\n## ").next().unwrap_or(part);
        let block = |tag: &str| {
            part.split(&format!("```{tag}\n")).nth(1).and_then(|b| b.split("```").next()).map(String::from)
        };
        let message = block("text").and_then(|b| b.lines().next().map(String::from));
        sections.push(CodeSection { code, example: block("stow"), message });
    }
    sections
}

#[test]
fn every_diagnostic_example_gives_its_code_and_message() {
    let doc = language_md();
    let sections = code_sections(&doc);
    assert!(sections.len() > 40, "found {} code sections", sections.len());
    let mut failures = Vec::new();
    for s in &sections {
        let Some(example) = &s.example else { continue };
        let outcome = check_text(example.clone());
        let short = outcome.short();
        if !outcome.codes().contains(&s.code.as_str()) {
            failures.push(format!("{}: the example gives {:?}:\n{short}", s.code, outcome.codes()));
            continue;
        }
        match &s.message {
            None => failures.push(format!("{}: no ```text block with the message", s.code)),
            Some(message) if !short.lines().any(|l| l.ends_with(message.as_str())) => {
                failures.push(format!("{}: `{message}` is not among:\n{short}", s.code))
            }
            Some(_) => {}
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
