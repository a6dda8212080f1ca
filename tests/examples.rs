//! Every shipped file: the syntax tree of each file in `stdlib/` and `models/` (what
//! `stow emit --ast` prints), and a clean `stow check` of each. The stdlib embedded in the
//! binary must be exactly the `stdlib/` folder.

use std::path::PathBuf;

use stow::diag::{Diagnostics, Severity, SourceMap};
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
fn ast_of_every_shipped_file() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots/ast");
    settings.set_prepend_module_to_snapshot(false);
    for file in shipped_files() {
        let text = std::fs::read_to_string(crate_root().join(&file)).expect("shipped files are UTF-8");
        let mut sources = SourceMap::new();
        let id = sources.add(file.display().to_string(), text.clone());
        let mut diags = Diagnostics::new();
        let tree = stow::syntax::parse_file(id, &text, &mut diags);
        let diags = diags.into_vec();
        assert!(
            diags.is_empty(),
            "{}:\n{}",
            file.display(),
            stow::diag::render(&sources, &diags, stow::diag::Style::Plain)
        );
        let json = serde_json::to_string_pretty(&tree).expect("the AST serialises");
        let name = file.display().to_string().replace(['/', '\\'], "__");
        settings.bind(|| insta::assert_snapshot!(name, json));
    }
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
