//! Turns source text into an [`ast::File`](super::ast::File), reporting every syntax error
//! it can find.
//!
//! The pest grammar (`grammar/stow.pest`) recognises one top-level item at a time. After a
//! syntax error the parser skips to the next line that starts (in column 1) with a top-level
//! keyword and carries on, so one typo does not hide the errors after it. Before pest sees
//! the text, a cheap scan bounds the nesting of brackets; operator precedence is resolved
//! here with an explicit stack (no recursion), and the depth of every expression is bounded,
//! so no input can overflow the stack: not while parsing, and not later, when other phases
//! walk the tree recursively. A node that cannot be built after a reported error is an
//! [`ExprKind::Error`](super::ast::ExprKind::Error), never a made-up number.
//!
//! By concern: this file drives pest item by item; `items.rs` builds items, elements and
//! blocks; `expr.rs` builds expressions (the shunting-yard, units, depth bounds);
//! `recovery.rs` holds the bracket scanner, the resynchronisation after an error and the
//! wording of syntax errors in the author's terms. This is the only module that names pest
//! types.

mod expr;
mod items;
mod recovery;
#[cfg(test)]
mod tests;

use pest::Parser as _;
use pest::iterators::Pair;

use super::ast::*;
use crate::diag::{Diagnostics, FileId, Problem, Span};
use recovery::{next_item_start, report_syntax_error, scan_brackets};

#[derive(pest_derive::Parser)]
#[grammar = "../grammar/stow.pest"]
struct StowGrammar;

/// The deepest nesting of brackets and of expression operators the parser accepts.
pub const MAX_DEPTH: usize = 64;

/// The largest model file accepted, in bytes.
pub const MAX_FILE_BYTES: usize = 4 << 20;

/// Words that start a top-level item, where the parser resumes after an error.
const ITEM_KEYWORDS: [&str; 10] =
    ["use", "param", "model", "material", "vehicle", "mount", "cargo", "output", "simulate", "fatigue"];

/// Words that start an element of a model body: the element kinds of `sema::registry` (a
/// test there holds them equal) and the model body's own statements.
pub(crate) const ELEMENT_KEYWORDS: [&str; 7] =
    ["particle", "spring", "damper", "contact", "output", "let", "for"];

/// The unit names the grammar knows, for suggestions.
pub const UNIT_NAMES: [&str; 33] = [
    "m", "mm", "cm", "km", "um", "s", "ms", "us", "min", "h", "kg", "g", "t", "tonne", "N", "kN", "MN", "Pa",
    "kPa", "MPa", "GPa", "J", "kJ", "W", "kW", "rad", "deg", "Hz", "kHz", "MHz", "mph", "gn", "km/h",
];

/// Parses a whole file. Errors go to `diags`; the returned tree holds every item that parsed.
pub fn parse_file(file: FileId, text: &str, diags: &mut Diagnostics) -> File {
    // Editors on Windows may start a UTF-8 file with a byte order mark: it is not text.
    let body_start = if text.starts_with('\u{feff}') { '\u{feff}'.len_utf8() } else { 0 };
    let docs = file_docs(&text[body_start..]);
    let mut items = Vec::new();
    if text.len() > MAX_FILE_BYTES {
        diags.report(
            Problem::FileTooLarge { bytes: text.len(), limit: MAX_FILE_BYTES },
            Span::new(file, 0..0),
        );
        return File { docs, items };
    }
    let brackets = scan_brackets(text);
    for &at in &brackets.too_deep {
        diags.report(Problem::NestingTooDeep { limit: MAX_DEPTH }, Span::new(file, at..at + 1));
    }
    let unclosed = brackets.unclosed;
    let mut too_deep = brackets.too_deep.into_iter().peekable();
    let mut pos = body_start;
    loop {
        pos = skip_trivia(text, pos);
        if pos >= text.len() {
            break;
        }
        // Resume after the first character, which need not be one byte long.
        let first_len = text[pos..].chars().next().map_or(1, char::len_utf8);
        let resume = next_item_start(text, pos + first_len);
        // Skip an item whose brackets nest too deeply: pest would recurse into it.
        while too_deep.peek().is_some_and(|&p| p < pos) {
            too_deep.next();
        }
        if too_deep.peek().is_some_and(|&p| p < resume) {
            pos = resume;
            continue;
        }
        let builder = Builder { file, base: pos, text };
        match StowGrammar::parse(Rule::item_entry, &text[pos..]) {
            Ok(mut pairs) => {
                let Some(entry) = pairs.next() else { break };
                let end = entry.as_span().end();
                if let Some(item) = entry.into_inner().next() {
                    let mut cx = Cx { builder, diags };
                    if let Some(item) = cx.item(item) {
                        items.push(item);
                    }
                }
                if end == 0 {
                    // Cannot happen (an item consumes its keyword), but never loop forever.
                    pos = resume;
                } else {
                    pos += end;
                }
            }
            Err(error) => {
                let error = with_attempts(error, || StowGrammar::parse(Rule::item_entry, &text[pos..]));
                report_syntax_error(&builder, &error, unclosed, diags);
                pos = resume;
            }
        }
    }
    File { docs, items }
}

/// Parses a lone value (the right side of `--set NAME=VALUE`). Errors go to `diags`.
pub fn parse_value(file: FileId, text: &str, diags: &mut Diagnostics) -> Option<Expr> {
    let builder = Builder { file, base: 0, text };
    match StowGrammar::parse(Rule::standalone_value, text) {
        Ok(mut pairs) => {
            let value = pairs.next()?.into_inner().next()?;
            let mut cx = Cx { builder, diags };
            Some(cx.value(value))
        }
        Err(error) => {
            let error = with_attempts(error, || StowGrammar::parse(Rule::standalone_value, text));
            report_syntax_error(&builder, &error, None, diags);
            None
        }
    }
}

/// The error with the tokens pest tried recorded, which syntax errors are described from:
/// `error` itself if it has them, else the error of parsing again with recording on.
///
/// Recording makes parsing about three times slower, so it is turned on only at the first
/// syntax error. The switch is process-wide and only ever turned on, so a parse on another
/// thread never loses it, and every error is described from its tokens either way.
fn with_attempts<T>(
    error: pest::error::Error<Rule>,
    parse_again: impl FnOnce() -> Result<T, pest::error::Error<Rule>>,
) -> pest::error::Error<Rule> {
    if error.parse_attempts().is_some_and(|a| !a.expected_tokens().is_empty()) {
        return error;
    }
    pest::set_error_detail(true);
    parse_again().err().unwrap_or(error)
}

/// The `//!` lines at the top of a file.
fn file_docs(text: &str) -> Vec<String> {
    text.lines()
        .map(str::trim_start)
        .skip_while(|l| l.is_empty())
        .take_while(|l| l.starts_with("//!") || l.is_empty())
        .filter_map(|l| l.strip_prefix("//!"))
        .map(|l| l.strip_prefix(' ').unwrap_or(l).to_string())
        .collect()
}

/// The `///` lines just above the line holding `offset`.
fn docs_above(text: &str, offset: usize) -> Vec<String> {
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let mut docs: Vec<String> = text[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .take_while(|l| l.starts_with("///") && !l.starts_with("////"))
        .map(|l| {
            let l = &l[3..];
            l.strip_prefix(' ').unwrap_or(l).to_string()
        })
        .collect();
    docs.reverse();
    docs
}

/// Skips spaces, line ends, `;` and comments.
fn skip_trivia(text: &str, mut pos: usize) -> usize {
    let bytes = text.as_bytes();
    while pos < bytes.len() {
        match bytes[pos] {
            b' ' | b'\t' | b'\r' | b'\n' | b';' => pos += 1,
            b'/' if bytes.get(pos + 1) == Some(&b'/') => {
                pos = text[pos..].find('\n').map_or(bytes.len(), |i| pos + i);
            }
            _ => break,
        }
    }
    pos
}

/// Span arithmetic for one item: pest positions are relative to the item's start.
#[derive(Clone, Copy)]
struct Builder<'t> {
    file: FileId,
    base: usize,
    text: &'t str,
}

/// The tree builder for one item: turns pest pairs into AST nodes.
struct Cx<'t, 'd> {
    builder: Builder<'t>,
    diags: &'d mut Diagnostics,
}

impl<'t> Cx<'t, '_> {
    fn span(&self, pair: &Pair<'_, Rule>) -> Span {
        let s = pair.as_span();
        Span::new(self.builder.file, self.builder.base + s.start()..self.builder.base + s.end())
    }

    fn ident(&self, pair: Pair<'_, Rule>) -> Ident {
        Ident { name: pair.as_str().to_string(), span: self.span(&pair) }
    }

    fn docs(&self, span: Span) -> Vec<String> {
        docs_above(self.builder.text, span.start as usize)
    }
}
