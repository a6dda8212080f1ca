//! The canonical hull motion: a table of samples, interpolated linearly, and its transforms.
//!
//! A [`MotionTable`] holds strictly increasing times and, per time, one row of the nine
//! canonical channels in hull axes (x forward, y left, z up, ISO 8855), in this order:
//!
//! | index | channel | meaning | unit |
//! |---|---|---|---|
//! | 0–2 | `fx fy fz` | specific force at the centre of mass, `f = Cᵀ(a_cg − g)` | m/s² |
//! | 3–5 | `wx wy wz` | angular velocity ω | rad/s |
//! | 6–8 | `alpha_x alpha_y alpha_z` | angular acceleration α | rad/s² |
//!
//! At rest `f = (0, 0, +g)`. Rows are stored row-major so one lookup yields all channels.
//! Between samples every channel is interpolated linearly (docs/physics.md §1), so every sample
//! time is a breakpoint the integrator must land on ([`MotionTable::breakpoints`]).
//!
//! Outside its time range a table is clamped: before the first sample it returns the
//! first row, after the last sample the last row. A NaN time returns the first row.
//!
//! Transforms return new tables and never modify the receiver:
//!
//! - [`MotionTable::repeat`]`(n)`: the record played `n` times back to back. Copy `k`
//!   (0-based) is shifted by `k · P` with the period `P = duration + h_last`, where
//!   `h_last` is the spacing of the last two samples. So no sample is dropped or altered,
//!   the join between copies is one extra interval of length `h_last` across which the
//!   channels go linearly from the last row to the first row, and the times stay strictly
//!   increasing. A record whose sample after the last would equal its first sample (a
//!   periodic record, such as a generated course lap) repeats without any seam: the
//!   repeated table is exactly the periodic signal.
//! - [`MotionTable::window`]`(from, to)`: the motion on `[from, to]`, keeping the original
//!   time stamps; the end rows are interpolated where `from` or `to` fall between samples.
//!   A window not inside the table's range is an error.
//! - [`MotionTable::scale`]`(k)`: scales the course severity. The dynamic part of the
//!   specific force is scaled about the record's time-averaged specific force, which for a
//!   vehicle driving a level course is gravity as the hull sees it (it also absorbs a
//!   tilted or biased accelerometer):
//!   `f' = f̄ + k (f − f̄)`, `ω' = k ω`, `α' = k α`, with `f̄` the trapezoidal time mean of
//!   `f`. For a linear vehicle on a road, scaling the road's amplitude by `k` scales heave
//!   acceleration, attitude angles and rates by `k`, and so (to first order in the angles)
//!   exactly this. A sustained manoeuvre (a long turn) is part of `f̄` and is not scaled.
//!
//! This file does not read files, differentiate signals or know about mounts.

use super::error::DataError;

/// Number of canonical channels per sample.
pub const CHANNEL_COUNT: usize = 9;

/// One sample of the canonical channels, see the module documentation for the order.
pub type Channels = [f64; CHANNEL_COUNT];

/// Canonical channel names, in storage order; also the canonical CSV column names.
pub const CHANNEL_NAMES: [&str; CHANNEL_COUNT] =
    ["fx", "fy", "fz", "wx", "wy", "wz", "alpha_x", "alpha_y", "alpha_z"];

/// Index of `fx`; `fy` and `fz` follow.
pub const SPECIFIC_FORCE: usize = 0;
/// Index of `wx`; `wy` and `wz` follow.
pub const ANGULAR_VELOCITY: usize = 3;
/// Index of `alpha_x`; `alpha_y` and `alpha_z` follow.
pub const ANGULAR_ACCELERATION: usize = 6;

/// Standard gravity g_n, m/s² (CGPM 1901), the default wherever gravity must be assumed.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// Largest number of samples a table may hold (2²⁵ ≈ 33.5 million, 2.7 GB of rows,
/// 9.3 hours at 1 kHz). Transforms that would exceed it return an error instead of
/// exhausting memory. The paper's 2682 laps of 300 m (85.7 million samples at 1 kHz) are
/// deliberately beyond it: simulate one lap, or a few until the cargo's state settles,
/// and scale the damage.
pub const MAX_TABLE_SAMPLES: usize = 1 << 25;

/// Forward cursor steps tried before an interpolation lookup falls back to binary search.
const CURSOR_LINEAR_STEPS: usize = 8;

/// Where a time falls in a table.
enum Place {
    /// At or before the first sample (or NaN).
    Before,
    /// At or after the last sample.
    After,
    /// Inside this segment.
    In(usize),
}

/// A prescribed hull motion sampled at strictly increasing times, see the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionTable {
    times: Vec<f64>,
    rows: Vec<Channels>,
    /// Per segment `i`, the rate of change of every channel, `(rows[i+1] − rows[i]) /
    /// (times[i+1] − times[i])`: computed once, so an interpolation (a few hundred thousand
    /// per run) is a multiply-add per channel and no division.
    slopes: Vec<Channels>,
}

impl MotionTable {
    /// Builds a table, checking that there are at least two samples, as many rows as
    /// times, all values finite and the times strictly increasing.
    pub fn new(times: Vec<f64>, rows: Vec<Channels>) -> Result<Self, DataError> {
        if times.len() != rows.len() {
            return Err(DataError::TableShape { times: times.len(), rows: rows.len() });
        }
        if times.len() < 2 {
            return Err(DataError::TableTooShort { samples: times.len() });
        }
        if times.len() > MAX_TABLE_SAMPLES {
            return Err(DataError::TableTooLarge { samples: times.len() as u128, limit: MAX_TABLE_SAMPLES });
        }
        for (index, (time, row)) in times.iter().zip(&rows).enumerate() {
            if !time.is_finite() {
                return Err(DataError::TableNotFinite { index, channel: "t" });
            }
            if let Some(channel) = row.iter().position(|value| !value.is_finite()) {
                return Err(DataError::TableNotFinite { index, channel: CHANNEL_NAMES[channel] });
            }
            if index > 0 && times[index - 1] >= *time {
                return Err(DataError::TableTimeNotIncreasing {
                    index,
                    previous: times[index - 1],
                    value: *time,
                });
            }
        }
        let slopes = times
            .windows(2)
            .zip(rows.windows(2))
            .map(|(t, r)| {
                let dt = t[1] - t[0];
                std::array::from_fn(|c| (r[1][c] - r[0][c]) / dt)
            })
            .collect();
        Ok(MotionTable { times, rows, slopes })
    }

    /// The sample times, s, strictly increasing.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The sample rows, one per time.
    pub fn rows(&self) -> &[Channels] {
        &self.rows
    }

    /// Number of samples (at least two).
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Always `false`: a table has at least two samples. Present for API symmetry.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Time of the first sample, s.
    pub fn start_time(&self) -> f64 {
        self.times[0]
    }

    /// Time of the last sample, s.
    pub fn end_time(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// Time from the first to the last sample, s.
    pub fn duration(&self) -> f64 {
        self.end_time() - self.start_time()
    }

    /// The times the integrator must land on: every sample time, because the channels
    /// have a kink there.
    pub fn breakpoints(&self) -> &[f64] {
        &self.times
    }

    /// The channels at time `t`, interpolated linearly; clamped to the first row before
    /// the first sample (and for NaN) and to the last row after the last sample.
    ///
    /// `cursor` remembers the segment of the previous call. Start it at 0; for times that
    /// increase from call to call a lookup costs O(1) amortised, and any time is still
    /// answered correctly (a far jump falls back to binary search).
    pub fn at(&self, t: f64, cursor: &mut usize) -> Channels {
        match self.place(t, cursor) {
            Place::Before => self.rows[0],
            Place::After => self.rows[self.times.len() - 1],
            Place::In(segment) => self.interpolate_in_segment(segment, t),
        }
    }

    /// The rate of change of the channels at time `t`: the slope of the segment holding `t`
    /// (the later one at a sample time), zero before the first and after the last sample,
    /// where the channels are held. `cursor` as for [`MotionTable::at`].
    pub fn slope_at(&self, t: f64, cursor: &mut usize) -> Channels {
        match self.place(t, cursor) {
            Place::In(segment) => self.slopes[segment],
            Place::Before | Place::After => [0.0; 9],
        }
    }

    /// Where `t` falls, moving `cursor` to its segment.
    #[inline]
    fn place(&self, t: f64, cursor: &mut usize) -> Place {
        let last = self.times.len() - 1;
        // NaN gets the first row too.
        if t.is_nan() || t <= self.times[0] {
            *cursor = 0;
            return Place::Before;
        }
        if t >= self.times[last] {
            *cursor = last - 1;
            return Place::After;
        }
        // Here times[0] < t < times[last], so a segment i with
        // times[i] <= t < times[i + 1] exists and i + 1 <= last.
        let mut segment = (*cursor).min(last - 1);
        if self.times[segment] > t {
            segment = if segment > 0 && self.times[segment - 1] <= t { segment - 1 } else { self.locate(t) };
        } else if self.times[segment + 1] <= t {
            let mut steps = 0;
            loop {
                segment += 1;
                steps += 1;
                if self.times[segment + 1] > t {
                    break;
                }
                if steps == CURSOR_LINEAR_STEPS {
                    segment = self.locate(t);
                    break;
                }
            }
        }
        *cursor = segment;
        Place::In(segment)
    }

    /// The segment containing `t`, for `times[0] < t < times[last]`.
    fn locate(&self, t: f64) -> usize {
        self.times.partition_point(|&time| time <= t) - 1
    }

    #[inline]
    fn interpolate_in_segment(&self, segment: usize, t: f64) -> Channels {
        let elapsed = t - self.times[segment];
        let before = &self.rows[segment];
        let slope = &self.slopes[segment];
        std::array::from_fn(|c| before[c] + elapsed * slope[c])
    }

    /// The record played `count` times back to back (see the module docs for the join).
    /// `count` must be at least 1 and the result at most [`MAX_TABLE_SAMPLES`] samples.
    pub fn repeat(&self, count: usize) -> Result<Self, DataError> {
        if count == 0 {
            return Err(DataError::InvalidArgument {
                argument: "repeat",
                value: 0.0,
                requirement: "at least 1",
            });
        }
        let samples = self.times.len() as u128 * count as u128;
        if samples > MAX_TABLE_SAMPLES as u128 {
            return Err(DataError::TableTooLarge { samples, limit: MAX_TABLE_SAMPLES });
        }
        let last = self.times.len() - 1;
        let period = self.duration() + (self.times[last] - self.times[last - 1]);
        let mut times = Vec::with_capacity(samples as usize);
        let mut rows = Vec::with_capacity(samples as usize);
        for copy in 0..count {
            let offset = copy as f64 * period;
            times.extend(self.times.iter().map(|time| time + offset));
            rows.extend_from_slice(&self.rows);
        }
        // Validation catches the one way this can fail: times so large that adding the
        // offset rounds two samples onto the same value.
        MotionTable::new(times, rows)
    }

    /// The motion on `[from, to]` with the original time stamps, end rows interpolated
    /// where needed. Requires finite `from < to` inside `[start_time, end_time]`.
    pub fn window(&self, from: f64, to: f64) -> Result<Self, DataError> {
        if !from.is_finite() {
            return Err(DataError::InvalidArgument {
                argument: "from",
                value: from,
                requirement: "a finite time",
            });
        }
        if !to.is_finite() || to <= from {
            return Err(DataError::InvalidArgument {
                argument: "to",
                value: to,
                requirement: "a finite time after `from`",
            });
        }
        if from < self.start_time() || to > self.end_time() {
            return Err(DataError::WindowOutsideTable {
                from,
                to,
                start: self.start_time(),
                end: self.end_time(),
            });
        }
        let first_inside = self.times.partition_point(|&time| time <= from);
        let first_after = self.times.partition_point(|&time| time < to);
        let mut cursor = 0;
        let mut times = Vec::with_capacity(first_after.saturating_sub(first_inside) + 2);
        let mut rows = Vec::with_capacity(times.capacity());
        times.push(from);
        rows.push(self.at(from, &mut cursor));
        times.extend_from_slice(&self.times[first_inside..first_after]);
        rows.extend_from_slice(&self.rows[first_inside..first_after]);
        times.push(to);
        rows.push(self.at(to, &mut cursor));
        MotionTable::new(times, rows)
    }

    /// The time-averaged specific force `f̄` (trapezoidal rule, consistent with linear
    /// interpolation), m/s².
    pub fn mean_specific_force(&self) -> [f64; 3] {
        let mut integral = [0.0; 3];
        for segment in 0..self.times.len() - 1 {
            let width = self.times[segment + 1] - self.times[segment];
            for (axis, total) in integral.iter_mut().enumerate() {
                let channel = SPECIFIC_FORCE + axis;
                *total += 0.5 * width * (self.rows[segment][channel] + self.rows[segment + 1][channel]);
            }
        }
        let duration = self.duration();
        integral.map(|total| total / duration)
    }

    /// The course severity scaled by `factor` (finite, ≥ 0): `f' = f̄ + k (f − f̄)`,
    /// `ω' = k ω`, `α' = k α`, see the module docs.
    pub fn scale(&self, factor: f64) -> Result<Self, DataError> {
        if !factor.is_finite() || factor < 0.0 {
            return Err(DataError::InvalidArgument {
                argument: "scale",
                value: factor,
                requirement: "a finite number of at least 0",
            });
        }
        let mean = self.mean_specific_force();
        let rows = self
            .rows
            .iter()
            .map(|row| {
                std::array::from_fn(|channel| {
                    if channel < SPECIFIC_FORCE + 3 {
                        let mean = mean[channel - SPECIFIC_FORCE];
                        mean + factor * (row[channel] - mean)
                    } else {
                        factor * row[channel]
                    }
                })
            })
            .collect();
        MotionTable::new(self.times.clone(), rows)
    }

    /// The same motion with every time shifted by `offset` seconds (for example
    /// `-start_time()` to start at zero).
    pub fn shifted(&self, offset: f64) -> Result<Self, DataError> {
        if !offset.is_finite() {
            return Err(DataError::InvalidArgument {
                argument: "offset",
                value: offset,
                requirement: "a finite time",
            });
        }
        let times = self.times.iter().map(|time| time + offset).collect();
        MotionTable::new(times, self.rows.clone())
    }
}

/// A hull motion: at rest, or prescribed by a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// The hull at rest: `f = (0, 0, g)`, `ω = α = 0`, no breakpoints, no end.
    Stationary {
        /// Gravitational acceleration, m/s².
        g: f64,
    },
    /// The hull follows a table.
    Table(MotionTable),
}

impl Motion {
    /// The channels at time `t` (see [`MotionTable::at`] for the cursor and clamping).
    pub fn at(&self, t: f64, cursor: &mut usize) -> Channels {
        match self {
            Motion::Stationary { g } => [0.0, 0.0, *g, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            Motion::Table(table) => table.at(t, cursor),
        }
    }

    /// The rate of change of the channels at `t` (zero for a stationary hull; see
    /// [`MotionTable::slope_at`]).
    pub fn slope_at(&self, t: f64, cursor: &mut usize) -> Channels {
        match self {
            Motion::Stationary { .. } => [0.0; 9],
            Motion::Table(table) => table.slope_at(t, cursor),
        }
    }

    /// The times the integrator must land on (none for a stationary hull).
    pub fn breakpoints(&self) -> &[f64] {
        match self {
            Motion::Stationary { .. } => &[],
            Motion::Table(table) => table.breakpoints(),
        }
    }

    /// Duration of the prescribed motion, s; `None` for a stationary hull, which has no end.
    pub fn duration(&self) -> Option<f64> {
        match self {
            Motion::Stationary { .. } => None,
            Motion::Table(table) => Some(table.duration()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A table whose channel c at time t is `c + 1 + t * (c + 1)` at uneven times.
    fn ramp_table() -> MotionTable {
        let times = vec![0.0, 0.5, 1.25, 2.0, 3.0];
        let rows = times.iter().map(|&t| std::array::from_fn(|c| (c + 1) as f64 * (1.0 + t))).collect();
        MotionTable::new(times, rows).expect("valid by construction")
    }

    #[test]
    fn construction_rejects_each_kind_of_bad_table() {
        let row = [0.0; CHANNEL_COUNT];
        assert_eq!(
            MotionTable::new(vec![0.0, 1.0], vec![row]),
            Err(DataError::TableShape { times: 2, rows: 1 })
        );
        assert_eq!(MotionTable::new(vec![0.0], vec![row]), Err(DataError::TableTooShort { samples: 1 }));
        assert_eq!(
            MotionTable::new(vec![0.0, 1.0, 1.0], vec![row; 3]),
            Err(DataError::TableTimeNotIncreasing { index: 2, previous: 1.0, value: 1.0 })
        );
        let mut bad = row;
        bad[7] = f64::NAN;
        assert_eq!(
            MotionTable::new(vec![0.0, 1.0], vec![row, bad]),
            Err(DataError::TableNotFinite { index: 1, channel: "alpha_y" })
        );
        assert_eq!(
            MotionTable::new(vec![0.0, f64::INFINITY], vec![row; 2]),
            Err(DataError::TableNotFinite { index: 1, channel: "t" })
        );
    }

    #[test]
    fn interpolation_is_exact_for_a_linear_signal_and_clamps_outside() {
        let table = ramp_table();
        let mut cursor = 0;
        for step in 0..=300 {
            let t = step as f64 * 0.01;
            let row = table.at(t, &mut cursor);
            for (c, value) in row.iter().enumerate() {
                let expected = (c + 1) as f64 * (1.0 + t);
                assert!((value - expected).abs() < 1e-12, "t={t} c={c}");
            }
        }
        assert_eq!(table.at(-5.0, &mut cursor), table.rows()[0]);
        assert_eq!(table.at(99.0, &mut cursor), table.rows()[4]);
        assert_eq!(table.at(f64::NAN, &mut cursor), table.rows()[0]);
        // Sample times return the stored rows bit for bit.
        for (time, row) in table.times().iter().zip(table.rows()) {
            assert_eq!(table.at(*time, &mut cursor), *row);
        }
    }

    proptest! {
        #[test]
        fn cursor_answers_equal_a_fresh_lookup_in_any_order(
            times in proptest::collection::vec(-1.0_f64..4.0, 1..60)
        ) {
            let table = ramp_table();
            let mut cursor = 0;
            for t in times {
                let mut fresh = 0;
                prop_assert_eq!(table.at(t, &mut cursor), table.at(t, &mut fresh));
            }
        }
    }

    #[test]
    fn repeat_keeps_rows_shifts_copies_by_duration_plus_last_spacing() {
        let table = ramp_table();
        let repeated = table.repeat(3).expect("small");
        assert_eq!(repeated.len(), 15);
        let period = 3.0 + 1.0;
        for copy in 0..3 {
            for sample in 0..5 {
                let index = copy * 5 + sample;
                assert_eq!(repeated.rows()[index], table.rows()[sample]);
                assert_eq!(repeated.times()[index], table.times()[sample] + copy as f64 * period);
            }
        }
        assert!(repeated.times().windows(2).all(|pair| pair[0] < pair[1]));
        assert_eq!(repeated.duration(), 3.0 * period - 1.0);
    }

    #[test]
    fn repeat_is_continuous_across_the_join() {
        let table = ramp_table();
        let repeated = table.repeat(2).expect("small");
        let mut cursor = 0;
        // The join runs from the last row at t = 3 to the first row at t = 4.
        let join_start = 3.0;
        let join_end = 4.0;
        for step in 0..=1000 {
            let t = join_start + step as f64 * 0.001;
            let row = repeated.at(t, &mut cursor);
            let fraction = (t - join_start) / (join_end - join_start);
            for (c, value) in row.iter().enumerate() {
                let expected = table.rows()[4][c] + fraction * (table.rows()[0][c] - table.rows()[4][c]);
                assert!((value - expected).abs() < 1e-12);
            }
        }
        // Continuity: tiny steps in t give tiny steps in every channel, right up to and
        // across both ends of the join.
        let epsilon = 1e-9;
        for t in [join_start, join_end] {
            let before = repeated.at(t - epsilon, &mut cursor);
            let after = repeated.at(t + epsilon, &mut cursor);
            for c in 0..CHANNEL_COUNT {
                assert!((after[c] - before[c]).abs() < 1e-7);
            }
        }
    }

    #[test]
    fn repeat_of_a_periodic_record_is_the_periodic_signal() {
        // Samples of sin(2π t) at t = 0, 0.1, …, 0.9: one period without its end point.
        let times: Vec<f64> = (0..10).map(|k| k as f64 * 0.1).collect();
        let rows: Vec<Channels> =
            times.iter().map(|&t| [(std::f64::consts::TAU * t).sin(); CHANNEL_COUNT]).collect();
        let table = MotionTable::new(times, rows).expect("valid");
        let repeated = table.repeat(4).expect("small");
        for (index, time) in repeated.times().iter().enumerate() {
            let expected = (std::f64::consts::TAU * time).sin();
            assert!((repeated.rows()[index][0] - expected).abs() < 1e-12);
            assert!((time - index as f64 * 0.1).abs() < 1e-12);
        }
    }

    #[test]
    fn repeat_rejects_zero_and_oversized_results() {
        let table = ramp_table();
        assert!(matches!(table.repeat(0), Err(DataError::InvalidArgument { .. })));
        assert!(matches!(table.repeat(usize::MAX), Err(DataError::TableTooLarge { .. })));
    }

    #[test]
    fn window_interpolates_its_end_rows_and_keeps_inner_samples() {
        let table = ramp_table();
        let window = table.window(0.25, 2.5).expect("inside");
        assert_eq!(window.times(), &[0.25, 0.5, 1.25, 2.0, 2.5]);
        for (time, row) in window.times().iter().zip(window.rows()) {
            for (c, value) in row.iter().enumerate() {
                assert!((value - (c + 1) as f64 * (1.0 + time)).abs() < 1e-12);
            }
        }
        // A window on sample times adds no new rows.
        let exact = table.window(0.5, 2.0).expect("inside");
        assert_eq!(exact.times(), &[0.5, 1.25, 2.0]);
        assert_eq!(exact.rows(), &table.rows()[1..4]);
        let whole = table.window(0.0, 3.0).expect("inside");
        assert_eq!(whole, table);
    }

    #[test]
    fn window_outside_the_table_is_an_error() {
        let table = ramp_table();
        assert_eq!(
            table.window(-0.1, 1.0),
            Err(DataError::WindowOutsideTable { from: -0.1, to: 1.0, start: 0.0, end: 3.0 })
        );
        assert!(matches!(table.window(1.0, 3.5), Err(DataError::WindowOutsideTable { .. })));
        assert!(matches!(table.window(2.0, 1.0), Err(DataError::InvalidArgument { argument: "to", .. })));
        assert!(matches!(
            table.window(f64::NAN, 1.0),
            Err(DataError::InvalidArgument { argument: "from", .. })
        ));
    }

    #[test]
    fn scale_scales_the_dynamic_part_about_the_mean_specific_force() {
        // fz = g + sin, fx = 0.3 (a tilt), ω = cos, over whole periods: f̄ = (0.3, 0, g).
        let g = STANDARD_GRAVITY;
        let times: Vec<f64> = (0..=100).map(|k| k as f64 * 0.01).collect();
        let rows: Vec<Channels> = times
            .iter()
            .map(|&t| {
                let wave = (std::f64::consts::TAU * t).sin();
                [0.3, 0.0, g + wave, wave, 0.0, 0.0, 2.0 * wave, 0.0, 0.0]
            })
            .collect();
        let table = MotionTable::new(times, rows).expect("valid");
        let mean = table.mean_specific_force();
        assert!((mean[0] - 0.3).abs() < 1e-12);
        assert!((mean[2] - g).abs() < 1e-12);
        let scaled = table.scale(2.0).expect("valid factor");
        for (original, row) in table.rows().iter().zip(scaled.rows()) {
            assert!((row[0] - 0.3).abs() < 1e-12, "the static tilt is not scaled");
            assert!((row[2] - (g + 2.0 * (original[2] - g))).abs() < 1e-12);
            assert_eq!(row[3], 2.0 * original[3]);
            assert_eq!(row[6], 2.0 * original[6]);
        }
        let at_rest = table.scale(0.0).expect("valid factor");
        assert!(at_rest.rows().iter().all(|row| row[3] == 0.0));
        assert!(matches!(table.scale(-1.0), Err(DataError::InvalidArgument { .. })));
        assert!(matches!(table.scale(f64::NAN), Err(DataError::InvalidArgument { .. })));
    }

    #[test]
    fn stationary_motion_is_gravity_only_and_has_no_breakpoints() {
        let motion = Motion::Stationary { g: 9.81 };
        let mut cursor = 0;
        assert_eq!(motion.at(12.0, &mut cursor), [0.0, 0.0, 9.81, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(motion.breakpoints().is_empty());
        assert_eq!(motion.duration(), None);
        let table = Motion::Table(ramp_table());
        assert_eq!(table.breakpoints().len(), 5);
        assert_eq!(table.duration(), Some(3.0));
    }

    #[test]
    fn shifted_moves_every_time() {
        let table = ramp_table();
        let shifted = table.shifted(10.0).expect("finite");
        assert_eq!(shifted.start_time(), 10.0);
        assert_eq!(shifted.rows(), table.rows());
    }
}
