//! Following a function between two times on a step's dense output: where its extrema are
//! (from its rate at the ends, and the cubic through the ends when the rate does not change
//! sign), and, for a curved function (`ir::switches::Degree`), the knots between which that
//! test is enough (docs/physics.md §9).

use crate::solve;

/// A curved function (`ir::switches::Degree`) is resolved on an interval when the cubic
/// through its ends' values and rates is within this fraction of its size at the test
/// points: then it has no turn the cubic test misses that moves it by more.
const RESOLUTION: f64 = 1e-6;

/// How many times an interval of a step is halved at most to resolve a curved function
/// (2^12 intervals in a step): beyond, the function is noise at the step's scale.
const MAX_HALVINGS: u8 = 12;

/// Times inside a step and, at each, the values and rates of a family of functions (the
/// outputs, or the switching functions), between which every curved one of them is
/// resolved.
#[derive(Debug, Default)]
pub(super) struct Knots {
    pub(super) times: Vec<f64>,
    /// `width` values per knot.
    values: Vec<f64>,
    rates: Vec<f64>,
    width: usize,
    /// How often the interval after each knot was halved.
    halvings: Vec<u8>,
    /// Scratch for the trial points: an interval's middle, and a quarter.
    mid_values: Vec<f64>,
    mid_rates: Vec<f64>,
    trial_values: Vec<f64>,
    trial_rates: Vec<f64>,
}

impl Knots {
    /// One knot at `t` for a family of `width` functions.
    pub(super) fn reset(&mut self, width: usize, t: f64, (values, rates): (&[f64], &[f64])) {
        self.width = width;
        self.times.clear();
        self.values.clear();
        self.rates.clear();
        self.halvings.clear();
        self.push(t, (values, rates));
    }

    /// A knot after the last.
    pub(super) fn push(&mut self, t: f64, (values, rates): (&[f64], &[f64])) {
        self.times.push(t);
        self.values.extend_from_slice(&values[..self.width]);
        self.rates.extend_from_slice(&rates[..self.width]);
        self.halvings.push(0);
    }

    pub(super) fn len(&self) -> usize {
        self.times.len()
    }

    /// Function `j`'s value and rate at knot `i`.
    pub(super) fn at(&self, i: usize, j: usize) -> (f64, f64) {
        (self.values[i * self.width + j], self.rates[i * self.width + j])
    }

    /// Halves intervals until the cubic through each interval's ends fits every function of
    /// `curved` at the test points (the interval's middle; its quarters too, the first time,
    /// so that a function periodic over the interval is not taken for flat). `eval` gives
    /// the family's values and rates at a time.
    pub(super) fn refine(&mut self, curved: &[usize], eval: &mut impl FnMut(f64, &mut [f64], &mut [f64])) {
        let w = self.width;
        for scratch in
            [&mut self.mid_values, &mut self.mid_rates, &mut self.trial_values, &mut self.trial_rates]
        {
            scratch.resize(w, 0.0);
        }
        let (mut mid_values, mut mid_rates) =
            (std::mem::take(&mut self.mid_values), std::mem::take(&mut self.mid_rates));
        let mut i = 0;
        while i + 1 < self.len() {
            let halvings = self.halvings[i];
            if halvings >= MAX_HALVINGS {
                i += 1;
                continue;
            }
            let (ta, tb) = (self.times[i], self.times[i + 1]);
            let mid = 0.5 * (ta + tb);
            eval(mid, &mut mid_values, &mut mid_rates);
            let mut resolved = self.fits(i, curved, 0.5, &mid_values, &mid_rates);
            if resolved && halvings == 0 {
                for theta in [0.25, 0.75] {
                    let mut values = std::mem::take(&mut self.trial_values);
                    let mut rates = std::mem::take(&mut self.trial_rates);
                    eval(ta + theta * (tb - ta), &mut values, &mut rates);
                    resolved &= self.fits(i, curved, theta, &values, &rates);
                    (self.trial_values, self.trial_rates) = (values, rates);
                }
            }
            if resolved {
                i += 1;
                continue;
            }
            self.times.insert(i + 1, mid);
            let at = (i + 1) * w;
            self.values.splice(at..at, mid_values.iter().copied());
            self.rates.splice(at..at, mid_rates.iter().copied());
            self.halvings[i] = halvings + 1;
            self.halvings.insert(i + 1, halvings + 1);
        }
        (self.mid_values, self.mid_rates) = (mid_values, mid_rates);
    }

    /// Whether the cubic Hermite interpolant of each `curved` function on interval `i`
    /// matches `values` and `rates` at `θ` (within [`RESOLUTION`] of the function's size).
    fn fits(&self, i: usize, curved: &[usize], theta: f64, values: &[f64], rates: &[f64]) -> bool {
        let span = self.times[i + 1] - self.times[i];
        let t = theta;
        let (h00, h10, h01, h11) = (
            2.0 * t * t * t - 3.0 * t * t + 1.0,
            t * t * t - 2.0 * t * t + t,
            -2.0 * t * t * t + 3.0 * t * t,
            t * t * t - t * t,
        );
        let (d00, d10, d01, d11) = (
            6.0 * t * t - 6.0 * t,
            3.0 * t * t - 4.0 * t + 1.0,
            -6.0 * t * t + 6.0 * t,
            3.0 * t * t - 2.0 * t,
        );
        curved.iter().all(|&j| {
            let ((o0, r0), (o1, r1)) = (self.at(i, j), self.at(i + 1, j));
            let (v, r) = (values[j], rates[j]);
            if !(v.is_finite()
                && r.is_finite()
                && o0.is_finite()
                && o1.is_finite()
                && r0.is_finite()
                && r1.is_finite())
            {
                // Nothing to resolve: a value that is not finite is noted where it is taken.
                return true;
            }
            let h = h00 * o0 + h10 * span * r0 + h01 * o1 + h11 * span * r1;
            let dh = (d00 * o0 + d10 * span * r0 + d01 * o1 + d11 * span * r1) / span;
            let size = o0.abs().max(o1.abs()).max(v.abs());
            let rate_size = (r0.abs().max(r1.abs()).max(r.abs())) * span;
            (v - h).abs() <= RESOLUTION * size && (r - dh).abs() * span <= RESOLUTION * rate_size.max(size)
        })
    }
}

/// The local extrema inside `(t0, t1)` of a smooth function with values and rates `(o, r)`
/// at the ends and rate `rate(t)`, each located to `tolerance` in time: a sign change of the
/// rate between the ends is one; with the same sign at both, the cubic through the ends
/// tells whether a peak and a valley may lie between, and the rate at its turning point
/// decides. Returns the times and how many (at most two).
pub(super) fn extrema_between(
    mut rate: impl FnMut(f64) -> f64,
    (t0, t1): (f64, f64),
    ((o0, a), (o1, b)): ((f64, f64), (f64, f64)),
    tolerance: f64,
) -> ([f64; 2], usize) {
    if !(a.is_finite() && b.is_finite()) {
        return ([0.0; 2], 0);
    }
    if a * b < 0.0 {
        return ([solve::zero_between(rate, (t0, a), (t1, b), tolerance), 0.0], 1);
    }
    let span = t1 - t0;
    let Some(vertex) = cubic_turning_point(o0, o1, a * span, b * span) else {
        return ([0.0; 2], 0);
    };
    let tv = t0 + vertex * span;
    let rv = rate(tv);
    if !(rv.is_finite() && rv * a < 0.0) {
        return ([0.0; 2], 0);
    }
    let first = solve::zero_between(&mut rate, (t0, a), (tv, rv), tolerance);
    let second = solve::zero_between(&mut rate, (tv, rv), (t1, b), tolerance);
    ([first, second], 2)
}

/// Where the cubic through values `o0`, `o1` and slopes `m0`, `m1` (per unit of `θ`) at
/// `θ = 0` and `1` turns inside `(0, 1)`, when its slope changes sign there: the point that
/// decides whether a peak and a valley, or two zero crossings, lie between two ends that do
/// not show them.
fn cubic_turning_point(o0: f64, o1: f64, m0: f64, m1: f64) -> Option<f64> {
    if m0 == 0.0 || m1 == 0.0 || m0 * m1 < 0.0 {
        return None;
    }
    let qa = 6.0 * o0 + 3.0 * m0 - 6.0 * o1 + 3.0 * m1;
    let qb = -6.0 * o0 - 4.0 * m0 + 6.0 * o1 - 2.0 * m1;
    let qc = m0;
    if qa == 0.0 || qb * qb - 4.0 * qa * qc <= 0.0 {
        return None;
    }
    let vertex = -qb / (2.0 * qa);
    (vertex > 0.0 && vertex < 1.0).then_some(vertex)
}
