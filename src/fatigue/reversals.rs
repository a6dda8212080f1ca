//! Reversal (turning point) extraction, in one streaming pass.
//!
//! A reversal is a sample at which the signal changes direction. The rules follow the
//! Python `rainflow` package (iamlikeme/rainflow, `reversals`), which the rainflow
//! counter of this module reproduces cycle for cycle:
//!
//! - the first sample and the last sample of a history count as reversals;
//! - plateaus (equal consecutive values) collapse to one point; an interior reversal on a
//!   plateau carries the index of the plateau's *last* sample (as the package does);
//! - two deliberate differences from the package, both in degenerate histories: a
//!   two-sample history `[a, b]` with `a ≠ b` gives two reversals (the package gives only
//!   the first, so no half cycle), and a constant history gives one reversal (the package
//!   gives its first and last sample, so a half cycle of range 0).
//!
//! An optional hysteresis gate (threshold `h > 0`) drops every excursion smaller than
//! `h`: a candidate extreme is confirmed as a reversal only once the signal has moved back
//! from it by at least `h`. This is the classic peak–valley filter with hysteresis, and
//! on fatpack's racetrack test series it keeps exactly the reversals fatpack's racetrack
//! filter keeps. Under the gate the first sample counts as a reversal, and the last only
//! when it is the signal's running extreme: an end that turns back by less than the gate,
//! or a history that never moves by the gate, is an excursion smaller than it, dropped
//! whatever the gate's size.
//!
//! This file does not count cycles (see `rainflow.rs`) and does not discretise values
//! into classes (fatpack's `k` load classes): values are kept exactly as given.

use super::error::{FatigueError, FatigueParameter};

/// Samples per chunk of `push_slice_in_chunks` (the reversal buffer stays in the L1
/// cache).
const CHUNK: usize = 2048;

/// A reversal: a turning point of a signal, with its sample index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reversal {
    /// The signal's value at the reversal.
    pub value: f64,
    /// Index of the sample in the original signal.
    pub index: usize,
}

/// Which way the signal went last, as far as the extractor has decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Direction {
    /// No movement yet (or, with a gate, none of at least the threshold).
    Unknown,
    /// Rising.
    Up,
    /// Falling.
    Down,
}

/// A streaming reversal extractor: push samples, receive reversals through a callback.
///
/// Memory is constant. Call [`ReversalExtractor::finish`] after the last sample to
/// receive the final reversal (the last sample counts as one).
#[derive(Clone, Debug)]
pub struct ReversalExtractor {
    /// The hysteresis gate; 0 means every direction change is a reversal.
    threshold: f64,
    /// Whether any sample has been pushed.
    started: bool,
    /// Value of the first sample (the first reversal).
    first_value: f64,
    /// The point that may become the next reversal: without a gate the latest distinct
    /// sample, with a gate the extreme reached since the last reversal.
    candidate: Reversal,
    /// The latest sample pushed (the last point of the history, for `finish`).
    latest: Reversal,
    /// Without a gate: the last nonzero difference between distinct samples (0 before
    /// the signal first moves). Its sign is the direction.
    slope: f64,
    /// With a gate: the direction of the excursion being followed.
    direction: Direction,
}

impl ReversalExtractor {
    /// An extractor with hysteresis `threshold` (0 for none), in the signal's units.
    ///
    /// Errors if the threshold is negative or not finite.
    pub fn new(threshold: f64) -> Result<Self, FatigueError> {
        if !(threshold.is_finite() && threshold >= 0.0) {
            return Err(FatigueError::InvalidParameter {
                parameter: FatigueParameter::HysteresisThreshold,
                value: threshold,
            });
        }
        let origin = Reversal { value: 0.0, index: 0 };
        Ok(ReversalExtractor {
            threshold,
            started: false,
            first_value: 0.0,
            candidate: origin,
            latest: origin,
            slope: 0.0,
            direction: Direction::Unknown,
        })
    }

    /// Pushes the sample `value` with index `index` in the original signal; calls
    /// `on_reversal` for each reversal this sample confirms (at most one).
    ///
    /// Errors if the value is not finite; the extractor is then unchanged.
    #[inline]
    pub fn push(
        &mut self,
        value: f64,
        index: usize,
        on_reversal: &mut impl FnMut(Reversal),
    ) -> Result<(), FatigueError> {
        if !value.is_finite() {
            return Err(FatigueError::NonFiniteSample { index, value });
        }
        let sample = Reversal { value, index };
        if !self.started {
            self.started = true;
            self.first_value = value;
            self.candidate = sample;
            self.latest = sample;
            on_reversal(sample);
            return Ok(());
        }
        if self.threshold > 0.0 {
            self.push_gated(sample, on_reversal);
        } else {
            self.push_ungated(sample, on_reversal);
        }
        Ok(())
    }

    /// The rule without a gate: every sign change of the slope confirms the candidate.
    #[inline]
    fn push_ungated(&mut self, sample: Reversal, on_reversal: &mut impl FnMut(Reversal)) {
        if sample.value == self.candidate.value {
            // A plateau: the package reports a plateau's last index, so follow it.
            self.candidate.index = sample.index;
            return;
        }
        let difference = sample.value - self.candidate.value;
        // The first candidate (the first sample) was reported already; the slope is 0
        // until the signal first moves, so it is never reported twice.
        if self.slope * difference < 0.0 {
            on_reversal(self.candidate);
        }
        self.slope = difference;
        self.candidate = sample;
    }

    /// The rule with a gate: confirm a candidate once the signal retreats by the threshold.
    #[inline]
    fn push_gated(&mut self, sample: Reversal, on_reversal: &mut impl FnMut(Reversal)) {
        self.latest = sample;
        let value = sample.value;
        match self.direction {
            Direction::Unknown => {
                if value - self.first_value >= self.threshold {
                    self.direction = Direction::Up;
                    self.candidate = sample;
                } else if self.first_value - value >= self.threshold {
                    self.direction = Direction::Down;
                    self.candidate = sample;
                }
            }
            Direction::Up => {
                if value >= self.candidate.value {
                    self.candidate = sample;
                } else if self.candidate.value - value >= self.threshold {
                    on_reversal(self.candidate);
                    self.direction = Direction::Down;
                    self.candidate = sample;
                }
            }
            Direction::Down => {
                if value <= self.candidate.value {
                    self.candidate = sample;
                } else if value - self.candidate.value >= self.threshold {
                    on_reversal(self.candidate);
                    self.direction = Direction::Up;
                    self.candidate = sample;
                }
            }
        }
    }

    /// Pushes the samples `samples`, the first with index `first_index`, and writes the
    /// reversals they confirm to the front of `out`; returns how many it wrote.
    ///
    /// Invariant for callers: `out` is longer than `samples` (each sample confirms at
    /// most one reversal). On a non-finite sample, the samples before it are pushed and
    /// their reversals written, and the error is returned beside the count.
    pub(crate) fn extract_into(
        &mut self,
        samples: &[f64],
        first_index: usize,
        out: &mut [Reversal],
    ) -> (usize, Result<(), FatigueError>) {
        debug_assert!(out.len() > samples.len());
        // Check finiteness in one pass without early exit (so it vectorises), and find
        // the offending sample only if there is one; the hot loop need not check.
        let any_non_finite = samples.iter().fold(false, |any, x| any | !x.is_finite());
        let first_non_finite =
            if any_non_finite { samples.iter().position(|x| !x.is_finite()) } else { None };
        let (valid, outcome) = match first_non_finite {
            Some(position) => (
                &samples[..position],
                Err(FatigueError::NonFiniteSample {
                    index: first_index + position,
                    value: samples[position],
                }),
            ),
            None => (samples, Ok(())),
        };
        let mut written = 0;
        let mut rest = valid;
        let mut index = first_index;
        if !self.started || self.threshold > 0.0 {
            // The first sample, or the gated rule: one sample at a time.
            let mut sink = |reversal: Reversal| {
                out[written] = reversal;
                written += 1;
            };
            let count = if self.threshold > 0.0 { rest.len() } else { rest.len().min(1) };
            for &value in &rest[..count] {
                // Invariant: the value is finite (checked above), so this cannot fail.
                let _ = self.push(value, index, &mut sink);
                index += 1;
            }
            rest = &rest[count..];
        }
        // The ungated rule without branches on the data: every candidate is written, and
        // the count advances only where the slope changes sign.
        let mut candidate = self.candidate;
        let mut slope = self.slope;
        for &value in rest {
            if value == candidate.value {
                candidate.index = index;
            } else {
                let difference = value - candidate.value;
                out[written] = candidate;
                written += usize::from(slope * difference < 0.0);
                slope = difference;
                candidate = Reversal { value, index };
            }
            index += 1;
        }
        if !rest.is_empty() {
            self.candidate = candidate;
            self.slope = slope;
        }
        (written, outcome)
    }

    /// Pushes all of `samples`, the first with index `first_index`, a chunk at a time,
    /// calling `on_reversals` with each chunk's confirmed reversals (`buffer` is scratch
    /// space, kept by the caller between calls). Stops at the first non-finite sample,
    /// after the reversals of the samples before it.
    pub(crate) fn push_slice_in_chunks(
        &mut self,
        samples: &[f64],
        first_index: usize,
        buffer: &mut Vec<Reversal>,
        on_reversals: &mut impl FnMut(&[Reversal]),
    ) -> Result<(), FatigueError> {
        buffer.resize(CHUNK + 1, Reversal { value: 0.0, index: 0 });
        let mut index = first_index;
        for chunk in samples.chunks(CHUNK) {
            let (written, outcome) = self.extract_into(chunk, index, buffer);
            on_reversals(&buffer[..written]);
            outcome?;
            index += chunk.len();
        }
        Ok(())
    }

    /// Ends the history: reports the last reversal(s) still pending and resets the
    /// extractor to its initial state (same threshold).
    pub fn finish(&mut self, on_reversal: &mut impl FnMut(Reversal)) {
        if self.started {
            if self.threshold > 0.0 {
                // The running extreme is at least the gate away from the reversal before
                // it; the last sample, if it has turned back from it by less than the
                // gate (else the extreme would be confirmed already), is an excursion
                // smaller than the gate, and so is a whole history that never moved by it.
                if self.direction != Direction::Unknown {
                    on_reversal(self.candidate);
                }
            } else if self.slope != 0.0 {
                on_reversal(self.candidate);
            }
        }
        let threshold = self.threshold;
        // Invariant: the threshold was validated by `new`, so this cannot fail.
        *self = ReversalExtractor::new(threshold).expect("threshold validated in new");
    }
}

/// All reversals of `signal`, with hysteresis `threshold` (0 for none).
///
/// Errors on a non-finite sample or an invalid threshold.
pub fn reversals(signal: &[f64], threshold: f64) -> Result<Vec<Reversal>, FatigueError> {
    let mut extractor = ReversalExtractor::new(threshold)?;
    let mut out = Vec::new();
    let mut sink = |reversal: Reversal| out.push(reversal);
    for (index, &value) in signal.iter().enumerate() {
        extractor.push(value, index, &mut sink)?;
    }
    extractor.finish(&mut sink);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values_and_indices(signal: &[f64], threshold: f64) -> (Vec<f64>, Vec<usize>) {
        let found = reversals(signal, threshold).unwrap();
        (found.iter().map(|r| r.value).collect(), found.iter().map(|r| r.index).collect())
    }

    #[test]
    fn small_series_follow_the_package_except_the_two_sample_case() {
        // iamlikeme/rainflow tests/test_rainflow.py, test_reversals_small_series:
        // [] -> [], [1] -> [(0, 1)] here (the package gives [] for one sample because it
        // needs two to start), [1, 2, 3] -> [(0, 1), (2, 3)].
        assert_eq!(values_and_indices(&[], 0.0), (vec![], vec![]));
        assert_eq!(values_and_indices(&[1.0], 0.0), (vec![1.0], vec![0]));
        assert_eq!(values_and_indices(&[1.0, 2.0, 3.0], 0.0), (vec![1.0, 3.0], vec![0, 2]));
        // Deliberate difference: the package gives only (0, 1) for [1, 2].
        assert_eq!(values_and_indices(&[1.0, 2.0], 0.0), (vec![1.0, 2.0], vec![0, 1]));
    }

    #[test]
    fn plateaus_collapse_and_report_their_last_index() {
        let (values, indices) = values_and_indices(&[0.0, 0.0, 1.0, 1.0, 1.0, -1.0, -1.0, 2.0, 2.0], 0.0);
        assert_eq!(values, vec![0.0, 1.0, -1.0, 2.0]);
        assert_eq!(indices, vec![0, 4, 6, 8]);
    }

    #[test]
    fn a_constant_signal_has_one_reversal() {
        assert_eq!(values_and_indices(&[3.0, 3.0, 3.0], 0.0), (vec![3.0], vec![0]));
    }

    #[test]
    fn the_astm_history_is_all_reversals() {
        let signal = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
        let (values, indices) = values_and_indices(&signal, 0.0);
        assert_eq!(values, signal.to_vec());
        assert_eq!(indices, (0..9).collect::<Vec<_>>());
    }

    #[test]
    fn fatpack_racetrack_series_with_a_gate_of_two() {
        // Gunnstein/fatpack fatpack/test.py, TestRaceTrackFilter: the data series filtered
        // with racetrack width h = 2 keeps these reversals; the hysteresis gate with
        // threshold 2 keeps the same ones.
        let series = [
            4.2, 7.3, 2.0, 9.8, 9.6, 10.3, 5.2, 8.5, 3.0, 4.4, 2.2, 2.4, 2.2, 12.0, 5.5, 11.1, 1.0, 4.3, 3.5,
            9.5, 6.0, 12.0, 3.9, 8.3, 1.2, 8.6, 3.9, 6.2,
        ];
        let expected = [
            4.2, 7.3, 2.0, 10.3, 5.2, 8.5, 2.2, 12.0, 5.5, 11.1, 1.0, 9.5, 6.0, 12.0, 3.9, 8.3, 1.2, 8.6,
            3.9, 6.2,
        ];
        let (values, _) = values_and_indices(&series, 2.0);
        assert_eq!(values, expected.to_vec());
    }

    #[test]
    fn the_gate_drops_every_excursion_smaller_than_it_the_last_one_too() {
        // The end turns back from -1 by 0.2 only: an excursion below the gate of 1.
        let signal = [0.0, 0.5, 0.2, 3.0, 2.5, 2.9, -1.0, -0.8];
        let (values, indices) = values_and_indices(&signal, 1.0);
        assert_eq!(values, vec![0.0, 3.0, -1.0]);
        assert_eq!(indices, vec![0, 3, 6]);
        // An end that is the running extreme stays.
        let (values, _) = values_and_indices(&[0.0, 3.0, -1.0, 2.0], 1.0);
        assert_eq!(values, vec![0.0, 3.0, -1.0, 2.0]);
        // A history that never moves by the gate has no excursion: its first point only,
        // so no cycle, whatever the gate's size.
        let (values, _) = values_and_indices(&[0.0, 0.3, -0.2, 0.1], 1.0);
        assert_eq!(values, vec![0.0]);
        let (values, _) = values_and_indices(&[0.0, 13.0, 2.0, 16.0], 1e6);
        assert_eq!(values, vec![0.0]);
    }

    #[test]
    fn rejects_non_finite_samples_and_bad_thresholds() {
        match reversals(&[0.0, 1.0, f64::NAN], 0.0) {
            Err(FatigueError::NonFiniteSample { index, value }) => {
                assert_eq!(index, 2);
                assert!(value.is_nan());
            }
            other => panic!("expected a non-finite sample error, got {other:?}"),
        }
        assert_eq!(reversals(&[0.0, f64::INFINITY], 0.0).unwrap_err().code(), "fatigue-non-finite-sample");
        assert!(ReversalExtractor::new(-1.0).is_err());
        assert!(ReversalExtractor::new(f64::NAN).is_err());
    }
}
