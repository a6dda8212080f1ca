//! The hybrid system of every shipped model and stdlib model (`stow emit --ir`), as
//! snapshots; and every shipped model runs to the same bits on both backends.
//!
//! A stdlib model is a library, not a scenario: it is shown inside a small scenario that
//! settles one cargo of it on a stationary mount. A material has no system; its snapshot shows
//! its constants as the fatigue code sees them.

use std::path::Path;

use stow::diag::{Severity, SourceMap};
use stow::ir::display::listing;
use stow::pipeline::{self, BackendKind, Preparation};
use stow::run::RunOptions;
use stow::sema::{MemoryLoader, Purpose};

use crate::examples::shipped_files;
use crate::support::{FolderLoader, crate_root, round};

/// The listing of the system a file lowers to.
fn ir_of(file: &Path) -> String {
    let text = std::fs::read_to_string(crate_root().join(file)).expect("a shipped file");
    let mut sources = SourceMap::new();
    if file.starts_with("stdlib/materials") {
        let name = file.file_stem().expect("a name").to_string_lossy().into_owned();
        let call = if name.contains("uml") { format!("{name}(uts = 300 MPa)") } else { name };
        let m =
            stow::sema::material_constants(&call, &mut MemoryLoader::new()).expect("the material evaluates");
        return format!(
            "{call}\nmodulus {} Pa\nsigma_f {} Pa\nb {}\neps_f {}\nc {}\nk_cyclic {} Pa\nn_cyclic {}\nendurance {}\n",
            round(m.modulus),
            round(m.sigma_f),
            round(m.b),
            round(m.eps_f),
            round(m.c),
            round(m.k_cyclic),
            round(m.n_cyclic),
            round(m.endurance)
        );
    }
    let (path, mut loader): (&Path, Box<dyn stow::sema::Loader>) = if file.starts_with("stdlib") {
        let module = file.strip_prefix("stdlib").expect("in stdlib").with_extension("");
        let module = module.to_string_lossy().replace('/', ".");
        let model = file.file_stem().expect("a name").to_string_lossy().into_owned();
        let scenario = format!(
            "use {module}\nvehicle ground {{ motion = stationary }}\nmount box on ground {{ at = (0, 0, 0) m }}\n\
             cargo it = {model}() in box {{ start = settled }}\nsimulate {{ until = 1 s }}\n"
        );
        (Path::new("library.stow"), Box::new(MemoryLoader::new().with("library.stow", scenario)))
    } else {
        (file, Box::new(FolderLoader::new(crate_root())))
    };
    let _ = text;
    let (lowered, diags) = pipeline::compile(path, loader.as_mut(), &mut sources, Purpose::Check, &[]);
    let diags = diags.into_vec();
    assert!(!diags.iter().any(|d| d.severity() == Severity::Error), "{}: {diags:?}", file.display());
    listing(&lowered.expect("a system").system)
}

#[test]
fn ir_of_every_shipped_file() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots/ir");
    settings.set_prepend_module_to_snapshot(false);
    for file in shipped_files() {
        let name = file.display().to_string().replace(['/', '\\'], "__");
        let text = ir_of(&file);
        settings.bind(|| insta::assert_snapshot!(name, text));
    }
}

/// Every model in `models/` runs to bit-identical outputs and events on both backends.
#[test]
fn every_model_runs_the_same_on_both_backends() {
    for file in shipped_files().into_iter().filter(|f| f.starts_with("models")) {
        let mut results = Vec::new();
        for backend in [BackendKind::Interpreter, BackendKind::Jit] {
            let mut loader = FolderLoader::new(crate_root());
            let mut sources = SourceMap::new();
            let (preparation, _) = pipeline::prepare(&file, &mut loader, &mut sources, &[]);
            let Preparation::Ready(prepared) = preparation else {
                panic!("{} does not prepare", file.display())
            };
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
