//! The cranelift IR of a system's functions as text, for `stow emit --clif`: what the JIT
//! compiles, before cranelift's own optimisation. Nothing is compiled or made executable.

use std::fmt::Write as _;

use super::error::JitError;
use super::module::{SystemModule, plan};
use crate::ir::system::System;

/// The cranelift IR of every native function of the system (`rhs`, `guards`, each
/// `reset_<guard>_<arm>`, `outputs`, ...), each headed by a `; name` comment, after a comment naming
/// the imported runtime functions.
pub fn clif_text(system: &System) -> Result<String, JitError> {
    let plans = plan(system);
    let mut module = SystemModule::new(system)?;
    let mut ids = Vec::with_capacity(plans.len());
    for p in &plans {
        match module.declare(p) {
            Ok(id) => ids.push(id),
            Err(e) => return Err(module.abandon(e)),
        }
    }
    let mut text = String::from("; runtime functions the code may call:");
    for (name, symbol) in module.runtime_names() {
        let _ = write!(text, " {name} = {symbol}");
    }
    text.push('\n');
    for (p, &id) in plans.iter().zip(&ids) {
        let _ = module.build(p, id);
        let _ = writeln!(text, "\n; {}", p.name);
        text.push_str(&module.take_text(&p.name));
    }
    module.discard();
    Ok(text)
}
