//! Damage of an elastic stress history: the module's top-level entry point.
//!
//! [`damage`] (or a reusable [`DamageModel`]) takes the elastic (pseudo) stress history
//! at a point, in Pa, counts its cycles, gives each a life by the chosen [`Method`] and
//! sums `n/N` by Miner's rule. The damage is per pass of the history: with
//! `Residue::Repeat` it is the steady-state damage of one repetition, so the history
//! can be repeated `1/D` times before a crack ([`DamageReport::passes_to_failure`]).
//!
//! Methods:
//! - `StrainLife`: local loops by HCM (default) or the per-cycle variant
//!   (`local_path.rs`), local values by Neuber's rule or none (`notch.rs`), life from
//!   Coffin–Manson–Basquin with a mean-stress correction (`strain_life.rs`); Miner's
//!   `Original` rule uses the material's endurance life.
//! - `StressLife`: amplitude = half the elastic range, life from an S–N curve
//!   (`stress_life.rs`); `Original` uses the curve's knee life.
//! - `PseudoDamage`: `Σ n·ΔS^m`, the paper's uncalibrated relative damage (ranges in the
//!   signal's units; Miner's variant does not apply).
//!
//! This file does no IO and does not format reports; the CLI renders them.

use super::error::{FatigueError, FatigueParameter};
use super::local_path::{LocalStrainMethod, NotchCycle, notch_cycles};
use super::material::Material;
use super::notch::{Neuber, NotchRule, Unnotched};
use super::rainflow::{Cycle, RainflowCounter, RainflowOptions};
use super::strain_life::{LocalCycle, MeanStressCorrection, StrainLife};
use super::stress_life::{Miner, SnCurve};

/// How a cycle's life is found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Strain–life on the local loops of the history.
    StrainLife {
        /// Mean-stress correction.
        correction: MeanStressCorrection,
        /// How local loops are found from the history.
        local: LocalStrainMethod,
        /// How the history's values become local stress and strain.
        notch: NotchRule,
    },
    /// Stress–life on the elastic stress amplitude.
    StressLife {
        /// The S–N curve.
        curve: SnCurve,
    },
    /// Pseudo-damage `Σ n·ΔS^m`.
    PseudoDamage {
        /// The exponent `m` (> 0).
        exponent: f64,
    },
}

/// One cycle's contribution to the damage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleDamage {
    /// The cycle of the elastic stress history (range, mean, count, sample indices).
    pub cycle: Cycle,
    /// The local loop (strain–life methods only).
    pub local: Option<LocalCycle>,
    /// Life of the cycle, cycles (infinite if it does no damage; for pseudo-damage
    /// `ΔS^(−m)`).
    pub life: f64,
    /// Damage of the cycle, `count / life` (0 where Miner's rule ignores it).
    pub damage: f64,
}

/// The damage of one pass of a history.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DamageReport {
    /// Total damage of one pass of the history.
    pub damage: f64,
    /// Number of cycles counted (full cycles 1, half cycles 0.5).
    pub cycle_count: f64,
    /// Number of full cycles.
    pub full_cycles: usize,
    /// Number of half cycles.
    pub half_cycles: usize,
    /// The most damaging cycle (the first one if several tie); `None` if no cycle damages.
    pub worst: Option<CycleDamage>,
}

impl DamageReport {
    /// How many passes of the history until the damage reaches 1 (infinite for none).
    pub fn passes_to_failure(&self) -> f64 {
        1.0 / self.damage
    }
}

/// Sums cycle damages (compensated, so the order of a million terms hardly matters).
#[derive(Clone, Debug, Default)]
struct DamageSum {
    sum: f64,
    compensation: f64,
    cycle_count: f64,
    full_cycles: usize,
    half_cycles: usize,
    worst: Option<CycleDamage>,
}

impl DamageSum {
    #[inline]
    fn add(&mut self, record: &CycleDamage) {
        // Neumaier's compensated summation.
        let term = record.damage;
        let total = self.sum + term;
        if self.sum.abs() >= term.abs() {
            self.compensation += (self.sum - total) + term;
        } else {
            self.compensation += (term - total) + self.sum;
        }
        self.sum = total;
        self.cycle_count += record.cycle.count;
        if record.cycle.count == 1.0 {
            self.full_cycles += 1;
        } else {
            self.half_cycles += 1;
        }
        let worst_damage = self.worst.map_or(0.0, |worst| worst.damage);
        if record.damage > worst_damage {
            self.worst = Some(*record);
        }
    }

    fn report(self) -> Result<DamageReport, FatigueError> {
        let damage = self.sum + self.compensation;
        if damage.is_nan() {
            return Err(FatigueError::NumericalOverflow);
        }
        Ok(DamageReport {
            damage,
            cycle_count: self.cycle_count,
            full_cycles: self.full_cycles,
            half_cycles: self.half_cycles,
            worst: self.worst,
        })
    }
}

/// The parts a strain–life evaluation needs, prepared once.
#[derive(Clone, Debug)]
struct StrainLifeParts {
    notch: Notch,
    strain_life: StrainLife,
    correction: MeanStressCorrection,
    local: LocalStrainMethod,
}

/// A notch rule prepared for one material.
#[derive(Clone, Debug)]
enum Notch {
    Neuber(Neuber),
    None(Unnotched),
}

/// What a [`DamageModel`] evaluates, prepared.
#[derive(Clone, Debug)]
enum Prepared {
    StrainLife(Box<StrainLifeParts>),
    StressLife(SnCurve),
    PseudoDamage(f64),
}

/// A damage method, material and Miner rule prepared for many histories.
#[derive(Clone, Debug)]
pub struct DamageModel {
    prepared: Prepared,
    miner: Miner,
    /// Endurance life for Miner's original rule, cycles.
    endurance: f64,
}

impl DamageModel {
    /// Prepares `method` with `material` (used by strain–life only) and `miner`.
    ///
    /// Errors if the material (for strain–life), the S–N curve or the pseudo-damage
    /// exponent is invalid.
    pub fn new(method: &Method, material: &Material, miner: Miner) -> Result<Self, FatigueError> {
        let (prepared, endurance) = match *method {
            Method::StrainLife { correction, local, notch } => (
                Prepared::StrainLife(Box::new(StrainLifeParts {
                    notch: match notch {
                        NotchRule::Neuber => Notch::Neuber(Neuber::new(material)?),
                        NotchRule::None => Notch::None(Unnotched::new(material)?),
                    },
                    strain_life: StrainLife::new(material)?,
                    correction,
                    local,
                })),
                material.endurance,
            ),
            Method::StressLife { curve } => {
                curve.validate()?;
                (Prepared::StressLife(curve), curve.knee_life)
            }
            Method::PseudoDamage { exponent } => {
                if !(exponent.is_finite() && exponent > 0.0) {
                    return Err(FatigueError::InvalidParameter {
                        parameter: FatigueParameter::PseudoDamageExponent,
                        value: exponent,
                    });
                }
                (Prepared::PseudoDamage(exponent), f64::INFINITY)
            }
        };
        Ok(DamageModel { prepared, miner, endurance })
    }

    /// The damage of one pass of `elastic_stress` (Pa), counted with `rainflow`.
    pub fn evaluate(
        &self,
        elastic_stress: &[f64],
        rainflow: &RainflowOptions,
    ) -> Result<DamageReport, FatigueError> {
        self.evaluate_with(elastic_stress, rainflow, &mut |_| {})
    }

    /// As [`DamageModel::evaluate`], calling `on_cycle` with every cycle's damage in the
    /// order the cycles are found.
    pub fn evaluate_with(
        &self,
        elastic_stress: &[f64],
        rainflow: &RainflowOptions,
        on_cycle: &mut impl FnMut(&CycleDamage),
    ) -> Result<DamageReport, FatigueError> {
        let mut sum = DamageSum::default();
        match &self.prepared {
            Prepared::StrainLife(parts) => {
                let mut on_notch_cycle = |notch: NotchCycle| {
                    let record = self.strain_life_damage(parts, &notch);
                    sum.add(&record);
                    on_cycle(&record);
                };
                match &parts.notch {
                    Notch::Neuber(rule) => {
                        notch_cycles(elastic_stress, rule, parts.local, rainflow, &mut on_notch_cycle)?
                    }
                    Notch::None(rule) => {
                        notch_cycles(elastic_stress, rule, parts.local, rainflow, &mut on_notch_cycle)?
                    }
                }
            }
            Prepared::StressLife(curve) => {
                let mut on_elastic_cycle = |cycle: Cycle| {
                    let life = curve.life(cycle.amplitude());
                    let record = CycleDamage {
                        cycle,
                        local: None,
                        life,
                        damage: self.miner.damage(cycle.count, life, self.endurance),
                    };
                    sum.add(&record);
                    on_cycle(&record);
                };
                count_elastic_cycles(elastic_stress, rainflow, &mut on_elastic_cycle)?;
            }
            Prepared::PseudoDamage(exponent) => {
                let mut on_elastic_cycle = |cycle: Cycle| {
                    let weight = cycle.range.powf(*exponent);
                    let record =
                        CycleDamage { cycle, local: None, life: 1.0 / weight, damage: cycle.count * weight };
                    sum.add(&record);
                    on_cycle(&record);
                };
                count_elastic_cycles(elastic_stress, rainflow, &mut on_elastic_cycle)?;
            }
        }
        sum.report()
    }

    /// The damage record of one local loop.
    #[inline]
    fn strain_life_damage(&self, parts: &StrainLifeParts, notch: &NotchCycle) -> CycleDamage {
        let life = parts.strain_life.life(&notch.local, parts.correction);
        CycleDamage {
            cycle: notch.elastic,
            local: Some(notch.local),
            life,
            damage: self.miner.damage(notch.elastic.count, life, self.endurance),
        }
    }
}

/// Runs the plain rainflow count of `elastic_stress`.
fn count_elastic_cycles(
    elastic_stress: &[f64],
    rainflow: &RainflowOptions,
    on_cycle: &mut impl FnMut(Cycle),
) -> Result<(), FatigueError> {
    let mut counter = RainflowCounter::new(rainflow)?;
    counter.push_slice(elastic_stress, on_cycle)?;
    counter.finish(on_cycle);
    Ok(())
}

/// The damage of one pass of the elastic stress history `elastic_stress` (Pa) by
/// `method`, with `material` (strain–life only), Miner's rule `miner` and rainflow
/// options `rainflow`.
///
/// Prepares a [`DamageModel`] (a few milliseconds for strain–life: it builds the solve
/// tables) and evaluates it; reuse a `DamageModel` for many histories.
pub fn damage(
    elastic_stress: &[f64],
    method: &Method,
    material: &Material,
    miner: Miner,
    rainflow: &RainflowOptions,
) -> Result<DamageReport, FatigueError> {
    DamageModel::new(method, material, miner)?.evaluate(elastic_stress, rainflow)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fatigue::rainflow::Residue;
    use crate::fatigue::stress_life::Knee;
    use approx::assert_relative_eq;

    const MPA: f64 = 1e6;

    fn uml_300() -> Material {
        Material::steel_uml(300.0 * MPA, 210e9).unwrap()
    }

    fn strain_life(correction: MeanStressCorrection) -> Method {
        Method::StrainLife { correction, local: LocalStrainMethod::Hcm, notch: NotchRule::Neuber }
    }

    #[test]
    fn pseudo_damage_of_the_astm_example() {
        // REFERENCES.md: Σ n·ΔS⁵ = 67,838 (half residue); 77,123 repeating.
        let signal = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
        let method = Method::PseudoDamage { exponent: 5.0 };
        let half =
            damage(&signal, &method, &uml_300(), Miner::Elementary, &RainflowOptions::default()).unwrap();
        assert_eq!(half.damage, 67_838.0);
        assert_eq!(half.cycle_count, 4.0);
        assert_eq!((half.full_cycles, half.half_cycles), (1, 6));
        // The most damaging is the half cycle of range 9 (0.5 · 9⁵ = 29,524.5).
        let worst = half.worst.unwrap();
        assert_eq!((worst.cycle.range, worst.cycle.count), (9.0, 0.5));
        assert_eq!(worst.damage, 29_524.5);
        let repeat = RainflowOptions { residue: Residue::Repeat, ..RainflowOptions::default() };
        let repeated = damage(&signal, &method, &uml_300(), Miner::Elementary, &repeat).unwrap();
        assert_eq!(repeated.damage, 77_123.0);
        assert_eq!(repeated.worst.unwrap().cycle.range, 9.0);
    }

    #[test]
    fn fully_reversed_strain_life_equals_the_curve() {
        // ±σe repeated: every closed loop sits on the cyclic curve at f(σe), so the
        // damage per cycle is 1/N(εa) with εa = ε(f(σe)).
        let material = uml_300();
        let amplitude = 400.0 * MPA;
        let signal: Vec<f64> = (0..101).map(|i| if i % 2 == 0 { amplitude } else { -amplitude }).collect();
        let repeat = RainflowOptions { residue: Residue::Repeat, ..RainflowOptions::default() };
        let report =
            damage(&signal, &strain_life(MeanStressCorrection::None), &material, Miner::Elementary, &repeat)
                .unwrap();
        let local = Neuber::new(&material).unwrap().cyclic(amplitude);
        let life = StrainLife::new(&material).unwrap().life_from_strain_amplitude(local.strain);
        assert_eq!(report.full_cycles, 50);
        assert_relative_eq!(report.damage, 50.0 / life, max_relative = 1e-9);
        assert_relative_eq!(report.passes_to_failure(), life / 50.0, max_relative = 1e-9);
    }

    #[test]
    fn unnotched_strain_life_takes_the_history_as_the_local_stress() {
        // ±σa repeated with `notch = none`: the loops are ±σa exactly, the strain amplitude
        // is Ramberg–Osgood's at σa, and the life solves Coffin–Manson–Basquin for it
        // (solved here by bisection on log 2N, independently of the library's solver).
        let material = uml_300();
        let amplitude = 250.0 * MPA;
        let strain_amplitude =
            amplitude / material.modulus + (amplitude / material.k_cyclic).powf(1.0 / material.n_cyclic);
        let curve = |reversals: f64| {
            material.sigma_f / material.modulus * reversals.powf(material.b)
                + material.eps_f * reversals.powf(material.c)
        };
        let (mut low, mut high) = (0.0f64, 40.0f64); // ln 2N
        for _ in 0..200 {
            let mid = 0.5 * (low + high);
            if curve(mid.exp()) > strain_amplitude { low = mid } else { high = mid }
        }
        let life = 0.5 * (0.5 * (low + high)).exp();

        let signal: Vec<f64> = (0..101).map(|i| if i % 2 == 0 { amplitude } else { -amplitude }).collect();
        let repeat = RainflowOptions { residue: Residue::Repeat, ..RainflowOptions::default() };
        let unnotched = Method::StrainLife {
            correction: MeanStressCorrection::None,
            local: LocalStrainMethod::Hcm,
            notch: NotchRule::None,
        };
        let report = damage(&signal, &unnotched, &material, Miner::Elementary, &repeat).unwrap();
        assert_eq!(report.full_cycles, 50);
        let loop_ = report.worst.unwrap().local.unwrap();
        assert_eq!((loop_.stress_max, loop_.stress_min), (amplitude, -amplitude));
        assert_relative_eq!(loop_.strain_max, strain_amplitude, max_relative = 1e-12);
        assert_relative_eq!(report.damage, 50.0 / life, max_relative = 1e-9);
    }

    #[test]
    fn a_local_stress_history_does_more_damage_than_the_same_elastic_one() {
        // Neuber's local point for σe lies on the hyperbola σ·ε = σe²/E; the point of the
        // cyclic curve at σe itself lies beyond it (σe·ε(σe) > σe²/E), so every loop is
        // larger with `notch = none`, and with every mean-stress correction so is the damage.
        let material = uml_300();
        let signal =
            [0.0, 180.0, -40.0, 260.0, 20.0, 210.0, -150.0, 90.0, -60.0, 240.0, 0.0].map(|s| s * MPA);
        for correction in
            [MeanStressCorrection::None, MeanStressCorrection::Morrow, MeanStressCorrection::Swt]
        {
            let with = |notch| {
                let method = Method::StrainLife { correction, local: LocalStrainMethod::Hcm, notch };
                damage(&signal, &method, &material, Miner::Elementary, &RainflowOptions::default()).unwrap()
            };
            let (elastic, local) = (with(NotchRule::Neuber), with(NotchRule::None));
            assert_eq!(elastic.cycle_count, local.cycle_count);
            assert!(
                local.damage > elastic.damage,
                "{correction:?}: {} against {}",
                local.damage,
                elastic.damage
            );
        }
    }

    #[test]
    fn stress_life_matches_the_curve_and_original_miner_cuts() {
        let curve = SnCurve::new(100.0 * MPA, 1e6, 5.0, Knee::Continue).unwrap();
        let method = Method::StressLife { curve };
        // Ranges 400 MPa (amplitude 200) and 100 MPa (amplitude 50) as full cycles.
        let signal = [0.0, 400.0 * MPA, 0.0, 100.0 * MPA, 0.0, 400.0 * MPA, 0.0];
        let repeat = RainflowOptions { residue: Residue::Repeat, ..RainflowOptions::default() };
        let elementary = damage(&signal, &method, &uml_300(), Miner::Elementary, &repeat).unwrap();
        let expected = 2.0 / curve.life(200.0 * MPA) + 1.0 / curve.life(50.0 * MPA);
        assert_relative_eq!(elementary.damage, expected, max_relative = 1e-14);
        let original = damage(&signal, &method, &uml_300(), Miner::Original, &repeat).unwrap();
        assert_relative_eq!(original.damage, 2.0 / curve.life(200.0 * MPA), max_relative = 1e-14);
    }

    #[test]
    fn errors_for_bad_inputs() {
        let material = uml_300();
        let options = RainflowOptions::default();
        let bad_material = Material { b: 0.1, ..material };
        assert!(
            damage(
                &[1.0],
                &strain_life(MeanStressCorrection::Swt),
                &bad_material,
                Miner::Elementary,
                &options
            )
            .is_err()
        );
        // Stress–life does not need a valid material.
        let curve = SnCurve::new(100.0, 1e6, 5.0, Knee::Continue).unwrap();
        assert!(
            damage(&[1.0, 2.0], &Method::StressLife { curve }, &bad_material, Miner::Elementary, &options)
                .is_ok()
        );
        assert!(
            damage(&[1.0], &Method::PseudoDamage { exponent: -1.0 }, &material, Miner::Elementary, &options)
                .is_err()
        );
        assert_eq!(
            damage(
                &[1.0, f64::NAN],
                &strain_life(MeanStressCorrection::None),
                &material,
                Miner::Elementary,
                &options
            )
            .unwrap_err()
            .code(),
            "fatigue-non-finite-sample"
        );
    }

    #[test]
    fn absurd_magnitudes_do_not_give_nan() {
        let material = uml_300();
        for correction in
            [MeanStressCorrection::None, MeanStressCorrection::Morrow, MeanStressCorrection::Swt]
        {
            let signal = [0.0, 1e300, -1e300, 1e300, 1e-300, 0.0];
            match damage(
                &signal,
                &strain_life(correction),
                &material,
                Miner::Elementary,
                &RainflowOptions::default(),
            ) {
                Ok(report) => assert!(!report.damage.is_nan()),
                Err(error) => assert_eq!(error, FatigueError::NumericalOverflow),
            }
        }
    }
}
