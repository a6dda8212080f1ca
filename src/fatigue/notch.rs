//! Neuber's rule: local (elastic–plastic) stress and strain from the elastic
//! (pseudo) stress of a linear analysis.
//!
//! - First loading, on the cyclic curve: `σ·ε = σe²/E` with `ε = σ/E + (σ/K')^(1/n')`.
//! - Every later reversal, on the Masing branch: `Δσ·Δε = Δσe²/E` with
//!   `Δε = Δσ/E + 2(Δσ/2K')^(1/n')`. Because the branch is the cyclic curve doubled, the
//!   Masing solution is exactly `(Δσ, Δε) = 2·(σ, ε)(Δσe/2)`.
//!
//! Both are odd functions of the elastic value (0 gives 0) and are solved, for any
//! finite input, as the sum of two powers `σ²/E + K'^(−1/n') σ^(1+1/n') = σe²/E` with the
//! tabulated Newton solution of `power_sum.rs`; for elastic magnitudes from 1 kPa to
//! 137 GPa a table keyed by the bits of `σe` (`octave_table.rs`) gives `σ` without a
//! logarithm or an exponential. Both stay within 1e-10 relative of Newton. Neuber's own
//! relation gives the strain without a second power: `ε = σe²/(E σ)`.
//!
//! With `notch = none` ([`NotchRule::None`], [`Unnotched`]) the history is taken as the
//! local stress itself: the stress is the input and the strain is the cyclic curve's,
//! `ε = σ/E + (σ/K')^(1/n')`, and on a Masing branch `Δε = Δσ/E + 2(Δσ/2K')^(1/n')`. That
//! is the reading for a stress measured at the critical point (a strain gauge converted to
//! stress, or an elastic–plastic analysis), where Neuber would correct twice.
//!
//! Both rules implement [`LocalRule`], which the local path is generic over. This file
//! does not follow a load history (see `local_path.rs`): it maps one value or range at a
//! time.

use super::error::FatigueError;
use super::material::Material;
use super::octave_table::OctaveTable;
use super::power_sum::{PowerSum, Scaling, Solver};
use super::strain_life::cyclic_strain;

/// How the stress history of a strain–life evaluation becomes local stress and strain.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NotchRule {
    /// The history is the elastic (pseudo) stress of a linear analysis; Neuber's rule
    /// gives the local values.
    #[default]
    Neuber,
    /// The history is the local stress; strains follow the cyclic curve.
    None,
}

/// A rule from the history's value (or range) to the local stress and strain, on the
/// cyclic curve for first loading and on the Masing branch for a change since a reversal.
/// Both maps are odd, and 0 gives 0.
pub trait LocalRule {
    /// The local point on the cyclic curve for the value `load` (Pa), from the unloaded
    /// state.
    fn cyclic(&self, load: f64) -> LocalPoint;
    /// The local ranges on a Masing branch for the change `range` (Pa) since a reversal.
    fn masing(&self, range: f64) -> LocalPoint;
}

/// The fast table covers elastic magnitudes from 2^10 Pa (1 kPa) to 2^37 Pa (137 GPa).
const FAST_TABLE_OCTAVES: (i32, i32) = (10, 37);

/// A local stress and strain (or a local stress range and strain range).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalPoint {
    /// Stress (or stress range), Pa.
    pub stress: f64,
    /// Strain (or strain range).
    pub strain: f64,
}

/// Neuber's rule for one material, prepared for many solves.
#[derive(Clone, Debug)]
pub struct Neuber {
    /// `σ²/E + K'^(−1/n') σ^(1+1/n') = y`.
    equation: PowerSum,
    /// The equation's fixed coefficients `1/E` and `K'^(−1/n')`.
    scaling: Scaling,
    inverse_modulus: f64,
    ln_modulus: f64,
    solver: Solver,
    /// `σ(σe)` keyed by the bits of `σe` (see `octave_table.rs`); `None` with Newton.
    fast: Option<OctaveTable>,
}

impl Neuber {
    /// Prepares Neuber's rule for `material` (builds its solve tables, about a
    /// millisecond). Errors if the material is invalid.
    pub fn new(material: &Material) -> Result<Self, FatigueError> {
        Neuber::with_solver(material, Solver::Table)
    }

    /// As [`Neuber::new`], choosing the solver (Newton is the reference in tests).
    pub(crate) fn with_solver(material: &Material, solver: Solver) -> Result<Self, FatigueError> {
        material.validate()?;
        let hardening = 1.0 / material.n_cyclic;
        let equation = match solver {
            Solver::Table => PowerSum::new(2.0, 1.0 + hardening),
            Solver::Newton => PowerSum::newton_only(2.0, 1.0 + hardening),
        };
        let scaling = equation.scaling(-material.modulus.ln(), -hardening * material.k_cyclic.ln());
        let mut neuber = Neuber {
            equation,
            scaling,
            inverse_modulus: 1.0 / material.modulus,
            ln_modulus: material.modulus.ln(),
            solver,
            fast: None,
        };
        if solver == Solver::Table {
            let solve = |magnitude: f64| neuber.solve_stress(magnitude);
            let (low, high) = FAST_TABLE_OCTAVES;
            neuber.fast = OctaveTable::build(low, high, solve, solve);
        }
        Ok(neuber)
    }

    /// The local stress for elastic magnitude `magnitude > 0` by the power-sum solve.
    #[inline]
    fn solve_stress(&self, magnitude: f64) -> f64 {
        self.equation.ln_root_scaled(&self.scaling, 2.0 * magnitude.ln() - self.ln_modulus, self.solver).exp()
    }

    /// Local stress and strain on the cyclic curve for the elastic stress
    /// `elastic_stress` (Pa): first loading from the unloaded state.
    #[inline]
    pub fn cyclic(&self, elastic_stress: f64) -> LocalPoint {
        if elastic_stress == 0.0 {
            return LocalPoint { stress: 0.0, strain: 0.0 };
        }
        let magnitude = elastic_stress.abs();
        let stress = match self.fast.as_ref().and_then(|table| table.evaluate(magnitude)) {
            Some(stress) => stress,
            None => self.solve_stress(magnitude),
        };
        // Neuber: ε = σe²/(E σ), grouped so that no product overflows.
        let strain = (magnitude * self.inverse_modulus) * (magnitude / stress);
        LocalPoint { stress: stress.copysign(elastic_stress), strain: strain.copysign(elastic_stress) }
    }

    /// Local stress range and strain range on a Masing branch for the elastic range
    /// `elastic_range` (Pa; a negative range gives negative ranges).
    #[inline]
    pub fn masing(&self, elastic_range: f64) -> LocalPoint {
        let half = self.cyclic(0.5 * elastic_range);
        LocalPoint { stress: 2.0 * half.stress, strain: 2.0 * half.strain }
    }
}

impl LocalRule for Neuber {
    #[inline]
    fn cyclic(&self, load: f64) -> LocalPoint {
        Neuber::cyclic(self, load)
    }

    #[inline]
    fn masing(&self, range: f64) -> LocalPoint {
        Neuber::masing(self, range)
    }
}

/// No notch rule: the history is the local stress, and the strain is the cyclic curve's
/// (Ramberg–Osgood) at it, doubled on a Masing branch.
#[derive(Clone, Debug)]
pub struct Unnotched {
    material: Material,
}

impl Unnotched {
    /// The rule for `material`. Errors if the material is invalid.
    pub fn new(material: &Material) -> Result<Self, FatigueError> {
        material.validate()?;
        Ok(Unnotched { material: *material })
    }
}

impl LocalRule for Unnotched {
    #[inline]
    fn cyclic(&self, load: f64) -> LocalPoint {
        LocalPoint { stress: load, strain: cyclic_strain(&self.material, load) }
    }

    #[inline]
    fn masing(&self, range: f64) -> LocalPoint {
        LocalPoint { stress: range, strain: 2.0 * cyclic_strain(&self.material, 0.5 * range) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fatigue::strain_life::{cyclic_strain, masing_strain_range};
    use approx::assert_relative_eq;

    const MPA: f64 = 1e6;

    fn uml_300() -> Material {
        Material::steel_uml(300.0 * MPA, 210e9).unwrap()
    }

    #[test]
    fn unnotched_keeps_the_stress_and_follows_the_cyclic_curve() {
        let material = uml_300();
        let rule = Unnotched::new(&material).unwrap();
        for stress in [0.0, 50.0 * MPA, 185.0 * MPA, 400.0 * MPA] {
            // ε = σ/E + (σ/K')^(1/n'), written out.
            let strain =
                stress / material.modulus + (stress / material.k_cyclic).powf(1.0 / material.n_cyclic);
            let point = LocalRule::cyclic(&rule, stress);
            assert_eq!(point.stress, stress);
            assert_relative_eq!(point.strain, strain, max_relative = 1e-14);
            let negative = LocalRule::cyclic(&rule, -stress);
            assert_eq!((negative.stress, negative.strain), (-point.stress, -point.strain));
            // The Masing branch is the cyclic curve doubled.
            let range = LocalRule::masing(&rule, 2.0 * stress);
            assert_eq!(range.stress, 2.0 * stress);
            assert_relative_eq!(range.strain, 2.0 * strain, max_relative = 1e-14);
        }
        assert!(Unnotched::new(&Material { n_cyclic: -0.1, ..material }).is_err());
    }

    #[test]
    fn first_loading_matches_the_published_values() {
        // REFERENCES.md: Neuber with UML UTS 300: σe = 300 / 400 / 600 MPa →
        // σ = 185.3165 / 204.4462 / 231.4927 MPa, ε = 2.312646e-3 / 3.726676e-3 /
        // 7.405354e-3 (7 significant digits given; agreement to 1e-6 relative).
        let neuber = Neuber::new(&uml_300()).unwrap();
        let cases =
            [(300.0, 185.3165, 2.312646e-3), (400.0, 204.4462, 3.726676e-3), (600.0, 231.4927, 7.405354e-3)];
        for (elastic, stress, strain) in cases {
            let local = neuber.cyclic(elastic * MPA);
            assert_relative_eq!(local.stress, stress * MPA, max_relative = 1e-6);
            assert_relative_eq!(local.strain, strain, max_relative = 1e-6);
            // Sign symmetric.
            let negative = neuber.cyclic(-elastic * MPA);
            assert_eq!(negative.stress, -local.stress);
            assert_eq!(negative.strain, -local.strain);
        }
    }

    #[test]
    fn masing_branch_matches_the_published_ranges() {
        // REFERENCES.md: Δσe = 600 / 800 / 1200 MPa → Δσ = 370.6330 / 408.8924 /
        // 462.9855 MPa, Δε = 4.625292e-3 / 7.453352e-3 / 1.481071e-2.
        let neuber = Neuber::new(&uml_300()).unwrap();
        let cases =
            [(600.0, 370.6330, 4.625292e-3), (800.0, 408.8924, 7.453352e-3), (1200.0, 462.9855, 1.481071e-2)];
        for (elastic, stress, strain) in cases {
            let range = neuber.masing(elastic * MPA);
            assert_relative_eq!(range.stress, stress * MPA, max_relative = 1e-6);
            assert_relative_eq!(range.strain, strain, max_relative = 1e-6);
        }
    }

    #[test]
    fn solutions_satisfy_both_neuber_and_the_material_curves() {
        let material = uml_300();
        let neuber = Neuber::new(&material).unwrap();
        for k in 0..=200 {
            let elastic = 10f64.powf(-3.0 + 13.0 * k as f64 / 200.0); // 1 mPa … 10 GPa
            let local = neuber.cyclic(elastic);
            assert_relative_eq!(
                local.stress * local.strain,
                elastic * elastic / material.modulus,
                max_relative = 1e-12
            );
            assert_relative_eq!(local.strain, cyclic_strain(&material, local.stress), max_relative = 1e-9);
            let range = neuber.masing(elastic);
            assert_relative_eq!(
                range.strain,
                masing_strain_range(&material, range.stress),
                max_relative = 1e-9
            );
        }
    }

    #[test]
    fn zero_is_zero_and_the_table_matches_newton() {
        let material = Material::aluminium_uml(300.0 * MPA, 70e9).unwrap();
        let fast = Neuber::new(&material).unwrap();
        assert!(fast.fast.is_some(), "the fast table was not built");
        let exact = Neuber::with_solver(&material, Solver::Newton).unwrap();
        assert_eq!(fast.cyclic(0.0), LocalPoint { stress: 0.0, strain: 0.0 });
        for k in 0..40_000 {
            // 2^5 … 2^42 Pa: the fast table's domain (2^10 … 2^37) and beyond.
            let elastic = 2f64.powf(5.0 + 37.0 * (k as f64 + 0.5) / 40_000.0);
            let (a, b) = (fast.cyclic(elastic), exact.cyclic(elastic));
            assert!(((a.stress - b.stress) / b.stress).abs() < 1e-9, "σe = {elastic:e}");
            assert!(((a.strain - b.strain) / b.strain).abs() < 1e-9, "σe = {elastic:e}");
        }
    }
}
