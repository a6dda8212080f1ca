//! The hybrid system as `stow emit --ir` lists it, on two small fixtures: a ball dropped on a
//! shelf mass with restitution (`fixtures/run/ok/a_bouncing_ball_comes_to_rest.stow`), so a
//! state, a guard, its reset and an output are each shown once; and the same ball on a floor
//! of two modes (`a_ball_on_two_modes.stow`), so the modal equations, the impact on the modes
//! and the modal outputs are. The shipped models are not
//! listed here: `shipped` pins them by rounded summaries.

use std::path::Path;

use stow::diag::{Severity, SourceMap};
use stow::ir::display::listing;
use stow::pipeline;
use stow::sema::Purpose;

use crate::support::{FolderLoader, crate_root};

#[test]
fn ir_listing_of_a_bouncing_ball() {
    snapshot_listing("a_bouncing_ball_comes_to_rest.stow");
}

#[test]
fn ir_listing_of_a_ball_on_two_modes() {
    snapshot_listing("a_ball_on_two_modes.stow");
}

fn snapshot_listing(name: &str) {
    let folder = crate_root().join("tests/fixtures/run/ok");
    let file = Path::new(name);
    let mut loader = FolderLoader::new(&folder);
    let mut sources = SourceMap::new();
    let (lowered, diags) = pipeline::compile(file, &mut loader, &mut sources, Purpose::Check, &[]);
    let diags = diags.into_vec();
    assert!(!diags.iter().any(|d| d.severity() == Severity::Error), "{diags:?}");
    let text = listing(&lowered.expect("a system").system);
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots/ir");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| insta::assert_snapshot!(format!("fixture@{name}"), text));
}
