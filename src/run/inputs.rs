//! The hull motions of a run, sampled for the backend: the input vector `u(t)` (nine channels
//! per vehicle, in the order of `ir::system::CHANNELS`) and the breakpoints of all of them.

use crate::motion::Motion;

/// Samples the vehicles' motions. Each copy keeps its own cursors, so the integrator's system
/// and its observer can each have one.
#[derive(Debug, Clone)]
pub struct Inputs<'a> {
    motions: &'a [Motion],
    cursors: Vec<usize>,
    u: Vec<f64>,
    last_t: f64,
    /// The inputs and, after them, their slopes (for the outputs' rates).
    with_slopes: Vec<f64>,
}

impl<'a> Inputs<'a> {
    /// Inputs over the given motions (one per vehicle, in the system's order).
    pub fn new(motions: &'a [Motion]) -> Inputs<'a> {
        Inputs {
            motions,
            cursors: vec![0; motions.len()],
            u: vec![0.0; 9 * motions.len()],
            last_t: f64::NAN,
            with_slopes: vec![0.0; 18 * motions.len()],
        }
    }

    /// The input vector at time `t`.
    #[inline]
    pub fn at(&mut self, t: f64) -> &[f64] {
        // The integrator evaluates the same time several times in a row (FSAL, guards, dense
        // output): interpolate once.
        if t != self.last_t {
            for (v, m) in self.motions.iter().enumerate() {
                let ch = m.at(t, &mut self.cursors[v]);
                self.u[9 * v..9 * v + 9].copy_from_slice(&ch);
            }
            self.last_t = t;
        }
        &self.u
    }

    /// Sets the slopes that [`Inputs::with_slopes_at`] appends: those of the segments
    /// holding `t` (the middle of a step, which never crosses a sample time).
    pub fn set_slopes(&mut self, t: f64) {
        let n = self.u.len();
        for (v, m) in self.motions.iter().enumerate() {
            let slope = m.slope_at(t, &mut self.cursors[v]);
            self.with_slopes[n + 9 * v..n + 9 * v + 9].copy_from_slice(&slope);
        }
    }

    /// The inputs at `t`, then the slopes last set.
    #[inline]
    pub fn with_slopes_at(&mut self, t: f64) -> &[f64] {
        let n = self.u.len();
        self.at(t);
        self.with_slopes[..n].copy_from_slice(&self.u);
        &self.with_slopes
    }
}

/// Every sample time of every motion, sorted and without duplicates.
pub fn breakpoints(motions: &[Motion]) -> Vec<f64> {
    let tables: Vec<&[f64]> = motions.iter().map(Motion::breakpoints).filter(|b| !b.is_empty()).collect();
    match tables.as_slice() {
        [] => Vec::new(),
        [one] => one.to_vec(),
        many => {
            let mut all: Vec<f64> = many.iter().flat_map(|b| b.iter().copied()).collect();
            all.sort_by(f64::total_cmp);
            all.dedup();
            all
        }
    }
}

/// The end of the shortest motion table (`None` when every hull is stationary).
pub fn end_of_motion(motions: &[Motion]) -> Option<f64> {
    motions.iter().filter_map(|m| m.duration()).reduce(f64::min)
}
