//! The reliability of a design from a Monte Carlo sweep: the probability that a fatigue
//! case's damage reaches 1 (a crack) within the duty cycle, estimated by the fraction of the
//! variants that ran in which it did, with the **Wilson score interval** (Wilson 1927) at
//! 95 % confidence.
//!
//! Wilson rather than the normal (Wald) interval because failures are rare in a good
//! design: with no failure in `n` runs the Wald interval is `[0, 0]`, which claims
//! certainty, while Wilson's upper end is `z² / (n + z²)` (3.7 % for 100 runs). Wilson rather
//! than Clopper–Pearson because it needs no inverse beta function and its coverage is
//! closer to the nominal on average (Clopper–Pearson is conservative).
//!
//! The interval is a statement about random samples; for a grid sweep it is only a fraction
//! of the grid.

/// The standard normal quantile of 97.5 %: a two-sided 95 % interval.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// A proportion with its Wilson interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proportion {
    /// The variants in which it happened.
    pub count: usize,
    /// The variants counted.
    pub trials: usize,
    /// `count / trials` (0 without trials).
    pub estimate: f64,
    /// The lower end of the 95 % Wilson interval.
    pub lower: f64,
    /// The upper end.
    pub upper: f64,
}

/// The Wilson score interval of `count` in `trials` at the normal quantile `z`. Without
/// trials nothing is known: the interval is `[0, 1]`.
pub fn wilson(count: usize, trials: usize, z: f64) -> Proportion {
    if trials == 0 {
        return Proportion { count, trials, estimate: 0.0, lower: 0.0, upper: 1.0 };
    }
    let n = trials as f64;
    let p = count.min(trials) as f64 / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    // At p = 0 or 1 one end is 0 or 1 exactly; rounding must not put it a hair outside.
    let lower = if count == 0 { 0.0 } else { (centre - half).max(0.0) };
    let upper = if count >= trials { 1.0 } else { (centre + half).min(1.0) };
    Proportion { count, trials, estimate: p, lower, upper }
}

/// The 95 % Wilson interval of the fraction of `damages` (per duty cycle) at or above 1.
/// Damages that are NaN (a run that failed) are not counted.
pub fn failure_probability(damages: impl IntoIterator<Item = f64>) -> Proportion {
    let (mut count, mut trials) = (0, 0);
    for d in damages {
        if d.is_nan() {
            continue;
        }
        trials += 1;
        if d >= 1.0 {
            count += 1;
        }
    }
    wilson(count, trials, Z_95)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_wilson_intervals() {
        // Newcombe (1998), Statistics in Medicine 17:857, table I: 81/263 gives
        // 0.2553 to 0.3662; 15/148 gives 0.0624 to 0.1605; 0/20 gives 0 to 0.1611; 1/29
        // gives 0.0061 to 0.1718.
        for (k, n, lo, hi) in [
            (81, 263, 0.2553, 0.3662),
            (15, 148, 0.0624, 0.1605),
            (0, 20, 0.0, 0.1611),
            (1, 29, 0.0061, 0.1718),
        ] {
            let p = wilson(k, n, Z_95);
            assert!((p.lower - lo).abs() < 5e-5 && (p.upper - hi).abs() < 5e-5, "{k}/{n}: {p:?}");
        }
    }

    #[test]
    fn closed_forms_at_the_ends() {
        // No failure in n: [0, z²/(n + z²)]; all failures: [n/(n + z²), 1].
        let n = 100;
        let z2 = Z_95 * Z_95;
        let none = wilson(0, n, Z_95);
        assert_eq!(none.lower, 0.0);
        assert!((none.upper - z2 / (n as f64 + z2)).abs() < 1e-15);
        let all = wilson(n, n, Z_95);
        assert_eq!(all.upper, 1.0);
        assert!((all.lower - n as f64 / (n as f64 + z2)).abs() < 1e-15);
        assert_eq!(
            wilson(0, 0, Z_95),
            Proportion { count: 0, trials: 0, estimate: 0.0, lower: 0.0, upper: 1.0 }
        );
    }

    proptest::proptest! {
        /// The interval is inside [0, 1], holds the estimate, and narrows as the trials grow
        /// at a fixed proportion.
        #[test]
        fn the_interval_holds_the_estimate(count in 0usize..500, extra in 0usize..500) {
            let trials = count + extra;
            let p = wilson(count, trials, Z_95);
            proptest::prop_assert!(0.0 <= p.lower && p.lower <= p.estimate && p.estimate <= p.upper && p.upper <= 1.0, "{:?}", p);
            if trials > 0 {
                let more = wilson(count * 4, trials * 4, Z_95);
                proptest::prop_assert!(more.upper - more.lower <= p.upper - p.lower + 1e-15, "{:?} {:?}", p, more);
            }
        }
    }

    #[test]
    fn failures_count_damage_of_one_and_skip_failed_runs() {
        let p = failure_probability([0.5, 1.0, 2.0, f64::NAN, f64::INFINITY, 0.999]);
        assert_eq!((p.count, p.trials), (3, 5));
        assert_eq!(p.estimate, 0.6);
        assert!(p.lower < 0.6 && p.upper > 0.6);
    }
}
