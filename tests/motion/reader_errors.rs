//! Bad input: one test per kind, each comparing the whole error value and, for some, the
//! whole message.

use stow::motion::{ColumnSpec, DataError, ImuLayout, Layout, ReadOptions, read_motion};

use super::{GOOD, NAME, read, read_canonical};

#[test]
fn missing_column_names_the_file_and_the_column() {
    let error = read_canonical("t,fx,fy,fz,wx,wy\n0,0,0,9.81,0,0\n1,0,0,9.81,0,0\n").expect_err("no wz");
    assert!(matches!(error, DataError::MissingColumn { ref column, .. } if column == "wz"), "{error:?}");
    assert_eq!(error.to_string(), "input.csv: the header row has no column named `wz`");
}

#[test]
fn some_but_not_all_alpha_columns_is_a_missing_column() {
    let error = read_canonical("t,fx,fy,fz,wx,wy,wz,alpha_x\n0,0,0,9.81,0,0,0,0\n1,0,0,9.81,0,0,0,0\n")
        .expect_err("partial alpha");
    assert!(matches!(error, DataError::MissingColumn { ref column, .. } if column == "alpha_y"), "{error:?}");
}

#[test]
fn duplicated_column_gives_both_indices() {
    let error = read_canonical("t,fx,fy,fz,wx,fx,wy,wz\n0,0,0,9.81,0,0,0,0\n1,0,0,9.81,0,0,0,0\n")
        .expect_err("fx twice");
    assert_eq!(
        error,
        DataError::DuplicateColumn {
            name: NAME.into(),
            column: "fx".into(),
            first_index: 2,
            second_index: 6
        }
    );
    assert_eq!(error.to_string(), "input.csv: the header row names `fx` twice, as columns 2 and 6");
}

#[test]
fn empty_cell_gives_line_and_column() {
    let error =
        read_canonical("t,fx,fy,fz,wx,wy,wz\n0,0,0,9.81,0,0,0\n1,0,, 9.81,0,0,0\n").expect_err("empty fy");
    assert_eq!(
        error,
        DataError::EmptyCell { name: NAME.into(), line: 3, column: "fy".into(), column_index: 3 }
    );
    assert_eq!(error.to_string(), "input.csv: line 3, column 3 (`fy`): the cell is empty");
}

#[test]
fn non_numeric_cell_quotes_the_text() {
    let error =
        read_canonical("t,fx,fy,fz,wx,wy,wz\n0,0,0,9.81,0,0,0\n1,0,0,9.81,abc,0,0\n").expect_err("abc");
    assert_eq!(
        error,
        DataError::NonNumericCell {
            name: NAME.into(),
            line: 3,
            column: "wx".into(),
            column_index: 5,
            text: "abc".into()
        }
    );
    assert_eq!(error.to_string(), "input.csv: line 3, column 5 (`wx`): `abc` is not a number");
    // A decimal comma is not a number either (and splits the row, so quote it).
    let error = read_canonical("t,fx,fy,fz,wx,wy,wz\n0,0,0,9.81,0,0,0\n1,0,0,\"9,81\",0,0,0\n")
        .expect_err("decimal comma");
    assert!(matches!(error, DataError::NonNumericCell { line: 3, column_index: 4, .. }));
}

#[test]
fn non_finite_cells_are_rejected_whatever_their_spelling() {
    for text in ["inf", "-inf", "NaN", "nan", "1e400", "-1e999"] {
        let input = format!("t,fx,fy,fz,wx,wy,wz\n0,0,0,9.81,0,0,0\n1,0,0,{text},0,0,0\n");
        let error = read_canonical(&input).expect_err("non-finite");
        assert_eq!(
            error,
            DataError::NonFiniteCell {
                name: NAME.into(),
                line: 3,
                column: "fz".into(),
                column_index: 4,
                text: text.into()
            }
        );
    }
}

#[test]
fn a_unit_factor_that_overflows_a_cell_is_rejected() {
    let mut layout = ImuLayout::default();
    layout.accelerometer[0] = ColumnSpec::scaled("ax", 1e300);
    let input = "time,wx,wy,wz,ax,ay,az\n0,0,0,0,1e10,0,9.81\n1,0,0,0,0,0,9.81\n";
    let error = read(input, &Layout::Imu(layout)).expect_err("overflow");
    assert_eq!(
        error,
        DataError::ScaledCellNotFinite {
            name: NAME.into(),
            line: 2,
            column: "ax".into(),
            column_index: 5,
            text: "1e10".into(),
            factor: 1e300
        }
    );
}

#[test]
fn time_must_increase_strictly() {
    let error =
        read_canonical("t,fx,fy,fz,wx,wy,wz\n0,0,0,9.81,0,0,0\n0.5,0,0,9.81,0,0,0\n0.5,0,0,9.81,0,0,0\n")
            .expect_err("repeated time");
    assert_eq!(
        error,
        DataError::TimeNotIncreasing {
            name: NAME.into(),
            line: 4,
            column: "t".into(),
            column_index: 1,
            previous: 0.5,
            value: 0.5
        }
    );
    assert_eq!(
        error.to_string(),
        "input.csv: line 4, column 1 (`t`): time 0.5 s does not come after the previous \
         row's 0.5 s (time must increase strictly)"
    );
    let decreasing = read_canonical("t,fx,fy,fz,wx,wy,wz\n1,0,0,9.81,0,0,0\n0,0,0,9.81,0,0,0\n");
    assert!(matches!(decreasing, Err(DataError::TimeNotIncreasing { line: 3, .. })));
}

#[test]
fn fewer_than_two_data_rows() {
    assert_eq!(
        read_canonical("t,fx,fy,fz,wx,wy,wz\n0,0,0,9.81,0,0,0\n"),
        Err(DataError::TooFewRows { name: NAME.into(), rows: 1 })
    );
    assert_eq!(
        read_canonical("t,fx,fy,fz,wx,wy,wz\n"),
        Err(DataError::TooFewRows { name: NAME.into(), rows: 0 })
    );
}

#[test]
fn missing_header_for_empty_input_or_a_numeric_first_line() {
    let expected = Err(DataError::MissingHeader { name: NAME.into() });
    assert_eq!(read_canonical(""), expected);
    assert_eq!(read_canonical("0,0,0,9.81,0,0,0\n1,0,0,9.81,0,0,0\n"), expected);
}

#[test]
fn ragged_rows_give_the_counts() {
    let error =
        read_canonical("t,fx,fy,fz,wx,wy,wz\n0,0,0,9.81,0,0,0\n1,0,0,9.81,0,0\n").expect_err("short row");
    assert_eq!(error, DataError::RaggedRow { name: NAME.into(), line: 3, expected: 7, found: 6 });
    assert_eq!(error.to_string(), "input.csv: line 3: 6 cells, but the header row has 7");
}

#[test]
fn window_outside_the_data_is_an_error() {
    let options = ReadOptions { from: Some(-1.0), ..ReadOptions::default() };
    let error =
        read_motion(GOOD.as_bytes(), NAME, &Layout::default(), &options).expect_err("starts before the data");
    assert_eq!(
        error,
        DataError::WindowOutsideData { name: NAME.into(), from: -1.0, to: 0.02, start: 0.0, end: 0.02 }
    );
    assert_eq!(
        error.to_string(),
        "input.csv: the window from -1 s to 0.02 s is not inside the data, which runs from \
         0 s to 0.02 s"
    );
    let options = ReadOptions { from: Some(0.02), ..ReadOptions::default() };
    assert!(matches!(
        read_motion(GOOD.as_bytes(), NAME, &Layout::default(), &options),
        Err(DataError::WindowOutsideData { .. })
    ));
}

#[test]
fn invalid_options_are_errors_before_any_reading() {
    let cases = [
        ReadOptions { repeat: 0, ..ReadOptions::default() },
        ReadOptions { scale: -2.0, ..ReadOptions::default() },
        ReadOptions { from: Some(2.0), to: Some(1.0), ..ReadOptions::default() },
        ReadOptions { to: Some(f64::NAN), ..ReadOptions::default() },
        ReadOptions { spike_threshold: Some(0.0), ..ReadOptions::default() },
    ];
    for options in cases {
        // Even unparseable input reports the option first.
        let error = read_motion(&b"garbage"[..], NAME, &Layout::default(), &options);
        assert!(matches!(error, Err(DataError::InvalidOption { .. })), "{options:?}");
    }
    let error =
        read_motion(&b""[..], NAME, &Layout::default(), &ReadOptions { repeat: 0, ..ReadOptions::default() })
            .expect_err("repeat 0");
    assert_eq!(error.to_string(), "input.csv: option `repeat` is 0, but it must be at least 1");
    let layout = ImuLayout { time: ColumnSpec::scaled("time", 0.0), ..ImuLayout::default() };
    assert!(matches!(read(GOOD, &Layout::Imu(layout)), Err(DataError::InvalidOption { .. })));
}

#[test]
fn an_io_error_while_reading_is_unreadable() {
    struct Failing;
    impl std::io::Read for Failing {
        fn read(&mut self, _: &mut [u8]) -> std::io::Result<usize> {
            Err(std::io::Error::other("disk on fire"))
        }
    }
    let error =
        read_motion(Failing, NAME, &Layout::default(), &ReadOptions::default()).expect_err("io error");
    assert!(matches!(error, DataError::Unreadable { ref name, .. } if name == NAME));
    assert!(error.to_string().starts_with("input.csv: could not be read: "));
    // The caller's own error for a file it could not open.
    assert_eq!(DataError::MissingFile { name: "course.csv".into() }.to_string(), "course.csv: no such file");
}

#[test]
fn derived_channels_that_overflow_name_the_row() {
    // Two time stamps 1e-300 s apart make the difference quotient of ω infinite.
    let error = read_canonical("t,fx,fy,fz,wx,wy,wz\n0,0,0,9.81,0,0,0\n1e-300,0,0,9.81,1e10,0,0\n")
        .expect_err("overflowing derivative");
    assert_eq!(error, DataError::DerivedNotFinite { name: NAME.into(), line: 2, channel: "alpha_x" });
}
