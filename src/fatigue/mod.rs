//! The fatigue numeric core: rainflow counting, materials, strain–life and stress–life,
//! and Miner damage. Slices in, numbers out.
//!
//! The pipeline, file by file:
//!
//! - `reversals.rs`: turning points of a signal, streaming, with an optional hysteresis
//!   gate ([`ReversalExtractor`]).
//! - `rainflow.rs`: ASTM E1049-85 three-point counting (cycle for cycle the Python
//!   `rainflow` package's `extract_cycles`), four-point counting, residue as half
//!   cycles, repeated history or discarded ([`RainflowCounter`], [`rainflow()`]).
//! - `binning.rs`: range histogram, range–mean matrix, cycle count, pseudo-damage.
//! - `material.rs`: [`Material`] constants and the Uniform Material Law.
//! - `strain_life.rs`: cyclic curve, Masing branch, Coffin–Manson–Basquin life with
//!   Morrow or Smith–Watson–Topper mean-stress correction ([`StrainLife`]).
//! - `notch.rs`: Neuber's rule on the cyclic curve and the Masing branch ([`Neuber`]),
//!   or none ([`Unnotched`]: the history is the local stress).
//! - `local_path.rs`: the local stress–strain path with material memory (HCM), or the
//!   simpler per-cycle Neuber variant ([`notch_cycles`]).
//! - `stress_life.rs`: Basquin S–N curve with a knee, Miner's rule.
//! - `damage.rs`: the entry point [`damage()`] / [`DamageModel`]: history in, damage per
//!   pass and the most damaging cycle out.
//! - `power_sum.rs`, `octave_table.rs` (private): the one nonlinear solve behind Neuber
//!   and the lives, and the fast tables of its solution.
//!
//! Architecture invariants:
//!
//! - No IO, no printing, no knowledge of `.stow` syntax; errors are [`FatigueError`]
//!   values with every message in one `Display` impl.
//! - No panics on user input: every sample is checked finite, every parameter is
//!   validated, and lives are never NaN (infinite life is damage 0).
//! - Stresses are in Pa, lives in cycles (N, not reversals 2N).
//! - Deterministic: the same input gives bit-identical output on one platform. The
//!   elementary functions are the platform's (`f64::ln`, `exp`, `powf`), so the last
//!   bits may differ between C libraries.
//! - Streaming: counting memory is proportional to the residue, not to the signal.

mod binning;
mod damage;
mod error;
mod local_path;
mod material;
mod notch;
mod octave_table;
mod power_sum;
mod rainflow;
mod reversals;
mod strain_life;
mod stress_life;

pub use binning::{BinEdges, RangeHistogram, RangeMeanMatrix, pseudo_damage, total_count};
pub use damage::{CycleDamage, DamageModel, DamageReport, Method, damage};
pub use error::{FatigueError, FatigueParameter};
pub use local_path::{HcmPath, LocalStrainMethod, NotchCycle, notch_cycles, per_cycle_neuber};
pub use material::{Material, UML_ENDURANCE_CYCLES};
pub use notch::{LocalPoint, LocalRule, Neuber, NotchRule, Unnotched};
pub use rainflow::{
    CountingMethod, Cycle, RainflowCounter, RainflowOptions, Residue, rainflow, rainflow_into,
    rainflow_of_reversals,
};
pub use reversals::{Reversal, ReversalExtractor, reversals};
pub use strain_life::{
    LocalCycle, MeanStressCorrection, StrainLife, cyclic_strain, cyclic_stress, masing_strain_range,
    strain_amplitude, swt_parameter,
};
pub use stress_life::{Knee, Miner, SnCurve};
