//! Spike warnings through the reader, and the real BorealTC IMU logs.

use std::path::PathBuf;

use stow::motion::{ImuLayout, Layout, MotionRead, ReadOptions, STANDARD_GRAVITY, read_motion};

use super::NAME;

#[test]
fn the_reader_reports_a_planted_spike_by_line_and_column() {
    let mut text = String::from("time,wx,wy,wz,ax,ay,az\n");
    for k in 0..500 {
        let t = k as f64 * 0.01;
        let wobble = (t * 7.0).sin() * 0.3 + ((k * 7919) % 13) as f64 * 0.01;
        let ay = if k == 321 { -60.0 } else { wobble };
        text.push_str(&format!("{t},0.01,0.02,0.03,{wobble},{ay},9.8\n"));
    }
    let read =
        read_motion(text.as_bytes(), NAME, &Layout::Imu(ImuLayout::default()), &ReadOptions::default())
            .expect("valid");
    assert_eq!(read.spikes.len(), 1, "{:?}", read.spikes);
    let spike = &read.spikes[0];
    assert_eq!((spike.line, spike.column.as_str(), spike.column_index), (323, "ay", 6));
    assert_eq!(spike.value, -60.0);
    // A window that excludes the spike drops the warning; the motion is unchanged by it.
    let options = ReadOptions { to: Some(3.0), ..ReadOptions::default() };
    let windowed =
        read_motion(text.as_bytes(), NAME, &Layout::Imu(ImuLayout::default()), &options).expect("valid");
    assert!(windowed.spikes.is_empty());
}

/// The BorealTC folder: `STOW_BOREALTC_DIR`, else `../shared/data/borealtc` beside the
/// crate (the main repository's layout), else `/work/shared/data/borealtc`.
fn borealtc_folder() -> Option<PathBuf> {
    let candidates = [
        std::env::var_os("STOW_BOREALTC_DIR").map(PathBuf::from),
        Some(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/data/borealtc")),
        Some(PathBuf::from("/work/shared/data/borealtc")),
    ];
    candidates.into_iter().flatten().find(|path| path.is_dir())
}

fn read_borealtc(file: &str) -> Option<MotionRead> {
    let Some(folder) = borealtc_folder() else {
        println!("note: BorealTC data folder not found; skipping the test of {file}");
        return None;
    };
    let bytes = std::fs::read(folder.join(file)).expect("a file of the shared data set");
    Some(
        read_motion(&bytes[..], file, &Layout::Imu(ImuLayout::default()), &ReadOptions::default())
            .expect("the BorealTC logs are valid IMU logs"),
    )
}

#[test]
fn borealtc_snow_log_flags_the_minus_88_spike() {
    let Some(read) = read_borealtc("snow_imu_00.csv") else {
        return;
    };
    assert_eq!(read.table.len(), 2326);
    let spike = read
        .spikes
        .iter()
        .find(|spike| spike.column == "ay" && spike.value < -80.0)
        .expect("the ay ≈ −88 m/s² sample is flagged");
    assert_eq!((spike.line, spike.column_index), (1276, 6));
    assert!((spike.value + 87.835_608_065_626_25).abs() < 1e-12);
    println!("snow log: {} spike warnings", read.spikes.len());
    for spike in &read.spikes {
        println!("  {spike}");
    }
}

#[test]
fn borealtc_logs_read_with_gravity_in_fz() {
    for file in ["asphalt_imu_02.csv", "sandy_loam_imu_10.csv", "snow_imu_00.csv"] {
        let Some(read) = read_borealtc(file) else {
            return;
        };
        // Gravity dominates the mean specific force and lands in fz (the logs are of a
        // small robot driving on slopes, so the mean is tilted by up to about 10°).
        let mean = read.table.mean_specific_force();
        assert!(mean[2] > 0.9 * STANDARD_GRAVITY, "{file}: mean f {mean:?}");
        assert!(mean[0].abs() < 0.2 * STANDARD_GRAVITY, "{file}: mean f {mean:?}");
        assert!(mean[1].abs() < 0.2 * STANDARD_GRAVITY, "{file}: mean f {mean:?}");
        assert!((read.table.times()[1] - 0.01).abs() < 1e-12);
        println!("{file}: {} rows, {} spike warnings", read.table.len(), read.spikes.len());
    }
}
