//! Measures of a sampled signal that a fit matches: linear interpolation onto another
//! signal's times, the peak, and the first frequency of the settling response; and the
//! comparison of a model's signal with a reference's on those measures.
//!
//! **The first frequency** of a contact-force history is the frequency of its settling
//! oscillation, measured by zero crossings:
//!
//! 1. the *settling window* starts after the last sample at or below 1 % of the peak (the
//!    last lift-off: a contact force is 0 while the cargo flies; the margin lets a measured
//!    force with noise count as zero), or at the first sample if the force never drops so
//!    low;
//! 2. the *final mean* is the mean of the window's second half (by samples);
//! 3. a *crossing* of the deviation `x − mean` is counted when the deviation passes from
//!    below `−h` to above `+h`, or back, with the hysteresis `h` = 10 % of the window's largest
//!    deviation, so ripple of a higher mode and noise near zero do not count; its time is the
//!    last zero of the deviation before it reached the band, by linear interpolation;
//! 4. with crossings at `t_1 < ... < t_n`, `n` odd (the last is dropped if their number is
//!    even, so the first and the last cross in the same direction and an error in the mean,
//!    which shifts rising and falling crossings apart, cancels) and `n ≥ 3` (one whole
//!    period), the frequency is `(n − 1) / (2 (t_n − t_1))`: whole periods over their span.
//!
//! For a damped oscillation this is its damped frequency (checked against the closed form
//! in the tests). A signal whose window holds fewer than three crossings has no first
//! frequency.
//!
//! Nothing here knows of runs or files: slices in, numbers out.

use std::fmt;

/// The fraction of the peak at or below which a force counts as zero (a lift-off).
pub const LIFT_OFF_FRACTION: f64 = 0.01;

/// The hysteresis of a crossing, as a fraction of the largest deviation in the window.
pub const HYSTERESIS_FRACTION: f64 = 0.10;

/// A sampled signal: times (s, increasing) and values.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Sample times, s, strictly increasing.
    pub times: Vec<f64>,
    /// One value per time.
    pub values: Vec<f64>,
    /// The largest value and its time on the continuous solution, when the series is a
    /// run's output (a peak between samples is still its peak); `None` for sampled data.
    pub max: Option<(f64, f64)>,
}

/// Why a signal has no measure.
#[derive(Debug, Clone, PartialEq)]
pub enum SignalError {
    /// The signal has no samples.
    Empty,
    /// Its largest value is not positive: there is no load to measure.
    NoPositivePeak,
    /// It ends at or below the lift-off level: there is no settling to measure.
    EndsFree {
        /// When it last lifted off, s.
        time: f64,
    },
    /// The settling window has fewer than three crossings.
    TooFewCrossings {
        /// The crossings found.
        crossings: usize,
        /// The start of the settling window, s.
        window_start: f64,
    },
}

impl fmt::Display for SignalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SignalError::Empty => write!(f, "the signal has no samples"),
            SignalError::NoPositivePeak => {
                write!(f, "the signal is never positive: there is no load to measure")
            }
            SignalError::EndsFree { time } => write!(
                f,
                "the force is zero from t = {time:.6} s to the end: the cargo does not settle, so there is no settling frequency"
            ),
            SignalError::TooFewCrossings { crossings, window_start } => write!(
                f,
                "the settling response after t = {window_start:.6} s crosses its final mean {crossings} times; a frequency needs at least 3 (one period): run longer or sample finer"
            ),
        }
    }
}

/// The settling response of a signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settling {
    /// Where the settling window starts (the last lift-off), s.
    pub window_start: f64,
    /// The final mean the crossings are counted about.
    pub mean: f64,
    /// The number of crossings used (odd).
    pub crossings: usize,
    /// The first and last crossing, s.
    pub first_crossing: f64,
    /// The last crossing, s.
    pub last_crossing: f64,
    /// The first frequency, Hz.
    pub frequency: f64,
}

/// The value of `series` at `t` by linear interpolation; `None` outside its time range.
/// `hint` is where to start looking (the index found last time), for a monotone scan.
pub fn interpolate(series: &Series, t: f64, hint: &mut usize) -> Option<f64> {
    let (times, values) = (&series.times, &series.values);
    let n = times.len().min(values.len());
    if n == 0 || !(t >= times[0] && t <= times[n - 1]) {
        return None;
    }
    let mut i = (*hint).min(n - 1);
    if times[i] > t {
        i = times[..n].partition_point(|&x| x <= t).saturating_sub(1);
    }
    while i + 1 < n && times[i + 1] <= t {
        i += 1;
    }
    *hint = i;
    if i + 1 >= n || times[i] == t {
        return Some(values[i]);
    }
    let (t0, t1) = (times[i], times[i + 1]);
    let w = (t - t0) / (t1 - t0);
    Some(values[i] + w * (values[i + 1] - values[i]))
}

/// The largest value and its time: the continuous solution's when known, else the
/// largest sample's.
pub fn peak(series: &Series) -> Option<(f64, f64)> {
    if series.max.is_some() {
        return series.max;
    }
    series.times.iter().zip(&series.values).fold(None, |best: Option<(f64, f64)>, (&t, &v)| match best {
        Some((_, b)) if v.is_nan() || v <= b => best,
        _ => Some((t, v)),
    })
}

/// The settling response and its first frequency (see the module docs).
pub fn settling(series: &Series) -> Result<Settling, SignalError> {
    let n = series.times.len().min(series.values.len());
    if n == 0 {
        return Err(SignalError::Empty);
    }
    let (_, peak_value) = peak(series).ok_or(SignalError::Empty)?;
    if peak_value.is_nan() || peak_value <= 0.0 {
        return Err(SignalError::NoPositivePeak);
    }
    let (times, values) = (&series.times[..n], &series.values[..n]);
    let zero_level = LIFT_OFF_FRACTION * peak_value;
    let start = match values.iter().rposition(|&v| v <= zero_level) {
        Some(i) if i + 1 >= n => {
            return Err(SignalError::EndsFree { time: last_lift_off(values, zero_level, times) });
        }
        Some(i) => i + 1,
        None => 0,
    };
    let window = &values[start..];
    let window_times = &times[start..];
    let half = &window[window.len() / 2..];
    let mean = half.iter().sum::<f64>() / half.len() as f64;
    let largest = window.iter().fold(0.0_f64, |m, &v| m.max((v - mean).abs()));
    let band = HYSTERESIS_FRACTION * largest;

    let mut crossings: Vec<f64> = Vec::new();
    // The side of the band the deviation was last on: +1 above, -1 below, 0 not yet.
    let mut side = 0i8;
    let mut last_zero = window_times[0];
    for i in 0..window.len() {
        let d = window[i] - mean;
        if i > 0 {
            let d0 = window[i - 1] - mean;
            if (d0 < 0.0) != (d < 0.0) {
                let (t0, t1) = (window_times[i - 1], window_times[i]);
                last_zero = t0 + (t1 - t0) * (d0 / (d0 - d));
            }
        }
        let now = if d > band {
            1
        } else if d < -band {
            -1
        } else {
            0
        };
        if now != 0 && now != side {
            if side != 0 {
                crossings.push(last_zero);
            }
            side = now;
        }
    }
    let window_start = window_times[0];
    let found = crossings.len();
    if found.is_multiple_of(2) {
        crossings.pop();
    }
    if crossings.len() < 3 {
        return Err(SignalError::TooFewCrossings { crossings: found, window_start });
    }
    let (first, last) = (crossings[0], crossings[crossings.len() - 1]);
    Ok(Settling {
        window_start,
        mean,
        crossings: crossings.len(),
        first_crossing: first,
        last_crossing: last,
        frequency: (crossings.len() - 1) as f64 / (2.0 * (last - first)),
    })
}

/// The time of the last rise above the zero level before a final stretch at or below it.
fn last_lift_off(values: &[f64], zero_level: f64, times: &[f64]) -> f64 {
    let i = values.iter().rposition(|&v| v > zero_level).map_or(0, |i| i + 1);
    times[i.min(times.len() - 1)]
}

/// How a model's signal compares with a reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The reference samples inside the model's time range, compared.
    pub samples: usize,
    /// The RMS of the model minus the reference at the reference's times.
    pub rms_error: f64,
    /// The RMS of the reference at those times.
    pub rms_reference: f64,
    /// The model's peak and the reference's.
    pub peak_model: f64,
    /// The reference's peak.
    pub peak_reference: f64,
    /// The model's first frequency, Hz, or why it has none.
    pub frequency_model: Result<f64, SignalError>,
    /// The reference's first frequency, Hz, or why it has none.
    pub frequency_reference: Result<f64, SignalError>,
}

impl Comparison {
    /// `rms_error / rms_reference`.
    pub fn relative_rms(&self) -> f64 {
        self.rms_error / self.rms_reference
    }

    /// `(model − reference) / reference`, percent.
    pub fn peak_error_pct(&self) -> f64 {
        (self.peak_model / self.peak_reference - 1.0) * 100.0
    }

    /// `(model − reference) / reference`, percent, when both have a first frequency.
    pub fn frequency_error_pct(&self) -> Option<f64> {
        match (&self.frequency_model, &self.frequency_reference) {
            (Ok(m), Ok(r)) => Some((m / r - 1.0) * 100.0),
            _ => None,
        }
    }
}

/// What a reference must have for a comparison.
#[derive(Debug, Clone, PartialEq)]
pub enum CompareError {
    /// Fewer than two reference samples lie inside the model's time range.
    NoOverlap {
        /// The model's time range, s.
        model_start: f64,
        /// Its end, s.
        model_end: f64,
    },
    /// The reference's peak is not positive.
    ReferencePeak,
}

impl fmt::Display for CompareError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CompareError::NoOverlap { model_start, model_end } => write!(
                f,
                "fewer than two reference samples lie in the run's time range {model_start} s to {model_end} s"
            ),
            CompareError::ReferencePeak => {
                write!(f, "the reference is never positive: a peak error needs a positive peak")
            }
        }
    }
}

/// What is known of a reference before any run: its peak and first frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// The signal.
    pub series: Series,
    /// Its peak value.
    pub peak: f64,
    /// Its RMS.
    pub rms: f64,
    /// Its first frequency, Hz, or why it has none.
    pub frequency: Result<f64, SignalError>,
}

impl Reference {
    /// Measures a reference signal.
    pub fn new(series: Series) -> Result<Reference, CompareError> {
        let peak = match peak(&series) {
            Some((_, p)) if p > 0.0 => p,
            _ => return Err(CompareError::ReferencePeak),
        };
        let frequency = settling(&series).map(|s| s.frequency);
        let n = series.values.len().max(1) as f64;
        let rms = (series.values.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
        Ok(Reference { series, peak, rms, frequency })
    }

    /// Compares a model's signal with this reference: the model interpolated at the
    /// reference's times inside the model's range.
    pub fn compare(&self, model: &Series) -> Result<Comparison, CompareError> {
        let (mut sum_sq, mut sum_ref_sq, mut count) = (0.0, 0.0, 0usize);
        let mut hint = 0;
        for (&t, &r) in self.series.times.iter().zip(&self.series.values) {
            if let Some(m) = interpolate(model, t, &mut hint) {
                sum_sq += (m - r) * (m - r);
                sum_ref_sq += r * r;
                count += 1;
            }
        }
        if count < 2 {
            return Err(CompareError::NoOverlap {
                model_start: model.times.first().copied().unwrap_or(0.0),
                model_end: model.times.last().copied().unwrap_or(0.0),
            });
        }
        let peak_model = peak(model).map_or(f64::NAN, |(_, p)| p);
        Ok(Comparison {
            samples: count,
            rms_error: (sum_sq / count as f64).sqrt(),
            rms_reference: (sum_ref_sq / count as f64).sqrt(),
            peak_model,
            peak_reference: self.peak,
            frequency_model: settling(model).map(|s| s.frequency),
            frequency_reference: self.frequency.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampled(dt: f64, end: f64, f: impl Fn(f64) -> f64) -> Series {
        let n = (end / dt).round() as usize + 1;
        let times: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let values = times.iter().map(|&t| f(t)).collect();
        Series { times, values, max: None }
    }

    #[test]
    fn interpolation_is_exact_on_a_line_and_none_outside() {
        let s = Series { times: vec![0.0, 1.0, 3.0], values: vec![1.0, 3.0, 7.0], max: None };
        let mut hint = 0;
        assert_eq!(interpolate(&s, 0.5, &mut hint), Some(2.0));
        assert_eq!(interpolate(&s, 2.0, &mut hint), Some(5.0));
        assert_eq!(interpolate(&s, 3.0, &mut hint), Some(7.0));
        // Going back works too (the hint is only a start).
        assert_eq!(interpolate(&s, 0.25, &mut hint), Some(1.5));
        assert_eq!(interpolate(&s, -0.1, &mut hint), None);
        assert_eq!(interpolate(&s, 3.1, &mut hint), None);
        assert_eq!(interpolate(&s, f64::NAN, &mut hint), None);
    }

    #[test]
    fn damped_oscillation_gives_its_damped_frequency() {
        // x(t) = 900 + 500 e^{-ζωt} cos(ω_d t): a settled load with a decaying ring.
        let (f_n, zeta) = (12.0_f64, 0.08_f64);
        let omega = 2.0 * std::f64::consts::PI * f_n;
        let omega_d = omega * (1.0 - zeta * zeta).sqrt();
        let s = sampled(1e-4, 1.5, |t| 900.0 + 500.0 * (-zeta * omega * t).exp() * (omega_d * t).cos());
        let m = settling(&s).unwrap();
        let f_d = omega_d / (2.0 * std::f64::consts::PI);
        assert!((m.frequency / f_d - 1.0).abs() < 1e-3, "{} vs {f_d}", m.frequency);
        assert_eq!(m.window_start, 0.0);
        assert!(m.crossings >= 3);
    }

    #[test]
    fn the_window_starts_after_the_last_lift_off() {
        // A flight (zero force) until 0.3 s at 40 Hz ringing before it, then a 10 Hz settle.
        let s = sampled(1e-4, 2.0, |t| {
            if t < 0.2 {
                300.0 * (1.0 + (2.0 * std::f64::consts::PI * 40.0 * t).sin())
            } else if t < 0.3 {
                0.0
            } else {
                let u = t - 0.3;
                900.0 * (1.0 - (-3.0 * u).exp() * (2.0 * std::f64::consts::PI * 10.0 * u).cos())
            }
        });
        let m = settling(&s).unwrap();
        // The settle starts from zero force at 0.3 s; the window starts at the first sample
        // above 1 % of the peak, a few milliseconds later.
        assert!(m.window_start > 0.3 && m.window_start < 0.31, "{}", m.window_start);
        let peak_value = peak(&s).unwrap().1;
        let before = s.times.iter().position(|&t| t == m.window_start).unwrap() - 1;
        assert!(s.values[before] <= LIFT_OFF_FRACTION * peak_value);
        assert!((m.frequency - 10.0).abs() < 0.01, "{}", m.frequency);
    }

    #[test]
    fn ripple_inside_the_band_does_not_count() {
        // A 5 Hz oscillation about a load of 2 with a small 200 Hz ripple: the ripple
        // crosses the mean often near each slow crossing, but never leaves the 10 % band by
        // itself.
        let s = sampled(1e-4, 1.0, |t| {
            let w = 2.0 * std::f64::consts::PI;
            2.0 + (w * 5.0 * t).sin() + 0.05 * (w * 200.0 * t).sin()
        });
        let m = settling(&s).unwrap();
        assert!((m.frequency - 5.0).abs() < 0.02, "{}", m.frequency);
    }

    #[test]
    fn no_frequency_without_settling() {
        let flying = sampled(1e-3, 1.0, |t| if t < 0.5 { 100.0 } else { 0.0 });
        assert!(matches!(settling(&flying), Err(SignalError::EndsFree { .. })));
        let flat = sampled(1e-3, 1.0, |_| 5.0);
        assert!(matches!(settling(&flat), Err(SignalError::TooFewCrossings { crossings: 0, .. })));
        let negative = sampled(1e-3, 1.0, |_| -5.0);
        assert_eq!(settling(&negative), Err(SignalError::NoPositivePeak));
        assert_eq!(settling(&Series { times: vec![], values: vec![], max: None }), Err(SignalError::Empty));
    }

    #[test]
    fn comparison_of_a_signal_with_itself_is_exact() {
        let s = sampled(1e-4, 1.0, |t| 900.0 + 300.0 * (-2.0 * t).exp() * (60.0 * t).cos());
        let r = Reference::new(s.clone()).unwrap();
        let c = r.compare(&s).unwrap();
        assert_eq!(c.rms_error, 0.0);
        assert_eq!(c.peak_error_pct(), 0.0);
        assert_eq!(c.frequency_error_pct(), Some(0.0));
        assert_eq!(c.samples, s.times.len());
    }

    #[test]
    fn comparison_at_other_times_uses_interpolation() {
        // A model sampled at 1 ms against a reference at 0.25 ms of the same straight line:
        // interpolation is exact, so the error is rounding only.
        let model = sampled(1e-3, 1.0, |t| 100.0 + 50.0 * t);
        let reference = Reference::new(sampled(2.5e-4, 1.2, |t| 100.0 + 50.0 * t)).unwrap();
        let c = reference.compare(&model).unwrap();
        assert!(c.rms_error < 1e-10, "{}", c.rms_error);
        // Reference samples after the model's end (1 s) are left out.
        assert_eq!(c.samples, 4001);
        let offset = sampled(1e-3, 1.0, |t| 102.0 + 50.0 * t);
        let c = reference.compare(&offset).unwrap();
        assert!((c.rms_error - 2.0).abs() < 1e-9);
    }

    #[test]
    fn comparison_needs_overlap() {
        let reference = Reference::new(sampled(1e-3, 1.0, |t| 1.0 + t)).unwrap();
        let late = Series { times: vec![2.0, 3.0], values: vec![1.0, 1.0], max: None };
        assert!(matches!(reference.compare(&late), Err(CompareError::NoOverlap { .. })));
        let negative = sampled(1e-3, 1.0, |_| -1.0);
        assert_eq!(Reference::new(negative), Err(CompareError::ReferencePeak));
    }
}
