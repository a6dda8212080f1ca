//! Spans, source files and diagnostics: the one place where the text of every message lives.
//!
//! Every problem `stow` reports about a model is a [`Diagnostic`]: a [`Problem`] (an enum
//! variant named for the problem, with a stable code such as `E0301`), a primary [`Span`],
//! optional secondary labels, and a severity. The wording of every message, label and hint is
//! written in `problem.rs`, in the `impl Problem` there and nowhere else, so it can be
//! reviewed in one place. `render.rs` renders diagnostics (caret-underlined source excerpts
//! by `codespan-reporting`, or one line each); `suggest.rs` finds the "did you mean" name.
//! This file holds the spans, the source map, the diagnostics and how messages write numbers.
//!
//! This module does no IO: files reach it as text through [`SourceMap`].

mod problem;
mod render;
mod suggest;

use std::ops::Range;

use codespan_reporting::files;

pub use problem::Problem;
pub use render::{Style, emit_colored, render};
pub use suggest::suggest;

/// Identifies a file in a [`SourceMap`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FileId(pub u32);

/// A byte range in one source file. Small and `Copy`, so every AST and IR node can keep one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Span {
    /// The file the range is in.
    pub file: FileId,
    /// Byte offset of the first character.
    pub start: u32,
    /// Byte offset one past the last character.
    pub end: u32,
}

impl Span {
    /// A span of `range` in `file`.
    pub fn new(file: FileId, range: Range<usize>) -> Span {
        Span { file, start: range.start as u32, end: range.end as u32 }
    }

    /// The smallest span covering both (which must be in the same file).
    pub fn to(self, other: Span) -> Span {
        Span { file: self.file, start: self.start.min(other.start), end: self.end.max(other.end) }
    }

    /// The byte range.
    pub fn range(self) -> Range<usize> {
        self.start as usize..self.end as usize
    }
}

/// One source file: its display name (as the author would type it) and its text.
#[derive(Debug, Clone)]
pub struct SourceFile {
    /// The name shown in diagnostics, e.g. `models/drop_test.stow` or `<stdlib>/cargo/sand_bag.stow`.
    pub name: String,
    /// The whole text.
    pub text: String,
    line_starts: Vec<usize>,
}

/// All source files of one compilation, so spans can be turned into `file:line:col`.
#[derive(Debug, Default, Clone)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    /// An empty map.
    pub fn new() -> SourceMap {
        SourceMap::default()
    }

    /// Adds a file and returns its id.
    pub fn add(&mut self, name: impl Into<String>, text: impl Into<String>) -> FileId {
        let text = text.into();
        let line_starts = files::line_starts(&text).collect();
        self.files.push(SourceFile { name: name.into(), text, line_starts });
        FileId((self.files.len() - 1) as u32)
    }

    /// The file with this id.
    pub fn file(&self, id: FileId) -> &SourceFile {
        &self.files[id.0 as usize]
    }

    /// Every file, in the order added.
    pub fn files(&self) -> &[SourceFile] {
        &self.files
    }

    /// The id of the file with this display name, if it was added.
    pub fn find(&self, name: &str) -> Option<FileId> {
        self.files.iter().position(|f| f.name == name).map(|i| FileId(i as u32))
    }

    /// The text a span covers.
    pub fn snippet(&self, span: Span) -> &str {
        self.file(span.file).text.get(span.range()).unwrap_or("")
    }

    /// 1-based line and column of a byte offset.
    pub fn line_col(&self, file: FileId, offset: usize) -> (usize, usize) {
        let f = self.file(file);
        let line = f.line_starts.partition_point(|&s| s <= offset).saturating_sub(1);
        let start = f.line_starts[line];
        let col = f.text.get(start..offset.min(f.text.len())).map_or(1, |s| s.chars().count() + 1);
        (line + 1, col)
    }
}

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// Worth knowing; the model still compiles.
    Warning,
    /// The model cannot be compiled or run.
    Error,
}

/// A problem at a place in a model file.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// What is wrong.
    pub problem: Problem,
    /// Where (`None` for problems of a whole file, such as `NotUtf8`, when no text is loaded).
    pub span: Span,
    /// Further places that explain the problem, with their label text.
    pub related: Vec<(Span, String)>,
    /// What the caller could change to go on, for it to word in its own terms.
    pub remedy: Option<Remedy>,
    /// Further hints, after the problem's own (a caller's wording of the remedy).
    pub notes: Vec<String>,
}

/// What a caller could change to go on after a refused run, for it to word in its own terms
/// (a command-line flag, an option of an API): the library's messages name no flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Remedy {
    /// The output-size limit refused the run; `RunOptions::force` lifts it.
    LiftOutputLimit,
    /// The JIT cannot compile the scenario on this host; the interpreter runs it.
    Interpreter,
}

impl Diagnostic {
    /// A diagnostic of `problem` at `span`.
    pub fn new(problem: Problem, span: Span) -> Diagnostic {
        Diagnostic { problem, span, related: Vec::new(), remedy: None, notes: Vec::new() }
    }

    /// Adds a related place with a label.
    pub fn with_related(mut self, span: Span, label: impl Into<String>) -> Diagnostic {
        self.related.push((span, label.into()));
        self
    }

    /// The diagnostic with a remedy.
    pub fn with_remedy(mut self, remedy: Remedy) -> Diagnostic {
        self.remedy = Some(remedy);
        self
    }

    /// The severity of the problem.
    pub fn severity(&self) -> Severity {
        self.problem.severity()
    }
}

/// Collects diagnostics while a phase runs, so every error is reported, not just the first.
#[derive(Debug, Default)]
pub struct Diagnostics {
    list: Vec<Diagnostic>,
}

impl Diagnostics {
    /// An empty collection.
    pub fn new() -> Diagnostics {
        Diagnostics::default()
    }

    /// Records a problem at a span.
    pub fn report(&mut self, problem: Problem, span: Span) {
        self.list.push(Diagnostic::new(problem, span));
    }

    /// Records a prepared diagnostic.
    pub fn push(&mut self, diagnostic: Diagnostic) {
        self.list.push(diagnostic);
    }

    /// True when at least one error (not only warnings) was reported.
    pub fn has_errors(&self) -> bool {
        self.list.iter().any(|d| d.severity() == Severity::Error)
    }

    /// The number of errors.
    pub fn error_count(&self) -> usize {
        self.list.iter().filter(|d| d.severity() == Severity::Error).count()
    }

    /// Everything reported, in source order within each file.
    pub fn into_vec(mut self) -> Vec<Diagnostic> {
        self.list.sort_by_key(|d| (d.span.file, d.span.start, d.severity() == Severity::Warning));
        // The same problem can be found twice (a model is checked on its own and again as a
        // cargo), and the copies need not be next to each other after sorting.
        let mut seen = std::collections::HashSet::new();
        self.list.retain(|d| seen.insert(format!("{d:?}")));
        self.list
    }

    /// Drops every diagnostic after `range` that repeats the code and place of one in
    /// `range` (a problem of a model found when the model is checked on its own, and again,
    /// with the cargo's name in its message, when a cargo instantiates it unchanged).
    pub fn drop_repeats_of(&mut self, range: std::ops::Range<usize>) {
        let end = range.end.min(self.list.len());
        let first: std::collections::HashSet<(Span, &'static str)> =
            self.list[range.start.min(end)..end].iter().map(|d| (d.span, d.problem.code())).collect();
        let mut index = 0;
        self.list.retain(|d| {
            index += 1;
            index <= end || !first.contains(&(d.span, d.problem.code()))
        });
    }

    /// Drops the diagnostics reported after the first `len`.
    pub fn truncate(&mut self, len: usize) {
        self.list.truncate(len);
    }

    /// Keeps only the diagnostics `keep` accepts.
    pub fn retain(&mut self, keep: impl FnMut(&Diagnostic) -> bool) {
        self.list.retain(keep);
    }

    /// The number of diagnostics reported so far.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Whether nothing was reported.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Everything reported so far.
    pub fn as_slice(&self) -> &[Diagnostic] {
        &self.list
    }

    /// Moves everything from `other` in.
    pub fn extend(&mut self, other: Diagnostics) {
        self.list.extend(other.list);
    }
}

/// A number as messages show it: the shortest text that reads back to the same value, in
/// exponent form when it is very large or very small (`1e17`, `2.5e-9`), so that no
/// message prints a number of 300 digits.
pub fn number(v: f64) -> String {
    crate::data::number::format_number(v, &crate::data::number::NumberFormat::EXACT)
}

/// An estimate as messages show it: three significant digits (`1e15`, `3.3e-15`, `2.94e4`),
/// so that a rounded figure does not pass for an exact one.
pub fn approx(v: f64) -> String {
    crate::data::number::format_number(v, &crate::data::number::NumberFormat::Approximate { significant: 3 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_are_removed_even_when_apart() {
        let mut diags = Diagnostics::new();
        let span = Span::new(FileId(0), 3..4);
        for name in ["a", "b", "a", "b"] {
            diags.report(Problem::Unsupported { particle: name.into() }, span);
        }
        let kept: Vec<Problem> = diags.into_vec().into_iter().map(|d| d.problem).collect();
        assert_eq!(
            kept,
            vec![
                Problem::Unsupported { particle: "a".into() },
                Problem::Unsupported { particle: "b".into() }
            ]
        );
    }

    #[test]
    fn line_and_column_are_one_based() {
        let mut map = SourceMap::new();
        let f = map.add("a.stow", "ab\ncd\n");
        assert_eq!(map.line_col(f, 0), (1, 1));
        assert_eq!(map.line_col(f, 4), (2, 2));
        assert_eq!(map.line_col(f, 6), (3, 1));
    }
}
