//! W0417: a fatigue case whose load is the force of a contact that rebounds. Most of such
//! an impact's load is an impulse (docs/physics.md §3), which no force history holds.

use crate::diag::{Diagnostics, Problem};
use crate::expr::Node;
use crate::sema::scenario::{Scenario, Signal};

/// Warns of each fatigue case whose stress depends on the force of a contact whose
/// restitution is not 0 with the compiled parameter values.
pub(super) fn warn_impulsive_loads(scenario: &Scenario, diags: &mut Diagnostics) {
    let params: Vec<f64> = scenario.params.iter().map(|p| p.value).collect();
    let elastic = |signal: u32| match scenario.signals.get(signal as usize) {
        Some(&Signal::ContactForce { cargo, contact }) => {
            let c = &scenario.cargos[cargo];
            let k = &c.contacts[contact];
            let e = scenario.pool.eval_params(k.restitution, &params).unwrap_or(f64::NAN);
            (e != 0.0).then(|| format!("{}.{}", c.name, k.name))
        }
        _ => None,
    };
    for block in &scenario.fatigue {
        for case in &block.cases {
            let mut found = None;
            for &stress in &case.stress {
                scenario.pool.depends_only_on(stress, |node| match node {
                    Node::Signal(i) => match elastic(i) {
                        Some(name) => {
                            found.get_or_insert(name);
                            false
                        }
                        None => true,
                    },
                    _ => true,
                });
            }
            if let Some(contact) = found {
                diags.report(Problem::ImpulsiveLoad { case: case.name.clone(), contact }, case.span);
            }
        }
    }
}
