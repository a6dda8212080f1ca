//! Every shipped file: each file in `stdlib/` and `models/` checks clean (no error, no
//! warning), and the stdlib embedded in the binary is exactly the `stdlib/` folder. Their
//! runs are pinned by rounded summaries in `shipped`; syntax trees are snapshotted for the
//! parse fixtures only (`syntax`).

use std::path::PathBuf;

use stow::diag::Severity;
use stow::sema::{Checked, Purpose};

use crate::support::{check_in_folder, crate_root, stow_files};

/// Every `.stow` file under `stdlib/` and `models/`, relative to the crate root.
pub fn shipped_files() -> Vec<PathBuf> {
    let root = crate_root();
    let mut files = Vec::new();
    let mut folders = vec![root.join("stdlib"), root.join("models")];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).expect("the shipped folders exist").flatten() {
            let path = entry.path();
            if path.is_dir() {
                folders.push(path);
            } else if path.extension().is_some_and(|x| x == "stow") {
                files.push(path.strip_prefix(&root).expect("under the root").to_path_buf());
            }
        }
    }
    files.sort();
    files
}

#[test]
fn there_are_shipped_files() {
    let files = shipped_files();
    assert!(files.iter().any(|f| f.starts_with("models")), "{files:?}");
    assert!(files.iter().any(|f| f.starts_with("stdlib")), "{files:?}");
    assert!(!stow_files(&crate_root().join("models")).is_empty());
}

#[test]
fn every_shipped_file_checks() {
    for file in shipped_files() {
        let outcome = check_in_folder(&crate_root(), &file, Purpose::Check, &[]);
        let expected_warnings: &[&str] = &[];
        assert!(
            outcome.diagnostics.iter().all(|d| d.severity() == Severity::Warning),
            "{} has errors:\n{}",
            file.display(),
            outcome.rendered()
        );
        assert_eq!(outcome.codes(), expected_warnings, "{}:\n{}", file.display(), outcome.rendered());
        match (&outcome.checked, file.starts_with("stdlib")) {
            (Some(Checked::Library), true) | (Some(Checked::Scenario(_)), false) => {}
            (other, _) => panic!("{}: unexpected result {other:?}", file.display()),
        }
    }
}

#[test]
fn the_embedded_stdlib_is_the_stdlib_folder() {
    let mut on_disk: Vec<String> = shipped_files()
        .iter()
        .filter_map(|f| f.strip_prefix("stdlib").ok())
        .map(|f| f.display().to_string().replace('\\', "/"))
        .collect();
    let mut embedded: Vec<String> = stow::sema::loader::STDLIB.iter().map(|(p, _)| p.to_string()).collect();
    on_disk.sort();
    embedded.sort();
    assert_eq!(on_disk, embedded);
    for (path, text) in stow::sema::loader::STDLIB {
        let disk = std::fs::read_to_string(crate_root().join("stdlib").join(path)).expect("readable");
        assert_eq!(&disk, text, "{path} differs from the embedded copy");
    }
}
