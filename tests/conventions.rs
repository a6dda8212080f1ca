//! Command-line conventions: `stow check --json`, `--quiet`, shell completions, and the
//! exit statuses and an example in every command's `--help`.

use crate::figures::{scratch, stderr, stow};

#[test]
fn check_json_reports_every_file_with_its_diagnostics() {
    let o = stow(&[
        "check",
        "--json",
        "models/drop_test.stow",
        "tests/fixtures/check/err/adding_metres_and_seconds.stow",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(stderr(&o), "", "JSON mode prints nothing else");
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    let files = doc["files"].as_array().expect("a list of files");
    assert_eq!(files.len(), 2);
    assert_eq!(files[0]["file"], "models/drop_test.stow");
    assert_eq!(files[0]["ok"], true);
    assert_eq!(files[0]["errors"], 0);
    assert_eq!(files[1]["ok"], false);
    assert_eq!(files[1]["errors"], 1);
    let d = &files[1]["diagnostics"][0];
    assert_eq!(d["code"], "E0302");
    assert_eq!(d["severity"], "error");
    assert_eq!(d["message"], "cannot add a length (mm) and a time (s)");
    assert_eq!(d["file"], "tests/fixtures/check/err/adding_metres_and_seconds.stow");
    assert_eq!((d["line"].as_u64(), d["column"].as_u64()), (Some(9), Some(47)));
}

#[test]
fn check_json_names_a_missing_file() {
    let o = stow(&["check", "--json", "models/no_such.stow"]);
    assert_eq!(o.status.code(), Some(2));
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    assert_eq!(doc["files"][0]["ok"], false);
    assert_eq!(doc["files"][0]["message"], "`models/no_such.stow` does not exist");
}

#[test]
fn quiet_drops_the_notes_but_not_the_errors() {
    let dir = scratch("quiet");
    let out = dir.join("f.svg");
    let o = stow(&["--quiet", "plot", "run", "models/drop_test.stow", "-o", out.to_str().expect("UTF-8")]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(stderr(&o), "");
    assert!(out.is_file());
    let o = stow(&["-q", "plot", "run", "models/no_such.stow", "-o", out.to_str().expect("UTF-8")]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o), "error: `models/no_such.stow` does not exist\n");
}

#[test]
fn completions_are_scripts_for_each_shell() {
    for (shell, marker) in [("bash", "_stow()"), ("zsh", "#compdef stow"), ("fish", "complete -c stow")] {
        let o = stow(&["completions", shell]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let script = String::from_utf8_lossy(&o.stdout);
        assert!(script.contains(marker), "{shell}: no `{marker}`");
        for command in ["check", "plot", "report", "fatigue"] {
            assert!(script.contains(command), "{shell}: `{command}` is not completed");
        }
    }
    let o = stow(&["completions", "tcsh"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn every_command_has_an_example_and_the_exit_statuses_in_its_help() {
    let commands: &[&[&str]] = &[
        &[],
        &["check"],
        &["emit"],
        &["run"],
        &["fatigue"],
        &["rainflow"],
        &["material"],
        &["course"],
        &["plot"],
        &["plot", "run"],
        &["plot", "material"],
        &["plot", "rainflow"],
        &["plot", "fatigue"],
        &["report"],
        &["completions"],
    ];
    for command in commands {
        let mut args = command.to_vec();
        args.push("--help");
        let o = stow(&args);
        assert_eq!(o.status.code(), Some(0), "stow {}: {}", args.join(" "), stderr(&o));
        let help = String::from_utf8_lossy(&o.stdout);
        assert!(
            help.contains("Exit status:\n  0  success\n  1  the model"),
            "stow {}:\n{help}",
            args.join(" ")
        );
        if !command.is_empty() && command != &["plot"] {
            assert!(help.contains("Example: stow "), "stow {} has no example:\n{help}", args.join(" "));
        }
    }
}
