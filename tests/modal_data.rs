//! Bad modal data files (`fixtures/data/modal/err`), each with a snapshot of the file and of
//! the located error `data::modal::read` gives; and the modal data file made from Nastran:
//! `tools/nastran/pch_to_modal.py` on the hand-written
//! punch `tools/nastran/example.pch`, its output read back through `data::modal::read` and held
//! against the closed form of the structure the punch describes. Runs `python3` when there is
//! one and skips with a note when not.
//!
//! The punch is a two-mass chain bolted at the mount, in N-mm-t: the mount, a spring k, the
//! grid 101 of mass m, a spring k, the grid 102 of mass m, along e3; m = 0.01 t, k = 1000 N/mm.
//! Its modes are exact: λ = (k/m)(3 ∓ √5)/2, the shapes (1, g) with g = (1 ± √5)/2, normalised
//! to φᵀMφ = 1. The elements 201 and 202 carry σx = 50 MPa/mm and 12.5 MPa/mm times the upper
//! spring's stretch φ(102) − φ(101) at their lower fibre. The punch holds 7 digits, so the
//! comparisons are to 1e-6; the invariants check the units through the whole chain: with all
//! modes, Σ_j Γ_j² is the total mass (20 kg) and Σ_j φ_j(c) Γ_j = 1 at every point (the
//! rigid-body translation, ΦΦᵀM = I).

use std::path::Path;
use std::process::Command;

use stow::data::modal::{ModalData, read};

use crate::support::crate_root;

#[test]
fn bad_modal_files_get_located_errors() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots/data/modal");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        insta::glob!("fixtures/data/modal/err", "*.csv", |path| {
            let bytes = std::fs::read(path).expect("a fixture");
            let name = path.file_name().and_then(|n| n.to_str()).expect("a file name");
            let error = read(&bytes, name).expect_err("a bad modal file");
            let snapshot =
                format!("---- file ----\n{}---- error ----\n{error}\n", String::from_utf8_lossy(&bytes));
            insta::assert_snapshot!("err", snapshot);
        });
    });
}

fn python_runs() -> bool {
    Command::new("python3").arg("--version").output().is_ok_and(|out| out.status.success())
}

/// Runs the converter on the example punch with `extra` arguments, into `output`.
fn convert(output: &Path, extra: &[&str]) -> std::process::Output {
    let tools = crate_root().join("tools/nastran");
    Command::new("python3")
        .arg(tools.join("pch_to_modal.py"))
        .arg(tools.join("example.pch"))
        .args(["--units", "mm,t,MPa", "--damping", "0.02"])
        .arg("--participation")
        .arg(tools.join("example_participation.csv"))
        .args(extra)
        .arg("-o")
        .arg(output)
        .output()
        .expect("python3 runs")
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn the_converter_turns_a_punch_into_a_modal_file_stow_reads_in_si() {
    if !python_runs() {
        eprintln!("note: no python3 here; the Nastran converter's test is skipped");
        return;
    }
    let folder = tempfile::tempdir().expect("a folder");
    let output = folder.path().join("box_modes.csv");
    let points = ["--point", "floor_centre=102", "--point", "corner=101:T3"];
    let hotspots = ["--hotspot", "weld=201:2", "--hotspot", "bolt_hole=202:2"];
    let run = convert(&output, &[&points[..], &hotspots[..]].concat());
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let bytes = std::fs::read(&output).expect("the converter wrote its file");
    let data: ModalData = read(&bytes, "box_modes.csv").unwrap_or_else(|e| panic!("{e}"));

    // The closed form, in SI.
    let (mass, stiffness) = (10.0, 1e6); // kg, N/m
    let root5 = 5f64.sqrt();
    let shapes = [[1.0, (1.0 + root5) / 2.0], [1.0, (1.0 - root5) / 2.0]];
    let eigenvalues = [(3.0 - root5) / 2.0, (3.0 + root5) / 2.0].map(|mu| mu * stiffness / mass);
    assert_eq!(data.modes.len(), 2);
    let names: Vec<&str> = data.points.iter().chain(&data.hotspots).map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["floor_centre", "corner", "weld", "bolt_hole"]);
    for (j, mode) in data.modes.iter().enumerate() {
        assert_eq!(mode.label, (j + 1).to_string());
        assert!(relative(mode.frequency, eigenvalues[j].sqrt() / (2.0 * std::f64::consts::PI)) < 1e-6);
        assert_eq!(mode.damping, 0.02);
        let norm = (mass * (shapes[j][0].powi(2) + shapes[j][1].powi(2))).sqrt();
        let phi = [shapes[j][0] / norm, shapes[j][1] / norm]; // kg^-0.5, at 101 and 102
        assert!(relative(data.points[0].values[j], phi[1]) < 1e-6, "{:?}", data.points[0]);
        assert!(relative(data.points[1].values[j], phi[0]) < 1e-6, "{:?}", data.points[1]);
        // 50 MPa per mm of stretch is 5e10 Pa/m; the stretch per modal coordinate, m/(kg^0.5 m).
        let stretch = phi[1] - phi[0];
        assert!(relative(data.hotspots[0].values[j], 5e10 * stretch) < 1e-6, "{:?}", data.hotspots[0]);
        assert!(relative(data.hotspots[1].values[j], 1.25e10 * stretch) < 1e-6, "{:?}", data.hotspots[1]);
        assert_eq!(&mode.participation[..2], &[0.0, 0.0]);
        assert!(relative(mode.participation[2], mass * (phi[0] + phi[1])) < 1e-6);
    }
    let effective_mass: f64 = data.modes.iter().map(|m| m.participation[2].powi(2)).sum();
    assert!(relative(effective_mass, 2.0 * mass) < 1e-6, "{effective_mass} kg");
    for point in &data.points {
        let rigid: f64 = point.values.iter().zip(&data.modes).map(|(phi, m)| phi * m.participation[2]).sum();
        assert!((rigid - 1.0).abs() < 1e-6, "{}: {rigid}", point.name);
    }
}

#[test]
fn the_converter_refuses_what_the_punch_does_not_hold() {
    if !python_runs() {
        eprintln!("note: no python3 here; the Nastran converter's test is skipped");
        return;
    }
    let folder = tempfile::tempdir().expect("a folder");
    let output = folder.path().join("box_modes.csv");
    for (extra, message) in [
        (
            &["--point", "floor=999"][..],
            "pch_to_modal: --point floor: id 999 is not in `$EIGENVECTOR` of mode 1\n",
        ),
        (
            &["--point", "floor=102:T7"][..],
            "pch_to_modal: --point floor: `T7` is not one of T1, T2, T3, R1, R2, R3\n",
        ),
        (
            &["--hotspot", "weld=201:17"][..],
            "pch_to_modal: --hotspot weld: the record of 201 in mode 1 has 16 fields, not 17\n",
        ),
        (
            &["--point", "floor centre=102"][..],
            "pch_to_modal: --point `floor centre=102`: write NAME=ID or NAME=ID:T3, NAME a letter or `_`, then letters, digits and `_`\n",
        ),
    ] {
        let run = convert(&output, extra);
        assert_eq!(run.status.code(), Some(1), "{extra:?}");
        assert_eq!(String::from_utf8_lossy(&run.stderr), message, "{extra:?}");
        assert!(!output.exists(), "{extra:?}: no file is written on an error");
    }
}
