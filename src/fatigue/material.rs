//! Cyclic material data for strain-life fatigue, and the Uniform Material Law.
//!
//! A [`Material`] holds the constants of the Ramberg–Osgood cyclic stress–strain curve
//! and of the Coffin–Manson–Basquin strain–life curve, in SI units (Pa, cycles). The
//! Uniform Material Law of Bäumel & Seeger estimates them from the ultimate tensile
//! strength; [`Material::steel_uml`] and [`Material::aluminium_uml`] implement it as
//! REFERENCES.md gives it. The main crate also defines these materials in its own
//! language; these constructors are the cross-check.
//!
//! This file does not evaluate the curves (see `strain_life.rs` and `notch.rs`) and has
//! no material database beyond the two estimates.

use super::error::{FatigueError, FatigueParameter, require_negative, require_positive};

/// The endurance (knee) life commonly used with the Uniform Material Law, cycles.
pub const UML_ENDURANCE_CYCLES: f64 = 5e5;

/// Cyclic and strain–life constants of a material, SI units.
///
/// Cyclic curve `ε = σ/E + (σ/K')^(1/n')`; strain–life curve
/// `εa = (σ'f/E)(2N)^b + ε'f (2N)^c`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Young's modulus `E`, Pa.
    pub modulus: f64,
    /// Fatigue strength coefficient `σ'f`, Pa.
    pub sigma_f: f64,
    /// Fatigue strength exponent `b` (< 0).
    pub b: f64,
    /// Fatigue ductility coefficient `ε'f`.
    pub eps_f: f64,
    /// Fatigue ductility exponent `c` (< 0).
    pub c: f64,
    /// Cyclic strength coefficient `K'`, Pa.
    pub k_cyclic: f64,
    /// Cyclic hardening exponent `n'` (between 0 and 1).
    pub n_cyclic: f64,
    /// Endurance life `N_D`, cycles: the life above which Miner's original rule counts no
    /// damage. May be infinite.
    pub endurance: f64,
}

impl Material {
    /// Checks every constant: `E, σ'f, ε'f, K' > 0`, `b, c < 0`, `0 < n' < 1`,
    /// `N_D > 0` (all finite except `N_D`, which may be infinite).
    pub fn validate(&self) -> Result<(), FatigueError> {
        require_positive(FatigueParameter::Modulus, self.modulus)?;
        require_positive(FatigueParameter::FatigueStrengthCoefficient, self.sigma_f)?;
        require_negative(FatigueParameter::FatigueStrengthExponent, self.b)?;
        require_positive(FatigueParameter::FatigueDuctilityCoefficient, self.eps_f)?;
        require_negative(FatigueParameter::FatigueDuctilityExponent, self.c)?;
        require_positive(FatigueParameter::CyclicStrengthCoefficient, self.k_cyclic)?;
        if !(self.n_cyclic.is_finite() && self.n_cyclic > 0.0 && self.n_cyclic < 1.0) {
            return Err(FatigueError::InvalidParameter {
                parameter: FatigueParameter::CyclicHardeningExponent,
                value: self.n_cyclic,
            });
        }
        if self.endurance.is_nan() || self.endurance <= 0.0 {
            return Err(FatigueError::InvalidParameter {
                parameter: FatigueParameter::Endurance,
                value: self.endurance,
            });
        }
        Ok(())
    }

    /// Uniform Material Law for unalloyed and low-alloy steels (Bäumel & Seeger), from
    /// the ultimate tensile strength `uts` and Young's modulus `modulus`, both Pa:
    /// `σ'f = 1.5 R_m`, `b = −0.087`, `ε'f = 0.59 ψ`, `c = −0.58`, `K' = 1.65 R_m`,
    /// `n' = 0.15`, `ψ = 1` for `R_m/E ≤ 0.003`, else `1.375 − 125 R_m/E`; endurance
    /// [`UML_ENDURANCE_CYCLES`].
    ///
    /// Errors if `uts` or `modulus` is not finite and > 0, or if `R_m/E` is so large
    /// that `ψ ≤ 0` (beyond the law's range).
    pub fn steel_uml(uts: f64, modulus: f64) -> Result<Material, FatigueError> {
        require_positive(FatigueParameter::UltimateTensileStrength, uts)?;
        require_positive(FatigueParameter::Modulus, modulus)?;
        let ratio = uts / modulus;
        let psi = if ratio <= 0.003 { 1.0 } else { 1.375 - 125.0 * ratio };
        let material = Material {
            modulus,
            sigma_f: 1.5 * uts,
            b: -0.087,
            eps_f: 0.59 * psi,
            c: -0.58,
            k_cyclic: 1.65 * uts,
            n_cyclic: 0.15,
            endurance: UML_ENDURANCE_CYCLES,
        };
        material.validate()?;
        Ok(material)
    }

    /// Uniform Material Law for aluminium and titanium alloys (Bäumel & Seeger):
    /// `σ'f = 1.67 R_m`, `b = −0.095`, `ε'f = 0.35`, `c = −0.69`, `K' = 1.61 R_m`,
    /// `n' = 0.11`; endurance [`UML_ENDURANCE_CYCLES`]. Units as [`Material::steel_uml`].
    pub fn aluminium_uml(uts: f64, modulus: f64) -> Result<Material, FatigueError> {
        require_positive(FatigueParameter::UltimateTensileStrength, uts)?;
        require_positive(FatigueParameter::Modulus, modulus)?;
        let material = Material {
            modulus,
            sigma_f: 1.67 * uts,
            b: -0.095,
            eps_f: 0.35,
            c: -0.69,
            k_cyclic: 1.61 * uts,
            n_cyclic: 0.11,
            endurance: UML_ENDURANCE_CYCLES,
        };
        material.validate()?;
        Ok(material)
    }

    /// The same material with endurance life `endurance` (cycles).
    pub fn with_endurance(self, endurance: f64) -> Material {
        Material { endurance, ..self }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const MPA: f64 = 1e6;

    #[test]
    fn steel_uml_uts_300_constants() {
        // REFERENCES.md: steel_uml(UTS 300 MPa, E 210 GPa): σ'f = 450 MPa, ε'f = 0.59,
        // K' = 495 MPa, ψ = 1.
        let material = Material::steel_uml(300.0 * MPA, 210e9).unwrap();
        assert_relative_eq!(material.sigma_f, 450.0 * MPA, max_relative = 1e-15);
        assert_relative_eq!(material.eps_f, 0.59, max_relative = 1e-15);
        assert_relative_eq!(material.k_cyclic, 495.0 * MPA, max_relative = 1e-15);
        assert_eq!(material.b, -0.087);
        assert_eq!(material.c, -0.58);
        assert_eq!(material.n_cyclic, 0.15);
        assert_eq!(material.endurance, 5e5);
    }

    #[test]
    fn steel_uml_ductility_falls_for_high_strength() {
        // R_m/E = 1000/200000 = 0.005 → ψ = 1.375 − 0.625 = 0.75.
        let material = Material::steel_uml(1000.0 * MPA, 200e9).unwrap();
        assert_relative_eq!(material.eps_f, 0.59 * 0.75, max_relative = 1e-14);
        // ψ ≤ 0 beyond R_m/E = 0.011: outside the law.
        assert_eq!(Material::steel_uml(2400.0 * MPA, 200e9).unwrap_err().code(), "fatigue-invalid-parameter");
    }

    #[test]
    fn aluminium_uml_constants() {
        let material = Material::aluminium_uml(400.0 * MPA, 70e9).unwrap();
        assert_relative_eq!(material.sigma_f, 668.0 * MPA, max_relative = 1e-15);
        assert_relative_eq!(material.k_cyclic, 644.0 * MPA, max_relative = 1e-15);
        assert_eq!((material.b, material.eps_f, material.c, material.n_cyclic), (-0.095, 0.35, -0.69, 0.11));
    }

    #[test]
    fn validation_rejects_each_bad_constant() {
        let good = Material::steel_uml(300.0 * MPA, 210e9).unwrap();
        let cases = [
            (Material { modulus: 0.0, ..good }, FatigueParameter::Modulus),
            (Material { sigma_f: -1.0, ..good }, FatigueParameter::FatigueStrengthCoefficient),
            (Material { b: 0.0, ..good }, FatigueParameter::FatigueStrengthExponent),
            (Material { eps_f: f64::NAN, ..good }, FatigueParameter::FatigueDuctilityCoefficient),
            (Material { c: 0.1, ..good }, FatigueParameter::FatigueDuctilityExponent),
            (Material { k_cyclic: 0.0, ..good }, FatigueParameter::CyclicStrengthCoefficient),
            (Material { n_cyclic: 1.0, ..good }, FatigueParameter::CyclicHardeningExponent),
            (Material { endurance: 0.0, ..good }, FatigueParameter::Endurance),
        ];
        for (material, parameter) in cases {
            match material.validate() {
                Err(FatigueError::InvalidParameter { parameter: found, .. }) => {
                    assert_eq!(found, parameter)
                }
                other => panic!("{parameter:?}: expected an error, got {other:?}"),
            }
        }
        assert!(good.with_endurance(f64::INFINITY).validate().is_ok());
        assert!(Material::steel_uml(-1.0, 210e9).is_err());
        assert!(Material::aluminium_uml(300.0 * MPA, f64::NAN).is_err());
    }
}
