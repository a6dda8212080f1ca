//! Reading hull motion from CSV text: the common part of every layout.
//!
//! [`read_motion`] takes any `impl Read` (a `&[u8]` works) plus a display name for
//! messages, parses it with the `csv` crate, converts the layout's columns to the nine
//! canonical channels (see [`Layout`]), and then applies the [`ReadOptions`] in this order:
//! window, spike detection (on the rows inside the window, against the file's own
//! values), scale, repeat. It returns either a complete [`MotionRead`] or the first
//! [`DataError`]; nothing half-done.
//!
//! Text rules for every layout: a header row is required; column names are matched
//! exactly after trimming surrounding whitespace (a UTF-8 byte-order mark is ignored);
//! columns the layout does not read are ignored, in any order; every row must have as many
//! cells as the header (blank lines are skipped); the cells the layout reads must be finite
//! numbers in Rust's float syntax (`1.5`, `-2e-3`, surrounding whitespace allowed). Lines
//! are numbered as a text editor shows them, the header being line 1.
//!
//! [`read_motion`] reads its input to the end first; [`read_motion_bytes`] takes text
//! already in memory. The columns, the two-thread parse and their errors are in
//! `columns.rs`; the header row, the cells' number syntax and the line numbers are every
//! CSV reader's (`data::csv`).
//!
//! This file does not open files (the caller does, and raises
//! [`DataError::MissingFile`]), and it does not know the physics of a layout; the layout
//! files ([`super::canonical`], [`super::imu`], [`super::kinematics`]) do.

use std::io::Read;

use super::canonical::CanonicalLayout;
use super::columns::ParsedColumns;
use super::error::DataError;
use super::imu::ImuLayout;
use super::kinematics::KinematicsLayout;
use super::spikes::{SpikeWarning, find_spikes};
use super::table::{Channels, MotionTable};
use crate::data::csv::{LineCounter, line_of_record};

/// A column to read: its header name and the factor that converts its unit to SI.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnSpec {
    /// Header name, matched exactly.
    pub name: String,
    /// SI value = cell value × `scale` (for example `0.017453292519943295` for deg/s,
    /// `9.80665` for g_n, `0.001` for ms). A negative factor flips an axis.
    pub scale: f64,
}

impl ColumnSpec {
    /// A column already in SI units.
    pub fn new(name: &str) -> Self {
        ColumnSpec { name: name.to_string(), scale: 1.0 }
    }

    /// A column whose values are multiplied by `scale` to give SI units.
    pub fn scaled(name: &str, scale: f64) -> Self {
        ColumnSpec { name: name.to_string(), scale }
    }
}

/// Which columns an input has and how they map to the canonical channels.
#[derive(Debug, Clone, PartialEq)]
pub enum Layout {
    /// `t,fx,fy,fz,wx,wy,wz[,alpha_x,alpha_y,alpha_z]` in SI units, already canonical
    /// (see [`super::canonical`]).
    Canonical(CanonicalLayout),
    /// An IMU log: time, gyro, accelerometer (see [`super::imu`]).
    Imu(ImuLayout),
    /// Multibody kinematics: inertial acceleration, attitude, body rates (see
    /// [`super::kinematics`]).
    Kinematics(KinematicsLayout),
}

impl Default for Layout {
    /// The canonical layout as `stow course` writes it.
    fn default() -> Self {
        Layout::Canonical(CanonicalLayout::default())
    }
}

/// What to do with the motion after conversion; the default keeps it as read.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadOptions {
    /// Window start, s (file time after unit scaling); `None` = the first sample.
    pub from: Option<f64>,
    /// Window end, s; `None` = the last sample.
    pub to: Option<f64>,
    /// Number of back-to-back copies (see [`MotionTable::repeat`]), at least 1.
    pub repeat: usize,
    /// Severity factor (see [`MotionTable::scale`]), finite and at least 0.
    pub scale: f64,
    /// Spike threshold in robust standard deviations (see [`super::spikes`]);
    /// `None` turns spike detection off.
    pub spike_threshold: Option<f64>,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            from: None,
            to: None,
            repeat: 1,
            scale: 1.0,
            spike_threshold: Some(super::spikes::DEFAULT_SPIKE_THRESHOLD),
        }
    }
}

/// The result of reading: the motion and any spike warnings (sorted by line, then column).
#[derive(Debug, Clone, PartialEq)]
pub struct MotionRead {
    /// The canonical motion after window, scale and repeat.
    pub table: MotionTable,
    /// Samples that look like spikes; reading does not fail because of them.
    pub spikes: Vec<SpikeWarning>,
}

/// Reads `input` (named `name` in messages) in the given layout, see the module docs.
/// The input is read to its end first; [`read_motion_bytes`] avoids that copy for data
/// already in memory.
pub fn read_motion<R: Read>(
    mut input: R,
    name: &str,
    layout: &Layout,
    options: &ReadOptions,
) -> Result<MotionRead, DataError> {
    validate_options(name, options)?;
    let mut bytes = Vec::new();
    input
        .read_to_end(&mut bytes)
        .map_err(|error| DataError::Unreadable { name: name.to_string(), reason: error.to_string() })?;
    read_motion_bytes(&bytes, name, layout, options)
}

/// Reads CSV text already in memory (named `name` in messages) in the given layout.
pub fn read_motion_bytes(
    bytes: &[u8],
    name: &str,
    layout: &Layout,
    options: &ReadOptions,
) -> Result<MotionRead, DataError> {
    validate_options(name, options)?;
    let converted = match layout {
        Layout::Canonical(canonical) => super::canonical::convert(bytes, name, canonical)?,
        Layout::Imu(imu) => super::imu::convert(bytes, name, imu)?,
        Layout::Kinematics(kinematics) => super::kinematics::convert(bytes, name, kinematics)?,
    };
    finish(converted, bytes, name, options)
}

fn validate_options(name: &str, options: &ReadOptions) -> Result<(), DataError> {
    let invalid = |option: &str, value: String, requirement: &'static str| {
        Err(DataError::InvalidOption {
            name: name.to_string(),
            option: option.to_string(),
            value,
            requirement,
        })
    };
    if let Some(from) = options.from
        && !from.is_finite()
    {
        return invalid("from", from.to_string(), "a finite time in seconds");
    }
    if let Some(to) = options.to
        && !to.is_finite()
    {
        return invalid("to", to.to_string(), "a finite time in seconds");
    }
    if let (Some(from), Some(to)) = (options.from, options.to)
        && to <= from
    {
        return invalid("to", to.to_string(), "after `from`");
    }
    if options.repeat == 0 {
        return invalid("repeat", "0".to_string(), "at least 1");
    }
    if !options.scale.is_finite() || options.scale < 0.0 {
        return invalid("scale", options.scale.to_string(), "a finite number of at least 0");
    }
    if let Some(threshold) = options.spike_threshold
        && (!threshold.is_finite() || threshold <= 0.0)
    {
        return invalid("spike_threshold", threshold.to_string(), "a positive finite number");
    }
    Ok(())
}

/// A layout's conversion result: canonical samples plus the parsed columns they came from
/// (for line numbers and spike detection).
pub(crate) struct Converted {
    pub times: Vec<f64>,
    pub rows: Vec<Channels>,
    pub parsed: ParsedColumns,
}

fn finish(
    converted: Converted,
    bytes: &[u8],
    name: &str,
    options: &ReadOptions,
) -> Result<MotionRead, DataError> {
    let Converted { times, rows, parsed } = converted;
    let mut table = MotionTable::new(times, rows).map_err(|error| match error {
        DataError::TableNotFinite { index, channel } => DataError::DerivedNotFinite {
            name: name.to_string(),
            line: line_of_record(bytes, parsed.record_offsets[index]),
            channel,
        },
        other => other,
    })?;
    let start = table.start_time();
    let end = table.end_time();
    let from = options.from.unwrap_or(start);
    let to = options.to.unwrap_or(end);
    if from < start || to > end || from >= to {
        return Err(DataError::WindowOutsideData { name: name.to_string(), from, to, start, end });
    }
    // The rows inside the window, for spike detection, found before the table changes.
    let times = table.times();
    let first_row = times.partition_point(|&time| time < from);
    let end_row = times.partition_point(|&time| time <= to);
    if options.from.is_some() || options.to.is_some() {
        table = table.window(from, to)?;
    }
    let mut spikes = Vec::new();
    if let Some(threshold) = options.spike_threshold {
        // (row, column index, column, value, deviation), then lines in one pass by row.
        let mut found = Vec::new();
        for column in parsed.columns.iter().skip(1).flatten() {
            let values = &column.values[first_row..end_row];
            for spike in find_spikes(values, threshold) {
                found.push((first_row + spike.index, column, spike));
            }
        }
        found.sort_by_key(|(row, column, _)| (*row, column.index));
        let mut line_counter = LineCounter::new(bytes);
        for (row, column, spike) in found {
            spikes.push(SpikeWarning {
                line: line_counter.line_of_record_at(parsed.record_offsets[row]),
                column: column.name.clone(),
                column_index: column.index,
                value: column.values[row],
                deviation: spike.deviation,
            });
        }
    }
    if options.scale != 1.0 {
        table = table.scale(options.scale)?;
    }
    if options.repeat > 1 {
        table = table.repeat(options.repeat)?;
    }
    Ok(MotionRead { table, spikes })
}
