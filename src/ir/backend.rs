//! The interface every backend implements: the interpreter (the reference) and the JIT.
//!
//! All functions take the time `t`, the states `y`, the input channels `u` at `t`, the
//! parameters `p` and the mode bits, as the system in `ir::system` defines them. A backend is
//! cheap to clone (compiled code is shared), so parallel runs each take their own.

use crate::solve::Mode;

/// The mode after a reset: `mode` with each of `bits` set where its value (computed on the new
/// state) is non-zero and cleared where it is zero. Both backends end their reset with it.
pub fn mode_after(mode: &Mode, bits: &[u32], values: &[f64]) -> Mode {
    let mut after = mode.clone();
    for (&bit, &v) in bits.iter().zip(values) {
        after.set(bit, v != 0.0);
    }
    after
}

/// The functions of a compiled hybrid system.
pub trait Backend: Clone + Send {
    /// `dy/dt`.
    fn rhs(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, dydt: &mut [f64]);

    /// The guard values, one per contact (the gaps).
    fn guards(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, g: &mut [f64]);

    /// The reset of arm `arm` of guard `guard` (see [`Guard`](super::Guard)): jumps `y` in
    /// place (every new value computed from the state before) and returns the mode after
    /// (its bits computed from the new state). A contact's touchdown is one: the momentum
    /// balance, then the contact's bit set.
    #[allow(clippy::too_many_arguments)]
    fn reset(
        &mut self,
        guard: usize,
        arm: usize,
        t: f64,
        y: &mut [f64],
        u: &[f64],
        p: &[f64],
        mode: &Mode,
    ) -> Mode;

    /// The outputs, in the system's order.
    fn outputs(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]);

    /// The time derivatives of the outputs along the solution, in the system's order: `u`
    /// holds the input channels, then their slopes (`2 n_inputs` values; see
    /// [`System::output_rates`](super::System::output_rates)).
    fn output_rates(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]);

    /// The time derivatives of the guards (the gaps' rates), with `u` as for
    /// [`Backend::output_rates`].
    fn guard_rates(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, g: &mut [f64]);

    /// The switching functions (see [`System::switches`](super::System::switches)), in the
    /// system's order.
    fn switches(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]);

    /// The time derivatives of the switching functions, with `u` as for
    /// [`Backend::output_rates`].
    fn switch_rates(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]);

    /// The values of the Jacobian's entries (see [`System::jacobian`](super::System::jacobian)),
    /// in the system's order.
    fn jacobian(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]);

    /// The number of states.
    fn n_states(&self) -> usize;
}
