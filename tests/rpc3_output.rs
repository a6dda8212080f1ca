//! RPC III out of `stow`: `run --out DIR --rpc3` writes `timeseries.rsp` and `course -o
//! FILE.rsp` writes the course, each read back (by `stow::data::rpc3::read`, itself checked
//! against files of the independent `rpc3-file`) against the CSV the same command writes: the
//! same channels, names, units and interval, and every value the CSV's rounded to float32.

use std::path::Path;
use std::process::{Command, Output};

use stow::data::rpc3;

use crate::fit::tempdir;
use crate::support::crate_root;

fn stow(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stow"))
        .args(args)
        .current_dir(crate_root())
        .output()
        .expect("the stow binary runs")
}

/// A CSV's header and its columns of numbers.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
    let mut columns = vec![Vec::new(); header.len()];
    for line in lines {
        for (column, cell) in columns.iter_mut().zip(line.split(',')) {
            column.push(cell.parse::<f64>().unwrap());
        }
    }
    (header, columns)
}

/// Each channel of `file` holds its CSV column rounded to float32, bit for bit.
fn assert_float32_of(file: &rpc3::Rpc3, columns: &[Vec<f64>]) {
    assert_eq!(file.channels.len(), columns.len());
    for (channel, column) in file.channels.iter().zip(columns) {
        assert_eq!(channel.values.len(), column.len(), "{}", channel.name);
        for (i, (&got, &want)) in channel.values.iter().zip(column).enumerate() {
            assert_eq!(got, want as f32 as f64, "{} point {i}", channel.name);
        }
    }
}

#[test]
fn a_run_writes_its_samples_as_rpc3_beside_the_csv() {
    let dir = tempdir("rpc3_run");
    let out = dir.join("drop");
    let o = stow(&["run", "models/drop_test.stow", "--out", out.to_str().unwrap(), "--rpc3", "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, columns) = read_csv(&out.join("timeseries.csv"));
    let file = rpc3::read(&std::fs::read(out.join("timeseries.rsp")).unwrap()).unwrap();
    // The CSV's `t [s]` column is the RPC file's interval.
    let times = &columns[0];
    assert_eq!(header[0], "t [s]");
    let expected_dt = times[1] - times[0];
    assert!((file.delta_t - expected_dt).abs() <= 1e-15, "{} against {expected_dt}", file.delta_t);
    let names: Vec<String> = file.channels.iter().map(|c| format!("{} [{}]", c.name, c.unit)).collect();
    assert_eq!(names, header[1..]);
    assert_float32_of(&file, &columns[1..]);
    assert!(file.keywords.iter().any(|(k, v)| k == "DATA_TYPE" && v == "FLOATING_POINT"));
}

#[test]
fn a_course_is_written_as_rpc3_when_its_name_says_so() {
    let dir = tempdir("rpc3_course");
    let (csv, rsp) = (dir.join("course.csv"), dir.join("course.RSP"));
    for target in [&csv, &rsp] {
        let o = stow(&[
            "course",
            "--class",
            "E",
            "--speed",
            "21mph",
            "--length",
            "30m",
            "--seed",
            "3",
            "-o",
            target.to_str().unwrap(),
            "--quiet",
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (header, columns) = read_csv(&csv);
    let file = rpc3::read(&std::fs::read(&rsp).unwrap()).unwrap();
    let names: Vec<&str> = file.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, header[1..].iter().map(String::as_str).collect::<Vec<_>>());
    let units: Vec<&str> = file.channels.iter().map(|c| c.unit.as_str()).collect();
    assert_eq!(
        units,
        ["m/s^2", "m/s^2", "m/s^2", "rad/s", "rad/s", "rad/s", "rad/s^2", "rad/s^2", "rad/s^2"]
    );
    let dt = columns[0][1] - columns[0][0];
    assert!((file.delta_t - dt).abs() <= 1e-12 * dt, "{} against {dt}", file.delta_t);
    assert_float32_of(&file, &columns[1..]);
}

#[test]
fn rpc3_needs_an_out_folder() {
    let o = stow(&["run", "models/drop_test.stow", "--rpc3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--out"), "{}", String::from_utf8_lossy(&o.stderr));
}
