//! Reading one numeric column of a CSV file (for `stow rainflow`), with errors that name the
//! file, the line and the column. The column is found, the lines counted and the cells
//! parsed as every reader does (`data::csv`): by its whole header or by its name before
//! ` [unit]`.

use std::path::Path;

use crate::data::csv::{CsvError, Table};

/// Why a column could not be read; as a command's [`Error`](super::Error), a usage or a data
/// error.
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
    let data = |error: CsvError| (error.to_string(), false);
    let mut table = Table::open(bytes, file).map_err(data)?;
    let index = table.find(name).map_err(|error| (error.to_string(), true))?;
    let header = table.headers()[index].text.clone();
    let mut values = Vec::new();
    while let Some(row) = table.next_row().map_err(data)? {
        values.push(row.number(index).map_err(data)?);
    }
    if values.is_empty() {
        return Err((format!("{file}: the column `{header}` has no values"), false));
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
