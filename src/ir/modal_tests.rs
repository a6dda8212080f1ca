//! Tests of the modal structure's lowering (docs/physics.md §7) against values derived by hand,
//! through the interpreter: the modal equations with base excitation along a rotated mount
//! frame, the impact (momentum and the restitution law on the relative velocity), and both
//! starts. The structure is an exact two-degree-of-freedom lumped model, so that its two modes
//! are complete and the physical momentum of the structure is `Γ₃ᵀ η̇`.

use super::backend::Backend;
use super::interp::Interpreter;
use super::start::initial_state;
use crate::diag::SourceMap;
use crate::sema::{MemoryLoader, Purpose};
use crate::solve::Mode;
use std::path::Path;

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

/// Two masses on e3: m1 on a spring k1 to the hull, m2 on k2 to m1; the particle stands on m2.
/// The exact modes of K φ = ω² M φ, mass-normalised, with a hot spot reading k2's force / area.
struct Lumped {
    m: [f64; 2],
    k: [f64; 2],
    omega: [f64; 2],
    phi: [[f64; 2]; 2],
}

impl Lumped {
    fn new() -> Lumped {
        let (m1, m2, k1, k2): (f64, f64, f64, f64) = (8.0, 3.0, 4.0e6, 1.5e6);
        // det(K − λ M) = 0 with K = [[k1 + k2, −k2], [−k2, k2]], M = diag(m1, m2).
        let a = m1 * m2;
        let b = -((k1 + k2) * m2 + k2 * m1);
        let c = k1 * k2;
        let disc = (b * b - 4.0 * a * c).sqrt();
        let lambdas = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)];
        let mut phi = [[0.0; 2]; 2];
        for (j, &l) in lambdas.iter().enumerate() {
            // (k1 + k2 − λ m1) x1 = k2 x2
            let x = [k2, k1 + k2 - l * m1];
            let norm = (m1 * x[0] * x[0] + m2 * x[1] * x[1]).sqrt();
            phi[j] = [x[0] / norm, x[1] / norm];
        }
        Lumped { m: [m1, m2], k: [k1, k2], omega: lambdas.map(f64::sqrt), phi }
    }

    /// Participation along e3: Γ_j = φ_jᵀ M 1.
    fn gamma(&self, j: usize) -> f64 {
        self.m[0] * self.phi[j][0] + self.m[1] * self.phi[j][1]
    }

    /// The modal file: gamma_1 set to make the lateral base load visible.
    fn file(&self, gamma_1: [f64; 2]) -> String {
        let mut text = String::from(
            "mode,f [Hz],zeta,gamma_1 [kg^0.5],gamma_2 [kg^0.5],gamma_3 [kg^0.5],phi:top [kg^-0.5],stress:spring [MPa/(kg^0.5*m)]\n",
        );
        for (j, g1) in gamma_1.iter().enumerate() {
            let f = self.omega[j] / std::f64::consts::TAU;
            let stress = self.k[1] * (self.phi[j][1] - self.phi[j][0]) / 1e-4 / 1e6;
            text.push_str(&format!(
                "{},{f:?},0.01,{g1:?},0,{:?},{:?},{stress:?}\n",
                j + 1,
                self.gamma(j),
                self.phi[j][1]
            ));
        }
        text
    }
}

const BALL: &str = r#"
model ball(e = 0.6) {
    particle p { mass = 5 kg }
    contact floor: p on shelf { stiffness = 1e5 N/m; damping = 0 N*s/m; restitution = e; law = linear }
    output force = floor.force
}
vehicle ground { motion = stationary }
mount box on ground {
    at        = (0, 0, 0) m
    forward   = FORWARD
    structure = modal("modes.csv")
}
cargo b = ball() in box { start = START }
output load = box.structure.stress.spring
output sag  = box.structure.u.top
simulate { until = 1 s }
"#;

/// Compiles `scenario` beside its modal data file `modes.csv`, with no diagnostic.
fn compile_with_modes(scenario: &str, modes: &str) -> crate::ir::System {
    compile_files(&[("scenario.stow", scenario), ("modes.csv", modes)])
}

/// Compiles `scenario.stow`, the first of `files` (name, text), with no diagnostic.
pub(super) fn compile_files(files: &[(&str, &str)]) -> crate::ir::System {
    let mut loader = MemoryLoader::new();
    for (name, text) in files {
        loader = loader.with(Path::new(name), *text);
    }
    let mut sources = SourceMap::new();
    let (lowered, diags) =
        crate::pipeline::compile(Path::new("scenario.stow"), &mut loader, &mut sources, Purpose::Run, &[]);
    let diags = diags.into_vec();
    assert!(diags.is_empty(), "{}", crate::diag::render(&sources, &diags, crate::diag::Style::Plain));
    lowered.expect("compiles").system
}

/// The ball on the lumped structure's modes, with `gamma_1` participation along e1.
fn compile(lumped: &Lumped, gamma_1: [f64; 2], forward: &str, start: &str) -> crate::ir::System {
    let text = BALL.replace("FORWARD", forward).replace("START", start);
    compile_with_modes(&text, &lumped.file(gamma_1))
}

#[test]
fn the_modal_equations_take_the_base_load_in_the_mount_frame_and_the_contact_force() {
    let lumped = Lumped::new();
    // forward = (1, 1, 0): e1 = (1, 1, 0)/√2, so f_B1 = (f_x + f_y)/√2.
    let gamma_1 = [0.7, -0.2];
    let sys = &compile(&lumped, gamma_1, "(1, 1, 0)", "drop(10 mm)");
    assert_eq!(sys.n_states(), 6, "the particle, then two modes (η, η̇)");
    let mut interp = Interpreter::new(sys);
    let p = sys.default_params();
    let f = [1.5, -0.5, 9.7];
    let u = [f.as_slice(), &[0.0; 6]].concat();
    let y = [-0.001, -0.3, 0.002, 0.04, -0.0007, 0.01];
    let mut dy = [0.0; 6];
    interp.rhs(0.0, &y, &u, &p, &Mode::from_bits(1), &mut dy);
    let u_top = lumped.phi[0][1] * y[2] + lumped.phi[1][1] * y[4];
    let fc = -1e5 * (y[0] - u_top);
    assert!(close(dy[1], -f[2] + fc / 5.0, 1e-13), "{} vs {}", dy[1], -f[2] + fc / 5.0);
    let f_b1 = (f[0] + f[1]) / 2f64.sqrt();
    for j in 0..2 {
        let (w, eta, rate) = (lumped.omega[j], y[2 + 2 * j], y[3 + 2 * j]);
        let want = -2.0 * 0.01 * w * rate
            - w * w * eta
            - gamma_1[j] * f_b1
            - lumped.gamma(j) * f[2]
            - lumped.phi[j][1] * fc;
        assert_eq!(dy[2 + 2 * j], rate);
        assert!(close(dy[3 + 2 * j], want, 1e-12), "mode {j}: {} vs {want}", dy[3 + 2 * j]);
    }
    // The outputs: the hot spot's stress and the point's displacement.
    let mut out = [0.0; 3];
    interp.outputs(0.0, &y, &u, &p, &Mode::from_bits(1), &mut out);
    let stress: f64 =
        (0..2).map(|j| 1.5e6 * (lumped.phi[j][1] - lumped.phi[j][0]) / 1e-4 * y[2 + 2 * j]).sum();
    assert!(close(out[0], stress, 1e-12), "{} vs {stress}", out[0]);
    assert!(close(out[1], u_top, 1e-14));
    // Physically: the spring k2's force over 1 cm², from the node displacements Φ η.
    let x = [0, 1].map(|n| lumped.phi[0][n] * y[2] + lumped.phi[1][n] * y[4]);
    assert!(close(out[0], 1.5e6 * (x[1] - x[0]) / 1e-4, 1e-12));
}

#[test]
fn an_impact_on_the_structure_keeps_momentum_and_reverses_the_relative_velocity() {
    let lumped = Lumped::new();
    let sys = &compile(&lumped, [0.0; 2], "(1, 0, 0)", "drop(10 mm)");
    let mut interp = Interpreter::new(sys);
    let p = sys.default_params();
    let u = [[0.0, 0.0, 9.80665].as_slice(), &[0.0; 6]].concat();
    let e = 0.6;
    let before = [0.0, -2.0, 0.001, 0.3, -0.0002, -0.05];
    let mut y = before;
    let stays = interp.reset(0, 0, 0.0, &mut y, &u, &p, &Mode::from_bits(0)).bit(0);
    assert!(stays, "in contact after a touchdown");
    // Two modes of two degrees of freedom are complete: the structure's momentum is Γ₃ᵀ η̇.
    let momentum = |y: &[f64; 6]| 5.0 * y[1] + lumped.gamma(0) * y[3] + lumped.gamma(1) * y[5];
    assert!(close(momentum(&y), momentum(&before), 1e-14), "{} vs {}", momentum(&y), momentum(&before));
    let relative = |y: &[f64; 6]| y[1] - lumped.phi[0][1] * y[3] - lumped.phi[1][1] * y[5];
    assert!(
        close(relative(&y), -e * relative(&before), 1e-13),
        "{} vs {}",
        relative(&y),
        -e * relative(&before)
    );
    // The physical node velocities: only the struck node's changes (impulse on m2 alone).
    let node = |y: &[f64; 6], n: usize| lumped.phi[0][n] * y[3] + lumped.phi[1][n] * y[5];
    assert!((node(&y, 0) - node(&before, 0)).abs() < 1e-14, "{} vs {}", node(&y, 0), node(&before, 0));
    let impulse = 5.0 * (y[1] - before[1]);
    assert!(close(lumped.m[1] * (node(&y, 1) - node(&before, 1)), -impulse, 1e-13));
    // The positions do not jump.
    for i in [0, 2, 4] {
        assert_eq!(y[i], before[i]);
    }
}

#[test]
fn a_drop_starts_the_structure_at_its_static_self_weight_deflection() {
    let lumped = Lumped::new();
    let gamma_1 = [0.7, -0.2];
    let sys = &compile(&lumped, gamma_1, "(0, 1, 0)", "drop(10 mm)");
    let p = sys.default_params();
    // e1 = hull y: f_B1 = f_y.
    let f = [0.3, 1.2, 9.80665];
    let u0 = [f.as_slice(), &[0.0; 6]].concat();
    let (y, mode) = initial_state(sys, &p, &u0).unwrap();
    assert_eq!(mode, 0, "free");
    assert_eq!(y[0], 0.01);
    for (j, g1) in gamma_1.iter().enumerate() {
        let want = -(g1 * f[1] + lumped.gamma(j) * f[2]) / (lumped.omega[j] * lumped.omega[j]);
        assert!(close(y[2 + 2 * j], want, 1e-12), "mode {j}: {} vs {want}", y[2 + 2 * j]);
        assert_eq!(y[3 + 2 * j], 0.0);
    }
}

#[test]
fn a_settled_cargo_and_structure_are_at_rest_together() {
    let lumped = Lumped::new();
    let sys = &compile(&lumped, [0.0; 2], "(1, 0, 0)", "settled");
    let p = sys.default_params();
    let g = 9.80665;
    let u0 = [[0.0, 0.0, g].as_slice(), &[0.0; 6]].concat();
    let (y, mode) = initial_state(sys, &p, &u0).unwrap();
    assert_eq!(mode, 1, "in contact");
    let mut interp = Interpreter::new(sys);
    let mut dy = [0.0; 6];
    interp.rhs(0.0, &y, &u0, &p, &mode, &mut dy);
    for (i, a) in dy.iter().enumerate() {
        assert!(a.abs() < 1e-9, "state {i} moves at {a}");
    }
    // Physically: the nodes sag under their weight and the ball's, x = K⁻¹ f.
    let [m1, m2] = lumped.m;
    let [k1, k2] = lumped.k;
    let x2_from_x1 = (m2 + 5.0) * g / k2;
    let x1 = -(m1 + m2 + 5.0) * g / k1;
    let x2 = x1 - x2_from_x1;
    let node = |n: usize| lumped.phi[0][n] * y[2] + lumped.phi[1][n] * y[4];
    assert!(close(node(0), x1, 1e-12), "{} vs {x1}", node(0));
    assert!(close(node(1), x2, 1e-12), "{} vs {x2}", node(1));
    // The ball rests on the top node, pressed in by its weight.
    assert!(close(y[0], x2 - 5.0 * g / 1e5, 1e-12), "{} vs {}", y[0], x2 - 5.0 * g / 1e5);
}

/// A ball on the flexible shelf of docs/physics.md §4, or on its one-mode structure.
const ON_ONE_MODE: &str = r#"
model ball() {
    particle p { mass = 5 kg }
    contact floor: p on shelf { stiffness = 1e5 N/m; damping = 40 N*s/m; restitution = 0.6 }
    output force = floor.force
}
vehicle ground { motion = stationary }
mount box on ground {
    at = (0, 0, 0) m
    SUPPORT
}
cargo b = ball() in box { start = START }
simulate { until = 1 s }
"#;

#[test]
fn one_mode_is_the_flexible_shelf_less_its_centripetal_term() {
    // §7 with φ = 1/√m, Γ3 = √m, ω² = k/m, ζ = c/(2√(k m)) is §4 in η = √m q_sh: the same
    // right-hand side (without hull rotation, which acts on §4's shelf and not on §7's
    // structure), the same impact and the same starts, to rounding.
    let (m, k, c): (f64, f64, f64) = (10.0, 1e6, 100.0);
    let file = format!(
        "mode,f [Hz],zeta,gamma_1 [kg^0.5],gamma_2 [kg^0.5],gamma_3 [kg^0.5],phi:floor [kg^-0.5]\n1,{:?},{:?},0,0,{:?},{:?}\n",
        (k / m).sqrt() / std::f64::consts::TAU,
        c / (2.0 * (k * m).sqrt()),
        m.sqrt(),
        1.0 / m.sqrt()
    );
    let compile = |support: &str, start: &str| {
        compile_with_modes(&ON_ONE_MODE.replace("SUPPORT", support).replace("START", start), &file)
    };
    let shelf_support = "shelf = flexible(mass = 10 kg, stiffness = 1e6 N/m, damping = 100 N*s/m)";
    let modal_support = "structure = modal(\"modes.csv\")";
    let root_m = m.sqrt();
    let to_modal = |y: [f64; 4]| [y[0], y[1], root_m * y[2], root_m * y[3]];
    let u = [[0.4, -0.3, 9.7].as_slice(), &[0.0; 6]].concat();
    for start in ["drop(20 mm)", "settled"] {
        let (shelf, modal) = (compile(shelf_support, start), compile(modal_support, start));
        let (ps, pm) = (shelf.default_params(), modal.default_params());
        // Starts.
        let (ys, ms) = initial_state(&shelf, &ps, &u).unwrap();
        let (ym, mm) = initial_state(&modal, &pm, &u).unwrap();
        assert_eq!(ms, mm, "{start}");
        let want = to_modal([ys[0], ys[1], ys[2], ys[3]]);
        for (got, want) in ym.iter().zip(want) {
            assert!(close(*got, want, 1e-13) || (got - want).abs() < 1e-18, "{start}: {ym:?} vs {want:?}");
        }
    }
    let (shelf, modal) = (compile(shelf_support, "drop(20 mm)"), compile(modal_support, "drop(20 mm)"));
    let (mut on_shelf, mut on_modes) = (Interpreter::new(&shelf), Interpreter::new(&modal));
    let (ps, pm) = (shelf.default_params(), modal.default_params());
    for (y, bits) in [([-0.001, -0.4, -0.0003, 0.02], 1), ([0.004, -1.1, -0.0001, -0.3], 0)] {
        // Right-hand sides, in contact and free.
        let (mut ds, mut dm) = ([0.0; 4], [0.0; 4]);
        on_shelf.rhs(0.0, &y, &u, &ps, &Mode::from_bits(bits), &mut ds);
        on_modes.rhs(0.0, &to_modal(y), &u, &pm, &Mode::from_bits(bits), &mut dm);
        for (got, want) in dm.iter().zip(to_modal(ds)) {
            assert!(close(*got, want, 1e-13), "{bits}: {dm:?} vs {:?}", to_modal(ds));
        }
    }
    // The impact: the touchdown arm of the contact's guard.
    for y in [[0.0, -2.0, -0.0001, 0.5], [0.0, -0.3, -0.0002, -0.01]] {
        let (mut ys, mut ym) = (y, to_modal(y));
        let bit_s = on_shelf.reset(0, 0, 0.0, &mut ys, &u, &ps, &Mode::from_bits(0)).bit(0);
        let bit_m = on_modes.reset(0, 0, 0.0, &mut ym, &u, &pm, &Mode::from_bits(0)).bit(0);
        assert_eq!(bit_s, bit_m);
        for (got, want) in ym.iter().zip(to_modal(ys)) {
            assert!(close(*got, want, 1e-13), "{ym:?} vs {:?}", to_modal(ys));
        }
    }
}

#[test]
fn the_modes_share_one_tolerance_bounded_by_the_points_and_the_mass() {
    // The mode coordinate that moves the most mobile point by 1 m, or the captured mass
    // `max_d Σ Γ²` by 1 m, whichever is finer: a structure whose points barely move (a tiny φ)
    // keeps the mass's bound, where `1/φ` alone left its modes, and their stresses, unchecked.
    let lumped = Lumped::new();
    let tolerance = |file: String| {
        let text = BALL.replace("FORWARD", "(1, 0, 0)").replace("START", "drop(10 mm)");
        let states = compile_with_modes(&text, &file).states;
        assert_eq!(states[0].tolerance_scale, 1.0, "a particle's height is in metres");
        let scales: Vec<f64> = states[2..].iter().map(|s| s.tolerance_scale).collect();
        assert!(scales.iter().all(|&s| s == scales[0]), "one tolerance for every mode: {scales:?}");
        scales[0]
    };
    // The exact lumped modes: the top node's largest shape decides (1/φ is below √(m1 + m2)).
    let reach = lumped.phi[0][1].abs().max(lumped.phi[1][1].abs());
    assert!(close(tolerance(lumped.file([0.0; 2])), 1.0 / reach, 1e-15));
    assert!(1.0 / reach < (lumped.m[0] + lumped.m[1]).sqrt());
    // The same modes with the point all but still: the captured mass decides.
    let moving = lumped.file([0.0; 2]);
    let still = moving.lines().enumerate().map(|(i, line)| {
        if i == 0 {
            return line.to_string();
        }
        let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
        cells[6] = "1e-9".into();
        cells.join(",")
    });
    let still: String = still.map(|l| l + "\n").collect();
    let captured: f64 = (0..2).map(|j| lumped.gamma(j) * lumped.gamma(j)).sum();
    assert!(close(tolerance(still), captured.sqrt(), 1e-12), "√(Σ Γ²) = {}", captured.sqrt());
}
