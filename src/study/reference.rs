//! A reference time history for a fit, from CSV text: the first column is time in seconds,
//! one other column (named by its header) is the signal. `stow run --out` writes such files
//! (`t [s],contact [N],...`), and so can a finite-element post-processor or a test rig's
//! logger.
//!
//! A column is found by its whole header or by the header's name before a ` [unit]` suffix
//! (`contact` finds `contact [N]`), as every reader finds one (`data::csv`); the unit, when
//! there is one, is returned for the caller to convert. The time column's unit is honoured
//! (`t [ms]`; seconds without one). Times must increase strictly; values must be finite.
//! Text in, values out.

use std::fmt;

use super::signal::Series;
use crate::data::csv::{Header, factor_to, find_column, line_of_record};
use crate::sema::units::Dim;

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
    /// Not CSV.
    Csv {
        /// Why.
        reason: String,
    },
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
    /// A field is not a finite number.
    Number {
        /// The line (from 1).
        line: usize,
        /// The column.
        column: String,
        /// The text.
        text: String,
    },
    /// Times do not increase.
    Time {
        /// The line (from 1).
        line: usize,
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
            ReferenceError::Csv { reason } => write!(f, "not a CSV table: {reason}"),
            ReferenceError::NoColumn { reason } => f.write_str(reason),
            ReferenceError::TimeUnit { header, reason } => {
                write!(f, "the first column `{header}` must be the time: {reason}")
            }
            ReferenceError::TimeColumn => write!(f, "the first column is the time; name a signal column"),
            ReferenceError::Number { line, column, text } => {
                write!(f, "line {line}, column `{column}`: `{text}` is not a finite number")
            }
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
    let bytes = text.as_bytes();
    let mut reader =
        csv::ReaderBuilder::new().has_headers(true).flexible(true).trim(csv::Trim::All).from_reader(bytes);
    let headers: Vec<Header> = reader
        .headers()
        .map_err(|e| ReferenceError::Csv { reason: e.to_string() })?
        .iter()
        .map(Header::parse)
        .collect();
    let index = find_column(&headers, column, bytes)
        .map_err(|e| ReferenceError::NoColumn { reason: e.to_string() })?;
    if index == 0 {
        return Err(ReferenceError::TimeColumn);
    }
    let time_scale = factor_to(headers[0].unit.as_deref(), Dim::TIME)
        .map_err(|reason| ReferenceError::TimeUnit { header: headers[0].text.clone(), reason })?;
    let header = headers[index].text.clone();
    let unit = headers[index].unit.clone();
    let (mut times, mut values) = (Vec::new(), Vec::new());
    for record in reader.records() {
        let record = record.map_err(|e| ReferenceError::Csv { reason: e.to_string() })?;
        // Found only for a message: a scan per row would take quadratic time.
        let line = || record.position().map_or(0, |p| line_of_record(bytes, p.byte() as usize));
        if record.len() != headers.len() {
            let reason =
                format!("line {}: {} cells, but the header row has {}", line(), record.len(), headers.len());
            return Err(ReferenceError::Csv { reason });
        }
        let number = |c: usize| -> Result<f64, ReferenceError> {
            let text = record.get(c).unwrap_or("");
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(ReferenceError::Number {
                    line: line(),
                    column: headers[c].text.clone(),
                    text: text.to_string(),
                }),
            }
        };
        let (t, v) = (number(0)? * time_scale, number(index)?);
        if let Some(&before) = times.last()
            && t <= before
        {
            return Err(ReferenceError::Time { line: line(), time: t, before });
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
        assert_eq!(
            read(text, "contact").unwrap_err(),
            ReferenceError::Number { line: 3, column: "contact [N]".into(), text: "x".into() }
        );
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
        assert!(matches!(read("t,f\n0,1\n1,2,3\n", "f").unwrap_err(), ReferenceError::Csv { .. }));
        assert!(matches!(read("t,f\n0,inf\n1,2\n", "f").unwrap_err(), ReferenceError::Number { .. }));
    }
}
