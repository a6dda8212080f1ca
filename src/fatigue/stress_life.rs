//! Stress–life: a Basquin S–N curve with an optional knee, and Miner's rule.
//!
//! The curve gives the life of a stress amplitude `S`:
//! `N = N_D (S/S_D)^(−k)` for `S ≥ S_D`, and below the knee amplitude `S_D` either the
//! same line (`Knee::Continue`), a second slope (`Knee::Slope(k2)`:
//! `N = N_D (S/S_D)^(−k2)`) or no damage at all (`Knee::CutOff`). Miner's rule sums
//! `n/N`: `Elementary` counts every cycle by the curve as given (the default);
//! `Original` counts no damage from a cycle whose life exceeds the endurance life.
//!
//! This file does not count cycles and does no mean-stress correction of stresses: the
//! amplitude is half the rainflow range.

use super::error::{FatigueError, FatigueParameter, require_positive};

/// What the S–N curve does below its knee.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Knee {
    /// The same slope continues (no knee).
    #[default]
    Continue,
    /// A second slope `k2` after the knee.
    Slope(f64),
    /// Infinite life below the knee amplitude.
    CutOff,
}

/// A Basquin S–N curve in amplitudes, `S = S_D (N/N_D)^(−1/k)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SnCurve {
    /// Stress amplitude at the knee `S_D`, Pa.
    pub knee_amplitude: f64,
    /// Life at the knee `N_D`, cycles.
    pub knee_life: f64,
    /// Slope `k` (the inverse Basquin exponent, > 0).
    pub slope: f64,
    /// Behaviour below the knee.
    pub knee: Knee,
}

impl SnCurve {
    /// A curve through (`knee_life`, `knee_amplitude`) with `slope` and `knee`.
    /// Errors if a number is not finite and > 0.
    pub fn new(knee_amplitude: f64, knee_life: f64, slope: f64, knee: Knee) -> Result<Self, FatigueError> {
        let curve = SnCurve { knee_amplitude, knee_life, slope, knee };
        curve.validate()?;
        Ok(curve)
    }

    /// Checks the curve's numbers.
    pub fn validate(&self) -> Result<(), FatigueError> {
        require_positive(FatigueParameter::KneeAmplitude, self.knee_amplitude)?;
        require_positive(FatigueParameter::KneeLife, self.knee_life)?;
        require_positive(FatigueParameter::SnSlope, self.slope)?;
        if let Knee::Slope(slope_after_knee) = self.knee {
            require_positive(FatigueParameter::SnSlopeAfterKnee, slope_after_knee)?;
        }
        Ok(())
    }

    /// Life (cycles) at stress amplitude `amplitude` (Pa); infinite for `amplitude ≤ 0`
    /// or below a cut-off.
    #[inline]
    pub fn life(&self, amplitude: f64) -> f64 {
        if amplitude.is_nan() || amplitude <= 0.0 {
            return f64::INFINITY;
        }
        let ratio = amplitude / self.knee_amplitude;
        let slope = if ratio >= 1.0 {
            self.slope
        } else {
            match self.knee {
                Knee::Continue => self.slope,
                Knee::Slope(slope_after_knee) => slope_after_knee,
                Knee::CutOff => return f64::INFINITY,
            }
        };
        self.knee_life * ratio.powf(-slope)
    }
}

/// Miner's rule of linear damage accumulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Miner {
    /// Every cycle damages by `n/N` with the life curve as given (no cut-off).
    #[default]
    Elementary,
    /// No damage from cycles whose life exceeds the endurance life.
    Original,
}

impl Miner {
    /// Damage `count / life` of `count` cycles of life `life`, with `endurance` the
    /// endurance life for `Original`.
    #[inline]
    pub fn damage(&self, count: f64, life: f64, endurance: f64) -> f64 {
        match self {
            Miner::Original if life > endurance => 0.0,
            _ => count / life,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// pyLife tests/strength/test_fatigue.py (nCode-referenced): bin centres
    /// 32.1875 + i·62.375 (ranges; amplitude = range/2) and three load collectives.
    const PYLIFE_COUNTS: [[f64; 8]; 3] = [
        [1.227e5, 2.433e4, 1591.0, 178.0, 64.0, 8.0, 0.0, 0.0],
        [1.114e5, 3.117e4, 5095.0, 427.0, 138.0, 63.0, 24.0, 1.0],
        [1.829e5, 16.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    ];

    /// Damage per bin of each collective with `curve` and `miner`, checked against
    /// `expected`. The expected values are nCode's; pyLife reproduces them to its
    /// asserted rtol of 1e-3, and the closed form here to 2.7e-4 at worst (Haibach bin
    /// 0), 1e-4 for elementary bins above the knee, 4e-6 elsewhere. The tolerance is
    /// 5e-4, below pyLife's.
    fn check_pylife(curve: SnCurve, miner: Miner, expected: [[f64; 8]; 3]) {
        for (counts, expected) in PYLIFE_COUNTS.iter().zip(&expected) {
            for (bin, (&count, &damage)) in counts.iter().zip(expected).enumerate() {
                let amplitude = 0.5 * (32.1875 + bin as f64 * 62.375);
                let found = miner.damage(count, curve.life(amplitude), curve.knee_life);
                assert_relative_eq!(found, damage, max_relative = 5e-4, epsilon = 1e-300);
            }
        }
    }

    #[test]
    fn pylife_elementary_miner_bins() {
        // REFERENCES.md: k = 4, N_D = 4e7, S_D = 100 (amplitude), no knee.
        let curve = SnCurve::new(100.0, 4e7, 4.0, Knee::Continue).unwrap();
        check_pylife(
            curve,
            Miner::Elementary,
            [
                [2.057849e-6, 3.039750e-5, 1.507985e-5, 6.434856e-6, 6.296737e-6, 1.751881e-6, 0.0, 0.0],
                [
                    1.868333e-6,
                    3.894329e-5,
                    4.829155e-5,
                    1.543643e-5,
                    1.357734e-5,
                    1.379607e-5,
                    1.023415e-5,
                    7.548524e-7,
                ],
                [3.067487e-6, 1.999014e-8, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            ],
        );
        // Below the knee (bins 0–2 of the first collective) the agreement is 1e-6.
        for (bin, damage) in [(0, 2.057849e-6), (1, 3.039750e-5), (2, 1.507985e-5)] {
            let amplitude = 0.5 * (32.1875 + bin as f64 * 62.375);
            let found = Miner::Elementary.damage(PYLIFE_COUNTS[0][bin], curve.life(amplitude), 4e7);
            assert_relative_eq!(found, damage, max_relative = 1e-6);
        }
    }

    #[test]
    fn pylife_haibach_miner_bins() {
        // Miner–Haibach: slope 2k − 1 after the knee; k = 5, N_D = 1e6, S_D = 90.
        check_pylife(
            SnCurve::new(90.0, 1e6, 5.0, Knee::Slope(9.0)).unwrap(),
            Miner::Elementary,
            [
                [2.293973e-8, 7.414563e-5, 4.631857e-4, 4.779392e-4, 6.006944e-4, 2.041326e-4, 0.0, 0.0],
                [
                    2.083222e-8,
                    9.499395e-5,
                    1.483300e-3,
                    1.146517e-3,
                    1.295247e-3,
                    1.607545e-3,
                    1.408691e-3,
                    1.198482e-4,
                ],
                [3.419927e-8, 4.876799e-8, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            ],
        );
    }

    #[test]
    fn pylife_original_miner_bins() {
        // Original Miner: no damage below the knee; k = 6, N_D = 1e8, S_D = 75.
        let expected = [
            [0.0, 0.0, 2.08681840e-5, 1.73881920e-5, 2.80698130e-5, 1.16511320e-5, 0.0, 0.0],
            [
                0.0,
                0.0,
                6.68280320e-5,
                4.17121220e-5,
                6.05255350e-5,
                9.17526660e-5,
                9.49790820e-5,
                9.32071420e-6,
            ],
            [0.0; 8],
        ];
        let continuing = SnCurve::new(75.0, 1e8, 6.0, Knee::Continue).unwrap();
        check_pylife(continuing, Miner::Original, expected);
        // The same as a cut-off curve with the elementary rule.
        let cut = SnCurve { knee: Knee::CutOff, ..continuing };
        check_pylife(cut, Miner::Elementary, expected);
    }

    #[test]
    fn knee_variants() {
        let continuing = SnCurve::new(100.0, 1e6, 5.0, Knee::Continue).unwrap();
        let bent = SnCurve::new(100.0, 1e6, 5.0, Knee::Slope(9.0)).unwrap();
        let cut = SnCurve::new(100.0, 1e6, 5.0, Knee::CutOff).unwrap();
        // Above the knee all agree: 200 → 1e6 · 2^−5.
        for curve in [continuing, bent, cut] {
            assert_relative_eq!(curve.life(200.0), 1e6 / 32.0, max_relative = 1e-14);
            assert_eq!(curve.life(100.0), 1e6);
        }
        assert_relative_eq!(continuing.life(50.0), 1e6 * 32.0, max_relative = 1e-14);
        assert_relative_eq!(bent.life(50.0), 1e6 * 512.0, max_relative = 1e-14);
        assert_eq!(cut.life(50.0), f64::INFINITY);
        assert_eq!(continuing.life(0.0), f64::INFINITY);
        assert_eq!(continuing.life(-1.0), f64::INFINITY);
    }

    #[test]
    fn original_miner_ignores_lives_beyond_the_endurance() {
        assert_eq!(Miner::Original.damage(10.0, 2e6, 1e6), 0.0);
        assert_eq!(Miner::Original.damage(10.0, 1e6, 1e6), 1e-5);
        assert_eq!(Miner::Elementary.damage(10.0, 2e6, 1e6), 5e-6);
        assert_eq!(Miner::Elementary.damage(1.0, f64::INFINITY, 1e6), 0.0);
    }

    #[test]
    fn invalid_curves_are_errors() {
        assert!(SnCurve::new(0.0, 1e6, 5.0, Knee::Continue).is_err());
        assert!(SnCurve::new(100.0, f64::INFINITY, 5.0, Knee::Continue).is_err());
        assert!(SnCurve::new(100.0, 1e6, -5.0, Knee::Continue).is_err());
        assert!(SnCurve::new(100.0, 1e6, 5.0, Knee::Slope(0.0)).is_err());
    }
}
