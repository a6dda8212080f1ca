//! Benchmarks of whole runs (`cargo bench --bench run`; medians in `docs/performance.md`):
//! the integration alone, with the system compiled and the motions loaded beforehand.
//!
//! - `solve/stowage_box_jit`: `models/stowage_box.stow` over its 32 s course (hull motion
//!   sampled at 1 kHz, so 32,000 breakpoints), `rtol = 1e-6`, outputs sampled at 1 kHz, on
//!   the JIT (target: under 5 ms);
//! - `solve/drop_test_jit`: the 50 mm drop test of `models/drop_test.stow` at `rtol = 1e-8`
//!   over 1.5 s, outputs at 10 kHz (target: under 1 ms);
//! - the same two on the interpreter, for scale;
//! - `*_jit_samples_only`: the JIT runs without following the outputs between samples, so
//!   that the ratio to `*_jit` is the cost of finding the extrema (target: at most 1.3×);
//! - `modal/three_cargos_{rigid,modal}_jit`: three sand bags on the course in the paper's box,
//!   rigid, and as its 20 finite-element modes (`benches/scenarios/`; issue 17's target: the
//!   modal run within 5× the rigid one);
//! - `cargo3d/{stowage_box,bag_3d,toolbox_3d}_jit`: the seed's bag in 1-D, the same bag as a
//!   3-D cargo with friction, walls and lid (`benches/scenarios/bag_3d.stow`), and the 3-D
//!   toolbox of `models/toolbox_3d.stow`, all on the course (issue 18: their ratio);
//! - `column/n{N}_{explicit,implicit}`: `particle_column(n = N)` settled on the paper's mount
//!   over the course, by each method (issue 19: the cost per particle).

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, criterion_group, criterion_main};
use stow::codegen::Jit;
use stow::diag::SourceMap;
use stow::ir::{Backend, Interpreter};
use stow::pipeline::{self, Preparation, Prepared};
use stow::run::{self, RunOptions};
use stow::sema::{LoadError, Loader};
use stow::solve::Workspace;

/// Reads the crate's own files (the benchmark runs from the crate root); a model file
/// `generated:NAME` is the text given for it.
struct Files(Vec<(String, String)>);

impl Loader for Files {
    fn stdlib(&mut self, relative: &str) -> Option<Vec<u8>> {
        stow::sema::loader::embedded_stdlib(relative).map(|t| t.as_bytes().to_vec())
    }
    fn model_file(&mut self, path: &Path) -> Result<Vec<u8>, LoadError> {
        if let Some((_, text)) = self.0.iter().find(|(name, _)| Path::new(name) == path) {
            return Ok(text.clone().into_bytes());
        }
        std::fs::read(root().join(path)).map_err(|e| LoadError::Unreadable(e.to_string()))
    }
    fn data_file(&mut self, path: &Path) -> Result<Vec<u8>, LoadError> {
        self.model_file(path)
    }
    fn data_file_exists(&mut self, path: &Path) -> Result<(), LoadError> {
        self.model_file(path).map(|_| ())
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn prepare(file: &str) -> Prepared {
    prepare_in(file, &mut Files(Vec::new()))
}

fn prepare_in(file: &str, files: &mut Files) -> Prepared {
    let mut sources = SourceMap::new();
    match pipeline::prepare(Path::new(file), files, &mut sources, &[]) {
        (Preparation::Ready(p), _) => *p,
        (_, diags) => panic!("{file}: {diags:?}"),
    }
}

fn solve<B: Backend>(prepared: &Prepared, backend: &B, workspace: &mut Workspace) -> usize {
    solve_with(prepared, backend, workspace, RunOptions { hidden_outputs: false, ..RunOptions::default() })
}

fn solve_with<B: Backend>(
    prepared: &Prepared,
    backend: &B,
    workspace: &mut Workspace,
    options: RunOptions,
) -> usize {
    let system = &prepared.lowered.system;
    let params = system.default_params();
    let record =
        run::simulate(system, backend, &prepared.motions, &params, &options, workspace).expect("a run");
    record.events.len()
}

fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("solve");
    for (name, file) in [("stowage_box", "models/stowage_box.stow"), ("drop_test", "models/drop_test.stow")] {
        let prepared = prepare(file);
        let jit = Jit::compile(&prepared.lowered.system).expect("the JIT compiles");
        let interp = Interpreter::new(&prepared.lowered.system);
        let mut workspace = Workspace::new();
        group.bench_function(format!("{name}_jit"), |b| {
            b.iter(|| black_box(solve(&prepared, &jit, &mut workspace)))
        });
        group.bench_function(format!("{name}_interpreter"), |b| {
            b.iter(|| black_box(solve(&prepared, &interp, &mut workspace)))
        });
        // The cost of following the outputs between samples: the same run without it.
        let samples_only =
            RunOptions { hidden_outputs: false, between_samples: false, ..RunOptions::default() };
        group.bench_function(format!("{name}_jit_samples_only"), |b| {
            b.iter(|| black_box(solve_with(&prepared, &jit, &mut workspace, samples_only.clone())))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("modal");
    for kind in ["rigid", "modal"] {
        let prepared = prepare(&format!("benches/scenarios/three_cargos_{kind}.stow"));
        let jit = Jit::compile(&prepared.lowered.system).expect("the JIT compiles");
        let mut workspace = Workspace::new();
        group.bench_function(format!("three_cargos_{kind}_jit"), |b| {
            b.iter(|| black_box(solve(&prepared, &jit, &mut workspace)))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("cargo3d");
    for (name, file) in [
        ("stowage_box", "models/stowage_box.stow"),
        ("bag_3d", "benches/scenarios/bag_3d.stow"),
        ("toolbox_3d", "models/toolbox_3d.stow"),
    ] {
        let prepared = prepare(file);
        let jit = Jit::compile(&prepared.lowered.system).expect("the JIT compiles");
        let mut workspace = Workspace::new();
        group.bench_function(format!("{name}_jit"), |b| {
            b.iter(|| black_box(solve(&prepared, &jit, &mut workspace)))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("column");
    group.sample_size(10);
    for (n, methods) in [
        (2, &["explicit", "implicit"][..]),
        (10, &["explicit", "implicit"]),
        (20, &["explicit", "implicit"]),
        (30, &["explicit", "implicit"]),
        (50, &["explicit", "implicit"]),
        (200, &["implicit"]),
        (1000, &["implicit"]),
    ] {
        for method in methods {
            let prepared =
                prepare_in("column.stow", &mut Files(vec![("column.stow".into(), column(n, method))]));
            let jit = Jit::compile(&prepared.lowered.system).expect("the JIT compiles");
            let mut workspace = Workspace::new();
            group.bench_function(format!("n{n}_{method}"), |b| {
                b.iter(|| black_box(solve(&prepared, &jit, &mut workspace)))
            });
        }
    }
    group.finish();
}

/// `particle_column(n = n)` settled on the paper's mount over the course, by `method`.
fn column(n: usize, method: &str) -> String {
    format!(
        "use cargo.particle_column
vehicle hull {{ motion = table(\"models/data/course_e_21mph.csv\") }}
mount box on hull {{ at = (-2.0, -1.25, 1.25) m; normal = (0, 0, 1) }}
cargo column = particle_column(n = {n}) in box {{ start = settled }}
output contact = column.force
simulate {{ until = end; sample = 1 kHz; rtol = 1e-6; method = {method} }}
"
    )
}

criterion_group! {
    name = run_benches;
    config = Criterion::default().sample_size(30);
    targets = benches
}
criterion_main!(run_benches);
