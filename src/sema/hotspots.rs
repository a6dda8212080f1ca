//! The unit-stress table of a fatigue block's `hotspots = table("file.csv")`: one row per
//! location, a `location` column with its name, and one column per unit stress headed
//! `NAME [UNIT]`. Values are returned in SI with their dimension; errors name the line and
//! the column. The header split, the units (the language's, `data::csv::unit_factor`), the
//! line numbers and the cells are every CSV reader's (`data::csv`).

use crate::data::csv::{CsvError, CsvProblem, Table, unit_factor};
use crate::units::Dim;

/// One location's unit stresses.
#[derive(Debug, Clone, PartialEq)]
pub struct HotspotRow {
    /// The location's name.
    pub location: String,
    /// Each column: its name, its value in SI, its dimension.
    pub values: Vec<(String, f64, Dim)>,
}

/// Parses the table. `file` names it in messages; the message leaves the file out (the
/// caller's diagnostic names it).
pub fn parse(bytes: &[u8], file: &str) -> Result<Vec<HotspotRow>, String> {
    read(bytes, file).map_err(|error| error.located().to_string())
}

/// Parses the table, with the error typed.
pub fn read(bytes: &[u8], file: &str) -> Result<Vec<HotspotRow>, CsvError> {
    let mut table = Table::open(bytes, file)?;
    let content = |message: String| CsvProblem::Content(message);
    let mut columns: Vec<(String, f64, Dim)> = Vec::with_capacity(table.headers().len());
    for (i, header) in table.headers().iter().enumerate() {
        if i == 0 {
            if header.text != "location" {
                let message = format!("the first column must be `location`, not `{}`", header.text);
                return Err(table.header_error(0, content(message)));
            }
            continue;
        }
        let name = header.name.as_str();
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            let message = format!("`{}` is not a column name such as `load [MPa/N]`", header.text);
            return Err(table.header_error(i, content(message)));
        }
        if columns.iter().any(|(n, _, _)| n == name) {
            let message = format!("the column `{name}` appears twice");
            return Err(table.header_error(i, content(message)));
        }
        let (factor, dim) = unit_factor(header.unit.as_deref().unwrap_or(""))
            .map_err(|reason| table.header_error(i, CsvProblem::HeaderUnit(reason)))?;
        columns.push((name.to_string(), factor, dim));
    }
    if columns.is_empty() {
        let message = "the table has no unit-stress column beside `location`".to_string();
        return Err(CsvError::at_line(file, table.header_line(), content(message)));
    }
    let mut rows: Vec<HotspotRow> = Vec::new();
    while let Some(row) = table.next_row()? {
        let location = row.cell(0).trim().to_string();
        if location.is_empty() {
            return Err(row.error(0, content("the location has no name".into())));
        }
        if rows.iter().any(|r| r.location == location) {
            return Err(row.error(0, content(format!("the location `{location}` appears twice"))));
        }
        let mut values = Vec::with_capacity(columns.len());
        for (i, (name, factor, dim)) in columns.iter().enumerate() {
            values.push((name.clone(), row.number(i + 1)? * factor, *dim));
        }
        rows.push(HotspotRow { location, values });
    }
    if rows.is_empty() {
        return Err(CsvError::in_file(file, content(format!("the table `{file}` has no locations"))));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_of_unit_stresses_reads_in_si() {
        let text = b"location,load [MPa/N],gload [MPa]\nbolt_hole,0.105,42\nweld,0.05,60\n";
        let rows = parse(text, "u.csv").unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[1].location, "weld");
        let (name, value, dim) = &rows[0].values[0];
        assert_eq!((name.as_str(), *value), ("load", 0.105e6));
        assert_eq!(*dim, Dim { length: -2, mass: 0, time: 0 });
        assert_eq!(rows[1].values[1].1, 60e6);
    }

    #[test]
    fn bad_tables_name_the_line_and_the_column() {
        assert!(parse(b"where,load [MPa/N]\nx,1\n", "u.csv").unwrap_err().contains("must be `location`"));
        assert!(
            parse(b"location,load [furlongs]\nx,1\n", "u.csv")
                .unwrap_err()
                .contains("`furlongs` is not a unit")
        );
        let e = parse(b"location,load [MPa/N]\nx,1\ny,z\n", "u.csv").unwrap_err();
        assert_eq!(e, "line 3, column 2 (`load [MPa/N]`): `z` is not a number");
        assert!(parse(b"location,load [MPa/N]\nx,1\nx,2\n", "u.csv").unwrap_err().contains("appears twice"));
        assert!(parse(b"location,load [MPa/N]\n", "u.csv").unwrap_err().contains("no locations"));
    }
}
