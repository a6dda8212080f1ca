//! The contract between the integrator and the model it integrates.
//!
//! A hybrid system is a set of ordinary differential equations whose right-hand side
//! depends on a discrete *mode*, plus scalar *guard* functions whose zero crossings are
//! events, each with a *reset* that may jump the state and change the mode. The
//! integrator only ever talks to a model through [`HybridSystem`]; it knows nothing of
//! the model language, the IR or the JIT.
//!
//! This file deliberately holds no numerics: it is the trait, the mode type and the
//! crossing direction.

/// The discrete mode of a hybrid system: a bit set, one bit per contact in `stow`
/// (bit `i` set: contact `i` is in contact). The integrator never interprets the
/// bits; it passes the mode to the system and stores what resets return.
pub type Mode = u64;

/// The direction of a zero crossing of a guard.
///
/// A guard is *armed* in a mode with one of these directions (see
/// [`HybridSystem::guard_direction`]); an event reported to the observer carries the
/// direction it actually crossed in, which is always [`Direction::Rising`] or
/// [`Direction::Falling`], never [`Direction::Either`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    /// From a value `<= 0` to a value `> 0` (lift-off in `stow`).
    Rising,
    /// From a value `>= 0` to a value `< 0` (touchdown in `stow`).
    Falling,
    /// Either of the two.
    Either,
}

/// A hybrid system the integrator can drive.
///
/// The integrator is generic over this trait (monomorphised, no `dyn`), calls it
/// through `&mut self` so an implementation may cache (an input segment cursor, a
/// JIT context), and never allocates on its behalf. The methods must be
/// deterministic functions of their arguments: the integrator re-evaluates the same
/// point more than once (dense output, root finding) and relies on equal answers.
///
/// Implementations must not panic on finite input; a non-finite value they return is
/// reported by the integrator as a typed error naming the state or guard index.
pub trait HybridSystem {
    /// Number of continuous states; `y` and `dydt` always have this length.
    fn n_states(&self) -> usize;

    /// Number of guards; `g` always has this length.
    fn n_guards(&self) -> usize;

    /// The right-hand side: write `dy/dt` at time `t`, state `y`, in `mode`.
    fn rhs(&mut self, t: f64, y: &[f64], mode: Mode, dydt: &mut [f64]);

    /// Evaluate every guard at time `t`, state `y`, in `mode`, into `g`.
    fn guards(&mut self, t: f64, y: &[f64], mode: Mode, g: &mut [f64]);

    /// Which crossing of guard `guard_index` is an event in `mode`; `None` when the
    /// guard is not armed in that mode.
    fn guard_direction(&self, guard_index: usize, mode: Mode) -> Option<Direction>;

    /// The guards' time derivatives along the solution at time `t`, state `y`, in `mode`,
    /// into `out`; `false` (the default) when the system does not provide them. With them
    /// the integrator also finds a crossing that comes and goes between two of its checks
    /// (a guard's extremum past its level, located where its rate is zero).
    fn guard_rates(&mut self, t: f64, y: &[f64], mode: Mode, out: &mut [f64]) -> bool {
        let _ = (t, y, mode, out);
        false
    }

    /// Apply guard `guard_index`'s reset at time `t`: update `y` in place and return
    /// the new mode (return `mode` unchanged for a reset that only jumps the state).
    fn reset(&mut self, guard_index: usize, t: f64, y: &mut [f64], mode: Mode) -> Mode;
}
