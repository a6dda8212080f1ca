//! The error of every CSV reader: what is wrong ([`CsvProblem`]) and where ([`CsvError`]:
//! the file, the line as an editor shows it, the column by 1-based index and header).
//!
//! All the shared wording is in the two `Display` impls below. A reader whose own error
//! type names the file differently (the motion readers' `DataError`, a sweep merge's
//! `MergeError`) converts from this one; a caller that prints the file itself shows
//! [`CsvError::located`], the message without the file.

use std::fmt;

use super::ColumnError;

/// A column of a CSV file, as messages name it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ColumnAt {
    /// 1-based index in the file.
    pub index: usize,
    /// The column's header (or the name the reader asked for).
    pub name: String,
}

/// What is wrong with a CSV file, before where.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CsvProblem {
    /// The csv crate could not read a record (text that is not UTF-8, an IO error).
    Syntax(String),
    /// The input is empty, or its first line holds only numbers.
    MissingHeader,
    /// The column asked for is not there, or is there twice (boxed: it lists the headers).
    Column(Box<ColumnError>),
    /// A header's unit is not a unit, or not of the dimension the column needs.
    HeaderUnit(String),
    /// A row has another number of cells than the header row.
    RaggedRow {
        /// Cells in the header row.
        expected: usize,
        /// Cells in this row.
        found: usize,
    },
    /// A cell that must hold a number is empty.
    EmptyCell,
    /// A cell is not a number.
    NotANumber {
        /// The cell's text, trimmed.
        text: String,
    },
    /// A cell is a number, but not a finite one (`inf`, `NaN`, `1e400`).
    NotFinite {
        /// The cell's text, trimmed.
        text: String,
    },
    /// Something only this reader requires (a first column named `location`, a name that
    /// appears twice), worded by the reader.
    Content(String),
}

impl fmt::Display for CsvProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CsvProblem::Syntax(reason) => f.write_str(reason),
            CsvProblem::MissingHeader => f.write_str(
                "a header row naming the columns is required (the input is empty or its first line holds only numbers)",
            ),
            CsvProblem::Column(error) => write!(f, "{error}"),
            CsvProblem::HeaderUnit(reason) => f.write_str(reason),
            CsvProblem::RaggedRow { expected, found } => {
                write!(f, "{found} cells, but the header row has {expected}")
            }
            CsvProblem::EmptyCell => f.write_str("the cell is empty"),
            CsvProblem::NotANumber { text } => write!(f, "`{text}` is not a number"),
            CsvProblem::NotFinite { text } => write!(f, "`{text}` is not a finite number"),
            CsvProblem::Content(message) => f.write_str(message),
        }
    }
}

/// A problem of a CSV file and where it is. `Display` is
/// `FILE: line L, column C (`NAME`): PROBLEM`, with the parts there are.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CsvError {
    /// The file, as the caller named it.
    pub file: String,
    /// The line as an editor shows it (see `lines.rs`), when the problem has one.
    pub line: Option<u64>,
    /// The column, when the problem is in one.
    pub column: Option<ColumnAt>,
    /// What is wrong.
    pub problem: CsvProblem,
}

impl CsvError {
    /// A problem of the whole file.
    pub fn in_file(file: &str, problem: CsvProblem) -> CsvError {
        CsvError { file: file.to_string(), line: None, column: None, problem }
    }

    /// A problem of a line.
    pub fn at_line(file: &str, line: u64, problem: CsvProblem) -> CsvError {
        CsvError { file: file.to_string(), line: Some(line), column: None, problem }
    }

    /// A problem of a cell.
    pub fn at_cell(file: &str, line: u64, column: ColumnAt, problem: CsvProblem) -> CsvError {
        CsvError { file: file.to_string(), line: Some(line), column: Some(column), problem }
    }

    /// The message without the file, for a caller that names the file itself.
    pub fn located(&self) -> Located<'_> {
        Located(self)
    }
}

/// [`CsvError::located`]: `line L, column C (`NAME`): PROBLEM`.
pub struct Located<'a>(&'a CsvError);

impl fmt::Display for Located<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let error = self.0;
        match (&error.line, &error.column) {
            (Some(line), Some(column)) => {
                write!(f, "line {line}, column {} (`{}`): ", column.index, column.name)?
            }
            (Some(line), None) => write!(f, "line {line}: ")?,
            (None, Some(column)) => write!(f, "column {} (`{}`): ", column.index, column.name)?,
            (None, None) => {}
        }
        write!(f, "{}", error.problem)
    }
}

impl fmt::Display for CsvError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.file, self.located())
    }
}

impl std::error::Error for CsvError {}
