//! Tests of the 3-D cargo's lowering (docs/physics.md §8) against values derived by hand,
//! through the interpreter: the equations of motion in a tilted, turned mount frame with the
//! Euler, centripetal and Coriolis terms, lateral springs, a wall's lumped mass; the bristle
//! friction in its elastic, transitional and plastic ranges; a wall's touchdown; the starts;
//! and the 1-D limit, bit for bit.

use super::backend::Backend;
use super::interp::Interpreter;
use super::start::{StartError, initial_state};
use crate::solve::Mode;

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

fn compile(scenario: &str) -> crate::ir::System {
    super::modal_tests::compile_files(&[("scenario.stow", scenario)])
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    a.map(|c| c / n)
}

/// Two particles on a lateral spring and damper, the lower on a frictional floor and a wall
/// with a lumped mass, in a mount tilted and turned on a rotating hull.
const PAIR: &str = r#"
model pair() {
    particle top { mass = 4 kg }
    particle low { mass = 6 kg }
    spring top -- low { stiffness = 30 kN/m; lateral = 12 kN/m }
    damper top -- low { damping = 50 N*s/m; lateral = 20 N*s/m }
    contact floor: low on shelf {
        stiffness = 1 MN/m
        damping   = 300 N*s/m
        friction  = coulomb(mu = 0.3, presliding = 2 mm, breakaway = 1 mm, damping = 4 ms)
    }
    contact sides: low on walls { stiffness = 2 MN/m; damping = 100 N*s/m; shelf_mass = 1.5 kg }
}
vehicle hull { motion = stationary }
mount box on hull {
    at      = (0.4, -0.3, 0.8) m
    normal  = (0.1, -0.2, 1)
    forward = (1, 0.3, 0)
}
cargo c = pair() in box {
    space = 3d
    start = START
    at    = (0.01, -0.02) m
    walls = { x = -0.3 m .. 0.3 m, y = -0.05 m .. 0.2 m }
}
output ft = c.floor.friction
output fn = c.floor.force
output wall = c.sides.y_lo.force
simulate { until = 1 s }
"#;

/// The state layout: top (z, vz, x, vx, y, vy), low (the same), then the bristle (zb_x, zb_y).
const TOP: usize = 0;
const LOW: usize = 6;
const BRISTLE: usize = 12;

#[test]
fn the_3d_equations_have_the_euler_centripetal_and_coriolis_terms_in_the_mount_frame() {
    let sys = &compile(&PAIR.replace("START", "drop(5 mm)"));
    assert_eq!(sys.n_states(), 14, "two particles of six states, and one bristle of two");
    let names: Vec<&str> = sys.states.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(&names[..6], ["c.top.q", "c.top.v", "c.top.x", "c.top.vx", "c.top.y", "c.top.vy"]);
    assert_eq!(&names[12..], ["c.floor.zb_x", "c.floor.zb_y"]);
    let mut interp = Interpreter::new(sys);
    let p = sys.default_params();
    let (f, w, a) = ([1.2, -0.7, 9.6], [0.3, -0.5, 0.8], [2.0, 1.5, -3.0]);
    let u = [f, w, a].concat();
    // The low particle below the floor (in contact) and beyond the y_lo wall (in contact);
    // the bristle deflected 0.5 mm (elastic: α = 0).
    let mut y = [0.0; 14];
    let top = [0.03, 0.1, 0.02, -0.2, 0.01, 0.15];
    let low = [-0.0004, -0.05, 0.015, 0.3, -0.0502, -0.1];
    y[TOP..TOP + 6].copy_from_slice(&top);
    y[LOW..LOW + 6].copy_from_slice(&low);
    y[BRISTLE] = 3e-4;
    y[BRISTLE + 1] = -4e-4;
    // Modes: floor, then the four walls x_lo, x_hi, y_lo, y_hi: floor and y_lo in contact.
    let mode = Mode::from_bits(0b1001);
    let mut dy = [0.0; 14];
    interp.rhs(0.0, &y, &u, &p, &mode, &mut dy);

    // By hand: the frame, the motion in it, and each particle's acceleration.
    let e3 = unit([0.1, -0.2, 1.0]);
    let fwd = [1.0, 0.3, 0.0];
    let e1 = unit([0, 1, 2].map(|i| fwd[i] - dot(fwd, e3) * e3[i]));
    let e2 = cross(e3, e1);
    let r = [0.4, -0.3, 0.8];
    let f_p: Vec<f64> = {
        let ar = cross(a, r);
        let wwr = cross(w, cross(w, r));
        (0..3).map(|i| f[i] + ar[i] + wwr[i]).collect()
    };
    let f_p = [f_p[0], f_p[1], f_p[2]];
    let to_b = |v: [f64; 3]| [dot(e1, v), dot(e2, v), dot(e3, v)];
    let (fb, wb, ab) = (to_b(f_p), to_b(w), to_b(a));
    let kinematic = |rho: [f64; 3], rate: [f64; 3]| {
        let euler = cross(ab, rho);
        let centripetal = cross(wb, cross(wb, rho));
        let coriolis = cross(wb, rate);
        [0, 1, 2].map(|i| -(fb[i] + euler[i] + centripetal[i] + 2.0 * coriolis[i]))
    };
    let pos = |s: &[f64; 6]| [s[2], s[4], s[0]];
    let vel = |s: &[f64; 6]| [s[3], s[5], s[1]];
    // Element forces on top (on low, the opposite): K = diag(k_t, k_t, k), likewise dampers.
    let (k, kt, c, ct) = (30e3, 12e3, 50.0, 20.0);
    let (dp, dv) =
        ([0, 1, 2].map(|i| pos(&low)[i] - pos(&top)[i]), [0, 1, 2].map(|i| vel(&low)[i] - vel(&top)[i]));
    let link = [kt * dp[0] + ct * dv[0], kt * dp[1] + ct * dv[1], k * dp[2] + c * dv[2]];
    // The floor: compression_only on z with its rate; friction from the bristle (elastic).
    let fc = -1e6 * low[0] + f64::max(0.0, -300.0 * low[1]);
    let zb = [y[BRISTLE], y[BRISTLE + 1]];
    let zdot = [low[3], low[5]];
    let arg = [0, 1].map(|i| (zb[i] + 4e-3 * zdot[i]) / 2e-3);
    let size = arg[0].hypot(arg[1]);
    let ft = [0, 1].map(|i| -0.3 * fc * arg[i] / size.max(1.0));
    // The y_lo wall: gap y − y_lo, its force on +y, and its lumped mass along y only.
    let wall = -2e6 * (low[4] + 0.05) + f64::max(0.0, -100.0 * low[5]);
    let k_top = kinematic(pos(&top), vel(&top));
    let k_low = kinematic(pos(&low), vel(&low));
    let want_top = [0, 1, 2].map(|i| k_top[i] + link[i] / 4.0);
    let want_low = [
        k_low[0] + (-link[0] + ft[0]) / 6.0,
        k_low[1] + (-link[1] + ft[1] + wall) / 7.5,
        k_low[2] + (-link[2] + fc) / 6.0,
    ];
    let got = |base: usize| [dy[base + 3], dy[base + 5], dy[base + 1]];
    for i in 0..3 {
        assert!(close(got(TOP)[i], want_top[i], 1e-12), "top {i}: {} vs {}", got(TOP)[i], want_top[i]);
        assert!(close(got(LOW)[i], want_low[i], 1e-12), "low {i}: {} vs {}", got(LOW)[i], want_low[i]);
    }
    // Positions' rates are the velocities; the elastic bristle follows the tangential velocity.
    for (i, want) in [(0, top[1]), (2, top[3]), (4, top[5])] {
        assert_eq!(dy[TOP + i], want);
    }
    assert_eq!(dy[BRISTLE], low[3]);
    assert_eq!(dy[BRISTLE + 1], low[5]);
    let mut out = [0.0; 3];
    interp.outputs(0.0, &y, &u, &p, &mode, &mut out);
    assert!(close(out[0], ft[0].hypot(ft[1]), 1e-13), "{} vs {}", out[0], ft[0].hypot(ft[1]));
    assert!(close(out[1], fc, 1e-14));
    assert!(close(out[2], wall, 1e-14));
}

/// One block on a frictional floor, `law`: the bristle alone.
fn block(presliding: f64, breakaway: f64, tau: f64) -> crate::ir::System {
    compile(&format!(
        r#"
model block() {{
    particle b {{ mass = 10 kg }}
    contact floor: b on shelf {{
        stiffness = 1 MN/m
        friction  = coulomb(mu = 0.5, presliding = {presliding} m, breakaway = {breakaway} m, damping = {tau} s)
    }}
}}
vehicle hull {{ motion = stationary }}
mount box on hull {{ at = (0, 0, 0) m }}
cargo c = block() in box {{ space = 3d; start = drop(1 mm) }}
output ft = c.floor.friction
simulate {{ until = 1 s }}
"#
    ))
}

#[test]
fn the_bristle_is_elastic_below_breakaway_and_flows_plastically_towards_the_presliding_limit() {
    let (z_max, z_ba) = (1e-3, 0.6e-3);
    let sys = &block(z_max, z_ba, 0.0);
    let mut interp = Interpreter::new(sys);
    let p = sys.default_params();
    let u = [[0.0, 0.0, 9.80665].as_slice(), &[0.0; 6]].concat();
    let mode = Mode::from_bits(1);
    // States: b (z, vz, x, vx, y, vy), bristle (zb_x, zb_y).
    let fc = 1e6 * 2e-4;
    let cases: [([f64; 2], [f64; 2]); 6] = [
        ([3e-4, 2e-4], [0.2, -0.1]),  // elastic
        ([6e-4, 5e-4], [0.2, 0.3]),   // transitional, loading
        ([6e-4, 5e-4], [-0.2, -0.3]), // transitional, unloading: elastic
        ([1e-3, 0.0], [0.5, 0.5]),    // at the limit, loading along and across
        ([-8e-4, 1e-4], [-0.4, 0.0]), // transitional, loading
        ([0.0, 0.0], [0.1, 0.1]),     // at zero
    ];
    for (zb, v) in cases {
        let y = [-2e-4, 0.0, 0.0, v[0], 0.0, v[1], zb[0], zb[1]];
        let mut dy = [0.0; 8];
        interp.rhs(0.0, &y, &u, &p, &mode, &mut dy);
        let size = zb[0].hypot(zb[1]);
        let alpha = if size <= z_ba {
            0.0
        } else if size >= z_max {
            1.0
        } else {
            0.5 + 0.5 * (std::f64::consts::PI * (size - (z_max + z_ba) / 2.0) / (z_max - z_ba)).sin()
        };
        let along = v[0] * zb[0] + v[1] * zb[1];
        let want = [0, 1]
            .map(|i| if size > 0.0 { v[i] - alpha * along.max(0.0) * zb[i] / (size * z_max) } else { v[i] });
        for i in 0..2 {
            assert!(close(dy[6 + i], want[i], 1e-13), "{zb:?} {v:?}: ż {i} {} vs {}", dy[6 + i], want[i]);
        }
        // F_t = −μ F_n z_b / z_max (τ = 0, |z_b| ≤ z_max), on the block along x and y.
        for i in 0..2 {
            let ft = -0.5 * fc * zb[i] / z_max;
            assert!(close(dy[3 + 2 * i], ft / 10.0, 1e-13), "F_t {i}: {} vs {}", dy[3 + 2 * i] * 10.0, ft);
        }
        // At the limit the loading part is removed: ż · ẑ = 0 there.
        if size >= z_max {
            assert!((dy[6] * zb[0] + dy[7] * zb[1]).abs() < 1e-15);
        }
    }
}

#[test]
fn the_friction_force_never_exceeds_mu_times_the_normal_force() {
    let sys = &block(1e-3, 0.9e-3, 0.02);
    let mut interp = Interpreter::new(sys);
    let p = sys.default_params();
    let u = [[0.0, 0.0, 9.80665].as_slice(), &[0.0; 6]].concat();
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..2000 {
        let zb = [next() * 1e-3, next() * 1e-3];
        let v = [next() * 2.0, next() * 2.0];
        let y = [-3e-4 * (1.0 + next()), 0.0, 0.0, v[0], 0.0, v[1], zb[0], zb[1]];
        let mut dy = [0.0; 8];
        interp.rhs(0.0, &y, &u, &p, &Mode::from_bits(1), &mut dy);
        let fn_ = -1e6 * y[0];
        let ft = (dy[3] * 10.0).hypot(dy[5] * 10.0);
        assert!(ft <= 0.5 * fn_ * (1.0 + 1e-12), "|F_t| = {ft} > μ F_n = {}", 0.5 * fn_);
        let mut out = [0.0];
        interp.outputs(0.0, &y, &u, &p, &Mode::from_bits(1), &mut out);
        assert!(close(out[0], ft, 1e-12), "{} vs {ft}", out[0]);
    }
    // Free, there is no friction, and the bristle is held.
    let y = [1e-3, 0.0, 0.0, 0.3, 0.0, 0.3, 5e-4, 0.0];
    let mut dy = [0.0; 8];
    interp.rhs(0.0, &y, &u, &p, &Mode::from_bits(0), &mut dy);
    assert_eq!((dy[3], dy[5], dy[6], dy[7]), (0.0, 0.0, 0.0, 0.0));
}

#[test]
fn a_wall_touchdown_jumps_only_the_normal_velocity_and_a_floor_touchdown_resets_the_bristle() {
    let sys = &compile(&PAIR.replace("START", "drop(5 mm)"));
    let mut interp = Interpreter::new(sys);
    let p = sys.default_params();
    let u = [[0.0, 0.0, 9.80665].as_slice(), &[0.0; 6]].concat();
    let mut before = [0.0; 14];
    before[LOW..LOW + 6].copy_from_slice(&[0.001, -0.2, 0.1, 0.4, -0.05, -0.6]);
    before[BRISTLE] = 2e-4;
    // Guards: floor (0), then the walls x_lo, x_hi, y_lo (3), y_hi.
    let mut y = before;
    let mode = interp.reset(3, 0, 0.0, &mut y, &u, &p, &Mode::from_bits(0));
    assert!(mode.bit(3), "in contact with y_lo after its touchdown");
    // v⁺ = (m − e m_s)/(m + m_s) v⁻ with e = 0: the lumped wall mass takes its share.
    assert!(close(y[LOW + 5], 6.0 / 7.5 * -0.6, 1e-15));
    for i in (0..14).filter(|&i| i != LOW + 5) {
        assert_eq!(y[i], before[i], "state {i}");
    }
    let mut y = before;
    let mode = interp.reset(0, 0, 0.0, &mut y, &u, &p, &Mode::from_bits(0));
    assert!(mode.bit(0));
    assert_eq!(y[BRISTLE], 0.0, "the bristle starts anew at every touchdown");
    assert_eq!(y[LOW + 1], -0.2, "no lumped floor mass: no jump");
    assert_eq!((y[LOW + 3], y[LOW + 5]), (0.4, -0.6), "no tangential impulse");
}

/// A 15° side slope (normal towards +y), the pair settled with friction `mu`.
fn settled_pair(mu: f64) -> crate::ir::System {
    let theta = 15f64.to_radians();
    compile(
        &PAIR
            .replace("START", "settled")
            .replace(
                "normal  = (0.1, -0.2, 1)",
                &format!("normal = (0, {:?}, {:?})", theta.sin(), theta.cos()),
            )
            .replace("forward = (1, 0.3, 0)", "forward = (1, 0, 0)")
            .replace("at      = (0.4, -0.3, 0.8) m", "at = (0, 0, 0) m")
            .replace("mu = 0.3", &format!("mu = {mu}")),
    )
}

#[test]
fn a_settled_cargo_hangs_on_its_lateral_springs_and_its_bristle_holds_the_whole_load() {
    let sys = &settled_pair(0.4);
    let p = sys.default_params();
    let g = 9.80665;
    let u0 = [[0.0, 0.0, g].as_slice(), &[0.0; 6]].concat();
    let (y, mode) = initial_state(sys, &p, &u0).unwrap();
    assert!(mode.bit(0), "on the floor");
    let theta = 15f64.to_radians();
    // f_B = (0, −g sin θ, g cos θ). The low particle at (x0, y0); the top one hangs down the
    // slope by its weight across the lateral spring: m f / k_t.
    let (s, lat) = (g * theta.cos(), -g * theta.sin());
    assert_eq!((y[LOW + 2], y[LOW + 4]), (0.01, -0.02));
    assert!(close(y[TOP + 2], 0.01, 1e-15));
    assert!(close(y[TOP + 4], -0.02 - 4.0 * lat / 12e3, 1e-13), "{}", y[TOP + 4]);
    // Along the normal, as a 1-D settled pair: q_low = −(m_top + m_low) s / k_c.
    assert!(close(y[LOW], -10.0 * s / 1e6, 1e-13));
    assert!(close(y[TOP], y[LOW] - 4.0 * s / 30e3, 1e-13));
    // The bristle: −μ F_n z_b / z_max = M f, all at rest.
    let fn_ = 10.0 * s;
    assert!(close(y[BRISTLE + 1], -10.0 * lat * 2e-3 / (0.4 * fn_), 1e-13), "{}", y[BRISTLE + 1]);
    assert_eq!(y[BRISTLE], 0.0);
    for i in [1, 3, 5] {
        assert_eq!((y[TOP + i], y[LOW + i]), (0.0, 0.0));
    }
    // So the start is at rest: every acceleration vanishes (the damped bristle too).
    let mut interp = Interpreter::new(sys);
    let mut dy = [0.0; 14];
    interp.rhs(0.0, &y, &u0, &p, &mode, &mut dy);
    for (i, d) in dy.iter().enumerate() {
        assert!(d.abs() < 1e-9, "state {i} ({}) moves: {d}", sys.states[i].name);
    }
}

#[test]
fn a_settled_cargo_that_friction_cannot_hold_is_refused_with_mu_and_the_slope() {
    // tan 15° = 0.268: μ = 0.2 cannot hold it.
    let sys = &settled_pair(0.2);
    let p = sys.default_params();
    let u0 = [[0.0, 0.0, 9.80665].as_slice(), &[0.0; 6]].concat();
    match initial_state(sys, &p, &u0) {
        Err(StartError::Slides { cargo, mu, slope, holds, .. }) => {
            assert_eq!(cargo, "c");
            assert_eq!(mu, 0.2);
            assert!(close(slope, 15.0, 1e-12), "{slope}");
            assert!(close(holds, 0.2f64.atan().to_degrees(), 1e-12), "{holds}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_3d_cargo_on_the_normal_has_the_1d_equation_bit_for_bit() {
    let model = r#"
model bag() {
    particle upper { mass = 54.6 kg }
    particle lower { mass = 36.4 kg }
    spring upper -- lower { stiffness = 75e3 N/m }
    damper upper -- lower { damping = 350 N*s/m }
    contact floor: lower on shelf { stiffness = 531e3 N/m; damping = 2000 N*s/m; shelf_mass = 1.4 kg }
}
vehicle hull { motion = stationary }
mount box on hull { at = (-2, -1.25, 1.25) m; normal = (0.1, 0, 1) }
"#;
    let one = compile(&format!(
        "{model}cargo b = bag() in box {{ start = drop(5 cm) }}\nsimulate {{ until = 1 s }}"
    ));
    let three = compile(&format!(
        "{model}cargo b = bag() in box {{ space = 3d; start = drop(5 cm) }}\nsimulate {{ until = 1 s }}"
    ));
    let (mut i1, mut i3) = (Interpreter::new(&one), Interpreter::new(&three));
    let p = one.default_params();
    let u = [0.4, -0.3, 9.7, 0.2, -0.6, 0.9, 3.0, -1.0, 2.0];
    let y1 = [0.01, -0.3, -0.002, 0.4];
    // The 3-D states: upper (q, v, x, vx, y, vy), lower (the same); on the normal.
    let y3 = [0.01, -0.3, 0.0, 0.0, 0.0, 0.0, -0.002, 0.4, 0.0, 0.0, 0.0, 0.0];
    for bits in [0, 1] {
        let (mut d1, mut d3) = ([0.0; 4], [0.0; 12]);
        i1.rhs(0.0, &y1, &u, &p, &Mode::from_bits(bits), &mut d1);
        i3.rhs(0.0, &y3, &u, &p, &Mode::from_bits(bits), &mut d3);
        assert_eq!([d3[0], d3[1], d3[6], d3[7]], d1, "mode {bits}");
    }
}

/// Two 10 kg particles on a frictionless floor tilted by `roll` about e1, joined by a spring
/// of lateral stiffness 10 kN/m.
fn settled_floor_pair(roll_degrees: f64) -> crate::ir::System {
    compile(&format!(
        r#"
vehicle hull {{ motion = stationary }}
mount box on hull {{ at = (0, 0, 0) m; roll = {roll_degrees} deg }}
model pair() {{
    particle a {{ mass = 10 kg }}
    particle b {{ mass = 10 kg }}
    spring a -- b {{ stiffness = 100 kN/m; lateral = 10 kN/m }}
    contact fa: a on shelf {{ stiffness = 1 MN/m; damping = 1000 N*s/m }}
    contact fb: b on shelf {{ stiffness = 1 MN/m; damping = 1000 N*s/m }}
}}
cargo c = pair() in box {{ space = 3d; start = settled }}
simulate {{ until = 1 s }}
"#
    ))
}

#[test]
fn a_settled_cargo_without_friction_is_refused_on_a_slope_and_starts_in_place_on_the_level() {
    let g = 9.80665;
    let u0 = [[0.0, 0.0, g].as_slice(), &[0.0; 6]].concat();
    let sys = &settled_floor_pair(10.0);
    match initial_state(sys, &sys.default_params(), &u0) {
        Err(e @ StartError::Slides { mu: 0.0, .. }) => {
            assert!(e.to_string().contains("no floor friction holds it"), "{e}");
            assert!(e.span().is_some());
        }
        other => panic!("{other:?}"),
    }
    // Level, with nothing across the normal: every particle at (x0, y0) is an equilibrium.
    let sys = &settled_floor_pair(0.0);
    let (y, _) = initial_state(sys, &sys.default_params(), &u0).unwrap();
    assert!(y.iter().all(|v| v.is_finite()));
}
