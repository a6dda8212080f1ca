//! Spike detection: warnings (never errors) about isolated samples that jump away from
//! both neighbours.
//!
//! Per channel, the scale of ordinary sample-to-sample change is the robust standard
//! deviation of the first differences `d_i = x_{i+1} − x_i`:
//! `σ = 1.4826 · median(|d − m|)` with `m = median(d)` (the median absolute deviation,
//! scaled to equal the standard deviation for Gaussian data, and barely moved by a few
//! spikes). Both are estimated per block of [`SPIKE_BLOCK_LENGTH`] differences, because
//! real logs are not stationary (the BorealTC snow log idles, then drives hard; one scale
//! for the whole log flags hundreds of ordinary samples of the hard part). When more than
//! half the differences of a block are identical (a quantised or constant channel) the MAD
//! is zero; the mean absolute deviation `1.2533 · mean(|d − m|)` is used instead, and a
//! block that never changes has no spikes.
//!
//! Sample `i` is a spike when it departs from *both* neighbours by more than `threshold · σ`
//! in the *same* direction, after removing the local trend `m`: `x_i − x_{i−1} − m` and
//! `x_i − x_{i+1} + m` have the same sign and both exceed the limit (σ is the largest of the
//! sample's block and its two neighbours, so that a change of regime inside a block does
//! not flag its lively part). The first and last samples have one neighbour, so a jump
//! there cannot be told from a step: they are not tested (testing the last sample against
//! a spike just before it flagged the ordinary last sample too). A step to a new level (one
//! large difference) is not a spike, and neither is each sample of a glitch that lasts two
//! or more samples. A channel of fewer than [`MIN_SPIKE_SAMPLES`] samples (a short window)
//! has too few differences for a robust scale, and is not tested either. The default threshold of 8 is
//! far beyond Gaussian noise (a single false alarm needs a sample about 11 standard
//! deviations off its neighbours) but catches the BorealTC snow log's −88 m/s² sample.
//!
//! The differences ignore time spacing, which suits uniformly sampled logs. Cost is O(n)
//! per channel (selection per block, not sorting). This file does not name files or columns; the
//! readers attach those.

use std::fmt;

/// Threshold, in robust standard deviations, used when the caller does not choose one.
pub const DEFAULT_SPIKE_THRESHOLD: f64 = 8.0;

/// Number of first differences per block over which the robust scale is estimated
/// (2.56 s of a 100 Hz log, 0.256 s at 1 kHz).
pub const SPIKE_BLOCK_LENGTH: usize = 256;

/// The fewest samples a channel needs for spike detection: with fewer differences the robust
/// scale of a few noise samples makes ordinary samples look like spikes.
pub const MIN_SPIKE_SAMPLES: usize = 32;

/// Scale factor from the median absolute deviation to the standard deviation (Gaussian).
const MAD_TO_SIGMA: f64 = 1.482_6;
/// Scale factor from the mean absolute deviation to the standard deviation (Gaussian).
const MEAN_ABSOLUTE_TO_SIGMA: f64 = 1.253_3;

/// One isolated sample of one channel, by position in that channel's slice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spike {
    /// 0-based index of the sample.
    pub index: usize,
    /// The smaller of its two jumps, in robust standard deviations.
    pub deviation: f64,
}

/// A spike found while reading a file: where it is and how large.
#[derive(Debug, Clone, PartialEq)]
pub struct SpikeWarning {
    /// Line of the sample, as a text editor shows it (header = line 1).
    pub line: u64,
    /// Column name.
    pub column: String,
    /// 1-based column index.
    pub column_index: usize,
    /// The cell's value as written in the file (before unit factors).
    pub value: f64,
    /// The smaller of its two jumps, in robust standard deviations.
    pub deviation: f64,
}

impl fmt::Display for SpikeWarning {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            formatter,
            "line {}, column {} (`{}`): the value {} jumps {:.1} robust standard deviations \
             away from its neighbours (a spike?)",
            self.line, self.column_index, self.column, self.value, self.deviation
        )
    }
}

/// The robust standard deviation of the first differences of `values`, see the module
/// docs; 0 for a channel that never changes or has fewer than two samples.
pub fn robust_difference_sigma(values: &[f64]) -> f64 {
    if values.len() < 2 {
        return 0.0;
    }
    let mut differences: Vec<f64> = values.windows(2).map(|pair| pair[1] - pair[0]).collect();
    let centre = median_in_place(&mut differences);
    robust_sigma_about(&mut differences, centre)
}

/// The robust standard deviation of a set of differences about their median `centre`
/// (overwrites them with absolute deviations).
fn robust_sigma_about(differences: &mut [f64], centre: f64) -> f64 {
    if differences.is_empty() {
        return 0.0;
    }
    for difference in differences.iter_mut() {
        *difference = (*difference - centre).abs();
    }
    let mad = median_in_place(differences);
    if mad > 0.0 {
        return MAD_TO_SIGMA * mad;
    }
    let mean_absolute = differences.iter().sum::<f64>() / differences.len() as f64;
    MEAN_ABSOLUTE_TO_SIGMA * mean_absolute
}

/// The median by selection (reorders `values`); the upper median for an even count,
/// 0 for none.
fn median_in_place(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let middle = values.len() / 2;
    let (_, median, _) = values.select_nth_unstable_by(middle, f64::total_cmp);
    *median
}

/// The median and robust standard deviation of the differences in each block of
/// [`SPIKE_BLOCK_LENGTH`] differences (a short last block joins the one before).
fn block_statistics(values: &[f64]) -> Vec<(f64, f64)> {
    let differences: Vec<f64> = values.windows(2).map(|pair| pair[1] - pair[0]).collect();
    let block_count = (differences.len() / SPIKE_BLOCK_LENGTH).max(1);
    let mut scratch = Vec::with_capacity(2 * SPIKE_BLOCK_LENGTH);
    (0..block_count)
        .map(|block| {
            let start = block * SPIKE_BLOCK_LENGTH;
            let end = if block + 1 == block_count { differences.len() } else { start + SPIKE_BLOCK_LENGTH };
            scratch.clear();
            scratch.extend_from_slice(&differences[start..end]);
            let centre = median_in_place(&mut scratch);
            (centre, robust_sigma_about(&mut scratch, centre))
        })
        .collect()
}

/// The spikes of one channel at the given threshold (robust standard deviations).
/// A threshold that is not a positive finite number finds nothing.
pub fn find_spikes(values: &[f64], threshold: f64) -> Vec<Spike> {
    let mut spikes = Vec::new();
    if values.len() < MIN_SPIKE_SAMPLES || !threshold.is_finite() || threshold <= 0.0 {
        return spikes;
    }
    let statistics = block_statistics(values);
    let block_of =
        |difference: usize| statistics[(difference / SPIKE_BLOCK_LENGTH).min(statistics.len() - 1)];
    let last = values.len() - 1;
    for index in 1..last {
        // Jumps to each neighbour less the local trend (the block's median difference), so
        // a steady ramp has no jumps at all.
        let jump_from_previous = (index > 0).then(|| {
            let (trend, _) = block_of(index - 1);
            values[index] - values[index - 1] - trend
        });
        let jump_from_next = (index < last).then(|| {
            let (trend, _) = block_of(index);
            values[index] - values[index + 1] + trend
        });
        let smaller_jump = match (jump_from_previous, jump_from_next) {
            (Some(before), Some(after)) => {
                if before.signum() != after.signum() {
                    continue;
                }
                before.abs().min(after.abs())
            }
            (Some(only), None) | (None, Some(only)) => only.abs(),
            (None, None) => continue,
        };
        // The scale is the largest of the sample's block and its two neighbours, so a
        // change of regime inside a block does not make its lively part look spiky.
        let block = index.min(last - 1) / SPIKE_BLOCK_LENGTH;
        let sigma = (block.saturating_sub(1)..=block + 1)
            .filter_map(|neighbour| statistics.get(neighbour.min(statistics.len() - 1)))
            .map(|(_, sigma)| *sigma)
            .fold(0.0, f64::max);
        if sigma <= 0.0 || !sigma.is_finite() {
            continue;
        }
        if smaller_jump > threshold * sigma {
            spikes.push(Spike { index, deviation: smaller_jump / sigma });
        }
    }
    spikes
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-noise in [-1, 1] (a linear congruential generator), so the
    /// tests need no RNG crate.
    fn noise(count: usize, seed: u64) -> Vec<f64> {
        let mut state = seed;
        (0..count)
            .map(|_| {
                state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                (state >> 11) as f64 / (1_u64 << 53) as f64 * 2.0 - 1.0
            })
            .collect()
    }

    #[test]
    fn finds_planted_spikes_in_a_noisy_sine_and_nothing_else() {
        let mut signal: Vec<f64> =
            noise(5000, 7).iter().enumerate().map(|(k, n)| 3.0 * (k as f64 * 0.01).sin() + 0.1 * n).collect();
        signal[1234] -= 5.0;
        signal[4000] += 2.5;
        let spikes = find_spikes(&signal, DEFAULT_SPIKE_THRESHOLD);
        let indices: Vec<usize> = spikes.iter().map(|spike| spike.index).collect();
        assert_eq!(indices, vec![1234, 4000]);
        assert!(spikes[0].deviation > spikes[1].deviation);
    }

    #[test]
    fn a_step_and_a_ramp_are_not_spikes() {
        let mut signal: Vec<f64> = noise(1000, 3).iter().map(|n| 0.01 * n).collect();
        for value in &mut signal[500..] {
            *value += 10.0;
        }
        assert!(find_spikes(&signal, DEFAULT_SPIKE_THRESHOLD).is_empty());
        let ramp: Vec<f64> = (0..100).map(|k| k as f64).collect();
        assert!(find_spikes(&ramp, DEFAULT_SPIKE_THRESHOLD).is_empty());
    }

    #[test]
    fn the_sigma_is_the_standard_deviation_of_differences_for_gaussian_like_data() {
        // Sum of twelve uniforms minus six: near Gaussian with unit variance.
        let uniforms = noise(12 * 20_000, 11);
        let signal: Vec<f64> = uniforms
            .chunks(12)
            .map(|chunk| chunk.iter().map(|u| 0.5 * (u + 1.0)).sum::<f64>() - 6.0)
            .collect();
        // White noise of unit variance has differences of variance 2.
        let sigma = robust_difference_sigma(&signal);
        assert!((sigma - 2.0_f64.sqrt()).abs() < 0.03, "sigma = {sigma}");
    }

    #[test]
    fn quantised_and_constant_channels() {
        // Mostly flat with rare one-quantum steps: MAD is zero, the mean fallback is used,
        // and a lone 50-quantum glitch stands out.
        let mut signal = vec![0.0; 1000];
        for value in &mut signal[300..700] {
            *value = 1.0;
        }
        signal[850] = 50.0;
        let spikes = find_spikes(&signal, DEFAULT_SPIKE_THRESHOLD);
        assert_eq!(spikes.len(), 1);
        assert_eq!(spikes[0].index, 850);
        assert!(find_spikes(&[2.0; 50], DEFAULT_SPIKE_THRESHOLD).is_empty());
        assert!(find_spikes(&[1.0], DEFAULT_SPIKE_THRESHOLD).is_empty());
        assert!(find_spikes(&signal, f64::NAN).is_empty());
    }

    #[test]
    fn smooth_signals_with_a_trend_have_no_spikes_even_at_their_ends() {
        let smooth: Vec<f64> =
            (0..3000).map(|k| 0.01 * (k as f64 * 0.0003).sin() + 2e-6 * k as f64).collect();
        assert!(find_spikes(&smooth, DEFAULT_SPIKE_THRESHOLD).is_empty());
    }

    #[test]
    fn a_quiet_start_does_not_make_a_lively_end_look_spiky() {
        let noise = noise(4000, 13);
        let mut signal: Vec<f64> = noise.iter().map(|n| 0.01 * n).collect();
        for (value, n) in signal[2000..].iter_mut().zip(&noise[2000..]) {
            *value = 3.0 * n;
        }
        signal[3100] = 100.0;
        let indices: Vec<usize> =
            find_spikes(&signal, DEFAULT_SPIKE_THRESHOLD).iter().map(|spike| spike.index).collect();
        assert_eq!(indices, vec![3100]);
    }

    #[test]
    fn end_samples_are_not_tested_and_do_not_echo_a_spike_beside_them() {
        // A jump at an end cannot be told from a step.
        let mut signal: Vec<f64> = noise(500, 5).iter().map(|n| 0.1 * n).collect();
        signal[0] = 20.0;
        signal[499] = -20.0;
        assert!(find_spikes(&signal, DEFAULT_SPIKE_THRESHOLD).is_empty());
        // A spike just before the end is found, and the ordinary last sample beside it is
        // not (it was, when ends were tested against their one neighbour).
        let mut signal: Vec<f64> = noise(500, 5).iter().map(|n| 0.1 * n).collect();
        signal[498] = -20.0;
        let indices: Vec<usize> =
            find_spikes(&signal, DEFAULT_SPIKE_THRESHOLD).iter().map(|spike| spike.index).collect();
        assert_eq!(indices, vec![498]);
        // Too few samples for a robust scale: nothing is tested.
        assert!(find_spikes(&[0.0, 0.01, 5.0, 0.0, 0.02], DEFAULT_SPIKE_THRESHOLD).is_empty());
    }
}
