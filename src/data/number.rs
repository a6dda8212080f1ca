//! The one number formatter of `stow`: every number it writes, to a file or a message, is
//! written here, in one of four forms ([`NumberFormat`]).
//!
//! - **Exact** (files and messages): the shortest text that reads back to the same bits,
//!   in exponent form outside a window of plain decimals (`1e17`, `2.5e-9`, `inf`). The
//!   window is the format's: a sweep's CSV and the messages switch outside `1e-4 ..1e9`
//!   ([`NumberFormat::EXACT`]) so that no message prints 300 digits; a motion table
//!   outside `1e-5 ..1e16` ([`NumberFormat::MOTION_TABLE`]). Both read back bit for bit.
//! - **Approximate** (messages' estimates): rounded to a few significant digits, then
//!   shown exactly (`1e15`, `3.3e-15`, `2.94e4`), so that a rounded figure does not pass for
//!   an exact one.
//! - **Table** (the HTML report): a fixed number of significant digits, trailing zeros
//!   kept so a column lines up (`906.400`), exponent form outside `1e-3 ..1e6`.
//! - **Fortran** (RPC III headers): the shortest exact mantissa with a point and a signed
//!   two-digit exponent (`1.0E-03`), as the format's other readers expect.
//!
//! Pinned files (the course, sweeps, RPC III headers) depend on these bytes: change a form
//! only with the tests that pin them.

use std::fmt::Write as _;
use std::ops::Range;

/// How to write a number; see the module docs.
#[derive(Debug, Clone, PartialEq)]
pub enum NumberFormat {
    /// The shortest text that reads back exactly; plain decimals for magnitudes in `plain`
    /// (and zero), exponent form otherwise.
    Exact {
        /// The magnitudes written as plain decimals.
        plain: Range<f64>,
    },
    /// Rounded to `significant` digits, then written as [`NumberFormat::EXACT`].
    Approximate {
        /// Significant digits kept (at least 1).
        significant: usize,
    },
    /// `significant` digits, trailing zeros kept, exponent form outside `1e-3 ..1e6`.
    Table {
        /// Significant digits shown (at least 1).
        significant: usize,
    },
    /// The shortest exact mantissa, a point in it, and a signed two-digit exponent.
    Fortran,
}

impl NumberFormat {
    /// Messages and a sweep's CSV: exact, plain decimals for `1e-4 ..1e9`.
    pub const EXACT: NumberFormat = NumberFormat::Exact { plain: 1e-4..1e9 };
    /// A motion table's CSV: exact, plain decimals for `1e-5 ..1e16`.
    pub const MOTION_TABLE: NumberFormat = NumberFormat::Exact { plain: 1e-5..1e16 };
}

/// `value` written in `format`.
pub fn format_number(value: f64, format: &NumberFormat) -> String {
    let mut text = String::new();
    write_number(&mut text, value, format);
    text
}

/// Appends `value` written in `format` to `out` (for writers that reuse one buffer).
pub fn write_number(out: &mut String, value: f64, format: &NumberFormat) {
    // Writing to a String cannot fail, so every fmt::Result below is Ok.
    match format {
        NumberFormat::Exact { plain } => {
            let magnitude = value.abs();
            let _ = if magnitude == 0.0 || plain.contains(&magnitude) {
                write!(out, "{value}")
            } else {
                write!(out, "{value:e}")
            };
        }
        NumberFormat::Approximate { significant } => {
            if !value.is_finite() || value == 0.0 {
                return write_number(out, value, &NumberFormat::EXACT);
            }
            let decimals = significant.saturating_sub(1);
            let text = format!("{value:.decimals$e}");
            // The shortest form of the rounded value: `1.00e15` is `1e15`.
            match text.parse::<f64>() {
                Ok(rounded) => write_number(out, rounded, &NumberFormat::EXACT),
                Err(_) => out.push_str(&text),
            }
        }
        NumberFormat::Table { significant } => {
            if value == 0.0 || !value.is_finite() {
                let _ = if value == 0.0 { write!(out, "0") } else { write!(out, "{value}") };
                return;
            }
            let magnitude = value.abs();
            let last = significant.saturating_sub(1) as i32;
            let _ = if (1e-3..1e6).contains(&magnitude) {
                let decimals = (last - magnitude.log10().floor() as i32).max(0) as usize;
                write!(out, "{value:.decimals$}")
            } else {
                let decimals = last as usize;
                write!(out, "{value:.decimals$e}")
            };
        }
        NumberFormat::Fortran => {
            let text = format!("{value:E}");
            let (mantissa, exponent) = text.split_once('E').unwrap_or((text.as_str(), "0"));
            let exponent: i32 = exponent.parse().unwrap_or(0);
            let sign = if exponent < 0 { '-' } else { '+' };
            let magnitude = exponent.unsigned_abs();
            let point = if mantissa.contains('.') { "" } else { ".0" };
            let _ = write!(out, "{mantissa}{point}E{sign}{magnitude:02}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_numbers_read_back_and_switch_to_exponents_outside_their_window() {
        let exact = |v| format_number(v, &NumberFormat::EXACT);
        assert_eq!(exact(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(exact(1e17), "1e17");
        assert_eq!(exact(2.5e-9), "2.5e-9");
        assert_eq!(exact(1e300), "1e300");
        assert_eq!((exact(f64::INFINITY), exact(f64::NEG_INFINITY)), ("inf".into(), "-inf".into()));
        assert_eq!(exact(-0.0), "-0");
        let table = |v| format_number(v, &NumberFormat::MOTION_TABLE);
        assert_eq!(
            (table(1e15), table(1e16), table(2e-5), table(2e-6)),
            ("1000000000000000".into(), "1e16".into(), "0.00002".into(), "2e-6".into())
        );
    }

    #[test]
    fn approximate_numbers_have_their_significant_digits_and_no_more() {
        let approx = |v| format_number(v, &NumberFormat::Approximate { significant: 3 });
        assert_eq!(
            (approx(1.0004e15), approx(3.3e-15), approx(29_417.0)),
            ("1e15".into(), "3.3e-15".into(), "29400".into())
        );
        assert_eq!(approx(f64::INFINITY), "inf");
    }

    #[test]
    fn table_numbers_keep_their_trailing_zeros() {
        let six = |v| format_number(v, &NumberFormat::Table { significant: 6 });
        assert_eq!(six(906.4), "906.400");
        assert_eq!(six(0.266467), "0.266467");
        assert_eq!(six(2.1e11), "2.10000e11");
        assert_eq!(six(0.0), "0");
    }

    #[test]
    fn fortran_numbers_have_a_point_and_a_signed_two_digit_exponent() {
        let fortran = |v| format_number(v, &NumberFormat::Fortran);
        assert_eq!(
            (fortran(0.001), fortran(1.0), fortran(-2.5e12)),
            ("1.0E-03".into(), "1.0E+00".into(), "-2.5E+12".into())
        );
    }
}
