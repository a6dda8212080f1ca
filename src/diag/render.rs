//! Rendering diagnostics: source excerpts with carets through `codespan-reporting` (plain
//! text or colour on a terminal), or one short line each. The words come from
//! [`Problem`](super::Problem); nothing here writes any.

use std::fmt::Write as _;
use std::ops::Range;

use codespan_reporting::diagnostic::{Diagnostic as CsDiagnostic, Label, LabelStyle, Severity as CsSeverity};
use codespan_reporting::files::{self, Files};
use codespan_reporting::term;

use super::{Diagnostic, FileId, Severity, SourceMap};

impl<'a> Files<'a> for SourceMap {
    type FileId = FileId;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: FileId) -> Result<&'a str, files::Error> {
        self.files.get(id.0 as usize).map(|f| f.name.as_str()).ok_or(files::Error::FileMissing)
    }

    fn source(&'a self, id: FileId) -> Result<&'a str, files::Error> {
        self.files.get(id.0 as usize).map(|f| f.text.as_str()).ok_or(files::Error::FileMissing)
    }

    fn line_index(&'a self, id: FileId, byte_index: usize) -> Result<usize, files::Error> {
        let f = self.files.get(id.0 as usize).ok_or(files::Error::FileMissing)?;
        Ok(f.line_starts.partition_point(|&s| s <= byte_index).saturating_sub(1))
    }

    fn line_range(&'a self, id: FileId, line_index: usize) -> Result<Range<usize>, files::Error> {
        let f = self.files.get(id.0 as usize).ok_or(files::Error::FileMissing)?;
        let start = *f.line_starts.get(line_index).ok_or(files::Error::LineTooLarge {
            given: line_index,
            max: f.line_starts.len().saturating_sub(1),
        })?;
        let end = f.line_starts.get(line_index + 1).copied().unwrap_or(f.text.len());
        Ok(start..end)
    }
}

impl Diagnostic {
    fn to_codespan(&self) -> CsDiagnostic<FileId> {
        let severity = match self.severity() {
            Severity::Error => CsSeverity::Error,
            Severity::Warning => CsSeverity::Warning,
        };
        let mut labels = vec![
            Label::new(LabelStyle::Primary, self.span.file, self.span.range())
                .with_message(self.problem.label()),
        ];
        for (span, text) in &self.related {
            labels
                .push(Label::new(LabelStyle::Secondary, span.file, span.range()).with_message(text.clone()));
        }
        let mut notes = Vec::new();
        if let Some(hint) = self.problem.hint() {
            notes.push(format!("hint: {hint}"));
        }
        notes.extend(self.notes.iter().map(|n| format!("hint: {n}")));
        CsDiagnostic::new(severity)
            .with_code(self.problem.code())
            .with_message(self.problem.message())
            .with_labels(labels)
            .with_notes(notes)
    }
}

/// How diagnostics are rendered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// Source excerpts with carets, no colour (tests, pipes, `NO_COLOR`).
    Plain,
    /// One line each: `file:line:col: error[E0101]: message`.
    Short,
}

/// Renders diagnostics as text (no colour), in the given style.
pub fn render(sources: &SourceMap, diagnostics: &[Diagnostic], style: Style) -> String {
    let mut out = String::new();
    for d in diagnostics {
        match style {
            Style::Short => {
                let (line, col) = sources.line_col(d.span.file, d.span.start as usize);
                let sev = match d.severity() {
                    Severity::Error => "error",
                    Severity::Warning => "warning",
                };
                let _ = writeln!(
                    out,
                    "{}:{line}:{col}: {sev}[{}]: {}",
                    sources.file(d.span.file).name,
                    d.problem.code(),
                    d.problem.message()
                );
            }
            Style::Plain => {
                let config = term::Config::default();
                if term::emit_to_string(&mut out, &config, sources, &d.to_codespan()).is_err() {
                    // The span does not fit the file (a bug, never user input): still say what is wrong.
                    let _ = writeln!(out, "error[{}]: {}", d.problem.code(), d.problem.message());
                }
            }
        }
    }
    out
}

/// Renders diagnostics in colour to a terminal stream.
pub fn emit_colored(
    sources: &SourceMap,
    diagnostics: &[Diagnostic],
    stream: &mut dyn term::WriteStyle,
) -> Result<(), files::Error> {
    let config = term::Config::default();
    for d in diagnostics {
        term::emit_to_write_style(stream, &config, sources, &d.to_codespan())?;
    }
    Ok(())
}
