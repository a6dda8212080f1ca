//! Fatigue blocks of a run: each case's stress history (a hidden output of the run) goes
//! through `fatigue`'s rainflow, local strain and Miner's rule; the damage of one pass of the
//! segment is multiplied by `repeats` into the damage of one duty cycle.
//!
//! Life is `1 / damage` in duty cycles; `safety = lo .. hi` divides it (`life / hi` to
//! `life / lo`); every case after the first reports its damage relative to the first as a
//! percent change. With several hot spots, the critical one is the location with the largest
//! damage in any case, and every case is reported at it.

use crate::diag::Span;
use crate::expr::ExprPool;
use crate::fatigue::{
    self, Knee, LocalStrainMethod, MeanStressCorrection, Miner, NotchRule, RainflowOptions, SnCurve,
};
use crate::ir::Lowered;
use crate::run::RunRecord;
use crate::spec::{self, FatigueBlock, MaterialDef, MeanStress, Method};

/// One case's result at the critical location.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseResult {
    /// The case's name.
    pub name: String,
    /// Damage per duty cycle.
    pub damage: f64,
    /// Life in duty cycles (`1 / damage`; infinite without damage; NaN for a pseudo-damage,
    /// which has no life).
    pub life: f64,
    /// Life divided by the safety factors: `(life / hi, life / lo)`.
    pub life_safety: Option<(f64, f64)>,
    /// Damage relative to the first case, percent (`None` for the first case).
    pub change_pct: Option<f64>,
    /// Cycles counted in one pass of the segment.
    pub cycles: f64,
    /// Damage per duty cycle at every location, in the block's location order.
    pub by_location: Vec<f64>,
}

/// One fatigue block's result.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockResult {
    /// The block's name.
    pub name: String,
    /// The critical location.
    pub critical: String,
    /// The location names.
    pub locations: Vec<String>,
    /// The cases, first the reference.
    pub cases: Vec<CaseResult>,
    /// The material as written, if any.
    pub material: Option<String>,
    /// Whether the damage is Miner's (failure at 1, life its inverse); `false` for a
    /// `pseudo_damage` block, whose Σ n·ΔSᵐ compares cases but has no life.
    pub miner: bool,
}

/// A fatigue block that could not be evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct FatigueEvalError {
    /// What went wrong.
    pub message: String,
    /// The block or material involved.
    pub span: Span,
}

/// Evaluates every fatigue block of a run.
pub fn evaluate(
    lowered: &Lowered,
    record: &RunRecord,
    params: &[f64],
) -> Result<Vec<BlockResult>, FatigueEvalError> {
    let models = damage_models(lowered, params)?;
    evaluate_with_models(lowered, record, &models)
}

/// The damage model of every block at these parameters, in block order. A model depends on
/// the parameters only through the block's material, and building one (its tables) costs
/// more than evaluating a history with it, so a sweep keeps them while the materials stay
/// the same.
pub fn damage_models(
    lowered: &Lowered,
    params: &[f64],
) -> Result<Vec<fatigue::DamageModel>, FatigueEvalError> {
    let pool = &lowered.system.pool;
    lowered.fatigue.iter().map(|block| damage_model(pool, block, params)).collect()
}

/// Evaluates every fatigue block of a run with models from [`damage_models`], made at the
/// run's parameters or at others that give the same materials.
pub fn evaluate_with_models(
    lowered: &Lowered,
    record: &RunRecord,
    models: &[fatigue::DamageModel],
) -> Result<Vec<BlockResult>, FatigueEvalError> {
    lowered
        .fatigue
        .iter()
        .zip(&lowered.fatigue_outputs)
        .zip(models)
        .map(|((block, outputs), model)| evaluate_block(model, block, outputs, record))
        .collect()
}

/// The material constants at the given parameter values.
pub fn material(
    pool: &ExprPool,
    def: &MaterialDef,
    params: &[f64],
) -> Result<fatigue::Material, FatigueEvalError> {
    let value = |e| pool.eval_params(e, params).unwrap_or(f64::NAN);
    let m = fatigue::Material {
        modulus: value(def.modulus),
        sigma_f: value(def.sigma_f),
        b: value(def.b),
        eps_f: value(def.eps_f),
        c: value(def.c),
        k_cyclic: value(def.k_cyclic),
        n_cyclic: value(def.n_cyclic),
        endurance: value(def.endurance),
    };
    m.validate().map_err(|e| FatigueEvalError {
        message: format!("the material `{}`: {e}", def.written),
        span: def.span,
    })?;
    Ok(m)
}

/// The damage model of a block.
pub fn damage_model(
    pool: &ExprPool,
    block: &FatigueBlock,
    params: &[f64],
) -> Result<fatigue::DamageModel, FatigueEvalError> {
    let fail = |message: String| FatigueEvalError { message, span: block.span };
    let (method, material) = match &block.method {
        Method::StrainLife { mean, neuber } => {
            let def = block.material.as_ref().ok_or_else(|| fail("strain-life needs a material".into()))?;
            let material = material(pool, def, params)?;
            let correction = match mean {
                MeanStress::None => MeanStressCorrection::None,
                MeanStress::Morrow => MeanStressCorrection::Morrow,
                MeanStress::Swt => MeanStressCorrection::Swt,
            };
            let notch = if *neuber { NotchRule::Neuber } else { NotchRule::None };
            (fatigue::Method::StrainLife { correction, local: LocalStrainMethod::Hcm, notch }, material)
        }
        Method::StressLife { s_d, n_d, k, k2 } => {
            let knee = if k2.is_infinite() { Knee::CutOff } else { Knee::Slope(*k2) };
            let curve = SnCurve::new(*s_d, *n_d, *k, knee).map_err(|e| fail(e.to_string()))?;
            (fatigue::Method::StressLife { curve }, placeholder_material())
        }
        Method::PseudoDamage { m } => {
            (fatigue::Method::PseudoDamage { exponent: *m }, placeholder_material())
        }
    };
    let miner = match block.miner {
        spec::Miner::Elementary => Miner::Elementary,
        spec::Miner::Original => Miner::Original,
    };
    fatigue::DamageModel::new(&method, &material, miner).map_err(|e| fail(e.to_string()))
}

/// Stress-life and pseudo-damage use no material; the damage model still takes one.
fn placeholder_material() -> fatigue::Material {
    fatigue::Material {
        modulus: 1.0,
        sigma_f: 1.0,
        b: -0.1,
        eps_f: 1.0,
        c: -0.5,
        k_cyclic: 1.0,
        n_cyclic: 0.1,
        endurance: f64::INFINITY,
    }
}

fn evaluate_block(
    model: &fatigue::DamageModel,
    block: &FatigueBlock,
    outputs: &[Vec<usize>],
    record: &RunRecord,
) -> Result<BlockResult, FatigueEvalError> {
    let residue = match block.residue {
        spec::ResidueRule::Repeat => fatigue::Residue::Repeat,
        spec::ResidueRule::Half => fatigue::Residue::Half,
        spec::ResidueRule::Discard => fatigue::Residue::Discard,
    };
    let rainflow = RainflowOptions { residue, ..RainflowOptions::default() };
    // damage[case][location], per duty cycle.
    let mut damage = Vec::with_capacity(block.cases.len());
    let mut cycles = Vec::with_capacity(block.cases.len());
    for (case, case_outputs) in block.cases.iter().zip(outputs) {
        let mut per_location = Vec::with_capacity(case_outputs.len());
        let mut count = 0.0;
        for &o in case_outputs {
            // The history is the stress's reversals on the continuous solution (every peak
            // between samples, both sides of every event), not its samples.
            let reversals = record.reversals_of(o).ok_or_else(|| FatigueEvalError {
                message: format!("the stress of case `{}` was not recorded", case.name),
                span: case.span,
            })?;
            // A stress that is infinite or NaN somewhere has no honest damage: the filter
            // left those values out.
            if let Some(n) = record.non_finite.iter().find(|n| record.columns[n.column] == o) {
                return Err(FatigueEvalError {
                    message: format!(
                        "case `{}` of `{}`: the stress is infinite or NaN from t = {} s; no damage can be counted",
                        case.name,
                        block.name,
                        crate::diag::number(n.time)
                    ),
                    span: case.span,
                });
            }
            let history: Vec<f64> = reversals.iter().map(|&(_, v)| v).collect();
            let report = model.evaluate(&history, &rainflow).map_err(|e| FatigueEvalError {
                message: format!("case `{}` of `{}`: {e}", case.name, block.name),
                span: case.span,
            })?;
            if report.damage.is_nan() {
                return Err(FatigueEvalError {
                    message: format!(
                        "case `{}` of `{}`: the damage is not a number (a cycle's life could not be computed)",
                        case.name, block.name
                    ),
                    span: case.span,
                });
            }
            per_location.push(report.damage * block.repeats);
            count = report.cycle_count;
        }
        damage.push(per_location);
        cycles.push(count);
    }
    let n_locations = block.locations.len();
    let critical = (0..n_locations)
        .max_by(|&a, &b| {
            let worst = |l: usize| damage.iter().map(|d: &Vec<f64>| d[l]).fold(0.0, f64::max);
            worst(a).total_cmp(&worst(b))
        })
        .unwrap_or(0);
    let reference = damage.first().map_or(0.0, |d| d[critical]);
    let miner = !matches!(block.method, Method::PseudoDamage { .. });
    let cases = block
        .cases
        .iter()
        .enumerate()
        .map(|(i, case)| {
            let d = damage[i][critical];
            let life = if miner { 1.0 / d } else { f64::NAN };
            CaseResult {
                name: case.name.clone(),
                damage: d,
                life,
                life_safety: block.safety.filter(|_| miner).map(|(lo, hi)| (life / hi, life / lo)),
                change_pct: (i > 0 && reference > 0.0).then(|| (d / reference - 1.0) * 100.0),
                cycles: cycles[i],
                by_location: damage[i].clone(),
            }
        })
        .collect();
    let location_name = |l: &String| if l.is_empty() { block.name.clone() } else { l.clone() };
    Ok(BlockResult {
        name: block.name.clone(),
        critical: block.locations.get(critical).map(location_name).unwrap_or_default(),
        locations: block.locations.iter().map(location_name).collect(),
        cases,
        material: block.material.as_ref().map(|m| m.written.clone()),
        miner,
    })
}
