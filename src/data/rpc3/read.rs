//! Reading an RPC III time history: the header's layout checked against the bytes, then the
//! data decoded channel by channel.
//!
//! Keywords the reader needs: `CHANNELS`, `DELTA_T`, `PTS_PER_FRAME`, `PTS_PER_GROUP`,
//! `FRAMES`, and per channel `DESC.CHAN_n` (and `SCALE.CHAN_n` for short integers). Read when
//! present: `FILE_TYPE` (must be `TIME_HISTORY`), `DATA_TYPE` (default `SHORT_INTEGER`),
//! `HALF_FRAMES` (must be 0), `PARTITIONS` (must be 1), `SAMPLES` (the number of points, at
//! most `FRAMES × PTS_PER_FRAME`), `UNITS.CHAN_n`. Everything else (`DATE`, `TIME_TYPE`,
//! `INT_FULL_SCALE`, `BYPASS_FILTER`, limits, maps) is kept in [`Rpc3::keywords`] and not
//! interpreted. Bytes after the data (some writers fill the last 512-byte block) are ignored.
//!
//! Every size is checked with checked arithmetic and against the file's length before
//! anything is allocated from it, so the memory used is bounded by a small multiple of the
//! input's length.

use super::header::{Header, KEYWORD_BYTES, Record, field_text, parse_header};
use super::{
    LARGEST_INT16_SCALE, MAX_CHANNELS, MAX_POINTS_PER_CHANNEL, Rpc3, Rpc3Channel, Rpc3Encoding, Rpc3Error,
};

/// Whether `bytes` starts like an RPC III file: its first keyword is `FORMAT`.
pub fn looks_like_rpc3(bytes: &[u8]) -> bool {
    bytes.get(..KEYWORD_BYTES).is_some_and(|field| field_text(field).eq_ignore_ascii_case("FORMAT"))
}

/// Reads an RPC III time-history file, see the docs of `stow::data::rpc3` for what is read and
/// what is refused.
pub fn read(bytes: &[u8]) -> Result<Rpc3, Rpc3Error> {
    let header = parse_header(bytes)?;
    let layout = Layout::from_header(&header, bytes.len())?;
    let channels = decode(bytes, &layout)?;
    let keywords =
        header.records.iter().map(|record| (record.keyword.clone(), record.value.clone())).collect();
    Ok(Rpc3 { delta_t: layout.delta_t, channels, keywords })
}

/// Byte order of the data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ByteOrder {
    Little,
    Big,
}

/// What a channel needs besides the layout: its name, unit and scale.
#[derive(Debug, Clone, PartialEq)]
struct ChannelHeader {
    name: String,
    unit: String,
    /// Engineering units per integer count (1 for floats, which are not scaled).
    scale: f64,
}

/// Where the values are, checked against the file's length: every index below stays inside
/// the data once `from_header` has returned.
#[derive(Debug, Clone, PartialEq)]
struct Layout {
    delta_t: f64,
    byte_order: ByteOrder,
    encoding: Rpc3Encoding,
    channels: Vec<ChannelHeader>,
    pts_per_group: usize,
    groups: usize,
    /// Points per channel returned (`SAMPLES`, or `FRAMES × PTS_PER_FRAME`).
    points: usize,
    data_offset: usize,
}

/// Per-channel keywords; one of these for channel 0 or beyond `CHANNELS` is an error.
const CHANNEL_KEYWORD_PREFIXES: [&str; 6] =
    ["DESC.CHAN_", "UNITS.CHAN_", "SCALE.CHAN_", "LOWER_LIMIT.CHAN_", "UPPER_LIMIT.CHAN_", "MAP.CHAN_"];

impl Layout {
    fn from_header(header: &Header, file_length: usize) -> Result<Layout, Rpc3Error> {
        let format = header.require("FORMAT")?;
        let byte_order = match format.value.to_ascii_uppercase().as_str() {
            "BINARY" | "BINARY_IEEE_LITTLE_END" => ByteOrder::Little,
            "BINARY_IEEE_BIG_END" => ByteOrder::Big,
            _ => {
                return Err(format.unsupported("BINARY, BINARY_IEEE_LITTLE_END or BINARY_IEEE_BIG_END files"));
            }
        };
        if let Some(file_type) = header.find("FILE_TYPE")?
            && !file_type.value.eq_ignore_ascii_case("TIME_HISTORY")
        {
            return Err(file_type.unsupported("TIME_HISTORY files only"));
        }
        let encoding = match header.find("DATA_TYPE")? {
            None => Rpc3Encoding::Int16,
            Some(record) => match record.value.to_ascii_uppercase().as_str() {
                "SHORT_INTEGER" => Rpc3Encoding::Int16,
                "FLOATING_POINT" => Rpc3Encoding::Float32,
                _ => return Err(record.unsupported("SHORT_INTEGER or FLOATING_POINT data")),
            },
        };
        if let Some(record) = header.find("HALF_FRAMES")?
            && record.whole_number()? != 0
        {
            return Err(record.unsupported("files without half frames (HALF_FRAMES = 0)"));
        }
        if let Some(record) = header.find("PARTITIONS")?
            && record.whole_number()? != 1
        {
            return Err(record.unsupported("files of one partition (PARTITIONS = 1)"));
        }

        let channels_record = header.require("CHANNELS")?;
        let channel_count = channels_record.whole_number()?;
        if channel_count == 0 {
            return Err(channels_record.out_of_range("at least 1"));
        }
        if channel_count > MAX_CHANNELS {
            return Err(channels_record.too_large(channel_count, MAX_CHANNELS, "MAX_CHANNELS"));
        }
        let delta_t_record = header.require("DELTA_T")?;
        let delta_t = delta_t_record.number()?;
        if delta_t <= 0.0 {
            return Err(delta_t_record.out_of_range("a positive number of seconds"));
        }
        let frame_record = header.require("PTS_PER_FRAME")?;
        let pts_per_frame = points_keyword(frame_record)?;
        let group_record = header.require("PTS_PER_GROUP")?;
        let pts_per_group = points_keyword(group_record)?;
        if pts_per_group % pts_per_frame != 0 {
            return Err(
                group_record.out_of_range(&format!("a whole multiple of PTS_PER_FRAME = {pts_per_frame}"))
            );
        }
        let frames_record = header.require("FRAMES")?;
        let frames = frames_record.whole_number()?;
        let largest_frames = MAX_POINTS_PER_CHANNEL / pts_per_frame;
        if frames > largest_frames {
            return Err(frames_record.too_large(
                frames,
                largest_frames,
                "MAX_POINTS_PER_CHANNEL / PTS_PER_FRAME",
            ));
        }
        // Both factors are bounded above, so these cannot overflow.
        let stored_points = frames * pts_per_frame;
        let points = match header.find("SAMPLES")? {
            None => stored_points,
            Some(record) => {
                let samples = record.whole_number()?;
                if samples > stored_points {
                    return Err(record.out_of_range(&format!(
                        "at most FRAMES × PTS_PER_FRAME = {frames} × {pts_per_frame} = {stored_points}"
                    )));
                }
                samples
            }
        };
        let frames_per_group = pts_per_group / pts_per_frame;
        let groups = frames.div_ceil(frames_per_group);

        check_channel_keywords(header, channel_count, channels_record)?;
        let channels = (1..=channel_count)
            .map(|number| channel_header(header, number, channel_count, channels_record, encoding))
            .collect::<Result<Vec<_>, _>>()?;

        let value_bytes = value_bytes(encoding) as u64;
        // groups × points a group ≤ 2 × 2³¹ and channels ≤ 2¹⁰: no overflow, but checked anyway.
        let expected_bytes = groups
            .checked_mul(channel_count)
            .and_then(|product| product.checked_mul(pts_per_group))
            .and_then(|product| product.checked_mul(value_bytes))
            .unwrap_or(u64::MAX);
        let data_offset = header.data_offset;
        let found_bytes = file_length.saturating_sub(data_offset) as u64;
        if found_bytes < expected_bytes {
            return Err(Rpc3Error::TruncatedData {
                data_offset,
                expected_bytes,
                found_bytes,
                layout: format!(
                    "{} × {} × {} × {}",
                    counted(groups, "group"),
                    counted(channel_count, "channel"),
                    counted(pts_per_group, "point"),
                    counted(value_bytes, "byte")
                ),
            });
        }
        // All of these are at most `expected_bytes`, which fits the file's length, a usize.
        let as_usize = |value: u64| usize::try_from(value).unwrap_or(usize::MAX);
        Ok(Layout {
            delta_t,
            byte_order,
            encoding,
            channels,
            pts_per_group: as_usize(pts_per_group),
            groups: as_usize(groups),
            points: as_usize(points),
            data_offset,
        })
    }
}

/// `1 group`, `3 groups`.
fn counted(count: u64, noun: &str) -> String {
    if count == 1 { format!("1 {noun}") } else { format!("{count} {noun}s") }
}

/// A positive number of points, at most [`MAX_POINTS_PER_CHANNEL`].
fn points_keyword(record: &Record) -> Result<u64, Rpc3Error> {
    let points = record.whole_number()?;
    if points == 0 {
        return Err(record.out_of_range("at least 1"));
    }
    if points > MAX_POINTS_PER_CHANNEL {
        return Err(record.too_large(points, MAX_POINTS_PER_CHANNEL, "MAX_POINTS_PER_CHANNEL"));
    }
    Ok(points)
}

/// Bytes of one stored value.
fn value_bytes(encoding: Rpc3Encoding) -> usize {
    match encoding {
        Rpc3Encoding::Int16 => 2,
        Rpc3Encoding::Float32 => 4,
    }
}

/// The channel number of a per-channel keyword (`DESC.CHAN_12` → 12), if it is one. A number
/// too large for `u64` is returned as `u64::MAX`, which is beyond any channel count.
fn channel_number(keyword: &str) -> Option<u64> {
    let upper = keyword.to_ascii_uppercase();
    let digits = CHANNEL_KEYWORD_PREFIXES.iter().find_map(|prefix| upper.strip_prefix(prefix))?;
    if digits.is_empty() || !digits.bytes().all(|byte| byte.is_ascii_digit()) {
        return None;
    }
    Some(digits.parse().unwrap_or(u64::MAX))
}

/// A per-channel keyword for a channel outside `1..=CHANNELS` means `CHANNELS` is wrong.
fn check_channel_keywords(header: &Header, channels: u64, channels_record: &Record) -> Result<(), Rpc3Error> {
    for record in &header.records {
        if let Some(number) = channel_number(&record.keyword)
            && (number == 0 || number > channels)
        {
            return Err(Rpc3Error::ChannelKeywordBeyondCount {
                channels,
                channels_offset: channels_record.offset,
                keyword: record.keyword.clone(),
                offset: record.offset,
            });
        }
    }
    Ok(())
}

fn channel_header(
    header: &Header,
    number: u64,
    channels: u64,
    channels_record: &Record,
    encoding: Rpc3Encoding,
) -> Result<ChannelHeader, Rpc3Error> {
    let missing = |keyword: String| Rpc3Error::MissingChannelKeyword {
        channels,
        channels_offset: channels_record.offset,
        keyword,
    };
    let name_keyword = format!("DESC.CHAN_{number}");
    let name = header.find(&name_keyword)?.ok_or_else(|| missing(name_keyword.clone()))?.value.clone();
    let unit =
        header.find(&format!("UNITS.CHAN_{number}"))?.map(|record| record.value.clone()).unwrap_or_default();
    let scale = match encoding {
        Rpc3Encoding::Float32 => 1.0,
        Rpc3Encoding::Int16 => {
            let scale_keyword = format!("SCALE.CHAN_{number}");
            let record = header.find(&scale_keyword)?.ok_or_else(|| missing(scale_keyword.clone()))?;
            let scale = record.number()?;
            if scale.abs() > LARGEST_INT16_SCALE {
                return Err(
                    record.out_of_range("at most 5.4e303 in magnitude, so that every scaled value is finite")
                );
            }
            scale
        }
    };
    Ok(ChannelHeader { name, unit, scale })
}

/// Decodes every channel's points, group by group.
fn decode(bytes: &[u8], layout: &Layout) -> Result<Vec<Rpc3Channel>, Rpc3Error> {
    let size = value_bytes(layout.encoding);
    let group_values = layout.pts_per_group;
    let mut channels: Vec<Rpc3Channel> = layout
        .channels
        .iter()
        .map(|channel| Rpc3Channel {
            name: channel.name.clone(),
            unit: channel.unit.clone(),
            values: Vec::with_capacity(layout.points),
        })
        .collect();
    let channel_count = channels.len();
    // `from_header` checked that all groups lie inside `bytes`; a failed `get` below would
    // mean a bug, and is reported as truncated data rather than a panic.
    let truncated = || Rpc3Error::TruncatedData {
        data_offset: layout.data_offset,
        expected_bytes: u64::MAX,
        found_bytes: bytes.len().saturating_sub(layout.data_offset) as u64,
        layout: "an inconsistent layout".to_string(),
    };
    for group in 0..layout.groups {
        let first_point = group * group_values;
        if first_point >= layout.points {
            // The rest is padding of the last group.
            break;
        }
        let take = group_values.min(layout.points - first_point);
        for (channel_index, channel) in channels.iter_mut().enumerate() {
            let start = layout.data_offset + ((group * channel_count + channel_index) * group_values) * size;
            let block = bytes.get(start..start + take * size).ok_or_else(truncated)?;
            let scale = layout.channels.get(channel_index).map_or(1.0, |header| header.scale);
            for (point, raw) in block.chunks_exact(size).enumerate() {
                let value = decode_value(raw, layout.encoding, layout.byte_order, scale);
                if !value.is_finite() {
                    return Err(Rpc3Error::NonFiniteData {
                        channel: channel.name.clone(),
                        index: first_point + point,
                        offset: start + point * size,
                    });
                }
                channel.values.push(value);
            }
        }
    }
    Ok(channels)
}

/// One value from its 2 or 4 bytes; a slice of the wrong length (impossible from
/// `chunks_exact`) decodes as NaN, which the caller reports.
fn decode_value(raw: &[u8], encoding: Rpc3Encoding, byte_order: ByteOrder, scale: f64) -> f64 {
    match encoding {
        Rpc3Encoding::Int16 => {
            let Ok(pair) = <[u8; 2]>::try_from(raw) else { return f64::NAN };
            let count = match byte_order {
                ByteOrder::Little => i16::from_le_bytes(pair),
                ByteOrder::Big => i16::from_be_bytes(pair),
            };
            f64::from(count) * scale
        }
        Rpc3Encoding::Float32 => {
            let Ok(quad) = <[u8; 4]>::try_from(raw) else { return f64::NAN };
            let value = match byte_order {
                ByteOrder::Little => f32::from_le_bytes(quad),
                ByteOrder::Big => f32::from_be_bytes(quad),
            };
            f64::from(value)
        }
    }
}
