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

/// The checks the checker makes on the compiled values that a new parameter vector could
/// break, and without which a run means nothing: masses positive, stiffnesses not negative,
/// every parameter finite. (Dampings and restitutions are not checked here.)
pub fn check_parameters(system: &System, params: &[f64]) -> Result<(), String> {
    if let Some((def, v)) = system.params.iter().zip(params).find(|(_, v)| !v.is_finite()) {
        return Err(format!("`{}` is {v}", def.name));
    }
    let value = |e| system.pool.eval_params(e, params).unwrap_or(f64::NAN);
    let element = |state: u32| {
        let name = &system.states[state as usize].name;
        name.strip_suffix(".q").unwrap_or(name).to_string()
    };
    for block in &system.starts {
        for p in &block.particles {
            let m = value(p.mass);
            if m.is_nan() || m <= 0.0 {
                return Err(format!("the mass of `{}` is {m} kg: it must be positive", element(p.q)));
            }
        }
        for &(a, b, k) in &block.springs {
            let k = value(k);
            if k.is_nan() || k < 0.0 {
                let (a, b) = (element(block.particles[a].q), element(block.particles[b].q));
                return Err(format!(
                    "the spring `{a} -- {b}` has stiffness {k} N/m: it must not be negative"
                ));
            }
        }
        for c in &block.contacts {
            let k = value(c.stiffness);
            if k.is_nan() || k < 0.0 {
                let name = element(block.particles[c.particle].q);
                return Err(format!(
                    "the contact of `{name}` has stiffness {k} N/m: it must not be negative"
                ));
            }
            let m = value(c.shelf_mass);
            if m.is_nan() || m < 0.0 {
                return Err(format!(
                    "the shelf mass of the contact of `{}` is {m} kg: it must not be negative",
                    element(block.particles[c.particle].q)
                ));
            }
        }
        if let Some(shelf) = &block.shelf {
            let (m, k) = (value(shelf.mass), value(shelf.stiffness));
            if !(m > 0.0 && k > 0.0) {
                return Err(format!(
                    "the shelf of `{}` has mass {m} kg and stiffness {k} N/m: both must be positive",
                    block.mount
                ));
            }
        }
    }
    Ok(())
}

/// The parameter vector with `set` applied (dependent defaults follow), checked.
pub fn parameters(system: &System, set: &[(usize, f64)]) -> Result<Vec<f64>, String> {
    let params = system.params_with(set)?;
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
    let record = simulate(system, backend, scenario.motions, params, &scenario.options, workspace)
        .map_err(|e| e.message)?;
    let name = system.outputs.get(output).map_or("?", |o| o.name.as_str());
    let values =
        record.series_of(output).ok_or_else(|| format!("the output `{name}` was not recorded"))?.to_vec();
    Ok(Series { times: record.times, values })
}
