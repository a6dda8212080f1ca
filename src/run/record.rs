//! What a run produces: the output time series, the events, the statistics; and the summary
//! numbers of each output.

use serde::Serialize;

use crate::ir::System;
pub use crate::ir::system::EventKind;
use crate::solve::{Method, Mode, Stats};

/// One event of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct EventRecord {
    /// When, s.
    pub time: f64,
    /// Which guard (contact).
    pub guard: usize,
    /// What happened.
    pub kind: EventKind,
    /// The contact particle's velocity just before, m/s.
    pub velocity_before: f64,
    /// ... and just after.
    pub velocity_after: f64,
    /// The impulse the impact passes between the particle and the shelf, N·s:
    /// `m_p |v⁺ − v⁻|` (0 for a lift-off, which has no jump).
    pub impulse: f64,
}

/// The record of one run.
#[derive(Debug, Clone)]
pub struct RunRecord {
    /// The recorded outputs: names, units and indices into the system's outputs.
    pub names: Vec<String>,
    /// Their units.
    pub units: Vec<String>,
    /// Which system outputs were recorded.
    pub columns: Vec<usize>,
    /// Sample times, s (empty when the run did not keep its samples).
    pub times: Vec<f64>,
    /// The number of samples taken (kept or not).
    pub samples: usize,
    /// One series per recorded output.
    pub series: Vec<Vec<f64>>,
    /// Every event, in order.
    pub events: Vec<EventRecord>,
    /// The integrator's counters.
    pub stats: Stats,
    /// The integration method of the run.
    pub method: Method,
    /// Why: `method = ...` as written, or what `auto` found.
    pub method_reason: String,
    /// The state the run started from.
    pub initial_state: Vec<f64>,
    /// The mode it started in.
    pub initial_mode: Mode,
    /// End time, s.
    pub t_end: f64,
    /// Wall time of the integration, s.
    pub solve_s: f64,
    /// The recorded outputs that were infinite or NaN at some sample, in column order.
    pub non_finite: Vec<NonFiniteOutput>,
    /// Per recorded output, the summary of the continuous solution: extremes from every
    /// local extremum and both sides of every event, mean and rms over the samples.
    pub summaries: Vec<OnlineSummary>,
    /// Per recorded output, its reversals in time order (`(t, value)`): the first value,
    /// every peak and valley of the continuous solution (between samples too, and the
    /// values on both sides of an event where it jumps), and the last value. What fatigue
    /// counts (docs/physics.md §9).
    pub reversals: Vec<Vec<(f64, f64)>>,
}

/// A recorded output that was infinite or NaN at some samples: how often, and the state at
/// the first such sample, from which [`super::explain_non_finite`] finds the operation that
/// made it.
#[derive(Debug, Clone, PartialEq)]
pub struct NonFiniteOutput {
    /// The record's column.
    pub column: usize,
    /// How many samples were not finite.
    pub count: usize,
    /// The time of the first, s.
    pub time: f64,
    /// The states there.
    pub state: Vec<f64>,
    /// The inputs there.
    pub inputs: Vec<f64>,
    /// The mode there.
    pub mode: Mode,
    /// The operation that is not finite there, when it is known without evaluating (a pole
    /// between samples, where the value at the located time is finite but unbounded nearby).
    pub origin: Option<crate::expr::ExprId>,
}

impl RunRecord {
    /// An empty record for the given output columns, with room for `count` samples; `None`
    /// when the memory for them cannot be had (an error for the caller to report, where a
    /// plain allocation would abort the process).
    pub fn new(system: &System, columns: &[usize], count: usize) -> Option<RunRecord> {
        let room = || {
            let mut v: Vec<f64> = Vec::new();
            v.try_reserve_exact(count).ok().map(|()| v)
        };
        let mut series = Vec::with_capacity(columns.len());
        for _ in columns {
            series.push(room()?);
        }
        Some(RunRecord {
            names: columns.iter().map(|&c| system.outputs[c].name.clone()).collect(),
            units: columns.iter().map(|&c| system.outputs[c].unit.clone()).collect(),
            columns: columns.to_vec(),
            times: room()?,
            samples: 0,
            series,
            events: Vec::new(),
            stats: Stats::default(),
            method: Method::Explicit,
            method_reason: String::new(),
            initial_state: Vec::new(),
            initial_mode: Mode::empty(system.modes.len()),
            t_end: 0.0,
            solve_s: 0.0,
            non_finite: Vec::new(),
            summaries: vec![OnlineSummary::default(); columns.len()],
            reversals: vec![Vec::new(); columns.len()],
        })
    }

    /// The reversals of the output with this system output index, if it was recorded.
    pub fn reversals_of(&self, output: usize) -> Option<&[(f64, f64)]> {
        self.columns.iter().position(|&c| c == output).map(|i| self.reversals[i].as_slice())
    }

    /// The summary of recorded column `column`.
    pub fn summary(&self, column: usize) -> OutputSummary {
        self.summaries[column].finish()
    }

    /// The series of the output with this system output index, if it was recorded.
    pub fn series_of(&self, output: usize) -> Option<&[f64]> {
        self.columns.iter().position(|&c| c == output).map(|i| self.series[i].as_slice())
    }

    /// The number of events of each kind per guard name: `(name.kind, count)`, sorted.
    pub fn event_counts(&self, system: &System) -> Vec<(String, usize)> {
        let mut counts: Vec<(String, usize)> = Vec::new();
        for e in &self.events {
            let name = format!("{}.{}", system.guards[e.guard].name, e.kind.name());
            match counts.iter_mut().find(|(n, _)| *n == name) {
                Some((_, c)) => *c += 1,
                None => counts.push((name, 1)),
            }
        }
        counts.sort();
        counts
    }

    /// The largest and the summed touchdown impulse of each guard that has touchdowns,
    /// `(guard, max, sum)` in guard order, N·s.
    pub fn impulses(&self, n_guards: usize) -> Vec<(usize, f64, f64)> {
        let mut out: Vec<Option<(f64, f64)>> = vec![None; n_guards];
        for e in self.events.iter().filter(|e| e.kind.is_impact()) {
            let (max, sum) = out[e.guard].get_or_insert((0.0, 0.0));
            *max = max.max(e.impulse);
            *sum += e.impulse;
        }
        out.into_iter().enumerate().filter_map(|(g, v)| v.map(|(m, s)| (g, m, s))).collect()
    }

    /// The time of the first touchdown, if any.
    pub fn first_touchdown(&self) -> Option<f64> {
        self.events.iter().find(|e| e.kind.is_impact()).map(|e| e.time)
    }
}

/// Summary numbers of one output, over its finite samples (an output that is infinite or
/// NaN at some samples is reported with a warning; see [`NonFiniteOutput`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OutputSummary {
    /// Largest sample.
    pub max: f64,
    /// Its time.
    pub t_max: f64,
    /// Smallest sample.
    pub min: f64,
    /// Its time.
    pub t_min: f64,
    /// Mean of the samples.
    pub mean: f64,
    /// Root mean square of the samples.
    pub rms: f64,
    /// The number of samples that were not finite (left out of the numbers above).
    pub non_finite: usize,
}

/// The summary of a series sampled at `times`, over its finite values. With none, every
/// number is NaN; an empty series has zeros.
pub fn summarize(times: &[f64], values: &[f64]) -> OutputSummary {
    if values.is_empty() {
        return OutputSummary {
            max: 0.0,
            t_max: 0.0,
            min: 0.0,
            t_min: 0.0,
            mean: 0.0,
            rms: 0.0,
            non_finite: 0,
        };
    }
    let mut s = OnlineSummary::default();
    for (&t, &v) in times.iter().zip(values) {
        s.sample(t, v);
    }
    s.finish()
}

/// The summary of one output, built while the run goes: the extremes over every point of the
/// continuous solution it is shown (samples, extrema, both sides of events), the mean and the
/// rms over the samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OnlineSummary {
    max: f64,
    t_max: f64,
    min: f64,
    t_min: f64,
    sum: f64,
    /// The sum of the values times [`SMALL`]: the mean when `sum` overflows (exact scaling
    /// by a power of two; such values are far from underflowing).
    sum_small: f64,
    /// The sum of squares over `scale²`.
    sum_sq: f64,
    /// The largest magnitude so far.
    scale: f64,
    samples: usize,
    non_finite: usize,
}

/// 2⁻⁶⁴: a sum of at most [`super::MAX_SAMPLES`] (2³⁰) values times this cannot overflow.
const SMALL: f64 = 1.0 / 18_446_744_073_709_551_616.0;

impl Default for OnlineSummary {
    fn default() -> Self {
        OnlineSummary {
            max: f64::NEG_INFINITY,
            t_max: f64::NAN,
            min: f64::INFINITY,
            t_min: f64::NAN,
            sum: 0.0,
            sum_small: 0.0,
            sum_sq: 0.0,
            scale: 0.0,
            samples: 0,
            non_finite: 0,
        }
    }
}

impl OnlineSummary {
    /// A value of the solution at `t` (not a sample: it does not enter mean and rms). Of
    /// equal extremes, the earliest gives the time.
    #[inline]
    pub fn point(&mut self, t: f64, v: f64) {
        // A value equal to the extreme counts at the earlier time: the points of a step come
        // after the samples inside it, and a flat peak's time must not depend on the samples.
        if v > self.max || (v == self.max && t < self.t_max) {
            self.max = v;
            self.t_max = t;
        }
        if v < self.min || (v == self.min && t < self.t_min) {
            self.min = v;
            self.t_min = t;
        }
    }

    /// A sample at `t`.
    #[inline]
    pub fn sample(&mut self, t: f64, v: f64) {
        if !v.is_finite() {
            self.non_finite += 1;
            return;
        }
        self.point(t, v);
        self.sum += v;
        self.sum_small += v * SMALL;
        // The sum of squares as `scale² · sum_sq` (as BLAS's `nrm2`), so that it cannot
        // overflow while every value is finite.
        let a = v.abs();
        if a > self.scale {
            self.sum_sq = 1.0 + self.sum_sq * (self.scale / a) * (self.scale / a);
            self.scale = a;
        } else if a > 0.0 {
            self.sum_sq += (a / self.scale) * (a / self.scale);
        }
        self.samples += 1;
    }

    /// The summary numbers. With no finite sample every number is NaN.
    pub fn finish(&self) -> OutputSummary {
        if self.samples == 0 {
            let nan = f64::NAN;
            let non_finite = self.non_finite;
            return OutputSummary {
                max: nan,
                t_max: nan,
                min: nan,
                t_min: nan,
                mean: nan,
                rms: nan,
                non_finite,
            };
        }
        let n = self.samples as f64;
        OutputSummary {
            max: self.max,
            t_max: self.t_max,
            min: self.min,
            t_min: self.t_min,
            // The sum may overflow where the values do not: then the mean is the mean of
            // the values scaled down.
            mean: if self.sum.is_finite() { self.sum / n } else { self.sum_small / n / SMALL },
            rms: self.scale * (self.sum_sq / n).sqrt(),
            non_finite: self.non_finite,
        }
    }
}

/// Keeps the turning points of a sequence of values as they come: a peak is kept when the
/// values fall below it, a valley when they rise above it; values that continue the
/// current direction replace the running extreme. Non-finite values are skipped (the run
/// warns of them).
#[derive(Debug, Clone, Default)]
pub struct ReversalFilter {
    /// The running extreme since the last kept reversal.
    current: Option<(f64, f64)>,
    /// +1 rising, −1 falling, 0 no direction yet.
    direction: i8,
}

impl ReversalFilter {
    /// Takes the value `v` at `t`, pushing onto `out` the reversal it reveals.
    #[inline]
    pub fn push(&mut self, t: f64, v: f64, out: &mut Vec<(f64, f64)>) {
        if !v.is_finite() {
            return;
        }
        let Some((_, c)) = self.current else {
            out.push((t, v));
            self.current = Some((t, v));
            return;
        };
        match self.direction {
            0 if v != c => {
                self.direction = if v > c { 1 } else { -1 };
                self.current = Some((t, v));
            }
            1 if v >= c => self.current = Some((t, v)),
            -1 if v <= c => self.current = Some((t, v)),
            1 | -1 => {
                out.extend(self.current);
                self.direction = -self.direction;
                self.current = Some((t, v));
            }
            _ => {}
        }
    }

    /// Ends the sequence: its last value (the running extreme) is the last reversal.
    pub fn finish(&mut self, out: &mut Vec<(f64, f64)>) {
        if self.direction != 0 {
            out.extend(self.current.take());
        }
    }
}
