//! The modal file reader against hand-computed values: SI conversion of every column by its
//! own unit, any column order, and a located error for each way a file can be wrong.

use super::*;

/// The issue's header, with two modes in SI units.
const SI: &str = "mode,f [Hz],zeta,gamma_1 [kg^0.5],gamma_2 [kg^0.5],gamma_3 [kg^0.5],phi:floor_centre [kg^-0.5],phi:corner [kg^-0.5],stress:bolt_hole [MPa/(kg^0.5*m)],stress:weld [MPa/(kg^0.5*m)]
7,41.5,0.02,0.5,-1.25,3.75,0.125,-0.0625,12.5,-3
8,96,0.03,0,0.25,-1.5,0.0625,0.25,-4,2.5
";

fn read_text(text: &str) -> Result<ModalData, CsvError> {
    read(text.as_bytes(), "box_modes.csv")
}

/// The error's message as a user sees it, file and place included.
fn error_of(text: &str) -> String {
    read_text(text).expect_err("a bad modal file").to_string()
}

/// Relative agreement to a few units in the last place.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs())
}

#[test]
fn the_issues_file_reads_in_si() {
    let data = read_text(SI).expect("a good file");
    assert_eq!(
        data.modes,
        vec![
            ModalMode {
                label: "7".into(),
                frequency: 41.5,
                damping: 0.02,
                participation: [0.5, -1.25, 3.75]
            },
            ModalMode { label: "8".into(), frequency: 96.0, damping: 0.03, participation: [0.0, 0.25, -1.5] },
        ]
    );
    assert_eq!(
        data.points,
        vec![
            ModalShape { name: "floor_centre".into(), values: vec![0.125, 0.0625] },
            ModalShape { name: "corner".into(), values: vec![-0.0625, 0.25] },
        ]
    );
    assert_eq!(
        data.hotspots,
        vec![
            ModalShape { name: "bolt_hole".into(), values: vec![12.5e6, -4e6] },
            ModalShape { name: "weld".into(), values: vec![-3e6, 2.5e6] },
        ]
    );
}

#[test]
fn a_file_in_newtons_millimetres_and_tonnes_reads_as_one_in_kilograms_and_metres() {
    // The same two modes as `SI`, each column in N-mm-t units: a value v in SI is
    // v / factor in the file's unit.
    let root_tonne = 1000f64.sqrt();
    let gamma = |si: f64| si / root_tonne; // t^0.5
    let phi = |si: f64| si * root_tonne; // t^-0.5
    let stress = |si_mpa: f64| si_mpa * (root_tonne * 1e-3); // MPa/(t^0.5*mm)
    let nastran = format!(
        "mode,f [kHz],zeta [-],gamma_1 [t^0.5],gamma_2 [tonne^0.5],gamma_3 [t^0.5],phi:floor_centre [t^-0.5],phi:corner [tonne^-0.5],stress:bolt_hole [MPa/(t^0.5*mm)],stress:weld [N/mm^2/(t^0.5*mm)]\n\
         7,0.0415,0.02,{},{},{},{},{},{},{}\n8,0.096,0.03,{},{},{},{},{},{},{}\n",
        gamma(0.5),
        gamma(-1.25),
        gamma(3.75),
        phi(0.125),
        phi(-0.0625),
        stress(12.5),
        stress(-3.0),
        gamma(0.0),
        gamma(0.25),
        gamma(-1.5),
        phi(0.0625),
        phi(0.25),
        stress(-4.0),
        stress(2.5),
    );
    let converted = read_text(&nastran).expect("a file in N, mm, t");
    let si = read_text(SI).expect("a file in SI");
    assert_eq!(converted.modes.len(), 2);
    for (a, b) in converted.modes.iter().zip(&si.modes) {
        assert_eq!(a.label, b.label);
        assert!(close(a.frequency, b.frequency), "{} {}", a.frequency, b.frequency);
        assert_eq!(a.damping, b.damping);
        for axis in 0..3 {
            assert!(close(a.participation[axis], b.participation[axis]), "{a:?} {b:?}");
        }
    }
    for (a, b) in converted.points.iter().chain(&converted.hotspots).zip(si.points.iter().chain(&si.hotspots))
    {
        assert_eq!(a.name, b.name);
        for (x, y) in a.values.iter().zip(&b.values) {
            assert!(close(*x, *y), "{}: {x} {y}", a.name);
        }
    }
    // The two factors of the brief, one unit each.
    let one = "mode,f [Hz],zeta,gamma_1 [t^0.5],gamma_2 [kg^0.5],gamma_3 [kg^0.5],stress:h [MPa/(t^0.5*mm)]\n1,10,0,1,0,0,1\n";
    let data = read_text(one).expect("a good file");
    assert_eq!(data.modes[0].participation[0], 1000f64.sqrt());
    assert!(close(data.hotspots[0].values[0], 1e6 / (1000f64.sqrt() * 1e-3)));
}

#[test]
fn columns_come_in_any_order_after_mode_and_points_and_hot_spots_may_be_absent() {
    let shuffled = "mode,stress:weld [MPa/(kg^0.5*m)],gamma_3 [kg^0.5],phi:corner [kg^-0.5],zeta,stress:bolt_hole [MPa/(kg^0.5*m)],gamma_1 [kg^0.5],f [Hz],phi:floor_centre [kg^-0.5],gamma_2 [kg^0.5]
7,-3,3.75,-0.0625,0.02,12.5,0.5,41.5,0.125,-1.25
8,2.5,-1.5,0.25,0.03,-4,0,96,0.0625,0.25
";
    let data = read_text(shuffled).expect("a good file");
    let si = read_text(SI).expect("a good file");
    assert_eq!(data.modes, si.modes);
    // Names keep the file's order.
    let names: Vec<&str> = data.points.iter().chain(&data.hotspots).map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["corner", "floor_centre", "weld", "bolt_hole"]);
    assert_eq!(data.points[0], si.points[1]);
    assert_eq!(data.hotspots[0], si.hotspots[1]);
    let bare =
        read_text("mode,f [Hz],zeta,gamma_1 [kg^0.5],gamma_2 [kg^0.5],gamma_3 [kg^0.5]\n1,12,0.01,1,2,3\n")
            .expect("no points, no hot spots");
    assert_eq!((bare.modes.len(), bare.points.len(), bare.hotspots.len()), (1, 0, 0));
}

/// `SI`'s header with `column` in place of `replaced`.
fn with_header(replaced: &str, column: &str) -> String {
    assert!(SI.contains(replaced));
    SI.replacen(replaced, column, 1)
}

#[test]
fn a_missing_required_column_is_named() {
    let no_f = "mode,zeta,gamma_1 [kg^0.5],gamma_2 [kg^0.5],gamma_3 [kg^0.5]\n1,0.01,1,2,3\n";
    assert_eq!(
        error_of(no_f),
        "box_modes.csv: line 1: the modal file has no column `f [Hz]`, the natural frequency of each mode"
    );
    let no_zeta = "mode,f [Hz],gamma_1 [kg^0.5],gamma_2 [kg^0.5],gamma_3 [kg^0.5]\n1,10,1,2,3\n";
    assert_eq!(
        error_of(no_zeta),
        "box_modes.csv: line 1: the modal file has no column `zeta`, the damping ratio of each mode"
    );
    let no_gamma_2 = "mode,f [Hz],zeta,gamma_1 [kg^0.5],gamma_3 [kg^0.5]\n1,10,0,1,3\n";
    assert_eq!(
        error_of(no_gamma_2),
        "box_modes.csv: line 1: the modal file has no column `gamma_2 [kg^0.5]`, the participation factor of each mode along e2"
    );
}

#[test]
fn an_unknown_column_suggests_the_right_form() {
    let tail = "; its columns are `mode` first, then `f [Hz]`, `zeta`, `gamma_1` to `gamma_3` [kg^0.5], `phi:POINT [kg^-0.5]` and `stress:HOTSPOT [MPa/(kg^0.5*m)]`";
    assert_eq!(
        error_of(&with_header("f [Hz]", "freq [Hz]")),
        format!(
            "box_modes.csv: line 1, column 2 (`freq [Hz]`): `freq` is not a column of a modal file (did you mean `f [Hz]`?){tail}"
        )
    );
    assert_eq!(
        error_of(&with_header("phi:corner", "phi_corner")),
        format!(
            "box_modes.csv: line 1, column 8 (`phi_corner [kg^-0.5]`): `phi_corner` is not a column of a modal file (did you mean `phi:corner`?){tail}"
        )
    );
    assert!(error_of(&with_header("gamma_1", "gamma1")).contains("(did you mean `gamma_1`?)"));
    assert!(error_of(&with_header("stress:weld", "stres:weld")).contains("(did you mean `stress:weld`?)"));
    assert!(error_of(&with_header("zeta", "damping")).contains("(did you mean `zeta`?)"));
    assert_eq!(
        error_of(&with_header("zeta", "temperature")),
        format!(
            "box_modes.csv: line 1, column 3 (`temperature`): `temperature` is not a column of a modal file{tail}"
        )
    );
    assert_eq!(
        error_of("f [Hz],mode\n1,2\n"),
        "box_modes.csv: line 1, column 1 (`f [Hz]`): the first column must be `mode`, the label of each mode, not `f [Hz]`"
    );
    assert_eq!(
        error_of(&with_header("mode", "mode [Hz]")),
        "box_modes.csv: line 1, column 1 (`mode [Hz]`): the `mode` column holds labels and takes no unit"
    );
    assert!(
        error_of(&with_header("zeta", "mode")).contains("the column `mode` must be the first, and only once")
    );
}

#[test]
fn a_column_or_a_name_twice_is_refused() {
    assert_eq!(
        error_of(&with_header("zeta", "f [kHz]")),
        "box_modes.csv: line 1, column 3 (`f [kHz]`): the column `f` appears twice, as columns 2 and 3"
    );
    assert_eq!(
        error_of(&with_header("phi:corner", "phi:floor_centre")),
        "box_modes.csv: line 1, column 8 (`phi:floor_centre [kg^-0.5]`): the contact point `floor_centre` has two `phi:` columns"
    );
    assert!(
        error_of(&with_header("stress:weld", "stress:bolt_hole"))
            .contains("the hot spot `bolt_hole` has two `stress:` columns")
    );
    // A point and a hot spot may share a name: they are different things at one place.
    assert!(read_text(&with_header("stress:weld", "stress:corner")).is_ok());
}

#[test]
fn a_unit_of_the_wrong_dimension_says_the_expected_one() {
    assert_eq!(
        error_of(&with_header("phi:corner [kg^-0.5]", "phi:corner [kg^0.5]")),
        "box_modes.csv: line 1, column 8 (`phi:corner [kg^0.5]`): `kg^0.5` is a quantity in kg^0.5, but a point's mode shape is in kg^-0.5 (mass^-1/2), such as `[kg^-0.5]` or `[t^-0.5]`"
    );
    assert_eq!(
        error_of(&with_header("gamma_1 [kg^0.5]", "gamma_1 [kg]")),
        "box_modes.csv: line 1, column 4 (`gamma_1 [kg]`): `kg` is a mass (kg), but a participation factor is in kg^0.5 (mass^1/2), such as `[kg^0.5]` or `[t^0.5]`"
    );
    assert_eq!(
        error_of(&with_header("f [Hz]", "f [s]")),
        "box_modes.csv: line 1, column 2 (`f [s]`): `s` is a time (s), but a frequency is in Hz, such as `f [Hz]`"
    );
    assert!(
        error_of(&with_header("stress:weld [MPa/(kg^0.5*m)]", "stress:weld [MPa]"))
            .contains("`MPa` is a stress (Pa), but a modal stress is in Pa per unit modal coordinate, such as `[MPa/(kg^0.5*m)]`")
    );
    assert_eq!(
        error_of(&with_header("gamma_3 [kg^0.5]", "gamma_3 [furlong^0.5]")),
        "box_modes.csv: line 1, column 6 (`gamma_3 [furlong^0.5]`): `furlong` is not a unit"
    );
}

#[test]
fn units_are_the_contract_f_needs_one_and_zeta_takes_none() {
    assert_eq!(
        error_of(&with_header("f [Hz]", "f")),
        "box_modes.csv: line 1, column 2 (`f`): the column `f` needs a unit in `[...]`: a frequency is in Hz, such as `f [Hz]`"
    );
    assert!(
        error_of(&with_header("phi:corner [kg^-0.5]", "phi:corner"))
            .contains("the column `phi:corner` needs a unit")
    );
    assert_eq!(
        error_of(&with_header("zeta", "zeta [%]")),
        "box_modes.csv: line 1, column 3 (`zeta [%]`): `%` is no unit for `zeta`: the damping ratio is a plain number; write `zeta` or `zeta [-]`"
    );
    assert!(read_text(&with_header("zeta", "zeta [-]")).is_ok());
    // Angles are plain numbers to the language: rad/s must not pass for Hz.
    assert_eq!(
        error_of(&with_header("f [Hz]", "f [rad/s]")),
        "box_modes.csv: line 1, column 2 (`f [rad/s]`): `rad/s` is an angular rate, but `f` is in cycles per second: give `f [Hz]` (ω / 2π)"
    );
    assert!(
        error_of(&with_header("gamma_1 [kg^0.5]", "gamma_1 [kg^0.5*deg]"))
            .contains("`kg^0.5*deg` has an angle")
    );
    // 1/s is a frequency too.
    assert_eq!(read_text(&with_header("f [Hz]", "f [1/s]")).unwrap().modes[0].frequency, 41.5);
}

/// `SI` with its first data row's cell `column` (0-based) replaced by `cell`.
fn with_cell(column: usize, cell: &str) -> String {
    let mut lines: Vec<String> = SI.lines().map(str::to_string).collect();
    let mut cells: Vec<&str> = lines[1].split(',').collect();
    cells[column] = cell;
    lines[1] = cells.join(",");
    lines.join("\n") + "\n"
}

#[test]
fn a_frequency_must_be_above_zero_and_a_damping_ratio_below_one() {
    assert_eq!(
        error_of(&with_cell(1, "0")),
        "box_modes.csv: line 2, column 2 (`f [Hz]`): a frequency of `0` is a rigid-body mode: the structure must be bolted at its mount, where a normal-modes run has no zero frequency"
    );
    assert_eq!(
        error_of(&with_cell(1, "-12")),
        "box_modes.csv: line 2, column 2 (`f [Hz]`): a frequency of `-12` is negative: a natural frequency is above 0"
    );
    for (cell, hertz) in [("1e160", "1e160"), ("1e-10", "1e-10"), ("2e9", "2e9")] {
        assert_eq!(
            error_of(&with_cell(1, cell)),
            format!(
                "box_modes.csv: line 2, column 2 (`f [Hz]`): a frequency of `{cell}` ({hertz} Hz) is outside the range of a structure's modes, 1 mHz to 1 GHz: below, the structure is not held at its mount; above, no integrator can follow the mode"
            )
        );
    }
    assert_eq!(
        error_of(&with_cell(1, "inf")),
        "box_modes.csv: line 2, column 2 (`f [Hz]`): `inf` is not a finite number"
    );
    assert_eq!(
        error_of(&with_cell(2, "1")),
        "box_modes.csv: line 2, column 3 (`zeta`): a damping ratio of `1` is not below 1 (a mode at or past critical damping): ζ is in [0, 1)"
    );
    assert!(error_of(&with_cell(2, "-0.01")).contains("a damping ratio of `-0.01` is negative"));
    assert!(read_text(&with_cell(2, "0")).is_ok());
}

#[test]
fn every_cell_is_a_finite_number() {
    assert_eq!(
        error_of(&with_cell(6, "NaN")),
        "box_modes.csv: line 2, column 7 (`phi:floor_centre [kg^-0.5]`): `NaN` is not a finite number"
    );
    assert!(
        error_of(&with_cell(9, "-inf"))
            .contains("column 10 (`stress:weld [MPa/(kg^0.5*m)]`): `-inf` is not a finite number")
    );
    assert!(error_of(&with_cell(3, "")).contains("column 4 (`gamma_1 [kg^0.5]`): the cell is empty"));
    assert!(error_of(&with_cell(4, "x")).contains("`x` is not a number"));
    let huge = with_header("gamma_1 [kg^0.5]", "gamma_1 [t^0.5]").replacen(",0.5,", ",1e307,", 1);
    assert_eq!(
        error_of(&huge),
        "box_modes.csv: line 2, column 4 (`gamma_1 [t^0.5]`): `1e307` is too large once converted to SI"
    );
}

#[test]
fn the_shape_of_the_file_is_checked() {
    let ragged = SI.replacen(",12.5,-3\n", ",12.5\n", 1);
    assert_eq!(error_of(&ragged), "box_modes.csv: line 2: 9 cells, but the header row has 10");
    assert_eq!(
        error_of(""),
        "box_modes.csv: a header row naming the columns is required (the input is empty or its first line holds only numbers)"
    );
    let header_only = SI.lines().next().unwrap().to_string() + "\n";
    assert_eq!(
        error_of(&header_only),
        "box_modes.csv: the modal file `box_modes.csv` has no modes: one row per mode follows the header"
    );
    let twice = SI.replacen("\n8,", "\n7,", 1);
    assert_eq!(
        error_of(&twice),
        "box_modes.csv: line 3, column 1 (`mode`): the mode `7` appears twice, on lines 2 and 3"
    );
    assert!(error_of(&with_cell(0, " ")).contains("line 2, column 1 (`mode`): the mode has no label"));
}

#[test]
fn a_point_or_hot_spot_needs_a_name() {
    assert_eq!(
        error_of(&with_header("phi:corner", "phi:")),
        "box_modes.csv: line 1, column 8 (`phi: [kg^-0.5]`): `phi:` needs the name of a contact point, such as `phi:floor_centre`"
    );
    assert_eq!(
        error_of(&with_header("stress:weld", "stress:the weld")),
        "box_modes.csv: line 1, column 10 (`stress:the weld [MPa/(kg^0.5*m)]`): `the weld` is not a name for a hot spot (a letter or `_`, then letters, digits and `_`; not `if` or `else`): a model refers to it by name"
    );
    assert!(
        error_of(&with_header("phi:corner", "phi:2nd")).contains("`2nd` is not a name for a contact point")
    );
    assert!(error_of(&with_header("phi:corner", "phi:if")).contains("`if` is not a name"));
}
