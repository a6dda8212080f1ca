//! `stow fit` and the `study` library behind it, on the shipped models: the two-particle bag
//! recovers the parameters of a curve it made itself; fitted to the 30-particle column on a
//! flexible shelf (`models/sand_column_drop.stow`, the stand-in for the paper's FE drop
//! test) it meets the paper's figures (peak within 1 %, first frequency within 20 %); the
//! first frequency of a one-degree-of-freedom drop is its damped natural frequency; and the
//! command's `--set` line reproduces the fitted run to the bit.

use std::path::Path;
use std::process::{Command, Output};

use stow::codegen::Jit;
use stow::diag::SourceMap;
use stow::ir::System;
use stow::pipeline::{self, Preparation, Prepared};
use stow::run::RunOptions;
use stow::sema::Override;
use stow::solve::Workspace;
use stow::study::fit::{self, Bounds, FitOptions, FitParameter, Objective};
use stow::study::scenario::{Scenario, parameters, signal};
use stow::study::signal::{Reference, Series, settling};

use crate::support::{FolderLoader, crate_root};

/// Prepares a shipped model with overrides, as `stow run --set` does.
fn prepare(file: &str, overrides: &[(&str, &str)]) -> Prepared {
    let mut loader = FolderLoader::new(crate_root().join("models"));
    let mut sources = SourceMap::new();
    let overrides: Vec<Override> =
        overrides.iter().map(|(n, v)| Override { name: n.to_string(), value: v.to_string() }).collect();
    match pipeline::prepare(Path::new(file), &mut loader, &mut sources, &overrides) {
        (Preparation::Ready(p), _) => *p,
        (_, diags) => panic!("{file} does not prepare: {diags:?}"),
    }
}

fn index(system: &System, name: &str) -> usize {
    system.param_index(name).unwrap_or_else(|| panic!("no parameter {name}"))
}

/// Runs `prepared` with some parameters set and returns its output `output`.
fn run_signal(prepared: &Prepared, jit: &Jit, output: &str, set: &[(&str, f64)]) -> Series {
    run_signal_until(prepared, jit, output, set, None)
}

/// As `run_signal`, to `until` instead of the scenario's end.
fn run_signal_until(
    prepared: &Prepared,
    jit: &Jit,
    output: &str,
    set: &[(&str, f64)],
    until: Option<f64>,
) -> Series {
    let system = &prepared.lowered.system;
    let set: Vec<(usize, f64)> = set.iter().map(|(n, v)| (index(system, n), *v)).collect();
    let params = parameters(system, &set).unwrap();
    let scenario = Scenario {
        lowered: &prepared.lowered,
        motions: &prepared.motions,
        options: RunOptions { until, hidden_outputs: false, ..RunOptions::default() },
    };
    let output = system.visible_outputs().find(|(_, o)| o.name == output).unwrap().0;
    signal(&scenario, jit, output, &params, &mut Workspace::new()).unwrap()
}

/// The five parameters of the paper's identification, from the compiled defaults.
fn five(system: &System) -> Vec<FitParameter> {
    let start = |n: &str| system.params[index(system, n)].value;
    let positive = |n: &str| FitParameter { name: n.into(), start: start(n), bounds: Bounds::Positive };
    vec![
        FitParameter {
            name: "bag.ratio".into(),
            start: start("bag.ratio"),
            bounds: Bounds::Interval { lo: 0.05, hi: 0.95 },
        },
        positive("bag.k"),
        positive("bag.c"),
        positive("bag.k_contact"),
        positive("bag.c_contact"),
    ]
}

/// Fits `parameters` of the drop test to `reference`, with one compiled JIT.
fn fit_drop_test(
    prepared: &Prepared,
    parameters_to_fit: &[FitParameter],
    reference: &Reference,
    objective: Objective,
) -> fit::FitResult {
    let system = &prepared.lowered.system;
    let jit = Jit::compile(system).unwrap();
    let scenario = Scenario {
        lowered: &prepared.lowered,
        motions: &prepared.motions,
        options: RunOptions { hidden_outputs: false, ..RunOptions::default() },
    };
    let output = system.visible_outputs().find(|(_, o)| o.name == "contact").unwrap().0;
    let indices: Vec<usize> = parameters_to_fit.iter().map(|p| index(system, &p.name)).collect();
    let mut workspace = Workspace::new();
    let options = FitOptions { objective, ..FitOptions::default() };
    fit::fit(parameters_to_fit, reference, &options, |values| {
        let set: Vec<(usize, f64)> = indices.iter().copied().zip(values.iter().copied()).collect();
        let params = parameters(system, &set)?;
        signal(&scenario, &jit, output, &params, &mut workspace)
    })
    .unwrap()
}

#[test]
fn the_bag_recovers_the_parameters_of_its_own_curve() {
    // A reference made by the same model with known parameters, away from the defaults the
    // fit starts from (the paper's 0.4, 75 kN/m, 350 N s/m, 531 kN/m, 2000 N s/m).
    let prepared = prepare("drop_test.stow", &[]);
    let jit = Jit::compile(&prepared.lowered.system).unwrap();
    let truth = [
        ("bag.ratio", 0.3),
        ("bag.k", 60e3),
        ("bag.c", 300.0),
        ("bag.k_contact", 450e3),
        ("bag.c_contact", 1600.0),
    ];
    let reference = Reference::new(run_signal(&prepared, &jit, "contact", &truth)).unwrap();
    let parameters_to_fit = five(&prepared.lowered.system);
    let result = fit_drop_test(&prepared, &parameters_to_fit, &reference, Objective::History);
    for ((name, want), got) in truth.iter().zip(&result.values) {
        assert!((got / want - 1.0).abs() < 0.02, "{name}: {got} against {want}; all {:?}", result.values);
    }
    assert!(result.comparison.peak_error_pct().abs() < 0.5, "{}", result.comparison.peak_error_pct());
    assert!(result.cost < result.start_cost);
    assert_eq!(result.failed_evaluations, 0);
}

#[test]
fn the_bag_fitted_to_the_column_meets_the_papers_figures() {
    let column = prepare("sand_column_drop.stow", &[]);
    let column_jit = Jit::compile(&column.lowered.system).unwrap();
    // The column settles onto the flexible shelf: after 6 s its contact force is its weight,
    // 91 kg × 9.81 m/s² = 892.7 N (no shelf mass is lumped on a flexible shelf).
    let long = run_signal_until(&column, &column_jit, "contact", &[], Some(6.0));
    let last = *long.values.last().unwrap();
    assert!((last / (91.0 * 9.81) - 1.0).abs() < 1e-3, "{last}");
    let force = run_signal(&column, &column_jit, "contact", &[]);
    let reference = Reference::new(force).unwrap();
    assert!(reference.frequency.is_ok(), "{:?}", reference.frequency);

    let bag = prepare("drop_test.stow", &[]);
    let parameters_to_fit = five(&bag.lowered.system);
    let result = fit_drop_test(&bag, &parameters_to_fit, &reference, Objective::Combined);
    let c = &result.comparison;
    assert!(c.peak_error_pct().abs() < 1.0, "peak {}", c.peak_error_pct());
    let frequency = c.frequency_error_pct().expect("both settle");
    assert!(frequency.abs() < 20.0, "first frequency {frequency}");
    // The fit is better than the paper's parameters, which were tuned to another reference.
    assert!(result.cost < result.start_cost);
}

#[test]
fn the_first_frequency_of_a_one_degree_of_freedom_drop_is_its_damped_frequency() {
    // The paper's first stage: ratio 0.99 and k = c = 0 leave one particle on the contact.
    // With the linear law (no compression-only switch) the last settle after the last
    // lift-off is a damped oscillator of mass 0.99 × 91 kg + 1.4 kg on k_c with damping c_c.
    let prepared = prepare("drop_test.stow", &[("bag.law", "linear")]);
    let jit = Jit::compile(&prepared.lowered.system).unwrap();
    let force =
        run_signal(&prepared, &jit, "contact", &[("bag.ratio", 0.99), ("bag.k", 0.0), ("bag.c", 0.0)]);
    let m: f64 = 0.99 * 91.0 + 12.6 / 9.0;
    let (k, c): (f64, f64) = (531e3, 2000.0);
    let zeta = c / (2.0 * (k * m).sqrt());
    let f_d = (k / m).sqrt() * (1.0 - zeta * zeta).sqrt() / (2.0 * std::f64::consts::PI);
    let s = settling(&force).unwrap();
    assert!((s.frequency / f_d - 1.0).abs() < 0.005, "{} Hz against {f_d} Hz", s.frequency);
    assert!(s.window_start > 0.1, "the window starts after the last lift-off, not at {}", s.window_start);
}

fn stow(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stow")).args(args).current_dir(crate_root()).output().expect("stow runs")
}

fn json(o: &Output) -> serde_json::Value {
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn the_set_line_reproduces_the_fitted_run() {
    let dir = tempdir("set_line");
    let truth = dir.join("truth");
    let o = stow(&[
        "run",
        "models/drop_test.stow",
        "--set",
        "bag.k_contact=400kN/m",
        "--out",
        truth.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let reference = truth.join("timeseries.csv");
    let fitted = json(&stow(&[
        "fit",
        "models/drop_test.stow",
        "--reference",
        reference.to_str().unwrap(),
        "--column",
        "contact",
        "--vary",
        "bag.k_contact=100kN/m..1000kN/m",
        "--objective",
        "peak",
        "--json",
    ]));
    let k = fitted["parameters"][0]["value"].as_f64().unwrap();
    assert!((k / 400e3 - 1.0).abs() < 1e-3, "{k}");
    let set: Vec<String> =
        fitted["set"].as_array().unwrap().iter().map(|s| s.as_str().unwrap().to_string()).collect();
    assert_eq!(set.len(), 1);
    let mut args = vec!["run", "models/drop_test.stow", "--json"];
    for s in &set {
        args.push("--set");
        args.push(s);
    }
    let run = json(&stow(&args));
    // The same parameter vector gives the same run: the peak to the bit.
    assert_eq!(run["outputs"]["contact"]["max"].as_f64(), fitted["peak"]["model"].as_f64());
    assert!(fitted["peak"]["error_pct"].as_f64().unwrap().abs() < 0.01);
    assert!(
        fitted["command"]
            .as_str()
            .unwrap()
            .starts_with("stow run models/drop_test.stow --set 'bag.k_contact=")
    );
}

#[test]
fn fit_usage_errors_say_what_is_wrong() {
    let dir = tempdir("fit_errors");
    let reference = dir.join("ref.csv");
    std::fs::write(&reference, "t [s],contact [N]\n0,0\n0.1,100\n0.2,50\n").unwrap();
    let r = reference.to_str().unwrap();
    let cases: [(&[&str], &str); 5] = [
        (
            &["--column", "contact", "--vary", "bag.nothing"],
            "`bag.nothing` is not a runtime parameter; the scenario has: ",
        ),
        (&["--column", "contact", "--vary", "bag.k=1N/m..x"], "the value `x` of `bag.k`"),
        (
            &["--column", "force", "--vary", "bag.k"],
            "there is no column `force`; the columns are t [s], contact [N]",
        ),
        (
            &["--column", "contact", "--vary", "bag.k", "--fix", "bag.k=1N/m"],
            "`bag.k` is both fitted (`--vary`) and held (`--fix`)",
        ),
        (&["--column", "contact", "--vary", "bag.k", "--output", "top"], "the scenario has no output `top`"),
    ];
    for (extra, message) in cases {
        let mut args = vec!["fit", "models/drop_test.stow", "--reference", r];
        args.extend_from_slice(extra);
        let o = stow(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(message), "{extra:?}: {err}");
    }
}

/// A fresh folder under the target directory for one test's files.
pub fn tempdir(name: &str) -> std::path::PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
