//! The local stress–strain path at a notch, driven by the elastic (pseudo) stress
//! history: which hysteresis loops close, and their local stress and strain extremes.
//!
//! The map from a value of the history to local stress and strain is a [`LocalRule`]:
//! Neuber's rule on an elastic history (what the steps below say), or `Unnotched` on a
//! history that already is the local stress (`notch = none`: the same steps, with the
//! stress taken as given and the strain from the cyclic curve).
//!
//! Two methods, chosen by [`LocalStrainMethod`]:
//!
//! **`Hcm` (the default): Masing behaviour with material memory**, the HCM algorithm of
//! Clormann & Seeger as FKM-nonlinear and pyLife's `FKMNonlinearDetector` use it. What is
//! implemented, exactly:
//!
//! 1. The material starts unloaded: a virtual sample of elastic stress 0 is put before
//!    the history, and the history's reversals are taken from there (so a history that
//!    starts at 100 MPa and rises has its first reversal at its first maximum).
//! 2. First loading follows the cyclic curve with Neuber (`σ·ε = σe²/E`).
//! 3. Every later reversal starts a Masing branch from the previous reversal point:
//!    `σ = σ_r ± Δσ`, `ε = ε_r ± Δε` with `(Δσ, Δε)` from Neuber on the Masing branch for
//!    the elastic change since that reversal.
//! 4. Memory 2: when the elastic change since the last reversal reaches the range of the
//!    branch before it (`|L − L_top| ≥ |L_top − L_prev|`), the loop `prev → top → prev`
//!    closes and is counted as a full cycle with the stored local values of its two
//!    points; the path then continues on the branch it was on before the loop opened
//!    (the one from the point below `prev`). Several loops may close at one reversal.
//! 5. Memory 1: when the path returns to the cyclic curve (a loop hanging from the curve
//!    closes at it), it continues on the cyclic curve.
//! 6. Memory 3: a branch from the cyclic curve at `+L_max` that goes beyond `−L_max`
//!    meets the mirrored cyclic curve there and continues on it; the branch from
//!    `+L_max` to `−L_max` is counted as a half cycle with zero mean (local values
//!    `±σ(L_max)`, `±ε(L_max)`), as FKM-nonlinear does.
//!
//! Every closed loop therefore satisfies the Masing relation exactly: its local ranges
//! are Neuber's on the Masing branch for its elastic range. The residue is treated by
//! [`Residue`]: `Half` counts memory-3 halves and each range still open at the end as a
//! half cycle (local values from its two stored points; the initial loading from the
//! unloaded state is not a cycle); `Discard` counts closed loops only; `Repeat` runs the
//! history a second time from the state the first pass left and counts only the loops
//! closed in the second pass, the steady state of a repeated history (FKM-nonlinear's
//! second run; for the ASTM example these are the ranges 4, 3, 7, 9 of ASTM §5.4.5). If
//! the history's largest value is its last point, the first pass cannot know it is a
//! reversal; a silent second pass then precedes the counted one. With `Repeat` the
//! elastic (range, mean) of the loops are exactly the cycles of the plain rainflow count
//! with `Residue::Repeat` (a property test checks it). With `Half` and `Discard` they
//! differ from the plain count in the first loading: loops hanging from the cyclic curve
//! close in HCM where the plain count (which knows no cyclic curve) leaves half cycles.
//!
//! **`PerCycleNeuber`: the simpler per-cycle variant.** Each cycle of the plain rainflow
//! count of the elastic history (with the given [`RainflowOptions`]) gets its local range
//! from Neuber on the Masing branch for its elastic range, and its local maximum from
//! Neuber on the cyclic curve at its elastic maximum; the minimum is the maximum less
//! the range. It ignores memory (a small cycle high on a large one gets the mean stress
//! of a first loading to its maximum).
//!
//! This file does not compute lives or damage (see `strain_life.rs`, `damage.rs`).

use super::error::FatigueError;
use super::notch::LocalRule;
use super::rainflow::{Cycle, RainflowCounter, RainflowOptions, Residue};
use super::reversals::{Reversal, ReversalExtractor};
use super::strain_life::LocalCycle;

/// How local stresses and strains are found from the elastic history.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LocalStrainMethod {
    /// Masing behaviour with material memory (HCM, Clormann & Seeger).
    #[default]
    Hcm,
    /// Each rainflow cycle on its own: range from the Masing branch, maximum from the
    /// cyclic curve at the elastic maximum.
    PerCycleNeuber,
}

/// A cycle of the elastic stress history with the local loop it causes at the notch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NotchCycle {
    /// The cycle of the elastic (pseudo) stress: range, mean, count, sample indices.
    pub elastic: Cycle,
    /// The local stress and strain extremes of the loop.
    pub local: LocalCycle,
}

/// A reversal point of the local path.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PathPoint {
    /// Elastic stress at the reversal, Pa.
    load: f64,
    /// Local stress, Pa.
    stress: f64,
    /// Local strain.
    strain: f64,
    /// Sample index in the history.
    index: usize,
}

impl PathPoint {
    fn reversal(&self) -> Reversal {
        Reversal { value: self.load, index: self.index }
    }
}

/// The cycle between path points `from` and `to` with `count`.
fn notch_cycle(from: &PathPoint, to: &PathPoint, count: f64) -> NotchCycle {
    NotchCycle {
        elastic: Cycle::between(from.reversal(), to.reversal(), count),
        local: LocalCycle {
            stress_max: from.stress.max(to.stress),
            stress_min: from.stress.min(to.stress),
            strain_max: from.strain.max(to.strain),
            strain_min: from.strain.min(to.strain),
        },
    }
}

/// The HCM state: the open reversal points of the local path.
///
/// Invariant: if the stack is not empty, its bottom point lies on the cyclic curve at
/// the largest elastic magnitude reached so far; every other point was reached on a
/// Masing branch from the point below it. An empty stack means the path is on the
/// cyclic curve.
#[derive(Clone, Debug)]
pub struct HcmPath<'a, R: LocalRule> {
    rule: &'a R,
    stack: Vec<PathPoint>,
    /// Largest elastic magnitude reached on the cyclic curve, Pa.
    max_magnitude: f64,
}

impl<'a, R: LocalRule> HcmPath<'a, R> {
    /// A path in the unloaded state, using `rule` for local values.
    pub fn new(rule: &'a R) -> Self {
        HcmPath { rule, stack: Vec::new(), max_magnitude: 0.0 }
    }

    /// Follows the path to the elastic reversal `reversal`; calls `on_cycle` for each
    /// loop that closes on the way (and for a memory-3 half cycle).
    #[inline]
    pub fn push_reversal(&mut self, reversal: Reversal, on_cycle: &mut impl FnMut(NotchCycle)) {
        let load = reversal.value;
        loop {
            let n = self.stack.len();
            if n == 0 {
                if load == 0.0 && self.max_magnitude == 0.0 {
                    // The unloaded starting point itself: nothing happens.
                    return;
                }
                let local = self.rule.cyclic(load);
                self.max_magnitude = self.max_magnitude.max(load.abs());
                self.stack.push(PathPoint {
                    load,
                    stress: local.stress,
                    strain: local.strain,
                    index: reversal.index,
                });
                return;
            }
            let top = self.stack[n - 1];
            if n >= 2 {
                let previous = self.stack[n - 2];
                if (load - top.load).abs() >= (top.load - previous.load).abs() {
                    // Memory 2: the loop previous → top → previous closes.
                    on_cycle(notch_cycle(&previous, &top, 1.0));
                    self.stack.truncate(n - 2);
                    continue;
                }
            } else if (load - top.load).abs() > 2.0 * top.load.abs() {
                // Memory 3: the branch from the cyclic curve passes the mirrored point
                // −top and continues on the mirrored cyclic curve.
                let mirrored = PathPoint {
                    load: -top.load,
                    stress: -top.stress,
                    strain: -top.strain,
                    index: reversal.index,
                };
                on_cycle(notch_cycle(&top, &mirrored, 0.5));
                self.stack.clear();
                continue;
            }
            // A Masing branch from the top point.
            let change = self.rule.masing(load - top.load);
            self.stack.push(PathPoint {
                load,
                stress: top.stress + change.stress,
                strain: top.strain + change.strain,
                index: reversal.index,
            });
            return;
        }
    }

    /// Emits each range still open as a half cycle, oldest first.
    pub fn emit_open_ranges_as_halves(&self, on_cycle: &mut impl FnMut(NotchCycle)) {
        for pair in self.stack.windows(2) {
            on_cycle(notch_cycle(&pair[0], &pair[1], 0.5));
        }
    }

    /// Largest elastic magnitude followed on the cyclic curve so far, Pa.
    pub fn max_magnitude(&self) -> f64 {
        self.max_magnitude
    }

    /// The open reversals (elastic values and indices), oldest first.
    pub fn open_reversals(&self) -> Vec<Reversal> {
        self.stack.iter().map(PathPoint::reversal).collect()
    }
}

/// Finds the local loops of `elastic_stress` (Pa) with `method` and calls `on_cycle`
/// for each, in the order they close.
///
/// `rainflow` gives the residue treatment and the hysteresis gate for both methods, and
/// the counting method for `PerCycleNeuber` (HCM is its own counting method). Errors on
/// a non-finite sample or an invalid gate.
pub fn notch_cycles<R: LocalRule>(
    elastic_stress: &[f64],
    rule: &R,
    method: LocalStrainMethod,
    rainflow: &RainflowOptions,
    on_cycle: &mut impl FnMut(NotchCycle),
) -> Result<(), FatigueError> {
    match method {
        LocalStrainMethod::Hcm => hcm_cycles(elastic_stress, rule, rainflow, on_cycle),
        LocalStrainMethod::PerCycleNeuber => {
            per_cycle_neuber_cycles(elastic_stress, rule, rainflow, on_cycle)
        }
    }
}

/// The HCM method over a whole history (see the module documentation).
fn hcm_cycles<R: LocalRule>(
    elastic_stress: &[f64],
    rule: &R,
    rainflow: &RainflowOptions,
    on_cycle: &mut impl FnMut(NotchCycle),
) -> Result<(), FatigueError> {
    let mut extractor = ReversalExtractor::new(rainflow.hysteresis)?;
    let mut buffer = Vec::new();
    let mut path = HcmPath::new(rule);
    let count_first_pass = rainflow.residue != Residue::Repeat;
    {
        let mut on_reversal = |reversal: Reversal| {
            path.push_reversal(reversal, &mut |cycle| {
                // Memory-3 halves are open ranges too: `Discard` drops them.
                if count_first_pass && (cycle.elastic.count == 1.0 || rainflow.residue == Residue::Half) {
                    on_cycle(cycle);
                }
            })
        };
        // The unloaded start, before the first sample.
        extractor.push(0.0, 0, &mut on_reversal)?;
        extractor.push_slice_in_chunks(elastic_stress, 0, &mut buffer, &mut |reversals| {
            for &reversal in reversals {
                on_reversal(reversal);
            }
        })?;
        if count_first_pass {
            extractor.finish(&mut on_reversal);
        }
    }
    match rainflow.residue {
        Residue::Half => path.emit_open_ranges_as_halves(on_cycle),
        Residue::Discard => {}
        Residue::Repeat => {
            // Later passes continue the same reversal stream, so the junction of the end
            // of the history with its start is treated like any other sample. No pass is
            // finished: the point pending at the end of a pass is decided by the next
            // one, so each pass confirms exactly one period of reversals. The path is
            // periodic once the reversal of largest magnitude has been followed; if the
            // first pass left it pending, one more silent pass gets there.
            let largest_magnitude = elastic_stress.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if path.max_magnitude() < largest_magnitude {
                extractor.push_slice_in_chunks(elastic_stress, 0, &mut buffer, &mut |reversals| {
                    for &reversal in reversals {
                        path.push_reversal(reversal, &mut |_| {});
                    }
                })?;
            }
            extractor.push_slice_in_chunks(elastic_stress, 0, &mut buffer, &mut |reversals| {
                for &reversal in reversals {
                    path.push_reversal(reversal, &mut |cycle| {
                        if cycle.elastic.count == 1.0 {
                            on_cycle(cycle);
                        }
                    });
                }
            })?;
        }
    }
    Ok(())
}

/// The per-cycle Neuber variant over a whole history.
fn per_cycle_neuber_cycles<R: LocalRule>(
    elastic_stress: &[f64],
    rule: &R,
    rainflow: &RainflowOptions,
    on_cycle: &mut impl FnMut(NotchCycle),
) -> Result<(), FatigueError> {
    let mut counter = RainflowCounter::new(rainflow)?;
    let mut on_elastic_cycle = |cycle: Cycle| on_cycle(per_cycle_neuber(rule, cycle));
    counter.push_slice(elastic_stress, &mut on_elastic_cycle)?;
    counter.finish(&mut on_elastic_cycle);
    Ok(())
}

/// The local loop of one elastic cycle by the per-cycle Neuber variant.
#[inline]
pub fn per_cycle_neuber<R: LocalRule>(rule: &R, cycle: Cycle) -> NotchCycle {
    let range = rule.masing(cycle.range);
    let maximum = rule.cyclic(cycle.max());
    NotchCycle {
        elastic: cycle,
        local: LocalCycle {
            stress_max: maximum.stress,
            stress_min: maximum.stress - range.stress,
            strain_max: maximum.strain,
            strain_min: maximum.strain - range.strain,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fatigue::material::Material;
    use crate::fatigue::notch::Neuber;
    use crate::fatigue::power_sum::Solver;
    use approx::assert_relative_eq;

    const MPA: f64 = 1e6;

    fn neuber() -> Neuber {
        Neuber::new(&Material::steel_uml(300.0 * MPA, 210e9).unwrap()).unwrap()
    }

    fn collect(signal: &[f64], residue: Residue, method: LocalStrainMethod) -> Vec<NotchCycle> {
        let neuber = neuber();
        let options = RainflowOptions { residue, ..RainflowOptions::default() };
        let mut cycles = Vec::new();
        notch_cycles(signal, &neuber, method, &options, &mut |c| cycles.push(c)).unwrap();
        cycles
    }

    #[test]
    fn astm_history_repeated_gives_the_astm_repeating_cycles() {
        // REFERENCES.md: the ASTM history as repeating has full cycles of ranges 4, 3, 7
        // and 9 (Σ ΔS⁵ = 77,123); HCM's second pass closes exactly those loops.
        let signal: Vec<f64> =
            [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0].iter().map(|x| x * 100.0 * MPA).collect();
        let cycles = collect(&signal, Residue::Repeat, LocalStrainMethod::Hcm);
        let ranges: Vec<f64> = cycles.iter().map(|c| c.elastic.range / (100.0 * MPA)).collect();
        assert_eq!(ranges, vec![3.0, 7.0, 9.0, 4.0]);
        assert!(cycles.iter().all(|c| c.elastic.count == 1.0));
    }

    #[test]
    fn hand_traced_history_with_memory() {
        // Elastic history 0 → 400 → 160 → 320 → 80 → 480 → -520 MPa (the first 0 is the
        // unloaded start). By hand, with f = Neuber on the cyclic curve and
        // g(Δ) = 2 f(Δ/2) on the Masing branch:
        //  400: primary, σ = f(400).                      stack [400]
        //  160: branch from 400, σ = f(400) − g(240).     stack [400, 160]
        //  320: |320 − 160| = 160 < 240: branch.          stack [400, 160, 320]
        //   80: |80 − 320| = 240 ≥ 160: loop (160, 320) closes; then from 400:
        //       |80 − 400| = 320 < 800: branch from 400, σ = f(400) − g(320).
        //  480: |480 − 80| = 400 ≥ 320: loop (400, 80) closes; stack empty: primary
        //       to 480, σ = f(480).
        // -520: from 480, |−520 − 480| = 1000 > 960: memory 3, half cycle (480, −480),
        //       then primary to −520.
        let exact =
            Neuber::with_solver(&Material::steel_uml(300.0 * MPA, 210e9).unwrap(), Solver::Newton).unwrap();
        let f = |x: f64| exact.cyclic(x * MPA);
        let g = |x: f64| exact.masing(x * MPA);
        let signal: Vec<f64> = [400.0, 160.0, 320.0, 80.0, 480.0, -520.0].iter().map(|x| x * MPA).collect();
        let cycles = collect(&signal, Residue::Discard, LocalStrainMethod::Hcm);
        assert_eq!(cycles.len(), 2);
        // Loop (160, 320).
        let at_160 = f(400.0).stress - g(240.0).stress;
        let at_320 = at_160 + g(160.0).stress;
        assert_relative_eq!(cycles[0].local.stress_min, at_160, max_relative = 1e-9);
        assert_relative_eq!(cycles[0].local.stress_max, at_320, max_relative = 1e-9);
        assert_relative_eq!(cycles[0].local.strain_range(), g(160.0).strain, max_relative = 1e-9);
        assert_eq!((cycles[0].elastic.start_index, cycles[0].elastic.end_index), (1, 2));
        // Loop (400, 80).
        assert_relative_eq!(cycles[1].local.stress_max, f(400.0).stress, max_relative = 1e-9);
        assert_relative_eq!(
            cycles[1].local.stress_min,
            f(400.0).stress - g(320.0).stress,
            max_relative = 1e-9
        );
        assert_eq!(cycles[1].elastic.range, 320.0 * MPA);
        // With `Half` the memory-3 half (480 → −480) is counted too; after memory 3 the
        // stack holds only −520, so no open range is left.
        let with_halves = collect(&signal, Residue::Half, LocalStrainMethod::Hcm);
        assert_eq!(with_halves.len(), 3);
        let half = with_halves[2];
        assert_eq!(half.elastic.count, 0.5);
        assert_eq!(half.elastic.range, 960.0 * MPA);
        assert_eq!(half.elastic.mean, 0.0);
        assert_relative_eq!(half.local.stress_max, f(480.0).stress, max_relative = 1e-9);
        assert_eq!(half.local.stress_min, -half.local.stress_max);
        assert_eq!(half.local.stress_mean(), 0.0);
    }

    #[test]
    fn fully_reversed_cycles_sit_on_the_cyclic_curve() {
        // ±300 MPa repeated: every closed loop has σ = ±f(300) and zero mean.
        let signal: Vec<f64> = (0..20).map(|i| if i % 2 == 0 { 300.0 * MPA } else { -300.0 * MPA }).collect();
        let cycles = collect(&signal, Residue::Repeat, LocalStrainMethod::Hcm);
        assert_eq!(cycles.len(), 10);
        let first = neuber().cyclic(300.0 * MPA);
        for cycle in cycles {
            assert_relative_eq!(cycle.local.stress_max, first.stress, max_relative = 1e-9);
            assert_relative_eq!(cycle.local.stress_min, -first.stress, max_relative = 1e-9);
            assert_relative_eq!(cycle.local.strain_max, first.strain, max_relative = 1e-9);
            assert!(cycle.local.stress_mean().abs() < 1e-6 * first.stress);
        }
    }

    #[test]
    fn per_cycle_variant_uses_the_elastic_maximum() {
        let neuber = neuber();
        let cycle = Cycle { range: 400.0 * MPA, mean: 100.0 * MPA, count: 1.0, start_index: 0, end_index: 1 };
        let notch = per_cycle_neuber(&neuber, cycle);
        let maximum = neuber.cyclic(300.0 * MPA);
        let range = neuber.masing(400.0 * MPA);
        assert_eq!(notch.local.stress_max, maximum.stress);
        assert_eq!(notch.local.strain_max, maximum.strain);
        assert_relative_eq!(notch.local.stress_range(), range.stress, max_relative = 1e-12);
        assert_relative_eq!(notch.local.strain_range(), range.strain, max_relative = 1e-12);
    }

    #[test]
    fn empty_and_constant_histories_have_no_cycles() {
        for residue in [Residue::Half, Residue::Repeat, Residue::Discard] {
            for method in [LocalStrainMethod::Hcm, LocalStrainMethod::PerCycleNeuber] {
                assert!(collect(&[], residue, method).is_empty());
                assert!(collect(&[0.0, 0.0, 0.0], residue, method).is_empty());
            }
        }
    }
}
