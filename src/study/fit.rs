//! Parameter identification: the values of some parameters that make a model's signal match
//! a reference (a finite-element result or a drop test) on a chosen objective.
//!
//! The optimiser is `argmin`'s Nelder–Mead simplex, run on *internal* coordinates that keep
//! every parameter inside its bounds without penalties:
//!
//! - a parameter with bounds `lo .. hi` is `x = lo + (hi − lo) / (1 + e^−z)` (the logistic
//!   function of `z`; the inverse is the logit), so every `z` is a value strictly inside;
//! - a parameter without bounds must start positive and is `x = x₀ e^z` (its logarithm
//!   relative to the start), so it stays positive, as masses, stiffnesses and dampings must.
//!
//! A simplex steps each coordinate from its first point by [`STEP_LOGIT`] or [`STEP_LOG`].
//! When a simplex has converged (the standard deviation of its costs below the tolerance)
//! or has run [`ROUND_ITERATIONS_PER_PARAMETER`] iterations per parameter, the search
//! restarts from the best point seen with a fresh simplex of the first one's size, up to
//! [`FitOptions::restarts`] times or until a restart improves the cost by less than the
//! tolerance. Nelder–Mead collapses early in five dimensions and stalls on the kinks a
//! contact's events put into the objective (a touchdown that comes or goes); a full-size
//! restart is the usual remedy, and on the two-particle bag it is what finds the parameters
//! of a reference made by the same model from a distant start. A run that fails costs
//! [`FAILED_COST`], far above any objective, so the simplex moves away from it.
//!
//! The model is anything that turns parameter values into a signal (a closure): this file
//! runs nothing itself, reads no files and knows nothing of the compiled scenario.

use std::cell::RefCell;
use std::fmt;

use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;

use super::signal::{Comparison, Reference, Series};

/// The first simplex step of a bounded parameter, in logit units (a step from the middle of
/// the interval moves the value by 12 % of its width).
pub const STEP_LOGIT: f64 = 0.5;

/// The first simplex step of an unbounded parameter, in its logarithm (a factor of 1.35).
pub const STEP_LOG: f64 = 0.3;

/// The most Nelder–Mead iterations of one simplex, per parameter: a simplex that has not
/// converged by then has usually stalled on a kink of the objective, and a fresh one
/// around its best point moves on.
pub const ROUND_ITERATIONS_PER_PARAMETER: usize = 100;

/// The cost of a run that fails or a signal that cannot be compared.
pub const FAILED_COST: f64 = 1e6;

/// How far inside its bounds a start value is moved when it is on or outside them, as a
/// fraction of the interval.
pub const START_MARGIN: f64 = 0.01;

/// What the fit minimises, each a relative error (a plain number).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Objective {
    /// The RMS of the model minus the reference at the reference's times, over the RMS of
    /// the reference.
    History,
    /// The relative error of the peak, `|model / reference − 1|`.
    Peak,
    /// The relative error of the first frequency (see `signal`); a model without one costs 1.
    Frequency,
    /// The sum of the three.
    Combined,
}

impl Objective {
    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Objective::History => "history",
            Objective::Peak => "peak",
            Objective::Frequency => "frequency",
            Objective::Combined => "combined",
        }
    }

    /// Whether it needs the reference's first frequency.
    pub fn needs_frequency(self) -> bool {
        matches!(self, Objective::Frequency | Objective::Combined)
    }

    /// The objective's value for a comparison.
    pub fn cost(self, c: &Comparison) -> f64 {
        let history = c.relative_rms();
        let peak = (c.peak_model / c.peak_reference - 1.0).abs();
        // A model that does not settle has no frequency: count it as 100 % off, so the
        // objective stays finite and the simplex can find its way back.
        let frequency = c.frequency_error_pct().map_or(1.0, |e| (e / 100.0).abs());
        let value = match self {
            Objective::History => history,
            Objective::Peak => peak,
            Objective::Frequency => frequency,
            Objective::Combined => history + peak + frequency,
        };
        if value.is_finite() { value } else { FAILED_COST }
    }
}

/// How a fitted parameter is kept in range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bounds {
    /// Strictly between `lo` and `hi` (logistic transform).
    Interval {
        /// The lower bound.
        lo: f64,
        /// The upper bound.
        hi: f64,
    },
    /// Positive (logarithmic transform); the start must be positive.
    Positive,
}

/// One parameter to fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FitParameter {
    /// Its full name: `bag.k`.
    pub name: String,
    /// Its start value, SI.
    pub start: f64,
    /// Its range.
    pub bounds: Bounds,
}

impl FitParameter {
    /// The start value the search uses: inside the bounds by [`START_MARGIN`] of the
    /// interval at least.
    pub fn effective_start(&self) -> f64 {
        match self.bounds {
            Bounds::Interval { lo, hi } => {
                let margin = START_MARGIN * (hi - lo);
                self.start.clamp(lo + margin, hi - margin)
            }
            Bounds::Positive => self.start,
        }
    }

    fn to_internal(&self, x: f64) -> f64 {
        match self.bounds {
            Bounds::Interval { lo, hi } => ((x - lo) / (hi - x)).ln(),
            Bounds::Positive => (x / self.effective_start()).ln(),
        }
    }

    fn to_value(&self, z: f64) -> f64 {
        match self.bounds {
            Bounds::Interval { lo, hi } => {
                let x = lo + (hi - lo) / (1.0 + (-z).exp());
                // Rounding can land on a bound for a large |z|; the transform promises inside.
                x.clamp(lo, hi)
            }
            Bounds::Positive => self.effective_start() * z.exp(),
        }
    }

    fn step(&self) -> f64 {
        match self.bounds {
            Bounds::Interval { .. } => STEP_LOGIT,
            Bounds::Positive => STEP_LOG,
        }
    }
}

/// How long and how hard to search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// What to minimise.
    pub objective: Objective,
    /// The most model evaluations (runs).
    pub max_evaluations: usize,
    /// The most restarts after the first simplex converges.
    pub restarts: usize,
    /// A simplex has converged when the standard deviation of its costs is below this; a
    /// restart that improves the best cost by less ends the search.
    pub tolerance: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions { objective: Objective::History, max_evaluations: 5000, restarts: 6, tolerance: 1e-10 }
    }
}

/// Why the search stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// The simplex converged and a restart did not improve on it.
    Converged,
    /// The last restart converged (restarts used up).
    RestartsUsed,
    /// The evaluation budget ran out.
    Budget,
}

/// The result of a fit.
#[derive(Debug, Clone)]
pub struct FitResult {
    /// The fitted values, SI, in the order of the parameters.
    pub values: Vec<f64>,
    /// The objective there.
    pub cost: f64,
    /// The comparison there.
    pub comparison: Comparison,
    /// The objective at the start.
    pub start_cost: f64,
    /// Runs made.
    pub evaluations: usize,
    /// Runs that failed (they cost [`FAILED_COST`]).
    pub failed_evaluations: usize,
    /// Simplexes run (1 + restarts).
    pub rounds: usize,
    /// Why it stopped.
    pub stop: Stop,
}

/// Why a fit could not be made.
#[derive(Debug, Clone, PartialEq)]
pub enum FitError {
    /// No parameter to fit.
    NoParameters,
    /// A parameter's bounds are not `lo < hi`, finite.
    BadBounds {
        /// The parameter.
        name: String,
        /// Its bounds.
        lo: f64,
        /// Its upper bound.
        hi: f64,
    },
    /// A parameter without bounds does not start positive.
    NotPositive {
        /// The parameter.
        name: String,
        /// Its start value.
        start: f64,
    },
    /// The objective needs the reference's first frequency and it has none.
    ReferenceFrequency {
        /// Why it has none.
        reason: String,
    },
    /// The model fails at the start values.
    StartFailed {
        /// Why.
        reason: String,
    },
    /// The optimiser reported an error.
    Optimiser {
        /// Its message.
        message: String,
    },
}

impl fmt::Display for FitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FitError::NoParameters => {
                write!(f, "there is no parameter to fit: name one or more with `--vary`")
            }
            FitError::BadBounds { name, lo, hi } => {
                write!(
                    f,
                    "the bounds of `{name}` must be finite with the lower below the upper, not {lo} .. {hi}"
                )
            }
            FitError::NotPositive { name, start } => write!(
                f,
                "`{name}` starts at {start}: a parameter without bounds must start positive (it is fitted by its logarithm); give it bounds, `{name}=LO..HI`"
            ),
            FitError::ReferenceFrequency { reason } => {
                write!(f, "the objective needs the reference's first frequency, and it has none: {reason}")
            }
            FitError::StartFailed { reason } => {
                write!(f, "the model cannot be compared at the start values: {reason}")
            }
            FitError::Optimiser { message } => write!(f, "the optimiser failed: {message}"),
        }
    }
}

/// The state of a search: the model, the best point so far and the budget.
struct Search<'a, E> {
    parameters: &'a [FitParameter],
    reference: &'a Reference,
    objective: Objective,
    evaluate: E,
    values: Vec<f64>,
    evaluations: usize,
    failed: usize,
    last_failure: Option<String>,
    budget: usize,
    best: Option<(Vec<f64>, f64, Comparison)>,
}

/// The marker error that ends a simplex when the budget is spent.
#[derive(Debug)]
struct BudgetSpent;

impl fmt::Display for BudgetSpent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the evaluation budget is spent")
    }
}

impl std::error::Error for BudgetSpent {}

impl<E: FnMut(&[f64]) -> Result<Series, String>> Search<'_, E> {
    /// The objective at internal coordinates `z`, recording the best point.
    fn cost(&mut self, z: &[f64]) -> Result<f64, BudgetSpent> {
        if self.evaluations >= self.budget {
            return Err(BudgetSpent);
        }
        for ((v, p), &zi) in self.values.iter_mut().zip(self.parameters).zip(z) {
            *v = p.to_value(zi);
        }
        self.evaluations += 1;
        let comparison = (self.evaluate)(&self.values)
            .and_then(|series| self.reference.compare(&series).map_err(|e| e.to_string()));
        let comparison = match comparison {
            Ok(c) => c,
            Err(reason) => {
                self.failed += 1;
                self.last_failure = Some(reason);
                return Ok(FAILED_COST);
            }
        };
        let cost = self.objective.cost(&comparison);
        if self.best.as_ref().is_none_or(|(_, best, _)| cost < *best) {
            self.best = Some((self.values.clone(), cost, comparison));
        }
        Ok(cost)
    }
}

/// The cost function `argmin` calls; the search sits in a `RefCell` because `argmin` calls
/// `cost(&self)` while the model needs `&mut` (a backend, a workspace).
struct Problem<'s, 'a, E> {
    search: &'s RefCell<Search<'a, E>>,
}

impl<E: FnMut(&[f64]) -> Result<Series, String>> CostFunction for Problem<'_, '_, E> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, z: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        self.search.borrow_mut().cost(z).map_err(argmin::core::Error::new)
    }
}

/// Fits `parameters` so `evaluate` (parameter values in the order given, SI, to the model's
/// signal) matches `reference` on `options.objective`.
pub fn fit<E>(
    parameters: &[FitParameter],
    reference: &Reference,
    options: &FitOptions,
    evaluate: E,
) -> Result<FitResult, FitError>
where
    E: FnMut(&[f64]) -> Result<Series, String>,
{
    validate(parameters)?;
    if options.objective.needs_frequency()
        && let Err(e) = &reference.frequency
    {
        return Err(FitError::ReferenceFrequency { reason: e.to_string() });
    }
    let n = parameters.len();
    let search = RefCell::new(Search {
        parameters,
        reference,
        objective: options.objective,
        evaluate,
        values: vec![0.0; n],
        evaluations: 0,
        failed: 0,
        last_failure: None,
        // One run at the start, then the budget.
        budget: options.max_evaluations.max(n + 2),
        best: None,
    });

    let mut z: Vec<f64> = parameters.iter().map(|p| p.to_internal(p.effective_start())).collect();
    let start_cost =
        search.borrow_mut().cost(&z).map_err(|e| FitError::Optimiser { message: e.to_string() })?;
    if let Some(reason) = search.borrow_mut().last_failure.take() {
        return Err(FitError::StartFailed { reason });
    }

    let mut best_cost = start_cost;
    let mut rounds = 0;
    let stop = loop {
        let remaining = {
            let s = search.borrow();
            s.budget - s.evaluations
        };
        // A simplex evaluates its n + 1 vertices before its first step.
        if remaining < n + 2 {
            break Stop::Budget;
        }
        rounds += 1;
        let simplex: Vec<Vec<f64>> = std::iter::once(z.clone())
            .chain((0..n).map(|i| {
                let mut v = z.clone();
                v[i] += parameters[i].step();
                v
            }))
            .collect();
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(options.tolerance)
            .map_err(|e| FitError::Optimiser { message: e.to_string() })?;
        let problem = Problem { search: &search };
        let iterations = remaining.min(ROUND_ITERATIONS_PER_PARAMETER * n) as u64;
        let outcome = Executor::new(problem, solver).configure(|state| state.max_iters(iterations)).run();
        let spent = match outcome {
            Ok(_) => false,
            Err(e) if e.downcast_ref::<BudgetSpent>().is_some() => true,
            Err(e) => return Err(FitError::Optimiser { message: e.to_string() }),
        };
        // Restart from the best point ever seen (the search keeps it), not only the last
        // simplex's.
        let round_best = {
            let s = search.borrow();
            match &s.best {
                Some((values, cost, _)) => {
                    z = parameters.iter().zip(values).map(|(p, &x)| p.to_internal(x)).collect();
                    *cost
                }
                None => best_cost,
            }
        };
        if spent {
            break Stop::Budget;
        }
        let improvement = best_cost - round_best;
        best_cost = round_best;
        if rounds > 1 && improvement < options.tolerance {
            break Stop::Converged;
        }
        if rounds > options.restarts {
            break Stop::RestartsUsed;
        }
    };

    let s = search.into_inner();
    let (values, cost, comparison) =
        s.best.ok_or_else(|| FitError::Optimiser { message: "no evaluation succeeded".into() })?;
    Ok(FitResult {
        values,
        cost,
        comparison,
        start_cost,
        evaluations: s.evaluations,
        failed_evaluations: s.failed,
        rounds,
        stop,
    })
}

fn validate(parameters: &[FitParameter]) -> Result<(), FitError> {
    if parameters.is_empty() {
        return Err(FitError::NoParameters);
    }
    for p in parameters {
        match p.bounds {
            Bounds::Interval { lo, hi } if !(lo.is_finite() && hi.is_finite() && lo < hi) => {
                return Err(FitError::BadBounds { name: p.name.clone(), lo, hi });
            }
            Bounds::Positive if !(p.start > 0.0 && p.start.is_finite()) => {
                return Err(FitError::NotPositive { name: p.name.clone(), start: p.start });
            }
            _ => {}
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A damped oscillation with amplitude `a`, frequency `f` (Hz) and decay `d` (1/s) about
    /// a load of 1000, sampled at 1 kHz for 1 s.
    fn ring(a: f64, f: f64, d: f64) -> Series {
        let times: Vec<f64> = (0..=1000).map(|i| i as f64 * 1e-3).collect();
        let values = times
            .iter()
            .map(|&t| 1000.0 + a * (-d * t).exp() * (2.0 * std::f64::consts::PI * f * t).cos())
            .collect();
        Series { times, values, max: None }
    }

    fn parameters() -> Vec<FitParameter> {
        vec![
            FitParameter { name: "a".into(), start: 300.0, bounds: Bounds::Interval { lo: 10.0, hi: 900.0 } },
            FitParameter { name: "f".into(), start: 9.0, bounds: Bounds::Positive },
            FitParameter { name: "d".into(), start: 2.0, bounds: Bounds::Interval { lo: 0.1, hi: 20.0 } },
        ]
    }

    #[test]
    fn transforms_round_trip_and_stay_inside() {
        for p in parameters() {
            for x in [p.effective_start(), p.effective_start() * 1.1] {
                let back = p.to_value(p.to_internal(x));
                assert!((back / x - 1.0).abs() < 1e-12, "{} {x} {back}", p.name);
            }
            for z in [-800.0, -30.0, 0.0, 30.0, 800.0] {
                let x = p.to_value(z);
                match p.bounds {
                    Bounds::Interval { lo, hi } => assert!(x >= lo && x <= hi),
                    Bounds::Positive => assert!(x >= 0.0),
                }
            }
        }
        let outside =
            FitParameter { name: "r".into(), start: 1.0, bounds: Bounds::Interval { lo: 0.0, hi: 0.5 } };
        assert_eq!(outside.effective_start(), 0.495);
    }

    #[test]
    fn recovers_a_known_oscillation() {
        let reference = Reference::new(ring(420.0, 12.5, 4.0)).unwrap();
        let options = FitOptions { max_evaluations: 2000, ..FitOptions::default() };
        let result = fit(&parameters(), &reference, &options, |v| Ok(ring(v[0], v[1], v[2]))).unwrap();
        let truth = [420.0, 12.5, 4.0];
        for (got, want) in result.values.iter().zip(truth) {
            assert!((got / want - 1.0).abs() < 1e-4, "{:?}", result.values);
        }
        assert!(result.cost < 1e-5, "{}", result.cost);
        assert!(result.evaluations <= 2000);
        assert!(result.start_cost > result.cost);
    }

    #[test]
    fn the_budget_is_kept() {
        let reference = Reference::new(ring(420.0, 12.5, 4.0)).unwrap();
        let options = FitOptions { max_evaluations: 40, ..FitOptions::default() };
        let mut runs = 0;
        let result = fit(&parameters(), &reference, &options, |v| {
            runs += 1;
            Ok(ring(v[0], v[1], v[2]))
        })
        .unwrap();
        assert_eq!(result.stop, Stop::Budget);
        assert!(result.evaluations <= 40 && runs <= 40, "{} {runs}", result.evaluations);
    }

    #[test]
    fn failed_runs_are_avoided_not_fatal() {
        // The model fails above f = 14 Hz; the truth (12.5 Hz) is below it.
        let reference = Reference::new(ring(420.0, 12.5, 4.0)).unwrap();
        let result = fit(&parameters(), &reference, &FitOptions::default(), |v| {
            if v[1] > 14.0 { Err("too fast".into()) } else { Ok(ring(v[0], v[1], v[2])) }
        })
        .unwrap();
        assert!((result.values[1] / 12.5 - 1.0).abs() < 1e-4, "{:?}", result.values);
    }

    #[test]
    fn errors_are_typed() {
        let reference = Reference::new(ring(420.0, 12.5, 4.0)).unwrap();
        let options = FitOptions::default();
        let model = |v: &[f64]| Ok(ring(v[0], v[1], v[2]));
        assert_eq!(fit(&[], &reference, &options, model).unwrap_err(), FitError::NoParameters);
        let mut bad = parameters();
        bad[0].bounds = Bounds::Interval { lo: 5.0, hi: 5.0 };
        assert!(matches!(fit(&bad, &reference, &options, model), Err(FitError::BadBounds { .. })));
        let mut bad = parameters();
        bad[1].start = 0.0;
        assert!(matches!(fit(&bad, &reference, &options, model), Err(FitError::NotPositive { .. })));
        let failing = |_: &[f64]| -> Result<Series, String> { Err("no".into()) };
        assert_eq!(
            fit(&parameters(), &reference, &options, failing).unwrap_err(),
            FitError::StartFailed { reason: "no".into() }
        );
        let flat =
            Reference::new(Series { times: vec![0.0, 1.0], values: vec![1.0, 1.0], max: None }).unwrap();
        let frequency = FitOptions { objective: Objective::Frequency, ..options };
        assert!(matches!(
            fit(&parameters(), &flat, &frequency, model),
            Err(FitError::ReferenceFrequency { .. })
        ));
    }

    #[test]
    fn objectives_measure_what_they_say() {
        let reference = Reference::new(ring(400.0, 10.0, 3.0)).unwrap();
        let higher = reference.compare(&ring(440.0, 10.0, 3.0)).unwrap();
        // Peak: 1000 + 440 against 1000 + 400.
        assert!((Objective::Peak.cost(&higher) - 40.0 / 1400.0).abs() < 1e-12);
        assert!(Objective::Frequency.cost(&higher) < 1e-6);
        let faster = reference.compare(&ring(400.0, 11.0, 3.0)).unwrap();
        assert!(
            (Objective::Frequency.cost(&faster) - 0.1).abs() < 2e-3,
            "{}",
            Objective::Frequency.cost(&faster)
        );
        let combined = Objective::Combined.cost(&faster);
        let sum = Objective::History.cost(&faster)
            + Objective::Peak.cost(&faster)
            + Objective::Frequency.cost(&faster);
        assert_eq!(combined, sum);
    }
}
