//! Every shipped file in a few rounded numbers: per model of `models/` the size of its
//! system (states, guards, outputs, parameters) and its whole run's summary (the events of
//! each kind, each output's largest and smallest value, each fatigue case's damage), the
//! same on both backends; and every model runs to the same bits on both backends.
//!
//! A stdlib model is a library, not a scenario: it is summarised inside a small scenario that
//! settles one cargo of it on a stationary mount. A material has no system; its summary is
//! its constants as the fatigue code sees them.
//!
//! These snapshots are regression pins, not truth: they say that a change moved a result,
//! and by how much in six digits. What is right is asserted elsewhere, against independent
//! values (`drop_test`, `solve`, `loads`, `fatigue`). The syntax trees of the parse fixtures
//! are snapshotted in `syntax`; the shipped files are not, so a change of the tree's shape
//! does not rewrite hundreds of lines here.

use std::fmt::Write as _;
use std::path::Path;

use stow::diag::SourceMap;
use stow::pipeline::{self, BackendKind, Preparation, Prepared};
use stow::run::RunOptions;
use stow::sema::{Loader, MemoryLoader};

use crate::examples::shipped_files;
use crate::support::{FolderLoader, crate_root, round};

/// A material's constants at a 300 MPa ultimate strength.
fn material_summary(file: &Path) -> String {
    let name = file.file_stem().expect("a name").to_string_lossy().into_owned();
    let call = if name.contains("uml") { format!("{name}(uts = 300 MPa)") } else { name };
    let m = stow::sema::material_constants(&call, &mut MemoryLoader::new()).expect("the material evaluates");
    format!(
        "{call}\nmodulus {} Pa\nsigma_f {} Pa\nb {}\neps_f {}\nc {}\nk_cyclic {} Pa\nn_cyclic {}\nendurance {}\n",
        round(m.modulus),
        round(m.sigma_f),
        round(m.b),
        round(m.eps_f),
        round(m.c),
        round(m.k_cyclic),
        round(m.n_cyclic),
        round(m.endurance)
    )
}

/// The scenario a shipped file is run as: the file itself for a model of `models/`, or a
/// small one around a stdlib model.
fn prepare(file: &Path) -> Prepared {
    let (path, mut loader): (&Path, Box<dyn Loader>) = if file.starts_with("stdlib") {
        let module = file.strip_prefix("stdlib").expect("in stdlib").with_extension("");
        let module = module.to_string_lossy().replace('/', ".");
        let model = file.file_stem().expect("a name").to_string_lossy().into_owned();
        let text = std::fs::read_to_string(crate_root().join(file)).expect("a shipped file");
        // A 3-D model (one with contacts on walls or a lid) in a box with walls and a lid.
        let space = if text.contains(" on walls") || text.contains(" on lid") {
            "; space = 3d; walls = { x = -0.2 m .. 0.2 m, y = -0.15 m .. 0.15 m }; lid = 0.3 m"
        } else {
            ""
        };
        let mut scenario = format!(
            "use {module}\nvehicle ground {{ motion = stationary }}\nmount box on ground {{ at = (0, 0, 0) m }}\n\
             cargo it = {model}() in box {{ start = settled{space} }}\nsimulate {{ until = 1 s }}\n"
        );
        // The model's own outputs, recorded.
        for line in text.lines() {
            if let Some(name) = line.trim_start().strip_prefix("output ").and_then(|r| r.split('=').next()) {
                let name = name.trim();
                scenario.push_str(&format!("output {name} = it.{name}\n"));
            }
        }
        (Path::new("library.stow"), Box::new(MemoryLoader::new().with("library.stow", scenario)))
    } else {
        (file, Box::new(FolderLoader::new(crate_root())))
    };
    let mut sources = SourceMap::new();
    let (preparation, diags) = pipeline::prepare(path, loader.as_mut(), &mut sources, &[]);
    match preparation {
        Preparation::Ready(prepared) => *prepared,
        _ => panic!("{} does not prepare: {diags:?}", file.display()),
    }
}

/// The rounded summary of the whole run of `prepared` on one backend.
fn run_summary(prepared: &Prepared, backend: BackendKind, what: &Path) -> String {
    let system = &prepared.lowered.system;
    let params = system.default_params();
    let (record, _) = pipeline::run(prepared, backend, &params, &RunOptions::default())
        .unwrap_or_else(|d| panic!("{} on {backend:?}: {}", what.display(), d.problem.message()));
    let mut out = String::new();
    let counts: Vec<String> =
        record.event_counts(system).iter().map(|(name, count)| format!("{name} {count}")).collect();
    let _ = writeln!(
        out,
        "run to {} s: {} events{}",
        round(record.t_end),
        record.events.len(),
        if counts.is_empty() { String::new() } else { format!(" ({})", counts.join(", ")) }
    );
    for (i, &column) in record.columns.iter().enumerate() {
        if !system.outputs[column].visible {
            continue;
        }
        let summary = record.summaries[i].finish();
        let _ = writeln!(
            out,
            "output {} [{}]: max {}, min {}",
            record.names[i],
            record.units[i],
            round(summary.max),
            round(summary.min)
        );
    }
    let blocks = stow::run::fatigue::evaluate(&prepared.lowered, &record, &params)
        .unwrap_or_else(|e| panic!("{}: {}", what.display(), e.message));
    for block in blocks {
        let cases: Vec<String> =
            block.cases.iter().map(|c| format!("{} {}", c.name, round(c.damage))).collect();
        let _ = writeln!(
            out,
            "fatigue {} (critical {}): damage per duty cycle {}",
            block.name,
            block.critical,
            cases.join(", ")
        );
    }
    out
}

/// The summary of one shipped file: its system's size and its run, which must be the same
/// on both backends.
fn summary(file: &Path) -> String {
    if file.starts_with("stdlib/materials") {
        return material_summary(file);
    }
    let prepared = prepare(file);
    let system = &prepared.lowered.system;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "system: states {}, guards {}, outputs {} (visible {}), parameters {}",
        system.states.len(),
        system.guards.len(),
        system.outputs.len(),
        system.visible_outputs().count(),
        system.params.len()
    );
    let jit = run_summary(&prepared, BackendKind::Jit, file);
    let interpreter = run_summary(&prepared, BackendKind::Interpreter, file);
    assert_eq!(jit, interpreter, "{}: the backends' summaries differ", file.display());
    out.push_str(&jit);
    out
}

#[test]
fn summary_of_every_shipped_file() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots/shipped");
    settings.set_prepend_module_to_snapshot(false);
    for file in shipped_files() {
        let name = file.display().to_string().replace(['/', '\\'], "__");
        let text = summary(&file);
        settings.bind(|| insta::assert_snapshot!(name, text));
    }
}

/// Every model in `models/` runs to bit-identical outputs and events on both backends.
#[test]
fn every_model_runs_the_same_on_both_backends() {
    for file in shipped_files().into_iter().filter(|f| f.starts_with("models")) {
        let mut results = Vec::new();
        for backend in [BackendKind::Interpreter, BackendKind::Jit] {
            let prepared = prepare(&file);
            let params = prepared.lowered.system.default_params();
            // A few seconds of each are enough to cross many impacts.
            let options = RunOptions { until: Some(3.0), ..RunOptions::default() };
            let (record, _) = pipeline::run(&prepared, backend, &params, &options)
                .unwrap_or_else(|d| panic!("{}: {}", file.display(), d.problem.message()));
            let bits: Vec<Vec<u64>> =
                record.series.iter().map(|s| s.iter().map(|v| v.to_bits()).collect()).collect();
            let events: Vec<(u64, usize, u64)> = record
                .events
                .iter()
                .map(|e| (e.time.to_bits(), e.guard, e.velocity_after.to_bits()))
                .collect();
            results.push((bits, events, record.stats));
        }
        assert!(results[0] == results[1], "{}: the interpreter and the JIT differ", file.display());
    }
}
