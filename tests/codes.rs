//! Every diagnostic code `Problem::code` can return is documented in `docs/language.md`,
//! and is either produced by at least one fixture (or one of the few cases that need more
//! than a fixture file, see `check::outcomes_beyond_fixtures`), or listed below as not
//! reachable yet, with the reason.

use std::collections::BTreeSet;
use std::path::Path;

use stow::sema::Purpose;

use crate::support::{check_in_folder, crate_root, stow_files};

/// Codes no input can produce yet, and why. A code that becomes reachable must leave this
/// list (the test below fails if a listed code is produced).
const NOT_REACHABLE: &[(&str, &str)] = &[];

/// The codes in the `code` match of `src/diag/problem.rs`, read from the source so a new variant
/// cannot be forgotten here.
fn all_codes() -> BTreeSet<String> {
    let source = include_str!("../src/diag/problem.rs");
    let start = source.find("pub fn code(&self)").expect("diag/problem.rs has Problem::code");
    let end = start + source[start..].find("pub fn severity").expect("code() is followed by severity()");
    let body = &source[start..end];
    let codes: BTreeSet<String> = body
        .split('"')
        .skip(1)
        .step_by(2)
        .filter(|s| s.len() == 5 && (s.starts_with('E') || s.starts_with('W')))
        .map(String::from)
        .collect();
    assert!(codes.len() > 40, "found only {codes:?}");
    codes
}

/// Every code some fixture or special case produces.
fn exercised_codes() -> BTreeSet<String> {
    let mut codes = BTreeSet::new();
    let fixtures = crate_root().join("tests/fixtures");
    // Not `parse/ok`: those files are not scenarios, and what they provoke is beside the point.
    for stage in ["run/err", "run/ok"] {
        let folder = fixtures.join(stage);
        for file in stow_files(&folder) {
            let name = file.file_name().expect("a name").to_owned();
            let run = crate::run::run_in_folder(
                &folder,
                Path::new(&name),
                stow::pipeline::BackendKind::Interpreter,
            );
            codes.extend(run.outcome.codes().into_iter().map(String::from));
        }
    }
    for stage in ["parse/err", "check/err", "check/ok"] {
        let folder = fixtures.join(stage);
        for file in stow_files(&folder) {
            let name = file.file_name().expect("a name").to_owned();
            let outcome = check_in_folder(&folder, Path::new(&name), Purpose::Check, &[]);
            codes.extend(outcome.codes().into_iter().map(String::from));
        }
    }
    for outcome in crate::check::outcomes_beyond_fixtures() {
        codes.extend(outcome.codes().into_iter().map(String::from));
    }
    codes
}

#[test]
fn every_code_is_exercised_or_explained() {
    let exercised = exercised_codes();
    let mut problems = Vec::new();
    for code in all_codes() {
        let listed = NOT_REACHABLE.iter().find(|(c, _)| *c == code);
        match (exercised.contains(&code), listed) {
            (true, Some(_)) => problems.push(format!("{code} is exercised: remove it from NOT_REACHABLE")),
            (false, None) => problems.push(format!("{code} is exercised by no fixture")),
            _ => {}
        }
    }
    for (code, _) in NOT_REACHABLE {
        if !all_codes().contains(*code) {
            problems.push(format!("{code} is listed as not reachable but is not a code"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn every_code_is_documented() {
    let doc =
        std::fs::read_to_string(crate_root().join("docs/language.md")).expect("docs/language.md exists");
    let headings: BTreeSet<String> = doc
        .lines()
        .filter_map(|l| l.strip_prefix("### "))
        .filter_map(|l| l.split_whitespace().next())
        .map(|c| c.trim_matches('`').to_string())
        .collect();
    let missing: Vec<String> = all_codes().into_iter().filter(|c| !headings.contains(c)).collect();
    assert!(missing.is_empty(), "codes without a `### CODE` section in docs/language.md: {missing:?}");
    for (code, _) in NOT_REACHABLE {
        let section = doc.split(&format!("### {code}")).nth(1).unwrap_or_default();
        let section = section.split("\n### ").next().unwrap_or_default();
        assert!(
            section.to_lowercase().contains("not reported yet"),
            "{code}: the docs must say it is not reported yet"
        );
    }
}
