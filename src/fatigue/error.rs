//! The one error type of the fatigue module.
//!
//! Every message text of the module lives in the single `Display` impl below, so the
//! wording is reviewed in one place. Errors carry indices and numbers, never names of
//! the user's model or spans: the caller maps a sample index or a parameter to its own
//! source location. This file deliberately does no formatting of spans and no IO.

use std::fmt;

/// A parameter the fatigue module checks, named for error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FatigueParameter {
    /// Young's modulus `E`, Pa.
    Modulus,
    /// Fatigue strength coefficient `σ'f`, Pa.
    FatigueStrengthCoefficient,
    /// Fatigue strength exponent `b`.
    FatigueStrengthExponent,
    /// Fatigue ductility coefficient `ε'f`.
    FatigueDuctilityCoefficient,
    /// Fatigue ductility exponent `c`.
    FatigueDuctilityExponent,
    /// Cyclic strength coefficient `K'`, Pa.
    CyclicStrengthCoefficient,
    /// Cyclic hardening exponent `n'`.
    CyclicHardeningExponent,
    /// Endurance (knee) life `N_D`, cycles.
    Endurance,
    /// Ultimate tensile strength `R_m`, Pa.
    UltimateTensileStrength,
    /// The hysteresis gate of reversal extraction.
    HysteresisThreshold,
    /// Amplitude at the knee of an S–N curve `S_D`, Pa.
    KneeAmplitude,
    /// Life at the knee of an S–N curve `N_D`, cycles.
    KneeLife,
    /// Slope `k` of an S–N curve.
    SnSlope,
    /// Slope `k2` of an S–N curve after the knee.
    SnSlopeAfterKnee,
    /// Exponent `m` of the pseudo-damage `Σ n·ΔS^m`.
    PseudoDamageExponent,
    /// Number of bins of a histogram.
    BinCount,
    /// The upper or lower bound of uniform histogram bins.
    BinBound,
}

/// An error of the fatigue module.
#[derive(Clone, Debug, PartialEq)]
pub enum FatigueError {
    /// A sample of a signal is NaN or infinite.
    NonFiniteSample {
        /// Index of the sample in the signal.
        index: usize,
        /// The sample's value.
        value: f64,
    },
    /// A parameter is outside its allowed range (the message says the range).
    InvalidParameter {
        /// Which parameter.
        parameter: FatigueParameter,
        /// The value given.
        value: f64,
    },
    /// Histogram bin edges are not finite or not strictly increasing, or fewer than two.
    InvalidBinEdges {
        /// Index of the first offending edge (or the number of edges if there are too few).
        index: usize,
    },
    /// A result overflowed to a value that is not a number (inputs of absurd magnitude).
    NumericalOverflow,
}

impl FatigueError {
    /// A stable, short code for the error kind, for logs and tests.
    pub fn code(&self) -> &'static str {
        match self {
            FatigueError::NonFiniteSample { .. } => "fatigue-non-finite-sample",
            FatigueError::InvalidParameter { .. } => "fatigue-invalid-parameter",
            FatigueError::InvalidBinEdges { .. } => "fatigue-invalid-bin-edges",
            FatigueError::NumericalOverflow => "fatigue-numerical-overflow",
        }
    }
}

/// The name of each parameter and its allowed range, as said in error messages.
fn parameter_text(parameter: FatigueParameter) -> (&'static str, &'static str) {
    match parameter {
        FatigueParameter::Modulus => ("Young's modulus E", "finite and > 0 Pa"),
        FatigueParameter::FatigueStrengthCoefficient => {
            ("the fatigue strength coefficient sigma_f'", "finite and > 0 Pa")
        }
        FatigueParameter::FatigueStrengthExponent => ("the fatigue strength exponent b", "finite and < 0"),
        FatigueParameter::FatigueDuctilityCoefficient => {
            ("the fatigue ductility coefficient eps_f'", "finite and > 0")
        }
        FatigueParameter::FatigueDuctilityExponent => ("the fatigue ductility exponent c", "finite and < 0"),
        FatigueParameter::CyclicStrengthCoefficient => {
            ("the cyclic strength coefficient K'", "finite and > 0 Pa")
        }
        FatigueParameter::CyclicHardeningExponent => {
            ("the cyclic hardening exponent n'", "finite, > 0 and < 1")
        }
        FatigueParameter::Endurance => ("the endurance life N_D", "> 0 cycles"),
        FatigueParameter::UltimateTensileStrength => {
            ("the ultimate tensile strength R_m", "finite and > 0 Pa")
        }
        FatigueParameter::HysteresisThreshold => ("the hysteresis threshold", "finite and >= 0"),
        FatigueParameter::KneeAmplitude => ("the S-N knee amplitude S_D", "finite and > 0 Pa"),
        FatigueParameter::KneeLife => ("the S-N knee life N_D", "finite and > 0 cycles"),
        FatigueParameter::SnSlope => ("the S-N slope k", "finite and > 0"),
        FatigueParameter::SnSlopeAfterKnee => ("the S-N slope after the knee k2", "finite and > 0"),
        FatigueParameter::PseudoDamageExponent => ("the pseudo-damage exponent m", "finite and > 0"),
        FatigueParameter::BinCount => ("the number of bins", ">= 1"),
        FatigueParameter::BinBound => ("the bin bounds", "finite, with the upper bound above the lower"),
    }
}

impl fmt::Display for FatigueError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FatigueError::NonFiniteSample { index, value } => {
                write!(f, "sample {index} of the signal is {value}, not a finite number")
            }
            FatigueError::InvalidParameter { parameter, value } => {
                let (name, requirement) = parameter_text(*parameter);
                write!(f, "{name} is {value}; it must be {requirement}")
            }
            FatigueError::InvalidBinEdges { index } => write!(
                f,
                "bin edge {index} is not finite or not above the edge before it \
                 (at least two strictly increasing finite edges are needed)"
            ),
            FatigueError::NumericalOverflow => {
                write!(f, "the damage calculation overflowed; the stresses are of absurd magnitude")
            }
        }
    }
}

impl std::error::Error for FatigueError {}

/// Checks that `value` is finite and > 0, else returns the error for `parameter`.
pub(crate) fn require_positive(parameter: FatigueParameter, value: f64) -> Result<(), FatigueError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(FatigueError::InvalidParameter { parameter, value })
    }
}

/// Checks that `value` is finite and < 0, else returns the error for `parameter`.
pub(crate) fn require_negative(parameter: FatigueParameter, value: f64) -> Result<(), FatigueError> {
    if value.is_finite() && value < 0.0 {
        Ok(())
    } else {
        Err(FatigueError::InvalidParameter { parameter, value })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_parameter_and_its_range() {
        let error = FatigueError::InvalidParameter {
            parameter: FatigueParameter::FatigueStrengthExponent,
            value: 0.1,
        };
        assert_eq!(error.to_string(), "the fatigue strength exponent b is 0.1; it must be finite and < 0");
        assert_eq!(error.code(), "fatigue-invalid-parameter");
    }

    #[test]
    fn non_finite_sample_message_gives_the_index() {
        let error = FatigueError::NonFiniteSample { index: 7, value: f64::NAN };
        assert_eq!(error.to_string(), "sample 7 of the signal is NaN, not a finite number");
        assert_eq!(error.code(), "fatigue-non-finite-sample");
    }

    #[test]
    fn checks_reject_nan_and_wrong_signs() {
        assert!(require_positive(FatigueParameter::Modulus, f64::NAN).is_err());
        assert!(require_positive(FatigueParameter::Modulus, 0.0).is_err());
        assert!(require_positive(FatigueParameter::Modulus, 1.0).is_ok());
        assert!(require_negative(FatigueParameter::FatigueDuctilityExponent, 0.0).is_err());
        assert!(require_negative(FatigueParameter::FatigueDuctilityExponent, -0.5).is_ok());
        assert!(require_negative(FatigueParameter::FatigueDuctilityExponent, f64::NEG_INFINITY).is_err());
    }
}
