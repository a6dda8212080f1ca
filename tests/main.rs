//! The integration tests of `stow`, built as one binary (see `autotests = false` in
//! `Cargo.toml`): each module below is one concern.
//!
//! - `syntax`: the parse fixtures (`fixtures/parse/{ok,err}`), snapshot per fixture.
//! - `check`: the check fixtures (`fixtures/check/{ok,err}`), and the diagnostics that need
//!   more than one file on disk (import depth, `--set`, a run's stricter data-file check).
//! - `codes`: every diagnostic code is documented and exercised, or listed as not reachable.
//! - `docs`: `docs/language.md` agrees with the implementation (units, examples, messages).
//! - `contact_arrays`: a loop of contacts (`contact floor[i]: ...`) runs as the same contacts
//!   written out by hand, to the bit on both backends; its elements are outputs and events.
//! - `drop_test`: the compiled `models/drop_test.stow` meets the independent reference of
//!   `solve/reference_sand_bag.py` (events, velocities, impulses, contact force), on both
//!   backends.
//! - `examples`: every file in `models/` and `stdlib/` checks clean.
//! - `shipped`: every shipped file in rounded numbers (its system's size, its run's events,
//!   extremes and damage), the same on both backends; both backends agree to the bit on
//!   every model's run.
//! - `implicit`: the implicit method (Rodas4) against the explicit one and closed forms: the
//!   same events and peaks on a stiff impact and a stiff column, in fewer steps; `auto`.
//! - `ir`: the `emit --ir` listing of one small fixture.
//! - `robustness`: generated hostile inputs: huge, deep, random; none may panic or hang.
//! - `hardening`: no fixture crashes the binary; result files are bit-identical run after run
//!   and on both backends; a failed run keeps the previous results.
//! - `cli`: the built `stow` binary: exit statuses, stderr, no colour when piped.
//! - `run`: the run fixtures (`fixtures/run/{ok,err}`): bad motion tables, failed runs.
//! - `scenarios`: what the shipped scenarios must show (the course, the damage, the IMU log).
//! - `modal`: issue 17's modal structure against independent references: lumped structures
//!   in physical coordinates solved exactly (matrix exponential, events by bisection), their
//!   exact modes as a modal file; the reference checked against closed forms.
//! - `cargo3d`: issue 18's 3-D cargo (MODEL.md §8) against an independent reference (RK4 at
//!   1 µs, plane crossings bisected), the reference checked against closed forms (an incline's
//!   sliding and sticking, a yawing box, rebounds, energy); then the compiled crate on a slope,
//!   the yawing box and a 3-D sand bag with walls, friction and a lid, on both backends.
//! - `modal_data`: bad modal data files (`fixtures/data/modal/err`) and their located errors;
//!   the Nastran converter (`tools/nastran/pch_to_modal.py`) on a hand-written punch, read
//!   back as a modal data file against the closed form of its two-mass chain.
//! - `mount_angles`: a mount oriented by `roll` and `pitch` runs as the mount oriented by
//!   the normal they turn hull z to, on both backends, the angles settable parameters.
//! - `motion`: the hull-motion readers, their errors, the BorealTC logs, the synthetic course.
//! - `solve`: the integrator on hand-written systems, against closed forms.
//! - `fe_box`: the stowage box's finite-element model (plate floor, rigid shell, bolted
//!   joints through doublers), checked against closed forms, which makes
//!   `models/data/box_modes.csv`.
//! - `fatigue`: rainflow, materials, strain-life and damage against published values.
//! - `loads`: the loads fatigue counts, against closed forms: a stiff impact's peak between
//!   samples, damage independent of `sample`, rebounds that end at the rest speed, impulses.
//! - `plot`: `stow plot` writes every figure kind as SVG and PNG; both are read back.
//! - `report`: `stow report` writes one self-contained page; headless Chromium renders it.
//! - `top_view`: the top view of a 3-D cargo beside its time histories (`stow plot run`) and
//!   in its report: the walls on one scale, the path read back in metres against the run.
//! - `conventions`: `--json`, `--quiet`, completions and the exit statuses in `--help`.
//! - `fit`: `stow fit`: the bag recovers its own parameters, and meets the paper's figures
//!   against the particle column on a flexible shelf.
//! - `sweep`: `stow sweep` and `stow merge`: the same bytes on any number of jobs and
//!   shards, on both backends.
//! - `rpc3_output`: `run --rpc3` and `course -o FILE.rsp` read back against the CSV they
//!   write beside: the same channels, names, units and interval, values to float32.
//! - `trust`: no silent wrong answer: every class of bad input an adversarial pass found is
//!   run right or refused, through the binary (constraints, overflow, ignored options,
//!   bounds, files, messages, warnings).

mod cargo3d;
mod check;
mod cli;
mod codes;
mod contact_arrays;
mod conventions;
mod docs;
mod drop_test;
mod examples;
mod fatigue;
mod fe_box;
mod figures;
mod fit;
mod hardening;
mod implicit;
mod ir;
mod loads;
mod modal;
mod modal_data;
mod motion;
mod mount_angles;
mod plot;
mod report;
mod robustness;
mod rpc3_output;
mod run;
mod scenarios;
mod shipped;
mod solve;
mod support;
mod sweep;
mod syntax;
mod top_view;
mod trust;
