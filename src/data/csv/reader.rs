//! Reading a CSV file record by record, the one way every reader of `stow` does: a header
//! row first (a UTF-8 byte-order mark dropped, cells trimmed, `name [unit]` split), rows of
//! the header's width, each with its line as an editor shows it, and cells parsed as finite
//! numbers in Rust's float syntax (surrounding whitespace allowed).
//!
//! [`Table`] is for the readers that take every row in turn (a fit's reference, hot spots,
//! sweep shards, the column `stow rainflow` counts). The motion readers, which split large
//! inputs over two threads, use the same pieces ([`header_fields`], [`parse_number`],
//! `lines.rs`) on byte records.

use super::error::{ColumnAt, CsvError, CsvProblem};
use super::lines::LineCounter;
use super::{Header, find_column};

/// A UTF-8 byte-order mark, which some spreadsheets write before the header.
const BYTE_ORDER_MARK: &[u8] = b"\xEF\xBB\xBF";

/// The trimmed cells of a header record, a byte-order mark removed from the first.
pub fn header_fields(record: &csv::ByteRecord) -> Vec<String> {
    record
        .iter()
        .enumerate()
        .map(|(position, field)| {
            let field =
                if position == 0 { field.strip_prefix(BYTE_ORDER_MARK).unwrap_or(field) } else { field };
            String::from_utf8_lossy(field).trim().to_string()
        })
        .collect()
}

/// Whether a header row is no header: every cell a number (the file starts with data).
pub fn is_all_numbers(headers: &[String]) -> bool {
    headers.iter().all(|header| !header.is_empty() && header.parse::<f64>().is_ok())
}

/// The number of a cell, and why there is none: [`CsvProblem::EmptyCell`],
/// [`CsvProblem::NotANumber`] or [`CsvProblem::NotFinite`].
pub fn parse_number(cell: &[u8]) -> Result<f64, CsvProblem> {
    let cell = cell.trim_ascii();
    if cell.is_empty() {
        return Err(CsvProblem::EmptyCell);
    }
    let text = || String::from_utf8_lossy(cell).into_owned();
    let value = std::str::from_utf8(cell)
        .ok()
        .and_then(|text| text.parse::<f64>().ok())
        .ok_or_else(|| CsvProblem::NotANumber { text: text() })?;
    if !value.is_finite() {
        return Err(CsvProblem::NotFinite { text: text() });
    }
    Ok(value)
}

/// A CSV text being read: its header, then its rows in order.
pub struct Table<'a> {
    file: &'a str,
    bytes: &'a [u8],
    reader: csv::Reader<&'a [u8]>,
    headers: Vec<Header>,
    header_line: u64,
    lines: LineCounter<'a>,
    record: csv::StringRecord,
}

impl<'a> Table<'a> {
    /// Reads the header of `bytes` (`file` names it in messages). A file without records
    /// is [`CsvProblem::MissingHeader`].
    pub fn open(bytes: &'a [u8], file: &'a str) -> Result<Table<'a>, CsvError> {
        // Flexible: a row of another width is reported with its line, not as a csv error.
        let mut reader = csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(bytes);
        let mut lines = LineCounter::new(bytes);
        let mut header = csv::ByteRecord::new();
        let found = reader
            .read_byte_record(&mut header)
            .map_err(|error| CsvError::at_line(file, 1, CsvProblem::Syntax(error.to_string())))?;
        if !found {
            return Err(CsvError::in_file(file, CsvProblem::MissingHeader));
        }
        let header_line = header.position().map_or(1, |p| lines.line_of_record_at(p.byte() as usize));
        let headers = header_fields(&header).iter().map(|text| Header::parse(text)).collect();
        Ok(Table { file, bytes, reader, headers, header_line, lines, record: csv::StringRecord::new() })
    }

    /// The file's name in messages.
    pub fn file(&self) -> &'a str {
        self.file
    }

    /// The headers, in file order.
    pub fn headers(&self) -> &[Header] {
        &self.headers
    }

    /// The line of the header row (1 unless blank lines come first).
    pub fn header_line(&self) -> u64 {
        self.header_line
    }

    /// The index of the column `wanted`, found as [`find_column`] finds it.
    pub fn find(&self, wanted: &str) -> Result<usize, CsvError> {
        find_column(&self.headers, wanted, self.bytes).map_err(|error| {
            CsvError::at_line(self.file, self.header_line, CsvProblem::Column(Box::new(error)))
        })
    }

    /// An error about the header cell `index` (0-based).
    pub fn header_error(&self, index: usize, problem: CsvProblem) -> CsvError {
        let column = ColumnAt { index: index + 1, name: self.headers[index].text.clone() };
        CsvError::at_cell(self.file, self.header_line, column, problem)
    }

    /// The next row, of the header's width; `None` at the end.
    pub fn next_row(&mut self) -> Result<Option<Row<'_>>, CsvError> {
        let more = self.reader.read_record(&mut self.record).map_err(|error| {
            let line = error
                .position()
                .map_or(self.header_line, |p| self.lines.line_of_record_at(p.byte() as usize));
            CsvError::at_line(self.file, line, CsvProblem::Syntax(error.to_string()))
        })?;
        if !more {
            return Ok(None);
        }
        let offset = self.record.position().map_or(self.bytes.len(), |p| p.byte() as usize);
        let line = self.lines.line_of_record_at(offset);
        if self.record.len() != self.headers.len() {
            let problem = CsvProblem::RaggedRow { expected: self.headers.len(), found: self.record.len() };
            return Err(CsvError::at_line(self.file, line, problem));
        }
        Ok(Some(Row { file: self.file, line, headers: &self.headers, record: &self.record }))
    }
}

/// One data row of a [`Table`].
pub struct Row<'t> {
    file: &'t str,
    /// The row's line, as an editor shows it.
    pub line: u64,
    headers: &'t [Header],
    record: &'t csv::StringRecord,
}

impl Row<'_> {
    /// The cell of column `index` (0-based) as written.
    pub fn cell(&self, index: usize) -> &str {
        self.record.get(index).unwrap_or("")
    }

    /// The cells in file order.
    pub fn cells(&self) -> impl Iterator<Item = &str> {
        self.record.iter()
    }

    /// The finite number in column `index` (0-based).
    pub fn number(&self, index: usize) -> Result<f64, CsvError> {
        parse_number(self.cell(index).as_bytes()).map_err(|problem| self.error(index, problem))
    }

    /// An error about the cell of column `index` (0-based).
    pub fn error(&self, index: usize, problem: CsvProblem) -> CsvError {
        let column = ColumnAt { index: index + 1, name: self.headers[index].text.clone() };
        CsvError::at_cell(self.file, self.line, column, problem)
    }

    /// An error about the whole row.
    pub fn row_error(&self, problem: CsvProblem) -> CsvError {
        CsvError::at_line(self.file, self.line, problem)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_have_their_editor_lines_and_cells_their_numbers() {
        let text = b"\xEF\xBB\xBFt [s], x\n0,1\n\n\n1, 2 \n2,zz\n";
        let mut table = Table::open(text, "a.csv").expect("a header");
        assert_eq!(table.headers()[0].text, "t [s]");
        assert_eq!(table.find("t").expect("by name"), 0);
        let first = table.next_row().expect("a row").expect("not the end");
        assert_eq!((first.line, first.number(1)), (2, Ok(1.0)));
        let second = table.next_row().expect("a row").expect("not the end");
        assert_eq!((second.line, second.number(1)), (5, Ok(2.0)));
        let third = table.next_row().expect("a row").expect("not the end");
        assert_eq!(
            third.number(1).unwrap_err().to_string(),
            "a.csv: line 6, column 2 (`x`): `zz` is not a number"
        );
        assert!(table.next_row().expect("the end").is_none());
        let ragged = Table::open(b"a,b\n\n1\n", "r.csv").expect("a header").next_row().err().expect("ragged");
        assert_eq!(ragged.to_string(), "r.csv: line 3: 1 cells, but the header row has 2");
        assert_eq!(ragged.located().to_string(), "line 3: 1 cells, but the header row has 2");
        assert_eq!(Table::open(b"", "e.csv").err().expect("empty").problem, CsvProblem::MissingHeader);
    }

    #[test]
    fn cells_are_finite_numbers() {
        assert_eq!(parse_number(b" -2e-3 "), Ok(-2e-3));
        assert_eq!(parse_number(b"  "), Err(CsvProblem::EmptyCell));
        assert_eq!(parse_number(b"1,5"), Err(CsvProblem::NotANumber { text: "1,5".into() }));
        assert_eq!(parse_number(b"1e400"), Err(CsvProblem::NotFinite { text: "1e400".into() }));
        assert!(is_all_numbers(&["0".into(), "1.5".into()]));
        assert!(!is_all_numbers(&["t".into(), "1.5".into()]));
    }
}
