//! No silent wrong answer: every input runs right or is refused, on every command. One test
//! (or more) per class of failure that an adversarial pass found: physical constraints
//! applied everywhere, arithmetic that cannot overflow into a result, inputs honoured or
//! refused, bounded time and memory, files never lost or half-written, errors that point at
//! the user's mistake, warnings a user can act on. Each drives the built binary, as a user
//! would, and checks the exit status, the message and the files.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::support::crate_root;

fn stow(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stow")).args(args).current_dir(dir).output().expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A fresh folder for one test.
fn folder(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("stow-trust-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a folder");
    dir
}

/// A one-particle model dropped `height` on a shelf, with `extra` lines in the scenario.
fn block(height: &str, extra: &str) -> String {
    format!(
        "model block(total = 2 kg, c = 50 N*s/m, e = 0) {{
    particle body {{ mass = total }}
    contact floor: body on shelf {{ stiffness = 100 kN/m; damping = c; restitution = e }}
    output force = floor.force
}}
vehicle ground {{ motion = stationary }}
mount tray on ground {{ at = (0, 0, 0) m; normal = (0, 0, 1) }}
cargo parcel = block() in tray {{ start = drop({height}) }}
output force = parcel.force
{extra}
simulate {{ until = 0.3 s; sample = 1 kHz }}
"
    )
}

fn json(o: &Output) -> serde_json::Value {
    assert_eq!(o.status.code(), Some(0), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

// ---- 1. One set of physical constraints, evaluated everywhere ----

/// The same unphysical value is refused with the same words by `run --set` and, as an error
/// row, by a sweep grid and a Monte Carlo sample; a fit refuses bounds and held values
/// outside the physical range.
#[test]
fn every_command_refuses_the_same_unphysical_values_with_the_same_words() {
    let dir = folder("constraints");
    std::fs::write(dir.join("m.stow"), block("10 mm", "")).unwrap();
    let words = "the damping of contact `floor` of `parcel` must not be negative, but it is -50";
    let run = stow(&["run", "m.stow", "--set", "parcel.c=-50 N*s/m"], &dir);
    assert_eq!(run.status.code(), Some(1), "{}", stderr(&run));
    assert!(stderr(&run).contains(words), "{}", stderr(&run));
    let sweep = stow(&["sweep", "m.stow", "--vary", "parcel.c=-50 N*s/m..50 N*s/m:2", "-o", "s.csv"], &dir);
    assert_eq!(sweep.status.code(), Some(0), "{}", stderr(&sweep));
    let csv = std::fs::read_to_string(dir.join("s.csv")).unwrap();
    let first = csv.lines().nth(1).unwrap();
    assert!(first.contains(words), "variant 0 is an error row: {first}");
    assert!(!csv.lines().nth(2).unwrap().contains("must"), "variant 1 runs: {csv}");
    for restitution in ["1.5", "-0.1"] {
        let o = stow(&["run", "m.stow", "--set", &format!("parcel.e={restitution}")], &dir);
        assert!(stderr(&o).contains("must lie in [0, 1]"), "{}", stderr(&o));
    }
    let mc = stow(
        &["sweep", "m.stow", "--sample", "parcel.e=uniform(1.1, 1.5)", "--samples", "2", "-o", "mc.csv"],
        &dir,
    );
    let csv = std::fs::read_to_string(dir.join("mc.csv")).unwrap();
    assert_eq!(mc.status.code(), Some(1), "every variant failed: {}", stderr(&mc));
    assert_eq!(csv.lines().filter(|l| l.contains("must lie in [0, 1]")).count(), 2, "{csv}");
    // A fit: bounds that leave the physical range, and a held value outside it.
    std::fs::write(dir.join("ref.csv"), "t [s],force [N]\n0,0\n0.1,10\n0.2,20\n").unwrap();
    let fit = |extra: &[&str]| {
        let mut args = vec!["fit", "m.stow", "--reference", "ref.csv", "--column", "force"];
        args.extend_from_slice(extra);
        stow(&args, &dir)
    };
    let o = fit(&["--vary", "parcel.c=-100 N*s/m..-10 N*s/m"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("leaves the physical range"), "{}", stderr(&o));
    let o = fit(&["--vary", "parcel.c", "--fix", "parcel.e=3"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("must lie in [0, 1]"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A fit with no bounds on a restitution searches inside [0, 1], so it cannot return a
/// value `stow run` refuses.
#[test]
fn a_fitted_restitution_stays_inside_zero_to_one() {
    let dir = folder("fit_restitution");
    std::fs::write(dir.join("m.stow"), block("10 mm", "")).unwrap();
    let truth = stow(&["run", "m.stow", "--set", "parcel.e=0.6", "--out", "truth"], &dir);
    assert_eq!(truth.status.code(), Some(0), "{}", stderr(&truth));
    let o = stow(
        &[
            "fit",
            "m.stow",
            "--reference",
            "truth/timeseries.csv",
            "--column",
            "force",
            "--vary",
            "parcel.e",
            "--json",
        ],
        &dir,
    );
    let report = json(&o);
    let e = report["parameters"][0]["value"].as_f64().expect("a fitted value");
    assert!((0.0..=1.0).contains(&e), "{report}");
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- 2. Arithmetic that cannot overflow into a result ----

#[test]
fn huge_end_times_tiny_samples_and_steps_are_refused_with_the_numbers() {
    let dir = folder("overflow");
    std::fs::write(dir.join("m.stow"), block("10 mm", "")).unwrap();
    let o = stow(&["run", "m.stow", "--until", "1e17 s"], &dir);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("1e17 s every 0.001 s needs 1e20 samples"), "{}", stderr(&o));
    std::fs::write(
        dir.join("step.stow"),
        block("10 mm", "").replace("sample = 1 kHz", "sample = 1 kHz; max_step = 1e-12 s"),
    )
    .unwrap();
    let o = stow(&["run", "step.stow"], &dir);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("needs at least 3e11 steps"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A normal of huge components is a direction like any other: the g-load is 1 and the
/// first touchdown of a 50 mm drop is at sqrt(2h/g).
#[test]
fn a_normal_of_huge_components_is_normalised_without_overflow() {
    let dir = folder("normal");
    let text =
        block("50 mm", "output gload = tray.gload").replace("normal = (0, 0, 1)", "normal = (0, 0, 1e300)");
    std::fs::write(dir.join("m.stow"), text).unwrap();
    let summary = json(&stow(&["run", "m.stow", "--json"], &dir));
    assert_eq!(summary["outputs"]["gload"]["max"].as_f64(), Some(1.0), "{summary}");
    let touchdown = summary["events"]["first_touchdown"].as_f64().unwrap();
    let expected = (2.0 * 0.05 / stow::sema::units::STANDARD_GRAVITY).sqrt();
    assert!((touchdown - expected).abs() < 1e-6, "{touchdown} against {expected}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_negative_nan_or_whole_strain_amplitude_is_an_error_not_a_life() {
    let dir = crate_root();
    // 1 and more is 100 % strain: a percentage or a microstrain given as a fraction.
    for amplitude in ["-0.002", "NaN", "inf", "1", "2000", "1e300"] {
        let o =
            stow(&["material", "steel_uml(uts = 300 MPa)", &format!("--strain-amplitude={amplitude}")], &dir);
        assert_eq!(o.status.code(), Some(2), "{amplitude}: {}", stdout(&o));
        assert!(stderr(&o).contains("a strain amplitude is a fraction"), "{}", stderr(&o));
        // The value as the language writes numbers, not 301 digits.
        assert!(stderr(&o).len() < 200, "{}", stderr(&o));
    }
}

#[test]
fn a_strain_amplitude_past_the_fracture_of_one_loading_says_so() {
    // UML steel of 300 MPa: ε'f = 0.59 and σ'f/E = 1.5 · 300 MPa / 206 GPa, so one reversal
    // (N = 0.5) is at εa = 0.59 + 0.0022 (Coffin–Manson at 2N = 1); 0.8 is past it.
    let dir = crate_root();
    let o = stow(&["material", "steel_uml(uts = 300 MPa)", "--strain-amplitude", "0.8"], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("less than one reversal"), "{}", stdout(&o));
    let o = stow(&["material", "steel_uml(uts = 300 MPa)", "--strain-amplitude", "0.002"], &dir);
    assert!(!stdout(&o).contains("less than one reversal"), "{}", stdout(&o));
}

// ---- 3. Inputs that are honoured or refused, never ignored ----

/// A canonical table in g and deg/s, with renamed columns, measured off the centre of mass:
/// `units`, `columns` and `offset` are applied.
#[test]
fn a_canonical_tables_units_columns_and_offset_are_applied() {
    let dir = folder("canonical");
    // 1.2 g up, a steady roll rate of 2 rad/s (114.59 deg/s) about x.
    let rows: String =
        (0..=10).map(|i| format!("{},0,0,1.2,114.59155902616465,0,0\n", i as f64 * 0.1)).collect();
    std::fs::write(dir.join("g.csv"), format!("time,fx,fy,vertical,wx,wy,wz\n{rows}")).unwrap();
    let model = |options: &str| {
        format!(
            "model block(total = 2 kg) {{
    particle body {{ mass = total }}
    contact floor: body on shelf {{ stiffness = 100 kN/m }}
}}
vehicle hull {{ motion = table(\"g.csv\", {options}) }}
mount tray on hull {{ at = (0, 0, 0) m; normal = (0, 0, 1) }}
cargo parcel = block() in tray {{ start = drop(1 m) }}
output gload = tray.gload
simulate {{ until = 0.5 s }}
"
        )
    };
    let options = "columns = { t = \"time\", fz = \"vertical\" }, units = { fx = 1 gn, fy = 1 gn, fz = 1 gn, wx = 1 deg/s }";
    std::fs::write(dir.join("m.stow"), model(options)).unwrap();
    let summary = json(&stow(&["run", "m.stow", "--json"], &dir));
    let g = summary["outputs"]["gload"]["max"].as_f64().unwrap();
    assert!((g - 1.2).abs() < 1e-12, "the table is in g: {g}");
    // 1 m above the centre of mass, a roll rate ω about x: the centripetal term ω² r moves
    // the specific force at the centre of mass by −ω × (ω × r) = +ω² r along z... the
    // measured value is f_cg + ω × (ω × r) = f_cg − ω² r_z ẑ, so f_cg = f + ω² r_z.
    let with_offset = format!("{options}, offset = (0, 0, -1) m");
    std::fs::write(dir.join("o.stow"), model(&with_offset)).unwrap();
    let summary = json(&stow(&["run", "o.stow", "--json"], &dir));
    let g_offset = summary["outputs"]["gload"]["max"].as_f64().unwrap();
    let expected = (1.2 * 9.80665 + 4.0) / 9.80665;
    assert!((g_offset - expected).abs() < 1e-9, "{g_offset} against {expected}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `fit` reads the reference's time unit from its header: a reference in milliseconds fits
/// as well as the same one in seconds.
#[test]
fn a_fit_reads_the_reference_time_unit() {
    let dir = folder("fit_time_unit");
    std::fs::write(dir.join("m.stow"), block("10 mm", "")).unwrap();
    assert_eq!(stow(&["run", "m.stow", "--out", "truth"], &dir).status.code(), Some(0));
    let seconds = std::fs::read_to_string(dir.join("truth/timeseries.csv")).unwrap();
    let mut lines = seconds.lines();
    let header = lines.next().unwrap().replace("t [s]", "t [ms]");
    let ms: Vec<String> = lines
        .map(|l| {
            let (t, rest) = l.split_once(',').unwrap();
            format!("{},{rest}", t.parse::<f64>().unwrap() * 1000.0)
        })
        .collect();
    std::fs::write(dir.join("ms.csv"), format!("{header}\n{}\n", ms.join("\n"))).unwrap();
    let fit = |reference: &str| {
        json(&stow(
            &[
                "fit",
                "m.stow",
                "--reference",
                reference,
                "--column",
                "force",
                "--vary",
                "parcel.c",
                "--json",
                "--max-evaluations",
                "20",
            ],
            &dir,
        ))
    };
    let (a, b) = (fit("truth/timeseries.csv"), fit("ms.csv"));
    assert_eq!(a["parameters"], b["parameters"], "{a}\n{b}");
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- 4. Bounded time and memory for any input ----

/// A FIFO or a folder where a file is read (a table, a reference, an import, a rainflow
/// file) is refused at once, not read for ever.
#[test]
#[cfg(unix)]
fn devices_fifos_and_folders_are_refused_at_once() {
    let dir = folder("fifo");
    let fifo = dir.join("pipe.csv");
    let made = Command::new("mkfifo").arg(&fifo).status().map(|s| s.success()).unwrap_or(false);
    if !made {
        eprintln!("note: no mkfifo here; the FIFO cases are not tested");
        return;
    }
    std::fs::write(
        dir.join("t.stow"),
        block("10 mm", "").replace("motion = stationary", "motion = table(\"pipe.csv\")"),
    )
    .unwrap();
    let o = stow(&["run", "t.stow"], &dir);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    std::fs::write(dir.join("i.stow"), format!("use pipe\n{}", block("10 mm", ""))).unwrap();
    std::fs::rename(&fifo, dir.join("pipe.stow")).unwrap();
    let o = stow(&["check", "i.stow"], &dir);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    let o = stow(&["rainflow", "pipe.stow", "--column", "s"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = stow(&["rainflow", ".", "--column", "s"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bins_jobs_and_study_sizes_are_bounded() {
    let dir = folder("bounds");
    std::fs::write(dir.join("m.stow"), block("10 mm", "")).unwrap();
    std::fs::write(dir.join("s.csv"), "s\n0\n1\n0\n").unwrap();
    for bins in ["0", "1000000000"] {
        let o = stow(&["rainflow", "s.csv", "--column", "s", "--bins", bins], &dir);
        assert_eq!(o.status.code(), Some(2), "{bins}: {}", stderr(&o));
    }
    let o = stow(&["plot", "rainflow", "s.csv", "--column", "s", "--bins", "100000", "-o", "r.svg"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = stow(
        &["sweep", "m.stow", "--vary", "parcel.c=1 N*s/m..2 N*s/m:2", "--jobs", "100000", "-o", "x.csv"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let grid = [
        "sweep",
        "m.stow",
        "--vary",
        "parcel.c=1 N*s/m..2 N*s/m:100000",
        "--vary",
        "parcel.total=1 kg..2 kg:100000",
        "-o",
        "x.csv",
    ];
    let o = stow(&grid, &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--shard I/10000"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

/// 20,000 particles named one by one check in about the time of the same as an array
/// (quadratic lookups made it a minute).
#[test]
fn checking_many_named_particles_is_not_quadratic() {
    let dir = folder("many_names");
    let n = 20_000;
    let mut text = String::from("model chain() {\n");
    for i in 0..n {
        text.push_str(&format!("    particle p{i} {{ mass = 1 kg }}\n"));
    }
    for i in 0..n - 1 {
        text.push_str(&format!("    spring p{i} -- p{} {{ stiffness = 1 kN/m }}\n", i + 1));
    }
    text.push_str("    contact floor: p0 on shelf { stiffness = 100 kN/m }\n}\n");
    text.push_str("vehicle g { motion = stationary }\nmount m on g { at = (0, 0, 0) m }\n");
    text.push_str("cargo c = chain() in m { start = drop(1 mm) }\nsimulate { until = 0.01 s }\n");
    std::fs::write(dir.join("m.stow"), text).unwrap();
    let o = stow(&["check", "m.stow"], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- 5. Files are never lost, never half-written, never silently replaced ----

#[test]
fn outputs_that_name_an_input_or_a_missing_folder_are_refused_before_the_work() {
    let dir = folder("outputs");
    let model = block("10 mm", "");
    std::fs::write(dir.join("m.stow"), &model).unwrap();
    let o = stow(&["sweep", "m.stow", "--vary", "parcel.c=1 N*s/m..2 N*s/m:2", "-o", "m.stow"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("which this command reads"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(dir.join("m.stow")).unwrap(), model, "the model is untouched");
    let o = stow(&["sweep", "m.stow", "--vary", "parcel.c=1 N*s/m..2 N*s/m:2", "-o", "nowhere/s.csv"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("does not exist"), "{}", stderr(&o));
    assert!(!stdout(&o).contains("swept"), "refused before the sweep ran: {}", stdout(&o));
    let o = stow(&["report", "m.stow", "-o", "."], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A result set is replaced whole or not at all: a folder where `summary.json` would go
/// makes the run fail, and the other two files keep the previous run.
#[test]
fn a_result_set_is_replaced_whole_or_not_at_all() {
    let dir = folder("result_set");
    std::fs::write(dir.join("m.stow"), block("10 mm", "")).unwrap();
    assert_eq!(stow(&["run", "m.stow", "--out", "o"], &dir).status.code(), Some(0));
    let before = std::fs::read(dir.join("o/timeseries.csv")).unwrap();
    std::fs::remove_file(dir.join("o/summary.json")).unwrap();
    std::fs::create_dir(dir.join("o/summary.json")).unwrap();
    let o = stow(&["run", "m.stow", "--set", "parcel.total=3 kg", "--out", "o"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(std::fs::read(dir.join("o/timeseries.csv")).unwrap(), before, "the old time series stays");
    let names: Vec<String> = std::fs::read_dir(dir.join("o"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 3, "no temporary file or backup is left: {names:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// SIGTERM and SIGHUP during a run are handled like Ctrl-C: exit 130, the old results stay,
/// nothing else is left.
#[test]
#[cfg(unix)]
fn termination_signals_leave_the_previous_results() {
    for signal in ["-TERM", "-HUP"] {
        let dir = folder(&format!("signal{signal}"));
        let text = include_str!("../models/drop_test.stow")
            .replace("until  = 1.5 s", "until  = 100000 s\n    max_step = 1 ms")
            .replace("sample = 10 kHz", "sample = 1 Hz");
        std::fs::write(dir.join("long.stow"), text).unwrap();
        std::fs::create_dir(dir.join("results")).unwrap();
        std::fs::write(dir.join("results/timeseries.csv"), "previous results\n").unwrap();
        let mut child = Command::new(env!("CARGO_BIN_EXE_stow"))
            .args(["run", "long.stow", "--out", "results"])
            .current_dir(&dir)
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("started");
        std::thread::sleep(std::time::Duration::from_millis(700));
        assert!(Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap().success());
        let status = child.wait().expect("it ends");
        assert_eq!(status.code(), Some(130), "{signal}: {status:?}");
        assert_eq!(
            std::fs::read_to_string(dir.join("results/timeseries.csv")).unwrap(),
            "previous results\n"
        );
        assert_eq!(
            std::fs::read_dir(dir.join("results")).unwrap().count(),
            1,
            "{signal}: nothing else is left"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// Shards of different studies (another seed) are refused, and so is a study whose last
/// shard is missing.
#[test]
fn merge_refuses_shards_of_other_studies_and_a_missing_last_shard() {
    let dir = folder("merge");
    std::fs::write(dir.join("m.stow"), block("10 mm", "")).unwrap();
    let sample = |seed: &str, shard: &str, out: &str| {
        let args = [
            "sweep",
            "m.stow",
            "--sample",
            "parcel.c=uniform(10 N*s/m, 60 N*s/m)",
            "--samples",
            "4",
            "--seed",
            seed,
            "--shard",
            shard,
            "-o",
            out,
        ];
        assert_eq!(stow(&args, &dir).status.code(), Some(0));
    };
    sample("1", "1/2", "a1.csv");
    sample("1", "2/2", "a2.csv");
    sample("2", "2/2", "b2.csv");
    let o = stow(&["merge", "a1.csv", "b2.csv", "-o", "x.csv"], &dir);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("another study"), "{}", stderr(&o));
    let o = stow(&["merge", "a1.csv", "-o", "x.csv"], &dir);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("2 variants of the study are missing"), "{}", stderr(&o));
    assert_eq!(stow(&["merge", "a1.csv", "a2.csv", "-o", "x.csv"], &dir).status.code(), Some(0));
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- 6. Errors that point at the user's mistake ----

#[test]
fn errors_point_at_the_users_mistake() {
    let dir = folder("errors");
    // Another separator gets a hint, not only "no column".
    std::fs::write(dir.join("semi.csv"), "t;s\n0;1,5\n1;2,5\n").unwrap();
    let o = stow(&["rainflow", "semi.csv", "--column", "s"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("semicolons and its numbers have a decimal comma"), "{}", stderr(&o));
    // A bare name finds `name [unit]`, in rainflow as in fit.
    std::fs::write(dir.join("s.csv"), "t [s],contact [N]\n0,0\n1,5\n2,0\n").unwrap();
    let o = stow(&["rainflow", "s.csv", "--column", "contact"], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // A course option at fault is named.
    let o = stow(&["course", "--class", "E", "--speed", "0.001mph", "--length", "300m", "-o", "c.csv"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("at 0.00044704 m/s sampled at 1000 Hz"), "{}", stderr(&o));
    // Control characters from a model file are escaped, never sent to the terminal.
    std::fs::write(dir.join("esc.stow"), "param x = 1 m + 1 s // \u{1b}[31mred\n").unwrap();
    let o = stow(&["check", "esc.stow"], &dir);
    assert!(!stderr(&o).contains('\u{1b}'), "{}", stderr(&o));
    assert!(stderr(&o).contains("\\u{1b}"), "{}", stderr(&o));
    // `--set` of a name that matches nothing lists the parameters, with a suggestion.
    std::fs::write(dir.join("m.stow"), block("10 mm", "")).unwrap();
    let o = stow(&["run", "m.stow", "--set", "parcel.totl=1 kg"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("did you mean `parcel.total`? the parameters are"), "{}", stderr(&o));
    // A wrong unit in a library model's argument is reported at the call.
    std::fs::write(
        dir.join("lib.stow"),
        "use cargo.sand_bag
vehicle g { motion = stationary }
mount b on g { at = (0, 0, 0) m }
cargo bag = sand_bag(k = 75 kN) in b { start = settled }
simulate { until = 1 s }
",
    )
    .unwrap();
    let o = stow(&["check", "lib.stow", "--short"], &dir);
    assert!(
        stderr(&o).starts_with("lib.stow:4:22: error[E0301]: the argument `k` of `sand_bag`"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Huge numbers are written in exponent form, in a sweep's CSV too (a pseudo-damage of
/// 1e41 was written with 42 digits).
#[test]
fn huge_numbers_are_written_in_exponent_form() {
    assert_eq!(stow::diag::number(1.1025457566104907e41), "1.1025457566104907e41");
    assert_eq!(stow::diag::number(2.5e-9), "2.5e-9");
    assert_eq!(stow::diag::number(0.25), "0.25");
    assert_eq!(stow::diag::number(123456.0), "123456");
    let back: f64 = stow::diag::number(1.1025457566104907e41).parse().unwrap();
    assert_eq!(back, 1.1025457566104907e41, "reads back to the same bits");
}

// ---- 7. Warnings a user can act on ----

/// Two vehicles reading one log with spikes get one warning; `spike_threshold = off`
/// silences it; `--no-warnings` hides every warning.
#[test]
fn spike_warnings_are_once_per_file_tunable_and_silenced() {
    let Some(log) = shared_snow_log() else { return };
    let dir = folder("spikes");
    std::fs::copy(&log, dir.join("snow.csv")).unwrap();
    let model = |options: &str| {
        format!(
            "model block(total = 2 kg) {{
    particle body {{ mass = total }}
    contact floor: body on shelf {{ stiffness = 100 kN/m }}
}}
vehicle a {{ motion = table(\"snow.csv\", format = imu{options}) }}
vehicle b {{ motion = table(\"snow.csv\", format = imu{options}) }}
mount ma on a {{ at = (0, 0, 0) m }}
mount mb on b {{ at = (0, 0, 0) m }}
cargo x = block() in ma {{ start = settled }}
cargo y = block() in mb {{ start = settled }}
simulate {{ until = 1 s }}
"
        )
    };
    std::fs::write(dir.join("m.stow"), model("")).unwrap();
    let o = stow(&["run", "m.stow"], &dir);
    assert_eq!(stderr(&o).matches("W0504").count(), 1, "{}", stderr(&o));
    let o = stow(&["run", "m.stow", "--no-warnings"], &dir);
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    std::fs::write(dir.join("off.stow"), model(", spike_threshold = off")).unwrap();
    let o = stow(&["run", "off.stow"], &dir);
    assert!(!stderr(&o).contains("W0504"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The BorealTC snow log beside the repository, if it is there (a user's clone has no
/// `../shared`).
fn shared_snow_log() -> Option<PathBuf> {
    let log = crate_root().join("models/data/snow_imu_00.csv");
    if log.exists() {
        return Some(log);
    }
    eprintln!("note: no snow log here; the spike-warning cases are not tested");
    None
}

#[test]
fn result_files_get_the_mode_of_any_new_file_and_a_replaced_file_keeps_its_own() {
    use std::os::unix::fs::PermissionsExt;
    let dir = folder("modes");
    std::fs::write(dir.join("m.stow"), block("10 mm", "")).unwrap();
    // What the system gives a new file here (0666 less the umask).
    let probe = dir.join("probe");
    std::fs::File::create(&probe).unwrap();
    let expected = std::fs::metadata(&probe).unwrap().permissions().mode() & 0o777;
    let o = stow(&["run", "m.stow", "--out", "o", "-q"], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for name in ["timeseries.csv", "events.csv", "summary.json"] {
        let mode = std::fs::metadata(dir.join("o").join(name)).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, expected, "{name}: {mode:o}, not {expected:o}");
    }
    let events = dir.join("o/events.csv");
    std::fs::set_permissions(&events, std::fs::Permissions::from_mode(0o640)).unwrap();
    let o = stow(&["run", "m.stow", "--out", "o", "-q"], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(std::fs::metadata(&events).unwrap().permissions().mode() & 0o777, 0o640);
}

#[test]
fn the_rms_of_huge_finite_values_is_finite() {
    let dir = folder("rms");
    std::fs::write(dir.join("m.stow"), block("10 mm", "output big = 1e200 * parcel.force / 1 N")).unwrap();
    let o = stow(&["run", "m.stow", "--json"], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let big = &json(&o)["outputs"]["big"];
    let (max, rms, mean) =
        (big["max"].as_f64().unwrap(), big["rms"].as_f64().unwrap(), big["mean"].as_f64().unwrap());
    assert!(rms.is_finite() && rms > 0.0 && rms <= max, "rms {rms}, max {max}");
    assert!(mean.is_finite() && mean <= rms, "mean {mean}");
}

#[test]
fn rainflow_totals_are_never_negative_zero_and_an_overflowing_damage_is_an_error() {
    let dir = folder("rainflow-totals");
    std::fs::write(dir.join("h.csv"), "t,x\n0,0\n1,1\n").unwrap();
    let o = stow(&["rainflow", "h.csv", "--column", "x", "--json", "--hysteresis", "1000"], &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stdout(&o).contains("-0.0"), "{}", stdout(&o));
    std::fs::write(dir.join("s.csv"), "t,x\n0,-1e300\n1,1e300\n2,-1e300\n3,1e300\n").unwrap();
    let o = stow(&["rainflow", "s.csv", "--column", "x"], &dir);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    assert!(stderr(&o).contains("overflow"), "{}", stderr(&o));
}

#[test]
fn a_grid_axis_longer_than_a_study_is_refused_before_it_is_built() {
    let dir = folder("axis");
    std::fs::write(dir.join("m.stow"), block("10 mm", "")).unwrap();
    let o =
        stow(&["sweep", "m.stow", "-q", "--vary", "parcel.c=1N*s/m..5N*s/m:4294967296", "-o", "s.csv"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("from 1 to 1000000"), "{}", stderr(&o));
    assert!(!dir.join("s.csv").exists());
}

#[test]
fn a_files_control_characters_do_not_reach_the_terminal() {
    let dir = folder("control");
    std::fs::write(dir.join("s.csv"), "t,x\u{1b}]0;owned\u{7}\u{1b}[2J\n0,1\n1,2\n").unwrap();
    let o = stow(&["rainflow", "s.csv", "--column", "y"], &dir);
    assert_ne!(o.status.code(), Some(0));
    assert!(!stderr(&o).contains('\u{1b}') && !stderr(&o).contains('\u{7}'), "{:?}", stderr(&o));
    let name = "m\u{1b}[31m.stow";
    std::fs::write(dir.join(name), "model broken(").unwrap();
    let o = stow(&["check", name], &dir);
    assert_ne!(o.status.code(), Some(0));
    assert!(!stderr(&o).contains('\u{1b}'), "{:?}", stderr(&o));
}

#[test]
fn a_stress_that_is_nan_between_samples_is_refused_by_fatigue_at_any_sample_rate() {
    // ln of the gap plus one reaches ln(0) only deep in the impact, between 10 Hz samples.
    let dir = folder("nan-between");
    let text = block(
        "10 mm",
        "fatigue f {\n    method = pseudo_damage(m = 1)\n    stress = 1 MPa * ln(parcel.floor.gap / (0.19 mm) + 1)\n}",
    );
    for rate in ["10 Hz", "1 kHz"] {
        std::fs::write(dir.join("m.stow"), text.replace("sample = 1 kHz", &format!("sample = {rate}")))
            .unwrap();
        let o = stow(&["fatigue", "m.stow"], &dir);
        assert_eq!(o.status.code(), Some(1), "{rate}: {}{}", stdout(&o), stderr(&o));
        assert!(stderr(&o).contains("infinite or NaN"), "{rate}: {}", stderr(&o));
    }
}

#[test]
fn runs_of_absurd_rates_are_refused_at_once_even_near_the_largest_numbers() {
    // A damping of 1e300 or a mass of 1e-300 kg: rates of 1e298 and more, whose squares
    // overflow; the estimate still sees them, and the run is refused before it starts.
    let dir = folder("absurd-rates");
    std::fs::write(dir.join("m.stow"), block("10 mm", "")).unwrap();
    for set in ["parcel.c=1e300N*s/m", "parcel.total=1e-300kg"] {
        let started = std::time::Instant::now();
        let o = stow(&["run", "m.stow", "--set", set], &dir);
        assert_eq!(o.status.code(), Some(1), "{set}: {}", stderr(&o));
        assert!(stderr(&o).contains("the fastest motion of this model"), "{set}: {}", stderr(&o));
        assert!(started.elapsed().as_secs() < 10, "{set}: refused only after {:?}", started.elapsed());
    }
}

#[test]
fn a_data_file_of_endless_lines_is_refused_without_taking_memory() {
    let dir = folder("long-line");
    let mut text = String::from("t,x");
    text.push_str(&"y".repeat(2 << 20));
    text.push_str("\n0,1\n1,2\n");
    std::fs::write(dir.join("s.csv"), text).unwrap();
    let o = stow(&["rainflow", "s.csv", "--column", "x"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("line 1 is 2097155 bytes long"), "{}", stderr(&o));
    assert!(stderr(&o).len() < 1000, "a short message, not the line");
}

#[test]
fn a_set_value_that_does_not_parse_is_a_usage_error() {
    let dir = folder("set-parse");
    std::fs::write(dir.join("m.stow"), block("10 mm", "")).unwrap();
    for value in ["parcel.c=1e400N*s/m", "parcel.c=-inf", "parcel.c=inf"] {
        let o = stow(&["run", "m.stow", "--set", value], &dir);
        assert_eq!(o.status.code(), Some(2), "{value}: {}", stderr(&o));
    }
}

#[test]
fn a_start_with_an_acceleration_no_vehicle_has_is_refused_at_once() {
    // A mount 1e300 m from the centre of a hull turning at 2 rad/s: 4e300 m/s².
    let dir = folder("huge-acceleration");
    std::fs::write(dir.join("hull.csv"), "t,fx,fy,fz,wx,wy,wz\n0,0,0,9.80665,0,0,2\n1,0,0,9.80665,0,0,2\n")
        .unwrap();
    let text = block("10 mm", "")
        .replace("vehicle ground { motion = stationary }", "vehicle ground { motion = table(\"hull.csv\") }")
        .replace("at = (0, 0, 0) m; normal = (0, 0, 1)", "at = (1e300, 0, 0) m; normal = (1, 0, 0)");
    std::fs::write(dir.join("m.stow"), text).unwrap();
    let started = std::time::Instant::now();
    let o = stow(&["run", "m.stow"], &dir);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("more than any vehicle gives"), "{}", stderr(&o));
    assert!(started.elapsed().as_secs() < 10);
}
