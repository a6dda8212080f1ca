//! A linear seven-degree-of-freedom heavy-truck ride model.
//!
//! **Degrees of freedom** (deviations from static equilibrium, so gravity and the static
//! spring preloads cancel): sprung-mass heave `z` (m, up), pitch `θ` (rad, positive nose
//! down about +y, ISO 8855), roll `φ` (rad, positive left side up about +x), and the
//! vertical travel of four unsprung masses (m, up) in the order front-left, front-right,
//! rear-left, rear-right.
//!
//! **Geometry.** The wheels sit at `x = +a` (front axle) and `x = −b` (rear axle) from the
//! centre of mass, `y = ±B/2` (left positive). Small angles: the body point above wheel `i`
//! moves by `z_b,i = z − x_i θ + y_i φ`.
//!
//! **Forces.** Suspension (spring `k_s` and damper `c_s` per wheel, acting at the wheel)
//! pushes the body up by `F_i = k_s (z_u,i − z_b,i) + c_s (ż_u,i − ż_b,i)`; the tyre (spring
//! `k_t`, damper `c_t`, point contact, never leaving the road: the model is linear) pushes
//! the wheel up by `k_t (r_i − z_u,i) + c_t (ṙ_i − ż_u,i)` with `r_i` the road under it.
//!
//! ```text
//! m z̈ = Σ F_i      I_y θ̈ = −Σ x_i F_i      I_x φ̈ = Σ y_i F_i
//! m_u z̈_u,i = −F_i + k_t (r_i − z_u,i) + c_t (ṙ_i − ż_u,i)
//! ```
//!
//! An upward force at the front axle (x > 0) therefore gives a negative pitch moment: a
//! front bump pitches the nose up (θ < 0).
//!
//! **Parameters** of [`TruckParameters::heavy_truck`] (a 4×4 armoured off-road truck of
//! about 17.2 t in all, the seed paper's class of vehicle; per-wheel rates measured at the
//! wheel):
//!
//! | parameter | value | why |
//! |---|---|---|
//! | sprung mass `m` | 15 000 kg | brief: about 15 t |
//! | pitch inertia `I_y` | 50 000 kg·m² | radius of gyration 1.83 m, ≈ 0.26 × a 7 m body |
//! | roll inertia `I_x` | 12 000 kg·m² | radius of gyration 0.89 m, ≈ 0.36 × a 2.5 m body |
//! | CG to front axle `a` | 1.9 m | front-heavy (engine, armour); 52.5 % on the front axle |
//! | CG to rear axle `b` | 2.1 m | wheelbase `a + b` = 4 m |
//! | track width `B` | 2.0 m | |
//! | unsprung mass `m_u` | 550 kg per wheel | wheel, tyre, hub, brake, half an axle |
//! | suspension rate `k_s` | 400 kN/m front, 500 kN/m rear | ride frequencies ≈ 1.4 / 1.6 Hz |
//! | suspension damping `c_s` | 20 kN·s/m per wheel | ≈ 30 % of critical on the body modes |
//! | tyre rate `k_t` | 1.2 MN/m per wheel | heavy off-road tyre, 34–37 mm static deflection |
//! | tyre damping `c_t` | 2 kN·s/m per wheel | small, as for radial tyres |
//!
//! They give undamped modes (see [`TruckParameters::natural_frequencies`]) of 1.42 Hz and
//! 1.65 Hz (bounce and pitch, coupled because `a ≠ b` and the rates differ), 1.67 Hz
//! (roll) and 8.61–8.92 Hz (wheel hop).
//!
//! **Integration** ([`TruckModel::step`]): classical fourth-order Runge–Kutta, which needs
//! the road at the start, middle and end of each step. At the 1 ms step of a course its
//! local error is below 1e-8 relative (|λ h| ≈ 0.06 for wheel hop), far below the model's
//! own approximations.
//!
//! This file does not generate roads ([`super::road`]) or assemble courses
//! ([`super::course`]). It does not model tyre lift-off, bump stops, suspension geometry,
//! longitudinal or lateral dynamics.

// The platform maths library differs between platforms in the last bit (see clippy.toml).
#![deny(clippy::disallowed_methods)]

use super::error::DataError;
use super::portable_math::cos_sin;
use super::table::{CHANNEL_COUNT, Channels};

/// Number of degrees of freedom.
const DOF: usize = 7;
/// Index of heave in [`TruckState`] arrays.
pub const HEAVE: usize = 0;
/// Index of pitch in [`TruckState`] arrays.
pub const PITCH: usize = 1;
/// Index of roll in [`TruckState`] arrays.
pub const ROLL: usize = 2;
/// Index of the front-left wheel; front-right, rear-left and rear-right follow.
pub const FIRST_WHEEL: usize = 3;

/// The parameters of the truck model, SI units, see the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct TruckParameters {
    /// Sprung mass, kg.
    pub sprung_mass: f64,
    /// Pitch moment of inertia of the sprung mass about its centre of mass, kg·m².
    pub pitch_inertia: f64,
    /// Roll moment of inertia of the sprung mass about its centre of mass, kg·m².
    pub roll_inertia: f64,
    /// Distance from the centre of mass forward to the front axle, m.
    pub cg_to_front_axle: f64,
    /// Distance from the centre of mass back to the rear axle, m.
    pub cg_to_rear_axle: f64,
    /// Lateral distance between the left and right wheels, m.
    pub track_width: f64,
    /// Unsprung mass per wheel, kg.
    pub unsprung_mass: f64,
    /// Suspension stiffness per front wheel, at the wheel, N/m.
    pub front_suspension_stiffness: f64,
    /// Suspension stiffness per rear wheel, at the wheel, N/m.
    pub rear_suspension_stiffness: f64,
    /// Suspension damping per wheel, at the wheel, N·s/m.
    pub suspension_damping: f64,
    /// Tyre vertical stiffness per wheel, N/m.
    pub tyre_stiffness: f64,
    /// Tyre vertical damping per wheel, N·s/m.
    pub tyre_damping: f64,
}

impl Default for TruckParameters {
    fn default() -> Self {
        TruckParameters::heavy_truck()
    }
}

impl TruckParameters {
    /// The heavy armoured 4×4 truck of the module docs.
    pub fn heavy_truck() -> Self {
        TruckParameters {
            sprung_mass: 15_000.0,
            pitch_inertia: 50_000.0,
            roll_inertia: 12_000.0,
            cg_to_front_axle: 1.9,
            cg_to_rear_axle: 2.1,
            track_width: 2.0,
            unsprung_mass: 550.0,
            front_suspension_stiffness: 400_000.0,
            rear_suspension_stiffness: 500_000.0,
            suspension_damping: 20_000.0,
            tyre_stiffness: 1_200_000.0,
            tyre_damping: 2_000.0,
        }
    }

    /// The wheelbase `a + b`, m.
    pub fn wheelbase(&self) -> f64 {
        self.cg_to_front_axle + self.cg_to_rear_axle
    }

    /// Checks every parameter: masses, inertias, stiffnesses and lengths positive and
    /// finite, dampings finite and at least 0.
    pub fn validate(&self) -> Result<(), DataError> {
        let positive = [
            ("sprung_mass", self.sprung_mass),
            ("pitch_inertia", self.pitch_inertia),
            ("roll_inertia", self.roll_inertia),
            ("cg_to_front_axle", self.cg_to_front_axle),
            ("cg_to_rear_axle", self.cg_to_rear_axle),
            ("track_width", self.track_width),
            ("unsprung_mass", self.unsprung_mass),
            ("front_suspension_stiffness", self.front_suspension_stiffness),
            ("rear_suspension_stiffness", self.rear_suspension_stiffness),
            ("tyre_stiffness", self.tyre_stiffness),
        ];
        for (argument, value) in positive {
            if !value.is_finite() || value <= 0.0 {
                return Err(DataError::InvalidArgument {
                    argument,
                    value,
                    requirement: "a positive finite number",
                });
            }
        }
        for (argument, value) in
            [("suspension_damping", self.suspension_damping), ("tyre_damping", self.tyre_damping)]
        {
            if !value.is_finite() || value < 0.0 {
                return Err(DataError::InvalidArgument {
                    argument,
                    value,
                    requirement: "a finite number of at least 0",
                });
            }
        }
        Ok(())
    }

    /// Undamped natural frequencies, Hz, ascending (three body modes, then four wheel-hop
    /// modes for the default truck), from the Jacobi eigenvalues of `M^-½ K M^-½`.
    pub fn natural_frequencies(&self) -> Result<[f64; DOF], DataError> {
        let model = TruckModel::new(self.clone())?;
        let stiffness = model.stiffness_matrix();
        let mass = model.mass_diagonal();
        let mut matrix = [[0.0; DOF]; DOF];
        for row in 0..DOF {
            for column in 0..DOF {
                matrix[row][column] = stiffness[row][column] / (mass[row] * mass[column]).sqrt();
            }
        }
        let mut frequencies = symmetric_eigenvalues(matrix)
            .map(|eigenvalue| eigenvalue.max(0.0).sqrt() / std::f64::consts::TAU);
        frequencies.sort_by(f64::total_cmp);
        Ok(frequencies)
    }
}

/// The road under each wheel at one instant: elevation (m) and its time rate (m/s), in the
/// order front-left, front-right, rear-left, rear-right.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelInputs {
    /// Road elevation under each wheel, m.
    pub elevation: [f64; 4],
    /// Time rate of the road elevation under each wheel, m/s.
    pub rate: [f64; 4],
}

/// The state of the truck: displacements and velocities of the seven degrees of freedom,
/// indexed by [`HEAVE`], [`PITCH`], [`ROLL`] and [`FIRST_WHEEL`]` + wheel`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TruckState {
    /// Heave (m), pitch (rad), roll (rad), wheel travel (m).
    pub displacement: [f64; DOF],
    /// Their time derivatives.
    pub velocity: [f64; DOF],
}

/// The truck model ready to integrate: validated parameters and wheel geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct TruckModel {
    parameters: TruckParameters,
    /// Wheel x positions, m.
    wheel_x: [f64; 4],
    /// Wheel y positions, m.
    wheel_y: [f64; 4],
    /// Suspension stiffness per wheel, N/m.
    suspension_stiffness: [f64; 4],
}

impl TruckModel {
    /// A model of the given truck; invalid parameters are an error.
    pub fn new(parameters: TruckParameters) -> Result<Self, DataError> {
        parameters.validate()?;
        let half_track = 0.5 * parameters.track_width;
        let front = parameters.cg_to_front_axle;
        let rear = -parameters.cg_to_rear_axle;
        Ok(TruckModel {
            wheel_x: [front, front, rear, rear],
            wheel_y: [half_track, -half_track, half_track, -half_track],
            suspension_stiffness: [
                parameters.front_suspension_stiffness,
                parameters.front_suspension_stiffness,
                parameters.rear_suspension_stiffness,
                parameters.rear_suspension_stiffness,
            ],
            parameters,
        })
    }

    /// The parameters.
    pub fn parameters(&self) -> &TruckParameters {
        &self.parameters
    }

    /// Accelerations of all degrees of freedom for a state and the road under the wheels.
    pub fn accelerations(&self, state: &TruckState, road: &WheelInputs) -> [f64; DOF] {
        let parameters = &self.parameters;
        let suspension_forces = self.suspension_forces(state);
        let mut out = [0.0; DOF];
        for (wheel, &force) in suspension_forces.iter().enumerate() {
            out[HEAVE] += force;
            out[PITCH] -= self.wheel_x[wheel] * force;
            out[ROLL] += self.wheel_y[wheel] * force;
            let index = FIRST_WHEEL + wheel;
            let tyre_force = parameters.tyre_stiffness * (road.elevation[wheel] - state.displacement[index])
                + parameters.tyre_damping * (road.rate[wheel] - state.velocity[index]);
            out[index] = (tyre_force - force) / parameters.unsprung_mass;
        }
        out[HEAVE] /= parameters.sprung_mass;
        out[PITCH] /= parameters.pitch_inertia;
        out[ROLL] /= parameters.roll_inertia;
        out
    }

    /// The upward suspension force on the body at each wheel, N (dynamic part).
    pub fn suspension_forces(&self, state: &TruckState) -> [f64; 4] {
        let d = &state.displacement;
        let v = &state.velocity;
        std::array::from_fn(|wheel| {
            let body = d[HEAVE] - self.wheel_x[wheel] * d[PITCH] + self.wheel_y[wheel] * d[ROLL];
            let body_rate = v[HEAVE] - self.wheel_x[wheel] * v[PITCH] + self.wheel_y[wheel] * v[ROLL];
            self.suspension_stiffness[wheel] * (d[FIRST_WHEEL + wheel] - body)
                + self.parameters.suspension_damping * (v[FIRST_WHEEL + wheel] - body_rate)
        })
    }

    /// One classical Runge–Kutta step of length `step` from `state`, with the road at the
    /// step's start, middle and end.
    pub fn step(
        &self,
        state: &TruckState,
        road_start: &WheelInputs,
        road_middle: &WheelInputs,
        road_end: &WheelInputs,
        step: f64,
    ) -> TruckState {
        let advance = |base: &TruckState, slope: &TruckState, fraction: f64| TruckState {
            displacement: std::array::from_fn(|i| {
                base.displacement[i] + fraction * step * slope.displacement[i]
            }),
            velocity: std::array::from_fn(|i| base.velocity[i] + fraction * step * slope.velocity[i]),
        };
        let derivative = |at: &TruckState, road: &WheelInputs| TruckState {
            displacement: at.velocity,
            velocity: self.accelerations(at, road),
        };
        let k1 = derivative(state, road_start);
        let k2 = derivative(&advance(state, &k1, 0.5), road_middle);
        let k3 = derivative(&advance(state, &k2, 0.5), road_middle);
        let k4 = derivative(&advance(state, &k3, 1.0), road_end);
        let sixth = step / 6.0;
        TruckState {
            displacement: std::array::from_fn(|i| {
                state.displacement[i]
                    + sixth
                        * (k1.displacement[i]
                            + 2.0 * k2.displacement[i]
                            + 2.0 * k3.displacement[i]
                            + k4.displacement[i])
            }),
            velocity: std::array::from_fn(|i| {
                state.velocity[i]
                    + sixth * (k1.velocity[i] + 2.0 * k2.velocity[i] + 2.0 * k3.velocity[i] + k4.velocity[i])
            }),
        }
    }

    /// The canonical channels at the hull centre of mass for a state (the body
    /// accelerations do not depend on the road, only on the state):
    /// `f = Cᵀ (a − g) = (g + z̈) (−sin θ, sin φ cos θ, cos φ cos θ)` (the centre of mass
    /// moves vertically only; yaw is zero), `ω = (φ̇, θ̇, 0)`, `α = (φ̈, θ̈, 0)` (small-angle
    /// body rates, consistent with the linear model).
    pub fn hull_channels(&self, state: &TruckState, gravity: f64) -> Channels {
        let accelerations = self.accelerations(state, &WheelInputs::default());
        let (cos_pitch, sin_pitch) = cos_sin(state.displacement[PITCH]);
        let (cos_roll, sin_roll) = cos_sin(state.displacement[ROLL]);
        let vertical = gravity + accelerations[HEAVE];
        let mut channels = [0.0; CHANNEL_COUNT];
        channels[0] = -vertical * sin_pitch;
        channels[1] = vertical * sin_roll * cos_pitch;
        channels[2] = vertical * cos_roll * cos_pitch;
        channels[3] = state.velocity[ROLL];
        channels[4] = state.velocity[PITCH];
        channels[6] = accelerations[ROLL];
        channels[7] = accelerations[PITCH];
        channels
    }

    /// The diagonal of the mass matrix (m, I_y, I_x, m_u × 4).
    fn mass_diagonal(&self) -> [f64; DOF] {
        let p = &self.parameters;
        [
            p.sprung_mass,
            p.pitch_inertia,
            p.roll_inertia,
            p.unsprung_mass,
            p.unsprung_mass,
            p.unsprung_mass,
            p.unsprung_mass,
        ]
    }

    /// The stiffness matrix, assembled column by column from unit displacements.
    fn stiffness_matrix(&self) -> [[f64; DOF]; DOF] {
        let mut matrix = [[0.0; DOF]; DOF];
        let mass = self.mass_diagonal();
        for column in 0..DOF {
            let mut state = TruckState::default();
            state.displacement[column] = 1.0;
            let accelerations = self.accelerations(&state, &WheelInputs::default());
            for (row, matrix_row) in matrix.iter_mut().enumerate() {
                // M ẍ = −K x, so column j of K is −M ẍ for x = e_j.
                matrix_row[column] = -mass[row] * accelerations[row];
            }
        }
        matrix
    }
}

/// Eigenvalues of a symmetric matrix by cyclic Jacobi rotations (sqrt only, so portable).
fn symmetric_eigenvalues(mut matrix: [[f64; DOF]; DOF]) -> [f64; DOF] {
    for _sweep in 0..100 {
        let off_diagonal: f64 = (0..DOF)
            .flat_map(|row| ((row + 1)..DOF).map(move |column| (row, column)))
            .map(|(row, column)| matrix[row][column] * matrix[row][column])
            .sum();
        let diagonal: f64 = (0..DOF).map(|i| matrix[i][i] * matrix[i][i]).sum();
        if off_diagonal <= 1e-30 * diagonal {
            break;
        }
        for p in 0..DOF {
            for q in (p + 1)..DOF {
                if matrix[p][q] == 0.0 {
                    continue;
                }
                let theta = (matrix[q][q] - matrix[p][p]) / (2.0 * matrix[p][q]);
                let tangent = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let cosine = 1.0 / (tangent * tangent + 1.0).sqrt();
                let sine = tangent * cosine;
                for row in matrix.iter_mut() {
                    let (kp, kq) = (row[p], row[q]);
                    row[p] = cosine * kp - sine * kq;
                    row[q] = sine * kp + cosine * kq;
                }
                // Rows p < q, borrowed together.
                let (upper, lower) = matrix.split_at_mut(q);
                for (pk, qk) in upper[p].iter_mut().zip(lower[0].iter_mut()) {
                    let (old_p, old_q) = (*pk, *qk);
                    *pk = cosine * old_p - sine * old_q;
                    *qk = sine * old_p + cosine * old_q;
                }
            }
        }
    }
    std::array::from_fn(|i| matrix[i][i])
}

#[cfg(test)]
// The platform's functions are the tests' independent reference (or a test input), not course output.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;

    fn model() -> TruckModel {
        TruckModel::new(TruckParameters::heavy_truck()).expect("valid defaults")
    }

    /// Integrates with the given road function of time at step `h` for `steps` steps,
    /// returning the states at every step start.
    fn run(model: &TruckModel, road: impl Fn(f64) -> WheelInputs, h: f64, steps: usize) -> Vec<TruckState> {
        let mut state = TruckState::default();
        let mut states = Vec::with_capacity(steps);
        for k in 0..steps {
            let t = k as f64 * h;
            states.push(state);
            state = model.step(&state, &road(t), &road(t + 0.5 * h), &road(t + h), h);
        }
        states
    }

    #[test]
    fn body_modes_and_wheel_hop_are_where_the_docs_say() {
        let frequencies = TruckParameters::heavy_truck().natural_frequencies().expect("valid");
        for body in &frequencies[..3] {
            assert!((1.2..2.0).contains(body), "body mode {body} Hz");
        }
        for wheel in &frequencies[3..] {
            assert!((8.0..12.0).contains(wheel), "wheel hop {wheel} Hz");
        }
    }

    #[test]
    fn natural_frequencies_match_the_quarter_car_closed_form_when_decoupled() {
        // A symmetric truck (a = b, equal rates) with I_y = m a² and I_x = m (B/2)²
        // behaves, in each body mode, like four identical quarter cars of body mass m/4,
        // whose two frequencies are the roots of the quarter car's characteristic equation.
        let mut parameters = TruckParameters::heavy_truck();
        parameters.cg_to_front_axle = 2.0;
        parameters.cg_to_rear_axle = 2.0;
        parameters.rear_suspension_stiffness = parameters.front_suspension_stiffness;
        parameters.pitch_inertia = parameters.sprung_mass * 4.0;
        parameters.roll_inertia = parameters.sprung_mass * 1.0;
        let frequencies = parameters.natural_frequencies().expect("valid");
        let body_mass = parameters.sprung_mass / 4.0;
        let wheel_mass = parameters.unsprung_mass;
        let k_s = parameters.front_suspension_stiffness;
        let k_t = parameters.tyre_stiffness;
        // det([k_s − ω² M, −k_s], [−k_s, k_s + k_t − ω² m]) = 0.
        let a = body_mass * wheel_mass;
        let b = -(k_s * wheel_mass + (k_s + k_t) * body_mass);
        let c = k_s * k_t;
        let root = (b * b - 4.0 * a * c).sqrt();
        let low = ((-b - root) / (2.0 * a)).sqrt() / std::f64::consts::TAU;
        let high = ((-b + root) / (2.0 * a)).sqrt() / std::f64::consts::TAU;
        // Heave, pitch and roll all equal the low root; the fourth body-like mode (warp,
        // wheels moving diagonally against each other) has the body fixed: √((k_s+k_t)/m_u).
        for body in &frequencies[..3] {
            assert!((body - low).abs() < 1e-9 * low, "{body} vs {low}");
        }
        let warp = ((k_s + k_t) / wheel_mass).sqrt() / std::f64::consts::TAU;
        let mut wheel = frequencies[3..].to_vec();
        wheel.sort_by(f64::total_cmp);
        assert!((wheel[0] - warp).abs() < 1e-9 * warp);
        for hop in &wheel[1..] {
            assert!((hop - high).abs() < 1e-9 * high, "{hop} vs {high}");
        }
    }

    #[test]
    fn a_level_road_leaves_the_truck_at_rest_with_gravity_up() {
        let model = model();
        let states = run(&model, |_| WheelInputs::default(), 0.001, 100);
        let channels = model.hull_channels(&states[99], 9.81);
        assert_eq!(channels, [0.0, 0.0, 9.81, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn a_raised_road_lifts_everything_by_the_same_height() {
        let model = model();
        let height = 0.05;
        let road = |_| WheelInputs { elevation: [height; 4], rate: [0.0; 4] };
        let states = run(&model, road, 0.001, 20_000);
        let last = states[states.len() - 1];
        assert!((last.displacement[HEAVE] - height).abs() < 1e-9);
        assert!(last.displacement[PITCH].abs() < 1e-9);
        assert!(last.displacement[ROLL].abs() < 1e-9);
        for wheel in 0..4 {
            assert!((last.displacement[FIRST_WHEEL + wheel] - height).abs() < 1e-9);
        }
    }

    /// A smooth bump of height 5 cm and length 0.4 s under the chosen wheels.
    fn bump_under(wheels: [bool; 4]) -> impl Fn(f64) -> WheelInputs {
        move |t: f64| {
            let (height, rate) = if (0.0..0.4).contains(&t) {
                let phase = std::f64::consts::TAU * t / 0.4;
                (0.025 * (1.0 - phase.cos()), 0.025 * phase.sin() * std::f64::consts::TAU / 0.4)
            } else {
                (0.0, 0.0)
            };
            let mut inputs = WheelInputs::default();
            for (wheel, &bumped) in wheels.iter().enumerate() {
                if bumped {
                    inputs.elevation[wheel] = height;
                    inputs.rate[wheel] = rate;
                }
            }
            inputs
        }
    }

    #[test]
    fn a_front_bump_pitches_the_nose_up_with_iso_8855_signs() {
        let model = model();
        let states = run(&model, bump_under([true, true, false, false]), 0.001, 300);
        let state = states[250];
        // Nose up is negative pitch, and the pitch rate is negative while it rises.
        assert!(state.displacement[PITCH] < -1e-3, "{}", state.displacement[PITCH]);
        let early = model.hull_channels(&states[150], 9.81);
        assert!(early[4] < 0.0, "pitch rate {}", early[4]);
        // Nose up tilts the x axis up: gravity's reaction has a positive forward component.
        let channels = model.hull_channels(&state, 9.81);
        assert!(channels[0] > 0.0, "fx {}", channels[0]);
        assert!(state.displacement[ROLL].abs() < 1e-15);
    }

    #[test]
    fn a_left_bump_rolls_the_left_side_up_with_iso_8855_signs() {
        let model = model();
        let states = run(&model, bump_under([true, false, true, false]), 0.001, 300);
        let state = states[250];
        assert!(state.displacement[ROLL] > 1e-3, "{}", state.displacement[ROLL]);
        let channels = model.hull_channels(&state, 9.81);
        // Left side up tilts the y axis up: positive lateral specific force.
        assert!(channels[1] > 0.0, "fy {}", channels[1]);
    }

    #[test]
    fn runge_kutta_converges_at_fourth_order() {
        let model = model();
        let road = bump_under([true, false, false, true]);
        let end_state = |h: f64| {
            let steps = (0.6 / h).round() as usize;
            let mut state = TruckState::default();
            for k in 0..steps {
                let t = k as f64 * h;
                state = model.step(&state, &road(t), &road(t + 0.5 * h), &road(t + h), h);
            }
            state.displacement[PITCH]
        };
        let coarse = end_state(0.004);
        let medium = end_state(0.002);
        let fine = end_state(0.001);
        let ratio = (coarse - medium) / (medium - fine);
        assert!((ratio - 16.0).abs() < 2.0, "convergence ratio {ratio}");
        // Richardson estimate of the 1 ms solution's error, against the docs' 1e-8 claim.
        let error_estimate = (medium - fine).abs() / 15.0;
        assert!(error_estimate < 1e-8 * fine.abs(), "{error_estimate}");
    }

    #[test]
    fn invalid_parameters_are_errors() {
        let mut parameters = TruckParameters::heavy_truck();
        parameters.sprung_mass = 0.0;
        assert!(matches!(
            TruckModel::new(parameters),
            Err(DataError::InvalidArgument { argument: "sprung_mass", .. })
        ));
        let mut parameters = TruckParameters::heavy_truck();
        parameters.tyre_damping = f64::NAN;
        assert!(parameters.validate().is_err());
    }
}
