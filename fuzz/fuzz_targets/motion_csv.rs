//! Fuzzes the motion-table readers: any bytes as a CSV, in each of the three layouts, with
//! and without a window and repetitions. Errors are fine; panics and hangs are not.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stow::motion::{ImuLayout, KinematicsLayout, Layout, ReadOptions, read_motion};

fuzz_target!(|data: &[u8]| {
    let Some((&selector, csv)) = data.split_first() else { return };
    let layout = match selector % 3 {
        0 => Layout::default(),
        1 => Layout::Imu(ImuLayout::default()),
        _ => Layout::Kinematics(KinematicsLayout::default()),
    };
    let options = match selector / 3 % 3 {
        0 => ReadOptions::default(),
        1 => ReadOptions { from: Some(0.01), to: Some(0.05), ..ReadOptions::default() },
        _ => ReadOptions { repeat: 3, scale: 1.5, ..ReadOptions::default() },
    };
    let _ = read_motion(csv, "fuzz.csv", &layout, &options);
});
