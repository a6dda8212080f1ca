//! The canonical CSV layout: the nine channels as they are stored.
//!
//! Columns (names fixed, SI units, hull axes x forward, y left, z up):
//! `t` (s), `fx fy fz` (specific force at the centre of mass, m/s², `(0, 0, +g)` at
//! rest), `wx wy wz` (angular velocity, rad/s), and optionally `alpha_x alpha_y alpha_z`
//! (angular acceleration, rad/s²). The `alpha` columns come as all three or none; when
//! absent, `α` is derived from `ω` as [`super::derivative`] describes. This is the layout
//! [`super::writer::write_canonical`] writes, and reading it back is bit-identical.
//!
//! This file only maps columns to channels; parsing and its errors live in
//! [`super::reader`].

use super::columns::{ColumnRequest, parse_columns};
use super::derivative::differentiate;
use super::error::DataError;
use super::reader::{ColumnSpec, Converted};
use super::table::{CHANNEL_COUNT, CHANNEL_NAMES};

/// Name of the canonical time column.
pub const TIME_COLUMN: &str = "t";

pub(crate) fn convert(bytes: &[u8], name: &str) -> Result<Converted, DataError> {
    let specs: Vec<ColumnSpec> =
        std::iter::once(TIME_COLUMN).chain(CHANNEL_NAMES).map(ColumnSpec::new).collect();
    // Time and the six required channels; the three alpha columns are optional here and
    // checked as a group below.
    let requests: Vec<ColumnRequest<'_>> =
        specs.iter().enumerate().map(|(slot, spec)| ColumnRequest { spec, required: slot <= 6 }).collect();
    let parsed = parse_columns(bytes, name, &requests)?;
    let alpha_slots = 7..=9;
    let present = alpha_slots.clone().filter(|&slot| parsed.columns[slot].is_some()).count();
    if present != 0 && present != 3 {
        let missing = alpha_slots
            .clone()
            .find(|&slot| parsed.columns[slot].is_none())
            .expect("some but not all alpha columns are present");
        return Err(DataError::MissingColumn { name: name.to_string(), column: specs[missing].name.clone() });
    }
    let times = parsed.times();
    let channels = if present == 3 { 9 } else { 6 };
    let columns: Vec<&[f64]> = (1..=channels).map(|slot| parsed.required(slot).values.as_slice()).collect();
    // Canonical columns are SI already (unit factor 1), so the values are used as written.
    let mut rows: Vec<[f64; CHANNEL_COUNT]> = (0..times.len())
        .map(|row| {
            let mut values = [0.0; CHANNEL_COUNT];
            for (value, column) in values.iter_mut().zip(&columns) {
                *value = column[row];
            }
            values
        })
        .collect();
    if present == 0 {
        let rates: Vec<[f64; 3]> = rows.iter().map(|row| [row[3], row[4], row[5]]).collect();
        for (row, alpha) in rows.iter_mut().zip(differentiate(&times, &rates)) {
            row[6..9].copy_from_slice(&alpha);
        }
    }
    Ok(Converted { times, rows, parsed })
}
