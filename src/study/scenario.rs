//! A compiled scenario as a function of its parameters: the parameter vector for some
//! values set (checked for what a run needs), and one run's signal.
//!
//! `Scenario` borrows what `pipeline::prepare` made; the backend is passed in, so a caller
//! compiles once (with the JIT) and runs many vectors, each thread with its own clone.

use super::signal::Series;
use crate::ir::{Backend, Lowered, System};
use crate::motion::Motion;
use crate::run::{RunOptions, simulate};
use crate::solve::Workspace;

/// A compiled scenario with its motions: what every variant runs.
pub struct Scenario<'a> {
    /// The lowered scenario.
    pub lowered: &'a Lowered,
    /// One motion per vehicle.
    pub motions: &'a [Motion],
    /// How to run (`hidden_outputs` must be on for the fatigue cases).
    pub options: RunOptions,
}

/// The checks the checker makes on the compiled values, for another parameter vector: the
/// model's physical constraints ([`System::check_parameters`]), worded as `stow run` words
/// them.
pub fn check_parameters(system: &System, params: &[f64]) -> Result<(), String> {
    system.check_parameters(params).map_err(|v| v.to_string())
}

/// Checks that a fitted parameter's bounds stay in the physical range: the model's
/// constraints hold just inside both ends of `lo .. hi` (the fit's transform never reaches
/// the ends themselves), with the parameters of `base` set and the others at their
/// defaults. The error says which end and why, in the words of `stow run`.
pub fn check_bounds(
    system: &System,
    base: &[(usize, f64)],
    index: usize,
    lo: f64,
    hi: f64,
) -> Result<(), String> {
    let inside = 1e-6 * (hi - lo);
    for (end, value) in [("lower", lo + inside), ("upper", hi - inside)] {
        let mut set = base.to_vec();
        set.push((index, value));
        let params = system.params_with(&set).map_err(|e| e.to_string())?;
        if let Err(v) = system.check_parameters(&params) {
            let name = &system.params[index].name;
            let bound = if end == "lower" { lo } else { hi };
            return Err(format!(
                "the {end} bound of `{name}` ({}) leaves the physical range: near it, {v}",
                crate::diag::number(bound)
            ));
        }
    }
    Ok(())
}

/// The parameter vector with `set` applied (dependent defaults follow), checked.
pub fn parameters(system: &System, set: &[(usize, f64)]) -> Result<Vec<f64>, String> {
    let params = system.params_with(set).map_err(|e| e.to_string())?;
    check_parameters(system, &params)?;
    Ok(params)
}

/// One run's recorded output `output` (a system output index) as a signal.
pub fn signal<B: Backend>(
    scenario: &Scenario<'_>,
    backend: &B,
    output: usize,
    params: &[f64],
    workspace: &mut Workspace,
) -> Result<Series, String> {
    let system = &scenario.lowered.system;
    let mut record = simulate(system, backend, scenario.motions, params, &scenario.options, workspace)
        .map_err(|e| e.message)?;
    let name = system.outputs.get(output).map_or("?", |o| o.name.as_str());
    let column = record
        .columns
        .iter()
        .position(|&c| c == output)
        .ok_or_else(|| format!("the output `{name}` was not recorded"))?;
    let summary = record.summary(column);
    let max = summary.max.is_finite().then_some((summary.t_max, summary.max));
    let values = std::mem::take(&mut record.series[column]);
    Ok(Series { times: record.times, values, max })
}
