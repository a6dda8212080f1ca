//! The run fixtures (`fixtures/run/{ok,err}`): scenarios that check clean but whose run
//! cannot start or cannot finish (a bad motion table, a missing data file, a chattering
//! contact, an infinite acceleration, a start with no equilibrium, an output too large), and
//! runs that go on with a warning. Each gets a snapshot of its source and of the diagnostics
//! a run prints; a failure must be the same on both backends.

use std::path::Path;

use stow::diag::{Diagnostic, SourceMap};
use stow::pipeline::{self, BackendKind, Preparation};
use stow::run::RunOptions;
use stow::sema::MemoryLoader;

use crate::support::{FolderLoader, Outcome, diagnostic_snapshot, round};

/// What preparing and running a fixture gave, on one backend.
pub struct RunOutcome {
    /// The diagnostics, as `stow run` prints them.
    pub outcome: Outcome,
    /// A rounded summary of the run, when it completed.
    pub summary: Option<String>,
}

/// Prepares and runs `file` (relative to `folder`) as `stow run` does.
pub fn run_in_folder(folder: &Path, file: &Path, backend: BackendKind) -> RunOutcome {
    let mut loader = FolderLoader::new(folder);
    run_with(&mut loader, file, backend)
}

fn run_with(loader: &mut dyn stow::sema::Loader, file: &Path, backend: BackendKind) -> RunOutcome {
    let mut sources = SourceMap::new();
    let (preparation, mut diagnostics) = pipeline::prepare(file, loader, &mut sources, &[]);
    let mut summary = None;
    if let Preparation::Ready(prepared) = preparation {
        let params = prepared.lowered.system.default_params();
        match pipeline::run(&prepared, backend, &params, &RunOptions::default()) {
            Ok((record, _)) => {
                diagnostics.extend(pipeline::run_warnings(&prepared, &record, &params));
                let mut text = format!("t_end {} s, {} events\n", round(record.t_end), record.events.len());
                for (name, series) in record.names.iter().zip(&record.series) {
                    let max = series.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                    text.push_str(&format!("{name}: max {}\n", round(max)));
                }
                summary = Some(text);
            }
            Err(d) => diagnostics.push(*d),
        }
    }
    RunOutcome { outcome: Outcome { sources, diagnostics, checked: None }, summary }
}

fn fixture(path: &Path) -> (Vec<u8>, RunOutcome) {
    let folder = path.parent().expect("a fixture folder");
    let name = Path::new(path.file_name().expect("a fixture name"));
    let source = std::fs::read(path).expect("a readable fixture");
    let interp = run_in_folder(folder, name, BackendKind::Interpreter);
    let jit = run_in_folder(folder, name, BackendKind::Jit);
    assert_eq!(
        interp.outcome.rendered(),
        jit.outcome.rendered(),
        "{}: the backends disagree",
        path.display()
    );
    assert_eq!(interp.summary, jit.summary, "{}: the backends disagree", path.display());
    (source, interp)
}

#[test]
fn run_err() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots/run");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        insta::glob!("fixtures/run/err", "*.stow", |path| {
            let (source, run) = fixture(path);
            assert!(
                run.outcome.errors() > 0,
                "{} gave no error:\n{}",
                path.display(),
                run.outcome.rendered()
            );
            assert!(run.summary.is_none(), "{}: a run with errors gave results", path.display());
            insta::assert_snapshot!("err", diagnostic_snapshot(&source, &run.outcome));
        });
    });
}

#[test]
fn run_ok() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots/run");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        insta::glob!("fixtures/run/ok", "*.stow", |path| {
            let (source, run) = fixture(path);
            assert_eq!(run.outcome.errors(), 0, "{}:\n{}", path.display(), run.outcome.rendered());
            let mut text = diagnostic_snapshot(&source, &run.outcome);
            text.push_str("---- run ----\n");
            text.push_str(run.summary.as_deref().unwrap_or("(no run)\n"));
            insta::assert_snapshot!("ok", text);
        });
    });
}

/// A scenario of 33 cargos with two contacts each: 66 contacts, more than one 64-bit word of
/// mode bits.
fn sixty_six_contacts() -> String {
    let mut text = String::from(
        "model pair(m = 1 kg) {
    particle a { mass = m }
    particle b { mass = m }
    spring a -- b { stiffness = 1e4 N/m }
    contact left: a on shelf { stiffness = 1e5 N/m }
    contact right: b on shelf { stiffness = 1e5 N/m }
}
vehicle ground { motion = stationary }
mount box on ground { at = (0, 0, 0) m }
simulate { until = 1 s }
output first = c0.left.force
output last = c32.right.force
",
    );
    for i in 0..33 {
        text.push_str(&format!("cargo c{i} = pair() in box {{ start = settled }}\n"));
    }
    text
}

/// Settled, every pair stays at rest on both contacts, the last contact (bit 65, in the mode's
/// second word) as much as the first: each carries its particle's weight, 1 kg × 9.80665 m/s².
#[test]
fn sixty_six_contacts_settle_on_both_backends() {
    for backend in [BackendKind::Interpreter, BackendKind::Jit] {
        let mut loader = MemoryLoader::new().with("many.stow", sixty_six_contacts());
        let run = run_with(&mut loader, Path::new("many.stow"), backend);
        assert_eq!(run.outcome.errors(), 0, "{}", run.outcome.rendered());
        let weight = round(9.80665);
        let want = format!("t_end 1 s, 0 events\nfirst: max {weight}\nlast: max {weight}\n");
        assert_eq!(run.summary.as_deref(), Some(want.as_str()), "{backend:?}");
    }
}

/// Every run diagnostic carries a location in the model (never a bare message).
#[test]
fn run_failures_point_into_the_model() {
    let folder = crate::support::crate_root().join("tests/fixtures/run/err");
    for file in crate::support::stow_files(&folder) {
        let name = file.file_name().expect("a name").to_owned();
        let run = run_in_folder(&folder, Path::new(&name), BackendKind::Interpreter);
        let last: &Diagnostic = run.outcome.diagnostics.last().expect("a diagnostic");
        let located = run.outcome.sources.file(last.span.file).name.ends_with(".stow");
        assert!(located, "{}: the diagnostic points at {:?}", file.display(), last.span);
    }
}
