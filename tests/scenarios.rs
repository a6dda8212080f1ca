//! What the shipped scenarios must show: the course is the tool's own and throws cargo off
//! the floor; the stowage box's particle loads do more damage than the quasi-static loads;
//! the quasi-static damage stays at the paper's 0.27 per duty cycle (a regression pin: the
//! box's unit stresses were tuned to give it); the IMU example reads the real log it ships.

use std::path::Path;

use stow::diag::SourceMap;
use stow::motion::{self, Mount, RoadClass};
use stow::pipeline::{self, BackendKind, Preparation, Prepared};
use stow::run::RunOptions;

use crate::support::{FolderLoader, crate_root};

fn prepare(file: &str) -> Prepared {
    let mut loader = FolderLoader::new(crate_root());
    let mut sources = SourceMap::new();
    let (preparation, diags) = pipeline::prepare(Path::new(file), &mut loader, &mut sources, &[]);
    match preparation {
        Preparation::Ready(p) => *p,
        _ => panic!("{file} does not prepare: {diags:?}"),
    }
}

#[test]
fn the_shipped_course_is_what_stow_course_makes() {
    let shipped =
        std::fs::read(crate_root().join("models/data/course_e_21mph.csv")).expect("the shipped course");
    let table = motion::CourseSpec::new(RoadClass::E, 21.0 * 0.44704, 300.0, 1).generate().expect("a course");
    let mut regenerated = Vec::new();
    motion::write_canonical(&table, &mut regenerated).expect("written");
    assert!(shipped == regenerated, "models/data/course_e_21mph.csv is not the output of its command");
}

#[test]
fn the_shipped_course_throws_cargo_off_the_floor_at_the_papers_mount() {
    let prepared = prepare("models/stowage_box.stow");
    let motion::Motion::Table(table) = &prepared.motions[0] else { panic!("a table") };
    let mount = Mount::new([-2.0, -1.25, 1.25], [0.0, 0.0, 1.0]).expect("a mount");
    let gloads: Vec<f64> =
        table.rows().iter().map(|row| mount.normal_specific_force(row) / motion::STANDARD_GRAVITY).collect();
    let below = gloads.iter().filter(|&&g| g < 0.0).count();
    let (min, max) =
        gloads.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &g| (lo.min(g), hi.max(g)));
    assert!(below > 0, "the g-load never drops below 0 g (min {min})");
    assert!(min > -4.0 && max < 4.0, "an implausible course: {min} g to {max} g");
}

/// The stowage box's fatigue cases, quasi-static then particle, on the shipped course.
fn stowage_box_cases() -> Vec<stow::run::fatigue::CaseResult> {
    let prepared = prepare("models/stowage_box.stow");
    let params = prepared.lowered.system.default_params();
    let (record, _) =
        pipeline::run(&prepared, BackendKind::Jit, &params, &RunOptions::default()).expect("a run");
    let mut results = stow::run::fatigue::evaluate(&prepared.lowered, &record, &params).expect("fatigue");
    let cases = results.remove(0).cases;
    assert_eq!((cases[0].name.as_str(), cases[1].name.as_str()), ("quasi_static", "particle"));
    cases
}

#[test]
fn particle_loads_do_more_damage_than_quasi_static_loads() {
    // The paper's finding, and independent of the unit stresses' scale: both cases share
    // them, and the particle loads' impacts add cycles the quasi-static load lacks.
    let cases = stowage_box_cases();
    assert!(cases[1].damage > cases[0].damage, "{cases:?}");
    assert!(cases[1].change_pct.expect("a change") > 0.0);
}

/// A regression pin, not an independent truth. The unit stresses of
/// `models/stowage_box.stow` (and of `stowage_box_hotspots.stow`'s bolt hole) were scaled
/// together until the quasi-static case on the shipped course gave the seed paper's damage,
/// 0.27 per duty cycle; so this test meeting 0.27 shows only that nothing moved the damage
/// since that tuning (the course, the run, the rainflow count, the strain-life evaluation),
/// not that `stow` computes the paper's number on its own. The agreement with published
/// values is asserted in `fatigue` and `loads`.
#[test]
fn regression_pin_quasi_static_damage_stays_at_the_tuned_0_27() {
    let cases = stowage_box_cases();
    assert!((cases[0].damage - 0.27).abs() < 0.02, "quasi-static damage {}", cases[0].damage);
    // The safety range is the life over the factors 1.5 and 1.3 (this part is exact).
    let (lo, hi) = cases[0].life_safety.expect("a safety range");
    assert!((lo - cases[0].life / 1.5).abs() < 1e-12 && (hi - cases[0].life / 1.3).abs() < 1e-12);
}

#[test]
fn the_imu_example_ships_the_real_log() {
    let ours = std::fs::read(crate_root().join("models/data/snow_imu_00.csv")).expect("the shipped log");
    match std::fs::read(crate_root().join("../shared/data/borealtc/snow_imu_00.csv")) {
        Ok(original) => {
            assert!(ours == original, "models/data/snow_imu_00.csv differs from the BorealTC file")
        }
        Err(_) => {
            eprintln!("note: ../shared/data/borealtc is absent; the copy is not compared with the original")
        }
    }
    let prepared = prepare("models/imu_log.stow");
    let motion::Motion::Table(table) = &prepared.motions[0] else { panic!("a table") };
    assert_eq!(table.len(), 2326, "every row of the log");
    let params = prepared.lowered.system.default_params();
    let (record, _) =
        pipeline::run(&prepared, BackendKind::Jit, &params, &RunOptions::default()).expect("a run");
    assert!((record.t_end - 23.25).abs() < 1e-12);
}

#[test]
fn a_stress_taken_as_local_does_more_damage_than_the_same_stress_taken_as_elastic() {
    // `notch = none` reads the stress history as the local stress at the notch; Neuber's
    // local point for the same value lies inside the cyclic curve's, so every case of the
    // box does more damage without the notch rule (and the cycles are the same).
    let root = crate_root();
    let text = std::fs::read_to_string(root.join("models/stowage_box.stow")).expect("the model");
    let course = std::fs::read(root.join("models/data/course_e_21mph.csv")).expect("the course");
    assert!(text.contains("notch = neuber"));
    let evaluate = |text: String| {
        let mut loader = stow::sema::MemoryLoader::new()
            .with("models/stowage_box.stow", text)
            .with("models/data/course_e_21mph.csv", course.clone());
        let mut sources = SourceMap::new();
        let (preparation, diags) =
            pipeline::prepare(Path::new("models/stowage_box.stow"), &mut loader, &mut sources, &[]);
        let Preparation::Ready(prepared) = preparation else { panic!("does not prepare: {diags:?}") };
        let params = prepared.lowered.system.default_params();
        let options = RunOptions { until: Some(4.0), ..RunOptions::default() };
        let (record, _) = pipeline::run(&prepared, BackendKind::Jit, &params, &options).expect("a run");
        stow::run::fatigue::evaluate(&prepared.lowered, &record, &params).expect("fatigue").remove(0)
    };
    let elastic = evaluate(text.clone());
    let local = evaluate(text.replace("notch = neuber", "notch = none"));
    for (e, l) in elastic.cases.iter().zip(&local.cases) {
        assert_eq!(e.cycles, l.cycles, "{}", e.name);
        assert!(l.damage > e.damage, "{}: {} against {}", e.name, l.damage, e.damage);
    }
}

#[test]
fn cargo_thrown_back_by_its_impacts_never_falls_through_the_shelf() {
    // A 5 kg ball on a 20 kg shelf mass with e = 0.3 and 0.6 rebounds from every impact
    // ((m − e m_s)/(m + m_s) < 0). When rebounds stayed free, the accumulating bounces at
    // 0.48 s became too small to see and the ball fell through the shelf: 60 km by the end
    // of the course. Every touchdown now enters contact, so it stays on the shelf.
    let course = std::fs::read(crate_root().join("models/data/course_e_21mph.csv")).expect("the course");
    for e in ["0.3", "0.6"] {
        let text = format!(
            "model ball(m = 5 kg) {{\n\
                 particle p {{ mass = m }}\n\
                 contact floor: p on shelf {{ stiffness = 1e6 N/m; damping = 500 N*s/m; shelf_mass = 20 kg; restitution = {e} }}\n\
             }}\n\
             vehicle hull {{ motion = table(\"data/course.csv\") }}\n\
             mount box on hull {{ at = (-2.0, -1.25, 1.25) m; normal = (0, 0, 1) }}\n\
             cargo ball = ball() in box {{ start = settled }}\n\
             output q = ball.p.q\n\
             simulate {{ until = end; sample = 1 kHz; rtol = 1e-6 }}\n"
        );
        let mut loader =
            stow::sema::MemoryLoader::new().with("ball.stow", text).with("data/course.csv", course.clone());
        let mut sources = SourceMap::new();
        let (preparation, diags) = pipeline::prepare(Path::new("ball.stow"), &mut loader, &mut sources, &[]);
        let Preparation::Ready(prepared) = preparation else { panic!("does not prepare: {diags:?}") };
        let params = prepared.lowered.system.default_params();
        let (record, _) =
            pipeline::run(&prepared, BackendKind::Jit, &params, &RunOptions::default()).expect("a run");
        let lowest = record.series_of(0).unwrap().iter().copied().fold(f64::INFINITY, f64::min);
        assert!(lowest > -0.01, "e = {e}: the ball sank to {lowest} m below the shelf");
        assert!(record.events.len() > 10, "e = {e}: {} events", record.events.len());
    }
}

#[test]
fn hot_spots_report_the_critical_location() {
    let single = {
        let prepared = prepare("models/stowage_box.stow");
        let params = prepared.lowered.system.default_params();
        let (record, _) =
            pipeline::run(&prepared, BackendKind::Jit, &params, &RunOptions::default()).expect("a run");
        stow::run::fatigue::evaluate(&prepared.lowered, &record, &params).expect("fatigue").remove(0)
    };
    let prepared = prepare("models/stowage_box_hotspots.stow");
    let params = prepared.lowered.system.default_params();
    let (record, _) =
        pipeline::run(&prepared, BackendKind::Jit, &params, &RunOptions::default()).expect("a run");
    let block = stow::run::fatigue::evaluate(&prepared.lowered, &record, &params).expect("fatigue").remove(0);
    assert_eq!(block.locations, ["bolt_hole", "floor_weld", "lid_hinge"]);
    assert_eq!(block.critical, "bolt_hole");
    for (case, reference) in block.cases.iter().zip(&single.cases) {
        // The bolt hole has the unit stresses of the single-location model: the same damage.
        assert_eq!(case.damage.to_bits(), reference.damage.to_bits(), "{}", case.name);
        assert_eq!(case.by_location[0], case.damage);
        assert!(case.by_location[1..].iter().all(|&d| d < case.damage), "{:?}", case.by_location);
    }
}

/// The stowage box with `extra` inserted after its `repeats`, prepared in a folder of its own
/// (beside a link to the shipped data).
fn prepare_box_with(extra: &str) -> Prepared {
    let folder = tempfile::tempdir().expect("a folder");
    let text = std::fs::read_to_string(crate_root().join("models/stowage_box.stow")).expect("the box");
    let anchor = "repeats  = 2682";
    assert!(text.contains(anchor));
    let text = text.replace(anchor, &format!("{anchor}\n    {extra}"));
    std::fs::write(folder.path().join("box.stow"), text).expect("written");
    std::os::unix::fs::symlink(crate_root().join("models/data"), folder.path().join("data")).expect("linked");
    let mut loader = FolderLoader::new(folder.path());
    let mut sources = SourceMap::new();
    let (preparation, diags) = pipeline::prepare(Path::new("box.stow"), &mut loader, &mut sources, &[]);
    match preparation {
        Preparation::Ready(p) => *p,
        _ => panic!("the box with `{extra}` does not prepare: {diags:?}"),
    }
}

fn damages(prepared: &Prepared) -> Vec<f64> {
    let params = prepared.lowered.system.default_params();
    let (record, _) =
        pipeline::run(prepared, BackendKind::Jit, &params, &RunOptions::default()).expect("a run");
    let results = stow::run::fatigue::evaluate(&prepared.lowered, &record, &params).expect("fatigue");
    results[0].cases.iter().map(|c| c.damage).collect()
}

#[test]
fn a_repeated_segment_is_counted_as_a_repeated_history_by_default() {
    let default = damages(&prepare("models/stowage_box.stow"));
    let repeat = damages(&prepare_box_with("residue = repeat"));
    let half = damages(&prepare_box_with("residue = half"));
    let discard = damages(&prepare_box_with("residue = discard"));
    // `repeats = 2682 > 1`: the default is the repeated history.
    assert_eq!(
        default.iter().map(|d| d.to_bits()).collect::<Vec<_>>(),
        repeat.iter().map(|d| d.to_bits()).collect::<Vec<_>>()
    );
    for case in 0..2 {
        // Closing the largest loop once per pass adds damage; dropping the residue loses it.
        assert!(repeat[case] > half[case], "case {case}: repeat {} half {}", repeat[case], half[case]);
        assert!(half[case] > discard[case], "case {case}: half {} discard {}", half[case], discard[case]);
    }
    // The single-pass figures of the shipped box, from before the repeated count: regression
    // pins, the quasi-static one at the 0.27 its unit stresses were tuned to give (see
    // `regression_pin_quasi_static_damage_stays_at_the_tuned_0_27`).
    assert!((half[0] - 0.2665).abs() < 5e-4, "{half:?}");
    assert!((half[1] / 1.967 - 1.0).abs() < 2e-3, "{half:?}");
}
