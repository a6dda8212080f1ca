//! Elementary functions that give the same bits on every platform.
//!
//! `f64::sin`, `f64::cos`, `f64::exp` and `f64::ln` call the platform's maths library,
//! whose last bit differs between C libraries. The synthetic course must be bit-identical
//! across platforms for a given seed, so the functions it needs are written here with only
//! IEEE 754 `+ − × ÷` and `sqrt` (which are correctly rounded everywhere) and without
//! `mul_add`. The kernels are the fdlibm polynomials (Sun Microsystems, freely
//! redistributable); accuracy is within two units in the last place for the arguments the
//! module uses (|x| up to about 1e5 for the trigonometric functions). The Bessel function
//! uses the Abramowitz & Stegun polynomial fits (9.8.3, 9.8.7, 9.8.8), good to 2.2e-7
//! relative.
//!
//! This file is not a general maths library: no special handling of huge trigonometric
//! arguments (Payne–Hanek), no correctly-rounded guarantees.
//!
//! Why not the `libm` crate (fdlibm in Rust, as portable as this file): its results differ
//! from these in the last bits, on 16 % of the cosines, 14 % of the sines, 7 % of the
//! exponentials and 11 % of the logarithms of the course's arguments (at most 3 units in
//! the last place; measured 2026-12-23 over 200,000 arguments each), so it would change
//! every generated course and the shipped `models/data/course_e_21mph.csv`, which the tests
//! pin, and every result computed on it. These functions stay; `clippy.toml` keeps the
//! platform's out of the course.

// The platform maths library differs between platforms in the last bit (see clippy.toml).
#![deny(clippy::disallowed_methods)]

/// π/2 split into parts whose products with a reduction count of up to 2²⁰ are exact
/// (fdlibm `pio2_1`, `pio2_2`, `pio2_3`, `pio2_3t`).
const HALF_PI_PART_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
const HALF_PI_PART_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
const HALF_PI_PART_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
const HALF_PI_PART_4: f64 = f64::from_bits(0x397B_839A_2520_49C1);

/// fdlibm `__kernel_sin` coefficients.
const SIN_COEFFICIENTS: [f64; 6] = [
    -0.16666666666666632,
    0.00833333333332249,
    -0.0001984126982985795,
    2.7557313707070068e-06,
    -2.5050760253406863e-08,
    1.58969099521155e-10,
];

/// fdlibm `__kernel_cos` coefficients.
const COS_COEFFICIENTS: [f64; 6] = [
    0.0416666666666666,
    -0.001388888888887411,
    2.480158728947673e-05,
    -2.7557314351390663e-07,
    2.087572321298175e-09,
    -1.1359647557788195e-11,
];

/// ln 2 split so that `k · LN2_HIGH` is exact for the exponents `exp` and `ln` meet.
const LN2_HIGH: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
const LN2_LOW: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);

/// Cosine and sine of `x` (radians), as `(cos x, sin x)`.
///
/// Non-finite input gives `(NaN, NaN)`.
pub fn cos_sin(x: f64) -> (f64, f64) {
    if !x.is_finite() {
        return (f64::NAN, f64::NAN);
    }
    let quadrant_count = (x * std::f64::consts::FRAC_2_PI).round();
    let reduced = ((x - quadrant_count * HALF_PI_PART_1) - quadrant_count * HALF_PI_PART_2)
        - quadrant_count * HALF_PI_PART_3
        - quadrant_count * HALF_PI_PART_4;
    let squared = reduced * reduced;
    let sin_polynomial = SIN_COEFFICIENTS[0]
        + squared
            * (SIN_COEFFICIENTS[1]
                + squared
                    * (SIN_COEFFICIENTS[2]
                        + squared
                            * (SIN_COEFFICIENTS[3]
                                + squared * (SIN_COEFFICIENTS[4] + squared * SIN_COEFFICIENTS[5]))));
    let sin_reduced = reduced + reduced * squared * sin_polynomial;
    let cos_polynomial = COS_COEFFICIENTS[0]
        + squared
            * (COS_COEFFICIENTS[1]
                + squared
                    * (COS_COEFFICIENTS[2]
                        + squared
                            * (COS_COEFFICIENTS[3]
                                + squared * (COS_COEFFICIENTS[4] + squared * COS_COEFFICIENTS[5]))));
    // fdlibm's compensated form: 1 − z/2 rounds badly for z near π²/16, so its rounding
    // error is added back.
    let half_squared = 0.5 * squared;
    let one_minus = 1.0 - half_squared;
    let cos_reduced = one_minus + (((1.0 - one_minus) - half_squared) + squared * squared * cos_polynomial);
    // `rem_euclid` keeps the quadrant in 0..4 for negative counts too; the count is an
    // integer-valued float well inside i64 for the arguments this module passes.
    match (quadrant_count as i64).rem_euclid(4) {
        0 => (cos_reduced, sin_reduced),
        1 => (-sin_reduced, cos_reduced),
        2 => (-cos_reduced, -sin_reduced),
        _ => (sin_reduced, -cos_reduced),
    }
}

/// Cosine and sine of `2π · numerator / denominator` for integers, reduced exactly first,
/// so large multiples of a turn lose no accuracy. `denominator` must be non-zero.
pub fn cos_sin_of_turn_fraction(numerator: u64, denominator: u64) -> (f64, f64) {
    let reduced = numerator % denominator;
    cos_sin(std::f64::consts::TAU * (reduced as f64 / denominator as f64))
}

/// 2^k as a float, for k in -1022..=1023 (normal range).
fn power_of_two(exponent: i64) -> f64 {
    f64::from_bits(((exponent + 1023) as u64) << 52)
}

/// e^x.
pub fn exp(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x > 709.782_712_893_384 {
        return f64::INFINITY;
    }
    if x < -745.2 {
        return 0.0;
    }
    let count = (x * std::f64::consts::LOG2_E).round();
    let reduced = (x - count * LN2_HIGH) - count * LN2_LOW;
    // Taylor series to degree 13 in nested form; |reduced| ≤ 0.347 so the truncation
    // error is below 5e-18.
    let mut series = 1.0;
    for degree in (1..=13).rev() {
        series = 1.0 + reduced * series / degree as f64;
    }
    // Split the power of two so neither factor leaves the normal range.
    let count = count as i64;
    let first = count / 2;
    let second = count - first;
    series * power_of_two(first) * power_of_two(second)
}

/// Natural logarithm of `x`; `NaN` for negative `x`, `-inf` for zero.
pub fn ln(x: f64) -> f64 {
    if x.is_nan() || x < 0.0 {
        return f64::NAN;
    }
    if x == 0.0 {
        return f64::NEG_INFINITY;
    }
    if x == f64::INFINITY {
        return f64::INFINITY;
    }
    let (scaled, mut exponent) = if x < f64::MIN_POSITIVE {
        // Subnormal: lift into the normal range first.
        (x * power_of_two(54), -54_i64)
    } else {
        (x, 0)
    };
    let bits = scaled.to_bits();
    exponent += ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut mantissa = f64::from_bits((bits & 0x000F_FFFF_FFFF_FFFF) | (1023_u64 << 52));
    if mantissa > std::f64::consts::SQRT_2 {
        mantissa *= 0.5;
        exponent += 1;
    }
    // ln m = 2 atanh(s) with s = (m − 1)/(m + 1), |s| ≤ 0.172: the odd series to s²¹.
    let s = (mantissa - 1.0) / (mantissa + 1.0);
    let s_squared = s * s;
    let mut series = 0.0;
    for term in (0..=10).rev() {
        series = 1.0 / (2 * term + 1) as f64 + s_squared * series;
    }
    let exponent = exponent as f64;
    exponent * LN2_HIGH + (exponent * LN2_LOW + 2.0 * s * series)
}

/// Modified Bessel function of the second kind, order one, K₁(x), for x > 0
/// (Abramowitz & Stegun 9.8.7 for x ≤ 2, 9.8.8 above; relative error below 2.2e-7).
/// Returns `NaN` for x ≤ 0 or NaN.
pub fn bessel_k1(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return f64::NAN;
    }
    if x <= 2.0 {
        let t = x / 3.75;
        let t2 = t * t;
        // A&S 9.8.3: I₁(x)/x.
        let i1_over_x = 0.5
            + t2 * (0.878_905_94
                + t2 * (0.514_988_69
                    + t2 * (0.150_849_34 + t2 * (0.026_587_33 + t2 * (0.003_015_32 + t2 * 0.000_324_11)))));
        let i1 = x * i1_over_x;
        let y = 0.25 * x * x;
        let x_k1 = x * ln(0.5 * x) * i1
            + 1.0
            + y * (0.154_431_44
                + y * (-0.672_785_79
                    + y * (-0.181_568_97 + y * (-0.019_194_02 + y * (-0.001_104_04 + y * (-0.000_046_86))))));
        x_k1 / x
    } else {
        let u = 2.0 / x;
        let polynomial = 1.253_314_14
            + u * (0.234_986_19
                + u * (-0.036_556_20
                    + u * (0.015_042_68 + u * (-0.007_803_53 + u * (0.003_256_14 + u * (-0.000_682_45))))));
        polynomial * exp(-x) / x.sqrt()
    }
}

#[cfg(test)]
// The platform's functions are the tests' independent reference (or a test input), not course output.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Distance in units of the last place, for agreement checks against the platform.
    fn ulps_apart(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        let to_ordered = |v: f64| {
            let bits = v.to_bits() as i64;
            if bits < 0 { i64::MIN - bits } else { bits }
        };
        (to_ordered(a) - to_ordered(b)).unsigned_abs()
    }

    /// Agreement with the platform's (nearly correctly rounded) functions: within two
    /// units in the last place away from zeros, and 2.3e-16 absolute everywhere (near a
    /// zero the relative error is meaningless).
    fn assert_close_to_platform(x: f64) {
        let (cos, sin) = cos_sin(x);
        for (ours, platform) in [(cos, x.cos()), (sin, x.sin())] {
            assert!((ours - platform).abs() <= 2.3e-16, "x = {x}");
            if platform.abs() > 1e-3 {
                assert!(ulps_apart(ours, platform) <= 2, "x = {x}");
            }
        }
    }

    #[test]
    fn cos_sin_match_the_platform_on_a_grid() {
        for step in -20_000..=20_000 {
            assert_close_to_platform(step as f64 * 0.000_5 * std::f64::consts::PI);
        }
    }

    #[test]
    fn cos_sin_of_exact_quarter_turns() {
        assert_eq!(cos_sin(0.0), (1.0, 0.0));
        let (cos, sin) = cos_sin(std::f64::consts::FRAC_PI_2);
        assert!(cos.abs() < 1e-16 && sin == 1.0);
        // sin of the double nearest π is 1.22e-16, not 0.
        let (cos, sin) = cos_sin(-std::f64::consts::PI);
        assert!(cos == -1.0 && (sin + 1.2246467991473532e-16).abs() < 1e-31);
    }

    #[test]
    fn turn_fraction_reduces_large_numerators_exactly() {
        let (cos_a, sin_a) = cos_sin_of_turn_fraction(7 + 1_000_000 * 13, 13);
        let (cos_b, sin_b) = cos_sin_of_turn_fraction(7, 13);
        assert_eq!((cos_a, sin_a), (cos_b, sin_b));
        let expected = std::f64::consts::TAU * 7.0 / 13.0;
        assert!((cos_b - expected.cos()).abs() < 2e-16);
        assert!((sin_b - expected.sin()).abs() < 2e-16);
    }

    #[test]
    fn non_finite_arguments_give_nan_not_a_panic() {
        assert!(cos_sin(f64::NAN).0.is_nan());
        assert!(cos_sin(f64::INFINITY).1.is_nan());
        assert!(exp(f64::NAN).is_nan());
        assert_eq!(exp(1000.0), f64::INFINITY);
        assert_eq!(exp(-1000.0), 0.0);
        assert!(ln(-1.0).is_nan());
        assert_eq!(ln(0.0), f64::NEG_INFINITY);
        assert!(bessel_k1(0.0).is_nan());
    }

    #[test]
    fn exp_and_ln_of_simple_values() {
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(ln(1.0), 0.0);
        assert!(ulps_apart(exp(1.0), std::f64::consts::E) <= 1);
        assert!(ulps_apart(ln(2.0), std::f64::consts::LN_2) <= 1);
        assert!(ulps_apart(ln(10.0), std::f64::consts::LN_10) <= 1);
    }

    #[test]
    fn bessel_k1_matches_high_precision_values() {
        // Reference values from mpmath (30 digits) `besselk(1, x)`.
        let reference = [
            (0.01, 99.97389411829624),
            (0.1, 9.853844780870606),
            (0.5, 1.656441120003301),
            (1.0, 0.6019072301972346),
            (1.5, 0.2773878004568438),
            (2.0, 0.139_865_881_816_522_43),
            (2.5, 0.07389081634774707),
            (4.0, 0.012_483_498_887_268_431),
            (8.0, 0.000_155_369_211_805_001_13),
            (20.0, 5.883057969557038e-10),
        ];
        for (x, expected) in reference {
            let relative = (bessel_k1(x) - expected).abs() / expected;
            assert!(relative < 2.2e-7, "K1({x}) relative error {relative}");
        }
    }

    proptest! {
        #[test]
        fn exp_agrees_with_the_platform(x in -700.0_f64..700.0) {
            prop_assert!(ulps_apart(exp(x), x.exp()) <= 2);
        }

        #[test]
        fn ln_agrees_with_the_platform(x in 1e-300_f64..1e300) {
            prop_assert!(ulps_apart(ln(x), x.ln()) <= 2);
        }

        #[test]
        fn cos_sin_agree_with_the_platform(x in -1.0e5_f64..1.0e5) {
            assert_close_to_platform(x);
        }

        #[test]
        fn ln_inverts_exp(x in -700.0_f64..700.0) {
            prop_assert!((ln(exp(x)) - x).abs() <= 4.0 * f64::EPSILON * x.abs().max(1.0));
        }
    }
}
