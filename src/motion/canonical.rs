//! The canonical CSV layout: the nine channels as they are stored.
//!
//! Columns (names fixed, SI units, hull axes x forward, y left, z up):
//! `t` (s), `fx fy fz` (specific force at the centre of mass, m/s², `(0, 0, +g)` at
//! rest), `wx wy wz` (angular velocity, rad/s), and optionally `alpha_x alpha_y alpha_z`
//! (angular acceleration, rad/s²). The `alpha` columns come as all three or none; when
//! absent, `α` is derived from `ω` as [`super::derivative`] describes. This is the layout
//! [`super::writer::write_canonical`] writes, and reading it back is bit-identical.
//!
//! Column names and unit factors may be given (a table in g, in deg/s), and the point the
//! specific force was measured at, which is then moved to the centre of mass.
//!
//! This file only maps columns to channels; parsing and its errors live in
//! [`super::reader`].

use super::columns::{ColumnRequest, parse_columns};
use super::derivative::differentiate;
use super::error::DataError;
use super::mount::specific_force_at_point;
use super::reader::{ColumnSpec, Converted};
use super::table::{CHANNEL_COUNT, CHANNEL_NAMES};

/// Name of the canonical time column.
pub const TIME_COLUMN: &str = "t";

/// Column names, unit factors and measuring point of a canonical table. The default reads
/// the layout as [`super::writer::write_canonical`] writes it: the names above, SI units,
/// measured at the centre of mass.
#[derive(Debug, Clone, PartialEq)]
pub struct CanonicalLayout {
    /// The time column (default `t`, s).
    pub time: ColumnSpec,
    /// The nine channels in the order of [`CHANNEL_NAMES`] (the last three optional as a
    /// group).
    pub channels: [ColumnSpec; CHANNEL_COUNT],
    /// Where the specific force was measured, relative to the centre of mass, hull axes, m;
    /// it is moved to the centre of mass as an IMU's is (see [`super::imu`]).
    pub position: [f64; 3],
}

impl Default for CanonicalLayout {
    fn default() -> Self {
        CanonicalLayout {
            time: ColumnSpec::new(TIME_COLUMN),
            channels: CHANNEL_NAMES.map(ColumnSpec::new),
            position: [0.0; 3],
        }
    }
}

pub(crate) fn convert(bytes: &[u8], name: &str, layout: &CanonicalLayout) -> Result<Converted, DataError> {
    if layout.position.iter().any(|value| !value.is_finite()) {
        return Err(DataError::InvalidOption {
            name: name.to_string(),
            option: "offset".to_string(),
            value: format!("{:?}", layout.position),
            requirement: "finite in every component",
        });
    }
    let specs: Vec<&ColumnSpec> = std::iter::once(&layout.time).chain(&layout.channels).collect();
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
        return Err(DataError::MissingColumn {
            name: name.to_string(),
            column: specs[missing].name.clone(),
            hint: Some("the `alpha` columns come as all three or none".into()),
        });
    }
    let times = parsed.times();
    let channels = if present == 3 { 9 } else { 6 };
    let columns: Vec<_> = (1..=channels).map(|slot| parsed.required(slot)).collect();
    // `si` multiplies by the unit factor, exactly 1 for SI columns: a table written by
    // `write_canonical` reads back to the bit.
    let mut rows: Vec<[f64; CHANNEL_COUNT]> = (0..times.len())
        .map(|row| {
            let mut values = [0.0; CHANNEL_COUNT];
            for (value, column) in values.iter_mut().zip(&columns) {
                *value = column.si(row);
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
    move_to_centre_of_mass(&mut rows, layout.position);
    Ok(Converted { times, rows, parsed })
}

/// Moves a specific force measured at `position` (relative to the centre of mass) to the
/// centre of mass: `f_cg = f − α × r − ω × (ω × r)`, the law of [`super::imu`]. Nothing
/// changes for the centre of mass itself.
pub(crate) fn move_to_centre_of_mass(rows: &mut [[f64; CHANNEL_COUNT]], position: [f64; 3]) {
    if position == [0.0; 3] {
        return;
    }
    for row in rows {
        let omega = [row[3], row[4], row[5]];
        let alpha = [row[6], row[7], row[8]];
        let transport = specific_force_at_point([0.0; 3], omega, alpha, position);
        for axis in 0..3 {
            row[axis] -= transport[axis];
        }
    }
}
