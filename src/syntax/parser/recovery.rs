//! Recovering from syntax errors, and saying what they are in the author's terms.
//!
//! One bracket scanner serves twice: before pest runs, to bound the nesting it would recurse
//! into, and after an error, to find a bracket left open that let pest read on into the next
//! item. After an error the parser resumes at the next line that starts with a top-level
//! keyword. pest's expected rules and tokens are turned into "expected `,`, `)` or an
//! operator", and a word after a number into an unknown unit. Nothing here builds the tree.

use super::{Builder, ELEMENT_KEYWORDS, ITEM_KEYWORDS, MAX_DEPTH, Rule, UNIT_NAMES};
use crate::diag::{Diagnostics, Problem, Span, suggest};

/// The start of the first line at or after `from` that begins with a top-level keyword.
pub(super) fn next_item_start(text: &str, from: usize) -> usize {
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

/// What a scan of the brackets found.
pub(super) struct Brackets {
    /// Offsets of brackets nested deeper than [`MAX_DEPTH`]: the first of each excursion
    /// (an excursion ends when every bracket is closed again).
    pub(super) too_deep: Vec<usize>,
    /// The innermost bracket still open at the end of the text, and its offset.
    pub(super) unclosed: Option<(char, usize)>,
}

/// The one bracket scanner, without recursion: strings and comments are skipped, a stray
/// or mismatched closer is left to the grammar (which says what it expected). Run on the
/// whole file before pest, it bounds the nesting pest would recurse into; run on an item's
/// text up to a syntax error, it finds the bracket that error is really about.
pub(super) fn scan_brackets(text: &str) -> Brackets {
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
            }
            _ => {}
        }
        i += 1;
    }
    let unclosed = open.last().map(|&(c, at)| (c as char, at));
    Brackets { too_deep, unclosed }
}

/// Turns a pest error into a located diagnostic in the author's terms.
pub(super) fn report_syntax_error(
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
        && let Some((delimiter, open_at)) = scan_brackets(&b.text[b.base..at]).unclosed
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
            | Rule::space_word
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
            Rule::surface_kw => "`shelf`, `walls` or `lid`",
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
    const VALUE_STARTS: [&str; 7] = ["(", "\"", "{", "-", "if", "1d", "3d"];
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
