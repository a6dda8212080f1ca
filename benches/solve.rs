//! Benchmarks of the hybrid integrator on the hand-written sand bag (docs/physics.md §6):
//! the 50 mm drop over 1.5 s at rtol 1e-8, and the bag driven by a rough 1 kHz
//! specific-force input over 32 s (32,000 breakpoints) at rtol 1e-6 with output
//! sampled at 1 kHz. Run with `cargo bench --bench solve`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use stow::solve::{Grid, Mode, Options, Problem, Workspace, integrate};

#[path = "../tests/solve/systems.rs"]
mod systems;

use systems::{SandBag, rough_specific_force};

/// Keeps the contact force of every sample, as a caller would.
struct ForceRecorder<'a> {
    bag: &'a SandBag,
    forces: Vec<f64>,
}

impl stow::solve::Observer for ForceRecorder<'_> {
    #[inline]
    fn sample(&mut self, _t: f64, y: &[f64], mode: &Mode) {
        self.forces.push(self.bag.contact_force(y, mode));
    }
}

fn drop_test(c: &mut Criterion) {
    let bag = SandBag::paper();
    let y_start = SandBag::drop_state(0.05);
    let problem = Problem {
        t_start: 0.0,
        t_end: 1.5,
        y_start: &y_start,
        mode_start: Mode::from_bits(0),
        breakpoints: &[],
        grid: Grid::Uniform { start: 0.0, step: 1e-3, count: 1501 },
    };
    let options = Options::with_tolerances(1e-8, 1e-10);
    let mut workspace = Workspace::new();
    let mut system = bag.clone();
    let mut recorder = ForceRecorder { bag: &bag, forces: Vec::with_capacity(1501) };
    let stats = integrate(&mut system, &problem, &options, &mut workspace, &mut recorder).unwrap();
    println!("drop 1.5 s, rtol 1e-8: {stats:?}");
    c.bench_function("sand bag drop 1.5 s rtol 1e-8", |b| {
        b.iter(|| {
            recorder.forces.clear();
            let stats = integrate(&mut system, black_box(&problem), &options, &mut workspace, &mut recorder);
            black_box(stats.unwrap())
        })
    });
}

fn driven_bag(c: &mut Criterion) {
    let mut bag = SandBag::paper();
    bag.input = rough_specific_force(32.0, 1e-3);
    let breakpoints = bag.input.sample_times();
    let (y_start, mode_start) = bag.settled_state();
    let problem = Problem {
        t_start: 0.0,
        t_end: 32.0,
        y_start: &y_start,
        mode_start,
        breakpoints: &breakpoints,
        grid: Grid::Uniform { start: 0.0, step: 1e-3, count: breakpoints.len() },
    };
    let mut workspace = Workspace::new();
    // Defaults first, then the two settings that trade safety margin for speed: no
    // derivative re-evaluation at breakpoints (identical results for this input), and
    // one interior event check per step instead of three.
    let variants = [
        ("defaults", Options::with_tolerances(1e-6, 1e-9)),
        (
            "no breakpoint re-evaluation",
            Options { reevaluate_at_breakpoints: false, ..Options::with_tolerances(1e-6, 1e-9) },
        ),
        (
            "no re-evaluation, 1 interior point",
            Options {
                reevaluate_at_breakpoints: false,
                event_interior_points: 1,
                ..Options::with_tolerances(1e-6, 1e-9)
            },
        ),
    ];
    for (label, options) in variants {
        let mut system = bag.clone();
        let mut recorder = ForceRecorder { bag: &bag, forces: Vec::with_capacity(breakpoints.len()) };
        let stats = integrate(&mut system, &problem, &options, &mut workspace, &mut recorder).unwrap();
        println!("driven 32 s, rtol 1e-6, {label}: {stats:?}");
        let name = format!("sand bag driven 32 s 1 kHz rtol 1e-6, {label}");
        c.bench_function(&name, |b| {
            b.iter(|| {
                recorder.forces.clear();
                let stats =
                    integrate(&mut system, black_box(&problem), &options, &mut workspace, &mut recorder);
                black_box(stats.unwrap())
            })
        });
    }
}

criterion_group!(benches, drop_test, driven_bag);
criterion_main!(benches);
