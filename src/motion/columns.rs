//! Parsing the requested columns of CSV text into numbers, with exact line numbers.
//!
//! The readers ask for columns by name ([`ColumnRequest`]); this file finds them in the
//! header row, parses every data row's cells as finite numbers and checks that time
//! increases strictly, and reports the first problem as a [`DataError`] naming the line (as
//! a text editor counts it, header = line 1) and the column (name and 1-based index).
//!
//! Speed: the csv crate's record reader and Rust's float parser are the cost. Large inputs
//! without quote characters (the numeric logs this module reads) are split at a line break
//! near the middle and the halves parsed on two threads; any error, in either half or at
//! the join, re-runs the plain sequential parse so that the error reported is exactly the
//! first one in the file. Line numbers are not tracked per row: the byte offset where the
//! csv reader began each row is kept and turned into a line number only when a message
//! needs it, by `data::csv`'s line counter, as every reader counts lines.
//!
//! The header row, the cells' number syntax and the line numbers are `data::csv`'s; the
//! column lookup here is exact (a motion table's columns carry no units: a layout's names
//! and factors say what each is).
//!
//! This file knows nothing about channels or units beyond multiplying by a factor to check
//! finiteness and time order.

use super::error::DataError;
use super::reader::ColumnSpec;
use crate::data::csv::{
    ColumnError, CsvProblem, find_exact_column, header_fields, is_all_numbers, line_of_record, parse_number,
    separator_hint,
};

/// Inputs smaller than this are parsed on one thread (spawning costs more than it saves).
const PARALLEL_THRESHOLD_BYTES: usize = 1 << 22;

/// One column a layout asks the parser for.
pub(crate) struct ColumnRequest<'a> {
    pub spec: &'a ColumnSpec,
    pub required: bool,
}

/// A parsed column: where it was and its values as written (before the unit factor).
#[derive(Debug)]
pub(crate) struct ParsedColumn {
    pub name: String,
    /// 1-based column index in the file.
    pub index: usize,
    pub scale: f64,
    pub values: Vec<f64>,
}

impl ParsedColumn {
    /// The SI value of row `row`.
    pub fn si(&self, row: usize) -> f64 {
        self.values[row] * self.scale
    }
}

/// All requested columns (in request order; `None` for an absent optional column) and the
/// byte offset where the csv reader began each data row.
#[derive(Debug)]
pub(crate) struct ParsedColumns {
    pub record_offsets: Vec<usize>,
    pub columns: Vec<Option<ParsedColumn>>,
}

impl ParsedColumns {
    /// The SI times (the first request is always the time column).
    pub fn times(&self) -> Vec<f64> {
        let time = self.required(0);
        time.values.iter().map(|value| value * time.scale).collect()
    }

    /// The requested column `slot`, which the caller marked required (or checked present).
    pub fn required(&self, slot: usize) -> &ParsedColumn {
        self.columns[slot].as_ref().expect("required columns were found or parsing failed")
    }
}

/// Parses the requested columns. The first request is the time column: it must be
/// required, have a positive unit factor and increase strictly (in SI).
pub(crate) fn parse_columns(
    bytes: &[u8],
    name: &str,
    requests: &[ColumnRequest<'_>],
) -> Result<ParsedColumns, DataError> {
    check_scales(name, requests)?;
    let mut reader = csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(bytes);
    let mut record = csv::ByteRecord::new();
    let has_header = reader.read_byte_record(&mut record).map_err(|error| unreadable(name, error))?;
    if !has_header {
        return Err(DataError::MissingHeader { name: name.to_string() });
    }
    let headers = header_fields(&record);
    if is_all_numbers(&headers) {
        return Err(DataError::MissingHeader { name: name.to_string() });
    }
    let positions = find_positions(name, &headers, requests).map_err(|e| match e {
        DataError::MissingColumn { name, column, .. } => {
            // A header that is another column the layout reads is not a misspelling of this one.
            let others: Vec<&str> = requests.iter().map(|r| r.spec.name.as_str()).collect();
            let candidates = headers.iter().map(String::as_str).filter(|h| !others.contains(h));
            let close = crate::diag::suggest(&column, candidates)
                .map(|s| format!("did you mean `{s}`? (the names are matched exactly)"));
            let hint = separator_hint(bytes).or(close);
            DataError::MissingColumn { name, column, hint }
        }
        other => other,
    })?;
    let rows = RowParser { bytes, name, width: headers.len(), requests, positions: &positions };
    let data_start = (reader.position().byte() as usize).min(bytes.len());
    let parsed = rows.parse_fast(data_start)?;
    if parsed.offsets.len() < 2 {
        return Err(DataError::TooFewRows { name: name.to_string(), rows: parsed.offsets.len() });
    }
    let columns = requests
        .iter()
        .zip(positions)
        .zip(parsed.values)
        .map(|((request, position), values)| {
            position.map(|position| ParsedColumn {
                name: request.spec.name.clone(),
                index: position + 1,
                scale: request.spec.scale,
                values,
            })
        })
        .collect();
    Ok(ParsedColumns { record_offsets: parsed.offsets, columns })
}

fn check_scales(name: &str, requests: &[ColumnRequest<'_>]) -> Result<(), DataError> {
    for (slot, request) in requests.iter().enumerate() {
        let scale = request.spec.scale;
        let acceptable =
            if slot == 0 { scale.is_finite() && scale > 0.0 } else { scale.is_finite() && scale != 0.0 };
        if !acceptable {
            return Err(DataError::InvalidOption {
                name: name.to_string(),
                option: format!("scale of column `{}`", request.spec.name),
                value: scale.to_string(),
                requirement: if slot == 0 { "a positive finite number" } else { "a non-zero finite number" },
            });
        }
    }
    Ok(())
}

/// The 0-based file position of every requested column that is present.
fn find_positions(
    name: &str,
    headers: &[String],
    requests: &[ColumnRequest<'_>],
) -> Result<Vec<Option<usize>>, DataError> {
    let mut positions = Vec::with_capacity(requests.len());
    for request in requests {
        let first = find_exact_column(headers, &request.spec.name).map_err(|error| match error {
            ColumnError::Twice { name: column, columns: (first_index, second_index) } => {
                DataError::DuplicateColumn { name: name.to_string(), column, first_index, second_index }
            }
            missing => {
                DataError::MissingColumn { name: name.to_string(), column: missing.to_string(), hint: None }
            }
        })?;
        if first.is_none() && request.required {
            return Err(DataError::MissingColumn {
                name: name.to_string(),
                column: request.spec.name.clone(),
                hint: None,
            });
        }
        positions.push(first);
    }
    Ok(positions)
}

/// Parsed data rows: record offsets and, per request, the values (empty if absent).
struct Rows {
    offsets: Vec<usize>,
    values: Vec<Vec<f64>>,
}

/// Everything needed to parse the data rows of one input.
struct RowParser<'a> {
    bytes: &'a [u8],
    name: &'a str,
    width: usize,
    requests: &'a [ColumnRequest<'a>],
    positions: &'a [Option<usize>],
}

impl RowParser<'_> {
    /// All rows from `data_start`, on two threads when the input allows it, see the module
    /// docs; the result and any error are exactly those of [`RowParser::parse_range`].
    fn parse_fast(&self, data_start: usize) -> Result<Rows, DataError> {
        let end = self.bytes.len();
        let data = &self.bytes[data_start..];
        let split = (data.len() >= PARALLEL_THRESHOLD_BYTES && !data.contains(&b'"'))
            .then(|| {
                let middle = data_start + data.len() / 2;
                self.bytes[middle..]
                    .iter()
                    .position(|&byte| byte == b'\n')
                    .map(|newline| middle + newline + 1)
            })
            .flatten();
        let Some(split) = split else {
            return self.parse_range(data_start, end);
        };
        let (first, second) = std::thread::scope(|scope| {
            let second = scope.spawn(|| self.parse_range(split, end));
            let first = self.parse_range(data_start, split);
            (first, second.join())
        });
        match (first, second) {
            (Ok(mut first), Ok(Ok(second)))
                if joins_in_time_order(&first, &second, self.requests[0].spec.scale) =>
            {
                first.offsets.extend_from_slice(&second.offsets);
                for (values, more) in first.values.iter_mut().zip(&second.values) {
                    values.extend_from_slice(more);
                }
                Ok(first)
            }
            // Any error (or a thread that could not finish): the sequential parse finds the
            // first problem in file order.
            _ => self.parse_range(data_start, end),
        }
    }

    /// The rows of `bytes[start..end]`, which begins at a record boundary.
    fn parse_range(&self, start: usize, end: usize) -> Result<Rows, DataError> {
        let chunk = &self.bytes[start..end];
        let mut reader = csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(chunk);
        let mut record = csv::ByteRecord::new();
        let mut offsets: Vec<usize> = Vec::new();
        let mut values: Vec<Vec<f64>> = vec![Vec::new(); self.requests.len()];
        let time_scale = self.requests[0].spec.scale;
        let mut previous_time = f64::NEG_INFINITY;
        while reader.read_byte_record(&mut record).map_err(|error| unreadable(self.name, error))? {
            let local = record.position().map_or(chunk.len(), |position| position.byte() as usize);
            let offset = start + local;
            if offsets.is_empty() {
                // Reserve once from the first row's length instead of growing repeatedly.
                let row_length = (reader.position().byte() as usize).saturating_sub(local);
                let estimate = chunk.len().saturating_sub(local) / row_length.max(1) + 1;
                offsets.reserve(estimate);
                for (column, position) in values.iter_mut().zip(self.positions) {
                    if position.is_some() {
                        column.reserve(estimate);
                    }
                }
            }
            if record.len() != self.width {
                return Err(DataError::RaggedRow {
                    name: self.name.to_string(),
                    line: line_of_record(self.bytes, offset),
                    expected: self.width,
                    found: record.len(),
                });
            }
            for (slot, (request, position)) in self.requests.iter().zip(self.positions).enumerate() {
                let Some(position) = *position else {
                    continue;
                };
                let cell = &record[position];
                let value = parse_cell(cell, request.spec.scale).map_err(|problem| {
                    self.cell_error(problem, cell, offset, &request.spec.name, position)
                })?;
                if slot == 0 {
                    let time = value * time_scale;
                    if time <= previous_time {
                        return Err(DataError::TimeNotIncreasing {
                            name: self.name.to_string(),
                            line: line_of_record(self.bytes, offset),
                            column: request.spec.name.clone(),
                            column_index: position + 1,
                            previous: previous_time,
                            value: time,
                        });
                    }
                    previous_time = time;
                }
                values[slot].push(value);
            }
            offsets.push(offset);
        }
        Ok(Rows { offsets, values })
    }

    fn cell_error(
        &self,
        problem: CellProblem,
        raw: &[u8],
        offset: usize,
        column: &str,
        position: usize,
    ) -> DataError {
        let name = self.name.to_string();
        let line = line_of_record(self.bytes, offset);
        let column = column.to_string();
        let column_index = position + 1;
        match problem {
            CellProblem::Csv(CsvProblem::EmptyCell) => {
                DataError::EmptyCell { name, line, column, column_index }
            }
            CellProblem::Csv(CsvProblem::NotFinite { text }) => {
                DataError::NonFiniteCell { name, line, column, column_index, text }
            }
            CellProblem::Csv(CsvProblem::NotANumber { text }) => {
                DataError::NonNumericCell { name, line, column, column_index, text }
            }
            CellProblem::Csv(other) => DataError::Unreadable { name, reason: other.to_string() },
            CellProblem::ScaledNotFinite(factor) => {
                let text = String::from_utf8_lossy(raw.trim_ascii()).into_owned();
                DataError::ScaledCellNotFinite { name, line, column, column_index, text, factor }
            }
        }
    }
}

/// Whether the second half's first time comes strictly after the first half's last.
fn joins_in_time_order(first: &Rows, second: &Rows, time_scale: f64) -> bool {
    match (first.values[0].last(), second.values[0].first()) {
        (Some(last), Some(next)) => next * time_scale > last * time_scale,
        _ => true,
    }
}

fn unreadable(name: &str, error: csv::Error) -> DataError {
    DataError::Unreadable { name: name.to_string(), reason: error.to_string() }
}

/// What is wrong with a cell, before its position is attached: a problem every CSV reader
/// reports, or a finite number that overflows by the column's unit factor.
enum CellProblem {
    Csv(CsvProblem),
    ScaledNotFinite(f64),
}

/// The cell's number as written, checked to be finite also after the unit factor.
fn parse_cell(bytes: &[u8], scale: f64) -> Result<f64, CellProblem> {
    let value = parse_number(bytes).map_err(CellProblem::Csv)?;
    if !(value * scale).is_finite() {
        return Err(CellProblem::ScaledNotFinite(scale));
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn requests(specs: &[ColumnSpec]) -> Vec<ColumnRequest<'_>> {
        specs.iter().map(|spec| ColumnRequest { spec, required: true }).collect()
    }

    /// A large two-column input, over the parallel threshold.
    fn large_input(rows: usize) -> String {
        let mut text = String::from("t,x\n");
        for k in 0..rows {
            text.push_str(&format!("{},{}\n", k as f64 * 0.001, (k as f64).sin()));
        }
        text
    }

    #[test]
    fn the_parallel_parse_equals_the_sequential_one() {
        let text = large_input(400_000);
        assert!(text.len() > PARALLEL_THRESHOLD_BYTES);
        let specs = [ColumnSpec::new("t"), ColumnSpec::new("x")];
        let requests = requests(&specs);
        let parsed = parse_columns(text.as_bytes(), "big", &requests).expect("valid");
        let positions = [Some(0), Some(1)];
        let sequential = RowParser {
            bytes: text.as_bytes(),
            name: "big",
            width: 2,
            requests: &requests,
            positions: &positions,
        }
        .parse_range(4, text.len())
        .expect("valid");
        assert_eq!(parsed.record_offsets, sequential.offsets);
        assert_eq!(parsed.required(1).values, sequential.values[1]);
    }

    #[test]
    fn errors_in_either_half_or_at_the_join_are_the_first_in_the_file() {
        let specs = [ColumnSpec::new("t"), ColumnSpec::new("x")];
        let requests = requests(&specs);
        let clean = large_input(400_000);
        // Two bad cells, one in each half: the earlier one is reported.
        let mut lines: Vec<String> = clean.lines().map(str::to_string).collect();
        lines[300_000] = "299.999,bad_late".to_string();
        lines[100_000] = "99.999,bad_early".to_string();
        let text = lines.join("\n");
        let error = parse_columns(text.as_bytes(), "big", &requests).expect_err("bad cells");
        let expected = DataError::NonNumericCell {
            name: "big".into(),
            line: 100_001,
            column: "x".into(),
            column_index: 2,
            text: "bad_early".into(),
        };
        assert_eq!(error, expected);
        // A time step backwards exactly at the split: each half is fine on its own.
        let bytes = clean.as_bytes();
        let data_start = 4;
        let middle = data_start + (bytes.len() - data_start) / 2;
        let split = middle
            + bytes[middle..].iter().position(|&byte| byte == b'\n').expect("a line break after the middle")
            + 1;
        let row_end = split + bytes[split..].iter().position(|&byte| byte == b'\n').expect("a full row");
        let mut text = clean[..split].to_string();
        // Same length as the replaced time so the split does not move.
        let old_row = &clean[split..row_end];
        let new_row = format!("{:0<width$}", "0,0", width = old_row.len());
        text.push_str(&new_row);
        text.push_str(&clean[row_end..]);
        assert_eq!(text.len(), clean.len());
        let line = crate::data::csv::line_of_offset(bytes, split);
        let error = parse_columns(text.as_bytes(), "big", &requests).expect_err("time");
        assert!(
            matches!(error, DataError::TimeNotIncreasing { line: found, .. } if found == line),
            "{error:?}"
        );
    }
}
