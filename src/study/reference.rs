//! A reference time history for a fit, from CSV text: the first column is time in seconds,
//! one other column (named by its header) is the signal. `stow run --out` writes such files
//! (`t [s],contact [N],...`), and so can a finite-element post-processor or a test rig's
//! logger.
//!
//! A column is found by its whole header or by the header's name before a ` [unit]` suffix
//! (`contact` finds `contact [N]`), as every reader finds one (`data::csv`, which also
//! numbers the lines and parses the cells); the unit, when
//! there is one, is returned for the caller to convert. The time column's unit is honoured
//! (`t [ms]`; seconds without one). Times must increase strictly; values must be finite.
//! Text in, values out.

use std::fmt;

use super::signal::Series;
use crate::data::csv::{CsvError, CsvProblem, Table, factor_to};
use crate::units::Dim;

/// A reference signal as read.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceColumn {
    /// The signal, as written (not converted).
    pub series: Series,
    /// The column's header.
    pub header: String,
    /// The unit in the header's `[...]`, if any.
    pub unit: Option<String>,
}

/// Why a reference cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub enum ReferenceError {
    /// Not a table of numbers: no header, a row of another width, a cell that is not a
    /// finite number (with its line and column), text that is not CSV.
    Data(CsvError),
    /// No column of that name (or two).
    NoColumn {
        /// Why, with the columns there are.
        reason: String,
    },
    /// The time column's unit is not a time.
    TimeUnit {
        /// The time column's header.
        header: String,
        /// Why.
        reason: String,
    },
    /// The named column is the time column.
    TimeColumn,
    /// Times do not increase.
    Time {
        /// The line, as an editor shows it.
        line: u64,
        /// The time there, s.
        time: f64,
        /// The time before, s.
        before: f64,
    },
    /// Fewer than two samples.
    TooShort {
        /// The samples found.
        samples: usize,
    },
}

impl fmt::Display for ReferenceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            // The caller names the file.
            ReferenceError::Data(error) => write!(f, "{}", error.located()),
            ReferenceError::NoColumn { reason } => f.write_str(reason),
            ReferenceError::TimeUnit { header, reason } => {
                write!(f, "the first column `{header}` must be the time: {reason}")
            }
            ReferenceError::TimeColumn => write!(f, "the first column is the time; name a signal column"),
            ReferenceError::Time { line, time, before } => {
                write!(
                    f,
                    "line {line}: the time {time} s does not come after {before} s; times must increase"
                )
            }
            ReferenceError::TooShort { samples } => {
                write!(f, "the reference has {samples} samples; it needs at least 2")
            }
        }
    }
}

pub use crate::data::csv::split_header;

/// Reads the column `column` of a reference CSV. Its times are converted to seconds by the
/// time column's unit (`t [ms]`); the signal's unit is returned for the caller to convert.
pub fn read(text: &str, column: &str) -> Result<ReferenceColumn, ReferenceError> {
    let mut table = Table::open(text.as_bytes(), "reference").map_err(ReferenceError::Data)?;
    let index = table.find(column).map_err(|error| match error.problem {
        CsvProblem::Column(error) => ReferenceError::NoColumn { reason: error.to_string() },
        _ => ReferenceError::Data(error),
    })?;
    if index == 0 {
        return Err(ReferenceError::TimeColumn);
    }
    let headers = table.headers();
    let time_scale = factor_to(headers[0].unit.as_deref(), Dim::TIME)
        .map_err(|reason| ReferenceError::TimeUnit { header: headers[0].text.clone(), reason })?;
    let header = headers[index].text.clone();
    let unit = headers[index].unit.clone();
    let (mut times, mut values) = (Vec::new(), Vec::new());
    while let Some(row) = table.next_row().map_err(ReferenceError::Data)? {
        let t = row.number(0).map_err(ReferenceError::Data)? * time_scale;
        let v = row.number(index).map_err(ReferenceError::Data)?;
        if let Some(&before) = times.last()
            && t <= before
        {
            return Err(ReferenceError::Time { line: row.line, time: t, before });
        }
        times.push(t);
        values.push(v);
    }
    if times.len() < 2 {
        return Err(ReferenceError::TooShort { samples: times.len() });
    }
    Ok(ReferenceColumn { series: Series { times, values, max: None }, header, unit })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_column_by_name_or_header() {
        let text = "t [s],contact [N],top [m]\n0,0,0.05\n0.001,10.5,0.049\n0.002,20,0.048\n";
        let r = read(text, "contact").unwrap();
        assert_eq!(r.series.values, vec![0.0, 10.5, 20.0]);
        assert_eq!(r.series.times, vec![0.0, 0.001, 0.002]);
        assert_eq!(r.unit.as_deref(), Some("N"));
        assert_eq!(read(text, "top [m]").unwrap().header, "top [m]");
        assert_eq!(split_header("force"), ("force", None));
        assert_eq!(split_header("g [m/s^2]"), ("g", Some("m/s^2")));
    }

    #[test]
    fn reports_what_is_wrong() {
        let text = "t [s],contact [N]\n0,1\n0.001,x\n";
        let not_a_number = read(text, "contact").unwrap_err();
        assert_eq!(not_a_number.to_string(), "line 3, column 2 (`contact [N]`): `x` is not a number");
        assert!(matches!(read(text, "force").unwrap_err(), ReferenceError::NoColumn { .. }));
        let ms = read("t [ms],f\n0,1\n2.5,2\n", "f").unwrap();
        assert_eq!(ms.series.times, vec![0.0, 0.0025]);
        assert!(matches!(read("t [kg],f\n0,1\n1,2\n", "f").unwrap_err(), ReferenceError::TimeUnit { .. }));
        assert_eq!(read(text, "t").unwrap_err(), ReferenceError::TimeColumn);
        let backwards = "t,f\n0,1\n0.002,1\n0.001,1\n";
        assert_eq!(
            read(backwards, "f").unwrap_err(),
            ReferenceError::Time { line: 4, time: 0.001, before: 0.002 }
        );
        assert_eq!(read("t,f\n0,1\n", "f").unwrap_err(), ReferenceError::TooShort { samples: 1 });
        let ragged = read("t,f\n0,1\n1,2,3\n", "f").unwrap_err();
        assert_eq!(ragged.to_string(), "line 3: 3 cells, but the header row has 2");
        let infinite = read("t,f\n0,inf\n1,2\n", "f").unwrap_err();
        assert_eq!(infinite.to_string(), "line 2, column 2 (`f`): `inf` is not a finite number");
    }
}
