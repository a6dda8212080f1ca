//! Random parameter values for Monte Carlo sweeps, reproducible variant by variant.
//!
//! Every variant draws from its own generator: ChaCha20 seeded from the study's seed
//! (`seed_from_u64(seed)`) on the stream numbered by the variant's index (`set_stream`). A
//! variant's values therefore depend only on the seed, its index and the distributions, not
//! on which thread runs it, how many jobs there are or which shard it falls in. Within a
//! variant the parameters are drawn in the order they were named.
//!
//! Normal values come from `rand_distr::Normal` (its ziggurat, with `libm`'s functions, so
//! the same on every platform); uniform values are `lo + (hi − lo) u` with `u` the top 53
//! bits of one 64-bit draw over 2⁵³, in `[0, 1)`. Values are not truncated: a normal draw
//! can be negative, and the sweep reports the variant as failed if the model cannot run
//! with it.

use rand_chacha::ChaCha20Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_distr::{Distribution as _, Normal};

/// A distribution of one parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Normal with this mean and standard deviation.
    Normal {
        /// The mean.
        mean: f64,
        /// The standard deviation (not negative).
        sd: f64,
    },
    /// Uniform on `[lo, hi)`.
    Uniform {
        /// The lower end.
        lo: f64,
        /// The upper end.
        hi: f64,
    },
}

impl Distribution {
    /// A normal distribution; the standard deviation must be finite and not negative.
    pub fn normal(mean: f64, sd: f64) -> Result<Distribution, String> {
        if !(mean.is_finite() && sd.is_finite() && sd >= 0.0) {
            return Err(format!(
                "normal(mean, sd) needs a finite mean and a finite sd ≥ 0, not ({mean}, {sd})"
            ));
        }
        Ok(Distribution::Normal { mean, sd })
    }

    /// A uniform distribution; needs `lo ≤ hi`, both finite.
    pub fn uniform(lo: f64, hi: f64) -> Result<Distribution, String> {
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(format!("uniform(lo, hi) needs finite ends with lo ≤ hi, not ({lo}, {hi})"));
        }
        Ok(Distribution::Uniform { lo, hi })
    }

    /// One draw.
    pub fn draw(&self, rng: &mut ChaCha20Rng) -> f64 {
        match *self {
            Distribution::Normal { mean, sd } => match Normal::new(mean, sd) {
                Ok(normal) => normal.sample(rng),
                // `normal` checked the numbers; `Normal::new` refuses only a negative or
                // non-finite sd, so this arm is not reached.
                Err(_) => mean,
            },
            Distribution::Uniform { lo, hi } => {
                let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
                lo + (hi - lo) * u
            }
        }
    }

    /// The mean of the distribution.
    pub fn mean(&self) -> f64 {
        match *self {
            Distribution::Normal { mean, .. } => mean,
            Distribution::Uniform { lo, hi } => 0.5 * (lo + hi),
        }
    }

    /// As written: `normal(0.4, 0.04)`.
    pub fn describe(&self) -> String {
        match *self {
            Distribution::Normal { mean, sd } => format!("normal({mean}, {sd})"),
            Distribution::Uniform { lo, hi } => format!("uniform({lo}, {hi})"),
        }
    }
}

/// The generator of variant `variant` of a study seeded with `seed`.
pub fn variant_rng(seed: u64, variant: usize) -> ChaCha20Rng {
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    rng.set_stream(variant as u64);
    rng
}

/// The values of variant `variant`: one draw of each distribution, in order.
pub fn draw_variant(distributions: &[Distribution], seed: u64, variant: usize, out: &mut Vec<f64>) {
    let mut rng = variant_rng(seed, variant);
    out.clear();
    out.extend(distributions.iter().map(|d| d.draw(&mut rng)));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn draws(d: &[Distribution], seed: u64, variant: usize) -> Vec<f64> {
        let mut v = Vec::new();
        draw_variant(d, seed, variant, &mut v);
        v
    }

    #[test]
    fn a_variant_depends_on_seed_and_index_only() {
        let d = [Distribution::normal(0.4, 0.05).unwrap(), Distribution::uniform(1.0, 2.0).unwrap()];
        let a = draws(&d, 7, 123);
        // The same, drawn after other variants or alone.
        for v in 0..123 {
            let _ = draws(&d, 7, v);
        }
        assert_eq!(a, draws(&d, 7, 123));
        assert_ne!(a, draws(&d, 7, 124));
        assert_ne!(a, draws(&d, 8, 123));
    }

    #[test]
    fn sample_moments_match_the_distributions() {
        // 20,000 variants: the standard error of the mean is sd / sqrt(n) = 0.05 / 141 =
        // 3.5e-4 for the normal; 5 standard errors is the tolerance.
        let d = [Distribution::normal(0.4, 0.05).unwrap(), Distribution::uniform(1.0, 3.0).unwrap()];
        let n = 20_000;
        let (mut s0, mut q0, mut s1, mut q1) = (0.0, 0.0, 0.0, 0.0);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in 0..n {
            let x = draws(&d, 1, v);
            s0 += x[0];
            q0 += x[0] * x[0];
            s1 += x[1];
            q1 += x[1] * x[1];
            lo = lo.min(x[1]);
            hi = hi.max(x[1]);
        }
        let nf = n as f64;
        let (m0, m1) = (s0 / nf, s1 / nf);
        let (sd0, sd1) = ((q0 / nf - m0 * m0).sqrt(), (q1 / nf - m1 * m1).sqrt());
        assert!((m0 - 0.4).abs() < 5.0 * 0.05 / nf.sqrt(), "{m0}");
        assert!((sd0 - 0.05).abs() < 0.002, "{sd0}");
        // Uniform on [1, 3): mean 2, sd 2 / sqrt(12) = 0.5774.
        assert!((m1 - 2.0).abs() < 5.0 * 0.5774 / nf.sqrt(), "{m1}");
        assert!((sd1 - 2.0 / 12f64.sqrt()).abs() < 0.01, "{sd1}");
        assert!(lo >= 1.0 && hi < 3.0 && lo < 1.001 && hi > 2.999);
    }

    #[test]
    fn degenerate_and_bad_distributions() {
        let d = [Distribution::normal(5.0, 0.0).unwrap(), Distribution::uniform(2.0, 2.0).unwrap()];
        assert_eq!(draws(&d, 3, 9), vec![5.0, 2.0]);
        assert!(Distribution::normal(1.0, -1.0).is_err());
        assert!(Distribution::normal(f64::NAN, 1.0).is_err());
        assert!(Distribution::uniform(2.0, 1.0).is_err());
        assert!(Distribution::uniform(0.0, f64::INFINITY).is_err());
    }
}
