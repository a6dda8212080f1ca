//! Writing a motion table in the canonical CSV layout, or as an RPC III file.
//!
//! Header `t,fx,fy,fz,wx,wy,wz,alpha_x,alpha_y,alpha_z`, one row per sample, `\n` line
//! ends. Numbers use Rust's shortest round-trip formatting: plain decimal for magnitudes in
//! `[1e-5, 1e16)` and zero, scientific (`1.5e-7`) otherwise, so reading the file back with
//! the canonical layout gives the table bit for bit (negative zero included). The numbers
//! are `data::number`'s `NumberFormat::MOTION_TABLE`.
//!
//! As RPC III ([`write_rpc3`]): one float32 channel per motion channel, named as the CSV's
//! columns, with its SI unit (`m/s^2`, `rad/s`, `rad/s^2`) and `DELTA_T` from the uniform
//! sample times (a table that does not start at 0 or is not uniform is refused: the format
//! has no time channel).
//!
//! This file does not open files: it writes to any `impl Write`. Wrap a file in a
//! `BufWriter`; the writer formats each row into one reused buffer and writes it whole.

use std::io::Write;

use super::canonical::TIME_COLUMN;
use super::error::DataError;
use super::table::{CHANNEL_NAMES, MotionTable};
use crate::data::number::{NumberFormat, write_number};

/// Writes `table` in the canonical layout, see the module docs.
pub fn write_canonical<W: Write>(table: &MotionTable, mut writer: W) -> Result<(), DataError> {
    let mut line = String::with_capacity(256);
    line.push_str(TIME_COLUMN);
    for name in CHANNEL_NAMES {
        line.push(',');
        line.push_str(name);
    }
    line.push('\n');
    write_line(&mut writer, &line)?;
    for (time, row) in table.times().iter().zip(table.rows()) {
        line.clear();
        push_number(&mut line, *time);
        for value in row {
            line.push(',');
            push_number(&mut line, *value);
        }
        line.push('\n');
        write_line(&mut writer, &line)?;
    }
    writer.flush().map_err(unwritable)
}

fn write_line<W: Write>(writer: &mut W, line: &str) -> Result<(), DataError> {
    writer.write_all(line.as_bytes()).map_err(unwritable)
}

fn unwritable(error: std::io::Error) -> DataError {
    DataError::Unwritable { reason: error.to_string() }
}

/// Appends the shortest text that parses back to exactly `value`.
fn push_number(line: &mut String, value: f64) {
    write_number(line, value, &NumberFormat::MOTION_TABLE);
}

/// The unit of each channel in the canonical layout, as an RPC III file writes it.
pub const CHANNEL_UNITS: [&str; CHANNEL_NAMES.len()] =
    ["m/s^2", "m/s^2", "m/s^2", "rad/s", "rad/s", "rad/s", "rad/s^2", "rad/s^2", "rad/s^2"];

/// Writes `table` as an RPC III time history of float32 channels, see the module docs.
pub fn write_rpc3<W: Write>(table: &MotionTable, writer: W) -> Result<(), DataError> {
    let delta_t =
        crate::data::rpc3::uniform_interval(table.times()).ok_or_else(|| DataError::Unwritable {
            reason:
                "an RPC III file needs samples from t = 0 at a uniform interval, and this table's are not"
                    .into(),
        })?;
    let columns: Vec<Vec<f64>> =
        (0..CHANNEL_NAMES.len()).map(|c| table.rows().iter().map(|row| row[c]).collect()).collect();
    let channels: Vec<(&str, &str, &[f64])> = CHANNEL_NAMES
        .iter()
        .zip(CHANNEL_UNITS)
        .zip(&columns)
        .map(|((&name, unit), values)| (name, unit, values.as_slice()))
        .collect();
    crate::data::rpc3::write_to(writer, delta_t, &channels, crate::data::rpc3::Rpc3Encoding::Float32)
        .map_err(|e| DataError::Unwritable { reason: e.to_string() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn every_finite_number_round_trips_through_its_text(value in proptest::num::f64::NORMAL
            | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO) {
            let mut text = String::new();
            push_number(&mut text, value);
            let back: f64 = text.parse().expect("formatted numbers parse");
            prop_assert_eq!(back.to_bits(), value.to_bits());
        }
    }

    #[test]
    fn short_forms_for_ordinary_and_extreme_magnitudes() {
        let mut text = String::new();
        for value in [9.80665, -0.0, 1e-7, 2.5e20, 0.001] {
            text.clear();
            push_number(&mut text, value);
            assert!(text.len() <= 8, "{text}");
        }
    }
}
