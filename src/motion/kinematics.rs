//! The kinematics layout: what a multibody code writes for the hull's centre of mass.
//!
//! Default columns `time,ax,ay,az,roll,pitch,yaw,wx,wy,wz`:
//!
//! - `ax ay az`: inertial acceleration of the centre of mass, m/s², in inertial axes with z
//!   up, gravity *not* included (a hull at rest has `a = 0`);
//! - `roll pitch yaw`: attitude as ZYX Tait–Bryan angles φ, θ, ψ, rad: the hull-to-inertial
//!   rotation is `C = R_z(ψ) R_y(θ) R_x(φ)`, with positive pitch nose down about +y and
//!   positive roll left side up about +x (ISO 8855);
//! - `wx wy wz`: body angular velocity in hull axes, rad/s.
//!
//! Conversion: `f = Cᵀ (a − g)` with `g = (0, 0, −g_n)` in inertial axes, so a level hull at
//! rest gets `f = (0, 0, g_n)`; `ω` as given; `α` derived from `ω` as
//! [`super::derivative`] describes. Column names and unit factors are configurable as for
//! the IMU layout; `g_n` is [`KinematicsLayout::gravity`].
//!
//! This file only maps columns to channels; parsing and its errors live in
//! [`super::reader`]. The angles are not checked against ω (a multibody code writes both).

use super::columns::{ColumnRequest, parse_columns};
use super::derivative::differentiate;
use super::error::DataError;
use super::portable_math::cos_sin;
use super::reader::{ColumnSpec, Converted};
use super::table::{CHANNEL_COUNT, STANDARD_GRAVITY};

/// Column names, unit factors and gravity of a kinematics file.
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicsLayout {
    /// Time column (default `time`, s).
    pub time: ColumnSpec,
    /// Inertial acceleration columns, inertial x, y, z (default `ax ay az`, m/s²).
    pub acceleration: [ColumnSpec; 3],
    /// Attitude columns roll, pitch, yaw (default `roll pitch yaw`, rad).
    pub attitude: [ColumnSpec; 3],
    /// Body angular velocity columns, hull x, y, z (default `wx wy wz`, rad/s).
    pub angular_velocity: [ColumnSpec; 3],
    /// Gravitational acceleration g_n, m/s² (default [`STANDARD_GRAVITY`]).
    pub gravity: f64,
    /// The point whose acceleration the file gives, relative to the centre of mass, hull
    /// axes, m (default the centre of mass); its specific force is moved to the centre of
    /// mass as an IMU's is.
    pub position: [f64; 3],
}

impl Default for KinematicsLayout {
    fn default() -> Self {
        KinematicsLayout {
            time: ColumnSpec::new("time"),
            acceleration: [ColumnSpec::new("ax"), ColumnSpec::new("ay"), ColumnSpec::new("az")],
            attitude: [ColumnSpec::new("roll"), ColumnSpec::new("pitch"), ColumnSpec::new("yaw")],
            angular_velocity: [ColumnSpec::new("wx"), ColumnSpec::new("wy"), ColumnSpec::new("wz")],
            gravity: STANDARD_GRAVITY,
            position: [0.0; 3],
        }
    }
}

/// `Cᵀ v` for the ZYX rotation `C = R_z(yaw) R_y(pitch) R_x(roll)` (hull to inertial):
/// an inertial vector expressed in hull axes.
pub fn inertial_to_hull(roll: f64, pitch: f64, yaw: f64, vector: [f64; 3]) -> [f64; 3] {
    let (cos_roll, sin_roll) = cos_sin(roll);
    let (cos_pitch, sin_pitch) = cos_sin(pitch);
    let (cos_yaw, sin_yaw) = cos_sin(yaw);
    // Rows of C; Cᵀ v takes the columns of C dotted with v.
    let c = [
        [
            cos_yaw * cos_pitch,
            cos_yaw * sin_pitch * sin_roll - sin_yaw * cos_roll,
            cos_yaw * sin_pitch * cos_roll + sin_yaw * sin_roll,
        ],
        [
            sin_yaw * cos_pitch,
            sin_yaw * sin_pitch * sin_roll + cos_yaw * cos_roll,
            sin_yaw * sin_pitch * cos_roll - cos_yaw * sin_roll,
        ],
        [-sin_pitch, cos_pitch * sin_roll, cos_pitch * cos_roll],
    ];
    std::array::from_fn(|column| {
        c[0][column] * vector[0] + c[1][column] * vector[1] + c[2][column] * vector[2]
    })
}

pub(crate) fn convert(bytes: &[u8], name: &str, layout: &KinematicsLayout) -> Result<Converted, DataError> {
    if !layout.gravity.is_finite() || layout.gravity < 0.0 {
        return Err(DataError::InvalidOption {
            name: name.to_string(),
            option: "gravity".to_string(),
            value: layout.gravity.to_string(),
            requirement: "a finite number of at least 0 (m/s²)",
        });
    }
    let requests: Vec<ColumnRequest<'_>> = std::iter::once(&layout.time)
        .chain(&layout.acceleration)
        .chain(&layout.attitude)
        .chain(&layout.angular_velocity)
        .map(|spec| ColumnRequest { spec, required: true })
        .collect();
    let parsed = parse_columns(bytes, name, &requests)?;
    let times = parsed.times();
    let rates: Vec<[f64; 3]> =
        (0..times.len()).map(|row| std::array::from_fn(|axis| parsed.required(7 + axis).si(row))).collect();
    let accelerations = differentiate(&times, &rates);
    let rows = (0..times.len())
        .map(|row| {
            let acceleration: [f64; 3] = std::array::from_fn(|axis| parsed.required(1 + axis).si(row));
            let [roll, pitch, yaw]: [f64; 3] = std::array::from_fn(|axis| parsed.required(4 + axis).si(row));
            // a − g with g = (0, 0, −g_n).
            let relative = [acceleration[0], acceleration[1], acceleration[2] + layout.gravity];
            let specific_force = inertial_to_hull(roll, pitch, yaw, relative);
            let mut channels = [0.0; CHANNEL_COUNT];
            channels[..3].copy_from_slice(&specific_force);
            channels[3..6].copy_from_slice(&rates[row]);
            channels[6..].copy_from_slice(&accelerations[row]);
            channels
        })
        .collect();
    let mut rows: Vec<[f64; CHANNEL_COUNT]> = rows;
    if layout.position.iter().any(|value| !value.is_finite()) {
        return Err(DataError::InvalidOption {
            name: name.to_string(),
            option: "offset".to_string(),
            value: format!("{:?}", layout.position),
            requirement: "finite in every component",
        });
    }
    super::canonical::move_to_centre_of_mass(&mut rows, layout.position);
    Ok(Converted { times, rows, parsed })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_attitude_leaves_vectors_alone() {
        assert_eq!(inertial_to_hull(0.0, 0.0, 0.0, [1.0, 2.0, 3.0]), [1.0, 2.0, 3.0]);
    }

    #[test]
    fn gravity_direction_in_hull_axes_for_a_static_tilt() {
        // Up in hull axes is (−sin θ, sin φ cos θ, cos φ cos θ).
        let (roll, pitch) = (0.2, -0.3);
        let up = inertial_to_hull(roll, pitch, 1.1, [0.0, 0.0, 1.0]);
        let expected = [-pitch.sin(), roll.sin() * pitch.cos(), roll.cos() * pitch.cos()];
        for axis in 0..3 {
            assert!((up[axis] - expected[axis]).abs() < 1e-15);
        }
    }

    #[test]
    fn yaw_of_a_quarter_turn_maps_inertial_x_to_hull_minus_y() {
        // Nose pointing along inertial +y: inertial +x is on the hull's right (−y).
        let hull = inertial_to_hull(0.0, 0.0, std::f64::consts::FRAC_PI_2, [1.0, 0.0, 0.0]);
        assert!(hull[0].abs() < 1e-15);
        assert!((hull[1] + 1.0).abs() < 1e-15);
        assert!(hull[2].abs() < 1e-15);
    }

    #[test]
    fn the_rotation_preserves_length() {
        let vector = [0.3, -1.2, 9.0];
        let hull = inertial_to_hull(0.7, -0.4, 2.9, vector);
        let length = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        assert!((length(hull) - length(vector)).abs() < 1e-14);
    }
}
