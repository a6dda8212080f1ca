//! MTS RPC III time-history files (`.rsp`, `.drv`, `.tim`): reading and writing.
//!
//! An RPC III file is a header of 128-byte records (a 32-byte keyword and a 96-byte value,
//! ASCII, each NUL-terminated or padded), four records to a 512-byte block, followed by the
//! data. The first three records are `FORMAT`, `NUM_HEADER_BLOCKS` and `NUM_PARAMS`, in that
//! order; the rest come in any order. The data starts right after the `NUM_HEADER_BLOCKS`
//! blocks and is stored in groups: for each group, for each channel, `PTS_PER_GROUP`
//! consecutive values of that channel. A group holds `PTS_PER_GROUP / PTS_PER_FRAME` frames;
//! the file holds `FRAMES` frames per channel, and the last group is padded to full length.
//! Values are 16-bit two's complement integers times `SCALE.CHAN_n` (`DATA_TYPE =
//! SHORT_INTEGER`, the default) or IEEE 754 single-precision floats (`FLOATING_POINT`).
//!
//! This follows MTS's "RPC File Formats" description and, where it is silent or loose, what
//! the independent implementations do (the Python package `rpc3-file` 1.0.0rc6 writes the
//! test fixtures of `tests/data/rpc3/`). The choices, where sources differ:
//!
//! - `FORMAT = BINARY` is little-endian, like `BINARY_IEEE_LITTLE_END` (MTS: "processed the
//!   same way"); `BINARY_IEEE_BIG_END` is read; `ASCII` is refused.
//! - The number of points per channel is `SAMPLES` when the header has it (a keyword of
//!   `rpc3-file`, not of MTS), otherwise `FRAMES × PTS_PER_FRAME`: without `SAMPLES` the
//!   padding of the last frame cannot be told from data and is returned as data.
//! - `SCALE.CHAN_n` multiplies short integers only; floating-point values are taken as they
//!   are (MTS defines the scale for the 16-bit converter value; `rpc3-file` and `pyRPC3`
//!   ignore it for floats, FEDEM applies it).
//! - `HALF_FRAMES = 1` and `PARTITIONS` other than 1 are refused: MTS does not say where the
//!   points of half frames or of several partitions lie, and no two readers agree.
//! - The writer pads the last group with the channel's last value, as `rpc3-file` does
//!   (MTS says zeros): a reader that ignores `SAMPLES` then sees a constant tail, not a
//!   false load cycle down to zero.
//!
//! Files: `header.rs` splits the header into records and parses values; `read.rs` checks
//! the header against the data and decodes it; `write.rs` writes a file.
//!
//! This module does not open files, print, or interpret channel names (which channel drives
//! what is for the caller); it reads no other RPC III file type (histograms, matrices) and
//! keeps no header keyword it does not need apart from the full list in
//! [`Rpc3::keywords`]. No input makes it panic, and no size in a header is trusted before it
//! has been checked against the bytes actually there.

mod header;
mod read;
mod write;

#[cfg(test)]
mod tests;

use std::fmt;

pub use read::{looks_like_rpc3, read};
pub use write::{uniform_interval, write, write_to};

/// Whether `path` names an RPC III file by its extension: `.rsp`, `.drv` or `.tim` (any case).
pub fn has_rpc3_extension(path: &std::path::Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| ["rsp", "drv", "tim"].iter().any(|x| e.eq_ignore_ascii_case(x)))
}

/// Most header blocks (512 bytes, four records each) the reader accepts. MTS names 256;
/// `rpc3-file` accepts 1024; this leaves room for [`MAX_CHANNELS`] channels of six keywords.
pub const MAX_HEADER_BLOCKS: u64 = 2048;

/// Most channels a file may have, for the reader and the writer (MTS names 128).
pub const MAX_CHANNELS: u64 = 1024;

/// Most points a channel may have, and most points a group may have: 2³¹, 24 days at 1 kHz.
pub const MAX_POINTS_PER_CHANNEL: u64 = 1 << 31;

/// The integer full scale of short-integer files the writer produces: a channel's largest
/// magnitude is written as ±32752 (MTS's documented default; `rpc3-file` and FEDEM use it).
pub const INT_FULL_SCALE: i16 = 32752;

/// Points per frame of the files the writer produces.
pub const WRITTEN_PTS_PER_FRAME: usize = 1024;

/// Points per group of the files the writer produces (two frames a group, as in MTS's
/// example file and in FEDEM's and nCode's output).
pub const WRITTEN_PTS_PER_GROUP: usize = 2048;

/// The largest scale factor for which every 16-bit count times the scale is finite.
const LARGEST_INT16_SCALE: f64 = f64::MAX / 32768.0;

/// Longest name or unit the writer accepts, in bytes: a header value holds 96 bytes
/// including its NUL terminator.
pub const MAX_TEXT_BYTES: usize = 95;

/// A time-history file: its sampling interval, its channels, and its whole header.
#[derive(Debug, Clone, PartialEq)]
pub struct Rpc3 {
    /// Time between consecutive points, s (`DELTA_T`).
    pub delta_t: f64,
    /// The channels in file order (`CHAN_1` first).
    pub channels: Vec<Rpc3Channel>,
    /// Every header keyword with its value, in file order, surrounding spaces removed
    /// (records with an empty keyword are left out).
    pub keywords: Vec<(String, String)>,
}

/// One channel of a time-history file.
#[derive(Debug, Clone, PartialEq)]
pub struct Rpc3Channel {
    /// The channel's description, `DESC.CHAN_n`.
    pub name: String,
    /// The channel's unit as written in `UNITS.CHAN_n` (empty when the keyword is absent).
    pub unit: String,
    /// The values in engineering units, one per point.
    pub values: Vec<f64>,
}

/// How the writer stores values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rpc3Encoding {
    /// IEEE 754 single precision (`DATA_TYPE = FLOATING_POINT`): about seven significant
    /// digits, no scale.
    Float32,
    /// 16-bit integers with a scale per channel (`DATA_TYPE = SHORT_INTEGER`), the form every
    /// RPC III program reads: the channel's largest magnitude becomes [`INT_FULL_SCALE`], so
    /// the quantisation step is that magnitude / 32752.
    Int16,
}

/// Everything that can go wrong reading or writing an RPC III file. Offsets are bytes from
/// the start of the file; a record's offset is where its keyword starts.
#[derive(Debug, Clone, PartialEq)]
pub enum Rpc3Error {
    /// The file is shorter than the three records every header starts with.
    HeaderTooShort {
        /// Length of the file, bytes.
        file_length: usize,
    },
    /// One of the first three records does not hold the keyword its position requires.
    MisplacedKeyword {
        /// Offset of the record.
        offset: usize,
        /// The keyword this position requires.
        expected: &'static str,
        /// The keyword found there.
        found: String,
    },
    /// The file ends before the header blocks `NUM_HEADER_BLOCKS` announces.
    TruncatedHeader {
        /// Length of the file, bytes.
        file_length: usize,
        /// The value of `NUM_HEADER_BLOCKS`.
        num_header_blocks: u64,
        /// Bytes those blocks need.
        needed: u64,
    },
    /// A keyword the reader needs is not in the header.
    MissingKeyword {
        /// The keyword.
        keyword: &'static str,
        /// Offset where the header's records end (`NUM_PARAMS` × 128).
        records_end: usize,
    },
    /// A keyword the reader needs appears twice with different values.
    DuplicateKeyword {
        /// The keyword.
        keyword: String,
        /// Offset of its first record.
        first_offset: usize,
        /// Its first value.
        first_value: String,
        /// Offset of the second record.
        second_offset: usize,
        /// Its second value.
        second_value: String,
    },
    /// A keyword has a value the reader does not support (`FORMAT`, `DATA_TYPE`,
    /// `FILE_TYPE`, `HALF_FRAMES`, `PARTITIONS`).
    UnsupportedValue {
        /// The keyword.
        keyword: String,
        /// Its value.
        value: String,
        /// Offset of its record.
        offset: usize,
        /// What is supported, as a phrase.
        supported: &'static str,
    },
    /// A numeric keyword's value is not a number (or not a whole number where one is needed).
    NotANumber {
        /// The keyword.
        keyword: String,
        /// Its value.
        value: String,
        /// Offset of its record.
        offset: usize,
        /// What was expected: "a whole number" or "a number".
        expected: &'static str,
    },
    /// A numeric keyword's value is a number, but not an acceptable one.
    ValueOutOfRange {
        /// The keyword.
        keyword: String,
        /// Its value.
        value: String,
        /// Offset of its record.
        offset: usize,
        /// What the value must be, as a phrase ("a positive number of seconds").
        requirement: String,
    },
    /// A size in the header is beyond one of this module's limits.
    TooLarge {
        /// The keyword.
        keyword: String,
        /// Its value.
        value: u64,
        /// Offset of its record.
        offset: usize,
        /// The limit.
        limit: u64,
        /// The name of the constant holding the limit.
        limit_name: &'static str,
    },
    /// A per-channel keyword names a channel beyond `CHANNELS` (or channel 0).
    ChannelKeywordBeyondCount {
        /// The value of `CHANNELS`.
        channels: u64,
        /// Offset of the `CHANNELS` record.
        channels_offset: usize,
        /// The per-channel keyword.
        keyword: String,
        /// Offset of its record.
        offset: usize,
    },
    /// A channel within `CHANNELS` lacks a keyword the reader needs.
    MissingChannelKeyword {
        /// The value of `CHANNELS`.
        channels: u64,
        /// Offset of the `CHANNELS` record.
        channels_offset: usize,
        /// The missing keyword.
        keyword: String,
    },
    /// The file ends before the data the header describes.
    TruncatedData {
        /// Offset where the data starts (the end of the header blocks).
        data_offset: usize,
        /// Bytes of data the header describes.
        expected_bytes: u64,
        /// Bytes after the header.
        found_bytes: u64,
        /// How the expected size comes about ("16 groups × 6 channels × 2048 points × 4 bytes").
        layout: String,
    },
    /// A floating-point value in the data is infinite or NaN.
    NonFiniteData {
        /// Name of the channel.
        channel: String,
        /// 0-based index of the point.
        index: usize,
        /// Offset of the value.
        offset: usize,
    },
    /// The writer was given no channels.
    NoChannels,
    /// The writer was given more than [`MAX_CHANNELS`] channels.
    TooManyChannels {
        /// Number of channels given.
        count: usize,
    },
    /// The writer was given channels without points.
    NoPoints,
    /// The writer was given channels of more than [`MAX_POINTS_PER_CHANNEL`] points.
    TooManyPoints {
        /// Number of points given.
        count: usize,
    },
    /// The writer was given channels of different lengths.
    UnequalLengths {
        /// Name of the first channel.
        first_name: String,
        /// Its number of points.
        first_length: usize,
        /// Name of a channel of another length.
        name: String,
        /// Its number of points.
        length: usize,
    },
    /// The writer was given a sampling interval that is not a positive finite number.
    InvalidDeltaT {
        /// The value given.
        delta_t: f64,
    },
    /// The writer was given an infinite or NaN value.
    NonFiniteValue {
        /// Name of the channel.
        channel: String,
        /// 0-based index of the point.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A finite value is too large for a 32-bit float.
    NotRepresentable {
        /// Name of the channel.
        channel: String,
        /// 0-based index of the point.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A channel's values are all so small that their 16-bit scale would be subnormal.
    TooSmallForInt16 {
        /// Name of the channel.
        channel: String,
        /// Its largest magnitude.
        largest: f64,
    },
    /// A channel's largest magnitude is so close to `f64::MAX` that its 16-bit scale would
    /// exceed what a reader can multiply by without overflow.
    TooLargeForInt16 {
        /// Name of the channel.
        channel: String,
        /// Its largest magnitude.
        largest: f64,
    },
    /// A channel name or unit cannot be stored in a header value.
    InvalidText {
        /// Name of the channel (as given).
        channel: String,
        /// `"name"` or `"unit"`.
        field: &'static str,
        /// Why, as a phrase.
        reason: &'static str,
    },
    /// The sink of [`write_to`] failed.
    Unwritable {
        /// What the sink reported.
        reason: String,
    },
}

impl fmt::Display for Rpc3Error {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Rpc3Error::HeaderTooShort { file_length } => write!(
                formatter,
                "the file has {file_length} bytes, fewer than the 384 of the three records \
                 (FORMAT, NUM_HEADER_BLOCKS, NUM_PARAMS) every RPC III header starts with"
            ),
            Rpc3Error::MisplacedKeyword { offset, expected, found } => write!(
                formatter,
                "the RPC III header record at byte {offset} must be {expected}, but it is \
                 `{}`",
                found.escape_debug()
            ),
            Rpc3Error::TruncatedHeader { file_length, num_header_blocks, needed } => write!(
                formatter,
                "the RPC III header ends at byte {file_length}, but NUM_HEADER_BLOCKS = \
                 {num_header_blocks} needs {needed} bytes"
            ),
            Rpc3Error::MissingKeyword { keyword, records_end } => write!(
                formatter,
                "the RPC III header (records up to byte {records_end}) has no {keyword}, which \
                 a time history needs"
            ),
            Rpc3Error::DuplicateKeyword {
                keyword,
                first_offset,
                first_value,
                second_offset,
                second_value,
            } => write!(
                formatter,
                "the RPC III header gives {keyword} twice with different values: `{}` at byte \
                 {first_offset} and `{}` at byte {second_offset}",
                first_value.escape_debug(),
                second_value.escape_debug()
            ),
            Rpc3Error::UnsupportedValue { keyword, value, offset, supported } => write!(
                formatter,
                "{keyword} = `{}` (header record at byte {offset}) is not supported: stow reads \
                 {supported}",
                value.escape_debug()
            ),
            Rpc3Error::NotANumber { keyword, value, offset, expected } => write!(
                formatter,
                "{keyword} = `{}` (header record at byte {offset}) is not {expected}",
                value.escape_debug()
            ),
            Rpc3Error::ValueOutOfRange { keyword, value, offset, requirement } => write!(
                formatter,
                "{keyword} = {} (header record at byte {offset}) must be {requirement}",
                value.escape_debug()
            ),
            Rpc3Error::TooLarge { keyword, value, offset, limit, limit_name } => write!(
                formatter,
                "{keyword} = {value} (header record at byte {offset}) is more than stow reads: \
                 at most {limit} ({limit_name})"
            ),
            Rpc3Error::ChannelKeywordBeyondCount { channels, channels_offset, keyword, offset } => {
                write!(
                    formatter,
                    "CHANNELS = {channels} (header record at byte {channels_offset}), but the \
                     header also describes a channel outside 1 to {channels}: {keyword} at byte \
                     {offset}"
                )
            }
            Rpc3Error::MissingChannelKeyword { channels, channels_offset, keyword } => write!(
                formatter,
                "CHANNELS = {channels} (header record at byte {channels_offset}), but the \
                 header has no {keyword}"
            ),
            Rpc3Error::TruncatedData { data_offset, expected_bytes, found_bytes, layout } => write!(
                formatter,
                "the RPC III data starts at byte {data_offset} and needs {expected_bytes} bytes \
                 ({layout}), but the file has only {found_bytes} after the header"
            ),
            Rpc3Error::NonFiniteData { channel, index, offset } => write!(
                formatter,
                "point {index} of channel `{channel}` (byte {offset}) is not a finite number"
            ),
            Rpc3Error::NoChannels => {
                write!(formatter, "an RPC III file needs at least one channel, and none was given")
            }
            Rpc3Error::TooManyChannels { count } => write!(
                formatter,
                "{count} channels were given, more than the {MAX_CHANNELS} stow writes to one \
                 RPC III file (MAX_CHANNELS)"
            ),
            Rpc3Error::NoPoints => {
                write!(formatter, "an RPC III file needs at least one point, and the channels have none")
            }
            Rpc3Error::TooManyPoints { count } => write!(
                formatter,
                "the channels have {count} points, more than the {MAX_POINTS_PER_CHANNEL} stow \
                 writes to one RPC III file (MAX_POINTS_PER_CHANNEL)"
            ),
            Rpc3Error::UnequalLengths { first_name, first_length, name, length } => write!(
                formatter,
                "every channel of an RPC III file has the same number of points, but `{first_name}` \
                 has {first_length} and `{name}` has {length}"
            ),
            Rpc3Error::InvalidDeltaT { delta_t } => write!(
                formatter,
                "the time step {delta_t:?} s cannot be written: DELTA_T must be a positive, finite \
                 number of seconds"
            ),
            Rpc3Error::NonFiniteValue { channel, index, value } => write!(
                formatter,
                "point {index} of channel `{channel}` is {value:?}; an RPC III file holds finite \
                 numbers only"
            ),
            Rpc3Error::NotRepresentable { channel, index, value } => write!(
                formatter,
                "point {index} of channel `{channel}` is {value:?}, too large for a 32-bit float \
                 (at most about 3.4e38); write it as 16-bit integers with a scale instead"
            ),
            Rpc3Error::TooSmallForInt16 { channel, largest } => write!(
                formatter,
                "the largest magnitude of channel `{channel}` is {largest:?}, too small for a \
                 16-bit scale factor; write it as 32-bit floats instead"
            ),
            Rpc3Error::TooLargeForInt16 { channel, largest } => write!(
                formatter,
                "the largest magnitude of channel `{channel}` is {largest:?}, too large for a \
                 16-bit scale factor (whose products with every count must stay finite, so at \
                 most about 1.796e308)"
            ),
            Rpc3Error::InvalidText { channel, field, reason } => write!(
                formatter,
                "the {field} of channel `{channel}` cannot be written to an RPC III header: {reason}"
            ),
            Rpc3Error::Unwritable { reason } => {
                write!(formatter, "the RPC III file could not be written: {reason}")
            }
        }
    }
}

impl std::error::Error for Rpc3Error {}
