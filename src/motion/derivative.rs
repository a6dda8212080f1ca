//! Angular acceleration from sampled angular velocity.
//!
//! Readers whose input has no `α` columns derive `α` from `ω` with the same scheme:
//!
//! - interior samples: the derivative at `t_k` of the parabola through the samples
//!   `k − 1, k, k + 1`, i.e. the slopes of the two neighbouring segments weighted by the
//!   *other* segment's length, `α_k = (h₊ s₋ + h₋ s₊) / (h₋ + h₊)`. On a uniform grid this
//!   is the central difference `(ω_{k+1} − ω_{k−1}) / 2h`; it is exact for quadratic `ω`
//!   on any grid (second order);
//! - the first and last samples: the slope of their one segment (first order, exact for
//!   linear `ω`).
//!
//! Why not the interpolant's own derivative? Linear interpolation of `ω` has a derivative
//! that is constant per segment and jumps at every sample; it cannot be stored on the
//! sample grid and interpolated linearly as docs/physics.md §1 describes. The scheme above is
//! consistent with it on average: on a uniform grid the trapezoidal integral of the
//! interpolated `α` over the whole record equals `ω_last − ω_first` exactly, so
//! integrating `α` gives back the recorded change of `ω`.
//!
//! Differentiation amplifies measurement noise (by about `√2 / h` for white gyro noise);
//! this file does not filter. It also does not check its input: callers pass at least two
//! strictly increasing times.

/// `α` from `ω` at the given strictly increasing times (at least two), see the module docs.
pub fn differentiate(times: &[f64], rates: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let count = times.len().min(rates.len());
    let mut out = Vec::with_capacity(count);
    if count < 2 {
        out.resize(count, [0.0; 3]);
        return out;
    }
    let slope = |segment: usize| -> [f64; 3] {
        let width = times[segment + 1] - times[segment];
        std::array::from_fn(|axis| (rates[segment + 1][axis] - rates[segment][axis]) / width)
    };
    let mut previous_slope = slope(0);
    out.push(previous_slope);
    for sample in 1..count - 1 {
        let next_slope = slope(sample);
        let width_before = times[sample] - times[sample - 1];
        let width_after = times[sample + 1] - times[sample];
        let total = width_before + width_after;
        out.push(std::array::from_fn(|axis| {
            (width_after * previous_slope[axis] + width_before * next_slope[axis]) / total
        }));
        previous_slope = next_slope;
    }
    out.push(previous_slope);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn exact_for_a_quadratic_on_an_uneven_grid_at_interior_samples() {
        let times = [0.0, 0.1, 0.35, 0.4, 0.9, 1.0];
        let rate = |t: f64| [1.0 + 2.0 * t + 3.0 * t * t, -t * t, 5.0];
        let rates: Vec<[f64; 3]> = times.iter().map(|&t| rate(t)).collect();
        let alpha = differentiate(&times, &rates);
        for k in 1..times.len() - 1 {
            let t = times[k];
            assert!((alpha[k][0] - (2.0 + 6.0 * t)).abs() < 1e-12);
            assert!((alpha[k][1] - (-2.0 * t)).abs() < 1e-12);
            assert!(alpha[k][2].abs() < 1e-12);
        }
        // The ends take their segment's slope.
        assert!((alpha[0][0] - (rates[1][0] - rates[0][0]) / 0.1).abs() < 1e-12);
        assert!((alpha[5][1] - (rates[5][1] - rates[4][1]) / 0.1).abs() < 1e-12);
    }

    #[test]
    fn two_samples_give_the_one_slope_twice() {
        let alpha = differentiate(&[1.0, 3.0], &[[0.0, 1.0, 2.0], [4.0, 1.0, 0.0]]);
        assert_eq!(alpha, vec![[2.0, 0.0, -1.0], [2.0, 0.0, -1.0]]);
    }

    proptest! {
        #[test]
        fn integral_of_alpha_equals_the_change_of_omega_on_a_uniform_grid(
            values in proptest::collection::vec(-10.0_f64..10.0, 2..80),
            spacing in 0.001_f64..1.0,
        ) {
            let times: Vec<f64> = (0..values.len()).map(|k| k as f64 * spacing).collect();
            let rates: Vec<[f64; 3]> = values.iter().map(|&v| [v, -v, 0.5 * v]).collect();
            let alpha = differentiate(&times, &rates);
            let mut integral = 0.0;
            for k in 0..times.len() - 1 {
                integral += 0.5 * spacing * (alpha[k][0] + alpha[k + 1][0]);
            }
            let change = values[values.len() - 1] - values[0];
            prop_assert!((integral - change).abs() < 1e-9 * (1.0 + change.abs()));
        }
    }
}
