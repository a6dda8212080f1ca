//! Axis ranges and tick labels: padded linear ranges, whole-decade log ranges, and numbers
//! written the way an engineer writes them (`0.25`, `1500`, `2e-5`, `10⁴`).

use super::error::PlotError;

/// The range `[low, high]` of the finite values, `None` if there are none.
pub fn extent(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values.into_iter().filter(|v| v.is_finite()).fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// A linear axis range around `[low, high]` with `fraction` of the span added on each
/// side; a zero span is widened so the axis is never empty.
pub fn padded(low: f64, high: f64, fraction: f64, what: &str) -> Result<(f64, f64), PlotError> {
    if !(low.is_finite() && high.is_finite()) {
        return Err(PlotError::NotFinite { what: what.to_string() });
    }
    let (low, high) = if low <= high { (low, high) } else { (high, low) };
    let span = high - low;
    let pad = if span > 0.0 { span * fraction } else { low.abs().max(1.0) * 0.1 };
    let range = (low - pad, high + pad);
    if range.0.is_finite() && range.1.is_finite() && range.0 < range.1 {
        Ok(range)
    } else {
        Err(PlotError::NotFinite { what: what.to_string() })
    }
}

/// A log axis range of whole decades covering the positive `[low, high]`.
pub fn decades(low: f64, high: f64, what: &str) -> Result<(f64, f64), PlotError> {
    if !(low.is_finite() && high.is_finite() && low > 0.0 && high > 0.0) {
        return Err(PlotError::NotFinite { what: what.to_string() });
    }
    let lo = 10f64.powi(low.log10().floor() as i32);
    let mut hi = 10f64.powi(high.log10().ceil() as i32);
    if hi <= lo {
        hi = lo * 10.0;
    }
    Ok((lo, hi))
}

/// Up to about `count` round values from 0 to `high` (steps of 1, 2 or 5 times a power of
/// ten), for a scale drawn by hand.
pub fn round_ticks(high: f64, count: usize) -> Vec<f64> {
    if !(high.is_finite() && high > 0.0) || count == 0 {
        return vec![0.0];
    }
    let rough = high / count as f64;
    let power = 10f64.powf(rough.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * power).find(|s| *s >= rough).unwrap_or(10.0 * power);
    (0..).map(|k| k as f64 * step).take_while(|v| *v <= high * (1.0 + 1e-12)).collect()
}

/// A tick label: at most four significant digits, no trailing zeros, exponent form only for
/// very small or very large numbers.
pub fn tick(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return if value == 0.0 { "0".into() } else { format!("{value}") };
    }
    let magnitude = value.abs();
    if (1e-3..1e6).contains(&magnitude) {
        let decimals = (3 - magnitude.log10().floor() as i32).clamp(0, 6) as usize;
        let text = format!("{value:.decimals$}");
        trim_zeros(&text)
    } else {
        let text = format!("{value:.2e}");
        match text.split_once('e') {
            Some((mantissa, exponent)) => format!("{}e{exponent}", trim_zeros(mantissa)),
            None => text,
        }
    }
}

/// A tick label on a log axis: powers of ten as `10ⁿ`, others as [`tick`].
pub fn log_tick(value: f64) -> String {
    if value > 0.0 && value.is_finite() {
        let exponent = value.log10().round();
        if (value / 10f64.powf(exponent) - 1.0).abs() < 1e-9 {
            return format!("10{}", superscript(exponent as i32));
        }
    }
    tick(value)
}

fn trim_zeros(text: &str) -> String {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text.to_string()
    }
}

/// An integer in superscript digits: `-3` → `⁻³`.
pub fn superscript(n: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut out = String::new();
    if n < 0 {
        out.push('⁻');
    }
    for c in n.unsigned_abs().to_string().chars() {
        out.push(DIGITS[c.to_digit(10).unwrap_or(0) as usize]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_read_like_an_engineer_writes_them() {
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(0.25), "0.25");
        assert_eq!(tick(1500.0), "1500");
        assert_eq!(tick(-2.5), "-2.5");
        assert_eq!(tick(0.30000000000000004), "0.3");
        assert_eq!(tick(2e-5), "2e-5");
        assert_eq!(tick(1.25e7), "1.25e7");
        assert_eq!(log_tick(1e4), "10⁴");
        assert_eq!(log_tick(1e-3), "10⁻³");
        assert_eq!(log_tick(1.0), "10⁰");
        assert_eq!(log_tick(2e4), "20000");
        assert_eq!(log_tick(2e7), "2e7");
    }

    #[test]
    fn round_ticks_are_round() {
        assert_eq!(round_ticks(53.0, 4), vec![0.0, 20.0, 40.0]);
        assert_eq!(round_ticks(1.0, 4), vec![0.0, 0.5, 1.0]);
        assert_eq!(round_ticks(0.0, 4), vec![0.0]);
    }

    #[test]
    fn ranges_are_never_empty() {
        assert_eq!(padded(0.0, 10.0, 0.05, "y").unwrap(), (-0.5, 10.5));
        let (lo, hi) = padded(3.0, 3.0, 0.05, "y").unwrap();
        assert!(lo < 3.0 && hi > 3.0);
        assert!(padded(f64::NAN, 1.0, 0.05, "y").is_err());
        assert_eq!(decades(3.0, 4000.0, "x").unwrap(), (1.0, 10000.0));
        assert_eq!(decades(100.0, 100.0, "x").unwrap(), (100.0, 1000.0));
        assert!(decades(0.0, 1.0, "x").is_err());
        assert_eq!(extent([1.0, f64::NAN, -2.0]), Some((-2.0, 1.0)));
        assert_eq!(extent([f64::NAN]), None);
    }
}
