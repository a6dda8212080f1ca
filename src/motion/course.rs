//! A synthetic durability course: the heavy truck driven at constant speed over an ISO 8608
//! road, recorded as a canonical motion table.
//!
//! [`CourseSpec::generate`] does, in order:
//!
//! 1. **Lap.** The output has `n = round(length · sample_rate / speed)` samples at
//!    `t_k = k / sample_rate`, `k < n`, and the road's period is set to the distance driven
//!    in `n` sample intervals, `L = n · speed / sample_rate` ([`CourseSpec::lap_length`];
//!    within half a sample spacing of the requested length, 4.7 mm for the paper's course).
//!    So the lap is a whole number of samples and [`MotionTable::repeat`] (which joins
//!    copies one sample interval apart) repeats it exactly.
//! 2. **Road.** [`RoadProfile::generate`] with the spec's class, `L`, the truck's track
//!    width and the seed. The front wheels are at `x = speed · t`, the rear wheels a
//!    wheelbase behind, so they see the front track delayed by `wheelbase / speed`. The
//!    road and its slope are sampled exactly (by FFT) at every integration step and half
//!    step.
//! 3. **Truck.** [`TruckModel`] integrated by Runge–Kutta with step
//!    `h = 1 / (sample_rate · m)`, `m = ⌈1000 / sample_rate⌉`, so `h ≤ 1 ms` (one step per
//!    sample at 1 kHz). Starting from static equilibrium, it first drives warm-up laps
//!    (at least 10 s: the slowest mode decays by e⁻²⁸ in that time) and then records one
//!    lap. Because the road is periodic, the recorded lap is the truck's periodic steady
//!    state: no start-up transient, and repeating the table is seamless.
//! 4. **Output.** The canonical channels at the hull centre of mass from
//!    [`TruckModel::hull_channels`]: `f` with gravity `g` rotated by pitch and roll,
//!    `ω = (roll rate, pitch rate, 0)`, `α` their accelerations.
//!
//! Everything is bit-identical for a given spec on every platform (ChaCha20 phases,
//! portable maths, fixed operation order). Cost is O(n log n) in the lap's sample count.
//! This file does not write files ([`super::writer`] writes the table to any `impl Write`).

// The platform maths library differs between platforms in the last bit (see clippy.toml).
#![deny(clippy::disallowed_methods)]

use super::error::DataError;
use super::road::{RoadClass, RoadProfile};
use super::table::{Channels, MAX_TABLE_SAMPLES, MotionTable, STANDARD_GRAVITY};
use super::vehicle::{TruckModel, TruckParameters, TruckState, WheelInputs};

/// Default output sample rate, Hz.
pub const DEFAULT_SAMPLE_RATE: f64 = 1000.0;
/// Lowest integration step rate, Hz (the longest step is 1 ms).
const MIN_STEP_RATE: f64 = 1000.0;
/// Minimum warm-up time before the recorded lap, s.
const WARM_UP_TIME: f64 = 10.0;
/// Largest number of integration steps per lap (memory for the road grid and its FFT).
const MAX_STEPS_PER_LAP: usize = 1 << 22;

/// What course to generate; [`CourseSpec::new`] fills the defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct CourseSpec {
    /// ISO 8608 road class.
    pub class: RoadClass,
    /// Constant driving speed, m/s (21 mph = 9.387 m/s).
    pub speed: f64,
    /// Requested lap length, m (rounded to whole samples, see the module docs).
    pub length: f64,
    /// Seed of the road's random phases.
    pub seed: u64,
    /// Output sample rate, Hz (default [`DEFAULT_SAMPLE_RATE`]).
    pub sample_rate: f64,
    /// Gravitational acceleration in the specific force, m/s² (default
    /// [`STANDARD_GRAVITY`]).
    pub gravity: f64,
    /// The vehicle (default [`TruckParameters::heavy_truck`]).
    pub truck: TruckParameters,
}

/// The derived sizes of a course.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Plan {
    samples: usize,
    substeps: usize,
    step: f64,
    lap_length: f64,
}

impl CourseSpec {
    /// A course with the default sample rate, gravity and truck.
    pub fn new(class: RoadClass, speed: f64, length: f64, seed: u64) -> Self {
        CourseSpec {
            class,
            speed,
            length,
            seed,
            sample_rate: DEFAULT_SAMPLE_RATE,
            gravity: STANDARD_GRAVITY,
            truck: TruckParameters::heavy_truck(),
        }
    }

    /// Number of samples in the generated table.
    pub fn samples_per_lap(&self) -> Result<usize, DataError> {
        Ok(self.plan(1)?.samples)
    }

    /// The road length actually driven in one lap, m (see the module docs).
    pub fn lap_length(&self) -> Result<f64, DataError> {
        Ok(self.plan(1)?.lap_length)
    }

    /// The road the truck drives over.
    pub fn road(&self) -> Result<RoadProfile, DataError> {
        let plan = self.plan(1)?;
        RoadProfile::generate(self.class, plan.lap_length, self.truck.track_width, self.seed)
    }

    /// Generates the course's motion table, see the module docs.
    pub fn generate(&self) -> Result<MotionTable, DataError> {
        Ok(self.simulate(1, 0)?.0)
    }

    fn plan(&self, substep_factor: usize) -> Result<Plan, DataError> {
        let positive = [
            ("speed", self.speed, "a positive finite speed in m/s"),
            ("length", self.length, "a positive finite length in m"),
            ("sample_rate", self.sample_rate, "a positive finite rate in Hz"),
        ];
        for (argument, value, requirement) in positive {
            if !value.is_finite() || value <= 0.0 {
                return Err(DataError::InvalidArgument { argument, value, requirement });
            }
        }
        if !self.gravity.is_finite() || self.gravity < 0.0 {
            return Err(DataError::InvalidArgument {
                argument: "gravity",
                value: self.gravity,
                requirement: "a finite number of at least 0 (m/s²)",
            });
        }
        self.truck.validate()?;
        let samples = (self.length * self.sample_rate / self.speed).round();
        if samples.is_nan() || samples < 2.0 || samples > MAX_TABLE_SAMPLES as f64 {
            // Length, speed and rate together make the sample count: name all three.
            return Err(DataError::CourseSize {
                length: self.length,
                speed: self.speed,
                sample_rate: self.sample_rate,
                samples,
                limit: if samples < 2.0 { 2.0 } else { MAX_TABLE_SAMPLES as f64 },
            });
        }
        let samples = samples as usize;
        let substeps =
            ((MIN_STEP_RATE / self.sample_rate).ceil().max(1.0) as usize).saturating_mul(substep_factor);
        let steps = samples.saturating_mul(substeps);
        if steps > MAX_STEPS_PER_LAP {
            return Err(DataError::CourseDuration { length: self.length, speed: self.speed });
        }
        Ok(Plan {
            samples,
            substeps,
            step: 1.0 / (self.sample_rate * substeps as f64),
            lap_length: samples as f64 * self.speed / self.sample_rate,
        })
    }

    /// Runs warm-up laps, one recorded lap and `extra_laps` more; returns the table, the
    /// state at the start of the recorded lap and the final state.
    fn simulate(
        &self,
        substep_factor: usize,
        extra_laps: usize,
    ) -> Result<(MotionTable, TruckState, TruckState), DataError> {
        let plan = self.plan(substep_factor)?;
        let model = TruckModel::new(self.truck.clone())?;
        let road = self.road()?;
        let steps = plan.samples * plan.substeps;
        // The road at every step and half step: grid point 2j is t_j = j h.
        let grid = 2 * steps;
        let front = road.sample_grid(grid, 0.0)?;
        let rear = road.sample_grid(grid, -self.truck.wheelbase())?;
        let speed = self.speed;
        let inputs: Vec<WheelInputs> = (0..grid)
            .map(|point| WheelInputs {
                elevation: [front.left[point], front.right[point], rear.left[point], rear.right[point]],
                rate: [
                    speed * front.left_slope[point],
                    speed * front.right_slope[point],
                    speed * rear.left_slope[point],
                    speed * rear.right_slope[point],
                ],
            })
            .collect();
        let lap_time = steps as f64 * plan.step;
        let warm_up_laps = (WARM_UP_TIME / lap_time).ceil().max(1.0) as usize;
        let mut state = TruckState::default();
        let drive_lap = |state: &mut TruckState, record: &mut dyn FnMut(usize, &TruckState)| {
            for step in 0..steps {
                record(step, state);
                let start = 2 * step;
                *state = model.step(
                    state,
                    &inputs[start],
                    &inputs[start + 1],
                    &inputs[(start + 2) % grid],
                    plan.step,
                );
            }
        };
        for _ in 0..warm_up_laps {
            drive_lap(&mut state, &mut |_, _| {});
        }
        let lap_start = state;
        let mut times = Vec::with_capacity(plan.samples);
        let mut rows: Vec<Channels> = Vec::with_capacity(plan.samples);
        drive_lap(&mut state, &mut |step, at| {
            if step % plan.substeps == 0 {
                times.push((step / plan.substeps) as f64 / self.sample_rate);
                rows.push(model.hull_channels(at, self.gravity));
            }
        });
        for _ in 0..extra_laps {
            drive_lap(&mut state, &mut |_, _| {});
        }
        Ok((MotionTable::new(times, rows)?, lap_start, state))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::mount::Mount;

    fn paper_course(seed: u64) -> CourseSpec {
        CourseSpec::new(RoadClass::E, 9.387, 300.0, seed)
    }

    #[test]
    fn lap_is_a_whole_number_of_samples_near_the_requested_length() {
        let spec = paper_course(1);
        assert_eq!(spec.samples_per_lap(), Ok(31_959));
        let lap = spec.lap_length().expect("valid");
        assert!((lap - 300.0).abs() <= 0.5 * 9.387 / 1000.0);
        let table = spec.generate().expect("valid");
        assert_eq!(table.len(), 31_959);
        assert_eq!(table.times()[1], 0.001);
        assert_eq!(table.end_time(), 31.958);
    }

    #[test]
    fn the_recorded_lap_is_periodic_so_repeating_it_is_seamless() {
        let spec = paper_course(1);
        let (_, lap_start, after_two_laps) = spec.simulate(1, 1).expect("valid");
        for dof in 0..7 {
            let scale = lap_start.velocity[dof].abs().max(1e-3);
            assert!((after_two_laps.velocity[dof] - lap_start.velocity[dof]).abs() < 1e-9 * scale);
            let scale = lap_start.displacement[dof].abs().max(1e-4);
            assert!((after_two_laps.displacement[dof] - lap_start.displacement[dof]).abs() < 1e-9 * scale);
        }
    }

    #[test]
    fn halving_the_step_changes_the_mount_load_by_less_than_a_millionth_of_g() {
        let spec = paper_course(1);
        let (coarse, ..) = spec.simulate(1, 0).expect("valid");
        let (fine, ..) = spec.simulate(2, 0).expect("valid");
        let mount = Mount::new([-2.0, -1.25, 1.25], [0.0, 0.0, 1.0]).expect("unit normal");
        let largest_difference = coarse
            .rows()
            .iter()
            .zip(fine.rows())
            .map(|(a, b)| (mount.normal_specific_force(a) - mount.normal_specific_force(b)).abs())
            .fold(0.0, f64::max);
        assert!(largest_difference < 1e-6 * STANDARD_GRAVITY, "{largest_difference}");
    }

    #[test]
    fn lower_sample_rates_integrate_with_substeps() {
        let mut spec = CourseSpec::new(RoadClass::D, 10.0, 100.0, 4);
        spec.sample_rate = 200.0;
        let plan = spec.plan(1).expect("valid");
        assert_eq!((plan.samples, plan.substeps), (2000, 5));
        assert_eq!(plan.step, 0.001);
        let table = spec.generate().expect("valid");
        assert_eq!(table.len(), 2000);
        assert_eq!(table.times()[1], 0.005);
    }

    #[test]
    fn invalid_specs_are_errors() {
        let mut spec = paper_course(1);
        spec.speed = 0.0;
        assert!(matches!(spec.generate(), Err(DataError::InvalidArgument { argument: "speed", .. })));
        let mut spec = paper_course(1);
        spec.length = 0.001;
        assert!(matches!(spec.generate(), Err(DataError::CourseSize { samples, .. }) if samples < 2.0));
        let mut spec = paper_course(1);
        spec.sample_rate = f64::NAN;
        assert!(spec.generate().is_err());
        let mut spec = paper_course(1);
        spec.length = 1.0e9;
        assert!(spec.generate().is_err());
        let mut spec = paper_course(1);
        spec.truck.unsprung_mass = -1.0;
        assert!(spec.generate().is_err());
    }
}
