//! The CSV conventions every reader of `stow` shares: motion tables, fit references, hot-spot
//! tables, sweep files and the columns `stow rainflow` counts.
//!
//! - **Headers** are `name` or `name [unit]`; a column is found by its whole header or, when
//!   that is unique, by its name alone (`contact` finds `contact [N]`), with a suggestion
//!   when neither matches.
//! - **Units** in headers are the language's unit names (`MPa/N`, `m/s^2`, `1/s`), so a
//!   header unit means what it means in a model file; headers may also group with
//!   parentheses and, for modal data, take half powers (`MPa/(kg^0.5*m)`: `unit.rs`).
//! - **Lines** are numbered as a text editor numbers them, the header being line 1 and
//!   blank lines counted (`lines.rs`; the csv crate's own count skips blank lines).
//! - **Cells** that hold numbers are finite numbers in Rust's float syntax, surrounding
//!   whitespace allowed (`reader.rs`).
//! - **Errors** are one type, [`CsvError`]: the file, the line, the column by index and
//!   header, and what is wrong (`error.rs`).
//! - **Separators**: `stow` reads commas and a decimal point. A file whose header has no
//!   comma but a semicolon, a tab or a bar gets a hint saying so, instead of "no column".
//!
//! Every reader goes through this module: the motion tables (`motion::columns`), a fit's
//! reference (`study::reference`), hot spots (`sema::hotspots`), modal data
//! (`data::modal`), sweep shards
//! (`study::table`) and the column `stow rainflow` counts (`cli::data`). Bytes in, values
//! out: this module opens no files and knows no channel.

use std::fmt;

mod error;
mod lines;
mod reader;
mod unit;

pub use error::{ColumnAt, CsvError, CsvProblem, Located};
pub use lines::{LineCounter, count_newlines, line_of_offset, line_of_record};
pub use reader::{Row, Table, header_fields, is_all_numbers, parse_number};
pub use unit::{factor_to, half_unit_factor, unit_factor};

/// A column header, split into its name and unit.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Header {
    /// The header as written (trimmed).
    pub text: String,
    /// The name before ` [unit]`.
    pub name: String,
    /// The unit inside `[...]`, if any.
    pub unit: Option<String>,
}

impl Header {
    /// Splits `name [unit]`.
    pub fn parse(text: &str) -> Header {
        let (name, unit) = split_header(text);
        Header { text: text.trim().to_string(), name: name.to_string(), unit: unit.map(str::to_string) }
    }
}

/// The name of a header without its ` [unit]`, and the unit.
pub fn split_header(header: &str) -> (&str, Option<&str>) {
    let h = header.trim();
    match h.strip_suffix(']').and_then(|rest| rest.rsplit_once('[')) {
        Some((name, unit)) => (name.trim_end(), Some(unit.trim())),
        None => (h, None),
    }
}

/// Why a column cannot be found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ColumnError {
    /// No header is the name, or has it before its unit.
    Missing {
        /// The name asked for.
        name: String,
        /// The headers there are.
        headers: Vec<String>,
        /// A close header, if one is.
        suggestion: Option<String>,
        /// Why the file may not be what it seems (another separator).
        hint: Option<String>,
    },
    /// Two headers match.
    Twice {
        /// The name asked for.
        name: String,
        /// The 1-based columns of the first two matches.
        columns: (usize, usize),
    },
}

/// At most this many of a file's headers are listed in a message.
const MAX_HEADERS_SHOWN: usize = 50;

/// At most this many characters of a header are shown in a message.
const MAX_HEADER_CHARS_SHOWN: usize = 60;

/// A header as a message shows it: control characters escaped (a file's bytes must not
/// drive the terminal) and cut after [`MAX_HEADER_CHARS_SHOWN`] characters.
fn shown(header: &str) -> String {
    let mut out = String::new();
    for (i, c) in header.chars().enumerate() {
        if i == MAX_HEADER_CHARS_SHOWN {
            out.push('…');
            break;
        }
        if c.is_control() {
            out.extend(c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    out
}

impl fmt::Display for ColumnError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ColumnError::Missing { name, headers, suggestion, hint } => {
                let listed: Vec<String> = headers.iter().take(MAX_HEADERS_SHOWN).map(|h| shown(h)).collect();
                let more = match headers.len().saturating_sub(MAX_HEADERS_SHOWN) {
                    0 => String::new(),
                    n => format!(" and {n} more"),
                };
                write!(
                    f,
                    "there is no column `{}`; the columns are {}{more}",
                    shown(name),
                    listed.join(", ")
                )?;
                if let Some(s) = suggestion {
                    write!(f, " (did you mean `{s}`?)")?;
                }
                if let Some(h) = hint {
                    write!(f, "; {h}")?;
                }
                Ok(())
            }
            ColumnError::Twice { name, columns: (a, b) } => {
                write!(f, "the column `{name}` appears twice, as columns {a} and {b}")
            }
        }
    }
}

/// The index of the column `wanted`: the header that is `wanted` exactly, else the one whose
/// name (before ` [unit]`) is `wanted`. `bytes` is the file, for the separator hint.
pub fn find_column(headers: &[Header], wanted: &str, bytes: &[u8]) -> Result<usize, ColumnError> {
    let wanted = wanted.trim();
    let exact: Vec<usize> = (0..headers.len()).filter(|&i| headers[i].text == wanted).collect();
    let matches = if exact.is_empty() {
        (0..headers.len()).filter(|&i| headers[i].name == wanted).collect()
    } else {
        exact
    };
    match matches.as_slice() {
        [one] => Ok(*one),
        [a, b, ..] => Err(ColumnError::Twice { name: wanted.to_string(), columns: (a + 1, b + 1) }),
        [] => {
            let candidates = headers.iter().flat_map(|h| [h.text.as_str(), h.name.as_str()]);
            Err(ColumnError::Missing {
                name: wanted.to_string(),
                headers: headers.iter().map(|h| h.text.clone()).collect(),
                suggestion: crate::diag::suggest(wanted, candidates),
                hint: separator_hint(bytes),
            })
        }
    }
}

/// The index of the header that is exactly `wanted` (trimmed), `None` if there is none: the
/// lookup of a motion table, whose layouts name their columns without units and give each
/// its factor. A header found twice is [`ColumnError::Twice`].
pub fn find_exact_column(headers: &[String], wanted: &str) -> Result<Option<usize>, ColumnError> {
    let mut matches = headers.iter().enumerate().filter(|(_, header)| *header == wanted).map(|(i, _)| i);
    match (matches.next(), matches.next()) {
        (Some(first), Some(second)) => {
            Err(ColumnError::Twice { name: wanted.to_string(), columns: (first + 1, second + 1) })
        }
        (first, _) => Ok(first),
    }
}

/// A hint when the first line looks separated by something else than commas (`;`, a tab or
/// `|`, as spreadsheets in many locales write), or numbers have a decimal comma.
pub fn separator_hint(bytes: &[u8]) -> Option<String> {
    let text = String::from_utf8_lossy(&bytes[..bytes.len().min(1 << 16)]);
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let first = lines.next()?;
    let second = lines.next().unwrap_or("");
    let named = |c: char| match c {
        ';' => "semicolons",
        '\t' => "tabs",
        _ => "bars (`|`)",
    };
    if !first.contains(',') {
        let separator = [';', '\t', '|'].into_iter().find(|&c| first.contains(c))?;
        let decimal_comma = second.split(separator).any(|cell| {
            let cell = cell.trim();
            cell.contains(',') && cell.replace(',', ".").parse::<f64>().is_ok()
        });
        let numbers = if decimal_comma { " and its numbers have a decimal comma" } else { "" };
        return Some(format!(
            "the file seems to separate its fields with {}{numbers}: stow reads commas between fields and a decimal point (`0.5`)",
            named(separator)
        ));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn headers(texts: &[&str]) -> Vec<Header> {
        texts.iter().map(|t| Header::parse(t)).collect()
    }

    #[test]
    fn a_column_is_found_by_header_or_by_name() {
        let h = headers(&["t [s]", "contact [N]", "gload [-]"]);
        assert_eq!(find_column(&h, "contact [N]", b""), Ok(1));
        assert_eq!(find_column(&h, "contact", b""), Ok(1));
        assert_eq!(find_column(&h, " gload ", b""), Ok(2));
        let e = find_column(&h, "contakt", b"").unwrap_err();
        assert_eq!(
            e.to_string(),
            "there is no column `contakt`; the columns are t [s], contact [N], gload [-] (did you mean `contact`?)"
        );
        let exact = ["t".to_string(), "fz".to_string(), "fz".to_string()];
        assert_eq!(find_exact_column(&exact, "t"), Ok(Some(0)));
        assert_eq!(find_exact_column(&exact, "f"), Ok(None));
        assert_eq!(
            find_exact_column(&exact, "fz"),
            Err(ColumnError::Twice { name: "fz".into(), columns: (2, 3) })
        );
        let twice = headers(&["f [N]", "f [kN]"]);
        assert_eq!(
            find_column(&twice, "f", b"").unwrap_err().to_string(),
            "the column `f` appears twice, as columns 1 and 2"
        );
    }

    #[test]
    fn other_separators_get_a_hint() {
        let semicolons = b"t;fz\n0;9,81\n";
        let hint = separator_hint(semicolons).unwrap();
        assert!(hint.contains("semicolons and its numbers have a decimal comma"), "{hint}");
        assert!(separator_hint(b"t\tfz\n0\t9.81\n").unwrap().contains("tabs"));
        assert_eq!(separator_hint(b"t,fz\n0,9.81\n"), None);
        let h = headers(&["t;fz"]);
        assert!(find_column(&h, "fz", semicolons).unwrap_err().to_string().contains("semicolons"));
    }
}

#[cfg(all(test, feature = "cli"))]
mod every_reader;
