//! The mount transform, as plain reference functions (docs/physics.md §1).
//!
//! For a point P fixed in the hull at `r_P` (hull axes, relative to the centre of mass)
//! with a unit shelf normal `c3`:
//!
//! ```text
//! f_P = f + α × r_P + ω × (ω × r_P)     specific force at P, m/s²
//! s   = c3 · f_P                         normal specific force, m/s² (g-load = s / g_n)
//! W²  = |ω|² − (ω · c3)²                 centripetal factor, 1/s²
//! ```
//!
//! The main crate generates the same expressions in its IR and tests against these. This
//! file does not interpolate tables or know about particles.

use super::error::DataError;
use super::table::{ANGULAR_ACCELERATION, ANGULAR_VELOCITY, Channels, SPECIFIC_FORCE};

/// The cross product `a × b`.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// The dot product `a · b`.
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `normal / |normal|`; the zero vector or a non-finite one is an error. The length is
/// computed on the vector divided by its largest component, so tiny and huge finite
/// vectors normalise without underflow or overflow.
pub fn normalise(normal: [f64; 3]) -> Result<[f64; 3], DataError> {
    let largest = normal.iter().fold(0.0_f64, |largest, v| largest.max(v.abs()));
    if !largest.is_finite() || largest == 0.0 || normal.iter().any(|v| !v.is_finite()) {
        return Err(DataError::ZeroNormal { normal });
    }
    let shrunk = normal.map(|v| v / largest);
    let length = dot(shrunk, shrunk).sqrt();
    Ok(shrunk.map(|v| v / length))
}

/// Specific force at the point `r_p`: `f + α × r_p + ω × (ω × r_p)`.
pub fn specific_force_at_point(
    specific_force: [f64; 3],
    angular_velocity: [f64; 3],
    angular_acceleration: [f64; 3],
    point: [f64; 3],
) -> [f64; 3] {
    let tangential = cross(angular_acceleration, point);
    let centripetal = cross(angular_velocity, cross(angular_velocity, point));
    std::array::from_fn(|axis| specific_force[axis] + tangential[axis] + centripetal[axis])
}

/// Normal specific force `s = c3 · f_P` for a unit normal `c3`.
pub fn normal_specific_force(specific_force_at_point: [f64; 3], unit_normal: [f64; 3]) -> f64 {
    dot(unit_normal, specific_force_at_point)
}

/// Centripetal factor `W² = |ω|² − (ω · c3)²` for a unit normal `c3`.
pub fn centripetal_factor(angular_velocity: [f64; 3], unit_normal: [f64; 3]) -> f64 {
    let along = dot(angular_velocity, unit_normal);
    dot(angular_velocity, angular_velocity) - along * along
}

/// A mount: a point of the hull and its unit shelf normal, applied to canonical samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mount {
    point: [f64; 3],
    unit_normal: [f64; 3],
}

impl Mount {
    /// A mount at `point` (hull axes, m, relative to the centre of mass) with shelf normal
    /// `normal` (normalised here; zero is an error). A non-finite point is an error too.
    pub fn new(point: [f64; 3], normal: [f64; 3]) -> Result<Self, DataError> {
        if let Some(value) = point.iter().find(|value| !value.is_finite()) {
            return Err(DataError::InvalidArgument {
                argument: "mount point",
                value: *value,
                requirement: "finite in every component",
            });
        }
        Ok(Mount { point, unit_normal: normalise(normal)? })
    }

    /// The mount point `r_P`, m.
    pub fn point(&self) -> [f64; 3] {
        self.point
    }

    /// The unit shelf normal `c3`.
    pub fn unit_normal(&self) -> [f64; 3] {
        self.unit_normal
    }

    /// `f_P` for one canonical sample.
    pub fn specific_force(&self, channels: &Channels) -> [f64; 3] {
        specific_force_at_point(
            three(channels, SPECIFIC_FORCE),
            three(channels, ANGULAR_VELOCITY),
            three(channels, ANGULAR_ACCELERATION),
            self.point,
        )
    }

    /// `s = c3 · f_P` for one canonical sample, m/s².
    pub fn normal_specific_force(&self, channels: &Channels) -> f64 {
        normal_specific_force(self.specific_force(channels), self.unit_normal)
    }

    /// `W²` for one canonical sample, 1/s².
    pub fn centripetal_factor(&self, channels: &Channels) -> f64 {
        centripetal_factor(three(channels, ANGULAR_VELOCITY), self.unit_normal)
    }
}

fn three(channels: &Channels, first: usize) -> [f64; 3] {
    [channels[first], channels[first + 1], channels[first + 2]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const G: f64 = 9.81;

    #[test]
    fn pure_roll_rate_gives_the_centripetal_closed_forms() {
        // Constant roll rate p about +x; a point at (x, y, z) circles the x axis at radius
        // ρ = √(y² + z²) and feels the centripetal acceleration −p² (0, y, z).
        let p = 1.5;
        let point = [-2.0, -1.25, 1.25];
        let at_rest_force = [0.0, 0.0, G];
        let force = specific_force_at_point(at_rest_force, [p, 0.0, 0.0], [0.0; 3], point);
        assert_relative_eq!(force[0], 0.0, epsilon = 1e-15);
        assert_relative_eq!(force[1], -p * p * point[1], epsilon = 1e-12);
        assert_relative_eq!(force[2], G - p * p * point[2], epsilon = 1e-12);
        // W² = p² for a vertical normal (ω ⟂ c3), and 0 for a normal along the roll axis.
        assert_relative_eq!(centripetal_factor([p, 0.0, 0.0], [0.0, 0.0, 1.0]), p * p, epsilon = 1e-15);
        assert_eq!(centripetal_factor([p, 0.0, 0.0], [1.0, 0.0, 0.0]), 0.0);
        // A normal at 45° in the x–z plane sees half: |ω|² − (p/√2)².
        let tilted = normalise([1.0, 0.0, 1.0]).expect("non-zero");
        assert_relative_eq!(centripetal_factor([p, 0.0, 0.0], tilted), 0.5 * p * p, epsilon = 1e-14);
    }

    #[test]
    fn constant_angular_acceleration_gives_alpha_cross_r() {
        // Pitch acceleration q̇ about +y at the paper's mount, at the instant ω = 0: the
        // vertical part is −q̇ x (a nose-down acceleration lifts the rear, x < 0).
        let q_dot = 2.0;
        let point = [-2.0, -1.25, 1.25];
        let force = specific_force_at_point([0.0, 0.0, G], [0.0; 3], [0.0, q_dot, 0.0], point);
        assert_relative_eq!(force[0], q_dot * point[2], epsilon = 1e-15);
        assert_relative_eq!(force[1], 0.0, epsilon = 1e-15);
        assert_relative_eq!(force[2], G - q_dot * point[0], epsilon = 1e-15);
        assert_relative_eq!(normal_specific_force(force, [0.0, 0.0, 1.0]), G + 4.0, epsilon = 1e-14);
    }

    #[test]
    fn static_tilt_puts_gravity_along_the_tilted_normal() {
        // A hull pitched nose down by θ at rest reads f = g (−sin θ, 0, cos θ); a shelf
        // normal to hull z sees s = g cos θ, and one normal to true vertical sees g.
        let theta = 0.1_f64;
        let force = [-G * theta.sin(), 0.0, G * theta.cos()];
        let mount = Mount::new([1.0, 2.0, 3.0], [0.0, 0.0, 2.0]).expect("non-zero");
        let channels = [force[0], force[1], force[2], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        assert_relative_eq!(mount.normal_specific_force(&channels), G * theta.cos(), epsilon = 1e-14);
        let vertical = Mount::new([1.0, 2.0, 3.0], [-theta.sin(), 0.0, theta.cos()]).expect("non-zero");
        assert_relative_eq!(vertical.normal_specific_force(&channels), G, epsilon = 1e-14);
        assert_eq!(mount.centripetal_factor(&channels), 0.0);
    }

    #[test]
    fn normalise_rejects_zero_and_non_finite_and_survives_extremes() {
        assert_eq!(normalise([0.0; 3]), Err(DataError::ZeroNormal { normal: [0.0; 3] }));
        assert!(normalise([f64::NAN, 1.0, 0.0]).is_err());
        assert!(normalise([f64::INFINITY, 1.0, 0.0]).is_err());
        assert_eq!(normalise([0.0, 0.0, 5.0]), Ok([0.0, 0.0, 1.0]));
        let tiny = normalise([3e-320, 4e-320, 0.0]).expect("non-zero");
        assert_relative_eq!(tiny[0], 0.6, epsilon = 1e-3);
        let huge = normalise([3e300, 4e300, 0.0]).expect("finite");
        assert_relative_eq!(huge[1], 0.8, epsilon = 1e-15);
        assert!(Mount::new([f64::NAN, 0.0, 0.0], [0.0, 0.0, 1.0]).is_err());
    }
}
