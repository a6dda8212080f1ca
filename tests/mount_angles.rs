//! A mount oriented by angles (`roll`, `pitch`) is the mount oriented by the normal those
//! angles turn hull z to (docs/physics.md §1): the normal is computed here independently, as
//! the product of the two rotation matrices applied to hull z, and written as a vector; both
//! scenarios run over a short course (whose specific force and angular velocity have parts
//! along every hull axis, so every component of the normal shows) on both backends and give
//! the same outputs and events. The angles are run-time parameters: set to other values, the
//! run is that of the other normal, without recompiling.

use std::path::Path;

use stow::diag::SourceMap;
use stow::pipeline::{self, BackendKind, Preparation, Prepared};
use stow::run::{RunOptions, RunRecord};
use stow::sema::MemoryLoader;

/// Prepares a scenario given as text (with the embedded stdlib), or panics with its
/// diagnostics.
pub fn prepare_text(text: &str) -> Prepared {
    let mut loader = MemoryLoader::new().with("m.stow", text);
    let mut sources = SourceMap::new();
    match pipeline::prepare(Path::new("m.stow"), &mut loader, &mut sources, &[]) {
        (Preparation::Ready(p), _) => *p,
        (_, diags) => panic!("the model does not prepare: {diags:?}\n{text}"),
    }
}

/// A sand bag dropped 5 mm onto a mount 1 m behind and 0.5 m right of the centre of mass of a truck
/// on a short course, the mount oriented by `orientation` (the mount's properties).
fn scenario(params: &str, orientation: &str) -> String {
    format!(
        "use cargo.sand_bag
        {params}
        vehicle truck {{ motion = course(class = E, speed = 21 mph, length = 8 m, seed = 3) }}
        mount box on truck {{ at = (-1, -0.5, 0.8) m; {orientation} }}
        cargo bag = sand_bag() in box {{ start = drop(5 mm) }}
        output force = bag.force
        output gload = box.gload
        output height = bag.upper.q
        simulate {{ until = 0.6 s; sample = 2 kHz }}"
    )
}

/// Hull z turned by `roll` about hull x, then by `pitch` about hull y (right-handed):
/// `R_y(pitch) · R_x(roll) · (0, 0, 1)`, as two matrix products.
fn turned_z(roll: f64, pitch: f64) -> [f64; 3] {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let rx = [[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]];
    let ry = [[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]];
    let apply =
        |m: [[f64; 3]; 3], v: [f64; 3]| [0, 1, 2].map(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2]);
    apply(ry, apply(rx, [0.0, 0.0, 1.0]))
}

fn normal_property(n: [f64; 3]) -> String {
    format!("normal = ({:e}, {:e}, {:e})", n[0], n[1], n[2])
}

fn run(prepared: &Prepared, kind: BackendKind, params: &[f64]) -> RunRecord {
    pipeline::run(prepared, kind, params, &RunOptions::default()).expect("a run").0
}

/// Every output at every sample within `1e-9` of its largest size, and the same events at
/// times within 1 ns.
fn assert_same_run(a: &RunRecord, b: &RunRecord, what: &str) {
    assert_eq!(a.names, b.names, "{what}");
    assert_eq!(a.times.len(), b.times.len(), "{what}: samples");
    for ((name, x), y) in a.names.iter().zip(&a.series).zip(&b.series) {
        let scale = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(scale > 0.0, "{what}: {name} is zero throughout");
        for (i, (u, v)) in x.iter().zip(y).enumerate() {
            assert!((u - v).abs() <= 1e-9 * scale, "{what}: {name} at sample {i}: {u} against {v}");
        }
    }
    assert!(!a.events.is_empty(), "{what}: the run has events");
    assert_eq!(a.events.len(), b.events.len(), "{what}: events");
    for (e, f) in a.events.iter().zip(&b.events) {
        assert_eq!((e.guard, e.kind), (f.guard, f.kind), "{what}");
        assert!((e.time - f.time).abs() < 1e-9, "{what}: an event at {} against {}", e.time, f.time);
    }
}

#[test]
fn roll_and_pitch_give_the_normal_they_turn_hull_z_to() {
    let (roll, pitch) = (15_f64.to_radians(), (-10_f64).to_radians());
    let by_angles = prepare_text(&scenario("", "roll = 15 deg; pitch = -10 deg"));
    let by_normal = prepare_text(&scenario("", &normal_property(turned_z(roll, pitch))));
    // The convention's signs, independently of the matrices: a positive roll tilts the
    // normal towards hull −y (right), a positive pitch towards hull +x (forward).
    let n = turned_z(roll, pitch);
    assert!(n[1] < 0.0 && n[0] < 0.0 && n[2] > 0.0, "{n:?}");
    for kind in [BackendKind::Interpreter, BackendKind::Jit] {
        let a = run(&by_angles, kind, &by_angles.lowered.system.default_params());
        let b = run(&by_normal, kind, &by_normal.lowered.system.default_params());
        assert_same_run(&a, &b, &format!("{kind:?}"));
    }
}

#[test]
fn the_angles_are_parameters_a_run_can_set() {
    let prepared =
        prepare_text(&scenario("param lean = 15 deg\nparam nose = 0 deg", "roll = lean; pitch = nose"));
    let system = &prepared.lowered.system;
    let index = |name: &str| system.params.iter().position(|p| p.name == name).expect(name);
    let (lean, nose) = (index("lean"), index("nose"));
    for (roll_deg, pitch_deg) in [(-20.0_f64, 0.0_f64), (0.0, 12.0), (5.0, -7.0)] {
        let (roll, pitch) = (roll_deg.to_radians(), pitch_deg.to_radians());
        let params = system.params_with(&[(lean, roll), (nose, pitch)]).expect("not structural");
        let by_normal = prepare_text(&scenario("", &normal_property(turned_z(roll, pitch))));
        for kind in [BackendKind::Interpreter, BackendKind::Jit] {
            let a = run(&prepared, kind, &params);
            let b = run(&by_normal, kind, &by_normal.lowered.system.default_params());
            assert_same_run(&a, &b, &format!("roll {roll_deg}°, pitch {pitch_deg}°, {kind:?}"));
        }
    }
}

#[test]
fn at_rest_the_g_load_of_a_rolled_shelf_is_the_cosine_of_its_roll() {
    let text = "use cargo.sand_bag
        vehicle ground { motion = stationary(g = 9.80665 m/s^2) }
        mount box on ground { at = (0, 0, 0) m; roll = 25 deg; pitch = 40 deg }
        cargo bag = sand_bag() in box
        output gload = box.gload
        simulate { until = 0.01 s }";
    let prepared = prepare_text(text);
    let record = run(&prepared, BackendKind::Interpreter, &prepared.lowered.system.default_params());
    let expected = 25_f64.to_radians().cos() * 40_f64.to_radians().cos();
    for g in &record.series[0] {
        assert!((g - expected).abs() < 1e-14, "{g} against {expected}");
    }
}
