//! Benchmarks of the studies behind `stow sweep` and `stow fit`. Run with
//! `cargo bench --bench study`.
//!
//! - `sweep/stowage box 32 s/jobs N`: an 8 × 8 grid of `bag.ratio` and `bag.k` over the
//!   stowage box's whole 32 s course (`models/stowage_box.stow`), each variant a run plus its
//!   outputs' summaries, event counts and both fatigue cases, as `stow sweep` makes them;
//!   reported as variants per second, on one thread and on two.
//! - `run/stowage box 32 s`: one such run alone, solve only, for scale.
//! - `fit/drop test to the column`: the five-parameter identification of the two-particle
//!   bag (`models/drop_test.stow`) to the 30-particle column's contact force
//!   (`models/sand_column_drop.stow`), combined objective, from the paper's values.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use stow::codegen::Jit;
use stow::diag::SourceMap;
use stow::pipeline::{self, Preparation, Prepared};
use stow::run::{RunOptions, simulate};
use stow::sema::MemoryLoader;
use stow::solve::Workspace;
use stow::study::fit::{self, Bounds, FitOptions, FitParameter, Objective};
use stow::study::scenario::{Scenario, parameters, signal};
use stow::study::signal::Reference;
use stow::study::spec;
use stow::study::sweep::{self, Plan};

fn models() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("models")
}

/// Prepares a shipped model, with the data files it names, from memory.
fn prepare(file: &str, data: &[&str]) -> Prepared {
    let read = |p: &str| std::fs::read(models().join(p)).expect("a shipped file");
    let mut loader = MemoryLoader::new().with(file, read(file));
    for d in data {
        loader = loader.with(*d, read(d));
    }
    let mut sources = SourceMap::new();
    match pipeline::prepare(Path::new(file), &mut loader, &mut sources, &[]) {
        (Preparation::Ready(p), _) => *p,
        _ => panic!("{file} does not prepare"),
    }
}

fn sweep_stowage_box(c: &mut Criterion) {
    let prepared = prepare("stowage_box.stow", &["data/course_e_21mph.csv"]);
    let system = &prepared.lowered.system;
    let jit = Jit::compile(system).unwrap();
    let axes =
        spec::grid_axes(system, &["bag.ratio=0.3..0.5:8".into(), "bag.k=60kN/m..90kN/m:8".into()]).unwrap();
    let plan = Plan::grid(axes).unwrap();
    let variants: Vec<usize> = (0..plan.len()).collect();
    let scenario =
        Scenario { lowered: &prepared.lowered, motions: &prepared.motions, options: RunOptions::default() };
    let mut group = c.benchmark_group("sweep/stowage box 32 s");
    group.sample_size(10);
    group.throughput(Throughput::Elements(variants.len() as u64));
    for jobs in [1, 2] {
        group.bench_function(format!("jobs {jobs}"), |b| {
            b.iter(|| {
                let rows = sweep::run(&scenario, &jit, &plan, black_box(&variants), jobs, &|| {}).unwrap();
                assert!(rows.iter().all(|r| r.outcome.is_ok()));
                black_box(rows)
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("run/stowage box 32 s");
    group.sample_size(20);
    let params = system.default_params();
    let mut workspace = Workspace::new();
    group.bench_function("solve", |b| {
        b.iter(|| {
            black_box(
                simulate(
                    system,
                    &jit,
                    &prepared.motions,
                    black_box(&params),
                    &RunOptions::default(),
                    &mut workspace,
                )
                .unwrap(),
            )
        })
    });
    group.finish();
}

fn fit_drop_test(c: &mut Criterion) {
    let column = prepare("sand_column_drop.stow", &[]);
    let column_system = &column.lowered.system;
    let column_jit = Jit::compile(column_system).unwrap();
    let quiet = RunOptions { hidden_outputs: false, ..RunOptions::default() };
    let column_scenario =
        Scenario { lowered: &column.lowered, motions: &column.motions, options: quiet.clone() };
    let contact = |s: &stow::ir::System| s.visible_outputs().find(|(_, o)| o.name == "contact").unwrap().0;
    let force = signal(
        &column_scenario,
        &column_jit,
        contact(column_system),
        &column_system.default_params(),
        &mut Workspace::new(),
    )
    .unwrap();
    let reference = Reference::new(force).unwrap();

    let bag = prepare("drop_test.stow", &[]);
    let system = &bag.lowered.system;
    let scenario = Scenario { lowered: &bag.lowered, motions: &bag.motions, options: quiet };
    let names = ["bag.ratio", "bag.k", "bag.c", "bag.k_contact", "bag.c_contact"];
    let indices: Vec<usize> = names.iter().map(|n| system.param_index(n).unwrap()).collect();
    let to_fit: Vec<FitParameter> = names
        .iter()
        .zip(&indices)
        .map(|(n, &i)| FitParameter {
            name: n.to_string(),
            start: system.params[i].value,
            bounds: if *n == "bag.ratio" {
                Bounds::Interval { lo: 0.05, hi: 0.95 }
            } else {
                Bounds::Positive
            },
        })
        .collect();
    let output = contact(system);
    let options = FitOptions { objective: Objective::Combined, ..FitOptions::default() };
    let mut group = c.benchmark_group("fit");
    group.sample_size(10);
    group.bench_function("drop test to the column", |b| {
        b.iter(|| {
            // Compiling is part of a fit's cost: once per command.
            let jit = Jit::compile(system).unwrap();
            let mut workspace = Workspace::new();
            let result = fit::fit(&to_fit, &reference, &options, |values| {
                let set: Vec<(usize, f64)> = indices.iter().copied().zip(values.iter().copied()).collect();
                let params = parameters(system, &set)?;
                signal(&scenario, &jit, output, &params, &mut workspace)
            })
            .unwrap();
            assert!(result.comparison.peak_error_pct().abs() < 1.0);
            black_box(result)
        })
    });
    group.finish();
}

criterion_group!(benches, sweep_stowage_box, fit_drop_test);
criterion_main!(benches);
