//! The CSV of a sweep: one row per variant, and the merging of shards back into the file an
//! unsharded run writes.
//!
//! Columns, in order: `variant` (the index in the plan, from 0); each varied parameter
//! `NAME [unit]` (SI); per visible output `NAME.max [unit]` and `NAME.rms [unit]`; per
//! contact and event kind the count `CONTACT.touchdown` and `CONTACT.lift_off`; per
//! fatigue case `BLOCK.CASE.damage` (per duty cycle) and
//! `BLOCK.CASE.life [duty cycles]`; then `error`, empty unless the variant failed (then its
//! measures are empty); last `study`, the study's fingerprint (see `fingerprint`), and
//! `variants`, how many the whole study has, the same in every row. Numbers are written in
//! the shortest form that reads back to the same bits, in exponent form when very large or
//! small (`1.1e41`, `inf` for an infinite life), so equal runs give equal bytes.
//!
//! Merging checks that every shard has the same header and study and study size, that no
//! variant appears twice, that the variants are `0 .. variants` without a gap (the last
//! shard too), and that every cell is what its column holds (numbers, whole counts, measures
//! empty exactly when the row has an error), then writes the rows in variant order. Text in,
//! text out: reading and writing the files is the caller's.

use std::fmt;

use super::reliability::{Proportion, failure_probability};
use super::spec::Target;
use super::sweep::{Columns, EVENT_KINDS, Row};
use crate::data::csv::{CsvError, CsvProblem, Table};
use crate::data::number::{NumberFormat, format_number};

/// What every row of a study carries: its fingerprint and its size.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Study {
    /// The fingerprint, 16 hexadecimal digits.
    pub fingerprint: String,
    /// The number of variants of the whole study (all shards).
    pub variants: usize,
}

/// The header of a sweep's CSV.
pub fn header(targets: &[&Target], columns: &Columns) -> Vec<String> {
    let mut h = vec!["variant".to_string()];
    h.extend(
        targets
            .iter()
            .map(|t| format!("{} [{}]", t.name, if t.dim.is_none() { "-".into() } else { t.unit() })),
    );
    for (_, name, unit) in &columns.outputs {
        h.push(format!("{name}.max [{unit}]"));
        h.push(format!("{name}.rms [{unit}]"));
    }
    for contact in &columns.contacts {
        h.extend(EVENT_KINDS.iter().map(|k| format!("{contact}.{}", k.name())));
    }
    for (case, miner) in &columns.cases {
        if *miner {
            h.push(format!("{case}.damage"));
            h.push(format!("{case}.life [duty cycles]"));
        } else {
            // Σ n·ΔSᵐ: no life, and no failure at 1 (so no `.damage` column for the
            // reliability).
            h.push(format!("{case}.pseudo_damage"));
        }
    }
    h.push("error".into());
    h.push("study".into());
    h.push("variants".into());
    h
}

/// A number as the CSV writes it: see the module docs.
fn number(v: f64) -> String {
    format_number(v, &NumberFormat::EXACT)
}

/// The fields of one row.
pub fn fields(row: &Row, width: usize, study: &Study) -> Vec<String> {
    let mut f = Vec::with_capacity(width);
    f.push(row.variant.to_string());
    f.extend(row.values.iter().map(|&v| number(v)));
    match &row.outcome {
        Ok(m) => {
            for &(max, rms) in &m.outputs {
                f.push(number(max));
                f.push(number(rms));
            }
            f.extend(m.events.iter().map(|c| c.to_string()));
            for &(damage, life) in &m.fatigue {
                f.push(number(damage));
                if let Some(life) = life {
                    f.push(number(life));
                }
            }
            f.push(String::new());
        }
        Err(message) => {
            f.resize(width.saturating_sub(3).max(f.len()), String::new());
            f.push(message.clone());
        }
    }
    f.push(study.fingerprint.clone());
    f.push(study.variants.to_string());
    f
}

/// Writes records as CSV (quoting only where needed).
fn write_records<'a>(records: impl Iterator<Item = Vec<&'a str>>) -> String {
    let mut writer = csv::WriterBuilder::new().from_writer(Vec::new());
    for r in records {
        // Writing to a `Vec` cannot fail, and every record has the header's width.
        let _ = writer.write_record(&r);
    }
    let bytes = writer.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
}

/// The CSV of a sweep's rows.
pub fn csv(header: &[String], rows: &[Row], study: &Study) -> String {
    let bodies: Vec<Vec<String>> = rows.iter().map(|r| fields(r, header.len(), study)).collect();
    write_records(
        std::iter::once(header.iter().map(String::as_str).collect())
            .chain(bodies.iter().map(|b| b.iter().map(String::as_str).collect())),
    )
}

/// Why shards cannot be merged.
#[derive(Debug, Clone, PartialEq)]
pub enum MergeError {
    /// No file given.
    NoFiles,
    /// A file is not CSV, or is empty.
    Unreadable {
        /// The file.
        file: String,
        /// Why.
        reason: String,
    },
    /// A file's first column is not `variant`.
    NotASweep {
        /// The file.
        file: String,
    },
    /// Two files' headers differ.
    Header {
        /// The file that differs.
        file: String,
        /// The first file, whose header the others must have.
        first: String,
        /// The first column that differs (from 1), and what each has there.
        column: usize,
        /// The first file's column.
        expected: String,
        /// This file's column.
        found: String,
    },
    /// A row's variant is not a whole number, or its width is not the header's.
    Row {
        /// The file.
        file: String,
        /// The line (from 1).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A variant appears twice.
    Duplicate {
        /// The variant.
        variant: usize,
        /// Where it appears first.
        first: String,
        /// And again.
        second: String,
    },
    /// Two files are of different studies (another model, plan, seed, size, overrides or
    /// motion), or of another size.
    Study {
        /// The file that differs.
        file: String,
        /// Its line.
        line: usize,
        /// The first file.
        first: String,
        /// What differs.
        what: &'static str,
        /// The first file's value.
        expected: String,
        /// This file's.
        found: String,
    },
    /// Variants are missing.
    Missing {
        /// The first few missing.
        variants: Vec<usize>,
        /// How many in all.
        count: usize,
        /// The rows found.
        found: usize,
    },
}

impl fmt::Display for MergeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MergeError::NoFiles => write!(f, "there are no shards to merge"),
            MergeError::Unreadable { file, reason } => write!(f, "`{file}` is not a sweep's CSV: {reason}"),
            MergeError::NotASweep { file } => {
                write!(f, "`{file}` is not a sweep's CSV: its first column is not `variant`")
            }
            MergeError::Header { file, first, column, expected, found } => write!(
                f,
                "`{file}` is from another study than `{first}`: column {column} is `{found}`, not `{expected}`"
            ),
            MergeError::Row { file, line, reason } => write!(f, "`{file}` line {line}: {reason}"),
            MergeError::Study { file, line, first, what, expected, found } => write!(
                f,
                "`{file}` line {line} is from another study than `{first}`: its {what} is `{found}`, not `{expected}` (the model, the plan, the seed, the overrides or the motion differ)"
            ),
            MergeError::Duplicate { variant, first, second } => {
                write!(
                    f,
                    "variant {variant} is in both `{first}` and `{second}`: a shard was given twice, or shards of different splits were mixed"
                )
            }
            MergeError::Missing { variants, count, found } => {
                let list: Vec<String> = variants.iter().map(|v| v.to_string()).collect();
                let more = if *count > variants.len() { ", ..." } else { "" };
                let (s, are) = if *count == 1 { ("", "is") } else { ("s", "are") };
                write!(
                    f,
                    "{count} variant{s} of the study {are} missing (found {found} rows): {}{more}; a shard was left out",
                    list.join(", ")
                )
            }
        }
    }
}

impl MergeError {
    /// A problem every CSV reader finds (a row of another width, text that is not CSV), as
    /// a merge reports it: a row's with its line, the file's otherwise.
    fn from_csv(error: CsvError) -> MergeError {
        match error.line {
            Some(line) => {
                MergeError::Row { file: error.file, line: line as usize, reason: error.problem.to_string() }
            }
            None => MergeError::Unreadable { file: error.file, reason: error.problem.to_string() },
        }
    }
}

/// A file's header and rows, checked.
struct Parsed {
    header: Vec<String>,
    /// (variant, line, fields).
    rows: Vec<(usize, usize, Vec<String>)>,
    /// The study's fingerprint and size, from the first row (`None` without rows).
    study: Option<(String, usize, usize)>,
}

/// What a column of a sweep's CSV holds.
#[derive(Clone, Copy, PartialEq)]
enum Column {
    Variant,
    /// A varied parameter's value: always a number.
    Parameter,
    /// A measure: a number, empty when the row has an error.
    Measure,
    /// An event count: a whole number, empty when the row has an error.
    Count,
    Error,
    Study,
    Variants,
}

fn columns(header: &[String]) -> Vec<Column> {
    let measure = |h: &str| {
        h.contains(".max [")
            || h.contains(".rms [")
            || h.ends_with(".damage")
            || h.ends_with(".life [duty cycles]")
    };
    let count = |h: &str| EVENT_KINDS.iter().any(|k| h.ends_with(&format!(".{}", k.name())));
    let mut in_parameters = true;
    header
        .iter()
        .enumerate()
        .map(|(i, h)| match h.as_str() {
            _ if i == 0 => Column::Variant,
            "error" => Column::Error,
            "study" => Column::Study,
            "variants" => Column::Variants,
            h if count(h) => {
                in_parameters = false;
                Column::Count
            }
            h if measure(h) => {
                in_parameters = false;
                Column::Measure
            }
            _ if in_parameters => Column::Parameter,
            _ => Column::Measure,
        })
        .collect()
}

fn parse(name: &str, text: &str) -> Result<Parsed, MergeError> {
    let unreadable = |reason: String| MergeError::Unreadable { file: name.to_string(), reason };
    let mut table = match Table::open(text.as_bytes(), name) {
        Ok(table) => table,
        Err(CsvError { problem: CsvProblem::MissingHeader, .. }) => {
            return Err(unreadable("it is empty".into()));
        }
        Err(error) => return Err(MergeError::from_csv(error)),
    };
    let header: Vec<String> = table.headers().iter().map(|h| h.text.clone()).collect();
    if header.iter().all(String::is_empty) {
        return Err(unreadable("it is empty".into()));
    }
    if header[0] != "variant" {
        return Err(MergeError::NotASweep { file: name.to_string() });
    }
    let n = header.len();
    if n < 4 || header[n - 3..] != ["error", "study", "variants"] {
        return Err(unreadable(
            "its last columns are not `error`, `study` and `variants` (a file of an older stow, or edited)"
                .into(),
        ));
    }
    let kinds = columns(&header);
    let mut rows = Vec::new();
    let mut study: Option<(String, usize, usize)> = None;
    while let Some(row) = table.next_row().map_err(MergeError::from_csv)? {
        let line = row.line as usize;
        let record: Vec<&str> = row.cells().collect();
        let row_error = |reason: String| MergeError::Row { file: name.to_string(), line, reason };
        let total: usize = record[n - 1]
            .parse()
            .map_err(|_| row_error(format!("the study size `{}` is not a whole number", &record[n - 1])))?;
        let variant: usize = record[0]
            .parse()
            .map_err(|_| row_error(format!("the variant `{}` is not a whole number", &record[0])))?;
        if variant >= total {
            return Err(row_error(format!("variant {variant} is outside the study of {total} variants")));
        }
        match &study {
            None => study = Some((record[n - 2].to_string(), total, line)),
            Some((fingerprint, size, _)) => {
                let (what, expected, found) = if record[n - 2] != *fingerprint {
                    ("fingerprint", fingerprint.clone(), record[n - 2].to_string())
                } else if total != *size {
                    ("size", size.to_string(), total.to_string())
                } else {
                    ("", String::new(), String::new())
                };
                if !what.is_empty() {
                    return Err(MergeError::Study {
                        file: name.to_string(),
                        line,
                        first: name.to_string(),
                        what,
                        expected,
                        found,
                    });
                }
            }
        }
        let failed = !record[n - 3].is_empty();
        for (c, (cell, kind)) in record.iter().zip(&kinds).enumerate() {
            let column = &header[c];
            let check = match kind {
                Column::Parameter => cell.parse::<f64>().is_ok_and(|v| !v.is_nan()),
                Column::Measure if failed => cell.is_empty(),
                Column::Measure => cell.parse::<f64>().is_ok(),
                Column::Count if failed => cell.is_empty(),
                Column::Count => cell.parse::<u64>().is_ok(),
                _ => true,
            };
            if !check {
                let expected = match (kind, failed) {
                    (Column::Parameter, _) => "a number",
                    (_, true) => "empty (the row has an error)",
                    (Column::Count, false) => "a whole number of events",
                    _ => "a number",
                };
                return Err(row_error(format!("the cell `{cell}` of `{column}` must be {expected}")));
            }
        }
        rows.push((variant, line, record.iter().map(|cell| cell.to_string()).collect()));
    }
    Ok(Parsed { header, rows, study })
}

/// Merges shards (`(name, text)`, the name for messages) into one CSV in variant order;
/// returns it with its number of variants.
pub fn merge(files: &[(String, String)]) -> Result<(String, usize), MergeError> {
    let Some((first_name, _)) = files.first() else { return Err(MergeError::NoFiles) };
    let mut header: Option<Vec<String>> = None;
    // The first shard with rows sets the study: (file, fingerprint, size).
    let mut study: Option<(String, String, usize)> = None;
    // (variant, file index, fields).
    let mut all: Vec<(usize, usize, Vec<String>)> = Vec::new();
    for (file_index, (name, text)) in files.iter().enumerate() {
        let parsed = parse(name, text)?;
        match &header {
            None => header = Some(parsed.header),
            Some(h) if *h != parsed.header => {
                let column = h
                    .iter()
                    .zip(&parsed.header)
                    .position(|(a, b)| a != b)
                    .unwrap_or(h.len().min(parsed.header.len()));
                return Err(MergeError::Header {
                    file: name.clone(),
                    first: first_name.clone(),
                    column: column + 1,
                    expected: h.get(column).cloned().unwrap_or_else(|| "(the end)".into()),
                    found: parsed.header.get(column).cloned().unwrap_or_else(|| "(the end)".into()),
                });
            }
            Some(_) => {}
        }
        if let Some((fingerprint, size, line)) = parsed.study {
            match &study {
                None => study = Some((name.clone(), fingerprint, size)),
                Some((first, f, n)) if *f != fingerprint || *n != size => {
                    let (what, expected, found) = if *f != fingerprint {
                        ("fingerprint", f.clone(), fingerprint)
                    } else {
                        ("size", n.to_string(), size.to_string())
                    };
                    return Err(MergeError::Study {
                        file: name.clone(),
                        line,
                        first: first.clone(),
                        what,
                        expected,
                        found,
                    });
                }
                Some(_) => {}
            }
        }
        all.extend(parsed.rows.into_iter().map(|(v, _, f)| (v, file_index, f)));
    }
    // A stable sort by variant keeps file order among duplicates, for the message.
    all.sort_by_key(|(v, _, _)| *v);
    for pair in all.windows(2) {
        if pair[0].0 == pair[1].0 {
            return Err(MergeError::Duplicate {
                variant: pair[0].0,
                first: files[pair[0].1].0.clone(),
                second: files[pair[1].1].0.clone(),
            });
        }
    }
    // Every variant of the study, 0 .. size: the rows are distinct and below the size, so
    // they are all there exactly when there are `size` of them.
    let size = study.as_ref().map_or(0, |(_, _, n)| *n);
    if all.len() != size {
        /// Missing variants named in the message.
        const LISTED: usize = 10;
        let mut missing = Vec::new();
        let mut next = 0;
        for v in all.iter().map(|(v, _, _)| *v).chain(std::iter::once(size)) {
            missing.extend((next..v).take(LISTED.saturating_sub(missing.len())));
            next = v + 1;
        }
        return Err(MergeError::Missing { count: size - all.len(), variants: missing, found: all.len() });
    }
    let header = header.unwrap_or_default();
    let text = write_records(
        std::iter::once(header.iter().map(String::as_str).collect())
            .chain(all.iter().map(|(_, _, f)| f.iter().map(String::as_str).collect())),
    );
    Ok((text, all.len()))
}

/// The probability of failure of each fatigue case in a sweep's CSV (`BLOCK.CASE` and its
/// proportion), from the `.damage` columns; failed variants (empty fields) are not counted.
pub fn reliability(name: &str, text: &str) -> Result<Vec<(String, Proportion)>, MergeError> {
    let parsed = parse(name, text)?;
    Ok(parsed
        .header
        .iter()
        .enumerate()
        .filter_map(|(c, h)| h.strip_suffix(".damage").map(|case| (c, case)))
        .map(|(c, case)| {
            let damages = parsed.rows.iter().map(|(_, _, f)| f[c].parse::<f64>().unwrap_or(f64::NAN));
            (case.to_string(), failure_probability(damages))
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::sweep::Measures;

    fn study() -> (Vec<String>, Vec<Row>) {
        let header: Vec<String> = [
            "variant",
            "k [N/m]",
            "f.max [N]",
            "f.rms [N]",
            "c.touchdown",
            "c.lift_off",
            "b.x.damage",
            "b.x.life [duty cycles]",
            "error",
            "study",
            "variants",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let rows = (0..7)
            .map(|v| Row {
                variant: v,
                values: vec![1000.0 + v as f64 * 0.1],
                outcome: if v == 3 {
                    Err("the state `bag.lower.q` became infinite, at t = 1.5 s".into())
                } else {
                    let damage = v as f64 / 4.0;
                    Ok(Measures {
                        outputs: vec![(v as f64, 0.5)],
                        events: vec![v, v],
                        fatigue: vec![(damage, Some(1.0 / damage))],
                    })
                },
            })
            .collect();
        (header, rows)
    }

    fn of(rows: &[Row]) -> Study {
        Study { fingerprint: "0123456789abcdef".into(), variants: rows.len() }
    }

    fn shards(header: &[String], rows: &[Row], count: usize) -> Vec<(String, String)> {
        (1..=count)
            .map(|n| {
                let mine: Vec<Row> = rows.iter().filter(|r| r.variant % count == n - 1).cloned().collect();
                (format!("shard{n}.csv"), csv(header, &mine, &of(rows)))
            })
            .collect()
    }

    #[test]
    fn rows_are_written_whole_and_failed_rows_keep_the_width() {
        let (header, rows) = study();
        let text = csv(&header, &rows, &of(&rows));
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], header.join(","));
        assert_eq!(lines[1], "0,1000,0,0.5,0,0,0,inf,,0123456789abcdef,7");
        assert_eq!(lines[3], "2,1000.2,2,0.5,2,2,0.5,2,,0123456789abcdef,7");
        // The message has a comma, so it is quoted.
        assert_eq!(
            lines[4],
            "3,1000.3,,,,,,,\"the state `bag.lower.q` became infinite, at t = 1.5 s\",0123456789abcdef,7"
        );
        assert_eq!(lines.len(), 8);
    }

    #[test]
    fn merged_shards_equal_the_whole() {
        let (header, rows) = study();
        let whole = csv(&header, &rows, &of(&rows));
        for count in 1..=9 {
            let mut parts = shards(&header, &rows, count);
            assert_eq!(merge(&parts).unwrap(), (whole.clone(), rows.len()), "{count} shards");
            parts.reverse();
            assert_eq!(merge(&parts).unwrap(), (whole.clone(), rows.len()), "{count} shards, reversed");
        }
    }

    #[test]
    fn merge_refuses_missing_duplicate_and_foreign_shards() {
        let (header, rows) = study();
        let mut parts = shards(&header, &rows, 3);
        let second = parts.remove(1);
        assert_eq!(
            merge(&parts).unwrap_err(),
            MergeError::Missing { variants: vec![1, 4], count: 2, found: 5 }
        );
        parts.push(second.clone());
        parts.push(("again.csv".into(), second.1.clone()));
        assert!(matches!(merge(&parts).unwrap_err(), MergeError::Duplicate { variant: 1, .. }));
        let mut other = header.clone();
        other[1] = "c [N*s/m]".into();
        let foreign = ("other.csv".to_string(), csv(&other, &rows[..1], &of(&rows)));
        let parts = vec![shards(&header, &rows, 1).remove(0), foreign];
        assert_eq!(
            merge(&parts).unwrap_err(),
            MergeError::Header {
                file: "other.csv".into(),
                first: "shard1.csv".into(),
                column: 2,
                expected: "k [N/m]".into(),
                found: "c [N*s/m]".into()
            }
        );
        assert_eq!(merge(&[]).unwrap_err(), MergeError::NoFiles);
        let not_sweep = vec![("x.csv".to_string(), "t [s],f [N]\n0,1\n".to_string())];
        assert_eq!(merge(&not_sweep).unwrap_err(), MergeError::NotASweep { file: "x.csv".into() });
        let head = "variant,a [m],error,study,variants\n";
        let bad_row = vec![("x.csv".to_string(), format!("{head}first,1,,f,2\n"))];
        assert!(matches!(merge(&bad_row).unwrap_err(), MergeError::Row { line: 2, .. }));
        let short_row = vec![("x.csv".to_string(), format!("{head}0\n"))];
        assert!(matches!(merge(&short_row).unwrap_err(), MergeError::Row { line: 2, .. }));
        let empty = vec![("x.csv".to_string(), String::new())];
        assert!(matches!(merge(&empty).unwrap_err(), MergeError::Unreadable { .. }));
        let old = vec![("x.csv".to_string(), "variant,a [m],error\n0,1,\n".to_string())];
        assert!(matches!(merge(&old).unwrap_err(), MergeError::Unreadable { .. }));
    }

    /// The last shard left out, shards of two studies, corrupted variant numbers and cells.
    #[test]
    fn merge_refuses_a_missing_last_shard_other_studies_and_bad_cells() {
        let (header, rows) = study();
        let mut parts = shards(&header, &rows, 4);
        parts.pop();
        // Shard 4 holds variant 3 only: a gap at the end of the numbering.
        assert_eq!(merge(&parts).unwrap_err(), MergeError::Missing { variants: vec![3], count: 1, found: 6 });
        let mut parts = shards(&header, &rows, 2);
        let other = Study { fingerprint: "fedcba9876543210".into(), variants: rows.len() };
        let odd: Vec<Row> = rows.iter().filter(|r| r.variant % 2 == 1).cloned().collect();
        parts[1] = ("other.csv".into(), csv(&header, &odd, &other));
        assert!(matches!(merge(&parts).unwrap_err(), MergeError::Study { what: "fingerprint", .. }));
        let bigger = Study { fingerprint: "0123456789abcdef".into(), variants: 9 };
        parts[1] = ("other.csv".into(), csv(&header, &odd, &bigger));
        assert!(matches!(merge(&parts).unwrap_err(), MergeError::Study { what: "size", .. }));
        let whole = csv(&header, &rows, &of(&rows));
        let corrupt = |from: &str, to: &str| {
            let text = whole.replacen(from, to, 1);
            assert_ne!(text, whole, "{from}");
            merge(&[("x.csv".to_string(), text)]).unwrap_err()
        };
        assert!(matches!(corrupt("\n1,", "\n99999999999999,"), MergeError::Row { .. }));
        assert!(matches!(corrupt("\n1,", "\n18446744073709551616,"), MergeError::Row { .. }));
        assert!(matches!(corrupt("1000.1", "abc"), MergeError::Row { .. }));
        assert!(matches!(corrupt("1000.1", "NaN"), MergeError::Row { .. }));
        assert!(matches!(corrupt("1,1000.1,1,0.5,1,1,", "1,1000.1,1,0.5,1.5,1,"), MergeError::Row { .. }));
        assert!(matches!(corrupt("1,1000.1,1,0.5", "1,1000.1,,0.5"), MergeError::Row { .. }));
        assert!(matches!(corrupt("3,1000.3,,", "3,1000.3,1,"), MergeError::Row { .. }));
    }

    proptest::proptest! {
        /// Any number of variants split into any number of shards, given in any order,
        /// merges back into the unsharded file.
        #[test]
        fn any_split_merges_back(
            n in 0usize..40,
            count in 1usize..8,
            rotate in 0usize..8,
            damages in proptest::collection::vec(0.0f64..3.0, 40),
        ) {
            let (header, _) = study();
            let rows: Vec<Row> = (0..n)
                .map(|v| Row {
                    variant: v,
                    values: vec![damages[v] * 1e5],
                    outcome: Ok(Measures { outputs: vec![(damages[v], 1.0)], events: vec![v, v], fatigue: vec![(damages[v], Some(1.0 / damages[v]))] }),
                })
                .collect();
            let whole = csv(&header, &rows, &of(&rows));
            let mut parts = shards(&header, &rows, count);
            parts.rotate_left(rotate % count);
            proptest::prop_assert_eq!(merge(&parts).unwrap(), (whole, n));
        }
    }

    #[test]
    fn reliability_counts_damage_columns() {
        let (header, rows) = study();
        let r = reliability("s.csv", &csv(&header, &rows, &of(&rows))).unwrap();
        assert_eq!(r.len(), 1);
        assert_eq!(r[0].0, "b.x");
        // Damages 0, 0.25, 0.5, (failed), 1, 1.25, 1.5: 3 of 6 reach 1.
        assert_eq!((r[0].1.count, r[0].1.trials), (3, 6));
    }
}
