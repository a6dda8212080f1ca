//! The synthetic course of the seed paper: cargo leaves the floor at the paper's mount,
//! the course is deterministic in its seed, and it repeats seamlessly.

use stow::motion::{CHANNEL_COUNT, Channels, CourseSpec, MotionTable, Mount, RoadClass, STANDARD_GRAVITY};

fn paper_course(seed: u64) -> CourseSpec {
    // Class E, 21 mph = 9.387 m/s, 300 m.
    CourseSpec::new(RoadClass::E, 9.387, 300.0, seed)
}

#[test]
fn class_e_course_throws_cargo_off_the_paper_mount_but_stays_plausible() {
    let table = paper_course(1).generate().expect("valid course");
    let mount = Mount::new([-2.0, -1.25, 1.25], [0.0, 0.0, 1.0]).expect("unit normal");
    let g_loads: Vec<f64> =
        table.rows().iter().map(|row| mount.normal_specific_force(row) / STANDARD_GRAVITY).collect();
    let min = g_loads.iter().copied().fold(f64::INFINITY, f64::min);
    let max = g_loads.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let count = g_loads.len() as f64;
    let rms = (g_loads.iter().map(|g| g * g).sum::<f64>() / count).sqrt();
    let mean = g_loads.iter().sum::<f64>() / count;
    let dynamic_rms = (g_loads.iter().map(|g| (g - mean) * (g - mean)).sum::<f64>() / count).sqrt();
    let below_zero = g_loads.iter().filter(|g| **g < 0.0).count();
    let cg_vertical: Vec<f64> = table.rows().iter().map(|row| row[2] / STANDARD_GRAVITY).collect();
    let cg_min = cg_vertical.iter().copied().fold(f64::INFINITY, f64::min);
    let cg_max = cg_vertical.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    println!(
        "class E, 9.387 m/s, 300 m, seed 1, mount (-2, -1.25, 1.25): s/g_n min {min:.4}, \
         max {max:.4}, rms {rms:.4}, mean {mean:.4}, rms about the mean {dynamic_rms:.4}, \
         {below_zero} of {} samples below 0 g; centre of mass fz/g_n {cg_min:.4} to {cg_max:.4}",
        g_loads.len()
    );
    assert!(min < 0.0, "cargo must leave the floor: min {min}");
    assert!(below_zero > 0);
    assert!(min > -4.0 && max < 4.0, "peaks within ±4 g: {min} to {max}");
}

#[test]
fn the_course_is_deterministic_in_its_seed() {
    let first = paper_course(1).generate().expect("valid");
    let again = paper_course(1).generate().expect("valid");
    let other = paper_course(2).generate().expect("valid");
    assert_eq!(first.times().len(), again.times().len());
    let bits = |table: &MotionTable| -> Vec<u64> {
        table.rows().iter().flat_map(|row| row.map(f64::to_bits)).collect()
    };
    assert_eq!(bits(&first), bits(&again));
    assert_ne!(bits(&first), bits(&other));
}

#[test]
fn the_course_repeats_seamlessly() {
    let table = CourseSpec::new(RoadClass::E, 9.387, 100.0, 3).generate().expect("valid");
    let repeated = table.repeat(2).expect("small");
    // Across the join the step between consecutive samples is no larger than the largest
    // step inside the lap (the lap is the periodic steady state).
    let largest_step = |rows: &[Channels], channel: usize| {
        rows.windows(2).map(|pair| (pair[1][channel] - pair[0][channel]).abs()).fold(0.0, f64::max)
    };
    let join = table.len() - 1;
    for channel in 0..CHANNEL_COUNT {
        let across = (repeated.rows()[join + 1][channel] - repeated.rows()[join][channel]).abs();
        assert!(across <= largest_step(table.rows(), channel) + 1e-12, "channel {channel}");
    }
    assert!((repeated.times()[join + 1] - repeated.times()[join] - 0.001).abs() < 1e-12);
}
