//! `stow`: a model compiler for the durability of off-road vehicle stowage.
//!
//! A `.stow` scenario (cargo particles, springs, dampers, contacts with a shelf, the mount pose
//! on a moving hull, fatigue blocks) goes through the phases below, each its own module:
//!
//! `syntax` (text to AST) → `sema` (names, imports, units: a checked scenario) → `ir` (the
//! hybrid system: states, modes, guards, resets, outputs; and its interpreter) → `codegen`
//! (native code with cranelift) → `solve` (the event-locating integrator) → `fatigue`
//! (rainflow, strain-life, damage). `motion` supplies the hull inputs; `plot` draws figures
//! (values in, SVG or PNG bytes out), `report` writes them into an HTML page; `cli` is the only module that touches files or the
//! terminal.

#[cfg(feature = "cli")]
pub mod cli;
pub mod codegen;
pub mod data;
pub mod diag;
pub mod expr;
pub mod fatigue;
pub mod ir;
pub mod motion;
pub mod pipeline;
#[cfg(feature = "plot")]
pub mod plot;
#[cfg(feature = "plot")]
pub mod report;
pub mod run;
pub mod sema;
pub mod solve;
pub mod study;
pub mod syntax;
