//! Fuzzes the RPC III reader and writer: any bytes into `read`; whatever it reads is written
//! back in both encodings and read again, and must come back with the same channels, exactly
//! (float32) or within half a quantisation step (int16). Errors from `read` are fine; a
//! panic, a hang, or a write error other than the ones a readable file can provoke is not.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stow::data::rpc3::{Rpc3Encoding, Rpc3Error, read, write};

fuzz_target!(|data: &[u8]| {
    let Ok(file) = read(data) else { return };
    let channels: Vec<(&str, &str, &[f64])> = file
        .channels
        .iter()
        .map(|channel| (channel.name.as_str(), channel.unit.as_str(), channel.values.as_slice()))
        .collect();
    for encoding in [Rpc3Encoding::Float32, Rpc3Encoding::Int16] {
        let bytes = match write(file.delta_t, &channels, encoding) {
            Ok(bytes) => bytes,
            // What a readable file may still hold that the writer refuses: no points, a
            // description it would not read back as written, values too large for float32
            // or too small or too large for a 16-bit scale.
            Err(
                Rpc3Error::NoPoints
                | Rpc3Error::InvalidText { .. }
                | Rpc3Error::NotRepresentable { .. }
                | Rpc3Error::TooSmallForInt16 { .. }
                | Rpc3Error::TooLargeForInt16 { .. },
            ) => continue,
            Err(error) => panic!("a file that reads could not be written: {error}"),
        };
        let again = match read(&bytes) {
            Ok(again) => again,
            Err(error) => panic!("a written file could not be read: {error}"),
        };
        assert_eq!(again.delta_t, file.delta_t);
        assert_eq!(again.channels.len(), file.channels.len());
        for (number, (before, after)) in file.channels.iter().zip(&again.channels).enumerate() {
            assert_eq!((&before.name, &before.unit), (&after.name, &after.unit));
            assert_eq!(before.values.len(), after.values.len());
            let scale_keyword = format!("SCALE.CHAN_{}", number + 1);
            let scale: f64 = again
                .keywords
                .iter()
                .find(|(keyword, _)| *keyword == scale_keyword)
                .and_then(|(_, value)| value.parse().ok())
                .unwrap_or(f64::NAN);
            for (&value, &read_back) in before.values.iter().zip(&after.values) {
                match encoding {
                    Rpc3Encoding::Float32 => assert_eq!(read_back, f64::from(value as f32)),
                    Rpc3Encoding::Int16 => assert!(
                        (read_back - value).abs() <= 0.5 * scale * (1.0 + 1e-9) + value.abs() * 1e-15,
                        "{value} read back as {read_back} with scale {scale}"
                    ),
                }
            }
        }
    }
});
