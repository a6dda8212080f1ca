//! Hull motion inputs: the canonical motion table, readers of recorded motion, the mount
//! transform, and a synthetic durability course.
//!
//! Everything the cargo model sees of the vehicle is the prescribed hull motion of
//! docs/physics.md §1: per time sample, in hull axes (x forward, y left, z up, ISO 8855), the
//! specific force at the centre of mass `f = Cᵀ(a_cg − g)`, the angular velocity `ω` and
//! the angular acceleration `α`, interpolated linearly between samples.
//!
//! The pipeline, by file:
//!
//! - `table.rs`: [`MotionTable`] (times + rows of nine channels, cursor lookup, repeat,
//!   window, scale) and [`Motion`] (stationary or a table).
//! - `reader.rs` with `canonical.rs`, `imu.rs`, `kinematics.rs`: [`read_motion`] turns CSV
//!   text in one of three [`Layout`]s into a table, with [`ReadOptions`]; `columns.rs`
//!   parses the CSV cells (with exact line numbers); `derivative.rs` derives `α` from `ω`;
//!   `spikes.rs` warns about isolated spikes.
//! - `writer.rs`: [`write_canonical`] writes a table back as canonical CSV (round-trips
//!   bit for bit).
//! - `mount.rs`: reference functions for the specific force at a mount, its normal
//!   component `s` and the centripetal factor `W²`.
//! - `road.rs`, `vehicle.rs`, `course.rs`: an ISO 8608 road with two coherent wheel
//!   tracks, a seven-degree-of-freedom heavy truck driven over it, and [`CourseSpec`],
//!   which makes the seed paper's scenario runnable without recorded data.
//! - `portable_math.rs`, `fft.rs`: platform-independent elementary functions and Fourier
//!   transforms, so a course is bit-identical across platforms for a given seed.
//! - `error.rs`: [`DataError`], the one error type, with all message text.
//!
//! Architecture invariants: the module does no file or terminal IO (inputs are `impl Read`
//! and slices, outputs are values and `impl Write`); no function panics on user data or
//! parameters, every failure is a [`DataError`]; the same input gives bit-identical output.

pub mod canonical;
mod columns;
pub mod course;
pub mod derivative;
pub mod error;
mod fft;
pub mod imu;
pub mod kinematics;
pub mod mount;
mod portable_math;
pub mod reader;
pub mod road;
pub mod spikes;
pub mod table;
pub mod vehicle;
pub mod writer;

pub use canonical::{CanonicalLayout, TIME_COLUMN};
pub use course::CourseSpec;
pub use derivative::differentiate;
pub use error::DataError;
pub use imu::ImuLayout;
pub use kinematics::{KinematicsLayout, inertial_to_hull};
pub use mount::{
    Mount, centripetal_factor, cross, dot, normal_specific_force, normalise, specific_force_at_point,
};
pub use reader::{ColumnSpec, Layout, MotionRead, ReadOptions, read_motion, read_motion_bytes};
pub use road::{
    HIGHEST_SPATIAL_FREQUENCY, LOWEST_SPATIAL_FREQUENCY, REFERENCE_SPATIAL_FREQUENCY, RoadClass, RoadProfile,
    TrackSamples, displacement_psd, track_coherency,
};
pub use spikes::{DEFAULT_SPIKE_THRESHOLD, Spike, SpikeWarning, find_spikes, robust_difference_sigma};
pub use table::{
    ANGULAR_ACCELERATION, ANGULAR_VELOCITY, CHANNEL_COUNT, CHANNEL_NAMES, Channels, MAX_TABLE_SAMPLES,
    Motion, MotionTable, SPECIFIC_FORCE, STANDARD_GRAVITY,
};
pub use vehicle::{TruckModel, TruckParameters, TruckState, WheelInputs};
pub use writer::{write_canonical, write_rpc3};
