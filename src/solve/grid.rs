//! The output sampling grid: the times at which the observer receives the state.
//!
//! A grid is either uniform (`start + k·step`, computed by multiplication, never by
//! accumulation, so sample times are reproducible and do not drift) or an explicit
//! sorted slice. This file deliberately does not evaluate the solution; the
//! integrator evaluates its dense output at these times.

use super::error::SolveError;

/// Times at which the observer's [`sample`](super::Observer::sample) is called.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Grid<'a> {
    /// No samples.
    Empty,
    /// `count` times `start + k·step`, `k = 0..count`.
    Uniform {
        /// First time, seconds.
        start: f64,
        /// Spacing, seconds (> 0 when `count > 1`).
        step: f64,
        /// Number of times.
        count: usize,
    },
    /// Explicit times, sorted non-decreasing.
    Times(&'a [f64]),
}

impl Grid<'_> {
    /// Number of sample times.
    pub fn len(&self) -> usize {
        match self {
            Grid::Empty => 0,
            Grid::Uniform { count, .. } => *count,
            Grid::Times(times) => times.len(),
        }
    }

    /// Whether the grid has no times.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The `index`-th time (`index < len()`; out of range gives NaN).
    #[inline]
    pub fn time(&self, index: usize) -> f64 {
        match self {
            Grid::Empty => f64::NAN,
            Grid::Uniform { start, step, .. } => start + index as f64 * step,
            Grid::Times(times) => times.get(index).copied().unwrap_or(f64::NAN),
        }
    }

    /// Check that every time is finite, sorted, and within `[t_start - slack,
    /// t_end + slack]`, with `slack = grid_slack(t_start, t_end)`.
    pub(super) fn validate(&self, t_start: f64, t_end: f64) -> Result<(), SolveError> {
        let slack = grid_slack(t_start, t_end);
        let in_span = |time: f64| time >= t_start - slack && time <= t_end + slack;
        if let Grid::Uniform { step, count, .. } = *self {
            // `start + k·step` is monotone in `k` for a finite `step >= 0`, so the two
            // ends decide; this keeps validation O(1) for long uniform grids.
            if count == 0 {
                return Ok(());
            }
            let first = self.time(0);
            if !in_span(first) {
                return Err(SolveError::InvalidGridTime { index: 0, time: first });
            }
            let last = self.time(count - 1);
            if count > 1 && !(step.is_finite() && step >= 0.0 && in_span(last)) {
                return Err(SolveError::InvalidGridTime { index: count - 1, time: last });
            }
            return Ok(());
        }
        let mut previous = f64::NEG_INFINITY;
        for index in 0..self.len() {
            let time = self.time(index);
            // A NaN fails every comparison, so it is caught by the negation.
            if !(in_span(time) && time >= previous) {
                return Err(SolveError::InvalidGridTime { index, time });
            }
            previous = time;
        }
        Ok(())
    }
}

/// How far a grid time may lie outside the time span and still be accepted: 16 units
/// in the last place of the larger end, so that `start + k·step` rounding just past
/// `t_end` is not an error. Such a time is sampled at the nearest end of the span.
pub(super) fn grid_slack(t_start: f64, t_end: f64) -> f64 {
    16.0 * f64::EPSILON * t_start.abs().max(t_end.abs()).max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_grid_is_multiplied_not_accumulated() {
        let grid = Grid::Uniform { start: 0.0, step: 0.001, count: 1501 };
        assert_eq!(grid.time(1500), 1500.0 * 0.001);
        assert_eq!(grid.validate(0.0, 1.5), Ok(()));
    }

    #[test]
    fn unsorted_and_outside_times_are_errors() {
        let times = [0.0, 0.2, 0.1];
        assert_eq!(
            Grid::Times(&times).validate(0.0, 1.0),
            Err(SolveError::InvalidGridTime { index: 2, time: 0.1 })
        );
        let times = [0.0, 1.5];
        assert_eq!(
            Grid::Times(&times).validate(0.0, 1.0),
            Err(SolveError::InvalidGridTime { index: 1, time: 1.5 })
        );
        let times = [f64::NAN];
        assert!(Grid::Times(&times).validate(0.0, 1.0).is_err());
    }
}
