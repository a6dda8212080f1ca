#!/usr/bin/env bash
# Regenerates the figures of README.md and docs/tutorial.md with the tool itself.
# Run from anywhere: `bash docs/figures/make.sh`. Each line is the exact command for one
# figure; the files are committed, and `tests/plot.rs` checks that this script makes
# every figure the documents show.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --quiet
stow() { ./target/release/stow --quiet "$@"; }
out=docs/figures

# The drop test (paper figures 15, 19, 20): the contact force of the 50 mm drop.
stow plot run models/drop_test.stow --to 1s -o $out/drop_test_contact.png
stow plot run models/drop_test.stow --from 0.09s --to 0.25s --title "drop_test: the first impact" -o $out/drop_test_first_impact.png
# The course (paper figures 21, 22): the particle load against the quasi-static load.
stow plot run models/stowage_box.stow --outputs contact,quasi_static --from 27s --to 32s \
    --title "stowage_box: particle (contact) against quasi-static load" -o $out/stowage_box_loads.png
stow plot run models/stowage_box.stow -o $out/stowage_box_outputs.png
# The material (paper figures 5 to 7).
stow plot material 'steel_uml(uts = 300 MPa)' -o $out/steel_uml_300.png
# Fatigue (paper figure 23).
stow plot fatigue models/stowage_box.stow -o $out/stowage_box_damage.png
# Rainflow cycles of the particle load.
stow run models/stowage_box.stow --out results/docs-run
stow plot rainflow results/docs-run/timeseries.csv --column "contact [N]" -o $out/stowage_box_rainflow.png
# A 3-D cargo (issue 18): a crate slides down a 15° side slope into the wall; its time
# histories beside the top view of its box.
stow plot run tests/data/top_view/crate_on_slope.stow -o $out/crate_on_slope_top_view.png
# The seed's three approaches, the box as its modes (tutorial §7).
stow plot run models/stowage_box_modal.stow --outputs quasi_static,particle,modal --from 29s --to 32s \
    --title "stowage_box_modal: the bolt-hole stress by the seed's three approaches" -o $out/stowage_box_modal_stress.png
stow plot run models/toolbox_3d.stow --outputs floor,low_wall,lid --from 27s --to 32s \
    --title "toolbox_3d: the floor, low wall and lid loads" -o $out/toolbox_3d_top_view.png
