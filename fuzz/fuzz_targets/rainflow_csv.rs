//! Fuzzes `stow rainflow`'s reader and the counting behind it: any bytes as a CSV whose
//! column `s` is counted with every method and residue option.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stow::fatigue::{CountingMethod, RainflowOptions, Residue, rainflow};

fuzz_target!(|data: &[u8]| {
    let Ok(values) = stow::cli::parse_column(data, "fuzz.csv", "s") else { return };
    for method in [CountingMethod::ThreePoint, CountingMethod::FourPoint] {
        for residue in [Residue::Half, Residue::Repeat, Residue::Discard] {
            let _ = rainflow(&values, &RainflowOptions { method, residue, hysteresis: 0.0 });
        }
    }
});
