//! Reducing a long series to what a figure can show: per pixel column, the first, smallest,
//! largest and last sample, in time order. Peaks survive exactly (a durability engineer reads
//! the peaks), and a 32,000-sample run becomes a few thousand points, so SVGs stay small.
//!
//! This is for drawing only: nothing computed from a series (a summary, a rainflow count)
//! ever sees the reduced points.

/// The samples of `(times, values)` with `from ≤ t ≤ to`, reduced to at most four per bucket
/// of `buckets` equal time buckets: the first, the smallest, the largest and the last of
/// each, in time order, each sample at most once. Non-finite samples are left out.
///
/// `times` must be non-decreasing (a run's sample times are); a series shorter than
/// `4 × buckets` in the window comes back whole.
pub fn min_max_decimate(
    times: &[f64],
    values: &[f64],
    from: f64,
    to: f64,
    buckets: usize,
) -> Vec<(f64, f64)> {
    let n = times.len().min(values.len());
    let start = times[..n].partition_point(|&t| t < from);
    let end = times[..n].partition_point(|&t| t <= to);
    let window: Vec<usize> =
        (start..end).filter(|&i| times[i].is_finite() && values[i].is_finite()).collect();
    if buckets == 0 || window.len() <= 4 * buckets || to <= from {
        return window.into_iter().map(|i| (times[i], values[i])).collect();
    }
    let width = (to - from) / buckets as f64;
    let mut out = Vec::with_capacity(4 * buckets);
    let mut k = 0;
    while k < window.len() {
        let bucket = (((times[window[k]] - from) / width) as usize).min(buckets - 1);
        let first = k;
        let (mut low, mut high) = (k, k);
        while k < window.len() && (((times[window[k]] - from) / width) as usize).min(buckets - 1) == bucket {
            if values[window[k]] < values[window[low]] {
                low = k;
            }
            if values[window[k]] > values[window[high]] {
                high = k;
            }
            k += 1;
        }
        let last = k - 1;
        let mut picks = [first, low, high, last];
        picks.sort_unstable();
        let mut previous = None;
        for p in picks {
            if previous != Some(p) {
                out.push((times[window[p]], values[window[p]]));
                previous = Some(p);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn a_short_series_comes_back_whole() {
        let t = [0.0, 1.0, 2.0];
        let v = [5.0, -1.0, 3.0];
        assert_eq!(min_max_decimate(&t, &v, 0.0, 2.0, 10), vec![(0.0, 5.0), (1.0, -1.0), (2.0, 3.0)]);
    }

    #[test]
    fn the_window_and_non_finite_samples_are_respected() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let v = [1.0, f64::NAN, 3.0, 4.0, 5.0];
        assert_eq!(min_max_decimate(&t, &v, 0.5, 3.0, 10), vec![(2.0, 3.0), (3.0, 4.0)]);
    }

    proptest! {
        #[test]
        fn peaks_survive_and_time_order_holds(
            values in prop::collection::vec(-1e3f64..1e3, 1..3000),
            buckets in 1usize..200,
        ) {
            let times: Vec<f64> = (0..values.len()).map(|i| i as f64 * 1e-3).collect();
            let to = *times.last().unwrap();
            let out = min_max_decimate(&times, &values, 0.0, to, buckets);
            if values.len() <= 4 * buckets {
                prop_assert_eq!(out.len(), values.len());
            } else {
                prop_assert!(out.len() <= 4 * buckets);
            }
            prop_assert!(out.windows(2).all(|w| w[0].0 < w[1].0));
            let max = values.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let min = values.iter().cloned().fold(f64::INFINITY, f64::min);
            prop_assert!(out.iter().any(|p| p.1 == max));
            prop_assert!(out.iter().any(|p| p.1 == min));
            prop_assert_eq!(out.first().map(|p| p.0), Some(0.0));
            prop_assert_eq!(out.last().map(|p| p.0), Some(to));
        }
    }
}
