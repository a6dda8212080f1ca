//! The RPC III header: splitting it into records, finding keywords, parsing values.
//!
//! A record is 128 bytes: a keyword field of 32 bytes and a value field of 96, each text up
//! to its first NUL (the rest is padding, NULs or spaces), decoded as Latin-1 so that every
//! byte is a character, and trimmed of surrounding white space. Keywords are matched
//! without regard to ASCII case. Numbers are Rust's float syntax, plus the FORTRAN exponent
//! letter `D` (`1.0D-03`); a whole number may also be written as a float (`2048.0`).
//!
//! This file does not decide which keywords a time history needs or what their values
//! mean; `read.rs` does.

use std::collections::BTreeMap;

use super::{MAX_HEADER_BLOCKS, Rpc3Error};

/// Bytes of one header record.
pub(super) const RECORD_BYTES: usize = 128;
/// Bytes of a record's keyword field.
pub(super) const KEYWORD_BYTES: usize = 32;
/// Bytes of a record's value field.
pub(super) const VALUE_BYTES: usize = 96;
/// Bytes of a header block.
pub(super) const BLOCK_BYTES: usize = 512;
/// Records in a header block.
pub(super) const RECORDS_PER_BLOCK: usize = BLOCK_BYTES / RECORD_BYTES;
/// The first three records have fixed keywords.
const FIXED_KEYWORDS: [&str; 3] = ["FORMAT", "NUM_HEADER_BLOCKS", "NUM_PARAMS"];

/// One keyword-value record of the header.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Record {
    /// The keyword as written (trimmed).
    pub keyword: String,
    /// The value as written (trimmed).
    pub value: String,
    /// Offset of the record in the file.
    pub offset: usize,
}

/// The header's records (those with a keyword, in file order) and where the data starts.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Header {
    /// The records with a non-empty keyword, in file order.
    pub records: Vec<Record>,
    /// Offset of the first byte after the header blocks, where the data starts.
    pub data_offset: usize,
    /// Offset where the `NUM_PARAMS` records end.
    pub records_end: usize,
    /// Record indices by upper-cased keyword, for lookups.
    index: BTreeMap<String, Vec<usize>>,
}

/// The text of a keyword or value field: up to the first NUL, Latin-1, trimmed.
pub(super) fn field_text(field: &[u8]) -> String {
    let end = field.iter().position(|&byte| byte == 0).unwrap_or(field.len());
    let text: String = field.iter().take(end).map(|&byte| char::from(byte)).collect();
    text.trim().to_string()
}

/// The record starting at `offset`, if the file holds all 128 bytes of it.
fn record_at(bytes: &[u8], offset: usize) -> Option<Record> {
    let keyword = bytes.get(offset..offset.checked_add(KEYWORD_BYTES)?)?;
    let value_start = offset.checked_add(KEYWORD_BYTES)?;
    let value = bytes.get(value_start..value_start.checked_add(VALUE_BYTES)?)?;
    Some(Record { keyword: field_text(keyword), value: field_text(value), offset })
}

/// Splits the header of `bytes` into records, checking the three fixed records and that the
/// file holds every header block.
pub(super) fn parse_header(bytes: &[u8]) -> Result<Header, Rpc3Error> {
    // The first keyword tells an RPC III file from anything else, so it is checked before the
    // length: a short text file is "not FORMAT", not "a short header".
    if let Some(field) = bytes.get(..KEYWORD_BYTES) {
        let found = field_text(field);
        if !found.eq_ignore_ascii_case(FIXED_KEYWORDS[0]) {
            return Err(Rpc3Error::MisplacedKeyword { offset: 0, expected: FIXED_KEYWORDS[0], found });
        }
    }
    let mut fixed = Vec::with_capacity(FIXED_KEYWORDS.len());
    for (position, expected) in FIXED_KEYWORDS.iter().enumerate() {
        let offset = position * RECORD_BYTES;
        let Some(record) = record_at(bytes, offset) else {
            return Err(Rpc3Error::HeaderTooShort { file_length: bytes.len() });
        };
        if !record.keyword.eq_ignore_ascii_case(expected) {
            return Err(Rpc3Error::MisplacedKeyword { offset, expected, found: record.keyword });
        }
        fixed.push(record);
    }
    let (Some(blocks_record), Some(params_record)) = (fixed.get(1), fixed.get(2)) else {
        return Err(Rpc3Error::HeaderTooShort { file_length: bytes.len() });
    };

    let num_header_blocks = blocks_record.whole_number()?;
    if num_header_blocks == 0 {
        return Err(blocks_record.out_of_range("at least 1 (the three fixed records fill most of a block)"));
    }
    if num_header_blocks > MAX_HEADER_BLOCKS {
        return Err(blocks_record.too_large(num_header_blocks, MAX_HEADER_BLOCKS, "MAX_HEADER_BLOCKS"));
    }
    // At most 2048 × 512 bytes, so neither product below can overflow.
    let header_bytes = num_header_blocks as usize * BLOCK_BYTES;
    if bytes.len() < header_bytes {
        return Err(Rpc3Error::TruncatedHeader {
            file_length: bytes.len(),
            num_header_blocks,
            needed: header_bytes as u64,
        });
    }
    let capacity = num_header_blocks as usize * RECORDS_PER_BLOCK;
    let num_params = params_record.whole_number()?;
    if num_params < FIXED_KEYWORDS.len() as u64 || num_params > capacity as u64 {
        return Err(params_record.out_of_range(&format!(
            "between 3 and {capacity}, the records NUM_HEADER_BLOCKS = {num_header_blocks} holds"
        )));
    }
    let records_end = num_params as usize * RECORD_BYTES;

    let mut records = Vec::with_capacity(num_params as usize);
    let mut index: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    for offset in (0..records_end).step_by(RECORD_BYTES) {
        // Every record lies inside the header blocks checked above.
        let Some(record) = record_at(bytes, offset) else {
            return Err(Rpc3Error::HeaderTooShort { file_length: bytes.len() });
        };
        // Writers leave unused records blank; they carry nothing.
        if record.keyword.is_empty() {
            continue;
        }
        index.entry(record.keyword.to_ascii_uppercase()).or_default().push(records.len());
        records.push(record);
    }
    Ok(Header { records, data_offset: header_bytes, records_end, index })
}

impl Header {
    /// The record of `keyword`, if any. A keyword given twice with the same value is
    /// harmless; with different values it is an error, since either could be meant.
    pub(super) fn find(&self, keyword: &str) -> Result<Option<&Record>, Rpc3Error> {
        let Some(indices) = self.index.get(&keyword.to_ascii_uppercase()) else { return Ok(None) };
        let mut found = indices.iter().filter_map(|&index| self.records.get(index));
        let Some(first) = found.next() else { return Ok(None) };
        if let Some(other) = found.find(|record| record.value != first.value) {
            return Err(Rpc3Error::DuplicateKeyword {
                keyword: first.keyword.clone(),
                first_offset: first.offset,
                first_value: first.value.clone(),
                second_offset: other.offset,
                second_value: other.value.clone(),
            });
        }
        Ok(Some(first))
    }

    /// The record of a keyword the reader cannot do without.
    pub(super) fn require(&self, keyword: &'static str) -> Result<&Record, Rpc3Error> {
        self.find(keyword)?.ok_or(Rpc3Error::MissingKeyword { keyword, records_end: self.records_end })
    }
}

/// Parses a number: Rust's float syntax, with FORTRAN's `D` exponent accepted as `E`.
fn parse_number(text: &str) -> Option<f64> {
    if text.contains(['D', 'd']) { text.replace(['D', 'd'], "E").parse().ok() } else { text.parse().ok() }
}

/// Floats up to 2⁵³ hold whole numbers exactly.
const LARGEST_EXACT_WHOLE: f64 = 9_007_199_254_740_992.0;

impl Record {
    /// The value as a finite number.
    pub(super) fn number(&self) -> Result<f64, Rpc3Error> {
        match parse_number(&self.value) {
            Some(number) if number.is_finite() => Ok(number),
            _ => Err(self.not_a_number("a finite number")),
        }
    }

    /// The value as a whole number of at least 0 (`2048`, or `2048.0` as some writers put it).
    pub(super) fn whole_number(&self) -> Result<u64, Rpc3Error> {
        if let Ok(whole) = self.value.parse::<u64>() {
            return Ok(whole);
        }
        if let Ok(signed) = self.value.parse::<i64>() {
            // `-0` parses here too, and is 0.
            return u64::try_from(signed).map_err(|_| self.out_of_range("at least 0"));
        }
        match parse_number(&self.value) {
            Some(number) if number.is_finite() && number.fract() == 0.0 => {
                if number < 0.0 {
                    Err(self.out_of_range("at least 0"))
                } else if number <= LARGEST_EXACT_WHOLE {
                    // Whole, non-negative and below 2⁵³: the conversion is exact.
                    Ok(number as u64)
                } else {
                    Err(self.not_a_number("a whole number below 2^53"))
                }
            }
            _ => Err(self.not_a_number("a whole number")),
        }
    }

    /// The error for a value that is not `expected`.
    pub(super) fn not_a_number(&self, expected: &'static str) -> Rpc3Error {
        Rpc3Error::NotANumber {
            keyword: self.keyword.clone(),
            value: self.value.clone(),
            offset: self.offset,
            expected,
        }
    }

    /// The error for a value that does not meet `requirement`.
    pub(super) fn out_of_range(&self, requirement: &str) -> Rpc3Error {
        Rpc3Error::ValueOutOfRange {
            keyword: self.keyword.clone(),
            value: self.value.clone(),
            offset: self.offset,
            requirement: requirement.to_string(),
        }
    }

    /// The error for a size beyond one of the module's limits.
    pub(super) fn too_large(&self, value: u64, limit: u64, limit_name: &'static str) -> Rpc3Error {
        Rpc3Error::TooLarge { keyword: self.keyword.clone(), value, offset: self.offset, limit, limit_name }
    }

    /// The error for a value the reader does not support.
    pub(super) fn unsupported(&self, supported: &'static str) -> Rpc3Error {
        Rpc3Error::UnsupportedValue {
            keyword: self.keyword.clone(),
            value: self.value.clone(),
            offset: self.offset,
            supported,
        }
    }
}
