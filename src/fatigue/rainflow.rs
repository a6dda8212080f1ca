//! Rainflow cycle counting: ASTM E1049-85 three-point counting, the four-point method,
//! and three ways to treat the residue.
//!
//! - [`CountingMethod::ThreePoint`] is ASTM E1049-85 §5.4.4 and gives the same cycles, in
//!   the same order, with the same sample indices, as `extract_cycles` of the Python
//!   `rainflow` package (iamlikeme/rainflow 3.x), apart from the two degenerate histories
//!   listed in `reversals.rs`. A range that contains the starting point is counted as a
//!   half cycle as soon as it is found, so half cycles are interleaved with full cycles.
//! - [`CountingMethod::FourPoint`] is the four-point method of ISO 12110-2 as fatpack and
//!   pyLife implement it: the inner range of the latest four reversals closes when it is
//!   not larger than either neighbour. When the reversal values are distinct its closed
//!   cycles are exactly the three-point method's full cycles, in the same order. When
//!   ranges tie at the edge of the residue it may close a loop that the three-point
//!   method counts as two half cycles of the same range and mean; the count-weighted
//!   (range, mean) histogram, and so every damage sum, is the same for both.
//! - The residue (the reversals left open at the end) is handled by [`Residue`]: `Half`
//!   counts each remaining range as a half cycle (ASTM; the three-point method emits them
//!   in the package's order); `Repeat` treats the history as repeating (ASTM §5.4.5):
//!   the residue, closed on itself and started at its largest absolute value, is counted
//!   again so that only full cycles result; `Discard` drops it.
//!
//! Counting is streaming: a [`RainflowCounter`] takes samples one at a time and emits
//! cycles through a callback; its memory is the residue stack, not the signal.
//!
//! This file does not bin cycles (see `binning.rs`) and knows nothing of materials.

use super::error::FatigueError;
use super::reversals::{Reversal, ReversalExtractor};

/// A rainflow cycle or half cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cycle {
    /// Range `|x_from − x_to|` between the cycle's two reversals.
    pub range: f64,
    /// Mean `(x_from + x_to) / 2` of the two reversals.
    pub mean: f64,
    /// 1.0 for a full cycle, 0.5 for a half cycle.
    pub count: f64,
    /// Sample index (in the original signal) of the reversal the cycle starts from.
    pub start_index: usize,
    /// Sample index of the reversal it goes to. For cycles found by closing the residue
    /// on itself (`Residue::Repeat`) this may be smaller than `start_index`.
    pub end_index: usize,
}

impl Cycle {
    /// The cycle between reversals `from` and `to` with `count` (0.5 or 1.0).
    #[inline]
    pub fn between(from: Reversal, to: Reversal, count: f64) -> Self {
        // Same arithmetic as the Python package, so results are bit-identical to it.
        Cycle {
            range: (from.value - to.value).abs(),
            mean: 0.5 * (from.value + to.value),
            count,
            start_index: from.index,
            end_index: to.index,
        }
    }

    /// Amplitude, half the range.
    #[inline]
    pub fn amplitude(&self) -> f64 {
        0.5 * self.range
    }

    /// The larger of the two reversal values, `mean + range / 2`.
    #[inline]
    pub fn max(&self) -> f64 {
        self.mean + 0.5 * self.range
    }

    /// The smaller of the two reversal values, `mean − range / 2`.
    #[inline]
    pub fn min(&self) -> f64 {
        self.mean - 0.5 * self.range
    }
}

/// Which rainflow rule closes cycles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CountingMethod {
    /// ASTM E1049-85 §5.4.4 three-point counting (the Python `rainflow` package).
    #[default]
    ThreePoint,
    /// ISO 12110-2 four-point counting (fatpack, pyLife's `FourPointDetector`).
    FourPoint,
}

/// What to do with the residue: the ranges left open at the end of the history.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Residue {
    /// Count each remaining range as a half cycle (ASTM E1049-85 §5.4.4).
    #[default]
    Half,
    /// Treat the history as repeating (ASTM E1049-85 §5.4.5): close the residue on
    /// itself, starting at its largest absolute value, so that only full cycles result.
    Repeat,
    /// Drop the residue: only closed cycles are counted.
    Discard,
}

/// Options of rainflow counting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RainflowOptions {
    /// Three-point (default) or four-point counting.
    pub method: CountingMethod,
    /// Residue treatment; `Half` by default.
    pub residue: Residue,
    /// Hysteresis gate of reversal extraction, in signal units: excursions smaller than
    /// this are dropped. 0 (the default) keeps every reversal.
    pub hysteresis: f64,
}

impl Default for RainflowOptions {
    fn default() -> Self {
        RainflowOptions { method: CountingMethod::ThreePoint, residue: Residue::Half, hysteresis: 0.0 }
    }
}

/// Dead points before the three-point start are dropped once there are this many.
const DRAIN_THRESHOLD: usize = 1024;

/// ASTM E1049-85 §5.4.4, step by step as the Python package does it, for the reversal
/// `newest`: the ASTM "points" are `points[start..]` followed by `newest`, which is held
/// aside (not yet on the stack) while the ranges behind it close.
#[inline(always)]
fn three_point_step(
    points: &mut Vec<Reversal>,
    start: &mut usize,
    residue: Residue,
    newest: Reversal,
    on_cycle: &mut impl FnMut(Cycle),
) {
    loop {
        let len = points.len();
        if len < *start + 2 {
            break;
        }
        let oldest = points[len - 2];
        let middle = points[len - 1];
        if (newest.value - middle.value).abs() < (middle.value - oldest.value).abs() {
            break;
        }
        if len == *start + 2 {
            // The older range contains the starting point: half a cycle, and the start
            // moves on.
            if residue == Residue::Half {
                on_cycle(Cycle::between(oldest, middle, 0.5));
            }
            *start += 1;
            if residue != Residue::Repeat && *start >= DRAIN_THRESHOLD {
                // Only `Repeat` needs the points before the start; drop them so memory
                // stays proportional to the open ranges.
                points.drain(..*start);
                *start = 0;
            }
            break;
        }
        on_cycle(Cycle::between(oldest, middle, 1.0));
        points.truncate(len - 2);
    }
    points.push(newest);
}

/// The counting stack: reversals not yet closed, and the three-point start.
#[derive(Clone, Debug)]
struct CountingStack {
    method: CountingMethod,
    residue: Residue,
    /// Open reversals. For the three-point method the ASTM "points" are
    /// `points[start..]`; the ones before `start` were counted as half cycles and are
    /// kept only for `Residue::Repeat` (until drained otherwise).
    points: Vec<Reversal>,
    /// Index of the three-point method's starting point in `points`.
    start: usize,
}

impl CountingStack {
    fn new(method: CountingMethod, residue: Residue) -> Self {
        CountingStack { method, residue, points: Vec::new(), start: 0 }
    }

    /// Adds a reversal and emits the cycles it closes.
    #[inline]
    fn push(&mut self, reversal: Reversal, on_cycle: &mut impl FnMut(Cycle)) {
        match self.method {
            CountingMethod::ThreePoint => self.push_three_point(reversal, on_cycle),
            CountingMethod::FourPoint => self.push_four_point(reversal, on_cycle),
        }
    }

    /// Adds a run of reversals: the same as `push` for each, with the stack's fields
    /// held in locals for the whole run (the hot loop of `push_slice`).
    fn push_all(&mut self, reversals: &[Reversal], on_cycle: &mut impl FnMut(Cycle)) {
        match self.method {
            CountingMethod::ThreePoint => {
                let mut points = std::mem::take(&mut self.points);
                let mut start = self.start;
                let residue = self.residue;
                for &newest in reversals {
                    three_point_step(&mut points, &mut start, residue, newest, on_cycle);
                }
                self.points = points;
                self.start = start;
            }
            CountingMethod::FourPoint => {
                for &reversal in reversals {
                    self.push_four_point(reversal, on_cycle);
                }
            }
        }
    }

    /// ASTM E1049-85 §5.4.4 for one reversal.
    #[inline]
    fn push_three_point(&mut self, newest: Reversal, on_cycle: &mut impl FnMut(Cycle)) {
        three_point_step(&mut self.points, &mut self.start, self.residue, newest, on_cycle);
    }

    /// ISO 12110-2 four-point rule, with the newest point held aside likewise.
    #[inline]
    fn push_four_point(&mut self, newest: Reversal, on_cycle: &mut impl FnMut(Cycle)) {
        loop {
            let len = self.points.len();
            if len < 3 {
                break;
            }
            let first = self.points[len - 3].value;
            let inner_from = self.points[len - 2];
            let inner_to = self.points[len - 1];
            let inner_range = (inner_to.value - inner_from.value).abs();
            if inner_range <= (newest.value - inner_to.value).abs()
                && inner_range <= (inner_from.value - first).abs()
            {
                on_cycle(Cycle::between(inner_from, inner_to, 1.0));
                self.points.truncate(len - 2);
            } else {
                break;
            }
        }
        self.points.push(newest);
    }

    /// Emits every range still open as a half cycle, oldest first.
    fn emit_open_ranges_as_halves(&self, on_cycle: &mut impl FnMut(Cycle)) {
        for pair in self.points[self.start..].windows(2) {
            on_cycle(Cycle::between(pair[0], pair[1], 0.5));
        }
    }

    /// Ends the history: treats the residue and empties the stack.
    fn finish(&mut self, on_cycle: &mut impl FnMut(Cycle)) {
        match self.residue {
            Residue::Half => self.emit_open_ranges_as_halves(on_cycle),
            Residue::Repeat => close_residue(&self.points, self.method, on_cycle),
            Residue::Discard => {}
        }
        self.points.clear();
        self.start = 0;
    }
}

/// Counts the cycles of `residue` treated as a repeating sequence (ASTM E1049-85
/// §5.4.5) and emits them as full cycles.
///
/// The residue is closed on itself (its end joined to its start, dropping the junction
/// points that are not reversals of the periodic sequence), rotated to start and end at
/// its largest absolute value, and counted with `method`. Starting at a global extreme
/// leaves only the largest range open, as a run of equal half cycles that pair up into
/// full cycles.
fn close_residue(residue: &[Reversal], method: CountingMethod, on_cycle: &mut impl FnMut(Cycle)) {
    let mut cyclic: Vec<Reversal> = residue.to_vec();
    // Drop points that are not reversals once the end is joined to the start.
    loop {
        let n = cyclic.len();
        if n < 2 {
            return;
        }
        if cyclic[n - 1].value == cyclic[0].value {
            cyclic.pop();
            continue;
        }
        if n == 2 {
            break;
        }
        let (before_last, last) = (cyclic[n - 2].value, cyclic[n - 1].value);
        let (first, second) = (cyclic[0].value, cyclic[1].value);
        if (last - before_last) * (first - last) >= 0.0 {
            cyclic.pop();
        } else if (first - last) * (second - first) >= 0.0 {
            cyclic.remove(0);
        } else {
            break;
        }
    }
    let mut largest = 0;
    for (position, reversal) in cyclic.iter().enumerate() {
        if reversal.value.abs() > cyclic[largest].value.abs() {
            largest = position;
        }
    }
    let mut stack = CountingStack::new(method, Residue::Half);
    let mut halves: Vec<Cycle> = Vec::new();
    let mut sink = |cycle: Cycle| {
        if cycle.count == 1.0 {
            on_cycle(cycle);
        } else {
            halves.push(cycle);
        }
    };
    for &reversal in cyclic[largest..].iter().chain(&cyclic[..=largest]) {
        stack.push(reversal, &mut sink);
    }
    // Not `finish`: that would instantiate this function again, without end.
    stack.emit_open_ranges_as_halves(&mut sink);
    // What is left open is the largest range, run back and forth: equal half cycles that
    // together make full ones.
    for pair in halves.chunks(2) {
        match pair {
            [first, _] => on_cycle(Cycle { count: 1.0, ..*first }),
            [single] => on_cycle(*single),
            _ => {}
        }
    }
}

/// A streaming rainflow counter: push samples, receive cycles through a callback.
///
/// Memory is proportional to the residue (the open ranges), not to the signal. Call
/// [`RainflowCounter::finish`] after the last sample to treat the residue; the counter
/// is then ready for a new history.
#[derive(Clone, Debug)]
pub struct RainflowCounter {
    extractor: ReversalExtractor,
    stack: CountingStack,
    /// Index the next pushed sample gets.
    next_index: usize,
    /// Scratch space for the reversals of one chunk of samples.
    buffer: Vec<Reversal>,
}

impl RainflowCounter {
    /// A counter with `options`. Errors if the hysteresis gate is negative or not finite.
    pub fn new(options: &RainflowOptions) -> Result<Self, FatigueError> {
        Ok(RainflowCounter {
            extractor: ReversalExtractor::new(options.hysteresis)?,
            stack: CountingStack::new(options.method, options.residue),
            next_index: 0,
            buffer: Vec::new(),
        })
    }

    /// Pushes one sample; calls `on_cycle` for each cycle it closes.
    ///
    /// Errors if the sample is not finite (the sample is then ignored, and its index is
    /// not used again).
    #[inline]
    pub fn push(&mut self, sample: f64, on_cycle: &mut impl FnMut(Cycle)) -> Result<(), FatigueError> {
        let index = self.next_index;
        self.next_index += 1;
        let stack = &mut self.stack;
        self.extractor.push(sample, index, &mut |reversal| stack.push(reversal, on_cycle))
    }

    /// Pushes every sample of `samples` in order; stops at the first non-finite one.
    pub fn push_slice(
        &mut self,
        samples: &[f64],
        on_cycle: &mut impl FnMut(Cycle),
    ) -> Result<(), FatigueError> {
        // Reversals are extracted a chunk at a time into a small buffer (fast, and free
        // of data-dependent branches), then counted.
        let stack = &mut self.stack;
        let outcome = self.extractor.push_slice_in_chunks(
            samples,
            self.next_index,
            &mut self.buffer,
            &mut |reversals| stack.push_all(reversals, on_cycle),
        );
        self.next_index = match &outcome {
            // The bad sample's index is used up, as with `push`.
            Err(FatigueError::NonFiniteSample { index, .. }) => index + 1,
            _ => self.next_index + samples.len(),
        };
        outcome
    }

    /// Pushes already extracted reversals (values must alternate in direction; this is
    /// not checked). Their `index` fields are kept as given.
    pub fn push_reversals(&mut self, reversals: &[Reversal], on_cycle: &mut impl FnMut(Cycle)) {
        for &reversal in reversals {
            self.stack.push(reversal, on_cycle);
        }
    }

    /// The reversals currently open (the residue so far), oldest first.
    pub fn residue(&self) -> &[Reversal] {
        &self.stack.points[self.stack.start..]
    }

    /// Ends the history: emits the last reversal's cycles and the residue's, then resets
    /// the counter for a new history (sample indices start at 0 again).
    pub fn finish(&mut self, on_cycle: &mut impl FnMut(Cycle)) {
        let stack = &mut self.stack;
        self.extractor.finish(&mut |reversal| stack.push(reversal, on_cycle));
        self.stack.finish(on_cycle);
        self.next_index = 0;
    }
}

/// All rainflow cycles of `signal`, in the order they are found.
///
/// Errors on a non-finite sample or an invalid hysteresis gate.
pub fn rainflow(signal: &[f64], options: &RainflowOptions) -> Result<Vec<Cycle>, FatigueError> {
    // Random signals close about one cycle per three samples.
    let mut cycles = Vec::with_capacity(signal.len() / 3 + 8);
    rainflow_into(signal, options, &mut cycles)?;
    Ok(cycles)
}

/// As [`rainflow`], into `cycles` (cleared first), so a caller can reuse its storage.
/// On an error `cycles` holds the cycles found before the bad sample.
pub fn rainflow_into(
    signal: &[f64],
    options: &RainflowOptions,
    cycles: &mut Vec<Cycle>,
) -> Result<(), FatigueError> {
    cycles.clear();
    let mut counter = RainflowCounter::new(options)?;
    let mut sink = |cycle: Cycle| cycles.push(cycle);
    counter.push_slice(signal, &mut sink)?;
    counter.finish(&mut sink);
    // Finite samples can still span more than a double holds (±1.5e308): a range or mean
    // that overflowed would count as an infinite cycle.
    if cycles.iter().any(|c| !(c.range.is_finite() && c.mean.is_finite())) {
        return Err(FatigueError::NumericalOverflow);
    }
    Ok(())
}

/// The rainflow cycles of already extracted `reversals` (ignores `options.hysteresis`).
pub fn rainflow_of_reversals(reversals: &[Reversal], options: &RainflowOptions) -> Vec<Cycle> {
    let mut stack = CountingStack::new(options.method, options.residue);
    let mut cycles = Vec::with_capacity(reversals.len() / 2 + 8);
    let mut sink = |cycle: Cycle| cycles.push(cycle);
    for &reversal in reversals {
        stack.push(reversal, &mut sink);
    }
    stack.finish(&mut sink);
    cycles
}

#[cfg(test)]
mod tests {
    use super::*;

    const ASTM: [f64; 9] = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];

    fn options(method: CountingMethod, residue: Residue) -> RainflowOptions {
        RainflowOptions { method, residue, hysteresis: 0.0 }
    }

    fn tuples(cycles: &[Cycle]) -> Vec<(f64, f64, f64, usize, usize)> {
        cycles.iter().map(|c| (c.range, c.mean, c.count, c.start_index, c.end_index)).collect()
    }

    #[test]
    fn astm_example_in_extraction_order() {
        // REFERENCES.md (ASTM E1049-85 §5.4.4) and iamlikeme/rainflow
        // tests/test_rainflow.py TEST_CASE_1, indices included.
        let cycles = rainflow(&ASTM, &RainflowOptions::default()).unwrap();
        assert_eq!(
            tuples(&cycles),
            vec![
                (3.0, -0.5, 0.5, 0, 1),
                (4.0, -1.0, 0.5, 1, 2),
                (4.0, 1.0, 1.0, 4, 5),
                (8.0, 1.0, 0.5, 2, 3),
                (9.0, 0.5, 0.5, 3, 6),
                (8.0, 0.0, 0.5, 6, 7),
                (6.0, 1.0, 0.5, 7, 8),
            ]
        );
    }

    #[test]
    fn astm_repeating_history_gives_full_cycles_4_3_7_9() {
        // REFERENCES.md: the history treated as repeating (ASTM §5.4.5) has full cycles of
        // range 4, 3, 7 and 9, so Σ ΔS⁵ = 77,123.
        for method in [CountingMethod::ThreePoint, CountingMethod::FourPoint] {
            let cycles = rainflow(&ASTM, &options(method, Residue::Repeat)).unwrap();
            let ranges: Vec<f64> = cycles.iter().map(|c| c.range).collect();
            assert_eq!(ranges, vec![4.0, 3.0, 7.0, 9.0], "{method:?}");
            assert!(cycles.iter().all(|c| c.count == 1.0));
            let sum: f64 = cycles.iter().map(|c| c.range.powi(5)).sum();
            assert_eq!(sum, 77_123.0);
        }
    }

    #[test]
    fn discard_keeps_only_closed_cycles() {
        let cycles = rainflow(&ASTM, &options(CountingMethod::ThreePoint, Residue::Discard)).unwrap();
        assert_eq!(tuples(&cycles), vec![(4.0, 1.0, 1.0, 4, 5)]);
    }

    #[test]
    fn fatpack_four_point_cycles_and_residue() {
        // Gunnstein/fatpack fatpack/test.py TESTDATA: four-point cycles of the classified
        // reversals, the residue, and the cycles of the concatenated residue.
        let values = [
            4., 7., 2., 10., 5., 9., 3., 4., 2., 12., 5., 11., 1., 4., 3., 10., 6., 12., 4., 8., 1., 9., 4.,
            6.,
        ];
        let reversals: Vec<Reversal> =
            values.iter().enumerate().map(|(index, &value)| Reversal { value, index }).collect();
        let mut counter = RainflowCounter::new(&options(CountingMethod::FourPoint, Residue::Repeat)).unwrap();
        let mut closed = Vec::new();
        counter.push_reversals(&reversals, &mut |c| closed.push(c));
        let pairs: Vec<(f64, f64)> =
            closed.iter().map(|c| (values[c.start_index], values[c.end_index])).collect();
        assert_eq!(
            pairs,
            vec![(5., 9.), (3., 4.), (10., 2.), (5., 11.), (4., 3.), (10., 6.), (4., 8.), (1., 12.)]
        );
        let residue: Vec<f64> = counter.residue().iter().map(|r| r.value).collect();
        assert_eq!(residue, vec![4., 7., 2., 12., 1., 9., 4., 6.]);
        let mut from_residue = Vec::new();
        counter.finish(&mut |c| from_residue.push(c));
        // fatpack's cycles_residue [(4, 6), (4, 7), (9, 2), (1, 12)] as (range, mean).
        let mut found: Vec<(f64, f64)> = from_residue.iter().map(|c| (c.range, c.mean)).collect();
        found.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(found, vec![(2., 5.), (3., 5.5), (7., 5.5), (11., 6.5)]);
        assert!(from_residue.iter().all(|c| c.count == 1.0));
    }

    #[test]
    fn streaming_in_pieces_equals_one_call() {
        let signal: Vec<f64> =
            (0..500).map(|i| ((i * 7919) % 101) as f64 - 50.0 + 0.1 * (i % 7) as f64).collect();
        for method in [CountingMethod::ThreePoint, CountingMethod::FourPoint] {
            for residue in [Residue::Half, Residue::Repeat, Residue::Discard] {
                let opts = options(method, residue);
                let whole = rainflow(&signal, &opts).unwrap();
                let mut counter = RainflowCounter::new(&opts).unwrap();
                let mut pieces = Vec::new();
                let mut sink = |c: Cycle| pieces.push(c);
                for chunk in signal.chunks(37) {
                    counter.push_slice(chunk, &mut sink).unwrap();
                }
                counter.push(signal[0], &mut sink).unwrap();
                counter.finish(&mut sink);
                let mut reference = signal.clone();
                reference.push(signal[0]);
                assert_eq!(pieces, rainflow(&reference, &opts).unwrap());
                assert!(!whole.is_empty());
            }
        }
    }

    #[test]
    fn small_series() {
        // iamlikeme/rainflow test_extract_cycles_small_series, except [1, 2] (see
        // reversals.rs: here it is a half cycle, the package gives none).
        let o = RainflowOptions::default();
        assert!(rainflow(&[], &o).unwrap().is_empty());
        assert!(rainflow(&[1.0], &o).unwrap().is_empty());
        assert_eq!(tuples(&rainflow(&[1.0, 2.0, 3.0], &o).unwrap()), vec![(2.0, 2.0, 0.5, 0, 2)]);
        assert_eq!(tuples(&rainflow(&[1.0, 2.0], &o).unwrap()), vec![(1.0, 1.5, 0.5, 0, 1)]);
        for residue in [Residue::Half, Residue::Repeat, Residue::Discard] {
            let opts = options(CountingMethod::ThreePoint, residue);
            assert!(rainflow(&[], &opts).unwrap().is_empty());
            assert!(rainflow(&[2.0, 2.0], &opts).unwrap().is_empty());
        }
        // A repeating two-point history is one full cycle.
        assert_eq!(
            tuples(&rainflow(&[1.0, 3.0], &options(CountingMethod::FourPoint, Residue::Repeat)).unwrap()),
            vec![(2.0, 2.0, 1.0, 1, 0)]
        );
    }

    #[test]
    fn rejects_non_finite_samples() {
        let error = rainflow(&[1.0, f64::INFINITY], &RainflowOptions::default()).unwrap_err();
        assert_eq!(error.code(), "fatigue-non-finite-sample");
    }
}
