//! Reading one numeric column of a CSV file (for `stow rainflow`), with errors that name the
//! file, the line and the column. The column is found as every reader finds one
//! (`data::csv`): by its whole header or by its name before ` [unit]`.

use std::path::Path;

use crate::data::csv::{Header, find_column, line_of_record};

/// Why a column could not be read, and the exit status that goes with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ColumnError {
    /// The file cannot be read, or has no such column: the command line is wrong (exit 2).
    Usage(String),
    /// The file's data are bad (a cell, a row): exit 1, as for any data file with errors.
    Data(String),
}

impl ColumnError {
    /// The message.
    pub fn message(&self) -> &str {
        match self {
            ColumnError::Usage(m) | ColumnError::Data(m) => m,
        }
    }

    /// The exit status.
    pub fn status(&self) -> u8 {
        match self {
            ColumnError::Usage(_) => super::EXIT_USAGE,
            ColumnError::Data(_) => super::EXIT_MODEL_ERROR,
        }
    }
}

/// The values of the column `name` of the CSV file at `path` (header row required).
pub fn read_column(path: &Path, name: &str) -> Result<Vec<f64>, ColumnError> {
    let bytes = super::fs::read_text_data(path)
        .map_err(|e| ColumnError::Usage(format!("cannot read `{}`: {e}", path.display())))?;
    parse_column(&bytes, &path.display().to_string(), name)
}

/// Parses the column `name` of CSV text; `file` names it in messages.
pub fn parse_column(bytes: &[u8], file: &str, name: &str) -> Result<Vec<f64>, ColumnError> {
    parse_values(bytes, file, name).map_err(|(message, usage)| {
        if usage { ColumnError::Usage(message) } else { ColumnError::Data(message) }
    })
}

/// [`parse_column`], the error flagged `true` when it is the column asked for that is wrong.
fn parse_values(bytes: &[u8], file: &str, name: &str) -> Result<Vec<f64>, (String, bool)> {
    let data = |m: String| (m, false);
    let mut reader = csv::ReaderBuilder::new().has_headers(true).flexible(true).from_reader(bytes);
    let headers = reader.headers().map_err(|e| data(format!("{file}: line 1: {e}")))?.clone();
    let parsed: Vec<Header> = headers.iter().map(Header::parse).collect();
    let index = find_column(&parsed, name, bytes).map_err(|e| (format!("{file}: line 1: {e}"), true))?;
    let name = parsed[index].text.as_str();
    // Lines as an editor counts them (blank lines too), from the byte offset of a row: found
    // only for a message (a scan per row would make a long column take quadratic time).
    let line_of =
        |position: Option<&csv::Position>| position.map_or(0, |p| line_of_record(bytes, p.byte() as usize));
    let mut values = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| data(format!("{file}: line {}: {e}", line_of(e.position()))))?;
        let line = || line_of(record.position());
        if record.len() != headers.len() {
            return Err(data(format!(
                "{file}: line {}: {} cells, but the header row has {}",
                line(),
                record.len(),
                headers.len()
            )));
        }
        let cell = record.get(index).unwrap_or("").trim();
        let value: f64 = cell.parse().map_err(|_| {
            data(format!(
                "{file}: line {}, column {} (`{name}`): `{cell}` is not a number",
                line(),
                index + 1
            ))
        })?;
        if !value.is_finite() {
            return Err(data(format!(
                "{file}: line {}, column {} (`{name}`): `{cell}` is not a finite number",
                line(),
                index + 1
            )));
        }
        values.push(value);
    }
    if values.is_empty() {
        return Err(data(format!("{file}: the column `{name}` has no values")));
    }
    Ok(values)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_the_line_and_the_column() {
        let text = b"t,s\n0,1\n1,x\n";
        assert_eq!(
            parse_column(text, "a.csv", "s").unwrap_err(),
            ColumnError::Data("a.csv: line 3, column 2 (`s`): `x` is not a number".into())
        );
        let missing = parse_column(text, "a.csv", "q").unwrap_err();
        assert!(matches!(&missing, ColumnError::Usage(m) if m.contains("no column `q`")), "{missing:?}");
        assert_eq!(parse_column(b"t,s\n0,1\n1,2\n", "a.csv", "s").unwrap(), vec![1.0, 2.0]);
        assert!(
            parse_column(b"t,s\n0,inf\n", "a.csv", "s")
                .unwrap_err()
                .message()
                .contains("not a finite number")
        );
        // A bare name finds `name [unit]`; blank lines count as an editor counts them.
        assert_eq!(parse_column(b"t [s],s [N]\n0,1\n\n1,2\n", "a.csv", "s").unwrap(), vec![1.0, 2.0]);
        let blank = parse_column(b"t,s\n0,1\n\n1,x\n", "a.csv", "s").unwrap_err();
        assert!(blank.message().contains("line 4"), "{blank:?}");
    }
}
