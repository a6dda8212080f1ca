//! The compiler's phases in order, for callers that want a system from a file: check, then
//! lower. The CLI, the tests and the benchmarks all come through here.

use std::path::Path;

use crate::diag::{Diagnostics, SourceMap};
use crate::ir::{self, Lowered};
use crate::sema::{self, Checked, Loader, MemoryLoader, Override, Purpose};

/// Checks and lowers the scenario at `path`. `None` when there are errors, or when the file
/// is a library (then `diagnostics` holds no error).
pub fn compile(
    path: &Path,
    loader: &mut dyn Loader,
    sources: &mut SourceMap,
    purpose: Purpose,
    overrides: &[Override],
) -> (Option<Lowered>, Diagnostics) {
    let (checked, mut diags) = sema::check(path, loader, sources, purpose, overrides);
    let lowered = match checked {
        Some(Checked::Scenario(s)) => ir::lower(*s, &mut diags),
        Some(Checked::Library) | None => None,
    };
    (lowered, diags)
}

/// Compiles a scenario given as text (for tests and tools), with the embedded stdlib. On
/// errors, returns the rendered diagnostics.
pub fn compile_text(text: &str) -> Result<Lowered, String> {
    let path = Path::new("scenario.stow");
    let mut loader = MemoryLoader::new().with(path, text);
    let mut sources = SourceMap::new();
    let (lowered, diags) = compile(path, &mut loader, &mut sources, Purpose::Run, &[]);
    let diags = diags.into_vec();
    match lowered {
        Some(l) if !diags.iter().any(|d| d.severity() == crate::diag::Severity::Error) => Ok(l),
        _ => Err(crate::diag::render(&sources, &diags, crate::diag::Style::Plain)),
    }
}
