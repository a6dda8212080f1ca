//! Benchmarks of the fatigue module: rainflow counting of Gaussian noise (1 M and 10 M
//! samples) and strain–life SWT damage of a million cycles.
//!
//! Signals come from a fixed-seed splitmix64 generator with Box–Muller, so every run
//! times the same data. Run with `cargo bench --bench fatigue`.

use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use stow::fatigue::{
    CountingMethod, Cycle, DamageModel, LocalStrainMethod, Material, MeanStressCorrection, Method, Miner,
    NotchRule, RainflowCounter, RainflowOptions, Residue, damage, rainflow, rainflow_into,
};

/// splitmix64: a tiny, fixed, well-mixed generator.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1].
    fn next_unit(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }
}

/// `n` samples of standard Gaussian noise (Box–Muller), seed `seed`.
fn gaussian_noise(n: usize, seed: u64) -> Vec<f64> {
    let mut generator = SplitMix64(seed);
    let mut out = Vec::with_capacity(n + 1);
    while out.len() < n {
        let radius = (-2.0 * generator.next_unit().ln()).sqrt();
        let angle = 2.0 * std::f64::consts::PI * generator.next_unit();
        out.push(radius * angle.cos());
        out.push(radius * angle.sin());
    }
    out.truncate(n);
    out
}

/// A stress history of `2 n + 1` samples in which every sample is a reversal (peaks
/// above zero, valleys below), so it has exactly `n` cycles: amplitudes |g|·scale.
fn alternating_stress(n_cycles: usize, scale: f64, seed: u64) -> Vec<f64> {
    gaussian_noise(2 * n_cycles + 1, seed)
        .into_iter()
        .enumerate()
        .map(|(i, g)| {
            let magnitude = scale * (g.abs() + 0.05);
            if i % 2 == 0 { magnitude } else { -magnitude }
        })
        .collect()
}

fn bench_rainflow(c: &mut Criterion) {
    let one_million = gaussian_noise(1_000_000, 42);
    let ten_million = gaussian_noise(10_000_000, 43);
    let three_point = RainflowOptions::default();
    let four_point = RainflowOptions { method: CountingMethod::FourPoint, ..RainflowOptions::default() };

    let mut group = c.benchmark_group("rainflow");
    group.sample_size(30);
    group.bench_function("three-point 1M into Vec", |b| {
        b.iter(|| rainflow(black_box(&one_million), &three_point).unwrap())
    });
    group.bench_function("three-point 1M into reused Vec", |b| {
        let mut cycles = Vec::new();
        b.iter(|| {
            rainflow_into(black_box(&one_million), &three_point, &mut cycles).unwrap();
            cycles.len()
        })
    });
    group.bench_function("four-point 1M into Vec", |b| {
        b.iter(|| rainflow(black_box(&one_million), &four_point).unwrap())
    });
    group.bench_function("three-point 1M streaming sum", |b| {
        b.iter(|| {
            let mut counter = RainflowCounter::new(&three_point).unwrap();
            let mut total = 0.0;
            let mut sink = |cycle: Cycle| total += cycle.count * cycle.range;
            counter.push_slice(black_box(&one_million), &mut sink).unwrap();
            counter.finish(&mut sink);
            total
        })
    });
    group.bench_function("three-point 1M repeat residue", |b| {
        let repeat = RainflowOptions { residue: Residue::Repeat, ..RainflowOptions::default() };
        b.iter(|| rainflow(black_box(&one_million), &repeat).unwrap())
    });
    group.sample_size(10);
    group.bench_function("three-point 10M into Vec", |b| {
        b.iter(|| rainflow(black_box(&ten_million), &three_point).unwrap())
    });
    group.bench_function("three-point 10M into reused Vec", |b| {
        let mut cycles = Vec::new();
        b.iter(|| {
            rainflow_into(black_box(&ten_million), &three_point, &mut cycles).unwrap();
            cycles.len()
        })
    });
    group.finish();
}

fn bench_damage(c: &mut Criterion) {
    let material = Material::steel_uml(300e6, 210e9).unwrap();
    // Elastic amplitudes |g|·250 MPa: most cycles elastic, the larger ones (above about
    // 250 MPa) plastic.
    let history = alternating_stress(1_000_000, 250e6, 7);
    let options = RainflowOptions::default();

    let mut group = c.benchmark_group("damage");
    group.sample_size(10);
    for (name, local) in [
        ("swt hcm 1M cycles", LocalStrainMethod::Hcm),
        ("swt per-cycle 1M cycles", LocalStrainMethod::PerCycleNeuber),
    ] {
        let method =
            Method::StrainLife { correction: MeanStressCorrection::Swt, local, notch: NotchRule::Neuber };
        let model = DamageModel::new(&method, &material, Miner::Elementary).unwrap();
        let report = model.evaluate(&history, &options).unwrap();
        assert!(report.cycle_count >= 999_999.0 && report.damage > 0.0);
        group.bench_function(name, |b| b.iter(|| model.evaluate(black_box(&history), &options).unwrap()));
    }
    let method = Method::StrainLife {
        correction: MeanStressCorrection::Swt,
        local: LocalStrainMethod::Hcm,
        notch: NotchRule::Neuber,
    };
    group.bench_function("swt hcm 1M cycles incl. model build", |b| {
        b.iter(|| damage(black_box(&history), &method, &material, Miner::Elementary, &options).unwrap())
    });
    group.bench_function("model build only", |b| {
        b.iter_batched(
            || (),
            |_| DamageModel::new(&method, &material, Miner::Elementary).unwrap(),
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

criterion_group!(benches, bench_rainflow, bench_damage);
criterion_main!(benches);
