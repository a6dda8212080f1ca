//! Tests of the RPC III reader and writer.
//!
//! The fixtures of `tests/data/rpc3/` are written by an independent implementation (the
//! Python package `rpc3-file`, see `make_fixtures.py` there, which also documents their known
//! values, recomputed here by the same formulas). Error cases corrupt a valid file written by
//! [`write`] and assert the whole message.

use proptest::prelude::*;

use super::header::{VALUE_BYTES, parse_header};
use super::write::{GENERAL_RECORDS, RECORDS_PER_CHANNEL, format_number};
use super::*;

const MIXED_F32: &[u8] = include_bytes!("../../../tests/data/rpc3/mixed_f32.rsp");
const MIXED_I16: &[u8] = include_bytes!("../../../tests/data/rpc3/mixed_i16.rsp");
const FRAMES_I16: &[u8] = include_bytes!("../../../tests/data/rpc3/frames_i16.rsp");
const ONE_POINT_F32: &[u8] = include_bytes!("../../../tests/data/rpc3/one_point_f32.rsp");
const NO_SAMPLES_F32: &[u8] = include_bytes!("../../../tests/data/rpc3/no_samples_f32.rsp");
const COURSE_F32: &[u8] = include_bytes!("../../../tests/data/rpc3/course_imu_f32.rsp");
const COURSE_I16: &[u8] = include_bytes!("../../../tests/data/rpc3/course_imu_i16.rsp");
const COURSE_CSV: &str = include_str!("../../../tests/data/rpc3/course_imu.csv");

// ---------------------------------------------------------------------------------------
// Known values of the fixtures (the formulas of make_fixtures.py).

fn mixed_known(points: usize) -> Vec<(&'static str, &'static str, Vec<f64>)> {
    let delta_t = 0.002;
    vec![
        ("ramp", "m/s^2", (0..points).map(|i| 0.25 * i as f64 - 100.0).collect()),
        (
            "sine",
            "deg/s",
            (0..points)
                .map(|i| 50.0 * (2.0 * std::f64::consts::PI * 5.0 * i as f64 * delta_t).sin())
                .collect(),
        ),
        ("steps", "g", (0..points).map(|i| (i % 7) as f64 - 3.0).collect()),
    ]
}

fn frames_known() -> Vec<(&'static str, &'static str, Vec<f64>)> {
    let pattern = [8.0, -8.0, 0.0];
    vec![
        ("rate", "rad/s", (0..2500).map(|i| 0.001 * i as f64 - 1.25).collect()),
        ("limits", "g", (0..2500).map(|i| pattern[i % 3]).collect()),
    ]
}

fn keyword<'a>(file: &'a Rpc3, name: &str) -> &'a str {
    file.keywords.iter().find(|(key, _)| key == name).map(|(_, value)| value.as_str()).expect(name)
}

fn scale_of(file: &Rpc3, channel: usize) -> f64 {
    keyword(file, &format!("SCALE.CHAN_{}", channel + 1)).parse().expect("a scale")
}

/// Float32 data must read back as exactly the float32 rounding of the known value. The sine
/// is allowed one float32 step: its reference is the C library's `sin`, which is not
/// required to be correctly rounded, so Python's and Rust's calls may differ in the last bit.
fn assert_float32(channel: &Rpc3Channel, known: &[f64], ulps: f32) {
    assert_eq!(channel.values.len(), known.len(), "{}", channel.name);
    for (index, (&read, &expected)) in channel.values.iter().zip(known).enumerate() {
        let expected = expected as f32;
        let step = (expected.abs() * f32::EPSILON).max(f32::MIN_POSITIVE);
        assert!(
            (read as f32 - expected).abs() <= ulps * step && f64::from(read as f32) == read,
            "{} point {index}: read {read}, expected {expected}",
            channel.name
        );
    }
}

/// Int16 data must read back within half a quantisation step of the known value.
fn assert_int16(channel: &Rpc3Channel, known: &[f64], scale: f64) {
    assert_eq!(channel.values.len(), known.len(), "{}", channel.name);
    for (index, (&read, &expected)) in channel.values.iter().zip(known).enumerate() {
        let tolerance = 0.5 * scale * (1.0 + 1e-9) + expected.abs() * 1e-15;
        assert!(
            (read - expected).abs() <= tolerance,
            "{} point {index}: read {read}, expected {expected} (step {scale})",
            channel.name
        );
    }
}

fn assert_names(file: &Rpc3, known: &[(&str, &str, Vec<f64>)]) {
    let names: Vec<(&str, &str)> =
        file.channels.iter().map(|channel| (channel.name.as_str(), channel.unit.as_str())).collect();
    let expected: Vec<(&str, &str)> = known.iter().map(|(name, unit, _)| (*name, *unit)).collect();
    assert_eq!(names, expected);
}

// ---------------------------------------------------------------------------------------
// Files written by rpc3-file.

#[test]
fn rpc3_file_float32_reads_back_exactly() {
    let file = read(MIXED_F32).expect("mixed_f32.rsp");
    let known = mixed_known(1500);
    assert_eq!(file.delta_t, 0.002);
    assert_names(&file, &known);
    for ((channel, (name, _, values)), ulps) in file.channels.iter().zip(&known).zip([0.0, 1.0, 0.0]) {
        assert_eq!(channel.name, *name);
        assert_float32(channel, values, ulps);
    }
    // Every header keyword is kept, in file order.
    assert_eq!(
        file.keywords.first().map(|(key, value)| (key.as_str(), value.as_str())),
        Some(("FORMAT", "BINARY"))
    );
    assert_eq!(keyword(&file, "OPERATION"), "Python rpc3 1.0.0rc6");
}

#[test]
fn rpc3_file_int16_reads_back_within_half_a_step() {
    let file = read(MIXED_I16).expect("mixed_i16.rsp");
    let known = mixed_known(1500);
    assert_names(&file, &known);
    for (index, (channel, (_, _, values))) in file.channels.iter().zip(&known).enumerate() {
        let scale = scale_of(&file, index);
        let largest = values.iter().fold(0.0_f64, |largest, value| largest.max(value.abs()));
        assert!((scale - largest / 32752.0).abs() <= scale * 1e-12, "scale of {}", channel.name);
        assert_int16(channel, values, scale);
    }
}

#[test]
fn rpc3_file_int16_with_four_frames_a_group_reads_back() {
    let file = read(FRAMES_I16).expect("frames_i16.rsp");
    assert_eq!((keyword(&file, "PTS_PER_FRAME"), keyword(&file, "PTS_PER_GROUP")), ("256", "1024"));
    assert_eq!(file.delta_t, 0.0005);
    let known = frames_known();
    assert_names(&file, &known);
    for (index, (channel, (_, _, values))) in file.channels.iter().zip(&known).enumerate() {
        assert_int16(channel, values, scale_of(&file, index));
    }
    // The `limits` channel hits the full scale: its first three codes are +32752, -32752, 0.
    // Channel 2's first group starts 1024 values after the data.
    let data = parse_header(FRAMES_I16).expect("header").data_offset + 1024 * 2;
    let codes: Vec<i16> = FRAMES_I16[data..data + 6]
        .chunks_exact(2)
        .map(|pair| i16::from_le_bytes([pair[0], pair[1]]))
        .collect();
    assert_eq!(codes, [32752, -32752, 0]);
}

#[test]
fn rpc3_file_single_point_reads_back() {
    let file = read(ONE_POINT_F32).expect("one_point_f32.rsp");
    assert_eq!(file.delta_t, 0.01);
    assert_eq!(
        file.channels,
        [Rpc3Channel { name: "single".to_string(), unit: "N".to_string(), values: vec![42.5] }]
    );
}

#[test]
fn without_samples_the_padding_of_the_last_frame_is_read_as_data() {
    let file = read(NO_SAMPLES_F32).expect("no_samples_f32.rsp");
    let known = mixed_known(1000);
    for ((channel, (_, _, values)), ulps) in file.channels.iter().zip(&known).zip([0.0, 1.0, 0.0]) {
        // FRAMES × PTS_PER_FRAME = 2 × 512 points; rpc3-file pads with the last value.
        let last = values.last().copied().unwrap_or_default();
        let padded: Vec<f64> = values.iter().copied().chain(std::iter::repeat_n(last, 24)).collect();
        assert_float32(channel, &padded, ulps);
    }
}

fn course_columns() -> (Vec<f64>, Vec<[f64; 6]>) {
    let mut lines = COURSE_CSV.lines();
    assert_eq!(lines.next(), Some("time,wx,wy,wz,ax,ay,az"));
    let mut times = Vec::new();
    let mut rows = Vec::new();
    for line in lines {
        // The CSV holds float32 values in their shortest float32 form: parsed as f32 they are
        // the values of the float32 file exactly (parsed as f64 they differ in the ninth digit).
        let cells: Vec<f64> =
            line.split(',').map(|cell| f64::from(cell.parse::<f32>().expect("a number"))).collect();
        times.push(line.split(',').next().and_then(|cell| cell.parse().ok()).unwrap_or(f64::NAN));
        rows.push([cells[1], cells[2], cells[3], cells[4], cells[5], cells[6]]);
    }
    (times, rows)
}

const COURSE_CHANNELS: [(&str, &str); 6] = [
    ("GYRO_X", "rad/s"),
    ("GYRO_Y", "rad/s"),
    ("GYRO_Z", "rad/s"),
    ("ACC_X", "m/s^2"),
    ("ACC_Y", "m/s^2"),
    ("ACC_Z", "m/s^2"),
];

#[test]
fn course_in_imu_layout_matches_its_csv() {
    let (times, rows) = course_columns();
    assert_eq!(times.len(), 31956);
    assert!(times.iter().enumerate().all(|(i, &time)| (time - i as f64 * 0.001).abs() < 1e-9));
    for (bytes, encoding) in [(COURSE_F32, Rpc3Encoding::Float32), (COURSE_I16, Rpc3Encoding::Int16)] {
        let file = read(bytes).expect("course file");
        assert_eq!(file.delta_t, 0.001);
        let names: Vec<(&str, &str)> =
            file.channels.iter().map(|channel| (channel.name.as_str(), channel.unit.as_str())).collect();
        assert_eq!(names, COURSE_CHANNELS);
        for (index, channel) in file.channels.iter().enumerate() {
            let column: Vec<f64> = rows.iter().map(|row| row[index]).collect();
            match encoding {
                Rpc3Encoding::Float32 => assert_float32(channel, &column, 0.0),
                Rpc3Encoding::Int16 => assert_int16(channel, &column, scale_of(&file, index)),
            }
        }
    }
}

/// Rewrites a little-endian fixture as `BINARY_IEEE_BIG_END`: the FORMAT value and every
/// data word byte-swapped.
fn as_big_endian(bytes: &[u8], word: usize) -> Vec<u8> {
    let mut swapped = bytes.to_vec();
    set_value(&mut swapped, "FORMAT", "BINARY_IEEE_BIG_END");
    let data = parse_header(bytes).expect("header").data_offset;
    swapped[data..].chunks_exact_mut(word).for_each(|chunk| chunk.reverse());
    swapped
}

#[test]
fn big_endian_files_read_like_their_little_endian_originals() {
    for (bytes, word) in [(MIXED_F32, 4), (MIXED_I16, 2), (FRAMES_I16, 2)] {
        let original = read(bytes).expect("original");
        let swapped = read(&as_big_endian(bytes, word)).expect("big-endian");
        assert_eq!(swapped.channels, original.channels);
    }
}

#[test]
fn int16_codes_decode_as_twos_complement_to_the_type_limits() {
    let mut bytes = MIXED_I16.to_vec();
    let data = parse_header(&bytes).expect("header").data_offset;
    bytes[data..data + 6].copy_from_slice(&[0xFF, 0x7F, 0x00, 0x80, 0xFF, 0xFF]);
    let file = read(&bytes).expect("patched");
    let scale = scale_of(&file, 0);
    assert_eq!(file.channels[0].values[..3], [32767.0 * scale, -32768.0 * scale, -scale]);
}

// ---------------------------------------------------------------------------------------
// Our writer, read back by our reader.

fn test_channels(points: usize) -> Vec<(String, String, Vec<f64>)> {
    vec![
        (
            "GYRO_X".to_string(),
            "rad/s".to_string(),
            (0..points).map(|i| (i as f64 * 0.01).sin() * 3.0).collect(),
        ),
        (
            "ACC_Z".to_string(),
            "m/s^2".to_string(),
            (0..points).map(|i| 9.81 + 0.5 * (i % 13) as f64).collect(),
        ),
        (
            "steps".to_string(),
            "g".to_string(),
            (0..points).map(|i| if i % 2 == 0 { -1e-3 } else { 7e-4 }).collect(),
        ),
    ]
}

fn as_borrowed(channels: &[(String, String, Vec<f64>)]) -> Vec<(&str, &str, &[f64])> {
    channels.iter().map(|(name, unit, values)| (name.as_str(), unit.as_str(), values.as_slice())).collect()
}

#[test]
fn written_files_read_back_in_both_encodings() {
    for points in [1, 2, 1023, 1024, 1025, 2047, 2048, 2049, 5000] {
        let channels = test_channels(points);
        let borrowed = as_borrowed(&channels);
        for encoding in [Rpc3Encoding::Float32, Rpc3Encoding::Int16] {
            let bytes = write(0.001, &borrowed, encoding).expect("write");
            let groups = points.div_ceil(2048);
            let size = if encoding == Rpc3Encoding::Int16 { 2 } else { 4 };
            let header = (GENERAL_RECORDS + 3 * RECORDS_PER_CHANNEL).div_ceil(4) * 512;
            assert_eq!(bytes.len(), header + groups * 3 * 2048 * size, "{points} points");
            assert!(looks_like_rpc3(&bytes));
            let file = read(&bytes).expect("read back");
            assert_eq!(file.delta_t, 0.001);
            assert_eq!(keyword(&file, "SAMPLES"), points.to_string());
            assert_eq!(keyword(&file, "FRAMES"), points.div_ceil(1024).to_string());
            for (index, (channel, (name, unit, values))) in file.channels.iter().zip(&channels).enumerate() {
                assert_eq!((&channel.name, &channel.unit), (name, unit));
                match encoding {
                    Rpc3Encoding::Float32 => assert_float32(channel, values, 0.0),
                    Rpc3Encoding::Int16 => assert_int16(channel, values, scale_of(&file, index)),
                }
            }
        }
    }
}

#[test]
fn writer_pads_the_last_group_with_the_last_value() {
    let values = [1.0, 2.0, 3.0];
    let bytes = write(0.5, &[("a", "N", &values)], Rpc3Encoding::Float32).expect("write");
    let data = parse_header(&bytes).expect("header").data_offset;
    let stored: Vec<f32> = bytes[data..]
        .chunks_exact(4)
        .map(|quad| f32::from_le_bytes([quad[0], quad[1], quad[2], quad[3]]))
        .collect();
    assert_eq!(stored.len(), 2048);
    assert_eq!(stored[..4], [1.0, 2.0, 3.0, 3.0]);
    assert!(stored[2..].iter().all(|&value| value == 3.0));
}

#[test]
fn writer_header_is_what_other_tools_expect() {
    let values = [0.0, -2.5, 5.0];
    let bytes = write(0.001, &[("ACC_X", "m/s^2", &values)], Rpc3Encoding::Int16).expect("write");
    let file = read(&bytes).expect("read");
    let keywords: Vec<String> = file.keywords.iter().map(|(key, value)| format!("{key}={value}")).collect();
    assert_eq!(
        keywords,
        [
            "FORMAT=BINARY_IEEE_LITTLE_END",
            "NUM_HEADER_BLOCKS=7",
            "NUM_PARAMS=26",
            "FILE_TYPE=TIME_HISTORY",
            "TIME_TYPE=RESPONSE",
            "DATA_TYPE=SHORT_INTEGER",
            "DELTA_T=1.0E-03",
            "CHANNELS=1",
            "PTS_PER_FRAME=1024",
            "PTS_PER_GROUP=2048",
            "FRAMES=1",
            "SAMPLES=3",
            "HALF_FRAMES=0",
            "REPEATS=1",
            "BYPASS_FILTER=0",
            "INT_FULL_SCALE=32752",
            "PARTITIONS=1",
            "PART.CHAN_1=1",
            "PART.NCHAN_1=1",
            "OPERATION=stow",
            "DESC.CHAN_1=ACC_X",
            "UNITS.CHAN_1=m/s^2",
            "SCALE.CHAN_1=1.5266243282852955E-04",
            "LOWER_LIMIT.CHAN_1=-2.5E+00",
            "UPPER_LIMIT.CHAN_1=5.0E+00",
            "MAP.CHAN_1=1",
        ]
    );
    // The largest magnitude is stored as full scale.
    assert_eq!(file.channels[0].values, [0.0, -16376.0 * (5.0 / 32752.0), 32752.0 * (5.0 / 32752.0)]);
    // The same data give the same bytes.
    assert_eq!(write(0.001, &[("ACC_X", "m/s^2", &values)], Rpc3Encoding::Int16).expect("again"), bytes);
}

#[test]
fn an_all_zero_channel_gets_scale_one() {
    let values = [0.0; 5];
    let bytes = write(0.01, &[("GYRO_Z", "rad/s", &values)], Rpc3Encoding::Int16).expect("write");
    let file = read(&bytes).expect("read");
    assert_eq!(keyword(&file, "SCALE.CHAN_1"), "1.0E+00");
    assert_eq!(file.channels[0].values, values);
}

#[test]
fn streaming_writes_the_same_bytes() {
    let channels = test_channels(3000);
    let borrowed = as_borrowed(&channels);
    let mut streamed = Vec::new();
    write_to(&mut streamed, 0.002, &borrowed, Rpc3Encoding::Float32).expect("write_to");
    assert_eq!(streamed, write(0.002, &borrowed, Rpc3Encoding::Float32).expect("write"));
}

#[test]
fn numbers_are_written_with_a_point_and_a_two_digit_exponent() {
    let cases = [
        (0.001, "1.0E-03"),
        (1.0, "1.0E+00"),
        (-2.5, "-2.5E+00"),
        (0.0, "0.0E+00"),
        (-0.0, "-0.0E+00"),
        (3.5e300, "3.5E+300"),
        (3.816560820713239e-05, "3.816560820713239E-05"),
    ];
    for (value, text) in cases {
        assert_eq!(format_number(value), text);
    }
}

// ---------------------------------------------------------------------------------------
// Errors, each on a corrupted valid file.

/// Two channels of 1500 points: 32 records in 8 header blocks (data at byte 4096), one group.
fn valid_file(encoding: Rpc3Encoding) -> Vec<u8> {
    let a: Vec<f64> = (0..1500).map(|i| i as f64 * 0.5).collect();
    let b: Vec<f64> = (0..1500).map(|i| -(i as f64)).collect();
    write(0.001, &[("a", "g", &a), ("b", "rad/s", &b)], encoding).expect("write")
}

fn record_offset(bytes: &[u8], keyword: &str) -> usize {
    parse_header(bytes)
        .expect("header")
        .records
        .iter()
        .find(|record| record.keyword == keyword)
        .map(|record| record.offset)
        .expect(keyword)
}

fn set_field(bytes: &mut [u8], start: usize, width: usize, text: &str) {
    let field = &mut bytes[start..start + width];
    field.fill(0);
    field[..text.len()].copy_from_slice(text.as_bytes());
}

fn set_value(bytes: &mut [u8], keyword: &str, value: &str) {
    let offset = record_offset(bytes, keyword);
    set_field(bytes, offset + 32, VALUE_BYTES, value);
}

fn set_keyword(bytes: &mut [u8], keyword: &str, new_keyword: &str) {
    let offset = record_offset(bytes, keyword);
    set_field(bytes, offset, 32, new_keyword);
}

fn message(bytes: &[u8]) -> String {
    match read(bytes) {
        Ok(_) => panic!("the corrupted file was read"),
        Err(error) => error.to_string(),
    }
}

fn with_value(keyword: &str, value: &str) -> String {
    let mut bytes = valid_file(Rpc3Encoding::Float32);
    set_value(&mut bytes, keyword, value);
    message(&bytes)
}

#[test]
fn the_valid_file_of_the_error_tests_has_the_layout_they_assume() {
    let bytes = valid_file(Rpc3Encoding::Float32);
    assert_eq!(bytes.len(), 4096 + 2 * 2048 * 4);
    assert_eq!(record_offset(&bytes, "CHANNELS"), 896);
    assert_eq!(record_offset(&bytes, "DESC.CHAN_2"), 3328);
    assert!(read(&bytes).is_ok());
}

#[test]
fn truncated_header_says_where_it_ends_and_what_it_needs() {
    let bytes = valid_file(Rpc3Encoding::Float32);
    assert_eq!(
        message(&bytes[..1536]),
        "the RPC III header ends at byte 1536, but NUM_HEADER_BLOCKS = 8 needs 4096 bytes"
    );
    assert_eq!(
        message(&bytes[..300]),
        "the file has 300 bytes, fewer than the 384 of the three records (FORMAT, NUM_HEADER_BLOCKS, \
         NUM_PARAMS) every RPC III header starts with"
    );
}

#[test]
fn a_file_not_starting_with_format_is_refused() {
    let text = b"time,wx,wy,wz,ax,ay,az\n0.000,-0.0842503,-0.0979611,0.0\n".repeat(10);
    assert!(!looks_like_rpc3(&text));
    assert_eq!(
        message(&text),
        "the RPC III header record at byte 0 must be FORMAT, but it is `time,wx,wy,wz,ax,ay,az\\n0.000,-0.`"
    );
    let mut bytes = valid_file(Rpc3Encoding::Float32);
    set_keyword(&mut bytes, "NUM_PARAMS", "PARAMS");
    assert_eq!(
        message(&bytes),
        "the RPC III header record at byte 256 must be NUM_PARAMS, but it is `PARAMS`"
    );
}

#[test]
fn a_removed_keyword_is_named() {
    let mut bytes = valid_file(Rpc3Encoding::Float32);
    set_keyword(&mut bytes, "CHANNELS", "");
    assert_eq!(
        message(&bytes),
        "the RPC III header (records up to byte 4096) has no CHANNELS, which a time history needs"
    );
    let mut bytes = valid_file(Rpc3Encoding::Int16);
    set_keyword(&mut bytes, "SCALE.CHAN_1", "");
    assert_eq!(
        message(&bytes),
        "CHANNELS = 2 (header record at byte 896), but the header has no SCALE.CHAN_1"
    );
}

#[test]
fn unsupported_values_are_named_with_their_record() {
    assert_eq!(
        with_value("FORMAT", "ASCII"),
        "FORMAT = `ASCII` (header record at byte 0) is not supported: stow reads BINARY, \
         BINARY_IEEE_LITTLE_END or BINARY_IEEE_BIG_END files"
    );
    assert_eq!(
        with_value("DATA_TYPE", "DOUBLE_PRECISION"),
        "DATA_TYPE = `DOUBLE_PRECISION` (header record at byte 640) is not supported: stow reads \
         SHORT_INTEGER or FLOATING_POINT data"
    );
    assert_eq!(
        with_value("FILE_TYPE", "HISTOGRAM"),
        "FILE_TYPE = `HISTOGRAM` (header record at byte 384) is not supported: stow reads TIME_HISTORY files only"
    );
    assert_eq!(
        with_value("HALF_FRAMES", "1"),
        "HALF_FRAMES = `1` (header record at byte 1536) is not supported: stow reads files without \
         half frames (HALF_FRAMES = 0)"
    );
    assert_eq!(
        with_value("PARTITIONS", "2"),
        "PARTITIONS = `2` (header record at byte 2048) is not supported: stow reads files of one \
         partition (PARTITIONS = 1)"
    );
}

#[test]
fn non_numeric_and_out_of_range_values_are_named_with_their_record() {
    assert_eq!(
        with_value("DELTA_T", "fast"),
        "DELTA_T = `fast` (header record at byte 768) is not a finite number"
    );
    assert_eq!(
        with_value("FRAMES", "two"),
        "FRAMES = `two` (header record at byte 1280) is not a whole number"
    );
    assert_eq!(
        with_value("DELTA_T", "0.0"),
        "DELTA_T = 0.0 (header record at byte 768) must be a positive number of seconds"
    );
    assert_eq!(
        with_value("DELTA_T", "-1.0E-03"),
        "DELTA_T = -1.0E-03 (header record at byte 768) must be a positive number of seconds"
    );
    assert_eq!(
        with_value("NUM_PARAMS", "999"),
        "NUM_PARAMS = 999 (header record at byte 256) must be between 3 and 32, the records \
         NUM_HEADER_BLOCKS = 8 holds"
    );
    assert_eq!(
        with_value("PTS_PER_GROUP", "1000"),
        "PTS_PER_GROUP = 1000 (header record at byte 1152) must be a whole multiple of PTS_PER_FRAME = 1024"
    );
    assert_eq!(
        with_value("SAMPLES", "4096"),
        "SAMPLES = 4096 (header record at byte 1408) must be at most FRAMES × PTS_PER_FRAME = 2 × 1024 = 2048"
    );
    assert_eq!(with_value("CHANNELS", "-2"), "CHANNELS = -2 (header record at byte 896) must be at least 0");
    // Whole numbers may be written as floats, and FORTRAN exponents are read.
    let mut bytes = valid_file(Rpc3Encoding::Float32);
    set_value(&mut bytes, "FRAMES", "2.0");
    set_value(&mut bytes, "DELTA_T", "1.0D-03");
    assert_eq!(read(&bytes).expect("still valid").delta_t, 0.001);
}

#[test]
fn absurd_sizes_are_refused_before_anything_is_allocated() {
    assert_eq!(
        with_value("CHANNELS", "5000"),
        "CHANNELS = 5000 (header record at byte 896) is more than stow reads: at most 1024 (MAX_CHANNELS)"
    );
    assert_eq!(
        with_value("FRAMES", "99999999999"),
        "FRAMES = 99999999999 (header record at byte 1280) is more than stow reads: at most 2097152 \
         (MAX_POINTS_PER_CHANNEL / PTS_PER_FRAME)"
    );
    assert_eq!(
        with_value("NUM_HEADER_BLOCKS", "4000"),
        "NUM_HEADER_BLOCKS = 4000 (header record at byte 128) is more than stow reads: at most 2048 \
         (MAX_HEADER_BLOCKS)"
    );
    // Within the limits, the data the header claims must be there.
    let mut bytes = valid_file(Rpc3Encoding::Float32);
    set_value(&mut bytes, "FRAMES", "2000000");
    set_value(&mut bytes, "SAMPLES", "0");
    assert_eq!(
        message(&bytes),
        "the RPC III data starts at byte 4096 and needs 16384000000 bytes (1000000 groups × 2 channels × \
         2048 points × 4 bytes), but the file has only 16384 after the header"
    );
}

#[test]
fn a_channel_count_that_does_not_match_the_channel_keywords_is_refused() {
    assert_eq!(
        with_value("CHANNELS", "1"),
        "CHANNELS = 1 (header record at byte 896), but the header also describes a channel outside 1 \
         to 1: DESC.CHAN_2 at byte 3328"
    );
    assert_eq!(
        with_value("CHANNELS", "3"),
        "CHANNELS = 3 (header record at byte 896), but the header has no DESC.CHAN_3"
    );
}

#[test]
fn a_keyword_given_twice_is_refused_only_with_different_values() {
    let mut bytes = valid_file(Rpc3Encoding::Float32);
    // PART.NCHAN_1 (at byte 2304) holds the channel count, 2, like CHANNELS.
    set_keyword(&mut bytes, "PART.NCHAN_1", "CHANNELS");
    assert_eq!(read(&bytes).expect("same value twice").channels.len(), 2);
    set_field(&mut bytes, 2304 + 32, VALUE_BYTES, "3");
    assert_eq!(
        message(&bytes),
        "the RPC III header gives CHANNELS twice with different values: `2` at byte 896 and `3` at byte 2304"
    );
}

#[test]
fn truncated_data_says_what_was_expected_and_found() {
    let bytes = valid_file(Rpc3Encoding::Int16);
    assert_eq!(
        message(&bytes[..bytes.len() - 10]),
        "the RPC III data starts at byte 4096 and needs 8192 bytes (1 group × 2 channels × 2048 points × \
         2 bytes), but the file has only 8182 after the header"
    );
    assert_eq!(
        message(&bytes[..4096]),
        "the RPC III data starts at byte 4096 and needs 8192 bytes (1 group × 2 channels × 2048 points × \
         2 bytes), but the file has only 0 after the header"
    );
    // Bytes after the data are ignored (some writers fill the last 512-byte block).
    let mut longer = bytes.clone();
    longer.extend_from_slice(&[0; 300]);
    assert_eq!(read(&longer), read(&bytes));
}

#[test]
fn non_finite_float_data_is_refused_with_its_offset() {
    let mut bytes = valid_file(Rpc3Encoding::Float32);
    // Point 3 of channel `b`, which starts 2048 values into the group.
    let offset = 4096 + (2048 + 3) * 4;
    bytes[offset..offset + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    assert_eq!(message(&bytes), "point 3 of channel `b` (byte 12300) is not a finite number");
}

#[test]
fn writer_refuses_what_it_cannot_write() {
    let good = [1.0, 2.0];
    let short = [1.0];
    let float32 = Rpc3Encoding::Float32;
    let error = |result: Result<Vec<u8>, Rpc3Error>| result.expect_err("refused").to_string();
    assert_eq!(
        error(write(0.001, &[], float32)),
        "an RPC III file needs at least one channel, and none was given"
    );
    assert_eq!(
        error(write(0.001, &[("a", "g", &good), ("b", "g", &short)], float32)),
        "every channel of an RPC III file has the same number of points, but `a` has 2 and `b` has 1"
    );
    assert_eq!(
        error(write(0.001, &[("a", "g", &[])], float32)),
        "an RPC III file needs at least one point, and the channels have none"
    );
    assert_eq!(
        error(write(0.0, &[("a", "g", &good)], float32)),
        "the time step 0.0 s cannot be written: DELTA_T must be a positive, finite number of seconds"
    );
    assert_eq!(
        error(write(0.001, &[("a", "g", &[1.0, f64::NAN])], float32)),
        "point 1 of channel `a` is NaN; an RPC III file holds finite numbers only"
    );
    assert_eq!(
        error(write(0.001, &[("a", "g", &[1e39])], float32)),
        "point 0 of channel `a` is 1e39, too large for a 32-bit float \
         (at most about 3.4e38); write it as 16-bit integers with a scale instead"
    );
    assert!(write(0.001, &[("a", "g", &[1e39])], Rpc3Encoding::Int16).is_ok());
    assert_eq!(
        error(write(0.001, &[("a", "g", &[1e-310])], Rpc3Encoding::Int16)),
        "the largest magnitude of channel `a` is 1e-310, too small for a 16-bit scale factor; write it as \
         32-bit floats instead"
    );
    assert_eq!(
        error(write(0.001, &[("a", "g", &[f64::MAX])], Rpc3Encoding::Int16)),
        "the largest magnitude of channel `a` is 1.7976931348623157e308, too large for a 16-bit scale \
         factor (whose products with every count must stay finite, so at most about 1.796e308)"
    );
    // Just inside that limit the file is written and read back.
    let large = [LARGEST_INT16_SCALE * 32000.0];
    assert!(read(&write(0.001, &[("a", "g", &large)], Rpc3Encoding::Int16).expect("large")).is_ok());
    assert_eq!(
        error(write(0.001, &[("a", "ω", &good)], float32)),
        "the unit of channel `a` cannot be written to an RPC III header: it has a character outside \
         Latin-1, and RPC III headers hold 8-bit text"
    );
    let long = "x".repeat(96);
    assert_eq!(
        error(write(0.001, &[(&long, "g", &good)], float32)),
        format!(
            "the name of channel `{long}` cannot be written to an RPC III header: it is longer than 95 \
             characters (a header value holds 96 bytes with its NUL terminator)"
        )
    );
    assert_eq!(
        error(write(0.001, &[(" a", "g", &good)], float32)),
        "the name of channel ` a` cannot be written to an RPC III header: it starts or ends with white \
         space, which readers remove"
    );
    // Latin-1 units such as µm/s² are fine.
    let file = read(&write(0.001, &[("a", "µm/s²", &good)], float32).expect("Latin-1")).expect("read");
    assert_eq!(file.channels[0].unit, "µm/s²");
}

#[test]
fn looks_like_rpc3_checks_the_first_keyword() {
    assert!(looks_like_rpc3(MIXED_F32));
    assert!(!looks_like_rpc3(b"FORMAT"));
    assert!(!looks_like_rpc3(COURSE_CSV.as_bytes()));
    assert!(!looks_like_rpc3(&[]));
}

// ---------------------------------------------------------------------------------------
// Properties.

proptest! {
    #[test]
    fn arbitrary_bytes_never_panic_the_reader(bytes in proptest::collection::vec(any::<u8>(), 0..2048)) {
        let _ = read(&bytes);
        let _ = looks_like_rpc3(&bytes);
    }

    #[test]
    fn corrupted_valid_files_never_panic_the_reader(
        edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 0..12),
        cut in any::<prop::sample::Index>(),
        int16 in any::<bool>(),
    ) {
        let encoding = if int16 { Rpc3Encoding::Int16 } else { Rpc3Encoding::Float32 };
        let mut bytes = valid_file(encoding);
        // Most edits go to the header, where the interesting failures are.
        for (position, byte) in edits {
            let index = position.index(4096 + 64);
            if let Some(slot) = bytes.get_mut(index) {
                *slot = byte;
            }
        }
        let length = bytes.len();
        let _ = read(&bytes);
        let _ = read(&bytes[..cut.index(length + 1)]);
    }

    #[test]
    fn finite_data_round_trips_through_both_encodings(
        points in 1_usize..3000,
        channel_count in 1_usize..4,
        seed_values in proptest::collection::vec(-3.0e38_f64..3.0e38, 1..64),
        magnitude in -30_i32..30,
    ) {
        // Channels built from a few drawn values, repeated and scaled, to keep cases fast.
        let channels: Vec<(String, String, Vec<f64>)> = (0..channel_count)
            .map(|number| {
                let values = (0..points)
                    .map(|i| seed_values[(i * (number + 1)) % seed_values.len()] * 10f64.powi(magnitude - 30))
                    .collect();
                (format!("CH_{number}"), "m/s^2".to_string(), values)
            })
            .collect();
        let borrowed = as_borrowed(&channels);
        for encoding in [Rpc3Encoding::Float32, Rpc3Encoding::Int16] {
            let bytes = write(0.001, &borrowed, encoding);
            prop_assert!(bytes.is_ok(), "{:?}", bytes.err());
            let file = read(&bytes.unwrap_or_default());
            prop_assert!(file.is_ok(), "{:?}", file.err());
            let file = file.unwrap_or_else(|_| Rpc3 { delta_t: 0.0, channels: Vec::new(), keywords: Vec::new() });
            prop_assert_eq!(file.channels.len(), channel_count);
            for (index, (channel, (name, _, values))) in file.channels.iter().zip(&channels).enumerate() {
                prop_assert_eq!(&channel.name, name);
                prop_assert_eq!(channel.values.len(), values.len());
                for (&read_value, &value) in channel.values.iter().zip(values) {
                    match encoding {
                        Rpc3Encoding::Float32 => prop_assert_eq!(read_value, f64::from(value as f32)),
                        Rpc3Encoding::Int16 => {
                            let scale = scale_of(&file, index);
                            prop_assert!((read_value - value).abs() <= 0.5 * scale * (1.0 + 1e-9) + value.abs() * 1e-15);
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn written_numbers_read_back_exactly(value in proptest::num::f64::ANY) {
        prop_assume!(value.is_finite());
        let text = format_number(value);
        prop_assert_eq!(text.parse::<f64>().ok().map(f64::to_bits), Some(value.to_bits()));
        prop_assert!(text.contains('.'));
    }
}

// ---------------------------------------------------------------------------------------
// Files for tests/data/rpc3/check_roundtrip.py (the independent reader).

fn write_csv(path: &str, delta_t: f64, channels: &[(String, String, Vec<f64>)]) {
    let mut text = String::from("time");
    for (name, _, _) in channels {
        text.push(',');
        text.push_str(name);
    }
    text.push('\n');
    let points = channels.first().map_or(0, |(_, _, values)| values.len());
    for point in 0..points {
        text.push_str(&format!("{}", point as f64 * delta_t));
        for value in channels.iter().filter_map(|(_, _, values)| values.get(point)) {
            text.push_str(&format!(",{value}"));
        }
        text.push('\n');
    }
    std::fs::write(path, text).expect("write the CSV");
}

/// Writes `/tmp/stow_rpc3_writer_{f32,i16}.rsp` and `/tmp/stow_rpc3_writer.csv` for
/// `python3 tests/data/rpc3/check_roundtrip.py /tmp/stow_rpc3_writer_f32.rsp /tmp/stow_rpc3_writer.csv`.
/// With `STOW_RPC3_DUMP=file.rsp` it also writes what this reader reads from that file to
/// `/tmp/stow_rpc3_dump.csv`, for the same script with `--exact`.
#[test]
#[ignore = "writes files to /tmp for the Python cross-check"]
fn write_files_for_the_python_cross_check() {
    let mut channels = test_channels(5001);
    channels.push((
        "ramp".to_string(),
        "deg/s".to_string(),
        (0..5001).map(|i| i as f64 * 0.125 - 300.0).collect(),
    ));
    let borrowed = as_borrowed(&channels);
    for (encoding, suffix) in [(Rpc3Encoding::Float32, "f32"), (Rpc3Encoding::Int16, "i16")] {
        let bytes = write(0.002, &borrowed, encoding).expect("write");
        std::fs::write(format!("/tmp/stow_rpc3_writer_{suffix}.rsp"), bytes).expect("write the file");
    }
    write_csv("/tmp/stow_rpc3_writer.csv", 0.002, &channels);
    if let Ok(path) = std::env::var("STOW_RPC3_DUMP") {
        let file = read(&std::fs::read(&path).expect("the file to dump")).expect("read the file to dump");
        let dumped: Vec<(String, String, Vec<f64>)> =
            file.channels.into_iter().map(|channel| (channel.name, channel.unit, channel.values)).collect();
        write_csv("/tmp/stow_rpc3_dump.csv", file.delta_t, &dumped);
    }
}
