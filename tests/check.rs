//! The check-stage fixtures, and the diagnostics no single fixture file can provoke.
//!
//! `fixtures/check/err/*.stow` must each give at least one error; `fixtures/check/ok/*.stow`
//! must give none (warnings are allowed, and shown). Each snapshot shows the source, then the
//! diagnostics exactly as `stow check` prints them without colour; for the clean files, a
//! rounded summary of the checked scenario follows. Helper files that fixtures import live
//! in subfolders, so they are not fixtures themselves.

use std::path::Path;

use stow::diag::Severity;
use stow::sema::{Checked, MemoryLoader, Override, Purpose};

use crate::support::{
    Outcome, check_in_folder, check_text, check_with, crate_root, diagnostic_snapshot, scenario_summary,
};
use crate::syntax::no_panic;

fn check_fixture(path: &Path) -> (Vec<u8>, Outcome) {
    let folder = path.parent().expect("a fixture is in a folder");
    let name = Path::new(path.file_name().expect("a fixture has a name"));
    let source = std::fs::read(path).expect("fixtures are readable");
    let outcome = no_panic(path, || check_in_folder(folder, name, Purpose::Check, &[]));
    (source, outcome)
}

#[test]
fn check_errors() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots/check");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        insta::glob!("fixtures/check/err", "*.stow", |path| {
            let (source, outcome) = check_fixture(path);
            assert!(outcome.errors() > 0, "{} gave no error:\n{}", path.display(), outcome.rendered());
            assert!(outcome.checked.is_none(), "{}: a file with errors gave a result", path.display());
            insta::assert_snapshot!("err", diagnostic_snapshot(&source, &outcome));
        });
    });
}

#[test]
fn check_ok() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots/check");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        insta::glob!("fixtures/check/ok", "*.stow", |path| {
            let (source, outcome) = check_fixture(path);
            assert_eq!(outcome.errors(), 0, "{} should check:\n{}", path.display(), outcome.rendered());
            let mut text = diagnostic_snapshot(&source, &outcome);
            text.push_str("---- checked ----\n");
            match &outcome.checked {
                Some(Checked::Scenario(s)) => text.push_str(&scenario_summary(s)),
                Some(Checked::Library) => text.push_str("a library\n"),
                None => panic!("{}: no errors but no result", path.display()),
            }
            insta::assert_snapshot!("ok", text);
        });
    });
}

/// A scenario around one cargo of the stdlib's `sand_bag`: the base of the tests below.
const BAG_SCENARIO: &str = "use cargo.sand_bag
param height = 50 mm
vehicle ground { motion = stationary }
mount tray on ground { at = (0, 0, 0) m; normal = (0, 0, 1) }
cargo bag = sand_bag() in tray { start = drop(height) }
simulate { until = 1 s }
";

fn set(name: &str, value: &str) -> Override {
    Override { name: name.into(), value: value.into() }
}

/// The outcomes of the diagnostics no fixture file can provoke, for the code coverage test:
/// overrides, a run's stricter check, an import chain, a file over the size limit, a root
/// file that cannot be read, and a file that is not UTF-8 (which this page of Rust cannot
/// hold as text either, so it is not a fixture).
pub fn outcomes_beyond_fixtures() -> Vec<Outcome> {
    let run_text = BAG_SCENARIO.replace("stationary", "table(\"data/missing.csv\")");
    let mut run_loader = MemoryLoader::new().with("drive.stow", run_text);
    vec![
        check_bag_with(&[set("hieght", "80 mm")]),
        check_bag_with(&[set("height", "2 kg")]),
        check_with(&mut run_loader, Path::new("drive.stow"), Purpose::Run, &[]),
        check_with(
            &mut import_chain(stow::sema::MAX_IMPORT_DEPTH + 2),
            Path::new("level0.stow"),
            Purpose::Check,
            &[],
        ),
        check_text("// 10 MiB of comments\n".repeat(10 * 1024 * 1024 / 22 + 1)),
        check_with(&mut MemoryLoader::new(), Path::new("nowhere.stow"), Purpose::Check, &[]),
        check_text(&b"param caf\xe9 = 1\n"[..]),
    ]
}

fn check_bag_with(overrides: &[Override]) -> Outcome {
    let mut loader = MemoryLoader::new().with("drop.stow", BAG_SCENARIO);
    check_with(&mut loader, Path::new("drop.stow"), Purpose::Check, overrides)
}

/// `--set` overrides reach parameters and model arguments (through the library here; the
/// CLI passes them on as they are).
#[test]
fn set_overrides_a_parameter_and_a_model_argument() {
    let outcome = check_bag_with(&[set("height", "80 mm"), set("bag.total", "50 kg")]);
    assert_eq!(outcome.diagnostics, vec![], "{}", outcome.rendered());
    let Some(Checked::Scenario(s)) = &outcome.checked else { panic!("not a scenario") };
    let value = |name: &str| s.params.iter().find(|p| p.name == name).map(|p| p.value);
    assert_eq!(value("height"), Some(0.08));
    assert_eq!(value("bag.total"), Some(50.0));
}

#[test]
fn set_of_an_unknown_parameter_suggests_the_closest() {
    let outcome = check_bag_with(&[set("hieght", "80 mm")]);
    insta::assert_snapshot!(outcome.rendered());
    assert_eq!(outcome.codes(), ["E0601"]);
}

#[test]
fn set_with_the_wrong_dimension_is_refused() {
    let outcome = check_bag_with(&[set("height", "2 kg")]);
    insta::assert_snapshot!(outcome.rendered());
    assert_eq!(outcome.codes(), ["E0602"]);
}

#[test]
fn a_value_made_bad_by_set_names_the_override() {
    // `bag.ratio = 2` makes the upper mass of the stdlib's bag negative: the error is in the
    // library, and its label says which command-line override is behind it.
    let outcome = check_bag_with(&[set("bag.ratio", "2")]);
    assert_eq!(outcome.codes(), ["E0401"], "{}", outcome.rendered());
    let related = &outcome.diagnostics[0].related;
    assert_eq!(related.len(), 1, "{}", outcome.rendered());
    assert_eq!(related[0].1, "`bag.ratio` is set by `--set bag.ratio=2`");
    // Only the overrides the bad value depends on are named: not the drop height.
    let both = check_bag_with(&[set("height", "80 mm"), set("bag.ratio", "2")]);
    let labels: Vec<&str> = both.diagnostics[0].related.iter().map(|(_, l)| l.as_str()).collect();
    assert_eq!(labels, ["`bag.ratio` is set by `--set bag.ratio=2`"], "{}", both.rendered());
}

#[test]
fn set_with_a_syntax_error_is_a_syntax_error_in_the_value() {
    let outcome = check_bag_with(&[set("height", "80 mm +")]);
    insta::assert_snapshot!(outcome.rendered());
    assert!(outcome.codes().contains(&"E0101"), "{}", outcome.rendered());
}

/// A missing data file is a warning for `check` but an error for a run.
#[test]
fn missing_data_file_is_an_error_for_a_run() {
    let text = BAG_SCENARIO.replace("stationary", "table(\"data/missing.csv\")");
    let mut loader = MemoryLoader::new().with("drive.stow", text.clone());
    let for_check = check_with(&mut loader, Path::new("drive.stow"), Purpose::Check, &[]);
    assert_eq!(for_check.codes(), ["W0501"], "{}", for_check.rendered());
    assert!(for_check.checked.is_some());
    let for_run = check_with(&mut loader, Path::new("drive.stow"), Purpose::Run, &[]);
    assert_eq!(for_run.codes(), ["E0502"], "{}", for_run.rendered());
    assert!(for_run.checked.is_none());
    insta::assert_snapshot!(for_run.rendered());
}

/// A chain of files, each importing the next: `level0.stow` imports `level1`, and so on.
fn import_chain(files: usize) -> MemoryLoader {
    let mut loader = MemoryLoader::new();
    for i in 0..files {
        let next = if i + 1 < files { format!("use level{}\n", i + 1) } else { String::new() };
        loader = loader.with(format!("level{i}.stow"), format!("{next}model m{i}() {{ }}\n"));
    }
    loader
}

/// The root file and `MAX_IMPORT_DEPTH` nested imports below it are allowed; one more is not.
#[test]
fn imports_nested_too_deeply_are_refused() {
    let mut loader = import_chain(stow::sema::MAX_IMPORT_DEPTH + 2);
    let outcome = check_with(&mut loader, Path::new("level0.stow"), Purpose::Check, &[]);
    assert_eq!(outcome.codes(), ["E0207"], "{}", outcome.rendered());
    assert!(outcome.checked.is_none());
}

#[test]
fn imports_nested_to_the_limit_are_accepted() {
    let mut loader = import_chain(stow::sema::MAX_IMPORT_DEPTH + 1);
    let outcome = check_with(&mut loader, Path::new("level0.stow"), Purpose::Check, &[]);
    assert_eq!(outcome.errors(), 0, "{}", outcome.rendered());
}

/// The examples of `README`-style use: the shipped drop test with its documented numbers.
#[test]
fn the_drop_test_checks_to_the_papers_numbers() {
    let outcome = check_in_folder(&crate_root(), Path::new("models/drop_test.stow"), Purpose::Check, &[]);
    assert_eq!(outcome.diagnostics, vec![], "{}", outcome.rendered());
    let Some(Checked::Scenario(s)) = &outcome.checked else { panic!("not a scenario") };
    let values: Vec<f64> = s.params.iter().map(|p| p.value).collect();
    let eval = |e| s.pool.eval_params(e, &values).expect("constant");
    let bag = &s.cargos[0];
    // docs/physics.md §6: 91 kg, lower / total = 0.4; k_c = 9 × 59 N/mm; m_s = 12.6 kg / 9.
    approx::assert_relative_eq!(eval(bag.particles[0].mass), 0.6 * 91.0, max_relative = 1e-15);
    approx::assert_relative_eq!(eval(bag.particles[1].mass), 0.4 * 91.0, max_relative = 1e-15);
    approx::assert_relative_eq!(eval(bag.contacts[0].stiffness), 9.0 * 59.0e3, max_relative = 1e-15);
    approx::assert_relative_eq!(eval(bag.contacts[0].shelf_mass), 1.4, max_relative = 1e-15);
    approx::assert_relative_eq!(s.simulate.sample_dt, 1e-4, max_relative = 1e-15);
}

/// Every problem is reported with the severity its code says.
#[test]
fn warnings_do_not_stop_a_check() {
    let outcome = check_text(
        "model loose() { particle a { mass = 1 kg } }\n\
         vehicle v { motion = stationary }\n\
         mount m on v { at = (0, 0, 0) m }\n\
         cargo c = loose() in m { start = drop(1 mm) }\n\
         simulate { until = 1 s }\n",
    );
    assert!(outcome.diagnostics.iter().all(|d| d.severity() == Severity::Warning), "{}", outcome.rendered());
    assert!(outcome.codes().contains(&"W0407"));
    assert!(outcome.checked.is_some());
}
