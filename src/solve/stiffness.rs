//! An estimate of how fast a system's fastest motion is at one point: the spectral radius of
//! the Jacobian of its right-hand side, found without the Jacobian.
//!
//! Power iteration on finite-difference Jacobian-vector products `J v ≈ (f(y + εv) − f(y))/ε`,
//! the estimate being the geometric mean of the growth `|J w| / |w|` over many products
//! after a burn-in (Gelfand's formula, `ρ = lim |Jᵏ v|^(1/k)`). A single ratio would measure
//! the Jacobian's norm, not its spectral radius: for a mass on a spring (`q̇ = v`,
//! `v̇ = −ω² q`) the growth alternates between `ω²` and `1`, whose geometric mean is `ω`.
//! It is an estimate of the order of magnitude, made to tell a run that an explicit method
//! cannot finish (its stable step is about `3.3 / ρ`) before it starts, not an eigenvalue
//! solver.

use super::system::{HybridSystem, Mode};

/// Products before the growth is measured, and products it is measured over (each two
/// right-hand sides).
const BURN_IN: usize = 12;
/// See [`BURN_IN`].
const MEASURED: usize = 36;

/// The estimated spectral radius (1/s) of the Jacobian of `system` at `(t, y)` in `mode`;
/// 0 for a system that does not change under a perturbation, infinite if the right-hand side
/// is not finite there or a perturbation makes it so.
pub fn spectral_radius<S: HybridSystem>(system: &mut S, t: f64, y: &[f64], mode: &Mode) -> f64 {
    let n = y.len();
    if n == 0 {
        return 0.0;
    }
    let mut f0 = vec![0.0; n];
    system.rhs(t, y, mode, &mut f0);
    if f0.iter().any(|v| !v.is_finite()) {
        return f64::INFINITY;
    }
    // Scaled by the largest component, so that a Jacobian of 1e300 (an absurd damping on a
    // small mass) does not overflow the squares and read as no motion at all.
    let norm = |v: &[f64]| {
        let largest = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if largest == 0.0 || !largest.is_finite() {
            return largest;
        }
        largest * v.iter().map(|x| (x / largest) * (x / largest)).sum::<f64>().sqrt()
    };
    let scale = 1.0 + norm(y);
    // A fixed start with every component non-zero and of mixed signs (no randomness: the
    // same model gives the same estimate).
    let mut v: Vec<f64> = (0..n).map(|i| 1.0 + 0.5 * ((i * 7919) % 13) as f64 / 13.0).collect();
    for (i, x) in v.iter_mut().enumerate() {
        if i % 2 == 1 {
            *x = -*x;
        }
    }
    let mut trial = vec![0.0; n];
    let mut f = vec![0.0; n];
    let mut difference = vec![0.0; n];
    let mut jv = vec![0.0; n];
    // J v, by a one-sided difference with a step that keeps `y ± εv` well inside precision.
    // Both sides are tried and the larger kept: a force such as a compression-only damper,
    // `max(0, −c v)`, is stiff on one side of `v = 0` only.
    let mut product = |v: &[f64], out: &mut [f64]| -> bool {
        let length = norm(v);
        if length == 0.0 {
            out.fill(0.0);
            return true;
        }
        let epsilon = 1e-7 * scale / length;
        let mut best = -1.0;
        for sign in [1.0, -1.0] {
            for ((t, &yi), &vi) in trial.iter_mut().zip(y).zip(v) {
                *t = yi + sign * epsilon * vi;
            }
            system.rhs(t, &trial, mode, &mut f);
            for ((d, &fi), &f0i) in difference.iter_mut().zip(&f).zip(&f0) {
                *d = sign * (fi - f0i) / epsilon;
            }
            if !difference.iter().all(|x| x.is_finite()) {
                return false;
            }
            let size = norm(&difference);
            if size > best {
                best = size;
                out.copy_from_slice(&difference);
            }
        }
        true
    };
    let mut log_growth = 0.0;
    let mut measured = 0;
    for round in 0..BURN_IN + MEASURED {
        let length = norm(&v);
        if length == 0.0 {
            break;
        }
        if !length.is_finite() {
            return f64::INFINITY;
        }
        for x in v.iter_mut() {
            *x /= length;
        }
        if !product(&v, &mut jv) {
            return f64::INFINITY;
        }
        let growth = norm(&jv);
        if growth == 0.0 {
            // A direction the system does not change along: nothing faster was found.
            break;
        }
        if round >= BURN_IN {
            log_growth += growth.ln();
            measured += 1;
        }
        std::mem::swap(&mut v, &mut jv);
    }
    if measured == 0 { 0.0 } else { (log_growth / measured as f64).exp() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::Direction;

    /// `n` masses on springs to the ground, each `q̇ = v`, `v̇ = −ω_i² q − 2 ζ ω_i v`.
    struct Oscillators {
        omegas: Vec<f64>,
        zeta: f64,
    }

    impl HybridSystem for Oscillators {
        fn n_states(&self) -> usize {
            2 * self.omegas.len()
        }
        fn n_guards(&self) -> usize {
            0
        }
        fn rhs(&mut self, _t: f64, y: &[f64], _mode: &Mode, dydt: &mut [f64]) {
            for (i, &w) in self.omegas.iter().enumerate() {
                dydt[2 * i] = y[2 * i + 1];
                dydt[2 * i + 1] = -w * w * y[2 * i] - 2.0 * self.zeta * w * y[2 * i + 1];
            }
        }
        fn guards(&mut self, _t: f64, _y: &[f64], _mode: &Mode, _g: &mut [f64]) {}
        fn guard_direction(&self, _i: usize, _mode: &Mode) -> Option<Direction> {
            None
        }
        fn reset(&mut self, _i: usize, _t: f64, _y: &mut [f64], mode: &Mode) -> Mode {
            mode.clone()
        }
    }

    #[test]
    fn the_fastest_oscillator_sets_the_estimate() {
        for zeta in [0.0, 0.05, 0.5] {
            let mut system = Oscillators { omegas: vec![3.0, 120.0, 4.5e4], zeta };
            let rho =
                spectral_radius(&mut system, 0.0, &[0.001, 0.0, 0.0, 0.1, 0.002, -0.3], &Mode::from_bits(0));
            // |λ| = ω for every damping below critical.
            assert!((rho / 4.5e4 - 1.0).abs() < 0.05, "zeta {zeta}: {rho}");
        }
        // Rates near the largest numbers are estimated too, not lost to overflow.
        let mut absurd = Oscillators { omegas: vec![1e150, 3.0], zeta: 0.0 };
        let rho = spectral_radius(&mut absurd, 0.0, &[0.001, 0.0, 0.0, 0.1], &Mode::from_bits(0));
        assert!((rho / 1e150 - 1.0).abs() < 0.05, "{rho}");
        let mut still = Oscillators { omegas: vec![0.0], zeta: 0.0 };
        assert!(spectral_radius(&mut still, 0.0, &[0.0, 0.0], &Mode::from_bits(0)) < 1e-6);
    }
}
