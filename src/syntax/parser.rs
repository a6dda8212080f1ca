//! Turns source text into an [`ast::File`], reporting every syntax error it can find.
//!
//! The pest grammar (`grammar/stow.pest`) recognises one top-level item at a time. After a
//! syntax error the parser skips to the next line that starts (in column 1) with a top-level
//! keyword and carries on, so one typo does not hide the errors after it. Before pest sees
//! the text, a cheap scan bounds the nesting of brackets; operator precedence is resolved
//! here with an explicit stack (no recursion), and the depth of every expression is bounded,
//! so no input can overflow the stack: not while parsing, and not later, when other phases
//! walk the tree recursively.
//!
//! This is the only module that names pest types.

use pest::Parser as _;
use pest::iterators::Pair;

use super::ast::*;
use crate::diag::{Diagnostics, FileId, Problem, Span, suggest};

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

/// The unit names the grammar knows, for suggestions.
pub const UNIT_NAMES: [&str; 32] = [
    "m", "mm", "cm", "km", "um", "s", "ms", "us", "min", "h", "kg", "g", "t", "N", "kN", "MN", "Pa", "kPa",
    "MPa", "GPa", "J", "kJ", "W", "kW", "rad", "deg", "Hz", "kHz", "MHz", "mph", "gn", "km/h",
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
    let nesting = scan_nesting(file, text, diags);
    let unclosed = nesting.unclosed;
    let mut too_deep = nesting.too_deep.into_iter().peekable();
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

/// The start of the first line at or after `from` that begins with a top-level keyword.
fn next_item_start(text: &str, from: usize) -> usize {
    let mut line_start = match text.get(..from).and_then(|t| t.rfind('\n')) {
        Some(i) => i + 1,
        None => 0,
    };
    if line_start < from {
        // Start looking from the line after the one holding `from`.
        line_start = text[from..].find('\n').map_or(text.len(), |i| from + i + 1);
    }
    while line_start < text.len() {
        let line = &text[line_start..];
        let starts_item = ITEM_KEYWORDS.iter().any(|k| {
            line.starts_with(k)
                && !line[k.len()..].starts_with(|c: char| c.is_ascii_alphanumeric() || c == '_')
        });
        if starts_item {
            return line_start;
        }
        line_start = line.find('\n').map_or(text.len(), |i| line_start + i + 1);
    }
    text.len()
}

/// What the bracket scan found.
struct Nesting {
    /// Offsets of brackets nested deeper than [`MAX_DEPTH`] (one per excursion).
    too_deep: Vec<usize>,
    /// The innermost bracket still open at the end of the file, and its offset.
    unclosed: Option<(char, usize)>,
}

/// Checks bracket nesting without recursion. Reports brackets nested deeper than
/// [`MAX_DEPTH`], and finds the bracket left open at the end of the file.
fn scan_nesting(file: FileId, text: &str, diags: &mut Diagnostics) -> Nesting {
    let bytes = text.as_bytes();
    let mut open: Vec<(u8, usize)> = Vec::new();
    let mut too_deep = Vec::new();
    let mut depth_reported = false;
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                i = text[i..].find('\n').map_or(bytes.len(), |n| i + n);
                continue;
            }
            b'"' => {
                // Strings end at a quote or a line end; escapes skip one byte.
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' && bytes[i] != b'\n' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
            }
            c @ (b'(' | b'[' | b'{') => {
                open.push((c, i));
                if open.len() > MAX_DEPTH && !depth_reported {
                    diags.report(Problem::NestingTooDeep { limit: MAX_DEPTH }, Span::new(file, i..i + 1));
                    too_deep.push(i);
                    depth_reported = true;
                }
            }
            c @ (b')' | b']' | b'}') => {
                let want = match c {
                    b')' => b'(',
                    b']' => b'[',
                    _ => b'{',
                };
                if open.last().is_some_and(|&(o, _)| o == want) {
                    open.pop();
                    if open.is_empty() {
                        depth_reported = false;
                    }
                }
                // A stray or mismatched closer is left to the grammar, which says what it expected.
            }
            _ => {}
        }
        i += 1;
    }
    let unclosed = open.last().map(|&(c, at)| (c as char, at));
    Nesting { too_deep, unclosed }
}

/// The innermost bracket still open at the end of `text`, and its offset (strings and
/// comments skipped).
fn innermost_open(text: &str) -> Option<(char, usize)> {
    let bytes = text.as_bytes();
    let mut open: Vec<(u8, usize)> = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                i = text[i..].find('\n').map_or(bytes.len(), |n| i + n);
                continue;
            }
            b'"' => {
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' && bytes[i] != b'\n' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
            }
            c @ (b'(' | b'[' | b'{') => open.push((c, i)),
            c @ (b')' | b']' | b'}') => {
                let want = match c {
                    b')' => b'(',
                    b']' => b'[',
                    _ => b'{',
                };
                if open.last().is_some_and(|&(o, _)| o == want) {
                    open.pop();
                }
            }
            _ => {}
        }
        i += 1;
    }
    open.last().map(|&(c, at)| (c as char, at))
}

/// Turns a pest error into a located diagnostic in the author's terms.
fn report_syntax_error(
    b: &Builder,
    error: &pest::error::Error<Rule>,
    unclosed: Option<(char, usize)>,
    diags: &mut Diagnostics,
) {
    let rel = match error.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    };
    // pest names only the rules it tried, at the furthest place a rule was tried, which can
    // be well before the mistake (a missing `,` between arguments is a literal, not a rule).
    // The parse attempts also hold the literal tokens tried at the furthest place reached.
    let attempts = error.parse_attempts().filter(|a| !a.expected_tokens().is_empty());
    // A reserved word where a name should be: the attempts are those of the look-ahead that
    // refused it, past its end. Say what was expected at the word.
    let at_keyword = {
        let here = &b.text[b.base + rel..];
        ["if", "else"].iter().any(|k| {
            here.starts_with(k)
                && !here[k.len()..].starts_with(|c: char| c.is_ascii_alphanumeric() || c == '_')
        })
    };
    let attempts = attempts.filter(|_| !at_keyword);
    let rel = attempts.as_ref().map_or(rel, |a| a.max_position.max(rel));
    let at = b.base + rel;
    let rest = &b.text[at..];
    // At the very end of the file, "expected `}`" helps less than pointing at what is open.
    if rest.trim().is_empty()
        && let Some((delimiter, open_at)) = unclosed
    {
        diags.report(Problem::Unclosed { delimiter }, Span::new(b.file, open_at..open_at + 1));
        return;
    }
    let word_len = rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(rest.len());
    // `1 b = 2` is a missing separator before a property or argument, not a unit `b`.
    let before_equals = {
        let after = rest[word_len..].trim_start_matches([' ', '\t']);
        after.starts_with('=') && !after.starts_with("==")
    };
    let keyword = matches!(&rest[..word_len], "if" | "else");
    if word_len > 0
        && !before_equals
        && !keyword
        && follows_number(&b.text[..at])
        && !rest.starts_with(|c: char| c.is_ascii_digit())
    {
        let name = &rest[..word_len];
        diags.report(
            Problem::UnknownUnit { name: name.to_string(), suggestion: suggest(name, UNIT_NAMES) },
            Span::new(b.file, at..at + word_len),
        );
        return;
    }
    let expected = match (&attempts, &error.variant) {
        // pest does not export the token type; its `Display` is the token's text, or
        // `a..z` for a character range.
        (Some(a), _) => {
            let tokens: Vec<String> = a.expected_tokens().iter().map(ToString::to_string).collect();
            describe_expected_tokens(&tokens)
        }
        (None, pest::error::ErrorVariant::ParsingError { positives, .. }) => describe_expected(positives),
        (None, pest::error::ErrorVariant::CustomError { message }) => message.clone(),
    };
    // A bracket left open lets pest read on to the next item, which is not the mistake.
    if next_item_start(b.text, at) == at
        && let Some((delimiter, open_at)) = innermost_open(&b.text[b.base..at])
    {
        let open_at = b.base + open_at;
        diags.report(Problem::Unclosed { delimiter }, Span::new(b.file, open_at..open_at + 1));
        return;
    }
    let (found, len) = describe_found(rest);
    diags.report(Problem::Syntax { expected, found }, Span::new(b.file, at..at + len));
}

/// Whether the text ends with a number (and spaces): then a word after it must be a unit.
fn follows_number(before: &str) -> bool {
    let t = before.trim_end_matches([' ', '\t']);
    if t.len() == before.len() {
        return false;
    }
    let last_word_start =
        t.rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '.' || c == '_')).map_or(0, |i| i + 1);
    let word = &t[last_word_start..];
    !word.is_empty()
        && word.starts_with(|c: char| c.is_ascii_digit() || c == '.')
        && word.parse::<f64>().is_ok()
}

/// Says what the grammar would have accepted, in the author's terms.
fn describe_expected(positives: &[Rule]) -> String {
    let mut names: Vec<&str> = Vec::new();
    for rule in positives {
        let name = match rule {
            Rule::ident | Rule::name => "a name",
            Rule::word => "a property name",
            Rule::path => "a module path such as `cargo.sand_bag`",
            Rule::expr
            | Rule::operand
            | Rule::value
            | Rule::quantity
            | Rule::number
            | Rule::tuple
            | Rule::string
            | Rule::record
            | Rule::if_expr
            | Rule::call
            | Rule::neg => "a value",
            Rule::add
            | Rule::sub
            | Rule::mul
            | Rule::div
            | Rule::pow
            | Rule::lt
            | Rule::le
            | Rule::gt
            | Rule::ge
            | Rule::eq
            | Rule::ne => "an operator",
            Rule::unit_expr | Rule::unit_factor | Rule::unit_name => "a unit",
            Rule::unit_power => "a whole-number power",
            // A field or an index may follow any value, like an operator; never the mistake.
            Rule::field | Rule::index => "an operator",
            Rule::block | Rule::model_body => "`{`",
            Rule::property | Rule::case_entry => "a property `name = value`",
            Rule::particle_el
            | Rule::spring_el
            | Rule::damper_el
            | Rule::contact_el
            | Rule::output_el
            | Rule::let_el
            | Rule::for_el => {
                "an element (`particle`, `spring`, `damper`, `contact`, `output`, `let`, `for`)"
            }
            Rule::use_item
            | Rule::param_item
            | Rule::model_item
            | Rule::material_item
            | Rule::vehicle_item
            | Rule::mount_item
            | Rule::cargo_item
            | Rule::output_item
            | Rule::simulate_item
            | Rule::fatigue_item => {
                "an item (`use`, `param`, `model`, `material`, `vehicle`, `mount`, `cargo`, `output`, `simulate`, `fatigue`)"
            }
            Rule::param_list => "`(`",
            Rule::param_decl | Rule::arg => "an argument",
            Rule::endpoint => "a particle name",
            Rule::array_len => "`[`",
            Rule::shelf_kw => "`shelf`",
            Rule::keyword => "a keyword",
            Rule::if_kw => "`if`",
            Rule::else_kw => "`else`",
            Rule::EOI => "the end of the file",
            Rule::standalone_value => "a value",
            _ => "something else",
        };
        if !names.contains(&name) {
            names.push(name);
        }
    }
    match names.as_slice() {
        [] => "something else".into(),
        [one] => (*one).into(),
        [init @ .., last] => format!("{} or {}", init.join(", "), last),
    }
}

/// Says what the grammar would have accepted, from the tokens pest tried where it stopped,
/// grouped into the author's terms: "`,`, `)` or an operator".
fn describe_expected_tokens(tokens: &[String]) -> String {
    const OPERATORS: [&str; 11] = ["+", "-", "*", "/", "^", "<", "<=", ">", ">=", "==", "!="];
    const VALUE_STARTS: [&str; 5] = ["(", "\"", "{", "-", "if"];
    let is_range = |t: &str| {
        let c: Vec<char> = t.chars().collect();
        c.len() == 4 && c[1] == '.' && c[2] == '.'
    };
    let ranges = tokens.iter().any(|t| is_range(t));
    let texts: Vec<&str> =
        tokens.iter().map(String::as_str).filter(|t| !is_range(t) && *t != "BUILTIN_RULE").collect();
    let has = |t: &str| texts.contains(&t);
    let value = has("(") && has("\"");
    let operator = OPERATORS.iter().filter(|o| has(o)).count() >= 3;
    let unit = texts.iter().filter(|t| UNIT_NAMES.contains(t)).count() >= 5;
    let item = has("param") && has("model");
    let element = has("particle") && has("spring");
    // Inside brackets, and before a value that continues a line, a line break is only
    // spacing: never what is missing there.
    let line_break = (has("\n") || has(";")) && !has(")") && !has("]") && !has(",") && !value;
    let mut names: Vec<String> = Vec::new();
    for t in &texts {
        let skip = matches!(*t, " " | "\t" | "//" | "\r" | "\r\n" | "\n" | ";")
            || (operator && (OPERATORS.contains(t) || matches!(*t, "." | "[" | "..")))
            || (value && (VALUE_STARTS.contains(t) || *t == "."))
            || (unit && (UNIT_NAMES.contains(t) || t.len() <= 3 && t.chars().all(|c| c.is_ascii_alphabetic())))
            || (item && ITEM_KEYWORDS.contains(t))
            || (element && ELEMENT_KEYWORDS.contains(t))
            // The exponent of a number, `1e5`: never what the author missed.
            || t.eq_ignore_ascii_case("e")
            // The `_` a name may start with goes with the letters of "a name".
            || (ranges && *t == "_");
        if !skip {
            names.push(format!("`{t}`"));
        }
    }
    if item {
        names.push("an item (`use`, `param`, `model`, `material`, `vehicle`, `mount`, `cargo`, `output`, `simulate`, `fatigue`)".into());
    }
    if element {
        names.push("an element (`particle`, `spring`, `damper`, `contact`, `output`, `let`, `for`)".into());
    }
    if value {
        names.push("a value".into());
    } else if ranges {
        names.push("a name".into());
    }
    if operator {
        names.push("an operator".into());
    }
    if unit {
        names.push("a unit".into());
    }
    if line_break {
        names.push("a line break".into());
    }
    match names.as_slice() {
        [] => "something else".into(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {}", init.join(", "), last),
    }
}

/// Words that start an element of a model body.
const ELEMENT_KEYWORDS: [&str; 7] = ["particle", "spring", "damper", "contact", "output", "let", "for"];

/// Names the token at the start of `rest`, and its length in bytes.
fn describe_found(rest: &str) -> (String, usize) {
    let Some(c) = rest.chars().next() else {
        return ("the end of the file".into(), 0);
    };
    if c == '\n' || c == '\r' {
        return ("the end of the line".into(), 0);
    }
    if c.is_ascii_alphanumeric() || c == '_' {
        let len =
            rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.')).unwrap_or(rest.len());
        return (format!("`{}`", &rest[..len]), len);
    }
    if c.is_control() || !c.is_ascii() && !c.is_alphanumeric() {
        return (format!("the character U+{:04X}", c as u32), c.len_utf8());
    }
    (format!("`{c}`"), c.len_utf8())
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

    fn item(&mut self, pair: Pair<'_, Rule>) -> Option<Item> {
        let span = self.span(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        let kind = match rule {
            Rule::use_item => {
                let path = inner.next()?.into_inner().map(|p| self.ident(p)).collect();
                ItemKind::Use { path }
            }
            Rule::param_item => {
                let name = self.ident(inner.next()?);
                let value = self.value(inner.next()?);
                ItemKind::Param { name, value }
            }
            Rule::model_item => {
                let name = self.ident(inner.next()?);
                let mut params = Vec::new();
                let mut body = Vec::new();
                for p in inner {
                    match p.as_rule() {
                        Rule::param_list => params = self.params(p),
                        Rule::model_body => body = self.elements(p),
                        _ => {}
                    }
                }
                ItemKind::Model(Model { name, params, body })
            }
            Rule::material_item => {
                let name = self.ident(inner.next()?);
                let mut params = Vec::new();
                let mut body = Block::default();
                for p in inner {
                    match p.as_rule() {
                        Rule::param_list => params = self.params(p),
                        Rule::block => body = self.block(p),
                        _ => {}
                    }
                }
                ItemKind::Material(Material { name, params, body })
            }
            Rule::vehicle_item => {
                let name = self.ident(inner.next()?);
                let body = self.block(inner.next()?);
                ItemKind::Vehicle { name, body }
            }
            Rule::mount_item => {
                let name = self.ident(inner.next()?);
                let vehicle = self.ident(inner.next()?);
                let body = self.block(inner.next()?);
                ItemKind::Mount { name, vehicle, body }
            }
            Rule::cargo_item => {
                let name = self.ident(inner.next()?);
                let model_pair = inner.next()?;
                let (model, args) = match model_pair.as_rule() {
                    Rule::call => self.call_parts(model_pair),
                    _ => (self.ident(model_pair.into_inner().next()?), Vec::new()),
                };
                let mount = self.ident(inner.next()?);
                let body = match inner.next() {
                    Some(b) => self.block(b),
                    None => Block { span: Span { start: span.end, ..span }, ..Block::default() },
                };
                ItemKind::Cargo { name, model, args, mount, body }
            }
            Rule::output_item => {
                let name = self.ident(inner.next()?);
                let value = self.expr(inner.next()?);
                ItemKind::Output { name, value }
            }
            Rule::simulate_item => ItemKind::Simulate { body: self.block(inner.next()?) },
            Rule::fatigue_item => {
                let name = self.ident(inner.next()?);
                let body = self.block(inner.next()?);
                ItemKind::Fatigue { name, body }
            }
            _ => return None,
        };
        Some(Item { docs: self.docs(span), kind, span })
    }

    fn params(&mut self, pair: Pair<'_, Rule>) -> Vec<ParamDecl> {
        pair.into_inner()
            .filter_map(|decl| {
                let mut inner = decl.into_inner();
                let name = self.ident(inner.next()?);
                let default = inner.next().map(|v| self.value(v));
                Some(ParamDecl { name, default })
            })
            .collect()
    }

    fn elements(&mut self, pair: Pair<'_, Rule>) -> Vec<Element> {
        pair.into_inner().filter_map(|el| self.element(el)).collect()
    }

    fn element(&mut self, pair: Pair<'_, Rule>) -> Option<Element> {
        let span = self.span(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        let empty_block = Block { span, ..Block::default() };
        let kind = match rule {
            Rule::particle_el => {
                let name = self.ident(inner.next()?);
                let mut len = None;
                let mut body = empty_block;
                for p in inner {
                    match p.as_rule() {
                        Rule::array_len => len = Some(self.expr(p.into_inner().next()?)),
                        Rule::block => body = self.block(p),
                        _ => {}
                    }
                }
                ElementKind::Particle { name, len, body }
            }
            Rule::spring_el | Rule::damper_el => {
                let a = self.endpoint(inner.next()?)?;
                let b = self.endpoint(inner.next()?)?;
                let body = inner.next().map_or(empty_block, |p| self.block(p));
                if rule == Rule::spring_el {
                    ElementKind::Spring { a, b, body }
                } else {
                    ElementKind::Damper { a, b, body }
                }
            }
            Rule::contact_el => {
                let name = self.ident(inner.next()?);
                let particle = self.endpoint(inner.next()?)?;
                let body = inner.find(|p| p.as_rule() == Rule::block).map_or(empty_block, |p| self.block(p));
                ElementKind::Contact { name, particle, body }
            }
            Rule::output_el => {
                let name = self.ident(inner.next()?);
                let value = self.expr(inner.next()?);
                ElementKind::Output { name, value }
            }
            Rule::let_el => {
                let name = self.ident(inner.next()?);
                let value = self.value(inner.next()?);
                ElementKind::Let { name, value }
            }
            Rule::for_el => {
                let var = self.ident(inner.next()?);
                let lo = self.expr(inner.next()?);
                let hi = self.expr(inner.next()?);
                let body = self.elements(inner.next()?);
                ElementKind::For { var, lo, hi, body }
            }
            _ => return None,
        };
        Some(Element { docs: self.docs(span), kind, span })
    }

    fn endpoint(&mut self, pair: Pair<'_, Rule>) -> Option<Endpoint> {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let name = self.ident(inner.next()?);
        let index = inner.next().map(|p| self.expr(p));
        Some(Endpoint { name, index, span })
    }

    fn block(&mut self, pair: Pair<'_, Rule>) -> Block {
        let span = self.span(&pair);
        let mut block = Block { span, ..Block::default() };
        for entry in pair.into_inner() {
            match entry.as_rule() {
                Rule::property => {
                    if let Some(p) = self.property(entry) {
                        block.properties.push(p);
                    }
                }
                Rule::case_entry => {
                    let mut inner = entry.into_inner();
                    if let (Some(name), Some(body)) = (inner.next(), inner.next()) {
                        let name = self.ident(name);
                        let body = self.block(body);
                        block.cases.push(Case { name, body });
                    }
                }
                _ => {}
            }
        }
        block
    }

    fn property(&mut self, pair: Pair<'_, Rule>) -> Option<Property> {
        let mut inner = pair.into_inner();
        let name = self.ident(inner.next()?);
        let value = self.value(inner.next()?);
        Some(Property { name, value })
    }

    /// `expr` or `expr .. expr`.
    fn value(&mut self, pair: Pair<'_, Rule>) -> Expr {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let lo = match inner.next() {
            Some(p) => self.expr(p),
            None => return self.error_expr(span),
        };
        match inner.next() {
            Some(hi) => {
                let hi = self.expr(hi);
                Expr { kind: ExprKind::Range { lo: Box::new(lo), hi: Box::new(hi) }, span }
            }
            None => lo,
        }
    }

    /// A placeholder for a node that could not be built (only after a reported error).
    fn error_expr(&self, span: Span) -> Expr {
        Expr { kind: ExprKind::Number(f64::NAN), span }
    }

    fn call_parts(&mut self, pair: Pair<'_, Rule>) -> (Ident, Vec<Arg>) {
        let mut inner = pair.into_inner();
        let callee = match inner.next() {
            Some(p) => self.ident(p),
            None => Ident { name: String::new(), span: Span::default() },
        };
        let args = inner
            .map(|arg| {
                let mut parts: Vec<Pair<'_, Rule>> = arg.into_inner().collect();
                let value = match parts.pop() {
                    Some(v) => self.value(v),
                    None => self.error_expr(callee.span),
                };
                let name = parts.pop().map(|n| self.ident(n));
                Arg { name, value }
            })
            .collect();
        (callee, args)
    }

    /// Builds an expression from the flat `operand (op operand)*` list, by shunting-yard.
    fn expr(&mut self, pair: Pair<'_, Rule>) -> Expr {
        let span = self.span(&pair);
        // Each operand carries its tree depth, so depth is bounded without recursion.
        let mut operands: Vec<Operand> = Vec::new();
        let mut operators: Vec<BinOp> = Vec::new();
        for part in pair.into_inner() {
            if part.as_rule() == Rule::operand {
                let operand = self.operand(part);
                operands.push(operand);
                continue;
            }
            let op = match part.as_rule() {
                Rule::add => BinOp::Add,
                Rule::sub => BinOp::Sub,
                Rule::mul => BinOp::Mul,
                Rule::div => BinOp::Div,
                Rule::pow => BinOp::Pow,
                Rule::lt => BinOp::Lt,
                Rule::le => BinOp::Le,
                Rule::gt => BinOp::Gt,
                Rule::ge => BinOp::Ge,
                Rule::eq => BinOp::Eq,
                Rule::ne => BinOp::Ne,
                _ => continue,
            };
            while let Some(&top) = operators.last() {
                let pops = top.precedence() > op.precedence()
                    || (top.precedence() == op.precedence() && !op.right_associative());
                if !pops {
                    break;
                }
                operators.pop();
                reduce(&mut operands, top);
            }
            operators.push(op);
        }
        while let Some(op) = operators.pop() {
            reduce(&mut operands, op);
        }
        match operands.pop() {
            Some(o) if operands.is_empty() => {
                let (e, depth) = o.finish();
                if depth > MAX_DEPTH {
                    self.diags.report(Problem::NestingTooDeep { limit: MAX_DEPTH }, span);
                    return self.error_expr(span);
                }
                e
            }
            _ => self.error_expr(span),
        }
    }

    /// `prefix* primary postfix*`. The negations are kept apart until the operand is used, so
    /// that `-a ^ b` can mean `-(a ^ b)`, as in mathematics.
    fn operand(&mut self, pair: Pair<'_, Rule>) -> Operand {
        let span = self.span(&pair);
        let mut negations = Vec::new();
        let mut current: Option<(Expr, usize)> = None;
        for part in pair.into_inner() {
            match part.as_rule() {
                Rule::neg => negations.push(self.span(&part)),
                Rule::field => {
                    let Some((base, depth)) = current.take() else { continue };
                    let Some(word) = part.into_inner().next() else { continue };
                    let field = self.ident(word);
                    let s = base.span.to(field.span);
                    current = Some((
                        Expr { kind: ExprKind::Field { base: Box::new(base), field }, span: s },
                        depth + 1,
                    ));
                }
                Rule::index => {
                    let Some((base, depth)) = current.take() else { continue };
                    let s = base.span.to(self.span(&part));
                    let Some(index) = part.into_inner().next() else { continue };
                    let index = self.expr(index);
                    let d = depth.max(expr_depth(&index)) + 1;
                    current = Some((
                        Expr {
                            kind: ExprKind::Index { base: Box::new(base), index: Box::new(index) },
                            span: s,
                        },
                        d,
                    ));
                }
                _ => current = Some(self.primary(part)),
            }
            // Stop a long chain of `.field` or `[index]` as soon as it is too deep: building
            // (and later dropping) a deeper tree would recurse past the stack.
            if current.as_ref().is_some_and(|(_, depth)| *depth > MAX_DEPTH) {
                return self.too_deep(span);
            }
        }
        let (expr, depth) = current.unwrap_or_else(|| (self.error_expr(span), 1));
        if depth + negations.len() > MAX_DEPTH {
            return self.too_deep(span);
        }
        Operand { expr, depth, negations }
    }

    /// Reports an operand nested too deeply, once, and stands a placeholder leaf in for it.
    fn too_deep(&mut self, span: Span) -> Operand {
        self.diags.report(Problem::NestingTooDeep { limit: MAX_DEPTH }, span);
        Operand { expr: self.error_expr(span), depth: 1, negations: Vec::new() }
    }

    fn primary(&mut self, pair: Pair<'_, Rule>) -> (Expr, usize) {
        let span = self.span(&pair);
        let leaf = |kind| (Expr { kind, span }, 1);
        match pair.as_rule() {
            Rule::quantity => {
                let mut inner = pair.into_inner();
                let Some(number) = inner.next() else { return (self.error_expr(span), 1) };
                let number = self.number(number);
                match inner.next() {
                    Some(unit) => {
                        let unit = self.unit(unit);
                        // Ends where the unit's last token does (not after a comment).
                        let span = Span { end: unit.span.end, ..span };
                        (Expr { kind: ExprKind::Quantity { value: Box::new(number), unit }, span }, 2)
                    }
                    None => (number, 1),
                }
            }
            Rule::tuple => {
                let mut elems = Vec::new();
                let mut unit = None;
                for p in pair.into_inner() {
                    match p.as_rule() {
                        Rule::unit_expr => unit = Some(self.unit(p)),
                        _ => elems.push(self.expr(p)),
                    }
                }
                let depth = elems.iter().map(expr_depth).max().unwrap_or(0) + 1;
                let value = if elems.len() == 1 {
                    // A parenthesised expression: keep its span the parentheses'.
                    let mut e = elems.pop().unwrap_or_else(|| self.error_expr(span));
                    if unit.is_none() {
                        e.span = span;
                    }
                    e
                } else {
                    Expr { kind: ExprKind::Vector(elems), span }
                };
                match unit {
                    Some(unit) => {
                        let span = Span { end: unit.span.end, ..span };
                        (Expr { kind: ExprKind::Quantity { value: Box::new(value), unit }, span }, depth + 1)
                    }
                    None => (value, depth),
                }
            }
            Rule::string => {
                let raw = pair.into_inner().next().map_or("", |p| p.as_str());
                leaf(ExprKind::Str(self.unescape(raw, span)))
            }
            Rule::record => {
                let props: Vec<Property> = pair.into_inner().filter_map(|p| self.property(p)).collect();
                let depth = props.iter().map(|p| expr_depth(&p.value)).max().unwrap_or(0) + 1;
                (Expr { kind: ExprKind::Record(props), span }, depth)
            }
            Rule::if_expr => self.if_chain(pair),
            Rule::call => {
                let (callee, args) = self.call_parts(pair);
                let depth = args.iter().map(|a| expr_depth(&a.value)).max().unwrap_or(0) + 1;
                (Expr { kind: ExprKind::Call { callee, args }, span }, depth)
            }
            Rule::name => leaf(ExprKind::Name(pair.as_str().to_string())),
            _ => (self.error_expr(span), 1),
        }
    }

    /// `if c0 { t0 } else if c1 { t1 } ... else { e }`, folded from the right into nested
    /// [`ExprKind::If`] nodes without recursion. A chain deeper than [`MAX_DEPTH`] is reported
    /// once and replaced by a placeholder leaf.
    fn if_chain(&mut self, pair: Pair<'_, Rule>) -> (Expr, usize) {
        let span = self.span(&pair);
        let mut branch_starts = Vec::new();
        let mut exprs = Vec::new();
        for p in pair.into_inner() {
            match p.as_rule() {
                Rule::if_kw => branch_starts.push(self.span(&p)),
                Rule::else_kw => {}
                _ => exprs.push(p),
            }
        }
        // The pairs are cond, then, cond, then, ..., otherwise.
        if exprs.len() < 3 || exprs.len() % 2 == 0 || branch_starts.len() != exprs.len() / 2 {
            return (self.error_expr(span), 1);
        }
        // Reported here, once; the placeholder is a leaf, so no enclosing node reports again.
        if branch_starts.len() >= MAX_DEPTH {
            self.diags.report(Problem::NestingTooDeep { limit: MAX_DEPTH }, span);
            return (self.error_expr(span), 1);
        }
        let mut built: Vec<Expr> = exprs.into_iter().map(|p| self.expr(p)).collect();
        let Some(mut result) = built.pop() else { return (self.error_expr(span), 1) };
        let mut depth = expr_depth(&result);
        while let (Some(then), Some(cond), Some(start)) = (built.pop(), built.pop(), branch_starts.pop()) {
            depth = depth.max(expr_depth(&cond)).max(expr_depth(&then)) + 1;
            let kind =
                ExprKind::If { cond: Box::new(cond), then: Box::new(then), otherwise: Box::new(result) };
            result = Expr { kind, span: start.to(span) };
        }
        if depth > MAX_DEPTH {
            self.diags.report(Problem::NestingTooDeep { limit: MAX_DEPTH }, span);
            return (self.error_expr(span), 1);
        }
        (result, depth)
    }

    fn number(&mut self, pair: Pair<'_, Rule>) -> Expr {
        let span = self.span(&pair);
        let text = pair.as_str();
        let value = text.parse::<f64>().unwrap_or(f64::NAN);
        // 1e-400 underflows to zero: as wrong as an overflow for a physical constant.
        let underflow =
            value == 0.0 && text.bytes().any(|b| (b'1'..=b'9').contains(&b)) && !mantissa_is_zero(text);
        if !value.is_finite() || underflow {
            self.diags.report(Problem::NumberOutOfRange { text: text.to_string() }, span);
            // The placeholder keeps the checker from reporting the infinity or the zero again.
            return self.error_expr(span);
        }
        Expr { kind: ExprKind::Number(value), span }
    }

    fn unit(&mut self, pair: Pair<'_, Rule>) -> Unit {
        let mut span = self.span(&pair);
        // The text and the span are built from the unit's own tokens: the pair's text can
        // end with what pest skipped while looking for one more factor (a `// comment`).
        let mut text = String::new();
        let mut end = span.start;
        let mut factors = Vec::new();
        let mut sign = 1;
        for part in pair.into_inner() {
            match part.as_rule() {
                Rule::unit_op => {
                    sign = if part.as_str() == "/" { -1 } else { 1 };
                    text.push_str(part.as_str());
                }
                Rule::unit_factor => {
                    let mut inner = part.into_inner();
                    let name_pair = inner.next();
                    let name = name_pair.as_ref().map_or(String::new(), |p| p.as_str().to_string());
                    text.push_str(&name);
                    if let Some(p) = &name_pair {
                        end = end.max(self.span(p).end);
                    }
                    let power_pair = inner.next();
                    if let Some(p) = &power_pair {
                        text.push('^');
                        text.push_str(p.as_str());
                        end = end.max(self.span(p).end);
                    }
                    let power = match power_pair {
                        Some(p) => match p.as_str().parse::<i32>() {
                            Ok(v) if v.abs() <= 12 => v,
                            _ => {
                                let s = self.span(&p);
                                self.diags.report(
                                    Problem::BadPower { reason: "unit powers lie between -12 and 12" },
                                    s,
                                );
                                1
                            }
                        },
                        None => 1,
                    };
                    factors.push(UnitFactor { name, power: sign * power });
                }
                _ => {}
            }
        }
        span.end = end.max(span.start);
        Unit { factors, text, span }
    }

    fn unescape(&mut self, raw: &str, span: Span) -> String {
        let mut out = String::with_capacity(raw.len());
        let mut chars = raw.chars();
        while let Some(c) = chars.next() {
            if c != '\\' {
                out.push(c);
                continue;
            }
            match chars.next() {
                Some('"') => out.push('"'),
                Some('\\') => out.push('\\'),
                Some('n') => out.push('\n'),
                Some('t') => out.push('\t'),
                other => {
                    let escape = format!("\\{}", other.map(String::from).unwrap_or_default());
                    self.diags.report(Problem::InvalidEscape { escape }, span);
                }
            }
        }
        out
    }
}

/// Whether the digits before any exponent are all zero (`0.0e5` is a real zero).
fn mantissa_is_zero(text: &str) -> bool {
    let mantissa = text.split(['e', 'E']).next().unwrap_or(text);
    mantissa.bytes().all(|b| b == b'0' || b == b'.')
}

/// An operand on the shunting-yard stack: an expression, its depth, and the negations
/// written before it that have not been applied yet.
struct Operand {
    expr: Expr,
    depth: usize,
    negations: Vec<Span>,
}

impl Operand {
    /// Applies the pending negations.
    fn finish(self) -> (Expr, usize) {
        let Operand { mut expr, mut depth, negations } = self;
        for neg in negations.into_iter().rev() {
            let span = neg.to(expr.span);
            expr = Expr { kind: ExprKind::Neg(Box::new(expr)), span };
            depth += 1;
        }
        (expr, depth)
    }
}

/// Pops two operands and pushes `left op right`. A result deeper than [`MAX_DEPTH`] is replaced
/// by a placeholder of depth `MAX_DEPTH + 1`, so the tree never grows past the limit and the
/// caller reports the error once.
fn reduce(operands: &mut Vec<Operand>, op: BinOp) {
    let (Some(right), Some(left)) = (operands.pop(), operands.pop()) else {
        return;
    };
    // `-a ^ b` is `-(a ^ b)`: the left operand's negations move outside the power.
    let outer_negations = if op == BinOp::Pow { left.negations.clone() } else { Vec::new() };
    let (left_expr, left_depth) = if op == BinOp::Pow {
        (left.expr, left.depth)
    } else {
        Operand { negations: left.negations, ..left }.finish()
    };
    let (right_expr, right_depth) = right.finish();
    let depth = left_depth.max(right_depth) + 1 + outer_negations.len();
    let span = outer_negations.first().map_or(left_expr.span, |n| *n).to(right_expr.span);
    let inner_span = left_expr.span.to(right_expr.span);
    if depth > MAX_DEPTH {
        let placeholder = Expr { kind: ExprKind::Number(f64::NAN), span };
        operands.push(Operand { expr: placeholder, depth: MAX_DEPTH + 1, negations: Vec::new() });
        return;
    }
    let expr = Expr {
        kind: ExprKind::Binary { op, left: Box::new(left_expr), right: Box::new(right_expr) },
        span: inner_span,
    };
    operands.push(Operand { expr, depth: depth - outer_negations.len(), negations: outer_negations });
}

/// The depth of an already-built expression (bounded, since every builder checks it).
fn expr_depth(e: &Expr) -> usize {
    match &e.kind {
        ExprKind::Number(_) | ExprKind::Str(_) | ExprKind::Name(_) => 1,
        ExprKind::Quantity { value, .. } => expr_depth(value) + 1,
        ExprKind::Vector(v) => v.iter().map(expr_depth).max().unwrap_or(0) + 1,
        ExprKind::Field { base, .. } => expr_depth(base) + 1,
        ExprKind::Index { base, index } => expr_depth(base).max(expr_depth(index)) + 1,
        ExprKind::Call { args, .. } => args.iter().map(|a| expr_depth(&a.value)).max().unwrap_or(0) + 1,
        ExprKind::Neg(x) => expr_depth(x) + 1,
        ExprKind::Binary { left, right, .. } => expr_depth(left).max(expr_depth(right)) + 1,
        ExprKind::If { cond, then, otherwise } => {
            expr_depth(cond).max(expr_depth(then)).max(expr_depth(otherwise)) + 1
        }
        ExprKind::Range { lo, hi } => expr_depth(lo).max(expr_depth(hi)) + 1,
        ExprKind::Record(props) => props.iter().map(|p| expr_depth(&p.value)).max().unwrap_or(0) + 1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> (File, Diagnostics) {
        let mut diags = Diagnostics::new();
        let file = parse_file(FileId(0), text, &mut diags);
        (file, diags)
    }

    fn expr_of(text: &str) -> Expr {
        let (file, diags) = parse(&format!("param x = {text}\n"));
        assert!(!diags.has_errors(), "{text}: {:?}", diags.as_slice());
        match file.items.into_iter().next().map(|i| i.kind) {
            Some(ItemKind::Param { value, .. }) => value,
            other => panic!("not a param: {other:?}"),
        }
    }

    fn show(e: &Expr) -> String {
        match &e.kind {
            ExprKind::Number(v) => format!("{v}"),
            ExprKind::Name(n) => n.clone(),
            ExprKind::Neg(x) => format!("(-{})", show(x)),
            ExprKind::Binary { op, left, right } => {
                format!("({} {} {})", show(left), op.symbol(), show(right))
            }
            ExprKind::Quantity { value, unit } => format!("[{} {}]", show(value), unit.text),
            ExprKind::Field { base, field } => format!("{}.{}", show(base), field.name),
            ExprKind::Call { callee, args } => {
                format!(
                    "{}({})",
                    callee.name,
                    args.iter().map(|a| show(&a.value)).collect::<Vec<_>>().join(", ")
                )
            }
            ExprKind::Range { lo, hi } => format!("{}..{}", show(lo), show(hi)),
            other => format!("{other:?}"),
        }
    }

    #[test]
    fn precedence_and_associativity() {
        assert_eq!(show(&expr_of("1 + 2 * 3")), "(1 + (2 * 3))");
        assert_eq!(show(&expr_of("1 - 2 - 3")), "((1 - 2) - 3)");
        assert_eq!(show(&expr_of("2 ^ 3 ^ 2")), "(2 ^ (3 ^ 2))");
        assert_eq!(show(&expr_of("-2 ^ 2")), "(-(2 ^ 2))");
        assert_eq!(show(&expr_of("a / b <= 0.003")), "((a / b) <= 0.003)");
    }

    #[test]
    fn units_bind_to_numbers() {
        assert_eq!(show(&expr_of("0.1 MPa/N * load")), "([0.1 MPa/N] * load)");
        assert_eq!(show(&expr_of("12.6 kg / 9")), "([12.6 kg] / 9)");
        assert_eq!(show(&expr_of("9 * 59 N/mm")), "(9 * [59 N/mm])");
        assert_eq!(show(&expr_of("2000 N*s/m")), "[2000 N*s/m]");
        assert_eq!(show(&expr_of("9.81 m/s^2")), "[9.81 m/s^2]");
        assert_eq!(show(&expr_of("91 kg * box.specific_force")), "([91 kg] * box.specific_force)");
        assert_eq!(show(&expr_of("1.3 .. 1.5")), "1.3..1.5");
    }

    #[test]
    fn every_item_is_parsed_after_an_error() {
        let (file, diags) = parse("param a = \nparam b = 2\nmodel m( { }\nparam c = 3\n");
        assert_eq!(diags.error_count(), 2, "{:?}", diags.as_slice());
        assert_eq!(file.items.len(), 2);
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_crash() {
        let text = format!("param x = {}1{}\n", "(".repeat(10_000), ")".repeat(10_000));
        let (_, diags) = parse(&text);
        assert!(diags.as_slice().iter().any(|d| matches!(d.problem, Problem::NestingTooDeep { .. })));
        let long = format!("param x = 1{}\n", " ^ 2".repeat(100_000));
        let (_, diags) = parse(&long);
        assert!(diags.as_slice().iter().any(|d| matches!(d.problem, Problem::NestingTooDeep { .. })));
        let negs = format!("param x = {}1\n", "- ".repeat(100_000));
        let (_, diags) = parse(&negs);
        assert!(diags.as_slice().iter().any(|d| matches!(d.problem, Problem::NestingTooDeep { .. })));
    }

    #[test]
    fn unknown_units_are_named() {
        let (_, diags) = parse("param x = 5 mmm\n");
        assert_eq!(
            diags.as_slice()[0].problem,
            Problem::UnknownUnit { name: "mmm".into(), suggestion: Some("mm".into()) }
        );
    }

    #[test]
    fn out_of_range_numbers_are_errors() {
        let (_, diags) = parse("param x = 1e400\nparam y = 1e-400\nparam z = 0.0e5\n");
        assert_eq!(diags.error_count(), 2);
    }
}
