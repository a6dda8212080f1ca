//! `stow sweep` and `stow merge`, and the `study::sweep` library behind them, on the
//! stowage box (its course cut to a few seconds to keep the tests quick): rows are the same
//! bytes whatever the number of jobs; a sharded study merged equals the unsharded one, row
//! for row; the JIT and the interpreter give the same rows; merge refuses missing,
//! duplicated and foreign shards; a Monte Carlo study's reliability is reported.

use std::path::Path;
use std::process::{Command, Output};

use stow::codegen::Jit;
use stow::diag::SourceMap;
use stow::ir::Interpreter;
use stow::pipeline::{self, Preparation, Prepared};
use stow::run::RunOptions;
use stow::study::scenario::Scenario;
use stow::study::spec;
use stow::study::sweep::{self, Columns, Plan, Shard};
use stow::study::table;

use crate::fit::tempdir;
use crate::support::{FolderLoader, crate_root};

fn prepare_box() -> Prepared {
    let mut loader = FolderLoader::new(crate_root().join("models"));
    let mut sources = SourceMap::new();
    match pipeline::prepare(Path::new("stowage_box.stow"), &mut loader, &mut sources, &[]) {
        (Preparation::Ready(p), _) => *p,
        (_, diags) => panic!("the stowage box does not prepare: {diags:?}"),
    }
}

fn scenario(prepared: &Prepared, until: f64) -> Scenario<'_> {
    Scenario {
        lowered: &prepared.lowered,
        motions: &prepared.motions,
        options: RunOptions { until: Some(until), ..RunOptions::default() },
    }
}

/// The CSV of `variants` of `plan`, on `jobs` threads.
fn csv_of<B: stow::ir::Backend + Sync>(
    prepared: &Prepared,
    backend: &B,
    plan: &Plan,
    variants: &[usize],
    jobs: usize,
    until: f64,
) -> String {
    let rows = sweep::run(&scenario(prepared, until), backend, plan, variants, jobs, &|| {}).unwrap();
    let header = table::header(&plan.targets(), &Columns::of(&prepared.lowered));
    let study = table::Study { fingerprint: "0123456789abcdef".into(), variants: plan.len() };
    table::csv(&header, &rows, &study)
}

fn grid(prepared: &Prepared) -> Plan {
    let system = &prepared.lowered.system;
    let axes =
        spec::grid_axes(system, &["bag.ratio=0.2..0.6:3".into(), "bag.k=50kN/m..100kN/m:3".into()]).unwrap();
    Plan::grid(axes).unwrap()
}

#[test]
fn a_sweep_is_the_same_bytes_on_any_number_of_jobs_and_shards() {
    let prepared = prepare_box();
    let jit = Jit::compile(&prepared.lowered.system).unwrap();
    let plan = grid(&prepared);
    assert_eq!(plan.len(), 9);
    let all: Vec<usize> = (0..plan.len()).collect();
    let one = csv_of(&prepared, &jit, &plan, &all, 1, 4.0);
    let two = csv_of(&prepared, &jit, &plan, &all, 2, 4.0);
    assert_eq!(one, two);
    assert_eq!(one.lines().count(), 10, "a header and nine rows:\n{one}");
    // The header names what each column is.
    assert_eq!(
        one.lines().next().unwrap(),
        "variant,bag.ratio [-],bag.k [N/m],contact.max [N],contact.rms [N],gload.max [-],gload.rms [-],quasi_static.max [N],quasi_static.rms [N],\
bag.floor.touchdown,bag.floor.lift_off,bolt_hole.quasi_static.damage,\
bolt_hole.quasi_static.life [duty cycles],bolt_hole.particle.damage,bolt_hole.particle.life [duty cycles],error,\
study,variants"
    );
    // The grid's fifth variant (from 0: the middle of both axes) is the paper's bag, and
    // its damages are those of a plain run and fatigue evaluation (the sweep keeps its
    // damage models from variant to variant; they must not change a number).
    let row: Vec<&str> = one.lines().nth(5).unwrap().split(',').collect();
    assert_eq!(row[..3], ["4", "0.4", "75000"], "{one}");
    let params = prepared.lowered.system.default_params();
    let options = RunOptions { until: Some(4.0), ..RunOptions::default() };
    let (record, _) = pipeline::run(&prepared, pipeline::BackendKind::Jit, &params, &options).unwrap();
    let blocks = stow::run::fatigue::evaluate(&prepared.lowered, &record, &params).unwrap();
    let damages: Vec<String> = blocks[0].cases.iter().map(|c| stow::diag::number(c.damage)).collect();
    assert_eq!([row[11], row[13]], [damages[0].as_str(), damages[1].as_str()]);
    for count in [2, 3, 4] {
        let shards: Vec<(String, String)> = (1..=count)
            .map(|number| {
                let variants: Vec<usize> = Shard { number, count }.variants(plan.len()).collect();
                (format!("{number}/{count}"), csv_of(&prepared, &jit, &plan, &variants, 1, 4.0))
            })
            .collect();
        let (merged, rows) = table::merge(&shards).unwrap();
        assert_eq!(rows, 9);
        assert_eq!(merged, one, "{count} shards");
    }
}

#[test]
fn the_jit_and_the_interpreter_give_the_same_rows() {
    let prepared = prepare_box();
    let jit = Jit::compile(&prepared.lowered.system).unwrap();
    let interpreter = Interpreter::new(&prepared.lowered.system);
    let plan = grid(&prepared);
    let some = [0, 4, 8];
    assert_eq!(
        csv_of(&prepared, &jit, &plan, &some, 2, 1.0),
        csv_of(&prepared, &interpreter, &plan, &some, 2, 1.0)
    );
}

#[test]
fn a_variant_the_model_cannot_run_is_a_row_with_its_error() {
    let prepared = prepare_box();
    let jit = Jit::compile(&prepared.lowered.system).unwrap();
    let axes = spec::grid_axes(&prepared.lowered.system, &["bag.ratio=0.5..1.5:2".into()]).unwrap();
    let plan = Plan::grid(axes).unwrap();
    let text = csv_of(&prepared, &jit, &plan, &[0, 1], 1, 1.0);
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[1].ends_with(",,0123456789abcdef,2"), "the first runs: {}", lines[1]);
    assert_eq!(
        lines[2],
        "1,1.5,,,,,,,,,,,,,\"the mass of particle `upper` of `bag` must be positive, but it is -45.5\",0123456789abcdef,2"
    );
}

fn stow(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stow")).args(args).current_dir(crate_root()).output().expect("stow runs")
}

fn ok(o: &Output) -> String {
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn sharded_monte_carlo_merged_by_the_command_equals_the_unsharded_file() {
    let dir = tempdir("sweep_cli");
    let file = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let common = [
        "sweep",
        "models/stowage_box.stow",
        "--until",
        "3s",
        "--sample",
        "bag.ratio=normal(0.4, 0.05)",
        "--sample",
        "bag.total=uniform(80 kg, 100 kg)",
        "--samples",
        "10",
        "--seed",
        "7",
    ];
    let whole = file("whole.csv");
    let mut args = common.to_vec();
    args.extend(["--jobs", "2", "--out", &whole, "--json"]);
    let summary: serde_json::Value = serde_json::from_str(&ok(&stow(&args))).unwrap();
    assert_eq!(summary["variants"], 10);
    assert_eq!(summary["failed"], 0);
    let particle = &summary["reliability"][1];
    assert_eq!(particle["case"], "bolt_hole.particle");
    assert_eq!(particle["method"], "wilson");
    assert_eq!(particle["trials"], 10);
    let shards: Vec<String> = (1..=3).map(|i| file(&format!("part{i}.csv"))).collect();
    for (i, shard) in shards.iter().enumerate() {
        let spec = format!("{}/3", i + 1);
        let mut args = common.to_vec();
        args.extend(["--jobs", "1", "--shard", &spec, "--out", shard]);
        ok(&stow(&args));
    }
    let merged = file("merged.csv");
    let text = ok(&stow(&["merge", &shards[2], &shards[0], &shards[1], "-o", &merged]));
    assert!(text.starts_with("merged 3 files: 10 variants into "), "{text}");
    assert_eq!(std::fs::read(&merged).unwrap(), std::fs::read(&whole).unwrap());

    // A shard left out, or given twice: exit 1, a message, and no file written.
    let bad = file("bad.csv");
    let o = stow(&["merge", &shards[0], &shards[1], "-o", &bad]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        "error: 3 variants of the study are missing (found 7 rows): 2, 5, 8; a shard was left out\n"
    );
    let o = stow(&["merge", &shards[0], &shards[0], &shards[1], &shards[2], "-o", &bad]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("variant 0 is in both"));
    assert!(!Path::new(&bad).exists());
}

#[test]
fn sweep_usage_errors_say_what_is_wrong() {
    let out = tempdir("sweep_errors").join("x.csv");
    let out = out.to_str().unwrap();
    let cases: [(&[&str], &str); 5] = [
        (&["--vary", "bag.k=1kN/m..2kN/m"], "`bag.k=1kN/m..2kN/m` must have the form NAME=LO..HI:N"),
        (
            &["--vary", "bag.k=1kN/m..2kN/m:0"],
            "the count `0` of `bag.k` must be a whole number from 1 to 1000000",
        ),
        (&["--sample", "bag.k=normal(1kN/m, 1kN/m)"], "`--sample` needs `--samples N`"),
        (&["--vary", "bag.k=1kN/m..2kN/m:2", "--shard", "0/4"], "`--shard 0/4` must be I/N with 1 ≤ I ≤ N"),
        (
            &["--sample", "bag.k=gamma(1, 2)", "--samples", "3"],
            "must have the form NAME=normal(MEAN, SD) or NAME=uniform(LO, HI)",
        ),
    ];
    for (extra, message) in cases {
        let mut args = vec!["sweep", "models/stowage_box.stow", "--out", out];
        args.extend_from_slice(extra);
        let o = stow(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(message), "{extra:?}: {err}");
        assert!(!Path::new(out).exists());
    }
}
