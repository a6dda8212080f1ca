//! The `stow` binary itself: exit statuses (0 clean, 1 model errors, 2 usage or IO), what
//! it prints, and that output to a pipe, or with `NO_COLOR`, has no terminal escape codes.

use std::path::Path;
use std::process::{Command, Output};

use crate::support::crate_root;

fn stow(args: &[&str], envs: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_stow"));
    command.args(args).current_dir(crate_root()).env_remove("NO_COLOR");
    for (k, v) in envs {
        command.env(k, v);
    }
    command.output().expect("the stow binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn assert_no_escapes(o: &Output) {
    assert!(!o.stderr.contains(&0x1b), "escape codes on stderr:\n{}", stderr(o));
    assert!(!o.stdout.contains(&0x1b), "escape codes on stdout:\n{}", stdout(o));
}

#[test]
fn a_clean_model_exits_0() {
    let o = stow(&["check", "models/drop_test.stow"], &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        stderr(&o),
        "models/drop_test.stow: ok: scenario `drop_test` (1 cargo, 2 particles, 1 output)\n"
    );
    assert_no_escapes(&o);
}

#[test]
fn several_files_are_checked_in_one_call() {
    let o = stow(&["check", "models/drop_test.stow", "stdlib/cargo/sand_bag.stow"], &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("stdlib/cargo/sand_bag.stow: ok: library"), "{}", stderr(&o));
}

#[test]
fn a_bad_model_exits_1_with_the_located_diagnostic() {
    let o = stow(&["check", "tests/fixtures/check/err/adding_metres_and_seconds.stow"], &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("error[E0302]: cannot add a length (mm) and a time (s)"), "{err}");
    assert!(err.contains("┌─ tests/fixtures/check/err/adding_metres_and_seconds.stow:"), "{err}");
    assert!(err.ends_with("tests/fixtures/check/err/adding_metres_and_seconds.stow: 1 error\n"), "{err}");
    assert_no_escapes(&o);
}

#[test]
fn short_diagnostics_are_one_line_each() {
    let o = stow(&["--short", "check", "tests/fixtures/check/err/adding_metres_and_seconds.stow"], &[]);
    assert_eq!(o.status.code(), Some(1));
    let first = stderr(&o).lines().next().unwrap_or_default().to_string();
    assert!(first.starts_with("tests/fixtures/check/err/adding_metres_and_seconds.stow:"), "{first}");
    assert!(first.contains(": error[E0302]: "), "{first}");
}

#[test]
fn a_missing_file_exits_2() {
    let o = stow(&["check", "models/no_such_model.stow"], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(stderr(&o), "error: `models/no_such_model.stow` does not exist\n");
}

#[test]
fn a_folder_is_not_a_model_file() {
    let o = stow(&["check", "models"], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(stderr(&o), "error: `models` is not a file\n");
}

#[test]
fn a_missing_file_among_good_ones_still_exits_2() {
    let o = stow(&["check", "models/drop_test.stow", "models/no_such_model.stow"], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("drop_test.stow: ok"), "{}", stderr(&o));
}

#[test]
fn no_arguments_exit_2_with_usage() {
    let o = stow(&[], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("Usage: stow"), "{}", stderr(&o));
    let o = stow(&["check"], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("Usage: stow check"), "{}", stderr(&o));
}

#[test]
fn help_exits_0() {
    let o = stow(&["--help"], &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("check") && out.contains("emit"), "{out}");
    assert_no_escapes(&o);
    let o = stow(&["check", "--help"], &[]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).contains("stow check models/drop_test.stow"), "{}", stdout(&o));
}

#[test]
fn an_unknown_option_exits_2() {
    let o = stow(&["check", "--frobnicate", "models/drop_test.stow"], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn a_negative_until_is_refused_with_its_reason() {
    // Not taken for an unknown option `-1`.
    let o = stow(&["run", "models/drop_test.stow", "--until", "-1s"], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("`--until -1s` must be after 0 s"), "{}", stderr(&o));
}

#[test]
fn no_color_and_pipes_get_plain_text() {
    for envs in [&[][..], &[("NO_COLOR", "1")][..], &[("TERM", "xterm-256color")][..]] {
        let o = stow(&["check", "tests/fixtures/check/err/adding_metres_and_seconds.stow"], envs);
        assert_eq!(o.status.code(), Some(1));
        assert_no_escapes(&o);
    }
}

#[test]
fn emit_ast_prints_json() {
    let o = stow(&["emit", "--ast", "models/drop_test.stow"], &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).expect("emit --ast prints JSON");
    assert_eq!(json["items"][0]["kind"]["item"], "use");
    // The library gives the same tree.
    let text = std::fs::read_to_string(crate_root().join("models/drop_test.stow")).expect("readable");
    let mut diags = stow::diag::Diagnostics::new();
    let tree = stow::syntax::parse_file(stow::diag::FileId(0), &text, &mut diags);
    assert_eq!(json, serde_json::to_value(&tree).expect("serialises"));
}

#[test]
fn emit_ast_of_a_file_with_syntax_errors_exits_1() {
    let o = stow(&["emit", "--ast", "tests/fixtures/parse/err/missing_value.stow"], &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("error[E0101]"), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
}

#[test]
fn emit_without_a_stage_exits_2() {
    let o = stow(&["emit", "models/drop_test.stow"], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn a_replacement_stdlib_folder_is_used() {
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("empty_stdlib");
    std::fs::create_dir_all(&folder).expect("can make a folder");
    let o = stow(&["--stdlib", folder.to_str().expect("UTF-8 path"), "check", "models/drop_test.stow"], &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("error[E0205]: cannot find the module `cargo.sand_bag`"), "{}", stderr(&o));
}

/// Runs `stow` with stdout and stderr sent to the given files (`/dev/full`: every write fails).
fn stow_into(args: &[&str], stdout: &str, stderr: &str) -> Option<Output> {
    let open = |p: &str| std::fs::OpenOptions::new().write(true).open(p).ok();
    let (out, err) = (open(stdout)?, open(stderr)?);
    let mut command = Command::new(env!("CARGO_BIN_EXE_stow"));
    command.args(args).current_dir(crate_root()).stdout(out).stderr(err);
    Some(command.output().expect("the stow binary runs"))
}

#[test]
fn output_that_cannot_be_written_is_an_error_and_a_full_stderr_no_panic() {
    // `/dev/full` refuses every write (Linux): the command must not exit 0 having lost its
    // output, nor panic (exit 101) on a message it cannot print.
    if !Path::new("/dev/full").exists() {
        eprintln!("no /dev/full here: skipped");
        return;
    }
    for args in [
        &["run", "models/drop_test.stow", "--json"][..],
        &["emit", "--ir", "models/drop_test.stow"],
        &["fatigue", "models/stowage_box.stow", "--json"],
        &["completions", "bash"],
    ] {
        let o = stow_into(args, "/dev/full", "/dev/null").expect("/dev/full and /dev/null open");
        assert_eq!(o.status.code(), Some(2), "{args:?} with stdout full");
    }
    let bad = "tests/fixtures/check/err/adding_metres_and_seconds.stow";
    let o = stow_into(&["check", bad], "/dev/null", "/dev/full").expect("files open");
    assert_eq!(o.status.code(), Some(1), "a model error with stderr full still exits 1, no panic");
    let o = stow_into(&["check", "models/drop_test.stow"], "/dev/null", "/dev/full").expect("files open");
    assert_eq!(o.status.code(), Some(0));
}
