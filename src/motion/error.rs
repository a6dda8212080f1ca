//! The one error type of the motion module, and every message it can show.
//!
//! All wording lives in the single `Display` impl below, so it is reviewed in one place.
//! Errors about a file name the file (the display name the caller passed), the line as a
//! text editor shows it (the header is line 1) and the column by name and 1-based index.
//! This file does not decide *when* an error is raised; the readers, the table and the
//! generators do.

use std::fmt;

/// Everything that can go wrong when motion data is read, built, transformed or generated.
#[derive(Debug, Clone, PartialEq)]
pub enum DataError {
    /// The named input does not exist. The motion module does no file IO, so the caller
    /// raises this one when it cannot open the file.
    MissingFile {
        /// Display name of the input.
        name: String,
    },
    /// Reading the input failed part way (an IO error of the underlying reader).
    Unreadable {
        /// Display name of the input.
        name: String,
        /// What the reader reported.
        reason: String,
    },
    /// Writing output failed (an IO error of the underlying writer).
    Unwritable {
        /// What the writer reported.
        reason: String,
    },
    /// The input is empty, or its first line holds only numbers, so it has no header row.
    MissingHeader {
        /// Display name of the input.
        name: String,
    },
    /// A column the layout needs is not in the header row.
    MissingColumn {
        /// Display name of the input.
        name: String,
        /// The column name that was looked for.
        column: String,
        /// What may be wrong (a close header, another separator), if anything.
        hint: Option<String>,
    },
    /// A column the layout reads appears twice in the header row.
    DuplicateColumn {
        /// Display name of the input.
        name: String,
        /// The duplicated column name.
        column: String,
        /// 1-based index of its first occurrence.
        first_index: usize,
        /// 1-based index of its second occurrence.
        second_index: usize,
    },
    /// A data row has a different number of cells than the header row.
    RaggedRow {
        /// Display name of the input.
        name: String,
        /// Line of the row.
        line: u64,
        /// Number of cells in the header row.
        expected: usize,
        /// Number of cells in this row.
        found: usize,
    },
    /// A cell the layout reads is empty.
    EmptyCell {
        /// Display name of the input.
        name: String,
        /// Line of the cell.
        line: u64,
        /// Column name.
        column: String,
        /// 1-based column index.
        column_index: usize,
    },
    /// A cell the layout reads is not a number.
    NonNumericCell {
        /// Display name of the input.
        name: String,
        /// Line of the cell.
        line: u64,
        /// Column name.
        column: String,
        /// 1-based column index.
        column_index: usize,
        /// The cell's text (lossily decoded if it is not UTF-8).
        text: String,
    },
    /// A cell is a number but not a finite one (`inf`, `NaN`, `1e400`).
    NonFiniteCell {
        /// Display name of the input.
        name: String,
        /// Line of the cell.
        line: u64,
        /// Column name.
        column: String,
        /// 1-based column index.
        column_index: usize,
        /// The cell's text.
        text: String,
    },
    /// A cell is finite but overflows when multiplied by its column's unit factor.
    ScaledCellNotFinite {
        /// Display name of the input.
        name: String,
        /// Line of the cell.
        line: u64,
        /// Column name.
        column: String,
        /// 1-based column index.
        column_index: usize,
        /// The cell's text.
        text: String,
        /// The unit factor of the column.
        factor: f64,
    },
    /// The time column does not increase strictly at this row.
    TimeNotIncreasing {
        /// Display name of the input.
        name: String,
        /// Line of the offending row.
        line: u64,
        /// Name of the time column.
        column: String,
        /// 1-based index of the time column.
        column_index: usize,
        /// Time of the row before, in seconds.
        previous: f64,
        /// Time of this row, in seconds.
        value: f64,
    },
    /// The input has fewer than two data rows, so there is nothing to interpolate.
    TooFewRows {
        /// Display name of the input.
        name: String,
        /// Number of data rows found.
        rows: usize,
    },
    /// A channel computed from the cells (a derivative, a transform) is not finite,
    /// for example because two time stamps are too close for a difference quotient.
    DerivedNotFinite {
        /// Display name of the input.
        name: String,
        /// Line of the row whose computed channel is not finite.
        line: u64,
        /// Canonical channel name.
        channel: &'static str,
    },
    /// The requested window `[from, to]` is not inside the data's time range.
    WindowOutsideData {
        /// Display name of the input.
        name: String,
        /// Requested window start, s.
        from: f64,
        /// Requested window end, s.
        to: f64,
        /// First time in the data, s.
        start: f64,
        /// Last time in the data, s.
        end: f64,
    },
    /// A read option or layout setting has a value it cannot take.
    InvalidOption {
        /// Display name of the input.
        name: String,
        /// Name of the option.
        option: String,
        /// The value given, as text.
        value: String,
        /// What the option requires.
        requirement: &'static str,
    },
    /// A table built in code has different numbers of times and rows.
    TableShape {
        /// Number of times.
        times: usize,
        /// Number of rows.
        rows: usize,
    },
    /// A table built in code has fewer than two samples.
    TableTooShort {
        /// Number of samples given.
        samples: usize,
    },
    /// A table's times do not increase strictly at this sample.
    TableTimeNotIncreasing {
        /// 0-based sample index.
        index: usize,
        /// Time of the sample before.
        previous: f64,
        /// Time of this sample.
        value: f64,
    },
    /// A table's time or channel value is not finite.
    TableNotFinite {
        /// 0-based sample index.
        index: usize,
        /// `"t"` or the canonical channel name.
        channel: &'static str,
    },
    /// A table transform would produce more samples than a table may hold.
    TableTooLarge {
        /// Samples the transform would produce.
        samples: u128,
        /// The limit, [`crate::motion::MAX_TABLE_SAMPLES`].
        limit: usize,
    },
    /// `window(from, to)` on a table whose time range does not contain `[from, to]`.
    WindowOutsideTable {
        /// Requested window start, s.
        from: f64,
        /// Requested window end, s.
        to: f64,
        /// First time of the table, s.
        start: f64,
        /// Last time of the table, s.
        end: f64,
    },
    /// A numeric argument of a function (a transform, a generator parameter) is invalid.
    InvalidArgument {
        /// Name of the argument or parameter.
        argument: &'static str,
        /// The value given.
        value: f64,
        /// What it requires.
        requirement: &'static str,
    },
    /// A course whose length, speed and sample rate give too few or too many samples.
    CourseSize {
        /// Length, m.
        length: f64,
        /// Speed, m/s.
        speed: f64,
        /// Sample rate, Hz.
        sample_rate: f64,
        /// The samples they give.
        samples: f64,
        /// The limit passed: 2 (too few) or the table limit (too many).
        limit: f64,
    },
    /// A course that takes too long to drive (more integration steps than the limit).
    CourseDuration {
        /// Length, m.
        length: f64,
        /// Speed, m/s.
        speed: f64,
    },
    /// A mount's shelf normal `c3` is the zero vector (or not finite), so it has no direction.
    ZeroNormal {
        /// The vector given.
        normal: [f64; 3],
    },
}

impl fmt::Display for DataError {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DataError::MissingFile { name } => write!(formatter, "{name}: no such file"),
            DataError::Unreadable { name, reason } => {
                write!(formatter, "{name}: could not be read: {reason}")
            }
            DataError::Unwritable { reason } => {
                write!(formatter, "motion data could not be written: {reason}")
            }
            DataError::MissingHeader { name } => write!(
                formatter,
                "{name}: a header row naming the columns is required (the input is empty or its \
                 first line holds only numbers)"
            ),
            DataError::MissingColumn { name, column, hint } => {
                write!(formatter, "{name}: the header row has no column named `{column}`")?;
                match hint {
                    Some(h) => write!(formatter, "; {h}"),
                    None => Ok(()),
                }
            }
            DataError::DuplicateColumn { name, column, first_index, second_index } => write!(
                formatter,
                "{name}: the header row names `{column}` twice, as columns {first_index} and \
                 {second_index}"
            ),
            DataError::RaggedRow { name, line, expected, found } => {
                write!(formatter, "{name}: line {line}: {found} cells, but the header row has {expected}")
            }
            DataError::EmptyCell { name, line, column, column_index } => write!(
                formatter,
                "{name}: line {line}, column {column_index} (`{column}`): the cell is empty"
            ),
            DataError::NonNumericCell { name, line, column, column_index, text } => write!(
                formatter,
                "{name}: line {line}, column {column_index} (`{column}`): `{text}` is not a number"
            ),
            DataError::NonFiniteCell { name, line, column, column_index, text } => write!(
                formatter,
                "{name}: line {line}, column {column_index} (`{column}`): `{text}` is not a \
                 finite number"
            ),
            DataError::ScaledCellNotFinite { name, line, column, column_index, text, factor } => write!(
                formatter,
                "{name}: line {line}, column {column_index} (`{column}`): `{text}` times the \
                 unit factor {factor} is not a finite number"
            ),
            DataError::TimeNotIncreasing { name, line, column, column_index, previous, value } => write!(
                formatter,
                "{name}: line {line}, column {column_index} (`{column}`): time {value} s does \
                 not come after the previous row's {previous} s (time must increase strictly)"
            ),
            DataError::TooFewRows { name, rows } => {
                write!(formatter, "{name}: {rows} data row(s); at least two are needed to interpolate")
            }
            DataError::DerivedNotFinite { name, line, channel } => write!(
                formatter,
                "{name}: line {line}: the computed channel `{channel}` is not finite (are the \
                 time stamps around this row too close together?)"
            ),
            DataError::WindowOutsideData { name, from, to, start, end } => write!(
                formatter,
                "{name}: the window from {from} s to {to} s is not inside the data, which \
                 runs from {start} s to {end} s"
            ),
            DataError::InvalidOption { name, option, value, requirement } => {
                write!(formatter, "{name}: option `{option}` is {value}, but it must be {requirement}")
            }
            DataError::TableShape { times, rows } => {
                write!(formatter, "motion table: {times} times but {rows} rows; they must be equal in number")
            }
            DataError::TableTooShort { samples } => {
                write!(formatter, "motion table: {samples} sample(s); at least two are needed to interpolate")
            }
            DataError::TableTimeNotIncreasing { index, previous, value } => write!(
                formatter,
                "motion table: sample {index} at {value} s does not come after the previous \
                 sample's {previous} s (time must increase strictly)"
            ),
            DataError::TableNotFinite { index, channel } => {
                write!(formatter, "motion table: sample {index}, channel `{channel}` is not finite")
            }
            DataError::TableTooLarge { samples, limit } => write!(
                formatter,
                "motion table: the result would have {samples} samples, more than the limit \
                 of {limit}"
            ),
            DataError::WindowOutsideTable { from, to, start, end } => write!(
                formatter,
                "motion table: the window from {from} s to {to} s is not inside the table, \
                 which runs from {start} s to {end} s"
            ),
            DataError::InvalidArgument { argument, value, requirement } => {
                write!(formatter, "`{argument}` is {value}, but it must be {requirement}")
            }
            DataError::CourseSize { length, speed, sample_rate, samples, limit } => {
                let (comparison, advice) = if samples < limit {
                    ("fewer than", "lengthen the course, slow down or sample more often")
                } else {
                    ("more than", "shorten the course, speed up or sample less often")
                };
                write!(
                    formatter,
                    "a course of {} m at {} m/s sampled at {} Hz would have {} samples, {comparison} the {} a table may have: {advice}",
                    crate::diag::number(*length),
                    crate::diag::number(*speed),
                    crate::diag::number(*sample_rate),
                    crate::diag::approx(*samples),
                    crate::diag::number(*limit)
                )
            }
            DataError::CourseDuration { length, speed } => write!(
                formatter,
                "a course of {} m at {} m/s takes {} s to drive; a lap may take at most 4,194,304 integration steps of 1 ms (70 minutes): shorten the course or speed up",
                crate::diag::number(*length),
                crate::diag::number(*speed),
                crate::diag::approx(length / speed)
            ),
            DataError::ZeroNormal { normal } => write!(
                formatter,
                "the shelf normal ({}, {}, {}) has no direction: it must be a finite, \
                 non-zero vector",
                normal[0], normal[1], normal[2]
            ),
        }
    }
}

impl std::error::Error for DataError {}
