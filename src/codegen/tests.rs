//! The JIT against the interpreter (the reference backend): every model in `models/`, a set
//! of scenarios exercising every element and law, and hand-built systems with every node kind,
//! on hundreds of random states, inputs, parameters and modes, compared bit for bit
//! (`to_bits`), NaNs included. Every operation the JIT emits is the same IEEE-754 operation
//! the interpreter performs, or a call of the interpreter's own function, so there is no
//! tolerance anywhere here. Also: the code is freed with the last clone, clones run on other
//! threads, and the cranelift text is what the JIT compiles.

use crate::solve::Mode;
use std::collections::HashSet;
use std::path::Path;

use super::{Jit, clif_text};
use crate::diag::{Severity, SourceMap, Span};
use crate::expr::{ExprId, Func1, Func2, Node, max as stow_max, min as stow_min};
use crate::ir::backend::Backend;
use crate::ir::interp::Interpreter;
use crate::ir::system::{OutputDef, Reset, System};
use crate::pipeline::{self, compile_text};
use crate::sema::Purpose;

/// SplitMix64: a fixed-seed generator, so every run tests the same cases.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Mostly a number of the size `scale`, sometimes one of the values where floating point
    /// is subtle (when `special`).
    fn value(&mut self, scale: f64, special: bool) -> f64 {
        if special && self.unit() < 0.08 {
            let k = (self.next_u64() % SPECIAL.len() as u64) as usize;
            return SPECIAL[k];
        }
        self.uniform(-scale, scale)
    }
}

/// Values where floating-point operations differ in their corner cases.
const SPECIAL: [f64; 12] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    2.5,
    f64::NAN,
    -f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MIN_POSITIVE,
    5e-324,
    f64::MAX,
];

/// Whether two slices hold the same bits; the first index where they do not.
fn first_difference(a: &[f64], b: &[f64]) -> Option<usize> {
    a.iter().zip(b).position(|(x, y)| x.to_bits() != y.to_bits())
}

/// The arguments of one comparison.
struct Case {
    t: f64,
    y: Vec<f64>,
    u: Vec<f64>,
    p: Vec<f64>,
    mode: Mode,
}

fn random_case(sys: &System, rng: &mut Rng, special: bool) -> Case {
    let defaults = sys.default_params();
    // Heights and velocities of a few cm and m/s, channels of a few g and rad/s, parameters
    // within a factor of two of their defaults.
    let y = (0..sys.n_states()).map(|_| rng.value(0.1, special)).collect();
    let u = (0..sys.inputs.len()).map(|_| rng.value(20.0, special)).collect();
    let p = defaults
        .iter()
        .map(|&d| if special && rng.unit() < 0.03 { rng.value(1.0, true) } else { d * rng.uniform(0.5, 2.0) })
        .collect();
    // Random bits, a word at a time, as many words as the system's modes need.
    let mut mode = Mode::from_bits(rng.next_u64());
    for bit in 64..sys.modes.len() as u32 {
        if bit % 64 == 0 {
            let word = rng.next_u64();
            (0..64).for_each(|k| mode.set(bit + k, (word >> k) & 1 == 1));
        }
    }
    Case { t: rng.uniform(0.0, 10.0), y, u, p, mode }
}

/// Runs every function of the system (the Jacobian's entries too) on both backends for `cases` random cases and panics,
/// naming the function, the index and both values, at the first bit that differs.
fn assert_backends_agree(sys: &System, what: &str, cases: usize, special: bool) {
    assert!(sys.signals_resolved(), "{what}: a checker placeholder reaches the backends");
    let mut interp = Interpreter::new(sys);
    let mut jit = Jit::compile(sys).unwrap_or_else(|e| panic!("{what}: {e}"));
    let mut rng = Rng(0x5705_u64 ^ sys.n_states() as u64);
    let (n, ng, no, ns) = (sys.n_states(), sys.guards.len(), sys.outputs.len(), sys.switches.len());
    let nj = sys.jacobian.len();
    assert!(nj > 0 || n == 0, "{what}: no Jacobian entries");
    let len = n.max(ng).max(no).max(ns).max(nj);
    let (mut a, mut b) = (vec![0.0; len], vec![0.0; len]);
    for case in 0..cases {
        let Case { t, y, u, p, mode } = random_case(sys, &mut rng, special);
        let report = |function: &str, i: usize, a: &[f64], b: &[f64]| {
            panic!(
                "{what}, case {case}, {function}[{i}]: interpreter {:e} ({:#x}), JIT {:e} ({:#x})\n\
                 t = {t}, y = {y:?}, u = {u:?}, p = {p:?}, mode = {mode:#x}",
                a[i],
                a[i].to_bits(),
                b[i],
                b[i].to_bits()
            )
        };
        interp.rhs(t, &y, &u, &p, &mode, &mut a[..n]);
        jit.rhs(t, &y, &u, &p, &mode, &mut b[..n]);
        if let Some(i) = first_difference(&a[..n], &b[..n]) {
            report("rhs", i, &a, &b);
        }
        interp.guards(t, &y, &u, &p, &mode, &mut a[..ng]);
        jit.guards(t, &y, &u, &p, &mode, &mut b[..ng]);
        if let Some(i) = first_difference(&a[..ng], &b[..ng]) {
            report("guards", i, &a, &b);
        }
        interp.outputs(t, &y, &u, &p, &mode, &mut a[..no]);
        jit.outputs(t, &y, &u, &p, &mode, &mut b[..no]);
        if let Some(i) = first_difference(&a[..no], &b[..no]) {
            report("outputs", i, &a, &b);
        }
        interp.switches(t, &y, &u, &p, &mode, &mut a[..ns]);
        jit.switches(t, &y, &u, &p, &mode, &mut b[..ns]);
        if let Some(i) = first_difference(&a[..ns], &b[..ns]) {
            report("switches", i, &a, &b);
        }
        interp.jacobian(t, &y, &u, &p, &mode, &mut a[..nj]);
        jit.jacobian(t, &y, &u, &p, &mode, &mut b[..nj]);
        if let Some(i) = first_difference(&a[..nj], &b[..nj]) {
            report("jacobian", i, &a, &b);
        }
        // The inputs and, after them, slopes (the inputs reversed: any values will do).
        let slopes: Vec<f64> = u.iter().copied().chain(u.iter().rev().copied()).collect();
        interp.output_rates(t, &y, &slopes, &p, &mode, &mut a[..no]);
        jit.output_rates(t, &y, &slopes, &p, &mode, &mut b[..no]);
        if let Some(i) = first_difference(&a[..no], &b[..no]) {
            report("output_rates", i, &a, &b);
        }
        interp.guard_rates(t, &y, &slopes, &p, &mode, &mut a[..ng]);
        jit.guard_rates(t, &y, &slopes, &p, &mode, &mut b[..ng]);
        if let Some(i) = first_difference(&a[..ng], &b[..ng]) {
            report("guard_rates", i, &a, &b);
        }
        interp.switch_rates(t, &y, &slopes, &p, &mode, &mut a[..ns]);
        jit.switch_rates(t, &y, &slopes, &p, &mode, &mut b[..ns]);
        if let Some(i) = first_difference(&a[..ns], &b[..ns]) {
            report("switch_rates", i, &a, &b);
        }
        for (k, guard) in sys.guards.iter().enumerate() {
            for arm in 0..guard.arms.len() {
                let (mut ya, mut yb) = (y.clone(), y.clone());
                let mode_a = interp.reset(k, arm, t, &mut ya, &u, &p, &mode);
                let mode_b = jit.reset(k, arm, t, &mut yb, &u, &p, &mode);
                if let Some(i) = first_difference(&ya, &yb) {
                    report(&format!("reset_{k}_{arm}: y"), i, &ya, &yb);
                }
                assert_eq!(mode_a, mode_b, "{what}, case {case}, reset_{k}_{arm}: the mode after");
            }
        }
    }
}

/// The `.stow` files of the crate's `models/` folder, with their text.
fn model_files() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "stow"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(), text)
        })
        .collect()
}

/// Compiles a model file as `stow check` would, with its data files from disk (a modal
/// structure is part of the system), and a data file that cannot be read a warning.
fn lower_for_check(name: &str, text: &str) -> System {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models").join(name);
    assert_eq!(std::fs::read_to_string(&path).ok().as_deref(), Some(text), "{name} is the file on disk");
    let mut loader = crate::fs::FsLoader::new(None);
    let mut sources = SourceMap::new();
    let (lowered, diags) = pipeline::compile(&path, &mut loader, &mut sources, Purpose::Check, &[]);
    let errors: Vec<_> = diags.as_slice().iter().filter(|d| d.severity() == Severity::Error).collect();
    assert!(
        errors.is_empty(),
        "{name}: {}",
        crate::diag::render(&sources, diags.as_slice(), crate::diag::Style::Plain)
    );
    lowered.unwrap_or_else(|| panic!("{name} is not a scenario")).system
}

#[test]
fn every_model_runs_the_same_on_both_backends() {
    let models = model_files();
    assert!(models.len() >= 3, "found only {} models", models.len());
    for (name, text) in &models {
        let sys = lower_for_check(name, text);
        assert_backends_agree(&sys, name, 300, false);
        assert_backends_agree(&sys, name, 200, true);
    }
}

const DROP: &str = r#"
use cargo.sand_bag
vehicle ground { motion = stationary(g = 9.81 m/s^2) }
mount box on ground { at = (0, 0, 0) m; normal = (0, 0, 1) }
cargo bag = sand_bag() in box { start = drop(50 mm) }
output contact = bag.force
simulate { until = 1.5 s }
"#;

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
cargo c = ball(m = 2 kg, e = 0) in box { start = drop(10 mm) }
output load = box.shelf.force
output deflection = box.shelf.q
output hit = b.p.q - box.shelf.q
simulate { until = 1 s }
"#;

/// A tilted, offset mount on a rotating hull, with every contact law on one vehicle and a
/// second vehicle, so the mount transform reads all eighteen channels.
const LAWS_AND_MOUNTS: &str = r#"
use cargo.sand_bag
use cargo.particle_column
vehicle hull { motion = stationary }
vehicle trailer { motion = stationary }
mount box on hull { at = (-2, -1.25, 1.25) m; normal = (0, 0.6, 0.8) }
mount rack on hull { at = (1.5, 0.5, -0.3) m; normal = (0.1, -0.2, 1) }
mount bed on trailer { at = (-4, 0, 0.8) m; normal = (0, 0, 1) }
cargo a = sand_bag(law = compression_only) in box { start = drop(10 mm) }
cargo b = sand_bag(law = clipped, restitution = 0.3) in rack { start = settled }
cargo c = sand_bag(law = linear, restitution = 1) in bed { start = drop(5 mm) }
cargo d = particle_column(n = 7, law = clipped) in bed { start = settled }
output fa = a.force
output fb = b.force
output fc = c.force
output fd = d.force
output s = box.specific_force
output g = rack.gload
output top = d.p[6].q
simulate { until = 1 s }
"#;

/// Every function and operator the language has, over states, inputs and parameters.
const FUNCTIONS: &str = r#"
use cargo.sand_bag
param a = 0.3
param b = 1.7
vehicle hull { motion = stationary }
mount box on hull { at = (-2, -1.25, 1.25) m; normal = (0, 0, 1) }
cargo bag = sand_bag() in box { start = drop(50 mm) }
output e = exp(bag.lower.q / 1 m) + ln(abs(bag.upper.q / 1 m)) * sin(a) - cos(bag.lower.v / 1 m/s)
output t = tan(bag.upper.v / 1 m/s)
output r = sqrt(abs(bag.force / 1 N))
output mm = min(bag.lower.q, bag.upper.q) - max(bag.lower.v * 1 s, 0 m) + max(0 m, bag.upper.q)
output pw = (bag.lower.q / 1 m) ^ 2 + (bag.upper.q / 1 m) ^ 3 + (bag.lower.v / 1 m/s) ^ -1
output ph = (abs(bag.lower.q) / 1 m) ^ 0.5 + (abs(bag.upper.q) / 1 m) ^ 1.5 + abs(a) ^ b
output cmp = if bag.lower.q < bag.upper.q { 1 } else { 2 } + if bag.lower.q <= 0 m { 3 } else { 4 }
output cmp2 = if bag.lower.v > bag.upper.v { 1 } else if bag.lower.v >= 0 m/s { 5 } else { 6 }
output eq = if bag.lower.q == bag.upper.q { 1 N } else { bag.force } + if a != b { 1 N } else { 0 N }
output g = box.gload
simulate { until = 1 s }
"#;

#[test]
fn scenarios_with_every_element_run_the_same_on_both_backends() {
    let column_settled = r#"
use cargo.particle_column
vehicle ground { motion = stationary }
mount box on ground { at = (0.5, -0.5, 1) m; normal = (0, 0.3, 1) }
cargo column = particle_column(n = 50) in box { start = settled }
output contact = column.force
output top = column.p[49].q
simulate { until = 1 s }
"#;
    for (name, text) in [
        ("drop", DROP),
        ("flexible shelf", FLEXIBLE),
        ("laws and mounts", LAWS_AND_MOUNTS),
        ("functions", FUNCTIONS),
        ("column", column_settled),
    ] {
        let sys = compile_text(text).unwrap_or_else(|e| panic!("{name}: {e}")).system;
        assert_backends_agree(&sys, name, 300, false);
        assert_backends_agree(&sys, name, 300, true);
    }
}

#[test]
fn the_scenarios_use_what_they_are_meant_to_test() {
    let sys = compile_text(FUNCTIONS).unwrap().system;
    let mut unary = HashSet::new();
    let mut binary = HashSet::new();
    let mut selects = 0;
    for i in 0..sys.pool.len() {
        match sys.pool.node(ExprId(i as u32)) {
            Node::Unary(f, _) => {
                unary.insert(format!("{f:?}"));
            }
            Node::Binary(f, _, b) => {
                binary.insert(format!("{f:?}"));
                if f == Func2::Pow {
                    binary.insert(match sys.pool.as_const(b) {
                        Some(k) => format!("Pow {k}"),
                        None => "Pow variable".into(),
                    });
                }
            }
            Node::Select(..) => selects += 1,
            _ => {}
        }
    }
    for f in ["Neg", "Abs", "Sqrt", "Exp", "Ln", "Sin", "Cos", "Tan"] {
        assert!(unary.contains(f), "no {f} in {unary:?}");
    }
    for f in ["Add", "Sub", "Mul", "Div", "Min", "Max", "Lt", "Le", "Eq", "Ne"] {
        assert!(binary.contains(f), "no {f} in {binary:?}");
    }
    for f in ["Pow 2", "Pow 3", "Pow -1", "Pow 0.5", "Pow 1.5", "Pow variable"] {
        assert!(binary.contains(f), "no {f} in {binary:?}");
    }
    assert!(selects >= 5, "{selects} selects");
    let laws = compile_text(LAWS_AND_MOUNTS).unwrap().system;
    assert_eq!(laws.inputs.len(), 18);
    assert_eq!(laws.guards.len(), 4);
    let flexible = compile_text(FLEXIBLE).unwrap().system;
    assert_eq!(flexible.guards[0].arms[0].reset.jumps.len(), 2, "a two-body impact resets both velocities");
}

/// A compiled system whose outputs are replaced by `exprs` (built in its pool by `build`),
/// so single nodes of any kind can be tested.
fn system_with_outputs(build: impl FnOnce(&mut System) -> Vec<ExprId>) -> System {
    let mut sys = compile_text(DROP).unwrap().system;
    let exprs = build(&mut sys);
    let template = sys.outputs[0].clone();
    sys.outputs = exprs
        .into_iter()
        .enumerate()
        .map(|(i, expr)| OutputDef { name: format!("o{i}"), expr, ..template.clone() })
        .collect();
    let mut rates = crate::ir::derivative::TimeDerivative::new(&sys.rhs, sys.inputs.len());
    sys.output_rates = sys.outputs.iter().map(|o| rates.of(&mut sys.pool, o.expr)).collect();
    sys
}

#[test]
fn min_and_max_match_their_definition_on_every_pair_of_special_values() {
    let s = Span::default();
    let sys = system_with_outputs(|sys| {
        let pool = &mut sys.pool;
        let x = pool.leaf(Node::State(0), s);
        let y = pool.leaf(Node::State(1), s);
        let zero = pool.constant(0.0, s);
        let quarter = pool.constant(0.25, s);
        let nan = pool.constant(f64::NAN, s);
        let mut out = Vec::new();
        // Operands keep the order they are written in (min and max are not reordered), so
        // constants are tested as first operands (the `max(0, -c v)` of a contact) and second.
        for f in [Func2::Min, Func2::Max] {
            out.extend([x, zero, quarter, nan].into_iter().map(|a| pool.binary(f, a, y, s)));
            out.extend([zero, quarter, nan].into_iter().map(|b| pool.binary(f, x, b, s)));
        }
        out
    });
    let first_operand_is_const = |i: usize| match sys.pool.node(sys.outputs[i].expr) {
        Node::Binary(_, a, _) => sys.pool.as_const(a).is_some(),
        _ => false,
    };
    assert!(
        !first_operand_is_const(0)
            && (1..4).all(first_operand_is_const)
            && !(4..7).any(first_operand_is_const)
    );
    let mut interp = Interpreter::new(&sys);
    let mut jit = Jit::compile(&sys).unwrap();
    let p = sys.default_params();
    let u = [0.0; 9];
    let (mut a, mut b) = (vec![0.0; 14], vec![0.0; 14]);
    for &x in &SPECIAL {
        for &y in &SPECIAL {
            let state = [x, y, 0.0, 0.0];
            interp.outputs(0.0, &state, &u, &p, &Mode::from_bits(0), &mut a);
            jit.outputs(0.0, &state, &u, &p, &Mode::from_bits(0), &mut b);
            if let Some(i) = first_difference(&a, &b) {
                panic!("output {i} of ({x:?}, {y:?}): interpreter {:?}, JIT {:?}", a[i], b[i]);
            }
            // Both are the definition in `expr`, which agrees with Rust's own min and max
            // except for which of two equal zeros is returned.
            assert_eq!(a[0].to_bits(), stow_min(x, y).to_bits(), "min({x:?}, {y:?})");
            assert_eq!(a[7].to_bits(), stow_max(x, y).to_bits(), "max({x:?}, {y:?})");
            if !(x == 0.0 && y == 0.0) {
                assert_eq!(a[0].to_bits(), x.min(y).to_bits(), "min({x:?}, {y:?}) as Rust's");
                assert_eq!(a[7].to_bits(), x.max(y).to_bits(), "max({x:?}, {y:?}) as Rust's");
            }
            assert!(!a[7].is_nan() || (x.is_nan() && y.is_nan()), "max ignores one NaN");
        }
    }
}

#[test]
fn every_node_kind_agrees_on_special_values() {
    let s = Span::default();
    let sys = system_with_outputs(|sys| {
        let pool = &mut sys.pool;
        let x = pool.leaf(Node::State(0), s);
        let y = pool.leaf(Node::State(2), s);
        let q = pool.leaf(Node::Input(4), s);
        let k = pool.leaf(Node::Param(1), s);
        let t = pool.leaf(Node::Time, s);
        let mut out = vec![t, pool.leaf(Node::Signal(0), s)];
        for bit in [0, 1, 5, 31, 32, 63] {
            out.push(pool.leaf(Node::Mode(bit), s));
        }
        for f in [
            Func1::Neg,
            Func1::Abs,
            Func1::Sqrt,
            Func1::Exp,
            Func1::Ln,
            Func1::Sin,
            Func1::Cos,
            Func1::Tan,
            Func1::Not,
        ] {
            out.push(pool.unary(f, x, s));
            out.push(pool.unary(f, k, s));
        }
        for f in [
            Func2::Add,
            Func2::Sub,
            Func2::Mul,
            Func2::Div,
            Func2::Pow,
            Func2::Min,
            Func2::Max,
            Func2::Lt,
            Func2::Le,
            Func2::Eq,
            Func2::Ne,
        ] {
            out.push(pool.binary(f, x, y, s));
            out.push(pool.binary(f, q, x, s));
        }
        for c in [2.0, 3.0, -1.0, 0.5, 0.0, -2.0, 1.5, f64::NAN] {
            let c = pool.constant(c, s);
            out.push(pool.binary(Func2::Pow, x, c, s));
        }
        out.push(pool.select(x, y, q, s));
        let lt = pool.binary(Func2::Lt, x, y, s);
        let sum = pool.add(x, k, s);
        out.push(pool.select(lt, sum, t, s));
        out
    });
    // Every special value in every state, input and parameter slot, with random others.
    let mut interp = Interpreter::new(&sys);
    let mut jit = Jit::compile(&sys).unwrap();
    let n = sys.outputs.len();
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    let mut rng = Rng(17);
    for &v in &SPECIAL {
        for &w in &SPECIAL {
            for _ in 0..4 {
                let Case { t, mut y, mut u, mut p, mode } = random_case(&sys, &mut rng, true);
                y[0] = v;
                y[2] = w;
                u[4] = if rng.unit() < 0.5 { v } else { w };
                p[1] = if rng.unit() < 0.5 { w } else { v };
                interp.outputs(t, &y, &u, &p, &mode, &mut a);
                jit.outputs(t, &y, &u, &p, &mode, &mut b);
                if let Some(i) = first_difference(&a, &b) {
                    panic!(
                        "output {i} ({:?}) at x = {v:?}, y = {w:?}: interpreter {:?}, JIT {:?}",
                        sys.pool.node(sys.outputs[i].expr),
                        a[i],
                        b[i]
                    );
                }
            }
        }
    }
    let mut out = vec![0.0; n];
    jit.outputs(
        0.0,
        &[0.0; 4],
        &[0.0; 9],
        &sys.default_params(),
        &Mode::from_bits(1 << 63 | 1 << 5 | 1),
        &mut out,
    );
    assert_eq!(&out[2..8], &[1.0, 0.0, 1.0, 0.0, 0.0, 1.0], "mode bits 0, 1, 5, 31, 32, 63");
    assert!(out[1].is_nan(), "a signal left behind evaluates to NaN");
}

#[test]
fn a_touchdown_writes_in_order_and_tests_contact_on_the_new_state() {
    let s = Span::default();
    let mut sys = compile_text(DROP).unwrap().system;
    let pool = &mut sys.pool;
    let q = pool.leaf(Node::State(2), s);
    let v = pool.leaf(Node::State(3), s);
    let two = pool.constant(2.0, s);
    let doubled = pool.mul(v, two, s);
    let shifted = pool.add(q, v, s);
    let zero = pool.constant(0.0, s);
    // `v` is assigned twice (the last wins) and `q` from the old `v`; the test reads both.
    let stays = pool.binary(Func2::Lt, q, v, s);
    let stays = pool.select(stays, zero, two, s);
    let template = sys.guards[0].clone();
    let mut guard = template;
    guard.arms[0].reset = Reset { jumps: vec![(3, doubled), (2, shifted), (3, q)], modes: vec![(1, stays)] };
    sys.guards.push(guard);
    let mut interp = Interpreter::new(&sys);
    let mut jit = Jit::compile(&sys).unwrap();
    let p = sys.default_params();
    let u = [0.0; 9];
    for (q0, v0) in [(0.5, 0.25), (0.5, -2.0), (-1.0, 3.0), (0.0, -0.0)] {
        let (mut ya, mut yb) = ([0.0, 0.0, q0, v0], [0.0, 0.0, q0, v0]);
        let stays_a = interp.reset(1, 0, 0.0, &mut ya, &u, &p, &Mode::from_bits(0)).bit(1);
        let stays_b = jit.reset(1, 0, 0.0, &mut yb, &u, &p, &Mode::from_bits(0)).bit(1);
        assert_eq!(ya.map(f64::to_bits), yb.map(f64::to_bits), "q0 = {q0}, v0 = {v0}");
        assert_eq!(stays_a, stays_b);
        // By hand: q := q + v, then v := the old q; stays when 0 is selected, i.e. q < v fails.
        assert_eq!(yb, [0.0, 0.0, q0 + v0, q0]);
        let q_below_v = q0 + v0 < q0;
        assert_eq!(stays_b, !q_below_v);
    }
}

#[test]
fn a_deep_expression_compiles_without_recursion() {
    let s = Span::default();
    let sys = system_with_outputs(|sys| {
        let x = sys.pool.leaf(Node::State(0), s);
        let mut e = x;
        for i in 0..20_000 {
            let c = sys.pool.constant(1.0 + i as f64, s);
            let term = sys.pool.mul(x, c, s);
            e = sys.pool.add(e, term, s);
        }
        vec![e]
    });
    assert_backends_agree(&sys, "deep", 20, true);
}

/// The number of `load` instructions in a function's cranelift text.
fn loads_in(text: &str) -> usize {
    text.lines().filter(|l| l.contains(" = load.f64")).count()
}

#[test]
fn each_leaf_is_loaded_once_per_function() {
    let sys = compile_text(LAWS_AND_MOUNTS).unwrap().system;
    let text = clif_text(&sys).unwrap();
    let functions: Vec<&str> = text.split("\n; ").skip(1).collect();
    let names: Vec<&str> = functions.iter().map(|f| f.lines().next().unwrap_or("")).collect();
    assert_eq!(
        names,
        [
            "rhs",
            "guards",
            "reset_0_0",
            "reset_0_1",
            "reset_1_0",
            "reset_1_1",
            "reset_2_0",
            "reset_2_1",
            "reset_3_0",
            "reset_3_1",
            "outputs",
            "switches",
            "output_rates",
            "guard_rates",
            "switch_rates",
            "jacobian"
        ]
    );
    // The distinct states, inputs and parameters the right-hand side reads.
    let mut leaves = HashSet::new();
    let mut stack = sys.rhs.clone();
    let mut seen = HashSet::new();
    while let Some(e) = stack.pop() {
        if !seen.insert(e) {
            continue;
        }
        match sys.pool.node(e) {
            n @ (Node::State(_) | Node::Input(_) | Node::Param(_)) => {
                leaves.insert(format!("{n:?}"));
            }
            Node::Unary(_, a) => stack.push(a),
            Node::Binary(_, a, b) => stack.extend([a, b]),
            Node::Select(c, a, b) => stack.extend([c, a, b]),
            _ => {}
        }
    }
    assert_eq!(loads_in(functions[0]), leaves.len(), "{}", functions[0]);
    // A function of arithmetic only calls nothing; `min`/`max` are not cranelift's NaN-
    // propagating `fmin`/`fmax`.
    assert!(!text.contains(" = call ") && !text.contains("fmax") && !text.contains("fmin"), "{text}");
}

#[test]
fn transcendental_functions_are_calls_of_the_interpreters_functions() {
    let sys = compile_text(FUNCTIONS).unwrap().system;
    let text = clif_text(&sys).unwrap();
    let outputs = text.split("\n; outputs").nth(1).unwrap_or_default();
    let outputs = outputs.split("\n; switches").next().unwrap_or_default();
    // exp, ln, sin, cos, tan and one general power: six functions, each called once (`ln` of
    // an absolute value and `abs(a) ^ b` included), declared once.
    assert_eq!(outputs.lines().filter(|l| l.contains(" = call fn")).count(), 7, "{outputs}");
    assert_eq!(outputs.lines().filter(|l| l.trim_start().starts_with("fn")).count(), 6, "{outputs}");
}

/// Set in the child process that measures memory alone (see below).
const MEMORY_CHILD: &str = "STOW_JIT_MEMORY_CHILD";

#[test]
fn the_code_is_freed_with_the_last_clone() {
    // Other tests allocate beside this one in the same process, so the measurement runs in a
    // child process of this test binary that runs this test alone.
    if std::env::var_os(MEMORY_CHILD).is_none() {
        let name = "codegen::tests::the_code_is_freed_with_the_last_clone";
        let spawned = std::env::current_exe().and_then(|exe| {
            std::process::Command::new(exe)
                .args([name, "--exact", "--test-threads=1", "--nocapture"])
                .env(MEMORY_CHILD, "1")
                .output()
        });
        match spawned {
            Ok(out) => {
                let report =
                    String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
                assert!(out.status.success(), "the measuring process failed:\n{report}");
                assert!(report.contains("1 passed"), "the measuring process ran no test:\n{report}");
                return;
            }
            // Where a test cannot start a process, measure here (with the noise of others).
            Err(e) => eprintln!("cannot start a process to measure memory alone ({e}): measuring here"),
        }
    }
    let sys = compile_text(DROP).unwrap().system;
    let mut before = None;
    for i in 0..1000 {
        let mut jit = Jit::compile(&sys).unwrap();
        let clone = jit.clone();
        let mut dy = [0.0; 4];
        jit.rhs(0.0, &[0.01; 4], &[0.0; 9], &sys.default_params(), &Mode::from_bits(1), &mut dy);
        drop(clone);
        drop(jit);
        if i == 20 {
            before = memory_in_use();
        }
    }
    let (Some(before), Some(after)) = (before, memory_in_use()) else {
        eprintln!("no /proc/self/statm and /proc/self/maps here: the memory check is skipped");
        return;
    };
    // Leaking the code keeps a page per compilation here (its four functions share one):
    // about 4 MiB over the 980 measured, in resident memory and in executable mappings.
    let resident_growth = after.resident.saturating_sub(before.resident);
    assert!(resident_growth < 1 << 20, "resident memory grew by {resident_growth} bytes");
    let code_growth = after.executable.saturating_sub(before.executable);
    assert!(code_growth < 64 << 10, "executable memory grew by {code_growth} bytes");
}

/// The process's resident memory and the size of its anonymous executable mappings (only
/// JIT code makes those), in bytes.
struct MemoryInUse {
    resident: u64,
    executable: u64,
}

fn memory_in_use() -> Option<MemoryInUse> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let resident_pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    let maps = std::fs::read_to_string("/proc/self/maps").ok()?;
    let mut executable = 0;
    for line in maps.lines() {
        // `start-end perms offset dev inode [path]`: anonymous when there is no path.
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.len() == 5 && fields[1].contains('x') {
            let (start, end) = fields[0].split_once('-')?;
            executable += u64::from_str_radix(end, 16).ok()? - u64::from_str_radix(start, 16).ok()?;
        }
    }
    Some(MemoryInUse { resident: resident_pages * 4096, executable })
}

#[test]
fn clones_run_on_other_threads() {
    fn assert_clone_send<T: Clone + Send + 'static>() {}
    assert_clone_send::<Jit>();
    let sys = compile_text(LAWS_AND_MOUNTS).unwrap().system;
    let jit = Jit::compile(&sys).unwrap();
    let p = sys.default_params();
    let n = sys.n_states();
    let results: Vec<Vec<f64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..3)
            .map(|k| {
                let mut jit = jit.clone();
                let p = &p;
                scope.spawn(move || {
                    let y: Vec<f64> = (0..n).map(|i| 0.001 * (i + k) as f64).collect();
                    let mut dy = vec![0.0; n];
                    jit.rhs(0.0, &y, &[1.0; 18], p, &Mode::from_bits(0b1011), &mut dy);
                    dy
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap_or_default()).collect()
    });
    let mut interp = Interpreter::new(&sys);
    for (k, got) in results.iter().enumerate() {
        let y: Vec<f64> = (0..n).map(|i| 0.001 * (i + k) as f64).collect();
        let mut want = vec![0.0; n];
        interp.rhs(0.0, &y, &[1.0; 18], &p, &Mode::from_bits(0b1011), &mut want);
        assert_eq!(first_difference(got, &want), None, "thread {k}");
        assert_eq!(got.len(), n);
    }
}

#[test]
#[should_panic(expected = "the JIT needs 9 inputs, got 8")]
fn a_short_input_slice_panics_instead_of_reading_past_it() {
    let sys = compile_text(DROP).unwrap().system;
    let mut jit = Jit::compile(&sys).unwrap();
    let mut dy = [0.0; 4];
    jit.rhs(0.0, &[0.0; 4], &[0.0; 8], &sys.default_params(), &Mode::from_bits(0), &mut dy);
}

#[test]
fn the_clif_text_names_every_function_and_its_signature() {
    let sys = compile_text(FLEXIBLE).unwrap().system;
    let text = clif_text(&sys).unwrap();
    let headers: Vec<&str> = text.lines().filter(|l| l.starts_with("; ")).collect();
    assert_eq!(
        headers,
        [
            "; runtime functions the code may call: u0:0 = stow_exp u0:1 = stow_ln u0:2 = stow_sin \
             u0:3 = stow_cos u0:4 = stow_tan u0:5 = stow_pow",
            "; rhs",
            "; guards",
            "; reset_0_0",
            "; reset_0_1",
            "; reset_1_0",
            "; reset_1_1",
            "; outputs",
            "; switches",
            "; output_rates",
            "; guard_rates",
            "; switch_rates",
            "; jacobian"
        ]
    );
    let signatures: Vec<&str> = text.lines().filter(|l| l.starts_with("function ")).collect();
    assert_eq!(signatures.len(), 12);
    // One signature for all: `(t, y, u, p, mode, mode words, out)`.
    for signature in &signatures {
        assert!(signature.ends_with("(f64, i64, i64, i64, i64, i64, i64) system_v {"), "{signature}");
    }
    assert!(signatures[2].starts_with("function %reset_0_0("), "{}", signatures[2]);
}
