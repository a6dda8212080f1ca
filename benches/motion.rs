//! Criterion benchmarks of the motion module: reading a one-million-row CSV, generating the
//! seed paper's course, writing it, and interpolating it with a cursor.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use stow::motion::{CourseSpec, ImuLayout, Layout, ReadOptions, RoadClass, read_motion, write_canonical};

/// A canonical CSV of `rows` rows without alpha columns (so α is derived), values with
/// the full digits a writer would produce.
fn canonical_csv(rows: usize) -> Vec<u8> {
    let mut text = String::from("t,fx,fy,fz,wx,wy,wz\n");
    for k in 0..rows {
        let t = k as f64 * 0.001;
        text.push_str(&format!(
            "{t},{},{},{},{},{},{}\n",
            (t * 3.1).sin(),
            (t * 2.3).cos() * 0.7,
            9.80665 + (t * 11.0).sin(),
            (t * 1.7).sin() * 0.1,
            (t * 0.9).cos() * 0.05,
            (t * 0.3).sin() * 0.01
        ));
    }
    text.into_bytes()
}

/// An IMU log in the BorealTC layout with `rows` rows.
fn imu_csv(rows: usize) -> Vec<u8> {
    let mut text = String::from("time,wx,wy,wz,ax,ay,az\n");
    for k in 0..rows {
        let t = k as f64 * 0.01;
        text.push_str(&format!(
            "{t},{},{},{},{},{},{}\n",
            (t * 1.7).sin() * 0.1,
            (t * 0.9).cos() * 0.05,
            (t * 0.3).sin() * 0.01,
            (t * 3.1).sin(),
            (t * 2.3).cos() * 0.7,
            9.80665 + (t * 11.0).sin()
        ));
    }
    text.into_bytes()
}

fn reading(criterion: &mut Criterion) {
    let mut group = criterion.benchmark_group("read");
    group.sample_size(10);
    let canonical = canonical_csv(1_000_000);
    group.bench_function("canonical_1M_rows", |bencher| {
        bencher.iter(|| {
            read_motion(black_box(&canonical[..]), "bench.csv", &Layout::default(), &ReadOptions::default())
                .expect("valid")
        })
    });
    let imu = imu_csv(1_000_000);
    let layout = Layout::Imu(ImuLayout { imu_position: [1.0, -0.5, 0.8], ..ImuLayout::default() });
    group.bench_function("imu_1M_rows_with_offset", |bencher| {
        bencher.iter(|| {
            read_motion(black_box(&imu[..]), "bench.csv", &layout, &ReadOptions::default()).expect("valid")
        })
    });
    group.finish();
}

fn course(criterion: &mut Criterion) {
    let mut group = criterion.benchmark_group("course");
    group.sample_size(10);
    let spec = CourseSpec::new(RoadClass::E, 9.387, 300.0, 1);
    group.bench_function("generate_class_e_300m_1kHz", |bencher| {
        bencher.iter(|| black_box(&spec).generate().expect("valid"))
    });
    let table = spec.generate().expect("valid");
    group.bench_function("write_canonical_31959_rows", |bencher| {
        bencher.iter(|| {
            let mut out = Vec::with_capacity(8 << 20);
            write_canonical(black_box(&table), &mut out).expect("memory");
            out
        })
    });
    group.finish();
    criterion.bench_function("table_at_monotone_1M_lookups", |bencher| {
        let end = table.end_time();
        bencher.iter(|| {
            let mut cursor = 0;
            let mut sum = 0.0;
            for k in 0..1_000_000 {
                let t = k as f64 * (end / 1_000_000.0);
                sum += table.at(black_box(t), &mut cursor)[2];
            }
            sum
        })
    });
}

criterion_group!(benches, reading, course);
criterion_main!(benches);
