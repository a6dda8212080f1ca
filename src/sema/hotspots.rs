//! The unit-stress table of a fatigue block's `hotspots = table("file.csv")`: one row per
//! location, a `location` column with its name, and one column per unit stress headed
//! `NAME [UNIT]`. Values are returned in SI with their dimension; errors name the line and
//! the column.

use super::units::Dim;

/// One location's unit stresses.
#[derive(Debug, Clone, PartialEq)]
pub struct HotspotRow {
    /// The location's name.
    pub location: String,
    /// Each column: its name, its value in SI, its dimension.
    pub values: Vec<(String, f64, Dim)>,
}

/// Parses the table. `file` names it in messages.
pub fn parse(bytes: &[u8], file: &str) -> Result<Vec<HotspotRow>, String> {
    let mut reader = csv::ReaderBuilder::new().has_headers(true).from_reader(bytes);
    let headers = reader.headers().map_err(|e| format!("line 1: {e}"))?.clone();
    let mut columns = Vec::with_capacity(headers.len());
    for (i, h) in headers.iter().enumerate() {
        let h = h.trim();
        if i == 0 {
            if h != "location" {
                return Err(format!("line 1, column 1: the first column must be `location`, not `{h}`"));
            }
            continue;
        }
        let (name, unit) = match h.split_once('[') {
            Some((name, rest)) => (name.trim(), rest.trim_end_matches(']').trim()),
            None => (h, ""),
        };
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(format!(
                "line 1, column {}: `{h}` is not a column name such as `load [MPa/N]`",
                i + 1
            ));
        }
        if columns.iter().any(|(n, _, _)| n == name) {
            return Err(format!("line 1, column {}: the column `{name}` appears twice", i + 1));
        }
        let (factor, dim) = crate::data::csv::unit_factor(unit)
            .map_err(|m| format!("line 1, column {} (`{h}`): {m}", i + 1))?;
        columns.push((name.to_string(), factor, dim));
    }
    if columns.is_empty() {
        return Err("line 1: the table has no unit-stress column beside `location`".into());
    }
    let mut rows: Vec<HotspotRow> = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| format!("line {}: {e}", e.position().map_or(0, |p| p.line())))?;
        let line = record.position().map_or(0, |p| p.line());
        let location = record.get(0).unwrap_or("").trim().to_string();
        if location.is_empty() {
            return Err(format!("line {line}, column 1: the location has no name"));
        }
        if rows.iter().any(|r| r.location == location) {
            return Err(format!("line {line}, column 1: the location `{location}` appears twice"));
        }
        let mut values = Vec::with_capacity(columns.len());
        for (i, (name, factor, dim)) in columns.iter().enumerate() {
            let cell = record.get(i + 1).unwrap_or("").trim();
            let v: f64 = cell
                .parse()
                .map_err(|_| format!("line {line}, column {} (`{name}`): `{cell}` is not a number", i + 2))?;
            if !v.is_finite() {
                return Err(format!(
                    "line {line}, column {} (`{name}`): `{cell}` is not a finite number",
                    i + 2
                ));
            }
            values.push((name.clone(), v * factor, *dim));
        }
        rows.push(HotspotRow { location, values });
    }
    if rows.is_empty() {
        return Err(format!("the table `{file}` has no locations"));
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
        assert_eq!(e, "line 3, column 2 (`load`): `z` is not a number");
        assert!(parse(b"location,load [MPa/N]\nx,1\nx,2\n", "u.csv").unwrap_err().contains("appears twice"));
        assert!(parse(b"location,load [MPa/N]\n", "u.csv").unwrap_err().contains("no locations"));
    }
}
