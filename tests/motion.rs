//! Integration tests of the motion module through its public API, one file per area:
//! bad input and its errors, layouts and the writer, spikes and the BorealTC logs (skipped
//! with a note when the shared data folder is absent), and the synthetic course.

mod borealtc;
mod course;
mod layouts;
mod reader_errors;

use stow::motion::{DataError, Layout, MotionTable, ReadOptions, read_motion};

/// Display name used for in-memory inputs.
const NAME: &str = "input.csv";

/// A short valid canonical input: three rows at 100 Hz.
const GOOD: &str =
    "t,fx,fy,fz,wx,wy,wz\n0,0,0,9.81,0,0,0\n0.01,0.1,0,9.8,0.01,0,0\n0.02,0.2,0,9.79,0.02,0,0\n";

fn read(text: &str, layout: &Layout) -> Result<MotionTable, DataError> {
    read_motion(text.as_bytes(), NAME, layout, &ReadOptions::default()).map(|read| read.table)
}

fn read_canonical(text: &str) -> Result<MotionTable, DataError> {
    read(text, &Layout::default())
}
