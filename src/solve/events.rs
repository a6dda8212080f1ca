//! Event logic: what counts as a crossing, the bracketing root finder that locates
//! the earliest crossing on the dense output, the order of simultaneous events, and
//! the Zeno monitor.
//!
//! All guards are located together (as in SUNDIALS' CVODE): one bracket is shrunk
//! until it is narrower than the time tolerance, always keeping at least one armed
//! guard crossing inside it, so it closes on the earliest crossing of any guard; the
//! guards crossing inside the final bracket are the simultaneous ones. This file
//! deliberately does not call resets or touch the step: the integrator does that.

use super::system::Direction;

/// Whether a guard armed in `direction` crosses its `level` between two consecutive
/// values, and if so in which direction it crossed.
///
/// Falling: `before >= level` and `after < level`; Rising: `before <= level` and
/// `after > level`. A guard sitting exactly at its level that then moves in the armed
/// direction crosses; one that arrives at the level exactly has not crossed yet.
#[inline]
pub(super) fn crossing(
    direction: Option<Direction>,
    level: f64,
    before: f64,
    after: f64,
) -> Option<Direction> {
    let falling = before >= level && after < level;
    let rising = before <= level && after > level;
    match direction {
        None => None,
        Some(Direction::Falling) => falling.then_some(Direction::Falling),
        Some(Direction::Rising) => rising.then_some(Direction::Rising),
        Some(Direction::Either) => {
            if falling {
                Some(Direction::Falling)
            } else if rising {
                Some(Direction::Rising)
            } else {
                None
            }
        }
    }
}

/// Whether any armed guard crosses between `before` and `after`.
#[inline]
pub(super) fn any_crossing(
    directions: &[Option<Direction>],
    levels: &[f64],
    before: &[f64],
    after: &[f64],
) -> bool {
    directions
        .iter()
        .zip(levels)
        .zip(before.iter().zip(after))
        .any(|((&direction, &level), (&b, &a))| crossing(direction, level, b, a).is_some())
}

/// Release the re-arming level of every guard that is back on its uncrossed side of
/// zero (`value >= 0` for Falling, `<= 0` for Rising): from then on it crosses at 0.
#[inline]
pub(super) fn release_levels(directions: &[Option<Direction>], levels: &mut [f64], values: &[f64]) {
    for ((direction, level), &value) in directions.iter().zip(levels.iter_mut()).zip(values) {
        if *level != 0.0 {
            let back = match direction {
                Some(Direction::Falling) => value >= 0.0,
                Some(Direction::Rising) => value <= 0.0,
                _ => true,
            };
            if back {
                *level = 0.0;
            }
        }
    }
}

/// Decide the pending re-arming of guards at the first point checked after an event.
///
/// `pending[i]` (NaN: none) is the value guard `i` was left at, strictly past zero,
/// by its own reset. If the guard has since moved back towards zero (the reset
/// reversed it, as a bounce does), it is re-armed at that value (`levels[i]`), so that
/// falling back past it without ever reaching zero is still a crossing. If it kept
/// moving away from zero (a reset that does not reverse it, such as an observation
/// event), the ordinary rule stands: it must come back to its uncrossed side first.
#[inline]
pub(super) fn resolve_pending(
    directions: &[Option<Direction>],
    levels: &mut [f64],
    pending: &mut [f64],
    values: &[f64],
) {
    for (((direction, level), slot), &value) in
        directions.iter().zip(levels.iter_mut()).zip(pending.iter_mut()).zip(values)
    {
        let start = *slot;
        if start.is_nan() {
            continue;
        }
        let reversed = match direction {
            Some(Direction::Falling) => value > start,
            Some(Direction::Rising) => value < start,
            _ => false,
        };
        *level = if reversed { start } else { 0.0 };
        *slot = f64::NAN;
    }
}

/// Whether `value` is strictly past zero in `direction` (below for Falling, above for
/// Rising).
#[inline]
pub(super) fn strictly_past(direction: Direction, value: f64) -> bool {
    match direction {
        Direction::Falling => value < 0.0,
        Direction::Rising => value > 0.0,
        Direction::Either => false,
    }
}

/// A bisection is forced when this many iterations have not halved the bracket.
/// Illinois converges superlinearly on a simple root while one end creeps in, so a
/// shorter span would interrupt it (2 costs a third more evaluations on a cubic).
const SAFEGUARD_ITERATIONS: usize = 4;

/// Largest number of root-finder iterations. Every `SAFEGUARD_ITERATIONS + 1`
/// iterations at least halve the bracket, so 400 close any bracket of the unit
/// interval far below `f64` resolution; the limit only guards against guards that are
/// not deterministic. The bracket stays valid when it is hit.
const MAX_ROOT_ITERATIONS: usize = 400;

/// A bracket `[lo, hi]` in the step's dimensionless time `θ`, with at least one armed
/// guard crossing between the values at its ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Bracket {
    /// Left end (no crossing before it within the step).
    pub(super) lo: f64,
    /// Right end: every guard crossing in the bracket has strictly crossed here.
    pub(super) hi: f64,
}

/// The guard values at the two ends of a bracket and a scratch vector.
pub(super) struct BracketValues<'a> {
    /// Guard values at the left end.
    pub(super) lo: &'a mut Vec<f64>,
    /// Guard values at the right end.
    pub(super) hi: &'a mut Vec<f64>,
    /// Scratch for the trial point.
    pub(super) trial: &'a mut Vec<f64>,
}

/// Shrink `bracket` until `hi − lo <= tolerance`, keeping a crossing inside it:
/// Illinois-modified regula falsi on the guard whose secant root is earliest, the
/// trial point kept `tolerance/2` inside the bracket (so the last iteration closes
/// it), with a bisection whenever `SAFEGUARD_ITERATIONS` iterations did not halve the
/// width.
///
/// `evaluate(θ, out)` writes the guard values at `θ`. On return `values.lo` and
/// `values.hi` hold the values at the final ends (the vectors may have been swapped
/// with `values.trial`).
pub(super) fn locate<E>(
    directions: &[Option<Direction>],
    levels: &[f64],
    mut bracket: Bracket,
    values: BracketValues<'_>,
    tolerance: f64,
    mut evaluate: impl FnMut(f64, &mut [f64]) -> Result<(), E>,
) -> Result<Bracket, E> {
    #[derive(Clone, Copy, PartialEq)]
    enum Moved {
        Low,
        High,
    }
    let BracketValues { lo, hi, trial } = values;
    let mut weight_lo = 1.0;
    let mut weight_hi = 1.0;
    let mut last_moved: Option<Moved> = None;
    // Widths after the last `SAFEGUARD_ITERATIONS` iterations, oldest first.
    let mut widths = [f64::INFINITY; SAFEGUARD_ITERATIONS];
    let mut bisect = false;
    for _ in 0..MAX_ROOT_ITERATIONS {
        let width = bracket.hi - bracket.lo;
        if width <= tolerance {
            break;
        }
        let fraction =
            if bisect { 0.5 } else { earliest_fraction(directions, levels, lo, hi, weight_lo, weight_hi) };
        let margin = 0.5 * tolerance;
        let theta = (bracket.lo + fraction * width).clamp(bracket.lo + margin, bracket.hi - margin);
        evaluate(theta, trial)?;
        let moved = if any_crossing(directions, levels, lo, trial) {
            bracket.hi = theta;
            std::mem::swap(hi, trial);
            Moved::High
        } else {
            bracket.lo = theta;
            std::mem::swap(lo, trial);
            Moved::Low
        };
        // Illinois: when the same end moves twice running, the value kept at the
        // other end is halved, so that the secant does not creep in from one side.
        match (moved, last_moved) {
            (Moved::High, Some(Moved::High)) => weight_lo *= 0.5,
            (Moved::Low, Some(Moved::Low)) => weight_hi *= 0.5,
            _ => {}
        }
        match moved {
            Moved::High => weight_hi = 1.0,
            Moved::Low => weight_lo = 1.0,
        }
        last_moved = Some(moved);
        let new_width = bracket.hi - bracket.lo;
        bisect = new_width > 0.5 * widths[0];
        widths.rotate_left(1);
        widths[SAFEGUARD_ITERATIONS - 1] = new_width;
    }
    Ok(bracket)
}

/// The earliest secant-root fraction in `[0, 1]` of the bracket among the crossing
/// guards, with the Illinois weights applied to the end values.
fn earliest_fraction(
    directions: &[Option<Direction>],
    levels: &[f64],
    lo: &[f64],
    hi: &[f64],
    weight_lo: f64,
    weight_hi: f64,
) -> f64 {
    let mut earliest: f64 = 1.0;
    for (((&direction, &level), &before), &after) in directions.iter().zip(levels).zip(lo).zip(hi) {
        if crossing(direction, level, before, after).is_some() {
            let a = weight_lo * (before - level);
            let b = weight_hi * (after - level);
            // `a` and `b` have opposite signs (or `a` is 0) and `b` is non-zero, so
            // the denominator is non-zero and the fraction lies in [0, 1].
            earliest = earliest.min(a / (a - b));
        }
    }
    earliest
}

/// The guards crossing inside the final bracket, ordered by their own secant root in
/// it (earliest first), ties by guard index: `(fraction, guard_index)` into `out`
/// (cleared first; allocation-free when `out` has capacity for every guard).
pub(super) fn order_simultaneous(
    directions: &[Option<Direction>],
    levels: &[f64],
    lo: &[f64],
    hi: &[f64],
    out: &mut Vec<(f64, usize)>,
) {
    out.clear();
    for (index, (((&direction, &level), &before), &after)) in
        directions.iter().zip(levels).zip(lo).zip(hi).enumerate()
    {
        if crossing(direction, level, before, after).is_some() {
            let a = before - level;
            let b = after - level;
            out.push((a / (a - b), index));
        }
    }
    // Keys are unique (the index breaks ties), so the unstable sort is deterministic.
    out.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
}

/// Watches event times for Zeno behaviour: more than `limit` events of one guard within the
/// window. Each guard counts its own events (simultaneous events of many guards, such as a
/// hundred cargos landing together, are not an accumulation): a ring buffer of its last
/// `limit` event times, made when the guard first fires.
#[derive(Clone, Debug, Default)]
pub(super) struct ZenoMonitor {
    /// The number of events a guard may have within the window.
    limit: usize,
    /// Per guard: where its ring starts in `times`, if it has fired; its oldest entry; how
    /// many times it holds (at most `limit`).
    rings: Vec<Ring>,
    /// The rings, `limit` times each, in the order the guards first fired.
    times: Vec<f64>,
}

#[derive(Clone, Copy, Debug, Default)]
struct Ring {
    start: Option<usize>,
    head: usize,
    count: usize,
}

impl ZenoMonitor {
    /// Empty the monitor and size it for `n_guards` guards of `limit` events each (keeps its
    /// allocations).
    pub(super) fn reset(&mut self, n_guards: usize, limit: usize) {
        self.limit = limit;
        self.rings.clear();
        self.rings.resize(n_guards, Ring::default());
        self.times.clear();
    }

    /// Record an event of `guard` at `time`; `true` when it is the guard's `limit + 1`-th
    /// event within `window` seconds.
    pub(super) fn record(&mut self, guard: usize, time: f64, window: f64) -> bool {
        let limit = self.limit;
        if limit == 0 {
            return true;
        }
        let ring = &mut self.rings[guard];
        let start = *ring.start.get_or_insert_with(|| {
            self.times.resize(self.times.len() + limit, 0.0);
            self.times.len() - limit
        });
        let times = &mut self.times[start..start + limit];
        if ring.count < limit {
            times[(ring.head + ring.count) % limit] = time;
            ring.count += 1;
            return false;
        }
        let oldest = times[ring.head];
        times[ring.head] = time;
        ring.head = (ring.head + 1) % limit;
        time - oldest <= window
    }
}

/// The most iterations of [`zero_between`] (it converges superlinearly; the bound only
/// matters for a function that is not continuous).
pub const ZERO_ITERATIONS: usize = 60;

/// Where `f`, of opposite signs `fa` at `a` and `fb` at `b` (`a < b`), is zero: the Illinois
/// variant of regula falsi, safeguarded by bisection, until the bracket is narrower than
/// `tolerance` or `f` is exactly zero (or not finite) at the last trial point, which is
/// returned. Used for the extrema of outputs and guards, where `f` is a rate.
pub fn zero_between(f: impl FnMut(f64) -> f64, a: (f64, f64), b: (f64, f64), tolerance: f64) -> f64 {
    illinois(f, a, b, tolerance).0
}

/// Where `f`, of opposite signs `fa` at `a` and `fb` at `b` (`a < b`), changes sign: two
/// times no further apart than `tolerance`, the first on `a`'s side of the change and the
/// second past it (where `f` has `b`'s sign or is zero). Used for the branches of outputs,
/// which take one value on each side.
pub fn sign_change_between(
    f: impl FnMut(f64) -> f64,
    a: (f64, f64),
    b: (f64, f64),
    tolerance: f64,
) -> (f64, f64) {
    let (x, left, right) = illinois(f, a, b, tolerance);
    if right - left <= tolerance {
        (left, right)
    } else {
        // Stopped on an exact zero at `x`: the two sides are just around it.
        ((x - 0.5 * tolerance).max(left), (x + 0.5 * tolerance).min(right))
    }
}

/// The iteration of [`zero_between`]: the last trial point and the final bracket.
fn illinois(
    mut f: impl FnMut(f64) -> f64,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    tolerance: f64,
) -> (f64, f64, f64) {
    let mut side = 0i8;
    let mut x = 0.5 * (a + b);
    for _ in 0..ZERO_ITERATIONS {
        x = (a * fb - b * fa) / (fb - fa);
        if !(x > a && x < b) {
            x = 0.5 * (a + b);
        }
        let fx = f(x);
        if fx == 0.0 || !fx.is_finite() {
            break;
        }
        if (fx > 0.0) == (fa > 0.0) {
            (a, fa) = (x, fx);
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            (b, fb) = (x, fx);
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
        if b - a <= tolerance {
            break;
        }
    }
    (x, a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_rules_follow_the_armed_direction() {
        let falling = Some(Direction::Falling);
        let rising = Some(Direction::Rising);
        assert_eq!(crossing(falling, 0.0, 1.0, -1.0), Some(Direction::Falling));
        assert_eq!(crossing(falling, 0.0, 0.0, -1e-300), Some(Direction::Falling));
        assert_eq!(crossing(falling, 0.0, 1.0, 0.0), None);
        assert_eq!(crossing(falling, 0.0, -1.0, 1.0), None);
        assert_eq!(crossing(rising, 0.0, 0.0, 1e-300), Some(Direction::Rising));
        assert_eq!(crossing(rising, 0.0, -1.0, 0.0), None);
        assert_eq!(crossing(None, 0.0, 1.0, -1.0), None);
        assert_eq!(crossing(Some(Direction::Either), 0.0, -1.0, 2.0), Some(Direction::Rising));
        assert_eq!(crossing(falling, -0.5, -0.4, -0.6), Some(Direction::Falling));
    }

    /// The root finder on `g(θ) = (θ − r)³ + (θ − r)` closes on `r` with the right end
    /// strictly past the root, in a few iterations.
    #[test]
    fn locates_a_cubic_root_from_the_right() {
        let root = 0.3141592653589793;
        let guard = |theta: f64| -((theta - root).powi(3) + (theta - root));
        let directions = [Some(Direction::Falling)];
        let levels = [0.0];
        let (mut lo, mut hi, mut trial) = (vec![guard(0.0)], vec![guard(1.0)], vec![0.0]);
        let mut evaluations = 0;
        let bracket = locate::<()>(
            &directions,
            &levels,
            Bracket { lo: 0.0, hi: 1.0 },
            BracketValues { lo: &mut lo, hi: &mut hi, trial: &mut trial },
            1e-12,
            |theta, out| {
                evaluations += 1;
                out[0] = guard(theta);
                Ok(())
            },
        )
        .unwrap();
        assert!(bracket.hi - bracket.lo <= 1e-12);
        assert!(bracket.lo <= root && root < bracket.hi, "{bracket:?}");
        assert!(hi[0] < 0.0 && lo[0] >= 0.0);
        assert!(evaluations <= 12, "{evaluations} evaluations");
    }

    /// Two guards: the root finder closes on the earlier crossing, and both are
    /// ordered when they fall in the same final bracket.
    #[test]
    fn closes_on_the_earliest_of_two_guards() {
        let roots = [0.7, 0.2];
        let directions = [Some(Direction::Falling), Some(Direction::Rising)];
        let levels = [0.0, 0.0];
        let evaluate_into = |theta: f64, out: &mut [f64]| {
            out[0] = roots[0] - theta;
            out[1] = theta - roots[1];
        };
        let (mut lo, mut hi, mut trial) = (vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]);
        evaluate_into(0.0, &mut lo);
        evaluate_into(1.0, &mut hi);
        let bracket = locate::<()>(
            &directions,
            &levels,
            Bracket { lo: 0.0, hi: 1.0 },
            BracketValues { lo: &mut lo, hi: &mut hi, trial: &mut trial },
            1e-12,
            |theta, out| {
                evaluate_into(theta, out);
                Ok(())
            },
        )
        .unwrap();
        assert!(bracket.lo <= 0.2 && 0.2 < bracket.hi && bracket.hi - bracket.lo <= 1e-12);
        let mut order = Vec::new();
        order_simultaneous(&directions, &levels, &lo, &hi, &mut order);
        assert_eq!(order.len(), 1);
        assert_eq!(order[0].1, 1);
    }

    #[test]
    fn simultaneous_guards_are_ordered_by_their_own_root() {
        let directions = [Some(Direction::Falling); 3];
        let levels = [0.0; 3];
        let lo = [1.0, 3.0, 1.0];
        let hi = [-1.0, -1.0, -3.0];
        let mut order = Vec::new();
        order_simultaneous(&directions, &levels, &lo, &hi, &mut order);
        let indices: Vec<usize> = order.iter().map(|entry| entry.1).collect();
        assert_eq!(indices, vec![2, 0, 1]);
    }

    #[test]
    fn zeno_monitor_counts_events_in_the_window() {
        let mut monitor = ZenoMonitor::default();
        monitor.reset(2, 3);
        assert!(!monitor.record(0, 0.0, 1.0));
        assert!(!monitor.record(0, 0.5, 1.0));
        assert!(!monitor.record(0, 0.9, 1.0));
        // Fourth event: 0.0 .. 1.5 spans more than the window.
        assert!(!monitor.record(0, 1.5, 1.0));
        // Fifth: 0.5 .. 1.5 = 1.0 <= window: four events within the window.
        assert!(monitor.record(0, 1.5, 1.0));
    }

    #[test]
    fn zeno_monitor_counts_each_guard_on_its_own() {
        let mut monitor = ZenoMonitor::default();
        monitor.reset(1000, 3);
        // A thousand guards firing at the same instant: one event each, no accumulation.
        for guard in 0..1000 {
            assert!(!monitor.record(guard, 1.0, 1e-9));
        }
        // Guard 7 firing again and again at that instant is one.
        for _ in 0..2 {
            assert!(!monitor.record(7, 1.0, 1e-9));
        }
        assert!(monitor.record(7, 1.0, 1e-9));
    }
}
