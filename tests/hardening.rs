//! The failure modes a user hits, through the binary: no fixture makes it panic or die of a
//! signal, and the same input gives bit-identical result files run after run and on both
//! backends.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::support::{crate_root, stow_files};

fn stow(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stow"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the stow binary runs")
}

/// Every fixture: `check` for the parse and check fixtures, `run` for the run fixtures. Each
/// must end with an exit status the CLI documents (0, 1 or 2), never a panic (101) or a
/// signal, and a failure must say where it is.
#[test]
fn no_fixture_makes_the_binary_panic_or_die() {
    let fixtures = crate_root().join("tests/fixtures");
    let mut ran = 0;
    for (stage, command) in [
        ("parse/err", "check"),
        ("parse/ok", "check"),
        ("check/err", "check"),
        ("check/ok", "check"),
        ("run/err", "run"),
        ("run/ok", "run"),
    ] {
        let folder = fixtures.join(stage);
        for file in stow_files(&folder) {
            let name = file.file_name().expect("a name").to_string_lossy().into_owned();
            let args: Vec<&str> = if command == "run" {
                vec!["run", "--backend", "interp", &name]
            } else {
                vec!["check", &name]
            };
            let o = stow(&args, &folder);
            let code = o.status.code();
            assert!(
                matches!(code, Some(0..=2)),
                "`stow {command} {stage}/{name}` ended with {:?}:\n{}",
                o.status,
                String::from_utf8_lossy(&o.stderr)
            );
            if stage.ends_with("err") {
                assert_eq!(code, Some(1), "{stage}/{name} is a bad model: exit 1");
                let stderr = String::from_utf8_lossy(&o.stderr);
                assert!(
                    stderr.contains(&format!("{name}:")) || stderr.contains("error["),
                    "{stage}/{name}: {stderr}"
                );
            }
            ran += 1;
        }
    }
    assert!(ran > 100, "only {ran} fixtures");
}

fn out_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("stow-determinism-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The summary without its wall-clock times, which are the only numbers allowed to differ.
fn summary_without_times(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    let mut json: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let stats = json["stats"].as_object_mut().expect("stats");
    stats.remove("compile_s");
    stats.remove("solve_s");
    json
}

#[test]
fn the_same_run_gives_the_same_files_every_time_and_on_both_backends() {
    for model in ["models/drop_test.stow", "models/stowage_box.stow"] {
        let runs: Vec<(&str, &str)> = vec![("jit", "a"), ("jit", "b"), ("interp", "c")];
        let mut results = Vec::new();
        for (backend, tag) in runs {
            let dir = out_dir(&format!("{}-{tag}", model.replace('/', "_")));
            let o =
                stow(&["run", model, "--backend", backend, "--out", &dir.to_string_lossy()], &crate_root());
            assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
            let timeseries = std::fs::read(dir.join("timeseries.csv")).expect("timeseries.csv");
            let events = std::fs::read(dir.join("events.csv")).expect("events.csv");
            results.push((timeseries, events, summary_without_times(&dir)));
            let _ = std::fs::remove_dir_all(&dir);
        }
        assert!(results[0] == results[1], "{model}: two runs differ");
        assert!(results[0] == results[2], "{model}: the backends differ");
    }
}

#[test]
fn a_failed_run_leaves_the_previous_results() {
    let dir = out_dir("failed");
    let o = stow(&["run", "models/drop_test.stow", "--out", &dir.to_string_lossy()], &crate_root());
    assert_eq!(o.status.code(), Some(0));
    let before = std::fs::read(dir.join("timeseries.csv")).expect("written");
    // The same output folder, but a run that cannot start (a bad `--set`: a usage error).
    let o = stow(
        &["run", "models/drop_test.stow", "--set", "height=2 kg", "--out", &dir.to_string_lossy()],
        &crate_root(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read(dir.join("timeseries.csv")).expect("still there"), before);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Ctrl-C during a long run: the command exits with 130 and the previous results stay.
#[test]
#[cfg(unix)]
fn an_interrupted_run_exits_130_and_keeps_the_previous_results() {
    let dir = out_dir("interrupted");
    std::fs::create_dir_all(&dir).expect("a folder");
    let model = dir.join("long.stow");
    let text = include_str!("../models/drop_test.stow")
        .replace("until  = 1.5 s", "until  = 100000 s\n    max_step = 1 ms")
        .replace("sample = 10 kHz", "sample = 1 Hz");
    std::fs::write(&model, text).expect("a model");
    let results = dir.join("results");
    std::fs::create_dir_all(&results).expect("a folder");
    std::fs::write(results.join("timeseries.csv"), "previous results\n").expect("written");
    let mut child = Command::new(env!("CARGO_BIN_EXE_stow"))
        .args(["run", "long.stow", "--out", "results"])
        .current_dir(&dir)
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("started");
    std::thread::sleep(std::time::Duration::from_millis(700));
    let killed = Command::new("kill").args(["-INT", &child.id().to_string()]).status().expect("kill runs");
    assert!(killed.success());
    let status = child.wait().expect("it ends");
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert_eq!(std::fs::read_to_string(results.join("timeseries.csv")).expect("kept"), "previous results\n");
    let files: Vec<_> =
        std::fs::read_dir(&results).expect("a folder").flatten().map(|e| e.file_name()).collect();
    assert_eq!(files.len(), 1, "nothing else was written: {files:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
