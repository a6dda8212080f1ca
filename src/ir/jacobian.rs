//! The Jacobian `∂rhs_i/∂y_j` of a system's right-hand side, built symbolically in the same
//! pool, for the implicit method (docs/physics.md §10).
//!
//! Each column is the forward-mode derivative of the right-hand side with respect to one
//! state, by the chain rules of `ir::derivative` with the leaf rule `∂y_j/∂y_j = 1` and every
//! other leaf (time, inputs, parameters, mode bits, the other states) 0. The mode bits stay
//! in the entries as they are in the right-hand side, so one list serves every mode; at a
//! branch (`|x|`, `min`, `max`, `select`) an entry is the derivative of the branch taken.
//!
//! The Jacobian is sparse: only the entries that are not the constant 0 are kept, as
//! `(row, col, expression)`, column by column and in each column by row. Nothing is
//! differentiated that cannot depend on the state: each node's set of states its derivative
//! may involve (a sorted list, computed once bottom-up) prunes the walk, so a column costs
//! the nodes that depend on its state, and a column of particles on its neighbour springs
//! costs a few nodes per state.

use crate::diag::Span;
use crate::expr::{ExprId, ExprPool, Func1, Func2, Node};
use crate::ir::derivative::{Forward, LeafRule};

/// One entry of the Jacobian that is not the constant 0: `∂rhs_row/∂y_col = value`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct JacobianEntry {
    /// The equation, an index into `rhs`.
    pub row: u32,
    /// The state differentiated for, an index into `y`.
    pub col: u32,
    /// The partial derivative, a function of `(t, y, u, p, mode)`.
    pub value: ExprId,
}

/// The leaf rule of `∂/∂y_col`.
struct PartialFor(u32);

impl LeafRule for PartialFor {
    fn leaf(&self, pool: &mut ExprPool, leaf: Node, span: Span, zero: ExprId) -> ExprId {
        match leaf {
            Node::State(i) if i == self.0 => pool.constant(1.0, span),
            _ => zero,
        }
    }
}

/// For each node under `roots`, the states its derivative may involve, sorted: the union of
/// its operands' (the branches' only, for a `select`; none for a comparison or `!`, whose
/// derivative is 0). Nodes not under `roots` get none. Children have smaller ids than their
/// parents (a node is interned after its operands), so one pass up the ids does it.
fn state_dependencies(pool: &ExprPool, roots: &[ExprId]) -> Vec<Vec<u32>> {
    let top = roots.iter().map(|r| r.0 as usize + 1).max().unwrap_or(0);
    let mut reached = vec![false; top];
    for r in roots {
        reached[r.0 as usize] = true;
    }
    for id in (0..top).rev() {
        if !reached[id] {
            continue;
        }
        match pool.node(ExprId(id as u32)) {
            Node::Unary(_, a) => reached[a.0 as usize] = true,
            Node::Binary(_, a, b) => {
                reached[a.0 as usize] = true;
                reached[b.0 as usize] = true;
            }
            Node::Select(c, a, b) => {
                for x in [c, a, b] {
                    reached[x.0 as usize] = true;
                }
            }
            _ => {}
        }
    }
    let mut deps: Vec<Vec<u32>> = vec![Vec::new(); top];
    for id in 0..top {
        if !reached[id] {
            continue;
        }
        let union = |deps: &[Vec<u32>], a: ExprId, b: ExprId| union(&deps[a.0 as usize], &deps[b.0 as usize]);
        deps[id] = match pool.node(ExprId(id as u32)) {
            Node::State(i) => vec![i],
            Node::Unary(Func1::Not, _) => Vec::new(),
            Node::Unary(_, a) => deps[a.0 as usize].clone(),
            Node::Binary(Func2::Lt | Func2::Le | Func2::Eq | Func2::Ne, ..) => Vec::new(),
            Node::Binary(_, a, b) | Node::Select(_, a, b) => union(&deps, a, b),
            _ => Vec::new(),
        };
    }
    deps
}

/// The sorted union of two sorted lists.
fn union(a: &[u32], b: &[u32]) -> Vec<u32> {
    if a.is_empty() || a == b {
        return b.to_vec();
    }
    if b.is_empty() {
        return a.to_vec();
    }
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].cmp(&b[j]) {
            std::cmp::Ordering::Less => {
                out.push(a[i]);
                i += 1;
            }
            std::cmp::Ordering::Greater => {
                out.push(b[j]);
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                out.push(a[i]);
                i += 1;
                j += 1;
            }
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

/// The entries of `∂rhs/∂y` that are not the constant 0, built in `pool` (after every node
/// already there, so no existing id changes), column by column, each column by row.
pub fn jacobian(pool: &mut ExprPool, rhs: &[ExprId]) -> Vec<JacobianEntry> {
    let deps = state_dependencies(pool, rhs);
    // The rows of each column: the equations that depend on its state.
    let n = rhs.len();
    let mut rows_of: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (row, r) in rhs.iter().enumerate() {
        for &col in &deps[r.0 as usize] {
            // A state index past the system's states cannot occur in a lowered system.
            if let Some(rows) = rows_of.get_mut(col as usize) {
                rows.push(row as u32);
            }
        }
    }
    let zero = pool.constant(0.0, Span::default());
    let mut entries = Vec::new();
    let mut forward = Forward::new(PartialFor(0), true);
    for (col, rows) in rows_of.iter().enumerate() {
        let col = col as u32;
        forward.restart(PartialFor(col));
        let independent = |e: ExprId| deps.get(e.0 as usize).is_none_or(|d| d.binary_search(&col).is_err());
        for &row in rows {
            let value = forward.of(pool, rhs[row as usize], independent);
            if value != zero {
                entries.push(JacobianEntry { row, col, value });
            }
        }
    }
    entries
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::backend::Backend;
    use crate::ir::interp::Interpreter;
    use crate::ir::system::System;
    use crate::solve::Mode;

    /// SplitMix64, a fixed seed: every run tests the same states.
    struct Rng(u64);

    impl Rng {
        fn unit(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }

        fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.unit()
        }
    }

    fn compile(files: &[(&str, &str)]) -> System {
        crate::ir::modal_tests::compile_files(files)
    }

    /// The dense Jacobian (column-major) from the system's entries, by the interpreter.
    fn symbolic(sys: &System, interp: &mut Interpreter, args: (&[f64], &[f64], &[f64], &Mode)) -> Vec<f64> {
        let (y, u, p, mode) = args;
        let n = sys.n_states();
        let mut values = vec![0.0; sys.jacobian.len()];
        interp.jacobian(0.3, y, u, p, mode, &mut values);
        let mut dense = vec![0.0; n * n];
        for (e, v) in sys.jacobian.iter().zip(values) {
            dense[e.col as usize * n + e.row as usize] = v;
        }
        dense
    }

    /// The dense Jacobian (column-major) by central differences of the interpreter's rhs,
    /// and for each element the rounding error of its difference (a few ulps of the values
    /// differenced, over the step).
    fn differences(interp: &mut Interpreter, args: (&[f64], &[f64], &[f64], &Mode)) -> (Vec<f64>, Vec<f64>) {
        let (y, u, p, mode) = args;
        let n = y.len();
        let (mut dense, mut rounding) = (vec![0.0; n * n], vec![0.0; n * n]);
        let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
        let mut yh = y.to_vec();
        for j in 0..n {
            let h = 1e-6 * y[j].abs().max(1e-3);
            yh[j] = y[j] + h;
            interp.rhs(0.3, &yh, u, p, mode, &mut plus);
            yh[j] = y[j] - h;
            interp.rhs(0.3, &yh, u, p, mode, &mut minus);
            yh[j] = y[j];
            for i in 0..n {
                dense[j * n + i] = (plus[i] - minus[i]) / (2.0 * h);
                rounding[j * n + i] = 16.0 * f64::EPSILON * plus[i].abs().max(minus[i].abs()) / h;
            }
        }
        (dense, rounding)
    }

    /// The system's Jacobian against central differences at `cases` random states (each
    /// state within `scale[i]` of 0), in each of `modes`, every entry of the dense matrix
    /// (those not listed must be 0): within 1e-6 of the largest entry of its row, and the
    /// differences' rounding error.
    fn check(
        what: &str,
        sys: &System,
        states: &dyn Fn(&mut Rng, usize) -> f64,
        modes: &[Mode],
        cases: usize,
    ) {
        assert!(sys.signals_resolved(), "{what}");
        let n = sys.n_states();
        let mut interp = Interpreter::new(sys);
        let p = sys.default_params();
        let mut rng = Rng(0x1ac0 ^ n as u64);
        for mode in modes {
            for case in 0..cases {
                let y: Vec<f64> = (0..n).map(|i| states(&mut rng, i)).collect();
                let u: Vec<f64> = (0..sys.inputs.len())
                    .map(|k| if k % 9 == 2 { rng.uniform(5.0, 15.0) } else { rng.uniform(-2.0, 2.0) })
                    .collect();
                let args = (&y[..], &u[..], &p[..], mode);
                let exact = symbolic(sys, &mut interp, args);
                let (fd, rounding) = differences(&mut interp, args);
                for i in 0..n {
                    let scale = (0..n).map(|j| fd[j * n + i].abs()).fold(0.0, f64::max);
                    for j in 0..n {
                        let (a, b) = (exact[j * n + i], fd[j * n + i]);
                        assert!(
                            (a - b).abs() <= 1e-6 * scale + rounding[j * n + i],
                            "{what}, {mode:?}, case {case}: ∂f{i}/∂y{j} = {a:e}, differences {b:e} \
                             (row scale {scale:e}), y = {y:?}"
                        );
                    }
                }
            }
        }
    }

    const BAG: &str = r#"
use cargo.sand_bag
vehicle hull { motion = stationary }
mount box on hull { at = (0.3, -0.2, 0.5) m; normal = (0, 0.2, 1) }
cargo bag = sand_bag(law = LAW) in box { start = drop(10 mm) }
output f = bag.force
simulate { until = 1 s }
"#;

    #[test]
    fn a_bag_in_and_out_of_contact_has_the_jacobian_of_its_differences() {
        for law in ["compression_only", "clipped", "linear"] {
            let sys = compile(&[("scenario.stow", &BAG.replace("LAW", law))]);
            assert_eq!(sys.modes.len(), 1);
            // Heights both sides of the shelf, so both branches of each law are taken.
            let states = |rng: &mut Rng, _: usize| rng.uniform(-0.05, 0.05);
            check(law, &sys, &states, &[Mode::from_bits(0), Mode::from_bits(1)], 40);
            // In contact the bottom's force depends on its height and velocity; free it does not.
            let free =
                |sys: &System, rows: &[u32]| sys.jacobian.iter().filter(|e| rows.contains(&e.row)).count();
            assert!(free(&sys, &[0, 1, 2, 3]) >= 6, "{law}: {:?}", sys.jacobian);
        }
    }

    #[test]
    fn a_flexible_shelf_and_its_cargos_have_the_jacobian_of_their_differences() {
        let text = r#"
model ball(m = 5 kg, e = 0.7) {
    particle p { mass = m }
    contact hit: p on shelf { stiffness = 1e5 N/m; damping = 40 N*s/m; restitution = e }
}
vehicle ground { motion = stationary }
mount box on ground {
    at = (0, 0, 0) m
    shelf = flexible(mass = 10 kg, stiffness = 1e6 N/m, damping = 100 N*s/m)
}
cargo b = ball() in box { start = drop(20 mm) }
cargo c = ball(m = 2 kg, e = 0) in box { start = drop(10 mm) }
output load = box.shelf.force
simulate { until = 1 s }
"#;
        let sys = compile(&[("scenario.stow", text)]);
        assert_eq!(sys.n_states(), 6);
        let states = |rng: &mut Rng, _: usize| rng.uniform(-0.02, 0.02);
        let modes = [0b00, 0b01, 0b10, 0b11].map(Mode::from_bits);
        check("flexible shelf", &sys, &states, &modes, 40);
    }

    #[test]
    fn a_modal_structure_has_the_jacobian_of_its_differences() {
        let scenario = r#"
model ball() {
    particle p { mass = 5 kg }
    contact floor: p on shelf { stiffness = 1e5 N/m; damping = 30 N*s/m; law = clipped }
}
vehicle ground { motion = stationary }
mount box on ground { at = (0, 0, 0) m; forward = (1, 1, 0); structure = modal("modes.csv") }
cargo b = ball() in box { start = drop(10 mm) }
output sag = box.structure.u.top
simulate { until = 1 s }
"#;
        let modes = "mode,f [Hz],zeta,gamma_1 [kg^0.5],gamma_2 [kg^0.5],gamma_3 [kg^0.5],phi:top [kg^-0.5],stress:spring [MPa/(kg^0.5*m)]\n\
                     1,80,0.02,0.7,0,2.9,0.3,1\n\
                     2,210,0.01,-0.2,0,0.8,-0.45,2\n";
        let sys = compile(&[("scenario.stow", scenario), ("modes.csv", modes)]);
        assert_eq!(sys.n_states(), 6);
        let states = |rng: &mut Rng, _: usize| rng.uniform(-0.01, 0.01);
        check("modal", &sys, &states, &[Mode::from_bits(0), Mode::from_bits(1)], 40);
    }

    #[test]
    fn a_3d_cargo_with_friction_and_walls_has_the_jacobian_of_its_differences() {
        let text = r#"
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
mount box on hull { at = (0.4, -0.3, 0.8) m; normal = (0.1, -0.2, 1); forward = (1, 0.3, 0) }
cargo c = pair() in box {
    space = 3d
    start = drop(5 mm)
    at    = (0.01, -0.02) m
    walls = { x = -0.3 m .. 0.3 m, y = -0.05 m .. 0.2 m }
}
output ft = c.floor.friction
simulate { until = 1 s }
"#;
        let sys = compile(&[("scenario.stow", text)]);
        let n = sys.n_states();
        // Two particles (q, v, x, vx, y, vy), then the floor's bristle (zb_x, zb_y).
        assert_eq!(n, 14, "{:?}", sys.states.iter().map(|s| &s.name).collect::<Vec<_>>());
        let states_of: Vec<(String, &str)> = sys.states.iter().map(|s| (s.name.clone(), s.unit)).collect();
        // Velocities of a few dm/s; heights and bristles of a mm or two (elastic,
        // transitional and plastic bristles); positions inside and beyond the walls.
        let states = move |rng: &mut Rng, i: usize| {
            let (name, unit) = &states_of[i];
            if *unit == "m/s" {
                rng.uniform(-0.3, 0.3)
            } else if name.ends_with(".x") {
                rng.uniform(-0.32, 0.32)
            } else if name.ends_with(".y") {
                rng.uniform(-0.07, 0.22)
            } else {
                rng.uniform(-2e-3, 2e-3)
            }
        };
        let bits = sys.modes.len() as u32;
        let mut modes = vec![Mode::from_bits(0), Mode::from_bits((1 << bits) - 1)];
        modes.extend((0..bits).map(|b| Mode::from_bits(1 << b)));
        check("3-D pair", &sys, &states, &modes, 25);
    }

    #[test]
    fn a_particle_column_has_a_banded_jacobian() {
        let text = r#"
use cargo.particle_column
vehicle ground { motion = stationary }
mount box on ground { at = (0, 0, 0) m; normal = (0, 0, 1) }
cargo column = particle_column(n = 1000) in box { start = drop(10 mm) }
output f = column.force
simulate { until = 1 s }
"#;
        let sys = compile(&[("scenario.stow", text)]);
        let n = sys.n_states();
        assert_eq!(n, 2000);
        let mut per_row = vec![0; n];
        for e in &sys.jacobian {
            per_row[e.row as usize] += 1;
            // A particle's equations read only its own and its neighbours' states.
            let (row_particle, col_particle) = (e.row / 2, e.col / 2);
            assert!(row_particle.abs_diff(col_particle) <= 1, "{e:?}");
        }
        // dq/dt = v: one entry; dv/dt: its own and its neighbours' q and v.
        assert!(per_row.iter().all(|&k| (1..=6).contains(&k)), "{per_row:?}");
        assert!(sys.jacobian.len() <= 4 * n, "{}", sys.jacobian.len());
        // Building it again (every node is there already, the walk is the same) costs
        // little: a column costs the nodes that depend on its state, not the whole system.
        let mut pool = sys.pool.clone();
        let started = std::time::Instant::now();
        assert_eq!(jacobian(&mut pool, &sys.rhs), sys.jacobian);
        let elapsed = started.elapsed().as_secs_f64();
        assert_eq!(pool.len(), sys.pool.len());
        eprintln!("the Jacobian of {n} states: {} entries in {elapsed:.3} s", sys.jacobian.len());
        // And small enough that differences can check it.
        let small = compile(&[("scenario.stow", &text.replace("n = 1000", "n = 6"))]);
        let states = |rng: &mut Rng, _: usize| rng.uniform(-0.01, 0.01);
        check("column of 6", &small, &states, &[Mode::from_bits(0), Mode::from_bits(1)], 20);
    }
}
