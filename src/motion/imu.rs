//! The IMU layout: a time, gyro and accelerometer log, such as the BorealTC logs.
//!
//! Default columns `time,wx,wy,wz,ax,ay,az` (s, rad/s, m/s² with gravity in `az`, so a
//! level IMU at rest reads `az ≈ +9.81`). Every column has a configurable name and unit
//! factor ([`ColumnSpec`]); the caller converts units such as `deg/s` or `g_n` to factors.
//! The IMU axes must be parallel to the hull axes (x forward, y left, z up); a negative
//! factor flips an axis, and a general rotation is not supported.
//!
//! Conversion: `ω` is the gyro (the same everywhere on a rigid hull); `α` is derived from
//! `ω` as [`super::derivative`] describes; the accelerometer gives the specific force at
//! the IMU, which is moved to the centre of mass. With `r` the IMU position relative to the
//! centre of mass (hull axes), rigid-body kinematics give the IMU's reading as
//! `f_imu = f_cg + α × r + ω × (ω × r)` (the same law as a mount, docs/physics.md §1), so
//!
//! ```text
//! f_cg = f_imu − α × r − ω × (ω × r)
//! ```
//!
//! With `r = 0` (the default) the accelerometer is used as is. Because `α` comes from a
//! differentiated gyro, a large `r` carries gyro noise into `f_cg`.
//!
//! This file only maps columns to channels; parsing and its errors live in
//! [`super::reader`].

use super::columns::{ColumnRequest, parse_columns};
use super::derivative::differentiate;
use super::error::DataError;
use super::mount::specific_force_at_point;
use super::reader::{ColumnSpec, Converted};
use super::table::CHANNEL_COUNT;

/// Column names, unit factors and IMU position of an IMU log.
#[derive(Debug, Clone, PartialEq)]
pub struct ImuLayout {
    /// Time column (default `time`, s).
    pub time: ColumnSpec,
    /// Gyro columns, about hull x, y, z (default `wx wy wz`, rad/s).
    pub gyro: [ColumnSpec; 3],
    /// Accelerometer columns, specific force along hull x, y, z (default `ax ay az`, m/s²).
    pub accelerometer: [ColumnSpec; 3],
    /// Position of the IMU relative to the hull centre of mass, hull axes, m.
    pub imu_position: [f64; 3],
}

impl Default for ImuLayout {
    fn default() -> Self {
        ImuLayout {
            time: ColumnSpec::new("time"),
            gyro: [ColumnSpec::new("wx"), ColumnSpec::new("wy"), ColumnSpec::new("wz")],
            accelerometer: [ColumnSpec::new("ax"), ColumnSpec::new("ay"), ColumnSpec::new("az")],
            imu_position: [0.0; 3],
        }
    }
}

pub(crate) fn convert(bytes: &[u8], name: &str, layout: &ImuLayout) -> Result<Converted, DataError> {
    if layout.imu_position.iter().any(|value| !value.is_finite()) {
        return Err(DataError::InvalidOption {
            name: name.to_string(),
            option: "imu_position".to_string(),
            value: format!("{:?}", layout.imu_position),
            requirement: "finite in every component",
        });
    }
    let requests: Vec<ColumnRequest<'_>> = std::iter::once(&layout.time)
        .chain(&layout.gyro)
        .chain(&layout.accelerometer)
        .map(|spec| ColumnRequest { spec, required: true })
        .collect();
    let parsed = parse_columns(bytes, name, &requests)?;
    let times = parsed.times();
    let rates: Vec<[f64; 3]> =
        (0..times.len()).map(|row| std::array::from_fn(|axis| parsed.required(1 + axis).si(row))).collect();
    let accelerations = differentiate(&times, &rates);
    let position = layout.imu_position;
    let rows = (0..times.len())
        .map(|row| {
            let measured: [f64; 3] = std::array::from_fn(|axis| parsed.required(4 + axis).si(row));
            let omega = rates[row];
            let alpha = accelerations[row];
            // f_imu = f_cg + (transport terms at r): the mount law with f = 0 gives the
            // transport terms alone, so the two directions share one formula.
            let transport = specific_force_at_point([0.0; 3], omega, alpha, position);
            let mut channels = [0.0; CHANNEL_COUNT];
            for axis in 0..3 {
                channels[axis] = measured[axis] - transport[axis];
                channels[3 + axis] = omega[axis];
                channels[6 + axis] = alpha[axis];
            }
            channels
        })
        .collect();
    Ok(Converted { times, rows, parsed })
}
