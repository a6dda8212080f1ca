//! Writing an RPC III time history that other tools read.
//!
//! The file: `FORMAT = BINARY_IEEE_LITTLE_END`, `FILE_TYPE = TIME_HISTORY`, `TIME_TYPE =
//! RESPONSE`, [`WRITTEN_PTS_PER_FRAME`] points a frame and [`WRITTEN_PTS_PER_GROUP`] a group,
//! `FRAMES` rounded up to whole frames and `SAMPLES` the exact number of points (read by
//! `rpc3-file` and by stow's reader; other readers ignore a keyword they do not know, as
//! MTS's description allows). The last group is padded with each channel's last value.
//! Every channel carries `DESC`, `UNITS`, `SCALE`, `LOWER_LIMIT`, `UPPER_LIMIT` (the data's
//! extremes) and `MAP` keywords, since some readers refuse a channel without one of them.
//! Short integers are scaled so that the channel's largest magnitude is [`INT_FULL_SCALE`]
//! counts. Numbers are written in the shortest form that reads back to the same `f64`, with
//! a decimal point and a two-digit exponent (`1.0E-03`), which Python's, C's and FORTRAN's
//! number readers all take. No `DATE` is written, so the same data give the same bytes.
//!
//! Everything is checked before the first byte is written, so [`write_to`] fails either
//! before writing or only if its sink does. This file does not open files: [`write`] returns
//! the bytes and [`write_to`] streams them into any `impl Write`, one channel's group at a
//! time, without a second copy of the data.

use std::io::Write;

use super::header::{BLOCK_BYTES, KEYWORD_BYTES, RECORDS_PER_BLOCK, VALUE_BYTES};
use super::{
    INT_FULL_SCALE, LARGEST_INT16_SCALE, MAX_CHANNELS, MAX_POINTS_PER_CHANNEL, MAX_TEXT_BYTES, Rpc3Encoding,
    Rpc3Error, WRITTEN_PTS_PER_FRAME, WRITTEN_PTS_PER_GROUP,
};

/// Writes `channels` (name, unit, values in engineering units, all of one length) sampled
/// every `delta_t` seconds as an RPC III file, and returns its bytes.
pub fn write(
    delta_t: f64,
    channels: &[(&str, &str, &[f64])],
    encoding: Rpc3Encoding,
) -> Result<Vec<u8>, Rpc3Error> {
    let plan = Plan::new(delta_t, channels, encoding)?;
    let mut bytes = Vec::with_capacity(plan.file_length());
    plan.emit(&mut bytes)?;
    Ok(bytes)
}

/// Like [`write`], but streams the file into `sink` (wrap a file in a `BufWriter`).
pub fn write_to<W: Write>(
    sink: W,
    delta_t: f64,
    channels: &[(&str, &str, &[f64])],
    encoding: Rpc3Encoding,
) -> Result<(), Rpc3Error> {
    Plan::new(delta_t, channels, encoding)?.emit(sink)
}

/// The sampling interval of `times` for an RPC III file, which has no time channel: the
/// times must start at 0 and be uniform, each within 10⁻⁹ of the interval from its place on
/// the grid. `None` when they are not (or there are fewer than two).
pub fn uniform_interval(times: &[f64]) -> Option<f64> {
    let (&first, &last) = (times.first()?, times.last()?);
    if times.len() < 2 || first != 0.0 {
        return None;
    }
    let delta_t = last / (times.len() - 1) as f64;
    let uniform = times.iter().enumerate().all(|(i, &t)| (t - i as f64 * delta_t).abs() <= 1e-9 * delta_t);
    (delta_t > 0.0 && uniform).then_some(delta_t)
}

/// Records `records` writes before the per-channel ones.
pub(super) const GENERAL_RECORDS: usize = 20;
/// Records `records` writes for each channel.
pub(super) const RECORDS_PER_CHANNEL: usize = 6;

/// A checked channel: its data and what its header records say.
struct PlannedChannel<'a> {
    name: &'a str,
    unit: &'a str,
    values: &'a [f64],
    /// Engineering units per count (1 for floats).
    scale: f64,
    lower: f64,
    upper: f64,
}

/// Everything about the file, checked, before anything is written.
struct Plan<'a> {
    delta_t: f64,
    encoding: Rpc3Encoding,
    channels: Vec<PlannedChannel<'a>>,
    points: usize,
    frames: usize,
    groups: usize,
}

impl<'a> Plan<'a> {
    fn new(
        delta_t: f64,
        channels: &[(&'a str, &'a str, &'a [f64])],
        encoding: Rpc3Encoding,
    ) -> Result<Self, Rpc3Error> {
        if !(delta_t.is_finite() && delta_t > 0.0) {
            return Err(Rpc3Error::InvalidDeltaT { delta_t });
        }
        let Some(&(first_name, _, first_values)) = channels.first() else {
            return Err(Rpc3Error::NoChannels);
        };
        if channels.len() as u64 > MAX_CHANNELS {
            return Err(Rpc3Error::TooManyChannels { count: channels.len() });
        }
        let points = first_values.len();
        if let Some(&(name, _, values)) = channels.iter().find(|(_, _, values)| values.len() != points) {
            return Err(Rpc3Error::UnequalLengths {
                first_name: first_name.to_string(),
                first_length: points,
                name: name.to_string(),
                length: values.len(),
            });
        }
        if points == 0 {
            return Err(Rpc3Error::NoPoints);
        }
        if points as u64 > MAX_POINTS_PER_CHANNEL {
            return Err(Rpc3Error::TooManyPoints { count: points });
        }
        let planned = channels
            .iter()
            .map(|&(name, unit, values)| plan_channel(name, unit, values, encoding))
            .collect::<Result<Vec<_>, _>>()?;
        let frames = points.div_ceil(WRITTEN_PTS_PER_FRAME);
        let groups = points.div_ceil(WRITTEN_PTS_PER_GROUP);
        Ok(Plan { delta_t, encoding, channels: planned, points, frames, groups })
    }

    fn value_bytes(&self) -> usize {
        match self.encoding {
            Rpc3Encoding::Int16 => 2,
            Rpc3Encoding::Float32 => 4,
        }
    }

    /// The header records, the three fixed ones first.
    fn records(&self) -> Vec<(String, String)> {
        let data_type = match self.encoding {
            Rpc3Encoding::Int16 => "SHORT_INTEGER",
            Rpc3Encoding::Float32 => "FLOATING_POINT",
        };
        let channel_count = self.channels.len().to_string();
        let mut records: Vec<(String, String)> = [
            ("FORMAT", "BINARY_IEEE_LITTLE_END".to_string()),
            // Filled in below, once the number of records is known.
            ("NUM_HEADER_BLOCKS", String::new()),
            ("NUM_PARAMS", String::new()),
            ("FILE_TYPE", "TIME_HISTORY".to_string()),
            ("TIME_TYPE", "RESPONSE".to_string()),
            ("DATA_TYPE", data_type.to_string()),
            ("DELTA_T", format_number(self.delta_t)),
            ("CHANNELS", channel_count.clone()),
            ("PTS_PER_FRAME", WRITTEN_PTS_PER_FRAME.to_string()),
            ("PTS_PER_GROUP", WRITTEN_PTS_PER_GROUP.to_string()),
            ("FRAMES", self.frames.to_string()),
            ("SAMPLES", self.points.to_string()),
            ("HALF_FRAMES", "0".to_string()),
            ("REPEATS", "1".to_string()),
            ("BYPASS_FILTER", "0".to_string()),
            ("INT_FULL_SCALE", INT_FULL_SCALE.to_string()),
            ("PARTITIONS", "1".to_string()),
            ("PART.CHAN_1", "1".to_string()),
            ("PART.NCHAN_1", channel_count),
            ("OPERATION", "stow".to_string()),
        ]
        .into_iter()
        .map(|(keyword, value)| (keyword.to_string(), value))
        .collect();
        for (index, channel) in self.channels.iter().enumerate() {
            let number = index + 1;
            records.push((format!("DESC.CHAN_{number}"), channel.name.to_string()));
            records.push((format!("UNITS.CHAN_{number}"), channel.unit.to_string()));
            records.push((format!("SCALE.CHAN_{number}"), format_number(channel.scale)));
            records.push((format!("LOWER_LIMIT.CHAN_{number}"), format_number(channel.lower)));
            records.push((format!("UPPER_LIMIT.CHAN_{number}"), format_number(channel.upper)));
            records.push((format!("MAP.CHAN_{number}"), number.to_string()));
        }
        let count = records.len();
        if let Some(record) = records.get_mut(1) {
            record.1 = count.div_ceil(RECORDS_PER_BLOCK).to_string();
        }
        if let Some(record) = records.get_mut(2) {
            record.1 = count.to_string();
        }
        records
    }

    fn header_blocks(&self) -> usize {
        (GENERAL_RECORDS + RECORDS_PER_CHANNEL * self.channels.len()).div_ceil(RECORDS_PER_BLOCK)
    }

    fn file_length(&self) -> usize {
        self.header_blocks() * BLOCK_BYTES
            + self.groups * self.channels.len() * WRITTEN_PTS_PER_GROUP * self.value_bytes()
    }

    fn emit<W: Write>(&self, mut sink: W) -> Result<(), Rpc3Error> {
        let unwritable = |error: std::io::Error| Rpc3Error::Unwritable { reason: error.to_string() };
        let records = self.records();
        let mut header = Vec::with_capacity(records.len().div_ceil(RECORDS_PER_BLOCK) * BLOCK_BYTES);
        for (keyword, value) in &records {
            push_field(&mut header, keyword, KEYWORD_BYTES);
            push_field(&mut header, value, VALUE_BYTES);
        }
        // Unused records of the last block are all NULs.
        header.resize(header.len().div_ceil(BLOCK_BYTES) * BLOCK_BYTES, 0);
        sink.write_all(&header).map_err(unwritable)?;

        let size = self.value_bytes();
        let mut block = Vec::with_capacity(WRITTEN_PTS_PER_GROUP * size);
        for group in 0..self.groups {
            let first_point = group * WRITTEN_PTS_PER_GROUP;
            for channel in &self.channels {
                block.clear();
                let padding = channel.values.last().copied().unwrap_or(0.0);
                let stored = channel.values.iter().skip(first_point).take(WRITTEN_PTS_PER_GROUP);
                let padded = stored.copied().chain(std::iter::repeat(padding)).take(WRITTEN_PTS_PER_GROUP);
                match self.encoding {
                    Rpc3Encoding::Float32 => {
                        // Checked finite in f32 by `plan_channel`.
                        padded.for_each(|value| block.extend_from_slice(&(value as f32).to_le_bytes()));
                    }
                    Rpc3Encoding::Int16 => {
                        let full_scale = f64::from(INT_FULL_SCALE);
                        padded.for_each(|value| {
                            // `as` saturates; the clamp only catches rounding at full scale.
                            let count = (value / channel.scale).round().clamp(-full_scale, full_scale) as i16;
                            block.extend_from_slice(&count.to_le_bytes());
                        });
                    }
                }
                sink.write_all(&block).map_err(unwritable)?;
            }
        }
        sink.flush().map_err(unwritable)
    }
}

/// Checks one channel and works out its scale and extremes.
fn plan_channel<'a>(
    name: &'a str,
    unit: &'a str,
    values: &'a [f64],
    encoding: Rpc3Encoding,
) -> Result<PlannedChannel<'a>, Rpc3Error> {
    check_text(name, name, "name")?;
    check_text(name, unit, "unit")?;
    let mut lower = f64::INFINITY;
    let mut upper = f64::NEG_INFINITY;
    for (index, &value) in values.iter().enumerate() {
        if !value.is_finite() {
            return Err(Rpc3Error::NonFiniteValue { channel: name.to_string(), index, value });
        }
        if encoding == Rpc3Encoding::Float32 && !(value as f32).is_finite() {
            return Err(Rpc3Error::NotRepresentable { channel: name.to_string(), index, value });
        }
        lower = lower.min(value);
        upper = upper.max(value);
    }
    let scale = match encoding {
        Rpc3Encoding::Float32 => 1.0,
        Rpc3Encoding::Int16 => {
            let largest = lower.abs().max(upper.abs());
            let scale = largest / f64::from(INT_FULL_SCALE);
            if largest == 0.0 {
                // An all-zero channel: any scale gives zero counts; 1 is what others write.
                1.0
            } else if !scale.is_normal() {
                // A subnormal scale has too few bits to put the largest value at full scale.
                return Err(Rpc3Error::TooSmallForInt16 { channel: name.to_string(), largest });
            } else if scale > LARGEST_INT16_SCALE {
                // Readers (this one too) refuse a scale whose product with a count overflows.
                return Err(Rpc3Error::TooLargeForInt16 { channel: name.to_string(), largest });
            } else {
                scale
            }
        }
    };
    Ok(PlannedChannel { name, unit, values, scale, lower, upper })
}

/// A name or unit must fit a header value and read back as written.
fn check_text(channel: &str, text: &str, field: &'static str) -> Result<(), Rpc3Error> {
    let reason = if text.chars().any(|character| u32::from(character) > 0xFF) {
        Some("it has a character outside Latin-1, and RPC III headers hold 8-bit text")
    } else if text.chars().count() > MAX_TEXT_BYTES {
        Some("it is longer than 95 characters (a header value holds 96 bytes with its NUL terminator)")
    } else if text.chars().any(char::is_control) {
        Some("it holds a control character (a NUL, tab or line break)")
    } else if text.trim() != text {
        Some("it starts or ends with white space, which readers remove")
    } else {
        None
    };
    match reason {
        Some(reason) => Err(Rpc3Error::InvalidText { channel: channel.to_string(), field, reason }),
        None => Ok(()),
    }
}

/// Appends `text` as a field of `width` bytes: Latin-1, NUL-padded (checked to fit).
fn push_field(bytes: &mut Vec<u8>, text: &str, width: usize) {
    let start = bytes.len();
    // Every character is Latin-1 (checked), so it is one byte.
    bytes.extend(
        text.chars().take(width - 1).map(|character| u8::try_from(u32::from(character)).unwrap_or(b'?')),
    );
    bytes.resize(start + width, 0);
}

/// The shortest text that reads back to exactly `value`, in the form `1.0E-03`.
pub(super) fn format_number(value: f64) -> String {
    crate::data::number::format_number(value, &crate::data::number::NumberFormat::Fortran)
}
