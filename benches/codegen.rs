//! Benchmarks of the JIT backend (`cargo bench --bench codegen`; medians in
//! `docs/performance.md`):
//!
//! - `rhs/*`: one right-hand-side evaluation of the stowage box (`models/stowage_box.stow`,
//!   in contact, on a moving hull) by the JIT, by the interpreter, and by a Rust function of
//!   the same equations written by hand for this benchmark only;
//! - `compile/*`: text to callable native code (check, lower, JIT) of the stowage box, the
//!   50-particle column (`models/sand_column.stow`) and a 1,000-particle column;
//! - `compile_phases/*`: where the 1,000-particle column's compile time goes.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use stow::codegen::Jit;
use stow::diag::SourceMap;
use stow::ir::system::System;
use stow::ir::{Backend, Interpreter, Lowered};
use stow::sema::{self, MemoryLoader, Purpose};
use stow::solve::Mode;

const STOWAGE_BOX: &str = include_str!("../models/stowage_box.stow");
const SAND_COLUMN: &str = include_str!("../models/sand_column.stow");

/// The 50-particle column model with `n` particles.
fn particle_column(n: usize) -> String {
    SAND_COLUMN
        .replace("particle_column(n = 50)", &format!("particle_column(n = {n})"))
        .replace("column.p[49].q", &format!("column.p[{}].q", n - 1))
}

/// Checks and lowers a model text as `stow check` does: the stowage box's course table does
/// not exist in memory, which `Purpose::Check` reports as a warning (checking a table is only
/// whether its file exists, so the work is the same as a run's).
fn lower(text: &str) -> Lowered {
    let path = Path::new("models/bench.stow");
    let mut loader = MemoryLoader::new().with(path, text);
    let mut sources = SourceMap::new();
    let (lowered, diags) = stow::pipeline::compile(path, &mut loader, &mut sources, Purpose::Check, &[]);
    match lowered {
        Some(l) if !diags.has_errors() => l,
        _ => panic!("{}", stow::diag::render(&sources, diags.as_slice(), stow::diag::Style::Plain)),
    }
}

/// The stowage box's equations, written out by hand (docs/physics.md §1–3): the mount transform
/// from the nine channels, two particles on a spring and damper, the compression-only
/// contact of the lower one with the shelf mass lumped in contact. Parameters in the
/// system's order: total, ratio, k, c, k_contact, c_contact, shelf_mass.
#[inline(never)]
fn hand_written_rhs(y: &[f64; 4], u: &[f64; 9], p: &[f64; 8], mode: u64, dydt: &mut [f64; 4]) {
    const R: [f64; 3] = [-2.0, -1.25, 1.25];
    const C3: [f64; 3] = [0.0, 0.0, 1.0];
    let f = [u[0], u[1], u[2]];
    let w = [u[3], u[4], u[5]];
    let alpha = [u[6], u[7], u[8]];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let alpha_r = cross(alpha, R);
    let w_w_r = cross(w, cross(w, R));
    let f_p = [f[0] + alpha_r[0] + w_w_r[0], f[1] + alpha_r[1] + w_w_r[1], f[2] + alpha_r[2] + w_w_r[2]];
    let s = dot(C3, f_p);
    let w_c3 = dot(w, C3);
    let w2 = dot(w, w) - w_c3 * w_c3;
    let [total, ratio, k, c, k_contact, c_contact, shelf_mass, _] = *p;
    let in_contact = (mode & 1) as f64;
    let spring = k * (y[2] - y[0]) + c * (y[3] - y[1]);
    let contact = in_contact * (-k_contact * y[2] + f64::max(0.0, -c_contact * y[3]));
    dydt[0] = y[1];
    dydt[1] = -s + w2 * y[0] + spring / (total * (1.0 - ratio));
    dydt[2] = y[3];
    dydt[3] = -s + w2 * y[2] + (contact - spring) / (total * ratio + shelf_mass * in_contact);
}

fn rhs(c: &mut Criterion) {
    let lowered = lower(STOWAGE_BOX);
    let sys: &System = &lowered.system;
    let mut jit = Jit::compile(sys).expect("the stowage box compiles");
    let mut interp = Interpreter::new(sys);
    // The settled bag, slightly disturbed, on a pitching and rolling hull, in contact.
    let y = [-0.0135, 0.02, -0.0017, -0.05];
    let u = [0.8, -0.3, 9.6, 0.05, 0.12, -0.02, 0.6, -0.4, 0.1];
    let p: [f64; 8] = sys.default_params().try_into().expect("the stowage box has eight parameters");
    let bits = 1;
    let mode = Mode::from_bits(bits);

    // The three compute the same equations (to rounding: the hand-written one is free to
    // order its operations as it reads best).
    let (mut a, mut b, mut h) = ([0.0; 4], [0.0; 4], [0.0; 4]);
    jit.rhs(0.0, &y, &u, &p, &mode, &mut a);
    interp.rhs(0.0, &y, &u, &p, &mode, &mut b);
    hand_written_rhs(&y, &u, &p, bits, &mut h);
    assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "JIT and interpreter");
    for (x, want) in a.iter().zip(h) {
        assert!((x - want).abs() <= 1e-12 * want.abs().max(1.0), "JIT {a:?}, by hand {h:?}");
    }

    let mut group = c.benchmark_group("rhs");
    let mut dydt = [0.0; 4];
    group.bench_function("jit", |bench| {
        bench.iter(|| {
            jit.rhs(black_box(0.0), black_box(&y), black_box(&u), black_box(&p), black_box(&mode), &mut dydt);
            black_box(&dydt);
        })
    });
    group.bench_function("interpreter", |bench| {
        bench.iter(|| {
            interp.rhs(
                black_box(0.0),
                black_box(&y),
                black_box(&u),
                black_box(&p),
                black_box(&mode),
                &mut dydt,
            );
            black_box(&dydt);
        })
    });
    let mut dydt4 = [0.0; 4];
    group.bench_function("hand_written", |bench| {
        bench.iter(|| {
            hand_written_rhs(black_box(&y), black_box(&u), black_box(&p), black_box(bits), &mut dydt4);
            black_box(&dydt4);
        })
    });
    group.finish();

    // A large system: the 1,000-particle column's 2,000 derivatives.
    let column = lower(&particle_column(1000));
    let sys = &column.system;
    let mut jit = Jit::compile(sys).expect("the column compiles");
    let mut interp = Interpreter::new(sys);
    let n = sys.n_states();
    let y: Vec<f64> = (0..n).map(|i| if i % 2 == 0 { -1e-3 + 1e-6 * i as f64 } else { 0.01 }).collect();
    let u = [0.0, 0.0, 9.80665, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let p = sys.default_params();
    let mut dydt = vec![0.0; n];
    let mut group = c.benchmark_group("rhs_column_1000");
    group.bench_function("jit", |bench| {
        bench.iter(|| {
            jit.rhs(
                0.0,
                black_box(&y),
                black_box(&u),
                black_box(&p),
                &Mode::from_bits(black_box(1)),
                &mut dydt,
            );
            black_box(&dydt);
        })
    });
    group.bench_function("interpreter", |bench| {
        bench.iter(|| {
            interp.rhs(
                0.0,
                black_box(&y),
                black_box(&u),
                black_box(&p),
                &Mode::from_bits(black_box(1)),
                &mut dydt,
            );
            black_box(&dydt);
        })
    });
    group.finish();
}

fn compile(c: &mut Criterion) {
    let column_1000 = particle_column(1000);
    let mut group = c.benchmark_group("compile");
    group.sample_size(20);
    for (name, text) in
        [("stowage_box", STOWAGE_BOX), ("sand_column_50", SAND_COLUMN), ("column_1000", &column_1000)]
    {
        group.bench_function(name, |bench| {
            bench.iter(|| {
                let lowered = lower(black_box(text));
                Jit::compile(&lowered.system).expect("compiles")
            })
        });
    }
    group.finish();

    // The 1,000-particle column phase by phase.
    let mut group = c.benchmark_group("compile_phases_column_1000");
    group.sample_size(20);
    let path = Path::new("models/bench.stow");
    group.bench_function("check", |bench| {
        bench.iter(|| {
            let mut loader = MemoryLoader::new().with(path, column_1000.as_str());
            let mut sources = SourceMap::new();
            sema::check(path, &mut loader, &mut sources, Purpose::Check, &[])
        })
    });
    group.bench_function("check_and_lower", |bench| bench.iter(|| lower(black_box(&column_1000))));
    let lowered = lower(&column_1000);
    group.bench_function("jit", |bench| bench.iter(|| Jit::compile(&lowered.system).expect("compiles")));
    group.bench_function("interpreter_tapes", |bench| bench.iter(|| Interpreter::new(&lowered.system)));
    group.finish();
}

criterion_group!(benches, rhs, compile);
criterion_main!(benches);
