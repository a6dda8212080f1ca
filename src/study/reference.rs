//! A reference time history for a fit, from CSV text: the first column is time in seconds,
//! one other column (named by its header) is the signal. `stow run --out` writes such files
//! (`t [s],contact [N],...`), and so can a finite-element post-processor or a test rig's
//! logger.
//!
//! A column is found by its whole header or by the header's name before a ` [unit]` suffix
//! (`contact` finds `contact [N]`); the unit, when there is one, is returned for the caller
//! to convert. Times must increase strictly; values must be finite. Text in, values out.

use std::fmt;

use super::signal::Series;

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
    /// No column of that name.
    NoColumn {
        /// The name asked for.
        name: String,
        /// The columns there are.
        columns: Vec<String>,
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
            ReferenceError::NoColumn { name, columns } => {
                write!(f, "no column `{name}`; the columns are: {}", columns.join(", "))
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

/// The name of a header without its ` [unit]`, and the unit.
pub fn split_header(header: &str) -> (&str, Option<&str>) {
    let h = header.trim();
    match h.strip_suffix(']').and_then(|rest| rest.rsplit_once('[')) {
        Some((name, unit)) => (name.trim_end(), Some(unit.trim())),
        None => (h, None),
    }
}

/// Reads the column `column` of a reference CSV.
pub fn read(text: &str, column: &str) -> Result<ReferenceColumn, ReferenceError> {
    let mut reader =
        csv::ReaderBuilder::new().has_headers(true).trim(csv::Trim::All).from_reader(text.as_bytes());
    let headers: Vec<String> = reader
        .headers()
        .map_err(|e| ReferenceError::Csv { reason: e.to_string() })?
        .iter()
        .map(str::to_string)
        .collect();
    let wanted = column.trim();
    let index = headers
        .iter()
        .position(|h| h == wanted)
        .or_else(|| headers.iter().position(|h| split_header(h).0 == wanted))
        .ok_or_else(|| ReferenceError::NoColumn { name: wanted.to_string(), columns: headers.clone() })?;
    if index == 0 {
        return Err(ReferenceError::TimeColumn);
    }
    let header = headers[index].clone();
    let unit = split_header(&header).1.map(str::to_string);
    let (mut times, mut values) = (Vec::new(), Vec::new());
    for (i, record) in reader.records().enumerate() {
        let line = i + 2;
        let record = record.map_err(|e| ReferenceError::Csv { reason: e.to_string() })?;
        let number = |c: usize| -> Result<f64, ReferenceError> {
            let text = record.get(c).unwrap_or("");
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(ReferenceError::Number { line, column: headers[c].clone(), text: text.to_string() }),
            }
        };
        let (t, v) = (number(0)?, number(index)?);
        if let Some(&before) = times.last()
            && t <= before
        {
            return Err(ReferenceError::Time { line, time: t, before });
        }
        times.push(t);
        values.push(v);
    }
    if times.len() < 2 {
        return Err(ReferenceError::TooShort { samples: times.len() });
    }
    Ok(ReferenceColumn { series: Series { times, values }, header, unit })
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
