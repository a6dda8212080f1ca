//! Reading one numeric column of a CSV file (for `stow rainflow`), with errors that name the
//! file, the line and the column.

use std::path::Path;

/// The values of the column `name` of the CSV file at `path` (header row required).
pub fn read_column(path: &Path, name: &str) -> Result<Vec<f64>, String> {
    let bytes = super::fs::read_file(path).map_err(|e| format!("cannot read `{}`: {e:?}", path.display()))?;
    parse_column(&bytes, &path.display().to_string(), name)
}

/// Parses the column `name` of CSV text; `file` names it in messages.
pub fn parse_column(bytes: &[u8], file: &str, name: &str) -> Result<Vec<f64>, String> {
    let mut reader = csv::ReaderBuilder::new().has_headers(true).flexible(false).from_reader(bytes);
    let headers = reader.headers().map_err(|e| format!("{file}: line 1: {e}"))?.clone();
    let matches: Vec<usize> =
        headers.iter().enumerate().filter(|(_, h)| h.trim() == name).map(|(i, _)| i).collect();
    let index = match matches.as_slice() {
        [i] => *i,
        [] => {
            let names: Vec<&str> = headers.iter().map(str::trim).collect();
            return Err(format!(
                "{file}: line 1: there is no column `{name}`; the columns are {}",
                names.join(", ")
            ));
        }
        [_, second, ..] => {
            return Err(format!("{file}: line 1, column {}: the column `{name}` appears twice", second + 1));
        }
    };
    let mut values = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            format!("{file}: line {line}: {e}")
        })?;
        let line = record.position().map_or(0, |p| p.line());
        let cell = record.get(index).unwrap_or("").trim();
        let value: f64 = cell.parse().map_err(|_| {
            format!("{file}: line {line}, column {} (`{name}`): `{cell}` is not a number", index + 1)
        })?;
        if !value.is_finite() {
            return Err(format!(
                "{file}: line {line}, column {} (`{name}`): `{cell}` is not a finite number",
                index + 1
            ));
        }
        values.push(value);
    }
    if values.is_empty() {
        return Err(format!("{file}: the column `{name}` has no values"));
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
            "a.csv: line 3, column 2 (`s`): `x` is not a number"
        );
        assert!(parse_column(text, "a.csv", "q").unwrap_err().contains("no column `q`"));
        assert_eq!(parse_column(b"t,s\n0,1\n1,2\n", "a.csv", "s").unwrap(), vec![1.0, 2.0]);
        assert!(parse_column(b"t,s\n0,inf\n", "a.csv", "s").unwrap_err().contains("not a finite number"));
    }
}
