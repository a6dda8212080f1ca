//! The hybrid system as `stow emit --ir` lists it, on one small fixture: a ball dropped on a
//! shelf mass with restitution (`fixtures/run/ok/a_bouncing_ball_comes_to_rest.stow`), so a
//! state, a guard, its reset and an output are each shown once. The shipped models are not
//! listed here: `shipped` pins them by rounded summaries.

use std::path::Path;

use stow::diag::{Severity, SourceMap};
use stow::ir::display::listing;
use stow::pipeline;
use stow::sema::Purpose;

use crate::support::{FolderLoader, crate_root};

#[test]
fn ir_listing_of_a_bouncing_ball() {
    let folder = crate_root().join("tests/fixtures/run/ok");
    let file = Path::new("a_bouncing_ball_comes_to_rest.stow");
    let mut loader = FolderLoader::new(&folder);
    let mut sources = SourceMap::new();
    let (lowered, diags) = pipeline::compile(file, &mut loader, &mut sources, Purpose::Check, &[]);
    let diags = diags.into_vec();
    assert!(!diags.iter().any(|d| d.severity() == Severity::Error), "{diags:?}");
    let text = listing(&lowered.expect("a system").system);
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots/ir");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| insta::assert_snapshot!("fixture@a_bouncing_ball_comes_to_rest.stow", text));
}
