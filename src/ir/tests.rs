//! Tests of the lowering against values derived by hand from docs/physics.md, through the
//! interpreter (the reference backend).

use super::backend::Backend;
use super::interp::Interpreter;
use super::start::initial_state;
use crate::pipeline::compile_text;
use crate::solve::Mode;

/// Inputs of one vehicle: specific force, angular velocity, angular acceleration.
fn inputs(f: [f64; 3], w: [f64; 3], a: [f64; 3]) -> Vec<f64> {
    [f, w, a].concat()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

const DROP: &str = r#"
use cargo.sand_bag
vehicle ground { motion = stationary(g = 9.81 m/s^2) }
mount box on ground { at = (0, 0, 0) m; normal = (0, 0, 1) }
cargo bag = sand_bag() in box { start = drop(50 mm) }
output contact = bag.force
simulate { until = 1.5 s }
"#;

#[test]
fn drop_test_right_hand_side_matches_the_hand_derivation() {
    let lowered = compile_text(DROP).unwrap();
    let sys = &lowered.system;
    let mut interp = Interpreter::new(sys);
    let p = sys.default_params();
    let u = inputs([0.0, 0.0, 9.81], [0.0; 3], [0.0; 3]);
    let y = [0.031, -0.4, -0.002, -1.3];
    let (k, c, kc, cc) = (75_000.0, 350.0, 531_000.0, 2000.0);
    let (mu, ml, ms) = (0.6 * 91.0, 0.4 * 91.0, 12.6 / 9.0);
    let spring = k * (y[2] - y[0]) + c * (y[3] - y[1]);
    let mut dy = [0.0; 4];
    // Free: no contact force, no lumped mass.
    interp.rhs(0.0, &y, &u, &p, &Mode::from_bits(0), &mut dy);
    let want_free = [y[1], -9.81 + spring / mu, y[3], -9.81 - spring / ml];
    for (got, want) in dy.iter().zip(want_free) {
        assert!(close(*got, want, 1e-14), "{dy:?} vs {want_free:?}");
    }
    // In contact: compression-only force on the lower particle, shelf mass carried along.
    interp.rhs(0.0, &y, &u, &p, &Mode::from_bits(1), &mut dy);
    let contact = -kc * y[2] + f64::max(0.0, -cc * y[3]);
    let want_contact = [y[1], -9.81 + spring / mu, y[3], -9.81 + (-spring + contact) / (ml + ms)];
    for (got, want) in dy.iter().zip(want_contact) {
        assert!(close(*got, want, 1e-14), "{dy:?} vs {want_contact:?}");
    }
    let mut out = [0.0];
    interp.outputs(0.0, &y, &u, &p, &Mode::from_bits(1), &mut out);
    assert!(close(out[0], contact, 1e-14));
    interp.outputs(0.0, &y, &u, &p, &Mode::from_bits(0), &mut out);
    assert_eq!(out[0], 0.0, "no contact force in the free mode");
}

#[test]
fn a_tilted_rotating_mount_sees_the_hand_derived_specific_force() {
    let text = r#"
use cargo.sand_bag
vehicle hull { motion = stationary }
mount box on hull { at = (-2, -1.25, 1.25) m; normal = (0, 0.6, 0.8) }
cargo bag = sand_bag() in box { start = drop(10 mm) }
output s = box.specific_force
output g = box.gload
simulate { until = 1 s }
"#;
    let lowered = compile_text(text).unwrap();
    let sys = &lowered.system;
    let mut interp = Interpreter::new(sys);
    let p = sys.default_params();
    // A constant roll rate of 0.5 rad/s and a pitch acceleration of 2 rad/s².
    let u = inputs([0.3, -0.2, 9.81], [0.5, 0.0, 0.0], [0.0, 2.0, 0.0]);
    // By hand: α×r = (2.5, 0, 4); ω×(ω×r) = (0, 0.3125, -0.3125);
    // f_P = (2.8, 0.1125, 13.4975); s = 0.6·0.1125 + 0.8·13.4975 = 10.8655;
    // W² = |ω|² − (ω·c3)² = 0.25.
    let s = 10.8655;
    let w2 = 0.25;
    let mut out = [0.0; 2];
    interp.outputs(0.0, &[0.0; 4], &u, &p, &Mode::from_bits(0), &mut out);
    assert!(close(out[0], s, 1e-13), "s = {}", out[0]);
    assert!(close(out[1], s / 9.80665, 1e-13));
    let y = [0.02, 0.1, 0.01, -0.2];
    let mut dy = [0.0; 4];
    interp.rhs(0.0, &y, &u, &p, &Mode::from_bits(0), &mut dy);
    let spring = 75_000.0 * (y[2] - y[0]) + 350.0 * (y[3] - y[1]);
    let want_upper = -s + w2 * y[0] + spring / (0.6 * 91.0);
    let want_lower = -s + w2 * y[2] - spring / (0.4 * 91.0);
    assert!(close(dy[1], want_upper, 1e-13), "{} vs {want_upper}", dy[1]);
    assert!(close(dy[3], want_lower, 1e-13), "{} vs {want_lower}", dy[3]);
}

fn touchdown_velocity(restitution: f64, shelf_mass: f64) -> (f64, bool) {
    let text = format!(
        r#"
use cargo.sand_bag
vehicle ground {{ motion = stationary }}
mount box on ground {{ at = (0, 0, 0) m }}
cargo bag = sand_bag(restitution = {restitution}, shelf_mass = {shelf_mass} kg) in box {{ start = drop(50 mm) }}
simulate {{ until = 1 s }}
"#
    );
    let lowered = compile_text(&text).unwrap();
    let sys = &lowered.system;
    let mut interp = Interpreter::new(sys);
    let p = sys.default_params();
    let u = inputs([0.0, 0.0, 9.80665], [0.0; 3], [0.0; 3]);
    let mut y = [0.0, -1.0, 0.0, -1.0];
    let stays = interp.reset(0, 0, 0.0, &mut y, &u, &p, &Mode::from_bits(0)).bit(0);
    assert_eq!(y[1], -1.0, "the upper particle does not jump");
    (y[3], stays)
}

#[test]
fn touchdown_is_a_momentum_balance_with_restitution() {
    let (m, ms) = (0.4 * 91.0, 1.4);
    let (v, stays) = touchdown_velocity(0.0, ms);
    assert!(close(v, -m / (m + ms), 1e-15), "perfectly inelastic: {v}");
    assert!(stays);
    let (v, stays) = touchdown_velocity(0.5, ms);
    assert!(close(v, -(m - 0.5 * ms) / (m + ms), 1e-15), "e = 0.5: {v}");
    assert!(stays);
    // A shelf heavier than the particle with e = 1 throws it back up; the touchdown still
    // enters contact (docs/physics.md §3), and the lift-off that follows lets it go.
    let (v, stays) = touchdown_velocity(1.0, 50.0);
    assert!(close(v, -(m - 50.0) / (m + 50.0), 1e-15));
    assert!(v > 0.0 && stays);
}

const FLEXIBLE: &str = r#"
model ball(m = 5 kg, e = 0.7) {
    particle p { mass = m }
    contact hit: p on shelf { stiffness = 1e5 N/m; restitution = e }
}
vehicle ground { motion = stationary }
mount box on ground {
    at = (0, 0, 0) m
    shelf = flexible(mass = 10 kg, stiffness = 1e6 N/m, damping = 100 N*s/m)
}
cargo b = ball() in box { start = drop(20 mm) }
output load = box.shelf.force
simulate { until = 1 s }
"#;

#[test]
fn flexible_shelf_impact_keeps_momentum_and_reverses_the_relative_velocity() {
    let lowered = compile_text(FLEXIBLE).unwrap();
    let sys = &lowered.system;
    assert_eq!(sys.n_states(), 4, "particle and shelf, each q and v");
    let mut interp = Interpreter::new(sys);
    let p = sys.default_params();
    let u = inputs([0.0, 0.0, 9.80665], [0.0; 3], [0.0; 3]);
    let (mp, msh, e) = (5.0, 10.0, 0.7);
    let (vp, vsh) = (-2.0, 0.5);
    let mut y = [0.0, vp, 0.0, vsh];
    let stays = interp.reset(0, 0, 0.0, &mut y, &u, &p, &Mode::from_bits(0)).bit(0);
    let momentum_before = mp * vp + msh * vsh;
    let momentum_after = mp * y[1] + msh * y[3];
    assert!(close(momentum_after, momentum_before, 1e-14), "{momentum_after} vs {momentum_before}");
    let rel_before = vp - vsh;
    let rel_after = y[1] - y[3];
    assert!(close(rel_after, -e * rel_before, 1e-14), "{rel_after} vs {}", -e * rel_before);
    // In contact, whatever the rebound: the lift-off that follows separates the bodies.
    assert!(stays);
    // The shelf's load into the structure is minus its spring and damper force.
    let mut out = [0.0];
    let y = [0.01, 0.0, -0.001, 0.2];
    interp.outputs(0.0, &y, &u, &p, &Mode::from_bits(0), &mut out);
    assert!(close(out[0], -(1e6 * -0.001 + 100.0 * 0.2), 1e-14));
    // In contact the gap force acts on both bodies, in opposite senses.
    let mut dy = [0.0; 4];
    let y = [-0.002, -0.1, 0.001, 0.05];
    interp.rhs(0.0, &y, &u, &p, &Mode::from_bits(1), &mut dy);
    let gap = y[0] - y[2];
    let fc = -1e5 * gap;
    assert!(close(dy[1], -9.80665 + fc / mp, 1e-14));
    assert!(close(dy[3], -9.80665 + (-1e6 * y[2] - 100.0 * y[3] - fc) / msh, 1e-14));
}

#[test]
fn a_plastic_impact_on_a_flexible_shelf_leaves_no_relative_velocity() {
    // With e = 0 both bodies leave the impact at the common velocity exactly (to the bit),
    // so they stay in contact. The velocities are those of the 30-particle column's third
    // touchdown in `models/sand_column_drop.stow`, where the earlier form of the impact
    // left a relative velocity of +1 ulp and threw the particle free at zero gap.
    let lowered = compile_text(&FLEXIBLE.replace("e = 0.7", "e = 0")).unwrap();
    let sys = &lowered.system;
    let mut interp = Interpreter::new(sys);
    let p = sys.default_params();
    let u = inputs([0.0, 0.0, 9.80665], [0.0; 3], [0.0; 3]);
    for (vp, vsh) in [(-0.39727657015871004, -0.0123), (-2.0, 0.5), (-1e-3, 3e-4), (-0.99, 0.0)] {
        let mut y = [0.0, vp, 0.0, vsh];
        let stays = interp.reset(0, 0, 0.0, &mut y, &u, &p, &Mode::from_bits(0)).bit(0);
        assert_eq!(y[1].to_bits(), y[3].to_bits(), "{vp} {vsh}: {} vs {}", y[1], y[3]);
        let common = (5.0 * vp + 10.0 * vsh) / 15.0;
        assert!(close(y[1], common, 1e-14), "{} vs {common}", y[1]);
        assert!(stays, "{vp} {vsh}");
    }
}

#[test]
fn the_settled_bag_matches_the_closed_form() {
    let text = DROP.replace("drop(50 mm)", "settled");
    let lowered = compile_text(&text).unwrap();
    let sys = &lowered.system;
    let u = inputs([0.0, 0.0, 9.81], [0.0; 3], [0.0; 3]);
    let (y, mode) = initial_state(sys, &sys.default_params(), &u).unwrap();
    let s = 9.81;
    let q_lower = -(91.0 + 1.4) * s / 531_000.0;
    let q_upper = q_lower - 0.6 * 91.0 * s / 75_000.0;
    assert!(close(y[2], q_lower, 1e-13), "{} vs {q_lower}", y[2]);
    assert!(close(y[0], q_upper, 1e-13), "{} vs {q_upper}", y[0]);
    assert_eq!(mode, 1, "in contact");
    // The settled contact force at rest: (91 + 1.4) kg × 9.81 m/s² = 906.4 N (docs/physics.md §6).
    let mut interp = Interpreter::new(sys);
    let mut out = [0.0];
    interp.outputs(0.0, &y, &u, &sys.default_params(), &mode, &mut out);
    assert!(close(out[0], 92.4 * 9.81, 1e-12), "{}", out[0]);
}

#[test]
fn the_settled_column_has_no_net_force_on_any_particle() {
    let text = r#"
use cargo.particle_column
vehicle ground { motion = stationary }
mount box on ground { at = (0, 0, 0) m }
cargo column = particle_column(n = 50) in box { start = settled }
simulate { until = 1 s }
"#;
    let lowered = compile_text(text).unwrap();
    let sys = &lowered.system;
    assert_eq!(sys.n_states(), 100);
    let p = sys.default_params();
    let u = inputs([0.0, 0.0, 9.80665], [0.0; 3], [0.0; 3]);
    let (y, mode) = initial_state(sys, &p, &u).unwrap();
    assert_eq!(mode, 1);
    let mut interp = Interpreter::new(sys);
    let mut dy = vec![0.0; 100];
    interp.rhs(0.0, &y, &u, &p, &mode, &mut dy);
    for (i, a) in dy.iter().enumerate().skip(1).step_by(2) {
        assert!(a.abs() < 1e-9, "particle {} accelerates at {a} m/s²", i / 2);
    }
    // The bottom carries the whole column and the lumped shelf mass.
    let want = -(91.0 + 1.4) * 9.80665 / 531_000.0;
    assert!(close(y[0], want, 1e-12), "{} vs {want}", y[0]);
}

#[test]
fn a_settled_flexible_shelf_carries_the_cargo() {
    let text = FLEXIBLE.replace("drop(20 mm)", "settled");
    let lowered = compile_text(&text).unwrap();
    let sys = &lowered.system;
    let p = sys.default_params();
    let u = inputs([0.0, 0.0, 9.80665], [0.0; 3], [0.0; 3]);
    let (y, mode) = initial_state(sys, &p, &u).unwrap();
    assert_eq!(mode, 1);
    let g = 9.80665;
    // The shelf spring carries both masses; the contact spring the ball's.
    let q_shelf = -(5.0 + 10.0) * g / 1e6;
    let q_ball = q_shelf - 5.0 * g / 1e5;
    assert!(close(y[2], q_shelf, 1e-12), "{} vs {q_shelf}", y[2]);
    assert!(close(y[0], q_ball, 1e-12), "{} vs {q_ball}", y[0]);
    let mut interp = Interpreter::new(sys);
    let mut dy = [0.0; 4];
    interp.rhs(0.0, &y, &u, &p, &mode, &mut dy);
    assert!(dy[1].abs() < 1e-9 && dy[3].abs() < 1e-9, "{dy:?}");
}

#[test]
fn a_dropped_cargo_starts_free_over_a_shelf_sagging_under_its_own_weight() {
    let lowered = compile_text(FLEXIBLE).unwrap();
    let sys = &lowered.system;
    let u = inputs([0.0, 0.0, 9.80665], [0.0; 3], [0.0; 3]);
    let (y, mode) = initial_state(sys, &sys.default_params(), &u).unwrap();
    assert_eq!(mode, 0);
    assert_eq!(y[0], 0.02);
    assert!(close(y[2], -10.0 * 9.80665 / 1e6, 1e-12));
}

#[test]
fn a_default_that_depends_on_a_set_parameter_follows_it() {
    let text = r#"
use cargo.sand_bag
param mass = 91 kg
vehicle ground { motion = stationary }
mount box on ground { at = (0, 0, 0) m }
cargo bag = sand_bag(total = mass) in box { start = drop(50 mm) }
simulate { until = 1 s }
"#;
    let lowered = compile_text(text).unwrap();
    let sys = &lowered.system;
    let mass = sys.param_index("mass").unwrap();
    let total = sys.param_index("bag.total").unwrap();
    let ratio = sys.param_index("bag.ratio").unwrap();
    let p = sys.params_with(&[(mass, 50.0)]).unwrap();
    assert_eq!(p[total], 50.0, "bag.total = mass follows mass");
    let p = sys.params_with(&[(mass, 50.0), (total, 60.0)]).unwrap();
    assert_eq!(p[total], 60.0, "a parameter set directly wins");
    let p = sys.params_with(&[(ratio, 0.3)]).unwrap();
    assert_eq!((p[mass], p[ratio]), (91.0, 0.3));
    assert_eq!(sys.params_with(&[]).unwrap(), sys.default_params());
}

#[test]
fn structural_parameters_cannot_change_without_recompiling() {
    let text = r#"
use cargo.particle_column
vehicle ground { motion = stationary }
mount box on ground { at = (0, 0, 0) m }
cargo column = particle_column(n = 5) in box { start = settled }
simulate { until = 1 s }
"#;
    let lowered = compile_text(text).unwrap();
    let sys = &lowered.system;
    let n = sys.param_index("column.n").unwrap();
    assert!(sys.params[n].structural);
    assert!(sys.params_with(&[(n, 6.0)]).is_err());
    assert!(sys.params_with(&[(n, 5.0)]).is_ok());
}
