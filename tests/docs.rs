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

/// The ```stow blocks before the diagnostics chapter.
fn examples_before_diagnostics(doc: &str) -> Vec<String> {
    let before = doc.split("\n## Diagnostics").next().unwrap_or(doc);
    before.split("```stow\n").skip(1).filter_map(|b| b.split("```").next()).map(String::from).collect()
}

#[test]
fn every_example_parses() {
    let doc = language_md();
    let examples = examples_before_diagnostics(&doc);
    assert!(examples.len() > 20, "found {} examples", examples.len());
    for example in examples {
        let mut sources = stow::diag::SourceMap::new();
        let file = sources.add("example.stow", example.clone());
        let mut diags = stow::diag::Diagnostics::new();
        let _ = stow::syntax::parse_file(file, &example, &mut diags);
        let diags = diags.into_vec();
        assert!(
            diags.is_empty(),
            "an example does not parse:\n{example}\n{}",
            stow::diag::render(&sources, &diags, stow::diag::Style::Plain)
        );
    }
}

/// The drop test on this page is the shipped one.
#[test]
fn the_first_example_is_the_drop_test() {
    let doc = language_md();
    let first = examples_before_diagnostics(&doc).into_iter().next().expect("an example");
    let shipped = std::fs::read_to_string(crate_root().join("models/drop_test.stow")).expect("readable");
    let body = |t: &str| t.lines().filter(|l| !l.starts_with("//!")).collect::<Vec<_>>().join("\n");
    assert_eq!(body(&first), body(&shipped));
}

#[test]
fn the_limits_are_the_implementations() {
    let doc = language_md();
    let section = doc.split("\n## Limits").nth(1).expect("a `## Limits` section");
    let section = section.split("\n## ").next().unwrap_or(section);
    let value = |limit: &str| {
        section
            .lines()
            .find(|l| l.starts_with(&format!("| {limit} |")))
            .and_then(|l| l.split('|').nth(2))
            .map(|v| v.trim().replace(',', ""))
            .unwrap_or_else(|| panic!("no row `{limit}` in the limits"))
    };
    assert_eq!(value("nesting depth of brackets and expressions"), stow::syntax::MAX_DEPTH.to_string());
    assert_eq!(value("model file size"), format!("{} MiB", stow::syntax::MAX_FILE_BYTES >> 20));
    assert_eq!(value("particles per cargo"), stow::sema::MAX_PARTICLES.to_string());
    assert_eq!(value("loop iterations per model"), stow::sema::MAX_ITERATIONS.to_string());
    assert_eq!(value("nested imports"), stow::sema::MAX_IMPORT_DEPTH.to_string());
    assert_eq!(value("output samples per run"), stow::run::MAX_SAMPLES.to_string());
    assert_eq!(value("output values per run without `--force`"), stow::run::MAX_OUTPUT_VALUES.to_string());
    assert_eq!(value("integration steps per run"), stow::solve::Options::default().max_steps.to_string());
    assert_eq!(value("motion table samples"), stow::motion::MAX_TABLE_SAMPLES.to_string());
    assert_eq!(
        value("samples a channel needs for spike detection"),
        stow::motion::spikes::MIN_SPIKE_SAMPLES.to_string()
    );
}

/// The messages shown for the codes without a `stow` example (they need more than one file
/// of text, or a run) are the ones the special cases of `check` and the run fixtures produce.
#[test]
fn messages_shown_without_an_example_are_produced() {
    let doc = language_md();
    let mut outcomes = crate::check::outcomes_beyond_fixtures();
    for stage in ["run/err", "run/ok"] {
        let folder = crate::support::crate_root().join("tests/fixtures").join(stage);
        for file in crate::support::stow_files(&folder) {
            let name = file.file_name().expect("a name").to_owned();
            let run = crate::run::run_in_folder(
                &folder,
                std::path::Path::new(&name),
                stow::pipeline::BackendKind::Interpreter,
            );
            outcomes.push(run.outcome);
        }
    }
    let produced: Vec<String> =
        outcomes.iter().flat_map(|o| o.short().lines().map(String::from).collect::<Vec<_>>()).collect();
    for s in code_sections(&doc) {
        if s.example.is_some() {
            continue;
        }
        let Some(message) = s.message else { continue };
        assert!(
            produced.iter().any(|l| l.ends_with(&message)),
            "{}: `{message}` is produced by none of:\n{}",
            s.code,
            produced.join("\n")
        );
    }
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
