//! Every CSV reader of the crate numbers lines the same way: a bad value after blank lines is
//! reported at the line an editor shows, in a motion table, a fit's reference, a hot-spot
//! table, a sweep shard and the column `stow rainflow` counts.

use crate::motion::{Layout, ReadOptions, read_motion_bytes};

/// The header, one good row, two blank lines, and `zz` in the second column of line 5.
fn with_blank_lines(header: &str, good: &str, bad: &str) -> String {
    format!("{header}\n{good}\n\n\n{bad}\n")
}

#[test]
fn a_bad_value_after_blank_lines_is_on_the_same_line_in_every_reader() {
    let motion = with_blank_lines("t,fx,fy,fz,wx,wy,wz", "0,0,0,9.81,0,0,0", "0.001,zz,0,9.81,0,0,0");
    let error = read_motion_bytes(motion.as_bytes(), "m.csv", &Layout::default(), &ReadOptions::default())
        .expect_err("a bad cell");
    assert_eq!(error.to_string(), "m.csv: line 5, column 2 (`fx`): `zz` is not a number");

    let reference = with_blank_lines("t [s],contact [N]", "0,1", "0.001,zz");
    let error = crate::study::reference::read(&reference, "contact").expect_err("a bad cell");
    assert_eq!(error.to_string(), "line 5, column 2 (`contact [N]`): `zz` is not a number");

    let hotspots = with_blank_lines("location,load [MPa/N]", "weld,0.1", "bolt,zz");
    let error = crate::sema::hotspots::parse(hotspots.as_bytes(), "h.csv").expect_err("a bad cell");
    assert_eq!(error, "line 5, column 2 (`load [MPa/N]`): `zz` is not a number");

    let rainflow = with_blank_lines("t [s],s [MPa]", "0,1", "1,zz");
    let error = crate::cli::parse_column(rainflow.as_bytes(), "r.csv", "s").expect_err("a bad cell");
    assert_eq!(error.message(), "r.csv: line 5, column 2 (`s [MPa]`): `zz` is not a number");

    let shard = with_blank_lines(
        "variant,k [N/m],x.max [m],x.rms [m],error,study,variants",
        "0,1,2,3,,0123456789abcdef,2",
        "1,zz,2,3,,0123456789abcdef,2",
    );
    let error = crate::study::table::merge(&[("s.csv".to_string(), shard)]).expect_err("a bad cell");
    assert_eq!(error.to_string(), "`s.csv` line 5: the cell `zz` of `k [N/m]` must be a number");
}

#[test]
fn a_ragged_row_after_blank_lines_is_on_the_same_line_in_every_reader() {
    let motion = with_blank_lines("t,fx,fy,fz,wx,wy,wz", "0,0,0,9.81,0,0,0", "0.001,0");
    let error = read_motion_bytes(motion.as_bytes(), "m.csv", &Layout::default(), &ReadOptions::default())
        .expect_err("a short row");
    assert_eq!(error.to_string(), "m.csv: line 5: 2 cells, but the header row has 7");
    let reference =
        crate::study::reference::read(&with_blank_lines("t,f", "0,1", "1"), "f").expect_err("short");
    assert_eq!(reference.to_string(), "line 5: 1 cells, but the header row has 2");
    let hotspots =
        crate::sema::hotspots::parse(with_blank_lines("location,a [MPa]", "w,1", "b").as_bytes(), "h")
            .expect_err("short");
    assert_eq!(hotspots, "line 5: 1 cells, but the header row has 2");
    let rainflow = crate::cli::parse_column(with_blank_lines("t,s", "0,1", "1").as_bytes(), "r.csv", "s")
        .expect_err("short");
    assert_eq!(rainflow.message(), "r.csv: line 5: 1 cells, but the header row has 2");
    let shard = with_blank_lines("variant,k [N/m],error,study,variants", "0,1,,0123456789abcdef,2", "1,1");
    let merge = crate::study::table::merge(&[("s.csv".to_string(), shard)]).expect_err("short");
    assert_eq!(merge.to_string(), "`s.csv` line 5: 2 cells, but the header row has 5");
}
