//! Text tolerance, the three layouts and their transforms, the read options, and the
//! writer's bit-identical round trip.

use stow::motion::{
    CHANNEL_COUNT, Channels, ColumnSpec, CourseSpec, DataError, ImuLayout, KinematicsLayout, Layout,
    MotionTable, ReadOptions, RoadClass, STANDARD_GRAVITY, read_motion, specific_force_at_point,
    write_canonical,
};

use super::{GOOD, NAME, read, read_canonical};

#[test]
fn whitespace_bom_crlf_blank_lines_and_extra_columns_are_accepted() {
    let text =
        "\u{feff} t , fx,fy,fz,wx,wy,wz,comment\r\n0, 0,0,9.81,0,0,0,start\r\n\r\n0.5,0,0,9.81 ,0,0,0,x\r\n";
    let table = read_canonical(text).expect("tolerated");
    assert_eq!(table.times(), &[0.0, 0.5]);
    let lines_are_editor_lines = read_canonical("t,fx,fy,fz,wx,wy,wz\n0,0,0,9.81,0,0,0\n\n\n1,0,0,x,0,0,0\n");
    assert!(matches!(lines_are_editor_lines, Err(DataError::NonNumericCell { line: 5, .. })));
}

#[test]
fn canonical_without_alpha_differentiates_omega() {
    // ω_x = t² sampled at 0, 0.1, …, 1: central differences give 2t inside.
    let mut text = String::from("t,fx,fy,fz,wx,wy,wz\n");
    for k in 0..=10 {
        let t = k as f64 * 0.1;
        text.push_str(&format!("{t},0,0,9.81,{},0,0\n", t * t));
    }
    let table = read_canonical(&text).expect("valid");
    for (time, row) in table.times().iter().zip(table.rows()).skip(1).take(9) {
        assert!((row[6] - 2.0 * time).abs() < 1e-12);
    }
    // The ends take the one-sided slope.
    assert!((table.rows()[0][6] - 0.1).abs() < 1e-12);
}

#[test]
fn writer_round_trips_bit_identically() {
    let table = CourseSpec::new(RoadClass::D, 12.0, 60.0, 7).generate().expect("valid course");
    let mut text = Vec::new();
    write_canonical(&table, &mut text).expect("writing to memory");
    assert!(text.starts_with(b"t,fx,fy,fz,wx,wy,wz,alpha_x,alpha_y,alpha_z\n"));
    let back = read_motion(&text[..], "course.csv", &Layout::default(), &ReadOptions::default())
        .expect("own output");
    assert_eq!(back.table.times().len(), table.times().len());
    for (a, b) in back.table.times().iter().zip(table.times()) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
    for (a, b) in back.table.rows().iter().zip(table.rows()) {
        for channel in 0..CHANNEL_COUNT {
            assert_eq!(a[channel].to_bits(), b[channel].to_bits());
        }
    }
    // Extreme magnitudes and negative zero survive too.
    let rows: Vec<Channels> =
        vec![[-0.0, 1e-300, -2.5e300, 5e-324, 1.0 / 3.0, 0.1, 1e16, 123456.789, -1e-5], [0.0; CHANNEL_COUNT]];
    let table = MotionTable::new(vec![-1e-9, 1e9], rows).expect("finite");
    let mut text = Vec::new();
    write_canonical(&table, &mut text).expect("writing to memory");
    let back = read_canonical(std::str::from_utf8(&text).expect("ascii")).expect("own output");
    for (a, b) in back.rows()[0].iter().zip(&table.rows()[0]) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
}

#[test]
fn writer_reports_io_errors() {
    struct Full;
    impl std::io::Write for Full {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::other("disk full"))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    let table = read_canonical(GOOD).expect("valid");
    assert_eq!(write_canonical(&table, Full), Err(DataError::Unwritable { reason: "disk full".into() }));
}

#[test]
fn read_options_window_scale_and_repeat_compose() {
    let options =
        ReadOptions { from: Some(0.005), to: Some(0.02), repeat: 3, scale: 2.0, spike_threshold: None };
    let read = read_motion(GOOD.as_bytes(), NAME, &Layout::default(), &options).expect("valid");
    let table = read.table;
    // Window [0.005, 0.02] has 3 rows (one interpolated); three copies of it.
    assert_eq!(table.len(), 9);
    assert_eq!(&table.times()[..3], &[0.005, 0.01, 0.02]);
    // Period = 0.015 + 0.01.
    assert!((table.times()[3] - 0.03).abs() < 1e-15);
    // ω doubled.
    assert!((table.rows()[1][3] - 0.02).abs() < 1e-15);
}

#[test]
fn imu_offset_removes_the_centripetal_term_of_a_spinning_hull() {
    // The hull spins at a constant yaw rate ω about its centre of mass; an IMU 1 m forward
    // circles the centre and reads the centripetal specific force −ω² along x.
    let rate: f64 = 0.8;
    let mut text = String::from("time,wx,wy,wz,ax,ay,az\n");
    for k in 0..5 {
        text.push_str(&format!("{},0,0,{rate},{},0,9.81\n", k as f64 * 0.01, -rate * rate));
    }
    let layout = ImuLayout { imu_position: [1.0, 0.0, 0.0], ..ImuLayout::default() };
    let table = read(&text, &Layout::Imu(layout)).expect("valid");
    for row in table.rows() {
        assert!(row[0].abs() < 1e-15, "fx at the centre of mass {}", row[0]);
        assert_eq!(row[2], 9.81);
        assert_eq!(row[5], rate);
    }
    // Without the offset the centripetal reading stays.
    let table = read(&text, &Layout::Imu(ImuLayout::default())).expect("valid");
    assert!((table.rows()[0][0] + rate * rate).abs() < 1e-15);
}

#[test]
fn imu_offset_inverts_the_mount_law_for_a_varying_rotation() {
    // ω quadratic in time, so the reader's α is exact at interior samples; f_imu built
    // from a known f_cg with the mount law must transform back to it.
    let position = [1.5, -0.7, 0.9];
    let omega = |t: f64| [0.3 + 0.2 * t * t, -0.1 * t, 0.5 - 0.4 * t * t];
    let alpha = |t: f64| [0.4 * t, -0.1, -0.8 * t];
    let f_cg = |t: f64| [0.2 * t, -0.3, 9.81 + 0.1 * t];
    let mut text = String::from("time,wx,wy,wz,ax,ay,az\n");
    for k in 0..=20 {
        let t = k as f64 * 0.05;
        let at_imu = specific_force_at_point(f_cg(t), omega(t), alpha(t), position);
        let w = omega(t);
        text.push_str(&format!("{t},{},{},{},{},{},{}\n", w[0], w[1], w[2], at_imu[0], at_imu[1], at_imu[2]));
    }
    let layout = ImuLayout { imu_position: position, ..ImuLayout::default() };
    let table = read(&text, &Layout::Imu(layout)).expect("valid");
    for (time, row) in table.times().iter().zip(table.rows()).skip(1).take(19) {
        let expected = f_cg(*time);
        for axis in 0..3 {
            assert!((row[axis] - expected[axis]).abs() < 1e-12, "t={time} axis={axis}");
            assert!((row[6 + axis] - alpha(*time)[axis]).abs() < 1e-12);
        }
    }
}

#[test]
fn imu_custom_names_and_units() {
    let layout = ImuLayout {
        time: ColumnSpec::scaled("ms", 0.001),
        gyro: [
            ColumnSpec::scaled("gx", std::f64::consts::PI / 180.0),
            ColumnSpec::scaled("gy", std::f64::consts::PI / 180.0),
            ColumnSpec::scaled("gz", std::f64::consts::PI / 180.0),
        ],
        accelerometer: [
            ColumnSpec::scaled("accx", STANDARD_GRAVITY),
            ColumnSpec::scaled("accy", -STANDARD_GRAVITY),
            ColumnSpec::scaled("accz", STANDARD_GRAVITY),
        ],
        imu_position: [0.0; 3],
    };
    let text = "ms,gx,gy,gz,accx,accy,accz\n0,180,0,0,0,0.5,1\n10,180,0,0,0,0.5,1\n";
    let table = read(text, &Layout::Imu(layout)).expect("valid");
    assert_eq!(table.times(), &[0.0, 0.01]);
    assert!((table.rows()[0][3] - std::f64::consts::PI).abs() < 1e-15);
    assert!((table.rows()[0][1] + 0.5 * STANDARD_GRAVITY).abs() < 1e-15);
    assert_eq!(table.rows()[0][2], STANDARD_GRAVITY);
}

#[test]
fn kinematics_rotates_gravity_and_acceleration_into_hull_axes() {
    let g = STANDARD_GRAVITY;
    // Row 1: level, at rest. Row 2: rolled 0.1 rad (left side up), at rest.
    // Row 3: yawed 90° with 1 m/s² along inertial x, which is the hull's right (−y).
    let text = "time,ax,ay,az,roll,pitch,yaw,wx,wy,wz\n\
                0,0,0,0,0,0,0,0,0,0\n\
                1,0,0,0,0.1,0,0,0,0,0\n\
                2,1,0,0,0,0,1.5707963267948966,0,0,0\n";
    let table = read(text, &Layout::Kinematics(KinematicsLayout::default())).expect("valid");
    assert_eq!(table.rows()[0][..3], [0.0, 0.0, g]);
    let rolled = table.rows()[1];
    assert!((rolled[1] - g * 0.1_f64.sin()).abs() < 1e-14);
    assert!((rolled[2] - g * 0.1_f64.cos()).abs() < 1e-14);
    let yawed = table.rows()[2];
    assert!(yawed[0].abs() < 1e-15);
    assert!((yawed[1] + 1.0).abs() < 1e-15);
    assert_eq!(yawed[2], g);
    // Nose down (positive pitch) at rest: the accelerometer's x reads −g sin θ.
    let text = "time,ax,ay,az,roll,pitch,yaw,wx,wy,wz\n0,0,0,0,0,0.2,0,0,0,0\n1,0,0,0,0,0.2,0,0,0.5,0\n";
    let table = read(text, &Layout::Kinematics(KinematicsLayout::default())).expect("valid");
    assert!((table.rows()[0][0] + g * 0.2_f64.sin()).abs() < 1e-14);
    // α from ω: one segment, slope 0.5 rad/s².
    assert_eq!(table.rows()[0][7], 0.5);
}
