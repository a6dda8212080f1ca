//! Strain–life: the cyclic curve, the Masing branch, and life from the
//! Coffin–Manson–Basquin curve with a mean-stress correction.
//!
//! - Cyclic (Ramberg–Osgood) curve `ε = σ/E + (σ/K')^(1/n')`, odd in `σ`; its inverse
//!   `σ(ε)` by the safeguarded Newton iteration of `power_sum.rs`.
//! - Masing branch `Δε = Δσ/E + 2(Δσ/2K')^(1/n')`: the cyclic curve doubled.
//! - Life `N` (cycles) of a local cycle from
//!   - no correction: `εa = (σ'f/E)(2N)^b + ε'f(2N)^c`;
//!   - Morrow: `εa = ((σ'f − σm)/E)(2N)^b + ε'f(2N)^c`; for `σm ≥ σ'f` the elastic term
//!     is taken as 0 (the plastic term alone then gives the life);
//!   - Smith–Watson–Topper: `σmax·εa = (σ'f²/E)(2N)^(2b) + σ'f ε'f(2N)^(b+c)`; a cycle
//!     with `σmax ≤ 0` does no damage (infinite life).
//!
//!   Each is solved for `ln(2N)` by the safeguarded Newton iteration of `power_sum.rs`
//!   (on `log(2N)`, bracketed), through its table of the Newton solution. For the plain
//!   and SWT curves, whose coefficients are fixed, a second table keyed by the bits of
//!   `εa` or `σmax·εa` (`octave_table.rs`) gives `1/(2N)` without a logarithm or an
//!   exponential over the range that matters (`εa` from 6e-11 to 2, `σmax·εa` from 1e-3
//!   Pa to 17 GPa); Morrow's coefficient changes with the mean stress, so it takes the
//!   first table. Both stay within 1e-10 of Newton (tested against it to 1e-9). A cycle
//!   with zero strain amplitude has infinite life; the life is never NaN for finite
//!   inputs. Lives below half a cycle are returned as they are (the curve
//!   extrapolated), not clamped.
//!
//! This file does not find local stresses and strains from elastic ones (see `notch.rs`
//! and `hcm.rs`) and does not sum damage (see `damage.rs`).

use super::error::FatigueError;
use super::material::Material;
use super::octave_table::OctaveTable;
use super::power_sum::{PowerSum, Scaling, Solver};

/// The fast plain-curve table covers strain amplitudes from 2^−34 (6e-11) to 2.
const FAST_STRAIN_OCTAVES: (i32, i32) = (-34, 1);

/// The fast SWT table covers `σmax·εa` from 2^−10 Pa to 2^34 Pa.
const FAST_SWT_OCTAVES: (i32, i32) = (-10, 34);

/// Strain on the cyclic curve at `stress`, `σ/E + sign(σ)(|σ|/K')^(1/n')`.
///
/// The material must be valid ([`Material::validate`]).
pub fn cyclic_strain(material: &Material, stress: f64) -> f64 {
    stress / material.modulus
        + stress.signum() * (stress.abs() / material.k_cyclic).powf(1.0 / material.n_cyclic)
}

/// Stress on the cyclic curve at `strain`: the inverse of [`cyclic_strain`], by a
/// safeguarded Newton iteration (odd in `strain`, 0 at 0).
///
/// The material must be valid ([`Material::validate`]).
pub fn cyclic_stress(material: &Material, strain: f64) -> f64 {
    if strain == 0.0 {
        return 0.0;
    }
    let hardening = 1.0 / material.n_cyclic;
    // σ/E + K'^(−1/n') σ^(1/n') = |ε|.
    let equation = PowerSum::newton_only(1.0, hardening);
    let ln_stress = equation.ln_root(
        -material.modulus.ln(),
        -hardening * material.k_cyclic.ln(),
        strain.abs().ln(),
        Solver::Newton,
    );
    strain.signum() * ln_stress.exp()
}

/// Strain range on a Masing branch for `stress_range`, `Δσ/E + 2(Δσ/2K')^(1/n')` (odd).
///
/// The material must be valid ([`Material::validate`]).
pub fn masing_strain_range(material: &Material, stress_range: f64) -> f64 {
    2.0 * cyclic_strain(material, 0.5 * stress_range)
}

/// Strain amplitude of the Coffin–Manson–Basquin curve at life `cycles` (N, not 2N).
pub fn strain_amplitude(material: &Material, cycles: f64) -> f64 {
    let reversals = 2.0 * cycles;
    material.sigma_f / material.modulus * reversals.powf(material.b)
        + material.eps_f * reversals.powf(material.c)
}

/// Smith–Watson–Topper parameter `σmax·εa` of the curve at life `cycles`, Pa.
pub fn swt_parameter(material: &Material, cycles: f64) -> f64 {
    let reversals = 2.0 * cycles;
    material.sigma_f * material.sigma_f / material.modulus * reversals.powf(2.0 * material.b)
        + material.sigma_f * material.eps_f * reversals.powf(material.b + material.c)
}

/// The local stress–strain extremes of one hysteresis loop (or half of one).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalCycle {
    /// Largest local stress, Pa.
    pub stress_max: f64,
    /// Smallest local stress, Pa.
    pub stress_min: f64,
    /// Largest local strain.
    pub strain_max: f64,
    /// Smallest local strain.
    pub strain_min: f64,
}

impl LocalCycle {
    /// Strain amplitude `εa = (εmax − εmin)/2`.
    #[inline]
    pub fn strain_amplitude(&self) -> f64 {
        0.5 * (self.strain_max - self.strain_min)
    }

    /// Strain range `Δε`.
    #[inline]
    pub fn strain_range(&self) -> f64 {
        self.strain_max - self.strain_min
    }

    /// Stress range `Δσ`, Pa.
    #[inline]
    pub fn stress_range(&self) -> f64 {
        self.stress_max - self.stress_min
    }

    /// Stress amplitude `σa`, Pa.
    #[inline]
    pub fn stress_amplitude(&self) -> f64 {
        0.5 * (self.stress_max - self.stress_min)
    }

    /// Mean stress `σm`, Pa.
    #[inline]
    pub fn stress_mean(&self) -> f64 {
        0.5 * (self.stress_max + self.stress_min)
    }
}

/// Mean-stress correction of the strain–life curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MeanStressCorrection {
    /// None: the strain amplitude alone.
    #[default]
    None,
    /// Morrow: `σ'f − σm` in the elastic term.
    Morrow,
    /// Smith–Watson–Topper: `σmax·εa`.
    Swt,
}

/// The strain–life curve of one material, prepared for many life solves.
#[derive(Clone, Debug)]
pub struct StrainLife {
    material: Material,
    /// `(σ'f/E) u^(−b) + ε'f u^(−c) = εa` for `u = 1/(2N)` (also Morrow's).
    coffin_manson: PowerSum,
    /// `(σ'f²/E) u^(−2b) + σ'f ε'f u^(−(b+c)) = σmax·εa`.
    smith_watson_topper: PowerSum,
    /// Scaling of the plain Coffin–Manson–Basquin equation.
    coffin_manson_scaling: Scaling,
    /// Scaling of the SWT equation.
    swt_scaling: Scaling,
    ln_plastic_coefficient: f64,
    ln_modulus: f64,
    solver: Solver,
    /// `1/(2N)` of the plain curve keyed by the bits of `εa`; `None` with Newton.
    fast_plain: Option<OctaveTable>,
    /// `1/(2N)` of the SWT curve keyed by the bits of `σmax·εa`; `None` with Newton.
    fast_swt: Option<OctaveTable>,
}

impl StrainLife {
    /// Prepares the curve of `material` (builds its solve tables, a few
    /// milliseconds). Errors if the material is invalid.
    pub fn new(material: &Material) -> Result<Self, FatigueError> {
        StrainLife::with_solver(material, Solver::Table)
    }

    /// As [`StrainLife::new`], choosing the solver (Newton is the reference in tests).
    pub(crate) fn with_solver(material: &Material, solver: Solver) -> Result<Self, FatigueError> {
        material.validate()?;
        let (b, c) = (material.b, material.c);
        let make = match solver {
            Solver::Table => PowerSum::new,
            Solver::Newton => PowerSum::newton_only,
        };
        let coffin_manson = make(-b, -c);
        let smith_watson_topper = make(-2.0 * b, -(b + c));
        let ln_plastic_coefficient = material.eps_f.ln();
        // Same rounding as Morrow's `ln(σ'f − σm) − ln E` at σm = 0.
        let ln_elastic_coefficient = material.sigma_f.ln() - material.modulus.ln();
        let coffin_manson_scaling = coffin_manson.scaling(ln_elastic_coefficient, ln_plastic_coefficient);
        let swt_scaling = smith_watson_topper.scaling(
            (material.sigma_f * material.sigma_f / material.modulus).ln(),
            (material.sigma_f * material.eps_f).ln(),
        );
        let mut model = StrainLife {
            material: *material,
            coffin_manson,
            smith_watson_topper,
            coffin_manson_scaling,
            swt_scaling,
            ln_plastic_coefficient,
            ln_modulus: material.modulus.ln(),
            solver,
            fast_plain: None,
            fast_swt: None,
        };
        if solver == Solver::Table {
            let plain = |amplitude: f64| model.solve_inverse_reversals_plain(amplitude.ln());
            let (low, high) = FAST_STRAIN_OCTAVES;
            let fast_plain = OctaveTable::build(low, high, plain, plain);
            let swt = |parameter: f64| model.solve_inverse_reversals_swt(parameter.ln());
            let (low, high) = FAST_SWT_OCTAVES;
            let fast_swt = OctaveTable::build(low, high, swt, swt);
            model.fast_plain = fast_plain;
            model.fast_swt = fast_swt;
        }
        Ok(model)
    }

    /// `u = 1/(2N)` of the plain curve at `ln εa`, by the power-sum solve.
    #[inline]
    fn solve_inverse_reversals_plain(&self, ln_strain_amplitude: f64) -> f64 {
        self.coffin_manson.ln_root_scaled(&self.coffin_manson_scaling, ln_strain_amplitude, self.solver).exp()
    }

    /// `u = 1/(2N)` of the SWT curve at `ln(σmax·εa)`, by the power-sum solve.
    #[inline]
    fn solve_inverse_reversals_swt(&self, ln_parameter: f64) -> f64 {
        self.smith_watson_topper.ln_root_scaled(&self.swt_scaling, ln_parameter, self.solver).exp()
    }

    /// Whether both fast tables were built (for tests: else the exact path is used).
    #[cfg(test)]
    pub(crate) fn has_fast_tables(&self) -> bool {
        self.fast_plain.is_some() && self.fast_swt.is_some()
    }

    /// The material.
    pub fn material(&self) -> &Material {
        &self.material
    }

    /// Life `N` for `ln u = ln(1/(2N))`.
    #[inline]
    fn cycles_from_ln_inverse_reversals(ln_inverse_reversals: f64) -> f64 {
        0.5 * (-ln_inverse_reversals).exp()
    }

    /// Life (cycles) at strain amplitude `strain_amplitude`, no mean-stress correction.
    /// Infinite for an amplitude of 0 (no cycle); NaN for a negative or NaN amplitude, which
    /// no cycle has, so that a bad input cannot pass for an infinite life.
    #[inline]
    pub fn life_from_strain_amplitude(&self, strain_amplitude: f64) -> f64 {
        if strain_amplitude.is_nan() || strain_amplitude < 0.0 {
            return f64::NAN;
        }
        if strain_amplitude == 0.0 {
            return f64::INFINITY;
        }
        let inverse_reversals = match self.fast_plain.as_ref().and_then(|t| t.evaluate(strain_amplitude)) {
            Some(u) => u,
            None => self.solve_inverse_reversals_plain(strain_amplitude.ln()),
        };
        0.5 / inverse_reversals
    }

    /// Life (cycles) with Morrow's correction at strain amplitude `strain_amplitude` and
    /// mean stress `stress_mean` (Pa).
    #[inline]
    pub fn life_morrow(&self, strain_amplitude: f64, stress_mean: f64) -> f64 {
        if strain_amplitude.is_nan() || strain_amplitude < 0.0 || stress_mean.is_nan() {
            return f64::NAN;
        }
        if strain_amplitude == 0.0 {
            return f64::INFINITY;
        }
        if stress_mean == 0.0 {
            // No correction to make: the plain curve (and its fast table) exactly.
            return self.life_from_strain_amplitude(strain_amplitude);
        }
        let remaining_strength = self.material.sigma_f - stress_mean;
        let ln_target = strain_amplitude.ln();
        let ln_u = if remaining_strength > 0.0 {
            self.coffin_manson.ln_root(
                remaining_strength.ln() - self.ln_modulus,
                self.ln_plastic_coefficient,
                ln_target,
                self.solver,
            )
        } else {
            // The mean stress has used up the fatigue strength: no elastic term is left.
            self.coffin_manson.ln_root_second_only(self.ln_plastic_coefficient, ln_target)
        };
        StrainLife::cycles_from_ln_inverse_reversals(ln_u)
    }

    /// Life (cycles) with the Smith–Watson–Topper parameter for maximum stress
    /// `stress_max` (Pa) and strain amplitude `strain_amplitude`. Infinite if
    /// `σmax ≤ 0` or `εa = 0` (SWT predicts no damage); NaN for a NaN input or a negative
    /// amplitude.
    #[inline]
    pub fn life_swt(&self, stress_max: f64, strain_amplitude: f64) -> f64 {
        if stress_max.is_nan() || strain_amplitude.is_nan() || strain_amplitude < 0.0 {
            return f64::NAN;
        }
        if !(stress_max > 0.0 && strain_amplitude > 0.0) {
            return f64::INFINITY;
        }
        let product = stress_max * strain_amplitude;
        if let Some(u) = self.fast_swt.as_ref().and_then(|t| t.evaluate(product)) {
            return 0.5 / u;
        }
        // One logarithm of the product, unless it overflows (absurd stresses).
        let ln_target =
            if product.is_finite() { product.ln() } else { stress_max.ln() + strain_amplitude.ln() };
        0.5 / self.solve_inverse_reversals_swt(ln_target)
    }

    /// Life (cycles) of the local cycle `local` with mean-stress correction `correction`.
    #[inline]
    pub fn life(&self, local: &LocalCycle, correction: MeanStressCorrection) -> f64 {
        let strain_amplitude = local.strain_amplitude();
        match correction {
            MeanStressCorrection::None => self.life_from_strain_amplitude(strain_amplitude),
            MeanStressCorrection::Morrow => self.life_morrow(strain_amplitude, local.stress_mean()),
            MeanStressCorrection::Swt => self.life_swt(local.stress_max, strain_amplitude),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const MPA: f64 = 1e6;

    fn uml_300() -> Material {
        Material::steel_uml(300.0 * MPA, 210e9).unwrap()
    }

    #[test]
    fn uml_300_strain_amplitudes() {
        // REFERENCES.md: εa(N = 1e3, 1e4, 1e5) for UML UTS 300.
        let material = uml_300();
        for (cycles, expected) in [(1e3, 8.288276e-3), (1e4, 2.794422e-3), (1e5, 1.237859e-3)] {
            assert_relative_eq!(strain_amplitude(&material, cycles), expected, max_relative = 1e-6);
        }
    }

    #[test]
    fn uml_300_lives_from_the_published_amplitudes() {
        // The inverse of the above: the published εa (7 digits) give N back to the
        // published precision (relative slope d ln N / d ln εa is at most ~1/0.087, so
        // 6e-8 relative in εa is below 1e-5 in N).
        let model = StrainLife::new(&uml_300()).unwrap();
        for (cycles, amplitude) in [(1e3, 8.288276e-3), (1e4, 2.794422e-3), (1e5, 1.237859e-3)] {
            assert_relative_eq!(model.life_from_strain_amplitude(amplitude), cycles, max_relative = 1e-5);
        }
        // And exactly inverse of the forward curve.
        for cycles in [0.7, 3.0, 1e3, 2.5e5, 1e7, 1e12] {
            let amplitude = strain_amplitude(&uml_300(), cycles);
            assert_relative_eq!(model.life_from_strain_amplitude(amplitude), cycles, max_relative = 1e-9);
        }
    }

    #[test]
    fn fatpy_swt_example() {
        // REFERENCES.md / FatPy issue 35: σ'f = 475.4 MPa, b = −0.078, ε'f = 0.612,
        // c = −0.62, E = 162 GPa; εa = 0.0135, σa = 290 MPa, σm = 10 MPa, so
        // σmax = 300 MPa and P_swt = sqrt(E σmax εa) = 810 MPa; N ≈ 278 (277 in the
        // issue's other statement). The exact root is N = 278.0248…
        let material = Material {
            modulus: 162e9,
            sigma_f: 475.4 * MPA,
            b: -0.078,
            eps_f: 0.612,
            c: -0.62,
            k_cyclic: 1000.0 * MPA,
            n_cyclic: 0.1,
            endurance: 1e7,
        };
        let stress_max = 300.0 * MPA;
        let amplitude = 0.0135;
        assert_relative_eq!(
            (material.modulus * stress_max * amplitude).sqrt(),
            810.0 * MPA,
            max_relative = 1e-12
        );
        let model = StrainLife::new(&material).unwrap();
        let life = model.life_swt(stress_max, amplitude);
        assert!((277.5..278.5).contains(&life), "N = {life}");
        // The root satisfies the equation to rounding.
        assert_relative_eq!(swt_parameter(&material, life), stress_max * amplitude, max_relative = 1e-10);
    }

    #[test]
    fn table_lives_match_newton_within_1e_9() {
        // REQUIREMENT (brief): the tabulated solve stays within 1e-6 relative of Newton.
        let fatpy = Material {
            modulus: 162e9,
            sigma_f: 475.4 * MPA,
            b: -0.078,
            eps_f: 0.612,
            c: -0.62,
            k_cyclic: 1000.0 * MPA,
            n_cyclic: 0.1,
            endurance: 1e7,
        };
        let materials = [
            uml_300(),
            Material::aluminium_uml(400.0 * MPA, 70e9).unwrap(),
            Material::steel_uml(1200.0 * MPA, 206e9).unwrap(),
            fatpy,
        ];
        let relative = |table: f64, newton: f64| ((table - newton) / newton).abs();
        for material in materials {
            let fast = StrainLife::new(&material).unwrap();
            assert!(fast.has_fast_tables());
            let exact = StrainLife::with_solver(&material, Solver::Newton).unwrap();
            for k in 0..20_000 {
                let position = (k as f64 + 0.5) / 20_000.0;
                // Strain amplitudes 2^−36 … 2^2 and SWT parameters 2^−12 … 2^36 Pa: the
                // fast tables' domains and a little beyond on both sides.
                let amplitude = 2f64.powf(-36.0 + 38.0 * position);
                let parameter = 2f64.powf(-12.0 + 48.0 * position);
                let stress = 1e9 * position - 3e8;
                let plain =
                    (fast.life_from_strain_amplitude(amplitude), exact.life_from_strain_amplitude(amplitude));
                let morrow = (fast.life_morrow(amplitude, stress), exact.life_morrow(amplitude, stress));
                // σmax·εa = parameter with σmax = 300 MPa.
                let swt = (
                    fast.life_swt(300.0 * MPA, parameter / (300.0 * MPA)),
                    exact.life_swt(300.0 * MPA, parameter / (300.0 * MPA)),
                );
                for (name, (table, newton)) in [("plain", plain), ("Morrow", morrow), ("SWT", swt)] {
                    assert!(
                        relative(table, newton) < 1e-9,
                        "{name}, εa = {amplitude:e}, P = {parameter:e}: table {table:e}, Newton {newton:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn infinite_life_and_never_nan() {
        let model = StrainLife::new(&uml_300()).unwrap();
        assert_eq!(model.life_from_strain_amplitude(0.0), f64::INFINITY);
        assert_eq!(model.life_swt(-1.0, 0.01), f64::INFINITY);
        assert_eq!(model.life_swt(0.0, 0.01), f64::INFINITY);
        assert_eq!(model.life_morrow(0.0, 1e8), f64::INFINITY);
        // A mean stress beyond σ'f leaves the plastic term alone: finite, shorter life.
        let beyond = model.life_morrow(0.002, 500.0 * MPA);
        let plastic_only = 0.5 * (0.002f64 / 0.59).powf(1.0 / -0.58);
        assert_relative_eq!(beyond, plastic_only, max_relative = 1e-12);
        // Huge and tiny amplitudes: finite numbers, no NaN.
        for amplitude in [1e-300, 1e-20, 1.0, 1e3, 1e300] {
            for life in [
                model.life_from_strain_amplitude(amplitude),
                model.life_morrow(amplitude, -1e9),
                model.life_swt(1e9, amplitude),
            ] {
                assert!(!life.is_nan() && life >= 0.0, "εa = {amplitude:e}: {life}");
            }
        }
    }

    #[test]
    fn morrow_with_zero_mean_is_the_plain_curve() {
        let model = StrainLife::new(&uml_300()).unwrap();
        for amplitude in [1e-4, 1e-3, 1e-2] {
            assert_eq!(model.life_morrow(amplitude, 0.0), model.life_from_strain_amplitude(amplitude));
        }
        // A tensile mean shortens the life, a compressive one lengthens it.
        assert!(model.life_morrow(2e-3, 100.0 * MPA) < model.life_from_strain_amplitude(2e-3));
        assert!(model.life_morrow(2e-3, -100.0 * MPA) > model.life_from_strain_amplitude(2e-3));
    }

    #[test]
    fn cyclic_curve_inverse_and_masing_doubling() {
        let material = uml_300();
        for stress in [-600.0 * MPA, -185.3165 * MPA, -1.0, 0.0, 1e-3, 150.0 * MPA, 450.0 * MPA] {
            let strain = cyclic_strain(&material, stress);
            assert_relative_eq!(
                cyclic_stress(&material, strain),
                stress,
                max_relative = 1e-12,
                epsilon = 1e-300
            );
        }
        // Ramberg–Osgood by hand: σ = K' gives a plastic strain of exactly 1.
        assert_relative_eq!(
            cyclic_strain(&material, 495.0 * MPA),
            495.0 * MPA / 210e9 + 1.0,
            max_relative = 1e-14
        );
        assert_relative_eq!(
            masing_strain_range(&material, 400.0 * MPA),
            2.0 * cyclic_strain(&material, 200.0 * MPA),
            max_relative = 1e-15
        );
    }
}
