//! `stow check` and `stow emit`.

use std::path::{Path, PathBuf};

use super::fs::FsLoader;
use super::render::{escape_control, print_diagnostics, print_stdout};
use super::{Context, Error};
use crate::diag::{Diagnostics, Severity, SourceMap};
use crate::sema::{self, Checked, Purpose};
use crate::syntax;

/// `stow check FILE...`: exit 0 when every file is clean, 1 when any has errors. With
/// `json`, the results go to stdout as one JSON document instead of text on stderr.
pub fn check(cx: &Context, files: &[PathBuf], json: bool) -> Result<(), Error> {
    let mut unreadable = false;
    let mut failed = false;
    let mut reports = Vec::new();
    for file in files {
        if let Err(error) = readable(file) {
            // The other files are checked all the same.
            error.print();
            unreadable = true;
            if json {
                reports.push(serde_json::json!({
                    "file": file.display().to_string(), "ok": false, "errors": 0, "warnings": 0,
                    "diagnostics": [], "message": error.to_string(),
                }));
            }
            continue;
        }
        let mut loader = FsLoader::new(cx.stdlib.clone());
        let mut sources = SourceMap::new();
        let (checked, diags) = sema::check(file, &mut loader, &mut sources, Purpose::Check, &[]);
        let diags = diags.into_vec();
        let errors = diags.iter().filter(|d| d.severity() == Severity::Error).count();
        let warnings = diags.len() - errors;
        failed |= checked.is_none();
        if json {
            reports.push(file_json(file, &sources, &diags, checked.as_ref(), errors, warnings));
            continue;
        }
        print_diagnostics(cx, &sources, &diags);
        // A file name's control characters must not reach the terminal either.
        let shown = escape_control(&file.display().to_string());
        match checked {
            Some(Checked::Scenario(s)) => {
                let particles: usize = s.cargos.iter().map(|c| c.particles.len()).sum();
                note!(
                    "{}: ok: scenario `{}` ({} cargo{}, {} particle{}, {} output{}){}",
                    shown,
                    s.name,
                    s.cargos.len(),
                    plural(s.cargos.len()),
                    particles,
                    plural(particles),
                    s.outputs.len(),
                    plural(s.outputs.len()),
                    warning_note(warnings)
                );
            }
            Some(Checked::Library) => note!("{shown}: ok: library{}", warning_note(warnings)),
            None => {
                note!("{shown}: {errors} error{}{}", plural(errors), warning_note(warnings));
            }
        }
    }
    if json {
        let doc = serde_json::json!({ "files": reports });
        print_stdout(&(serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"))?;
    }
    if unreadable {
        Err(Error::CommandLine)
    } else if failed {
        Err(Error::Model)
    } else {
        Ok(())
    }
}

/// One checked file as JSON: `{"file", "ok", "errors", "warnings", "diagnostics": [...]}`.
fn file_json(
    file: &Path,
    sources: &SourceMap,
    diags: &[crate::diag::Diagnostic],
    checked: Option<&Checked>,
    errors: usize,
    warnings: usize,
) -> serde_json::Value {
    let diagnostics: Vec<serde_json::Value> = diags
        .iter()
        .map(|d| {
            let (line, column) = sources.line_col(d.span.file, d.span.start as usize);
            serde_json::json!({
                "code": d.problem.code(),
                "severity": match d.severity() { Severity::Error => "error", Severity::Warning => "warning" },
                "message": d.problem.message(),
                "file": sources.file(d.span.file).name,
                "line": line,
                "column": column,
            })
        })
        .collect();
    let kind = match checked {
        Some(Checked::Scenario(_)) => Some("scenario"),
        Some(Checked::Library) => Some("library"),
        None => None,
    };
    serde_json::json!({
        "file": file.display().to_string(),
        "ok": checked.is_some(),
        "kind": kind,
        "errors": errors,
        "warnings": warnings,
        "diagnostics": diagnostics,
    })
}

/// `stow emit --ast|--ir|--clif FILE`.
pub fn emit(cx: &Context, file: &Path, ast: bool, ir: bool, clif: bool) -> Result<(), Error> {
    readable(file)?;
    if ir || clif {
        return emit_lowered(cx, file, clif);
    }
    if !ast {
        return Err(Error::NoStage);
    }
    let bytes = super::fs::read_file(file, super::fs::MAX_DATA_BYTES)
        .map_err(|e| Error::CannotRead { path: file.to_path_buf(), reason: e.to_string() })?;
    let mut sources = SourceMap::new();
    let mut diags = Diagnostics::new();
    let text = String::from_utf8_lossy(&bytes).into_owned();
    let id = sources.add(file.display().to_string(), text.clone());
    let tree = syntax::parse_file(id, &text, &mut diags);
    let diags = diags.into_vec();
    print_diagnostics(cx, &sources, &diags);
    if diags.iter().any(|d| d.severity() == Severity::Error) {
        return Err(Error::Model);
    }
    let json = serde_json::to_string_pretty(&tree).map_err(|e| Error::Usage(e.to_string()))?;
    print_stdout(&format!("{json}\n"))?;
    Ok(())
}

/// Checks that a path names a readable file, for a usage error before any compiling.
pub fn readable(path: &Path) -> Result<(), Error> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => Ok(()),
        Ok(_) => Err(Error::NotAFile(path.to_path_buf())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(Error::Missing(path.to_path_buf())),
        Err(e) => Err(Error::CannotRead { path: path.to_path_buf(), reason: e.to_string() }),
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

fn warning_note(n: usize) -> String {
    if n == 0 { String::new() } else { format!(", {n} warning{}", plural(n)) }
}

/// `stow emit --ir FILE`, or with `clif`, `stow emit --clif FILE`.
fn emit_lowered(cx: &Context, file: &Path, clif: bool) -> Result<(), Error> {
    let mut loader = FsLoader::new(cx.stdlib.clone());
    let mut sources = SourceMap::new();
    let (checked, diags) = sema::check(file, &mut loader, &mut sources, Purpose::Check, &[]);
    let lowered = match checked {
        Some(Checked::Scenario(s)) => Some(crate::ir::lower(*s)),
        Some(Checked::Library) => {
            print_diagnostics(cx, &sources, &diags.into_vec());
            return Err(Error::Library { file: file.to_path_buf(), what: "there is no system to emit" });
        }
        None => None,
    };
    print_diagnostics(cx, &sources, &diags.into_vec());
    match lowered {
        Some(l) if clif => {
            let text = crate::codegen::clif_text(&l.system).map_err(|e| Error::Usage(e.to_string()))?;
            print_stdout(&text)
        }
        Some(l) => {
            print_stdout(&crate::ir::display::listing(&l.system))?;
            Ok(())
        }
        None => Err(Error::Model),
    }
}
